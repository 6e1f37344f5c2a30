//! `flightmech derivatives VEHICLE`: the stability- and control-derivative table of the
//! vehicle's aerodynamic model at its level trim (or at `--alpha` with given controls), in
//! stability and body axes; the neutral point, span efficiency and spanwise load of a
//! lattice; `--export FILE.toml` writes the table as a `model = "derivatives"` vehicle.

use super::common::Format;
use super::{CliError, Outcome};
use crate::analysis::derivatives::{self, DerivativesReport, Point};
use crate::analysis::trim::{TrimCondition, TrimRequest, Trimmer};
use crate::input::vehicle::load_aircraft;
use crate::model::AirspeedSpec;
use crate::physics::aero::{AeroModel, Controls};
use crate::report::output::{to_json, AtomicFile};
use crate::report::table::{num, Table};
use crate::units::{parse_expect, Dim};
use std::io::Write as _;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Vehicle file (TOML).
    pub vehicle: PathBuf,
    /// True airspeed, e.g. "60 m/s" (default: [condition]).
    #[arg(long, allow_hyphen_values = true)]
    pub airspeed: Option<String>,
    /// ISA geopotential altitude, e.g. "3000 m" (default: [condition]).
    #[arg(long, allow_hyphen_values = true)]
    pub altitude: Option<String>,
    /// Angle of attack, e.g. "4 deg": take the table there instead of at the level trim.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: Option<String>,
    /// Sideslip, e.g. "2 deg" (default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub beta: Option<String>,
    /// Elevator with --alpha, e.g. "-3 deg" (default 0).
    #[arg(long, allow_hyphen_values = true, requires = "alpha")]
    pub elevator: Option<String>,
    /// Aileron, e.g. "2 deg" (default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub aileron: Option<String>,
    /// Rudder, e.g. "2 deg" (default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub rudder: Option<String>,
    /// Summary format on stdout (table or json).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Surfaces models: the aerodynamics to use instead of the file's `[aero] solver`.
    #[arg(long, value_enum)]
    pub solver: Option<SolverArg>,
    /// Write the stability-axis table as a `model = "derivatives"` vehicle file.
    #[arg(long, value_name = "FILE.toml")]
    pub export: Option<PathBuf>,
}

/// `--solver vlm|strip`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverArg {
    Vlm,
    Strip,
}

fn angle(flag: &str, t: &Option<String>) -> Result<f64, CliError> {
    match t {
        None => Ok(0.0),
        Some(s) => parse_expect(s, Dim::ANGLE)
            .map_err(|e| CliError::input_msg(format!("--{flag} \"{s}\": {e}"))),
    }
}

/// The aerodynamic model and the point of the table: the flags over `[condition]`, and the
/// level trim's α and elevator unless `--alpha` is given.
fn resolve_point(args: &Args, ac: &crate::model::Aircraft) -> Result<(AeroModel, Point), CliError> {
    let airspeed_m_s = match &args.airspeed {
        Some(t) => super::common::checked_flag(
            "airspeed",
            t,
            crate::input::vehicle::Checked::TrueAirspeed,
        )?,
        None => match ac.condition.airspeed {
            AirspeedSpec::Tas(v) => v,
            _ => {
                return Err(CliError::input_msg(
                    "[condition] gives an EAS or Mach: give the true airspeed with --airspeed",
                ))
            }
        },
    };
    if !(airspeed_m_s > 0.0 && airspeed_m_s.is_finite()) {
        return Err(CliError::input_msg(format!(
            "--airspeed: {airspeed_m_s} m/s must be positive"
        )));
    }
    let altitude_m = match &args.altitude {
        Some(t) => {
            super::common::checked_flag("altitude", t, crate::input::vehicle::Checked::Altitude)?
        }
        None => ac.condition.altitude_m,
    };
    let mut controls = Controls {
        aileron_rad: angle("aileron", &args.aileron)?,
        rudder_rad: angle("rudder", &args.rudder)?,
        ..Default::default()
    };
    let beta_rad = angle("beta", &args.beta)?;
    let alpha_rad = match &args.alpha {
        Some(_) => {
            controls.elevator_rad = angle("elevator", &args.elevator)?;
            angle("alpha", &args.alpha)?
        }
        None => {
            let tr = Trimmer::new(ac).map_err(|e| CliError::input_msg(format!("{e}")))?;
            let cond = TrimCondition {
                request: TrimRequest::Level,
                airspeed_m_s,
                altitude_m,
                temperature_offset_k: ac.condition.temperature_offset_k,
            };
            let res = tr.trim(&cond, None).map_err(|e| {
                CliError::infeasible(format!(
                    "level trim at {airspeed_m_s} m/s failed ({e}); give the point with --alpha"
                ))
            })?;
            controls.elevator_rad = res.controls.elevator_rad;
            controls.throttle = res.controls.throttle;
            res.alpha_rad
        }
    };
    super::common::check_deflections(
        ac,
        [
            controls.elevator_rad,
            controls.aileron_rad,
            controls.rudder_rad,
        ],
        "--elevator/--aileron/--rudder",
    )?;
    let model = AeroModel::new(ac).map_err(|e| CliError::input_msg(format!("{e}")))?;
    let point = Point {
        airspeed_m_s,
        altitude_m,
        temperature_offset_k: ac.condition.temperature_offset_k,
        alpha_rad,
        beta_rad,
        controls,
    };
    Ok((model, point))
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    if args.format == Format::Csv {
        return Err(CliError::input_msg(
            "--format csv: the derivative table has no CSV form; use table or json",
        ));
    }
    let mut ac = load_aircraft(&args.vehicle).map_err(CliError::input)?;
    if let Some(sv) = args.solver {
        match &mut ac.aero {
            crate::model::AeroModel::Surfaces(s) => {
                s.solver = match sv {
                    SolverArg::Vlm => crate::model::SurfaceSolver::Vlm,
                    SolverArg::Strip => crate::model::SurfaceSolver::Strip,
                }
            }
            _ => {
                return Err(CliError::input_msg(
                    "--solver applies to model = \"surfaces\" vehicles only",
                ))
            }
        }
    }
    for w in &ac.warnings {
        eprintln!("warning: {}: {}", w.location, w.message);
    }
    let (model, point) = resolve_point(&args, &ac)?;
    let rep = derivatives::derivatives(&ac, &model, &point)
        .map_err(|e| CliError::numerical(format!("derivatives: {e}")))?;
    if let Some(path) = &args.export {
        let text = derivatives::export_toml(&ac, &args.vehicle, &rep);
        let mut f = AtomicFile::create(path)
            .map_err(|e| CliError::io(&format!("--export {}", path.display()), e))?;
        f.write_all(text.as_bytes())
            .and_then(|_| f.flush())
            .map_err(|e| CliError::io(&format!("--export {}", path.display()), e))?;
        f.commit()
            .map_err(|e| CliError::io(&format!("--export {}", path.display()), e))?;
    }
    let out = match args.format {
        Format::Json => {
            to_json("derivatives", &rep).map_err(|e| CliError::numerical(format!("JSON: {e}")))?
        }
        _ => render(&rep),
    };
    std::io::stdout()
        .write_all(out.as_bytes())
        .map_err(|e| CliError::io("stdout", e))?;
    Ok(Outcome::Success)
}

fn render(r: &DerivativesReport) -> String {
    let mut s = format!(
        "{} — {} aerodynamics at V = {} m/s, h = {} m (Mach {}), alpha = {} deg, beta = {} deg, elevator = {} deg\n\
         reference: S = {} m^2, b = {} m, c = {} m; moments about the CG (x = {} m)\n\
         rates: p_hat = p b/2V, q_hat = q c/2V, r_hat = r b/2V, alphadot_hat = alphadot c/2V; per rad\n\n",
        r.vehicle,
        r.model,
        num(r.airspeed_m_s, 5),
        num(r.altitude_m, 5),
        num(r.mach, 3),
        num(r.alpha_deg, 4),
        num(r.beta_deg, 4),
        num(r.elevator_deg, 4),
        num(r.reference_area_m2, 5),
        num(r.reference_span_m, 5),
        num(r.reference_chord_m, 5),
        num(r.cg_x_m, 5),
    );
    for t in [&r.stability, &r.body] {
        let mut head = vec!["coefficient".to_string(), "value".to_string()];
        head.extend(t.variables.iter().map(|v| format!("d/d{v}")));
        let mut tab = Table::new(head).with_title(format!("{} axes", t.axes));
        for row in &t.rows {
            let mut cells = vec![row.coefficient.clone(), num(row.value, 4)];
            cells.extend(row.derivatives_per_rad.iter().map(|d| num(*d, 4)));
            tab.push(cells);
        }
        s.push_str(&tab.render());
        s.push('\n');
    }
    s.push_str(&format!(
        "neutral point: x = {} m{}, static margin {} % of c\n",
        num(r.neutral_point_x_m, 5),
        r.neutral_point_pct_mac
            .map(|p| format!(" ({} % MAC)", num(p, 4)))
            .unwrap_or_default(),
        num(r.static_margin_pct, 4)
    ));
    if let (Some(e), Some(cdi), Some(n)) = (
        r.span_efficiency,
        r.induced_drag_coefficient_trefftz,
        r.panels,
    ) {
        s.push_str(&format!(
            "lattice: {n} panels; induced drag (Trefftz plane) CDi = {}, span efficiency e = {}\n",
            num(cdi, 4),
            num(e, 4)
        ));
    }
    match &r.stall_onset {
        Some(o) => s.push_str(&format!(
            "stall onset: surface `{}` strip at y = {} m reaches its polar's cl_max at alpha = {} deg\n",
            o.surface,
            num(o.y_m, 4),
            num(o.alpha_deg, 4)
        )),
        None if r.model == "vlm" => {
            s.push_str("stall onset: no wing strip reaches its cl_max below alpha = 30 deg\n")
        }
        None => {}
    }
    if !r.spanwise_load.is_empty() {
        let mut t = Table::new([
            "surface",
            "y_m",
            "z_m",
            "chord_m",
            "c_cl_over_cref",
            "cl",
            "alpha_eff_deg",
            "reynolds",
            "cl_max",
            "cl_margin",
        ])
        .with_title("spanwise load");
        for l in &r.spanwise_load {
            t.push([
                l.surface.clone(),
                num(l.y_m, 4),
                num(l.z_m, 4),
                num(l.chord_m, 4),
                num(l.chord_m * l.cl / r.reference_chord_m, 4),
                num(l.cl, 4),
                num(l.alpha_eff_deg, 4),
                num(l.reynolds, 4),
                num(l.cl_max, 4),
                num(l.cl_margin, 4),
            ]);
        }
        s.push('\n');
        s.push_str(&t.render());
    }
    s
}
