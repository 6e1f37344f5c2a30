//! Flag groups shared by several subcommands.

use clap::{Args as ClapArgs, ValueEnum};
use std::path::PathBuf;

/// `--format table|csv|json` for the summary on stdout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    #[default]
    Table,
    Csv,
    Json,
}

/// `--units si|imperial|pilot` for human-readable tables (CSV and JSON are always SI).
pub use crate::report::render::Units as UnitSystem;

/// `--units` and `--wide`: flatten into the `Args` of a command whose tables follow them.
#[derive(ClapArgs, Debug, Clone, Copy, Default)]
pub struct UnitArgs {
    /// Units of the tables for people (pilot: kt, ft, ft/min, nm, lb, with KEAS and KCAS
    /// beside KTAS). CSV and JSON are always SI with unit-suffixed keys.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Every column and every row of the sweep tables (by default they fit 120 characters
    /// and show about a dozen rows; JSON and -o always carry everything).
    #[arg(long)]
    pub wide: bool,
}

impl UnitArgs {
    /// The table view these flags ask for.
    pub fn view(&self) -> crate::report::render::View {
        crate::report::render::View {
            units: self.units,
            wide: self.wide,
        }
    }
}

/// Print a typed report on stdout in `format`: its tables in `units`, its one-row summary
/// CSV, or its JSON (envelope with `schema_version` and `command`).
/// `view` (units, wide) changes the tables only.
pub fn emit<R: crate::report::render::Render>(
    report: &R,
    format: Format,
    view: crate::report::render::View,
) -> Result<(), super::CliError> {
    use std::io::Write;
    let text = match format {
        Format::Table => report.render_text(view),
        Format::Csv => crate::report::render::summary_csv(report)
            .map_err(|e| super::CliError::numerical(format!("CSV: {e}")))?,
        Format::Json => {
            let mut s = crate::report::output::to_json(R::COMMAND, report)
                .map_err(|e| super::CliError::numerical(format!("JSON: {e}")))?;
            s.push('\n');
            s
        }
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| super::CliError::io("cannot write to stdout", e))
}

/// Write CSV rows to `path` atomically (exit 2 if the file cannot be written).
pub fn write_rows<T: serde::Serialize>(
    path: &std::path::Path,
    rows: impl IntoIterator<Item = T>,
) -> Result<(), super::CliError> {
    crate::report::render::write_csv_rows(path, rows)
        .map_err(|e| super::CliError::input_msg(format!("cannot write {}: {e}", path.display())))
}

/// Output flags: summary format, CSV history, SVG plot.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct OutputArgs {
    /// Summary format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the time history or sweep as CSV to FILE.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `--plot FILE.svg`: draw the result as an SVG chart (docs/plots.md). Flatten it into the
/// `Args` of a command that draws one, and write the figure with [`write_plot`].
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct PlotArgs {
    /// Draw the result as an SVG chart into FILE (no fonts needed; any browser shows it).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Write `figure` to `path`: exit 2 if the file cannot be written, 3 if the figure cannot be
/// drawn (a series with no finite point is a numerical failure upstream, never an empty plot).
pub fn write_plot(
    figure: &crate::report::plot::Figure,
    path: &std::path::Path,
) -> Result<(), super::CliError> {
    use crate::report::plot::PlotError;
    figure.write_svg(path).map_err(|e| match e {
        PlotError::Io { .. } => super::CliError::input_msg(e),
        other => super::CliError::numerical(other),
    })
}

/// The condition flags shared by every aircraft command: where the aircraft flies and
/// how heavy it is. Values use the same unit syntax and bounds as the vehicle file
/// (`--airspeed "120 kt"`); each overrides `[condition]` or `[mass]`. The manoeuvre
/// (`--gamma`, `--bank`, `--load-factor`) is a separate group, flattened only by the
/// commands that fly one.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct ConditionArgs {
    /// ISA geopotential altitude, e.g. "3000 m" or "10000 ft".
    #[arg(long, allow_hyphen_values = true)]
    pub altitude: Option<String>,
    /// True airspeed, e.g. "60 m/s" or "116 kt".
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["eas", "mach"])]
    pub airspeed: Option<String>,
    /// Equivalent airspeed.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "mach")]
    pub eas: Option<String>,
    /// Mach number.
    #[arg(long, allow_hyphen_values = true)]
    pub mach: Option<f64>,
    /// Mass, e.g. "1000 kg".
    #[arg(long, allow_hyphen_values = true)]
    pub mass: Option<String>,
    /// CG x position (geometry frame, aft of the datum), e.g. "2.3 m" or "-0.2 m"; or a
    /// fraction of the main wing's MAC such as "25 %MAC".
    #[arg(long, allow_hyphen_values = true)]
    pub cg: Option<String>,
    /// ISA temperature offset (a difference, in K), e.g. "10 K".
    #[arg(long = "temperature-offset", allow_hyphen_values = true)]
    pub temperature_offset: Option<String>,
}

/// The manoeuvre flags of `trim` and `modes`: climb, level turn, pull-up.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct ManoeuvreArgs {
    /// Flight-path angle, e.g. "3 deg".
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<String>,
    /// Bank angle, e.g. "60 deg".
    #[arg(long, allow_hyphen_values = true)]
    pub bank: Option<String>,
    /// Load factor n = L/W, g.
    #[arg(long = "load-factor", allow_hyphen_values = true)]
    pub load_factor: Option<f64>,
}

/// A condition or mass flag (`--altitude`, `--airspeed`, `--eas`, `--bank`, `--gamma`,
/// `--temperature-offset`, `--mass`): the file's units and bounds for the same quantity
/// (`crate::input::vehicle::Checked`), exit 2 outside them, a warning on stderr where the
/// file would warn.
pub fn checked_flag(
    flag: &str,
    text: &str,
    q: crate::input::vehicle::Checked,
) -> Result<f64, super::CliError> {
    let (x, warning) = q.parse(text).map_err(|e| flag_error(flag, text, e))?;
    if let Some(w) = warning {
        eprintln!("warning: --{flag} \"{text}\": {w}");
    }
    Ok(x)
}

/// `--mach`: a number, checked like the file's `mach`.
pub fn checked_mach(m: f64) -> Result<f64, super::CliError> {
    let q = crate::input::vehicle::Checked::Mach;
    let text = crate::report::table::num(m, 6);
    if let Some(w) = q.check(m).map_err(|e| flag_error("mach", &text, e))? {
        eprintln!("warning: --mach {text}: {w}");
    }
    Ok(m)
}

fn flag_error(flag: &str, text: &str, e: crate::input::vehicle::OutOfBounds) -> super::CliError {
    super::CliError::input_msg(format!(
        "--{flag} \"{text}\": {}\n  help: {}",
        e.message, e.help
    ))
}

/// Leading-edge x (geometry frame) and length of the mean aerodynamic chord of the main
/// wing (the largest surface with role `wing`), for CG positions in `%MAC`. `None` for a
/// model without wing geometry.
pub fn wing_mac(ac: &crate::model::Aircraft) -> Option<(f64, f64)> {
    use crate::model::{AeroModel, SurfaceRole};
    let AeroModel::Surfaces(s) = &ac.aero else {
        return None;
    };
    s.surfaces
        .iter()
        .filter(|x| x.role == SurfaceRole::Wing)
        .map(crate::model::planform::planform)
        .max_by(|a, b| a.area_m2.total_cmp(&b.area_m2))
        .map(|p| (p.mac_le_geom_m.x, p.mac_m))
}

/// A CG x position as `--cg` and `--sweep-cg` take it: a length (`"2.3 m"`, `"-0.2 m"`;
/// a bare number is metres) or a fraction of the main wing's MAC (`"25 %MAC"`). NaN and
/// infinity are refused here, before any analysis.
pub fn parse_cg_x(
    flag: &str,
    text: &str,
    ac: &crate::model::Aircraft,
) -> Result<f64, super::CliError> {
    let bad = |why: String| super::CliError::input_msg(format!("--{flag} \"{text}\": {why}"));
    let t = text.trim();
    let pct = ["%MAC", "% MAC", "%mac", "% mac"]
        .iter()
        .find_map(|s| t.strip_suffix(s));
    let x = match pct {
        Some(n) => {
            let f: f64 = n
                .trim()
                .parse()
                .map_err(|_| bad("expected a number before %MAC, e.g. \"25 %MAC\"".into()))?;
            if !f.is_finite() {
                return Err(bad("the MAC fraction must be a finite number".into()));
            }
            let (le, mac) = wing_mac(ac).ok_or_else(|| {
                bad("%MAC needs a wing surface (model = \"surfaces\"); give the CG as a length, e.g. \"2.3 m\"".into())
            })?;
            le + f / 100.0 * mac
        }
        None => crate::units::parse_expect(t, crate::units::Dim::LENGTH)
            .map_err(|e| bad(e.to_string()))?,
    };
    if !x.is_finite() {
        return Err(bad("the CG position must be finite".into()));
    }
    Ok(x)
}

/// Where and how heavy the aircraft flies: [`ConditionArgs`] over the file's
/// `[condition]` and `[mass]`, every flag checked like the file's key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub altitude_m: f64,
    pub temperature_offset_k: f64,
    /// True airspeed, m/s (from `--airspeed`, `--eas` or `--mach` at this altitude).
    pub airspeed_m_s: f64,
    /// The airspeed came from a flag.
    pub airspeed_from_flag: bool,
    pub mass_kg: f64,
    /// CG x, geometry frame (the file's unless `--cg`).
    pub cg_x_m: f64,
}

/// Resolve the condition flags against the aircraft (one rule for every command).
pub fn resolve_point(
    c: &ConditionArgs,
    ac: &crate::model::Aircraft,
) -> Result<Point, super::CliError> {
    use crate::input::vehicle::Checked;
    use crate::model::AirspeedSpec;
    let opt =
        |flag: &str, t: &Option<String>, q: Checked| -> Result<Option<f64>, super::CliError> {
            t.as_deref().map(|t| checked_flag(flag, t, q)).transpose()
        };
    let altitude_m =
        opt("altitude", &c.altitude, Checked::Altitude)?.unwrap_or(ac.condition.altitude_m);
    let temperature_offset_k = opt(
        "temperature-offset",
        &c.temperature_offset,
        Checked::TemperatureOffset,
    )?
    .unwrap_or(ac.condition.temperature_offset_k);
    let spec = if let Some(v) = opt("airspeed", &c.airspeed, Checked::TrueAirspeed)? {
        Some(AirspeedSpec::Tas(v))
    } else if let Some(v) = opt("eas", &c.eas, Checked::EquivalentAirspeed)? {
        Some(AirspeedSpec::Eas(v))
    } else {
        c.mach
            .map(checked_mach)
            .transpose()?
            .map(AirspeedSpec::Mach)
    };
    let atm = crate::physics::atmosphere::us1976(altitude_m, temperature_offset_k)
        .map_err(|e| super::CliError::input_msg(format!("altitude {altitude_m} m: {e}")))?;
    let airspeed_m_s = match spec.unwrap_or(ac.condition.airspeed) {
        AirspeedSpec::Tas(v) => v,
        AirspeedSpec::Eas(v) => {
            v * (crate::physics::atmosphere::RHO0_KG_M3 / atm.density_kg_m3).sqrt()
        }
        AirspeedSpec::Mach(m) => m * atm.speed_of_sound_m_s,
    };
    let mass_kg = opt("mass", &c.mass, Checked::Mass)?.unwrap_or(ac.mass.mass_kg);
    let cg_x_m = match &c.cg {
        Some(t) => parse_cg_x("cg", t, ac)?,
        None => ac.mass.cg_geom_m.x,
    };
    Ok(Point {
        altitude_m,
        temperature_offset_k,
        airspeed_m_s,
        airspeed_from_flag: spec.is_some(),
        mass_kg,
        cg_x_m,
    })
}

/// Split a sweep `FROM:TO:STEP` into its three parts, refusing a sweep whose parts carry
/// different units (`"80 kt:160 kt:5 m/s"`, `"40:80 kt:5"`): one unit for the three, or
/// none. `example` is shown in the message.
pub fn sweep_parts<'a>(
    flag: &str,
    text: &'a str,
    example: &str,
) -> Result<[&'a str; 3], super::CliError> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let [a, b, c] = parts[..] else {
        return Err(super::CliError::input_msg(format!(
            "--{flag} \"{text}\": expected FROM:TO:STEP, e.g. \"{example}\""
        )));
    };
    let unit = |p: &str| {
        crate::units::split_number(p)
            .map(|(_, u)| u.replace(' ', ""))
            .unwrap_or_default()
    };
    let units = [unit(a), unit(b), unit(c)];
    if units[0] != units[1] || units[0] != units[2] {
        return Err(super::CliError::input_msg(format!(
            "--{flag} \"{text}\": FROM, TO and STEP have different units ({}): give the three \
             in one unit, e.g. \"{example}\"",
            units
                .iter()
                .map(|u| if u.is_empty() { "none" } else { u.as_str() })
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok([a, b, c])
}

/// Hold commanded deflections (from flags or a control file) to the vehicle's limits
/// (`crate::analysis::trim::control_limits`, the trim's): exit 2 for one beyond its stop
/// or for a non-zero deflection of a control the vehicle does not have. `what` names the
/// source in the message (`"--elevator"`, `"controls.csv:3"`).
pub fn check_deflections(
    ac: &crate::model::Aircraft,
    deflections_rad: [f64; 3],
    what: &str,
) -> Result<(), super::CliError> {
    let (limits, present) = crate::analysis::trim::control_limits(ac);
    let deg = |x: f64| crate::report::table::num(x.to_degrees(), 6);
    for (i, name) in ["elevator", "aileron", "rudder"].iter().enumerate() {
        let x = deflections_rad[i];
        let [lo, hi] = limits[i];
        if !present[i] && x != 0.0 {
            return Err(super::CliError::input_msg(format!(
                "{what}: {name} {} deg, but the vehicle has no {name} (no control acts on it)",
                deg(x)
            )));
        }
        // A rounding margin: a deflection given at its limit in degrees is at the limit.
        let slack = 1e-9 * (hi - lo);
        if present[i] && !(x >= lo - slack && x <= hi + slack) {
            return Err(super::CliError::input_msg(format!(
                "{what}: {name} {} deg is beyond its limits {} … {} deg\n  help: give a \
                 deflection within the vehicle file's limits",
                deg(x),
                deg(lo),
                deg(hi)
            )));
        }
    }
    Ok(())
}

/// Smallest integrator tolerance a command accepts: below 1e-14 the error estimate of a state
/// of order one is rounding noise (double precision resolves 2.2e-16), and the step size
/// collapses; an `--atol` of 1e-30 used to make `orient --six-dof` run for minutes.
pub const TOLERANCE_MIN: f64 = 1e-14;

/// An integrator tolerance (`--rtol` or `--atol`, `flag` without dashes): the same bounds on
/// every command, [1e-14, 1).
pub fn integrator_tolerance(flag: &str, v: f64) -> Result<f64, super::CliError> {
    if v.is_finite() && (TOLERANCE_MIN..1.0).contains(&v) {
        Ok(v)
    } else {
        Err(super::CliError::input_msg(format!(
            "--{flag} must be in [1e-14, 1), got {v:e}{}",
            if v > 0.0 && v < TOLERANCE_MIN {
                " (below what double precision can deliver)"
            } else {
                ""
            }
        )))
    }
}

/// Flags whose value is a file the command writes.
const OUTPUT_FLAGS: &[&str] = &[
    "-o",
    "--output",
    "--plot",
    "--matrices",
    "--export",
    "--curves",
];
/// Flags whose value is a file the command reads (besides its positional files).
const INPUT_FLAGS: &[&str] = &["--torque-file", "--control-file"];

/// The identity of a path for comparison: canonical when it exists, else its canonical
/// folder and its name (the file a write would create).
fn path_identity(p: &std::path::Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (std::fs::canonicalize(&parent), p.file_name()) {
        (Ok(d), Some(n)) => d.join(n),
        _ => p.to_path_buf(),
    }
}

/// Refuse, before anything runs, an output path that is one of the run's input files or
/// another of its outputs (`orient lab4.toml -o lab4.toml` used to overwrite the vehicle
/// file; `-o X --plot X` let one output replace the other). `args` are the command-line
/// arguments after the program name. Positional arguments that name existing files are the
/// inputs (vehicle files, `rocket merge` shards), with the values of `--torque-file` and
/// `--control-file`.
pub fn output_path_conflict(args: &[std::ffi::OsString]) -> Option<String> {
    let mut outputs: Vec<(String, PathBuf)> = Vec::new();
    let mut inputs: Vec<PathBuf> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let a = args[i].to_string_lossy().into_owned();
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
            _ => (a.clone(), None),
        };
        let is_out = OUTPUT_FLAGS.contains(&flag.as_str());
        let is_in = INPUT_FLAGS.contains(&flag.as_str());
        if is_out || is_in {
            let v = match inline {
                Some(v) => Some(PathBuf::from(v)),
                None => {
                    i += 1;
                    args.get(i).map(PathBuf::from)
                }
            };
            if let Some(v) = v {
                if is_out {
                    outputs.push((flag, v));
                } else {
                    inputs.push(v);
                }
            }
        } else if !a.starts_with('-') && std::path::Path::new(&a).is_file() {
            inputs.push(PathBuf::from(&a));
        }
        i += 1;
    }
    let ins: Vec<PathBuf> = inputs.iter().map(|p| path_identity(p)).collect();
    for (k, (flag, p)) in outputs.iter().enumerate() {
        let id = path_identity(p);
        if let Some(j) = ins.iter().position(|x| *x == id) {
            return Some(format!(
                "{flag} {} is one of the run's input files ({}): writing it would destroy the input; choose another output path",
                p.display(),
                inputs[j].display()
            ));
        }
        if let Some((other, _)) = outputs[..k].iter().find(|(_, q)| path_identity(q) == id) {
            return Some(format!(
                "{flag} {} is also the path given to {other}: one output would replace the other; give each output its own path",
                p.display()
            ));
        }
    }
    None
}

/// Most rows of a sweep table (`--points`): a bound on the work known before it starts, the
/// same as `climb`'s altitude table.
pub const MAX_TABLE_POINTS: usize = 100_000;

/// `--points`: in 2 … [`MAX_TABLE_POINTS`].
pub fn table_points(v: usize) -> Result<usize, super::CliError> {
    if (2..=MAX_TABLE_POINTS).contains(&v) {
        Ok(v)
    } else {
        Err(super::CliError::input_msg(format!(
            "--points {v}: give 2 … {MAX_TABLE_POINTS} speeds"
        )))
    }
}

#[cfg(test)]
mod output_path_tests {
    use super::*;
    use std::ffi::OsString;

    fn args(v: &[&str]) -> Vec<OsString> {
        v.iter().map(OsString::from).collect()
    }

    #[test]
    fn an_output_equal_to_an_input_or_another_output_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let vehicle = dir.path().join("v.toml");
        std::fs::write(&vehicle, "x").unwrap();
        let v = vehicle.to_str().unwrap();
        let o = dir.path().join("o.csv");
        let o = o.to_str().unwrap();
        let m = output_path_conflict(&args(&["orient", v, "-o", v])).unwrap();
        assert!(m.contains("input"), "{m}");
        // The same file by another spelling.
        let other = format!("{}/./v.toml", dir.path().display());
        assert!(output_path_conflict(&args(&["trim", v, &format!("--output={other}")])).is_some());
        let m = output_path_conflict(&args(&["turn", v, "-o", o, "--plot", o])).unwrap();
        assert!(m.contains("--plot") && m.contains("-o"), "{m}");
        assert!(output_path_conflict(&args(&["modes", v, "-o", o, "--matrices", o])).is_some());
        let tf = dir.path().join("t.csv");
        std::fs::write(&tf, "t").unwrap();
        let tf = tf.to_str().unwrap();
        assert!(output_path_conflict(&args(&["orient", "--torque-file", tf, "-o", tf])).is_some());
        // Distinct paths pass.
        let p = dir.path().join("p.svg");
        assert!(
            output_path_conflict(&args(&["turn", v, "-o", o, "--plot", p.to_str().unwrap()]))
                .is_none()
        );
    }
}
