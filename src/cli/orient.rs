//! `flightmech orient`: rotational dynamics J ω̇ = τ − ω × Jω of the vehicle's inertia
//! tensor under prescribed body torques (constant or from a CSV table), from given initial
//! rates and attitude. Prints a summary (final and extreme rates and angles, energy and
//! angular-momentum drift, solver work) and streams the history to `-o FILE.csv`.
//! Equations and examples: docs/orient.md.

use super::common::{Format, OutputArgs, PlotArgs};
use super::{CliError, Outcome};
use crate::analysis::orient::{
    simulate, OrientConfig, OrientError, OrientResult, Sample, TorqueInterp, TorqueSchedule,
    TorqueTable,
};
use crate::analysis::orient_report::{
    aero_balance, aero_parts, OrientBody, OrientReport, RotationReport, ROTATION_NAMES,
};
use crate::integrate::Tolerances;
use crate::report::output::AtomicFile;
use crate::report::plot::{Figure, Legend, Panel};
use crate::report::table::{num, Table};
use crate::units::{parse_expect, parse_list, Dim};
use nalgebra::{Matrix3, Vector3};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `--earth`: the Earth model of `--six-dof`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum EarthArg {
    /// Flat, non-rotating Earth, constant g0 (NED position).
    #[default]
    Flat,
    /// Sphere of the WGS-84 authalic radius, gravitation GM/r², rotating at ω_E.
    Sphere,
    /// WGS-84 ellipsoid with J2 gravitation, rotating at ω_E.
    Wgs84,
}

/// `--turbulence`: MIL-F-8785C severity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TurbulenceArg {
    /// Probability of exceedance 1e-2 (W20 = 15 kt at low altitude).
    Light,
    /// 1e-3 (W20 = 30 kt).
    Moderate,
    /// 1e-5 (W20 = 45 kt).
    Severe,
}

/// `--turbulence-model`: the spectral form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TurbulenceModelArg {
    /// Dryden (rational spectra; the default).
    Dryden,
    /// von Kármán (MIL-HDBK-1797's rational approximations).
    Vonkarman,
}

/// Interpolation of `--torque-file` rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum InterpArg {
    /// Linear between rows.
    #[default]
    Linear,
    /// Each row holds until the next (zero-order hold).
    Step,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Vehicle file (TOML); its [mass] inertia tensor is used. Optional with --inertia.
    #[arg(required_unless_present = "inertia")]
    pub vehicle: Option<PathBuf>,
    /// Inertia tensor instead of the vehicle's: "Ixx,Iyy,Izz,Ixz kg*m^2" or
    /// "Ixx,Iyy,Izz,Ixy,Ixz,Iyz slug*ft^2" (products as ∫xz dm etc., body axes).
    #[arg(long, allow_hyphen_values = true, value_name = "LIST")]
    pub inertia: Option<String>,
    /// Constant body torque "L,M,N": bare numbers are N·m, or give a unit ("0,1500,0 N*m",
    /// "10,0,0 ft*lbf").
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "L,M,N",
        conflicts_with = "torque_file"
    )]
    pub torque: Option<String>,
    /// Body torques against time: a CSV file with columns t_s, l_n_m, m_n_m, n_n_m.
    #[arg(long, value_name = "FILE.csv")]
    pub torque_file: Option<PathBuf>,
    /// Interpolation between the rows of --torque-file.
    #[arg(long, value_enum, default_value_t = InterpArg::Linear)]
    pub torque_interp: InterpArg,
    /// Initial body rates "p,q,r" with a unit: "10,20,30 deg/s" or "10 deg/s,20 deg/s,30 deg/s".
    #[arg(
        long,
        allow_hyphen_values = true,
        default_value = "0,0,0 deg/s",
        value_name = "P,Q,R"
    )]
    pub rates: String,
    /// Initial 3-2-1 attitude "phi,theta,psi" with a unit, e.g. "0,5,90 deg".
    #[arg(
        long,
        allow_hyphen_values = true,
        default_value = "0,0,0 deg",
        value_name = "PHI,THETA,PSI"
    )]
    pub attitude: String,
    /// Simulated time, e.g. "30 s".
    #[arg(long, default_value = "10 s", allow_hyphen_values = true)]
    pub duration: String,
    /// Output interval of the history and of the extremes, e.g. "0.1 s".
    #[arg(long, default_value = "0.1 s", allow_hyphen_values = true)]
    pub dt: String,
    /// Relative tolerance of the Dormand–Prince integrator.
    #[arg(long, default_value_t = 1e-10, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance (rad/s for the rates, 1 for the quaternion).
    #[arg(long, default_value_t = 1e-12, allow_hyphen_values = true)]
    pub atol: f64,
    /// Full 6-DOF flight (flat Earth, NED, quaternion) from a level trim of the vehicle at
    /// its [condition] (or --altitude/--airspeed), under the trim controls plus the
    /// --elevator/--aileron/--rudder increments. Ends at --duration or ground contact.
    #[arg(long = "six-dof", conflicts_with_all = ["inertia", "torque", "torque_file", "rates", "attitude"])]
    pub six_dof: bool,
    /// --six-dof: a control schedule CSV with columns t_s, elevator_deg, aileron_deg,
    /// rudder_deg, throttle (absolute values that replace the trim controls; linear between
    /// rows, held after the last; two rows at one time make a step).
    #[arg(long, value_name = "FILE.csv", requires = "six_dof", conflicts_with_all = ["elevator", "aileron", "rudder"])]
    pub control_file: Option<PathBuf>,
    /// The study's part 2: body moments from the vehicle's aerodynamic model at a fixed
    /// --alpha, --beta, --airspeed and --altitude with absolute --elevator, --aileron,
    /// --rudder deflections, evaluated at the current body rates.
    #[arg(long, conflicts_with_all = ["six_dof", "torque", "torque_file", "inertia"])]
    pub aero: bool,
    /// --aero: fixed angle of attack, e.g. "2 deg".
    #[arg(long, allow_hyphen_values = true, requires = "aero")]
    pub alpha: Option<String>,
    /// --aero: fixed sideslip, e.g. "0 deg".
    #[arg(long, allow_hyphen_values = true, requires = "aero")]
    pub beta: Option<String>,
    /// --six-dof / --aero: altitude (ISA geopotential), e.g. "1000 m" (default: the
    /// vehicle's [condition]).
    #[arg(long, allow_hyphen_values = true)]
    pub altitude: Option<String>,
    /// --six-dof / --aero: true airspeed, e.g. "60 m/s" (default: the vehicle's [condition]).
    #[arg(long, allow_hyphen_values = true)]
    pub airspeed: Option<String>,
    /// Elevator: --six-dof adds it to the trim value; --aero uses it as given. E.g. "-1 deg".
    #[arg(long, allow_hyphen_values = true)]
    pub elevator: Option<String>,
    /// Aileron (as --elevator).
    #[arg(long, allow_hyphen_values = true)]
    pub aileron: Option<String>,
    /// Rudder (as --elevator).
    #[arg(long, allow_hyphen_values = true)]
    pub rudder: Option<String>,
    /// --six-dof: the Earth model. `sphere` and `wgs84` propagate in ECEF and print
    /// latitude/longitude; the start point is [condition] latitude/longitude (or the flags).
    #[arg(long, value_enum, default_value_t = EarthArg::Flat, requires = "six_dof")]
    pub earth: EarthArg,
    /// --earth sphere|wgs84: do not rotate the Earth (ECEF is then inertial).
    #[arg(long, requires = "six_dof")]
    pub no_earth_rotation: bool,
    /// --earth sphere|wgs84: geodetic latitude of the start, e.g. "37.6 deg" (default: the
    /// vehicle's [condition] latitude, else 0).
    #[arg(long, allow_hyphen_values = true, requires = "six_dof")]
    pub latitude: Option<String>,
    /// --earth sphere|wgs84: longitude of the start, e.g. "-122.4 deg".
    #[arg(long, allow_hyphen_values = true, requires = "six_dof")]
    pub longitude: Option<String>,
    /// --six-dof: true heading of the initial flight direction, e.g. "45 deg" (default: the
    /// vehicle's [condition] heading, else 0 = north).
    #[arg(long, allow_hyphen_values = true, requires = "six_dof")]
    pub heading: Option<String>,
    /// --six-dof: continuous turbulence of MIL-F-8785C, intensities and scale lengths at
    /// the start altitude (none without the flag).
    #[arg(long, value_enum, requires = "six_dof")]
    pub turbulence: Option<TurbulenceArg>,
    /// --turbulence: the spectral form (default dryden).
    #[arg(long, value_enum, requires = "turbulence")]
    pub turbulence_model: Option<TurbulenceModelArg>,
    /// --turbulence: seed of the white noise, default 1 (the same seed gives the same
    /// record on every machine).
    #[arg(long, requires = "turbulence", allow_hyphen_values = true)]
    pub seed: Option<u64>,
    /// --six-dof: a 1−cos discrete gust "AXIS,AMPLITUDE,LENGTH,START" along body u, v or w,
    /// e.g. "w,5 m/s,100 m,2 s" (MIL-F-8785C §3.7.3; rises over LENGTH, then holds).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "AXIS,AMPLITUDE,LENGTH,START",
        requires = "six_dof"
    )]
    pub gust: Option<String>,
    /// --six-dof: a steady wind "SPEED from DIRECTION" (the azimuth it blows from), e.g.
    /// "10 m/s from 270 deg"; replaces the vehicle's `[condition] wind` (a constant wind or
    /// a profile against altitude, the format of a rocket's `[launch] wind`). The trim is
    /// relative to the air; the start's wind is added to the ground speed.
    #[arg(long, allow_hyphen_values = true, value_name = "SPEED from DIRECTION")]
    pub wind: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
    // --plot: p, q, r and φ, θ, ψ against time (with --six-dof also α, β, airspeed,
    // altitude and the controls); docs/orient.md, "Plots".
    #[command(flatten)]
    pub plot: PlotArgs,
}

fn unit_err(flag: &str, e: impl std::fmt::Display) -> CliError {
    CliError::input_msg(format!("{flag}: {e}"))
}

/// `--inertia` list → tensor [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]].
fn parse_inertia(text: &str) -> Result<Matrix3<f64>, CliError> {
    let n = text.split(',').count();
    let v = match n {
        4 => {
            let v = parse_list(text, Dim::INERTIA, 4).map_err(|e| unit_err("--inertia", e))?;
            [v[0], v[1], v[2], 0.0, v[3], 0.0]
        }
        6 => {
            let v = parse_list(text, Dim::INERTIA, 6).map_err(|e| unit_err("--inertia", e))?;
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        }
        _ => {
            return Err(CliError::input_msg(format!(
                "--inertia: `{text}` has {n} values; give \"Ixx,Iyy,Izz,Ixz kg*m^2\" or \"Ixx,Iyy,Izz,Ixy,Ixz,Iyz kg*m^2\""
            )))
        }
    };
    let [ixx, iyy, izz, ixy, ixz, iyz] = v;
    #[rustfmt::skip]
    let j = Matrix3::new(
        ixx, -ixy, -ixz,
        -ixy, iyy, -iyz,
        -ixz, -iyz, izz,
    );
    Ok(j)
}

/// Read a CSV whose header names `keys` (any order, other columns ignored): one
/// `(file line, values in key order)` per row, every value a finite number. Errors name
/// `file:line` and the column; `flag` names the option in a file that cannot be opened.
fn read_numeric_csv<const N: usize>(
    path: &Path,
    flag: &str,
    keys: [&str; N],
) -> Result<Vec<(u64, [f64; N])>, CliError> {
    let name = path.display();
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| CliError::input_msg(format!("{flag}: cannot read `{name}`: {e}")))?;
    let headers = rdr
        .headers()
        .map_err(|e| CliError::input_msg(format!("{name}:1: {e}")))?
        .clone();
    let mut idx = [0usize; N];
    for (k, key) in keys.iter().enumerate() {
        idx[k] = headers.iter().position(|h| h == *key).ok_or_else(|| {
            CliError::input_msg(format!(
                "{name}:1: missing column `{key}` (the header must name {}; found: {})",
                keys.join(", "),
                headers.iter().collect::<Vec<_>>().join(", ")
            ))
        })?;
    }
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            CliError::input_msg(format!("{name}:{line}: {e}"))
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        let mut v = [0.0; N];
        for (k, &c) in idx.iter().enumerate() {
            let cell = rec.get(c).unwrap_or("");
            v[k] = cell
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    CliError::input_msg(format!(
                        "{name}:{line}: column `{}`: `{cell}` is not a finite number",
                        keys[k]
                    ))
                })?;
        }
        rows.push((line, v));
    }
    Ok(rows)
}

/// Read a torque table: a header naming t_s, l_n_m, m_n_m, n_n_m (any order, other
/// columns ignored), then one row per time.
fn read_torque_file(path: &Path, interp: TorqueInterp) -> Result<TorqueTable, CliError> {
    let rows = read_numeric_csv(path, "--torque-file", ["t_s", "l_n_m", "m_n_m", "n_n_m"])?;
    let t = rows.iter().map(|(_, v)| v[0]).collect();
    let tau = rows
        .iter()
        .map(|(_, v)| Vector3::new(v[1], v[2], v[3]))
        .collect();
    TorqueTable::new(t, tau, interp)
        .map_err(|e| CliError::input_msg(format!("{}: {e}", path.display())))
}

/// Read a control schedule: a header naming t_s, elevator_deg, aileron_deg, rudder_deg,
/// throttle (any order, other columns ignored), then one row per time. Errors name
/// `file:line`. The flap stays at `flap_rad` (the trim's).
fn read_control_file(
    path: &Path,
    ac: &crate::model::Aircraft,
    flap_rad: f64,
) -> Result<crate::analysis::orient::ControlSchedule, CliError> {
    use crate::analysis::orient::ControlSchedule;
    use crate::physics::aero::Controls;
    let name = path.display();
    let rows = read_numeric_csv(
        path,
        "--control-file",
        [
            "t_s",
            "elevator_deg",
            "aileron_deg",
            "rudder_deg",
            "throttle",
        ],
    )?;
    if rows.is_empty() {
        return Err(CliError::input_msg(format!(
            "{name}:2: the control schedule has no rows"
        )));
    }
    for (line, v) in &rows {
        let at = format!("{name}:{line}");
        crate::cli::common::check_deflections(
            ac,
            [v[1].to_radians(), v[2].to_radians(), v[3].to_radians()],
            &at,
        )?;
        if !(0.0..=1.0).contains(&v[4]) {
            return Err(CliError::input_msg(format!(
                "{at}: throttle {} must be within 0 … 1",
                num(v[4], 6)
            )));
        }
    }
    let t = rows.iter().map(|(_, v)| v[0]).collect();
    let controls = rows
        .iter()
        .map(|(_, v)| Controls {
            elevator_rad: v[1].to_radians(),
            aileron_rad: v[2].to_radians(),
            rudder_rad: v[3].to_radians(),
            throttle: v[4],
            flap_rad,
        })
        .collect();
    ControlSchedule::new(t, controls).map_err(|(i, m)| {
        CliError::input_msg(format!(
            "{name}:{}: {m}",
            rows.get(i).map_or(0, |(line, _)| *line)
        ))
    })
}

/// Altitude, true airspeed and atmosphere of --altitude/--airspeed or the vehicle's
/// [condition].
fn flight_condition(
    args: &Args,
    ac: &crate::model::Aircraft,
) -> Result<(f64, f64, crate::physics::atmosphere::AtmosphereState), CliError> {
    use crate::model::AirspeedSpec;
    use crate::physics::atmosphere;
    let dt_k = ac.condition.temperature_offset_k;
    let altitude_m = match &args.altitude {
        Some(t) => crate::cli::common::checked_flag(
            "altitude",
            t,
            crate::input::vehicle::Checked::Altitude,
        )?,
        None => ac.condition.altitude_m,
    };
    let atm = atmosphere::us1976(altitude_m, dt_k)
        .map_err(|e| CliError::input_msg(format!("altitude {altitude_m} m: {e}")))?;
    let airspeed_m_s = match &args.airspeed {
        Some(t) => crate::cli::common::checked_flag(
            "airspeed",
            t,
            crate::input::vehicle::Checked::TrueAirspeed,
        )?,
        None => match ac.condition.airspeed {
            AirspeedSpec::Tas(v) => v,
            AirspeedSpec::Eas(v) => v * (atmosphere::RHO0_KG_M3 / atm.density_kg_m3).sqrt(),
            AirspeedSpec::Mach(m) => m * atm.speed_of_sound_m_s,
        },
    };
    if !(airspeed_m_s > 0.0 && airspeed_m_s.is_finite()) {
        return Err(CliError::input_msg(format!(
            "the airspeed must be positive (got {airspeed_m_s} m/s)"
        )));
    }
    Ok((altitude_m, airspeed_m_s, atm))
}

/// An optional angle flag (0 when absent).
fn angle_flag(flag: &str, v: &Option<String>) -> Result<f64, CliError> {
    v.as_deref().map_or(Ok(0.0), |t| {
        parse_expect(t, Dim::ANGLE).map_err(|e| unit_err(flag, e))
    })
}

fn aero_moments(
    args: &Args,
    ac: &crate::model::Aircraft,
) -> Result<crate::analysis::orient::AeroMoments, CliError> {
    use crate::physics::aero::{AeroModel, AirState, Controls};
    let (h, v, atm) = flight_condition(args, ac)?;
    let model =
        AeroModel::new(ac).map_err(|e| CliError::input_msg(format!("aerodynamic model: {e}")))?;
    let air = AirState {
        airspeed_m_s: v,
        alpha_rad: angle_flag("--alpha", &args.alpha)?,
        beta_rad: angle_flag("--beta", &args.beta)?,
        p_rad_s: 0.0,
        q_rad_s: 0.0,
        r_rad_s: 0.0,
        alpha_dot_rad_s: 0.0,
        density_kg_m3: atm.density_kg_m3,
        speed_of_sound_m_s: atm.speed_of_sound_m_s,
        kinematic_viscosity_m2_s: atm.kinematic_viscosity_m2_s,
        altitude_m: crate::physics::atmosphere::geopotential_to_geometric_m(h),
    };
    let controls = Controls {
        elevator_rad: angle_flag("--elevator", &args.elevator)?,
        aileron_rad: angle_flag("--aileron", &args.aileron)?,
        rudder_rad: angle_flag("--rudder", &args.rudder)?,
        throttle: 0.0,
        flap_rad: 0.0,
    };
    crate::cli::common::check_deflections(
        ac,
        [
            controls.elevator_rad,
            controls.aileron_rad,
            controls.rudder_rad,
        ],
        "--elevator/--aileron/--rudder",
    )?;
    Ok(crate::analysis::orient::AeroMoments {
        model,
        air,
        controls,
    })
}

fn parts_table(a: &crate::analysis::orient::AeroMoments, w0: &Vector3<f64>) -> Option<String> {
    let (rows, total) = aero_parts(a, w0)?;
    let air = a.air_at(w0);
    let mut t = Table::new([
        "part", "half", "lift_n", "drag_n", "side_n", "arm_x_m", "arm_y_m", "arm_z_m", "l_n_m",
        "m_n_m", "n_n_m",
    ])
    .with_title(
        "Moment balance at t = 0, part by part (lift, drag, side force in the freestream wind axes; arm = area-weighted quarter-chord point from the CG and L, M, N about the CG, body axes x fwd, y right, z down)",
    );
    let mut sum_f = Vector3::zeros();
    let mut sum_m = Vector3::zeros();
    for r in &rows {
        sum_f += Vector3::from(r.force_body_n);
        sum_m += Vector3::new(r.l_n_m, r.m_n_m, r.n_n_m);
        let arm = r.arm_body_m;
        t.push([
            r.name.clone(),
            r.half.to_string(),
            num(r.lift_n, 9),
            num(r.drag_n, 9),
            num(r.side_force_n, 9),
            num(arm[0], 6),
            num(arm[1], 6),
            num(arm[2], 6),
            num(r.l_n_m, 9),
            num(r.m_n_m, 9),
            num(r.n_n_m, 9),
        ]);
    }
    let (sl, sd, sy) = crate::physics::aero::lift_drag_side_n(&sum_f, &air);
    let (tl, td, ty) = total.lift_drag_side_n(&air);
    let tm = total.moment_body_n_m;
    for (name, l, d, y, m) in [
        ("sum of parts", sl, sd, sy, sum_m),
        ("model total", tl, td, ty, tm),
    ] {
        t.push([
            name.to_string(),
            String::new(),
            num(l, 9),
            num(d, 9),
            num(y, 9),
            String::new(),
            String::new(),
            String::new(),
            num(m.x, 9),
            num(m.y, 9),
            num(m.z, 9),
        ]);
    }
    let mut out = t.render();
    for r in &rows {
        if let Some(dw) = r.downwash_deg {
            out.push_str(&format!(
                "downwash at `{}` ({}): {} deg\n",
                r.name,
                r.half,
                num(dw, 9)
            ));
        }
    }
    Some(out)
}

/// Streams the history CSV into an [`AtomicFile`] (renamed into place when the run
/// succeeds); remembers the first write error.
struct History {
    out: AtomicFile,
    error: Option<std::io::Error>,
}

const HISTORY_HEADER: &str =
    "t_s,p_deg_s,q_deg_s,r_deg_s,phi_deg,theta_deg,psi_deg,l_n_m,m_n_m,n_n_m";

impl History {
    fn row(&mut self, s: &Sample) {
        if self.error.is_some() {
            return;
        }
        let w = s.rates_rad_s.map(f64::to_degrees);
        let e = s.euler_rad.map(f64::to_degrees);
        let m = s.torque_n_m;
        // `{}` on f64 prints the shortest decimal that reads back to the same double.
        if let Err(err) = writeln!(
            self.out,
            "{},{},{},{},{},{},{},{},{},{}",
            s.t_s, w.x, w.y, w.z, e.x, e.y, e.z, m.x, m.y, m.z
        ) {
            self.error = Some(err);
        }
    }
}

/// Flags of one mode given in another (clap's `requires` does not see a `bool` flag's
/// absence): refused with the mode they belong to.
fn refuse_other_modes(args: &Args) -> Result<(), CliError> {
    let mut wrong: Vec<(&str, &str)> = Vec::new();
    if args.control_file.is_some() && !args.six_dof {
        wrong.push(("--control-file", "--six-dof"));
    }
    if args.alpha.is_some() && !args.aero {
        wrong.push(("--alpha", "--aero"));
    }
    if args.beta.is_some() && !args.aero {
        wrong.push(("--beta", "--aero"));
    }
    match wrong.first() {
        Some((flag, mode)) => Err(CliError::input_msg(format!(
            "{flag} is a flag of `orient {mode}`: add {mode} or leave {flag} out"
        ))),
        None => Ok(()),
    }
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    refuse_other_modes(&args)?;
    if args.six_dof {
        return six_dof::run(&args);
    }
    if !args.aero {
        for (flag, v) in [
            ("--altitude", &args.altitude),
            ("--airspeed", &args.airspeed),
            ("--elevator", &args.elevator),
            ("--aileron", &args.aileron),
            ("--rudder", &args.rudder),
            ("--wind", &args.wind),
        ] {
            if v.is_some() {
                return Err(CliError::input_msg(format!(
                    "{flag} applies to --six-dof{} only",
                    if flag == "--wind" { "" } else { " or --aero" }
                )));
            }
        }
    }
    // 1. Flags and file → validated configuration.
    let (cfg, vehicle_name) = rotation_config(&args)?;
    // 2. Run, streaming the history.
    let (result, trace) = run_rotation(&args, &cfg)?;
    // 3. Report.
    let warnings = result.warnings();
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    if let (Some(mut tr), Some(path)) = (trace, &args.plot.plot) {
        tr.finish();
        plot::note_stride(&tr);
        let mode = match &cfg.torque {
            TorqueSchedule::Constant(v) if v.norm() == 0.0 => "torque-free".to_string(),
            TorqueSchedule::Constant(_) => "constant torque".to_string(),
            TorqueSchedule::Table(_) => "torque table".to_string(),
            TorqueSchedule::Aero(_) => "aerodynamic moments".to_string(),
        };
        let title = format!(
            "orient: {}, {mode}",
            vehicle_name.as_deref().unwrap_or("--inertia")
        );
        write_plot_atomic(&plot::attitude_figure(&title, &tr), path)?;
    }
    let text = match args.output.format {
        Format::Table => render_table(&args, &cfg, vehicle_name.as_deref(), &result, &warnings),
        Format::Json => {
            let report = OrientReport {
                version: env!("CARGO_PKG_VERSION"),
                mode: "rotation",
                vehicle: vehicle_name.clone(),
                vehicle_file: args.vehicle.as_ref().map(|p| p.display().to_string()),
                body: OrientBody::Rotation(Box::new(RotationReport::new(
                    &cfg,
                    &result,
                    args.torque_file.as_ref().map(|p| p.display().to_string()),
                ))),
                warnings,
            };
            json_text(&report)?
        }
        Format::Csv => render_csv(&result),
    };
    print_summary(&text)
}

/// Write a figure as SVG through `report::output::write_atomic` (temporary file, renamed on
/// success).
fn write_plot_atomic(figure: &Figure, path: &Path) -> Result<(), CliError> {
    let svg = figure.to_svg().map_err(CliError::numerical)?;
    crate::report::output::write_atomic(path, svg.as_bytes())
        .map_err(|e| CliError::io(&format!("writing the plot `{}`", path.display()), e))
}

/// The report as the JSON of `report::output::to_json`, newline-terminated.
fn json_text(report: &OrientReport) -> Result<String, CliError> {
    let mut s = crate::report::output::to_json("orient", report)
        .map_err(|e| CliError::numerical(format!("serialising the report: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// Write the summary to stdout.
fn print_summary(text: &str) -> Result<Outcome, CliError> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|_| stdout.flush())
        .map_err(|e| CliError::io("writing the summary", e))?;
    Ok(Outcome::Success)
}

/// The inertia tensor, the vehicle's name and the vehicle (when one was read).
type Inertia = (Matrix3<f64>, Option<String>, Option<crate::model::Aircraft>);

/// The inertia tensor (from --inertia or the vehicle) and the vehicle's name, if any.
fn rotation_inertia(args: &Args) -> Result<Inertia, CliError> {
    match (&args.inertia, &args.vehicle) {
        (Some(text), p) => {
            let j = parse_inertia(text)?;
            if let Some(p) = p {
                eprintln!(
                    "note: --inertia replaces the inertia tensor of `{}`",
                    p.display()
                );
            }
            Ok((j, p.as_ref().map(|p| p.display().to_string()), None))
        }
        (None, Some(path)) => {
            let ac = crate::input::vehicle::load_aircraft(path).map_err(CliError::input)?;
            Ok((ac.mass.inertia_body_kg_m2, Some(ac.name.clone()), Some(ac)))
        }
        (None, None) => Err(CliError::input_msg(
            "give a vehicle file or --inertia \"Ixx,Iyy,Izz,Ixz kg*m^2\"",
        )),
    }
}

/// --duration and --dt: positive, at most 1e8 output rows.
fn duration_and_dt(args: &Args) -> Result<(f64, f64), CliError> {
    let duration_s =
        parse_expect(&args.duration, Dim::TIME).map_err(|e| unit_err("--duration", e))?;
    let dt_s = parse_expect(&args.dt, Dim::TIME).map_err(|e| unit_err("--dt", e))?;
    if !(duration_s > 0.0 && duration_s.is_finite()) {
        return Err(CliError::input_msg(format!(
            "--duration must be positive (got {duration_s} s)"
        )));
    }
    if !(dt_s > 0.0 && dt_s.is_finite()) {
        return Err(CliError::input_msg(format!(
            "--dt must be positive (got {dt_s} s)"
        )));
    }
    if duration_s / dt_s > 1e8 {
        return Err(CliError::input_msg(format!(
            "--dt {dt_s} s over --duration {duration_s} s gives more than 1e8 output rows; use a larger --dt"
        )));
    }
    Ok((duration_s, dt_s))
}

/// --rtol and --atol: in [1e-14, 1), as on every command.
fn tolerances(args: &Args) -> Result<Tolerances, CliError> {
    super::common::integrator_tolerance("rtol", args.rtol)?;
    super::common::integrator_tolerance("atol", args.atol)?;
    Ok(Tolerances {
        rtol: args.rtol,
        atol: args.atol,
        // The bound on the work: a nominal run takes hundreds of steps (the 747's 600 s
        // flight 280); one that needs 200,000 is stiff beyond the model (a 1e6 m fin's
        // rate damping), and is a numerical failure, not a run of minutes.
        max_steps: 200_000,
        ..Default::default()
    })
}

/// The validated rotational run of the flags and the vehicle file.
fn rotation_config(args: &Args) -> Result<(OrientConfig, Option<String>), CliError> {
    let (inertia, vehicle_name, aircraft) = rotation_inertia(args)?;
    let interp = match args.torque_interp {
        InterpArg::Linear => TorqueInterp::Linear,
        InterpArg::Step => TorqueInterp::Step,
    };
    let torque = match (&args.torque, &args.torque_file) {
        _ if args.aero => {
            let ac = aircraft
                .as_ref()
                .ok_or_else(|| CliError::input_msg("--aero needs a vehicle file"))?;
            TorqueSchedule::Aero(Box::new(aero_moments(args, ac)?))
        }
        (Some(text), _) => {
            let v = parse_list(text, Dim::TORQUE, 3).map_err(|e| unit_err("--torque", e))?;
            TorqueSchedule::Constant(Vector3::new(v[0], v[1], v[2]))
        }
        (None, Some(path)) => TorqueSchedule::Table(read_torque_file(path, interp)?),
        (None, None) => TorqueSchedule::Constant(Vector3::zeros()),
    };
    let rates =
        parse_list(&args.rates, Dim::ANGULAR_RATE, 3).map_err(|e| unit_err("--rates", e))?;
    let att = parse_list(&args.attitude, Dim::ANGLE, 3).map_err(|e| unit_err("--attitude", e))?;
    let (duration_s, dt_s) = duration_and_dt(args)?;
    let cfg = OrientConfig {
        inertia_kg_m2: inertia,
        rates_rad_s: Vector3::new(rates[0], rates[1], rates[2]),
        attitude_rad: Vector3::new(att[0], att[1], att[2]),
        torque,
        duration_s,
        output_dt_s: dt_s,
        tolerances: tolerances(args)?,
    };
    Ok((cfg, vehicle_name))
}

/// An orient error as the CLI's (exit 2 for input, numerical otherwise).
fn orient_err(e: OrientError) -> CliError {
    match e {
        OrientError::Input(m) => CliError::input_msg(m),
        OrientError::Numerical(e) => CliError::numerical(e),
        OrientError::Numerical6(m) => CliError::numerical(m),
    }
}

/// Integrate the rotational run, streaming the history to `-o` (renamed into place on
/// success) and keeping the plot's samples.
fn run_rotation(
    args: &Args,
    cfg: &OrientConfig,
) -> Result<(OrientResult, Option<plot::Trace>), CliError> {
    let mut history = match &args.output.output {
        Some(path) => {
            let f = AtomicFile::create(path)
                .map_err(|e| CliError::io(&format!("cannot create `{}`", path.display()), e))?;
            let mut h = History {
                out: f,
                error: None,
            };
            if let Err(e) = writeln!(h.out, "{HISTORY_HEADER}") {
                h.error = Some(e);
            }
            Some(h)
        }
        None => None,
    };
    let mut trace = args
        .plot
        .plot
        .as_ref()
        .map(|_| plot::Trace::new(6, (cfg.duration_s / cfg.output_dt_s).ceil() as u64 + 2));
    let result = simulate(cfg, &mut |s| {
        if let Some(h) = history.as_mut() {
            h.row(s)
        }
        if let Some(tr) = trace.as_mut() {
            tr.push(s.t_s, &sample_values_deg(s));
        }
    })
    .map_err(orient_err)?;
    if let Some(h) = history {
        let dest = h.out.dest().display().to_string();
        let r = match h.error {
            Some(e) => Err(e),
            None => h.out.commit(),
        };
        r.map_err(|e| CliError::io(&format!("writing `{dest}`"), e))?;
    }
    Ok((result, trace))
}

const NAMES: [&str; 6] = ROTATION_NAMES;

fn sample_values_deg(s: &Sample) -> [f64; 6] {
    let w = s.rates_rad_s.map(f64::to_degrees);
    let e = s.euler_rad.map(f64::to_degrees);
    [w.x, w.y, w.z, e.x, e.y, e.z]
}

/// A time for people: 9 decimals, trailing zeros dropped (0.30000000000000004 → 0.3).
fn short(t: f64) -> String {
    let s = format!("{t:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn opt(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "n/a (zero at t = 0)".to_string(), |x| num(x, sig))
}

/// The torque line(s) of the table summary.
fn torque_text(args: &Args, cfg: &OrientConfig) -> String {
    match &cfg.torque {
        TorqueSchedule::Constant(v) => format!(
            "constant L, M, N = {}, {}, {} N·m",
            num(v.x, 9),
            num(v.y, 9),
            num(v.z, 9)
        ),
        TorqueSchedule::Aero(a) => {
            let mut text = format!(
                "aerodynamic (--aero): alpha {} deg, beta {} deg, V {} m/s, rho {} kg/m^3, elevator {} deg, aileron {} deg, rudder {} deg",
                num(a.air.alpha_rad.to_degrees(), 6),
                num(a.air.beta_rad.to_degrees(), 6),
                num(a.air.airspeed_m_s, 6),
                num(a.air.density_kg_m3, 6),
                num(a.controls.elevator_rad.to_degrees(), 6),
                num(a.controls.aileron_rad.to_degrees(), 6),
                num(a.controls.rudder_rad.to_degrees(), 6),
            );
            if let Some(b) = aero_balance(a, &cfg.rates_rad_s) {
                text.push_str(&format!(
                    "\nbalance at t = 0: lift_n {}  drag_n {}  side_force_n {}  l_n_m {}  m_n_m {}  n_n_m {}",
                    num(b.lift_n, 9), num(b.drag_n, 9), num(b.side_force_n, 9), num(b.l_n_m, 9), num(b.m_n_m, 9), num(b.n_n_m, 9)
                ));
            }
            if let Some(p) = parts_table(a, &cfg.rates_rad_s) {
                text.push_str("\n\n");
                text.push_str(p.trim_end());
            }
            text
        }
        TorqueSchedule::Table(t) => format!(
            "table `{}`, {} rows, {:?} interpolation",
            args.torque_file
                .as_deref()
                .map(Path::display)
                .map(|d| d.to_string())
                .unwrap_or_default(),
            t.times_s().len(),
            t.interp()
        ),
    }
}

fn render_table(
    args: &Args,
    cfg: &OrientConfig,
    vehicle: Option<&str>,
    r: &OrientResult,
    warnings: &[String],
) -> String {
    let mut out = String::new();
    let j = cfg.inertia_kg_m2;
    out.push_str(&format!(
        "orient: {}\n",
        vehicle.unwrap_or("inertia from --inertia")
    ));
    out.push_str(&format!(
        "inertia_kg_m2: Ixx {} Iyy {} Izz {} Ixy {} Ixz {} Iyz {}\n",
        num(j[(0, 0)], 9),
        num(j[(1, 1)], 9),
        num(j[(2, 2)], 9),
        num(-j[(0, 1)], 9),
        num(-j[(0, 2)], 9),
        num(-j[(1, 2)], 9)
    ));
    let torque = torque_text(args, cfg);
    out.push_str(&format!(
        "torque: {torque}\nduration_s {}  output dt_s {}  rtol {:e}  atol {:e}\n\n",
        cfg.duration_s, cfg.output_dt_s, cfg.tolerances.rtol, cfg.tolerances.atol
    ));

    let mut t = Table::new([
        "quantity", "initial", "final", "min", "t_min_s", "max", "t_max_s",
    ])
    .with_title(format!(
        "Rates and 3-2-1 Euler angles (final at t = {} s; extremes over the output samples)",
        short(r.last.t_s)
    ));
    let v0 = sample_values_deg(&r.initial);
    let v1 = sample_values_deg(&r.last);
    for (k, name) in NAMES.iter().enumerate() {
        let e = &r.extremes[k];
        t.push([
            name.to_string(),
            num(v0[k], 9),
            num(v1[k], 9),
            num(e.min.to_degrees(), 9),
            short(e.t_min_s),
            num(e.max.to_degrees(), 9),
            short(e.t_max_s),
        ]);
    }
    out.push_str(&t.render());
    out.push('\n');

    let mut inv = Table::new(["quantity", "initial", "final", "max_drift_rel"]).with_title(
        "Invariants (conserved when no torque acts; drift = max |x(t) − x(0)| / |x(0)|)",
    );
    inv.push([
        "kinetic_energy_j".to_string(),
        num(r.initial.kinetic_energy_j, 12),
        num(r.last.kinetic_energy_j, 12),
        opt(r.energy_drift_rel, 3),
    ]);
    inv.push([
        "h_inertial_kg_m2_s".to_string(),
        num(r.initial.h_inertial_kg_m2_s.norm(), 12),
        num(r.last.h_inertial_kg_m2_s.norm(), 12),
        opt(r.momentum_drift_rel, 3),
    ]);
    out.push_str(&inv.render());
    out.push('\n');

    let mut s = Table::new(["quantity", "value"]).with_title("Solver (Dormand–Prince 5(4))");
    s.push(["accepted_steps".to_string(), r.stats.accepted.to_string()]);
    s.push(["rejected_steps".to_string(), r.stats.rejected.to_string()]);
    s.push(["rhs_evaluations".to_string(), r.stats.rhs_evals.to_string()]);
    s.push(["phases".to_string(), r.phases.to_string()]);
    s.push(["output_samples".to_string(), r.samples.to_string()]);
    s.push([
        "quaternion_norm_error".to_string(),
        num(r.quaternion_norm_error, 3),
    ]);
    out.push_str(&s.render());
    if !warnings.is_empty() {
        out.push_str("\nWarnings\n");
        for w in warnings {
            out.push_str(&format!("- {w}\n"));
        }
    }
    out
}

fn render_csv(r: &OrientResult) -> String {
    let mut head: Vec<String> = vec!["t_final_s".into()];
    let mut row: Vec<String> = vec![r.last.t_s.to_string()];
    let v1 = sample_values_deg(&r.last);
    for (k, name) in NAMES.iter().enumerate() {
        let (q, unit) = name.split_once('_').unwrap_or((name, ""));
        head.push(format!("{q}_final_{unit}"));
        row.push(v1[k].to_string());
    }
    for (k, name) in NAMES.iter().enumerate() {
        let (q, unit) = name.split_once('_').unwrap_or((name, ""));
        let e = &r.extremes[k];
        head.push(format!("{q}_min_{unit}"));
        row.push(e.min.to_degrees().to_string());
        head.push(format!("{q}_max_{unit}"));
        row.push(e.max.to_degrees().to_string());
    }
    let o = |v: Option<f64>| v.map_or_else(String::new, |x| x.to_string());
    for (h, v) in [
        (
            "kinetic_energy_final_j",
            r.last.kinetic_energy_j.to_string(),
        ),
        ("energy_drift_rel", o(r.energy_drift_rel)),
        (
            "h_inertial_final_kg_m2_s",
            r.last.h_inertial_kg_m2_s.norm().to_string(),
        ),
        ("momentum_drift_rel", o(r.momentum_drift_rel)),
        ("accepted_steps", r.stats.accepted.to_string()),
        ("rejected_steps", r.stats.rejected.to_string()),
        ("rhs_evaluations", r.stats.rhs_evals.to_string()),
    ] {
        head.push(h.into());
        row.push(v);
    }
    format!("{}\n{}\n", head.join(","), row.join(","))
}

/// `orient --six-dof`.
mod six_dof {
    use super::*;
    use crate::analysis::orient::{
        simulate_six_dof_in_air, turn_heading, SixDofConfig, SixDofResult, SixDofSample,
    };
    use crate::analysis::orient_report::{
        EarthSampleReport, SixDofInputs, SixDofReport, SixDofSampleReport,
    };
    use crate::analysis::round_earth::{
        earth_eom, simulate_earth, trim_earth, EarthFlightConfig, EarthSample, EarthTrimRequest,
    };
    use crate::analysis::trim::{TrimCondition, TrimError, TrimRequest, TrimResult, Trimmer};
    use crate::model::{Aircraft, AirspeedSpec};
    use crate::physics::atmosphere;
    use crate::physics::earth::{Earth, Geodetic};
    use crate::physics::eom::Eom;
    use crate::physics::turbulence::{
        mil_f_8785c_params, DiscreteGust, Disturbance, Severity, TurbulenceAxes, TurbulenceField,
        TurbulenceForm, TurbulenceSpec,
    };
    use crate::physics::wind::WindProfile;

    /// Columns added to the history on a round Earth.
    const GEODETIC_COLUMNS: &str = "lat_deg,lon_deg";

    /// `--earth` (with `--no-earth-rotation`): `None` for the flat Earth.
    fn earth_model(args: &Args) -> Result<Option<Earth>, CliError> {
        let e = match args.earth {
            EarthArg::Flat => {
                for (flag, given) in [
                    ("--no-earth-rotation", args.no_earth_rotation),
                    ("--latitude", args.latitude.is_some()),
                    ("--longitude", args.longitude.is_some()),
                ] {
                    if given {
                        return Err(CliError::input_msg(format!(
                            "{flag} applies to a round Earth: add --earth sphere or --earth wgs84"
                        )));
                    }
                }
                return Ok(None);
            }
            EarthArg::Sphere => Earth::SPHERE,
            EarthArg::Wgs84 => Earth::WGS84,
        };
        Ok(Some(if args.no_earth_rotation {
            Earth {
                rotation_rad_s: 0.0,
                ..e
            }
        } else {
            e
        }))
    }

    /// An angle flag, else the vehicle file's value.
    fn angle_or(flag: &str, v: &Option<String>, default: f64) -> Result<f64, CliError> {
        match v {
            Some(t) => parse_expect(t, Dim::ANGLE).map_err(|e| unit_err(flag, e)),
            None => Ok(default),
        }
    }

    fn heading(args: &Args, ac: &Aircraft) -> Result<f64, CliError> {
        let h = angle_or("--heading", &args.heading, ac.condition.heading_rad)?;
        if !(h.abs() <= std::f64::consts::TAU) {
            return Err(CliError::input_msg(format!(
                "--heading: {} deg is outside [-360, 360] deg",
                h.to_degrees()
            )));
        }
        Ok(h)
    }

    /// The start point: latitude/longitude from the flags or [condition], at `altitude_m`
    /// (the trim's geometric altitude, taken as the height above the ellipsoid).
    fn start_position(args: &Args, ac: &Aircraft, altitude_m: f64) -> Result<Geodetic, CliError> {
        let lat = angle_or("--latitude", &args.latitude, ac.condition.latitude_rad)?;
        let lon = angle_or("--longitude", &args.longitude, ac.condition.longitude_rad)?;
        if !(lat.abs() <= std::f64::consts::FRAC_PI_2) {
            return Err(CliError::input_msg(format!(
                "--latitude: {} deg is outside [-90, 90] deg",
                lat.to_degrees()
            )));
        }
        if !(lon.abs() <= std::f64::consts::TAU) {
            return Err(CliError::input_msg(format!(
                "--longitude: {} deg is outside [-360, 360] deg",
                lon.to_degrees()
            )));
        }
        Ok(Geodetic {
            latitude_rad: lat,
            longitude_rad: lon,
            altitude_m,
        })
    }

    /// `--gust AXIS,AMPLITUDE,LENGTH,START`.
    fn parse_gust(text: &str, airspeed_m_s: f64) -> Result<DiscreteGust, CliError> {
        let bad = |m: String| {
            CliError::input_msg(format!(
                "--gust `{text}`: {m}; expected AXIS,AMPLITUDE,LENGTH,START, e.g. \"w,5 m/s,100 m,2 s\""
            ))
        };
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 4 {
            return Err(bad(format!("{} fields", parts.len())));
        }
        let axis = match parts[0] {
            "u" => 0,
            "v" => 1,
            "w" => 2,
            a => return Err(bad(format!("axis `{a}` is not u, v or w"))),
        };
        let q = |k: usize, dim: Dim| parse_expect(parts[k], dim).map_err(|e| bad(e.to_string()));
        let g = DiscreteGust {
            axis,
            amplitude_m_s: q(1, Dim::VELOCITY)?,
            length_m: q(2, Dim::LENGTH)?,
            start_s: q(3, Dim::TIME)?,
            airspeed_m_s,
        };
        g.validate().map_err(bad)?;
        Ok(g)
    }

    /// `--wind "SPEED from DIRECTION"` (a constant wind: the speed and the azimuth it blows
    /// from, e.g. "10 m/s from 270 deg"), else the vehicle's `[condition] wind`.
    pub(super) fn wind(args: &Args, ac: &Aircraft) -> Result<WindProfile, CliError> {
        let Some(text) = &args.wind else {
            return Ok(ac.wind.clone());
        };
        let bad = |m: String| {
            CliError::input_msg(format!(
                "--wind `{text}`: {m}; expected SPEED from DIRECTION, e.g. \"10 m/s from 270 deg\" (the azimuth it blows from); a profile goes in the vehicle file's [condition.wind]"
            ))
        };
        let (sp, dir) = text
            .split_once(" from ")
            .ok_or_else(|| bad("no ` from `".into()))?;
        let speed = parse_expect(sp.trim(), Dim::VELOCITY).map_err(|e| bad(e.to_string()))?;
        let from = parse_expect(dir.trim(), Dim::ANGLE).map_err(|e| bad(e.to_string()))?;
        if !(speed.is_finite() && (0.0..=100.0).contains(&speed)) {
            return Err(bad(format!("speed {speed} m/s is outside 0 … 100 m/s")));
        }
        if !(from.is_finite() && from.abs() <= std::f64::consts::TAU) {
            return Err(bad(format!(
                "direction {} deg is outside ±360 deg",
                from.to_degrees()
            )));
        }
        Ok(WindProfile::constant(speed, from))
    }

    /// `--turbulence`: the record for the run.
    fn turbulence(
        args: &Args,
        ac: &Aircraft,
        sev: TurbulenceArg,
        h_m: f64,
        cond: &TrimCondition,
    ) -> Result<TurbulenceField, CliError> {
        let form = match args.turbulence_model.unwrap_or(TurbulenceModelArg::Dryden) {
            TurbulenceModelArg::Dryden => TurbulenceForm::Dryden,
            TurbulenceModelArg::Vonkarman => TurbulenceForm::VonKarman,
        };
        let severity = match sev {
            TurbulenceArg::Light => Severity::Light,
            TurbulenceArg::Moderate => Severity::Moderate,
            TurbulenceArg::Severe => Severity::Severe,
        };
        let params = mil_f_8785c_params(form, severity, h_m);
        let spec = TurbulenceSpec {
            form,
            params,
            airspeed_m_s: cond.airspeed_m_s,
            span_m: ac.reference.span_m,
            axes: if params.low_altitude {
                TurbulenceAxes::Level {
                    heading_rad: heading(args, ac)?,
                }
            } else {
                TurbulenceAxes::Body
            },
            seed: args.seed.unwrap_or(1),
        };
        let (duration_s, _) = duration_and_dt(args)?;
        TurbulenceField::generate(&spec, duration_s)
            .map_err(|m| CliError::input_msg(format!("--turbulence: {m}")))
    }

    /// `--wind` (or the file's), `--turbulence` and `--gust`: the air's motion for the run
    /// (`None`: still air).
    fn disturbance(
        args: &Args,
        ac: &Aircraft,
        trim: &TrimResult,
        cond: &TrimCondition,
    ) -> Result<Option<Disturbance>, CliError> {
        let mut d = Disturbance::default();
        let w = wind(args, ac)?;
        if !w.is_calm() {
            d.wind = Some(w);
        }
        if let Some(sev) = args.turbulence {
            d.turbulence = Some(turbulence(args, ac, sev, -trim.state[12], cond)?);
        }
        if let Some(g) = &args.gust {
            d.gust = Some(parse_gust(g, cond.airspeed_m_s)?);
        }
        Ok((!d.is_empty()).then_some(d))
    }

    /// The trim condition of the flags or [condition].
    fn trim_condition(args: &Args, ac: &Aircraft) -> Result<TrimCondition, CliError> {
        let dt_k = ac.condition.temperature_offset_k;
        let altitude_m = match &args.altitude {
            Some(t) => crate::cli::common::checked_flag(
                "altitude",
                t,
                crate::input::vehicle::Checked::Altitude,
            )?,
            None => ac.condition.altitude_m,
        };
        let atm = atmosphere::us1976(altitude_m, dt_k)
            .map_err(|e| CliError::input_msg(format!("altitude {altitude_m} m: {e}")))?;
        let airspeed_m_s = match &args.airspeed {
            Some(t) => crate::cli::common::checked_flag(
                "airspeed",
                t,
                crate::input::vehicle::Checked::TrueAirspeed,
            )?,
            None => match ac.condition.airspeed {
                AirspeedSpec::Tas(v) => v,
                AirspeedSpec::Eas(v) => v * (atmosphere::RHO0_KG_M3 / atm.density_kg_m3).sqrt(),
                AirspeedSpec::Mach(m) => m * atm.speed_of_sound_m_s,
            },
        };
        Ok(TrimCondition {
            request: TrimRequest::Level,
            airspeed_m_s,
            altitude_m,
            temperature_offset_k: dt_k,
        })
    }

    fn trim_err(e: TrimError) -> CliError {
        match e {
            TrimError::BadInput(m) => CliError::input_msg(format!("trim: {m}")),
            TrimError::Infeasible { reason, .. } => {
                CliError::infeasible(format!("no level trim for the initial state: {reason}"))
            }
            TrimError::Numerical(m) => CliError::numerical(format!("trim: {m}")),
        }
    }

    /// Everything a 6-DOF run needs, from the flags and the vehicle file.
    struct Setup {
        ac: Aircraft,
        cond: TrimCondition,
        trim: TrimResult,
        /// The flat-Earth run (its x0 is replaced on a round Earth).
        cfg: SixDofConfig,
        earth: Option<Earth>,
        disturbance: Option<Disturbance>,
    }

    fn setup(args: &Args) -> Result<Setup, CliError> {
        let path = args
            .vehicle
            .as_ref()
            .ok_or_else(|| CliError::input_msg("--six-dof needs a vehicle file"))?;
        let ac = crate::input::vehicle::load_aircraft(path).map_err(CliError::input)?;
        let (duration_s, dt_s) = duration_and_dt(args)?;
        let cond = trim_condition(args, &ac)?;
        let trim = Trimmer::new(&ac)
            .map_err(trim_err)?
            .trim(&cond, None)
            .map_err(trim_err)?;
        let mut controls = trim.controls;
        controls.elevator_rad += angle_flag("--elevator", &args.elevator)?;
        controls.aileron_rad += angle_flag("--aileron", &args.aileron)?;
        controls.rudder_rad += angle_flag("--rudder", &args.rudder)?;
        crate::cli::common::check_deflections(
            &ac,
            [
                controls.elevator_rad,
                controls.aileron_rad,
                controls.rudder_rad,
            ],
            "the trim plus --elevator/--aileron/--rudder",
        )?;
        let schedule = match &args.control_file {
            Some(p) => Some(read_control_file(p, &ac, trim.controls.flap_rad)?),
            None => None,
        };
        let disturbance = disturbance(args, &ac, &trim, &cond)?;
        // The trim flies north in still air; --heading turns it, and the start's wind is
        // added to the Earth-relative velocity (the trim is relative to the air).
        let h = heading(args, &ac)?;
        let mut x0 = if h == 0.0 {
            trim.state
        } else {
            turn_heading(&trim.state, h)
        };
        if let Some(w) = disturbance.as_ref().and_then(|d| d.wind.as_ref()) {
            let q = nalgebra::Vector4::new(x0[6], x0[7], x0[8], x0[9]);
            let vw = crate::physics::rigid_body::dcm_body_from_ned(&q) * w.wind_ned_m_s(-x0[12]);
            for k in 0..3 {
                x0[k] += vw[k];
            }
        }
        let cfg = SixDofConfig {
            x0,
            controls,
            schedule,
            temperature_offset_k: cond.temperature_offset_k,
            duration_s,
            output_dt_s: dt_s,
            tolerances: tolerances(args)?,
        };
        Ok(Setup {
            earth: earth_model(args)?,
            ac,
            cond,
            trim,
            cfg,
            disturbance,
        })
    }

    /// The history CSV (`-o`), written through an [`AtomicFile`].
    struct HistoryOut {
        file: AtomicFile,
        error: Option<std::io::Error>,
    }

    impl HistoryOut {
        fn create(path: &Path, header: &str) -> Result<HistoryOut, CliError> {
            let mut file = AtomicFile::create(path)
                .map_err(|e| CliError::io(&format!("cannot create `{}`", path.display()), e))?;
            let error = writeln!(file, "{header}").err();
            Ok(HistoryOut { file, error })
        }
        fn row(&mut self, s: &SixDofSample, extra: Option<&EarthSample>) {
            if self.error.is_some() {
                return;
            }
            let r = write_row(&mut self.file, s, extra);
            self.error = r.err();
        }
        fn commit(self) -> Result<(), CliError> {
            let dest = self.file.dest().display().to_string();
            match self.error {
                Some(e) => Err(e),
                None => self.file.commit(),
            }
            .map_err(|e| CliError::io(&format!("writing the history `{dest}`"), e))
        }
    }

    /// One history row: every number the shortest decimal that reads back to the same
    /// double (Ryū, U. Adams, PLDI 2018; a fifth of the time of `{}` formatting, which
    /// dominated the CSV of a 100 Hz flight), non-finite values as `NaN`/`inf`.
    fn write_row(
        w: &mut dyn Write,
        s: &SixDofSample,
        extra: Option<&EarthSample>,
    ) -> std::io::Result<()> {
        let v = SixDofSampleReport::new(s).csv_values();
        let geo = extra.map(|e| {
            [
                e.geodetic.latitude_rad.to_degrees(),
                e.geodetic.longitude_rad.to_degrees(),
            ]
        });
        let mut line = String::with_capacity(512);
        let mut buf = ryu::Buffer::new();
        for (k, x) in v.iter().chain(geo.iter().flatten()).enumerate() {
            if k > 0 {
                line.push(',');
            }
            line.push_str(if x.is_finite() {
                buf.format_finite(*x)
            } else {
                buf.format(*x)
            });
        }
        line.push('\n');
        w.write_all(line.as_bytes())
    }

    /// The run's outcome: the summary, and on a round Earth the first and last samples and
    /// the round-Earth trim's iterations.
    struct Flown {
        r: SixDofResult,
        earth: Option<(EarthSample, EarthSample, usize)>,
    }

    /// Fly the set-up run (flat or round Earth), streaming to the history and the plot.
    fn fly(
        args: &Args,
        su: &Setup,
        sink: &mut dyn FnMut(&SixDofSample, Option<&EarthSample>),
    ) -> Result<Flown, CliError> {
        let eom = Eom::new(&su.ac).map_err(CliError::input_msg)?;
        let cfg = &su.cfg;
        let Some(earth) = su.earth else {
            let r =
                simulate_six_dof_in_air(&eom, cfg, su.disturbance.as_ref(), &mut |s| sink(s, None))
                    .map_err(orient_err)?;
            return Ok(Flown { r, earth: None });
        };
        let eeom = earth_eom(&eom, earth).map_err(orient_err)?;
        let req = EarthTrimRequest {
            position: start_position(args, &su.ac, -su.trim.state[12])?,
            airspeed_m_s: su.cond.airspeed_m_s,
            heading_rad: heading(args, &su.ac)?,
            guess_alpha_rad: su.trim.alpha_rad,
            guess_controls: su.trim.controls,
            temperature_offset_k: cfg.temperature_offset_k,
            wind: su.disturbance.as_ref().and_then(|d| d.wind.clone()),
            follow_local_level: false,
        };
        let et = trim_earth(&eeom, &req).map_err(orient_err)?;
        // The increments of --elevator etc. act on the round-Earth trim's controls.
        let mut controls = cfg.controls;
        controls.elevator_rad += et.controls.elevator_rad - su.trim.controls.elevator_rad;
        controls.throttle = et.controls.throttle;
        let ecfg = EarthFlightConfig {
            initial: et.initial,
            controls,
            schedule: cfg.schedule.clone(),
            temperature_offset_k: cfg.temperature_offset_k,
            duration_s: cfg.duration_s,
            output_dt_s: cfg.output_dt_s,
            tolerances: cfg.tolerances,
            disturbance: su.disturbance.clone(),
        };
        let mut ends: Option<(EarthSample, EarthSample)> = None;
        let r = simulate_earth(&eeom, &ecfg, &mut |s| {
            sink(&s.six, Some(s));
            match &mut ends {
                Some((_, last)) => *last = *s,
                None => ends = Some((*s, *s)),
            }
        })
        .map_err(orient_err)?;
        Ok(Flown {
            r,
            earth: ends.map(|(a, b)| (a, b, et.iterations)),
        })
    }

    pub fn run(args: &Args) -> Result<Outcome, CliError> {
        let su = setup(args)?;
        let header = match su.earth {
            Some(_) => format!("{},{GEODETIC_COLUMNS}", SixDofSampleReport::CSV_HEADER),
            None => SixDofSampleReport::CSV_HEADER.to_string(),
        };
        let mut out = match &args.output.output {
            Some(p) => Some(HistoryOut::create(p, &header)?),
            None => None,
        };
        let (duration_s, dt_s) = (su.cfg.duration_s, su.cfg.output_dt_s);
        let mut trace =
            args.plot.plot.as_ref().map(|_| {
                plot::Trace::new(plot::SIX_DOF_COLS, (duration_s / dt_s).ceil() as u64 + 2)
            });
        let flown = fly(args, &su, &mut |s, e| {
            if let Some(h) = out.as_mut() {
                h.row(s, e);
            }
            if let Some(tr) = trace.as_mut() {
                tr.push(s.t_s, &plot::six_dof_values(s));
            }
        })?;
        if let Some(h) = out {
            h.commit()?;
        }
        let warnings = warnings(&flown.r);
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        if let (Some(mut tr), Some(p)) = (trace, &args.plot.plot) {
            tr.finish();
            plot::note_stride(&tr);
            let title = format!("orient --six-dof: {}", su.ac.name);
            write_plot_atomic(&plot::six_dof_figure(&title, &tr), p)?;
        }
        let text = match args.output.format {
            Format::Json => json_text(&report(args, &su, &flown, warnings))?,
            Format::Csv => csv(&header, &flown)?,
            Format::Table => table(args, &su, &flown, &warnings),
        };
        print_summary(&text)
    }

    fn warnings(r: &SixDofResult) -> Vec<String> {
        let mut warnings = Vec::new();
        if let Some(t) = r.ground_contact_s {
            warnings.push(format!(
                "ground contact at t = {t} s: the run stopped there"
            ));
        }
        if let Some((t, n)) = r.gimbal_lock {
            warnings.push(format!("|theta| came within 1 deg of 90 deg first at t = {t:.3} s ({n} samples): phi and psi are ill-defined there"));
        }
        warnings
    }

    /// `--format csv`: the history's first and last rows.
    fn csv(header: &str, f: &Flown) -> Result<String, CliError> {
        let mut buf = Vec::new();
        writeln!(buf, "{header}")
            .and_then(|_| write_row(&mut buf, &f.r.initial, f.earth.as_ref().map(|e| &e.0)))
            .and_then(|_| write_row(&mut buf, &f.r.last, f.earth.as_ref().map(|e| &e.1)))
            .map_err(|e| CliError::io("formatting the summary", e))?;
        Ok(String::from_utf8_lossy(&buf).into_owned())
    }

    /// The typed report of the run.
    fn report(args: &Args, su: &Setup, f: &Flown, warnings: Vec<String>) -> OrientReport {
        let d = f64::to_degrees;
        let (cond, trim, cfg) = (&su.cond, &su.trim, &su.cfg);
        let earth_model = match su.earth {
            None => "flat".to_string(),
            Some(e) => {
                let name = if e.flattening > 0.0 {
                    "wgs84"
                } else {
                    "sphere"
                };
                if e.rotation_rad_s == 0.0 {
                    format!("{name} (not rotating)")
                } else {
                    name.to_string()
                }
            }
        };
        let wind_rows = su
            .disturbance
            .as_ref()
            .and_then(|d| d.wind.as_ref())
            .map_or_else(Vec::new, |w| {
                w.rows()
                    .iter()
                    .map(|r| [r.altitude_m, r.speed_m_s, d(r.from_rad)])
                    .collect()
            });
        let mut inputs = SixDofInputs {
            altitude_m: cond.altitude_m,
            airspeed_m_s: cond.airspeed_m_s,
            temperature_offset_k: cond.temperature_offset_k,
            trim_alpha_deg: d(trim.alpha_rad),
            trim_theta_deg: d(trim.theta_rad),
            elevator_deg: 0.0,
            aileron_deg: 0.0,
            rudder_deg: 0.0,
            throttle: 0.0,
            duration_s: cfg.duration_s,
            output_dt_s: cfg.output_dt_s,
            rtol: cfg.tolerances.rtol,
            atol: cfg.tolerances.atol,
            trim_elevator_deg: d(trim.controls.elevator_rad),
            trim_aileron_deg: d(trim.controls.aileron_rad),
            trim_rudder_deg: d(trim.controls.rudder_rad),
            trim_throttle: trim.controls.throttle,
            control_file: args.control_file.as_ref().map(|p| p.display().to_string()),
            control_rows: cfg.schedule.as_ref().map(|s| s.rows()),
            controls_mode: if cfg.schedule.is_some() {
                "schedule (absolute, replaces the trim controls)"
            } else {
                "trim plus fixed increments"
            },
            earth_model,
            wind_rows,
        };
        inputs.set_controls(&f.r.initial.controls);
        let earth = f.earth.as_ref().map(|(a, b, n)| (a, b, *n));
        OrientReport {
            version: env!("CARGO_PKG_VERSION"),
            mode: "six-dof",
            vehicle: Some(su.ac.name.clone()),
            vehicle_file: args.vehicle.as_ref().map(|p| p.display().to_string()),
            body: OrientBody::SixDof(Box::new(SixDofReport::new(inputs, &f.r, earth))),
            warnings,
        }
    }

    /// The header of the table summary: the trim and the controls.
    fn table_head(args: &Args, su: &Setup, f: &Flown) -> String {
        let d = f64::to_degrees;
        let (cond, trim) = (&su.cond, &su.trim);
        let c = &f.r.initial.controls;
        let name = &su.ac.name;
        let mut out = format!(
            "orient --six-dof: {name}\ninitial state: level trim at {} m, {} m/s TAS: alpha {} deg, theta {} deg",
            num(cond.altitude_m, 9),
            num(cond.airspeed_m_s, 9),
            num(d(trim.alpha_rad), 9),
            num(d(trim.theta_rad), 9),
        );
        if let (Some(p), Some(s)) = (&args.control_file, &su.cfg.schedule) {
            let tc = &trim.controls;
            out.push_str(&format!(
                "\ntrim controls: elevator {} deg, aileron {} deg, rudder {} deg, throttle {}\ncontrols: schedule `{}` ({} rows, {} phases; absolute values replacing the trim controls)\n",
                num(d(tc.elevator_rad), 9),
                num(d(tc.aileron_rad), 9),
                num(d(tc.rudder_rad), 9),
                num(tc.throttle, 9),
                p.display(),
                s.rows(),
                f.r.phases,
            ));
        } else {
            out.push_str(&format!(
                ", throttle {}\ncontrols (trim + increments): elevator {} deg, aileron {} deg, rudder {} deg\n",
                num(c.throttle, 9),
                num(d(c.elevator_rad), 9),
                num(d(c.aileron_rad), 9),
                num(d(c.rudder_rad), 9),
            ));
        }
        if let Some(w) = su.disturbance.as_ref().and_then(|d| d.wind.as_ref()) {
            let (v, from) = w.at(-su.cfg.x0[12]);
            out.push_str(&format!(
                "wind: {} rows; at the start {} m/s from {} deg (the trim is relative to the air)\n",
                w.rows().len(),
                num(v, 6),
                num(d(from), 6)
            ));
        }
        out.push('\n');
        out
    }

    fn table(args: &Args, su: &Setup, f: &Flown, warnings: &[String]) -> String {
        let d = f64::to_degrees;
        let r = &f.r;
        let mut out = table_head(args, su, f);
        let mut t = Table::new([
            "quantity", "initial", "final", "min", "t_min_s", "max", "t_max_s",
        ])
        .with_title(format!(
            "6-DOF flight to t = {} s (extremes over the output samples)",
            short(r.last.t_s)
        ));
        let vals = |s: &SixDofSample| {
            let v = SixDofSampleReport::new(s);
            [
                v.p_deg_s,
                v.q_deg_s,
                v.r_deg_s,
                v.phi_deg,
                v.theta_deg,
                v.psi_deg,
                v.alt_m,
                v.tas_m_s,
            ]
        };
        let (v0, v1) = (vals(&r.initial), vals(&r.last));
        let names = [
            "p_deg_s",
            "q_deg_s",
            "r_deg_s",
            "phi_deg",
            "theta_deg",
            "psi_deg",
            "alt_m",
            "tas_m_s",
        ];
        for (k, n) in names.iter().enumerate() {
            let e = match k {
                6 => r.altitude_m,
                7 => r.airspeed_m_s,
                _ => r.extremes[k],
            };
            let f = if k < 6 { d } else { |x: f64| x };
            t.push([
                n.to_string(),
                num(v0[k], 9),
                num(v1[k], 9),
                num(f(e.min), 9),
                short(e.t_min_s),
                num(f(e.max), 9),
                short(e.t_max_s),
            ]);
        }
        out.push_str(&t.render());
        if let Some((a, b, n)) = &f.earth {
            out.push_str(&earth_table(a, b, *n));
        }
        let mut s = Table::new(["quantity", "value"]).with_title("\nSolver (Dormand–Prince 5(4))");
        s.push(["accepted_steps".to_string(), r.stats.accepted.to_string()]);
        s.push(["rejected_steps".to_string(), r.stats.rejected.to_string()]);
        s.push(["rhs_evaluations".to_string(), r.stats.rhs_evals.to_string()]);
        s.push(["output_samples".to_string(), r.samples.to_string()]);
        out.push_str(&s.render());
        if !warnings.is_empty() {
            out.push_str("\nWarnings\n");
            for w in warnings {
                out.push_str(&format!("- {w}\n"));
            }
        }
        out
    }

    /// The round-Earth start and end: geodetic position, Earth-relative velocity in local
    /// NED, Euler angles relative to local NED, inertial rates, air data.
    fn earth_table(a: &EarthSample, b: &EarthSample, trim_iterations: usize) -> String {
        let (a, b) = (EarthSampleReport::new(a), EarthSampleReport::new(b));
        let mut t = Table::new(["quantity", "initial", "final"]).with_title(format!(
            "\nRound Earth (geodetic; velocity and Euler angles relative to the local NED frame; trimmed on the rotating Earth in {trim_iterations} Newton iterations)"
        ));
        type Row = (&'static str, fn(&EarthSampleReport) -> f64, usize);
        let rows: [Row; 16] = [
            ("latitude_deg", |s| s.latitude_deg, 10),
            ("longitude_deg", |s| s.longitude_deg, 10),
            ("altitude_m", |s| s.altitude_m, 9),
            ("v_north_m_s", |s| s.v_north_m_s, 9),
            ("v_east_m_s", |s| s.v_east_m_s, 9),
            ("v_down_m_s", |s| s.v_down_m_s, 9),
            ("phi_ned_deg", |s| s.phi_deg, 9),
            ("theta_ned_deg", |s| s.theta_deg, 9),
            ("psi_ned_deg", |s| s.psi_deg, 9),
            ("q_inertial_deg_s", |s| s.q_inertial_deg_s, 9),
            ("tas_m_s", |s| s.tas_m_s, 9),
            ("mach", |s| s.mach, 9),
            ("dynamic_pressure_pa", |s| s.dynamic_pressure_pa, 9),
            ("density_kg_m3", |s| s.density_kg_m3, 9),
            ("alpha_deg", |s| s.alpha_deg, 9),
            ("beta_deg", |s| s.beta_deg, 9),
        ];
        for (name, f, sig) in rows {
            t.push([name.to_string(), num(f(&a), sig), num(f(&b), sig)]);
        }
        t.render()
    }
}

/// `--plot`: the samples kept in memory (only when a plot is asked for) and the figures.
mod plot {
    use super::*;

    /// At most this many samples are kept for a plot: beyond it every k-th output sample is
    /// kept (and the last one), far more than the ~1000 px of a time axis can show.
    pub const MAX_PLOT_SAMPLES: u64 = 200_000;

    /// Columns of the output samples kept for the plot, decimated by `stride`.
    pub struct Trace {
        stride: u64,
        seen: u64,
        pub t_s: Vec<f64>,
        pub cols: Vec<Vec<f64>>,
        /// The latest sample not kept (so the run's end is always drawn).
        pending: Option<(f64, Vec<f64>)>,
    }

    impl Trace {
        /// A trace of `n_cols` quantities for a run of about `expected` output samples.
        pub fn new(n_cols: usize, expected: u64) -> Trace {
            let stride = expected.div_ceil(MAX_PLOT_SAMPLES).max(1);
            let cap = (expected / stride + 2).min(MAX_PLOT_SAMPLES + 2) as usize;
            Trace {
                stride,
                seen: 0,
                t_s: Vec::with_capacity(cap),
                cols: (0..n_cols).map(|_| Vec::with_capacity(cap)).collect(),
                pending: None,
            }
        }

        /// Every k-th output sample is kept (k = 1 below [`MAX_PLOT_SAMPLES`]).
        pub fn stride(&self) -> u64 {
            self.stride
        }

        pub fn push(&mut self, t_s: f64, values: &[f64]) {
            let keep = self.seen % self.stride == 0;
            self.seen += 1;
            if keep {
                self.t_s.push(t_s);
                for (c, &v) in self.cols.iter_mut().zip(values) {
                    c.push(v);
                }
                self.pending = None;
            } else {
                match &mut self.pending {
                    Some((t, v)) => {
                        *t = t_s;
                        v.clear();
                        v.extend_from_slice(values);
                    }
                    None => self.pending = Some((t_s, values.to_vec())),
                }
            }
        }

        /// Append the last sample if the decimation skipped it.
        pub fn finish(&mut self) {
            if let Some((t, v)) = self.pending.take() {
                self.t_s.push(t);
                for (c, x) in self.cols.iter_mut().zip(v) {
                    c.push(x);
                }
            }
        }
    }

    /// A wrapping angle (deg, in ±180°) with a NaN inserted wherever it jumps by more than
    /// 180° between samples, so the line breaks at the wrap instead of crossing the panel.
    /// Returns (t, angle, whether it wrapped).
    pub fn break_wraps(t: &[f64], deg: &[f64]) -> (Vec<f64>, Vec<f64>, bool) {
        let mut ts = Vec::with_capacity(t.len() + 8);
        let mut ys = Vec::with_capacity(t.len() + 8);
        let mut wrapped = false;
        for (k, (&tk, &yk)) in t.iter().zip(deg).enumerate() {
            if k > 0 && (yk - deg[k - 1]).abs() > 180.0 {
                ts.push(0.5 * (t[k - 1] + tk));
                ys.push(f64::NAN);
                wrapped = true;
            }
            ts.push(tk);
            ys.push(yk);
        }
        (ts, ys, wrapped)
    }

    /// Panel of the three body rates (deg/s).
    fn rates_panel(t: &[f64], c: &[Vec<f64>]) -> Panel {
        Panel::new()
            .y_label("body rates (deg/s)")
            .line("p", t, &c[0])
            .line("q", t, &c[1])
            .line("r", t, &c[2])
            .legend(Legend::Right)
    }

    /// Panel of the 3-2-1 Euler angles (deg); φ and ψ break at their ±180° wraps, and a
    /// wrapping panel shows the whole −180 … 180° range.
    fn euler_panel(t: &[f64], c: &[Vec<f64>]) -> Panel {
        let (tp, yp, wp) = break_wraps(t, &c[3]);
        let (tt, yt, wt) = break_wraps(t, &c[4]);
        let (ts, ys, ws) = break_wraps(t, &c[5]);
        let p = Panel::new()
            .y_label("3-2-1 Euler angles, body to NED (deg)")
            .line("φ", &tp, &yp)
            .line("θ", &tt, &yt)
            .line("ψ", &ts, &ys)
            .legend(Legend::Right);
        if wp || wt || ws {
            p.y_range(-180.0, 180.0)
        } else {
            p
        }
    }

    /// `orient` (torque, torque table, --aero): body rates and Euler angles against time,
    /// two stacked panels sharing the time axis. Trace columns: p, q, r (deg/s), φ, θ, ψ (deg).
    pub fn attitude_figure(title: &str, tr: &Trace) -> Figure {
        let c = &tr.cols;
        let t = &tr.t_s;
        Figure::new(title)
            .size(900.0, 640.0)
            .share_x()
            .push(rates_panel(t, c))
            .push(euler_panel(t, c).x_label("t (s)"))
    }

    /// Columns of the 6-DOF trace.
    pub const SIX_DOF_COLS: usize = 13;

    /// The 6-DOF trace columns of one sample (see [`six_dof_figure`]).
    pub fn six_dof_values(s: &crate::analysis::orient::SixDofSample) -> [f64; SIX_DOF_COLS] {
        let d = f64::to_degrees;
        let x = &s.x;
        [
            d(x[3]),
            d(x[4]),
            d(x[5]),
            d(s.euler_rad.x),
            d(s.euler_rad.y),
            d(s.euler_rad.z),
            d(s.alpha_rad),
            d(s.beta_rad),
            s.airspeed_m_s,
            s.altitude_m,
            d(s.controls.elevator_rad),
            d(s.controls.aileron_rad),
            d(s.controls.rudder_rad),
        ]
    }

    /// Tell (on stderr) when the plot draws a decimated history.
    pub fn note_stride(tr: &Trace) {
        if tr.stride() > 1 {
            eprintln!(
                "note: --plot draws every {}th output sample ({} of them; -o keeps all)",
                tr.stride(),
                tr.t_s.len()
            );
        }
    }

    /// `orient --six-dof`: two columns sharing the time axis. Left: body rates, Euler
    /// angles, altitude; right: α and β, true airspeed, control deflections. Trace columns:
    /// p, q, r (deg/s), φ, θ, ψ (deg), α, β (deg), V (m/s), h (m), δe, δa, δr (deg).
    pub fn six_dof_figure(title: &str, tr: &Trace) -> Figure {
        let c = &tr.cols;
        let t = &tr.t_s;
        Figure::new(title)
            .size(1100.0, 860.0)
            .columns(2)
            .share_x()
            .push(rates_panel(t, c))
            .push(
                Panel::new()
                    .y_label("α, β (deg)")
                    .line("α", t, &c[6])
                    .line("β", t, &c[7])
                    .legend(Legend::Right),
            )
            .push(euler_panel(t, c))
            .push(
                Panel::new()
                    .y_label("true airspeed (m/s)")
                    .line("V", t, &c[8])
                    .legend(Legend::Right),
            )
            .push(
                Panel::new()
                    .x_label("t (s)")
                    .y_label("altitude (m)")
                    .line("h", t, &c[9])
                    .legend(Legend::Right),
            )
            .push(
                Panel::new()
                    .x_label("t (s)")
                    .y_label("controls (deg)")
                    .line("δe", t, &c[10])
                    .line("δa", t, &c[11])
                    .line("δr", t, &c[12])
                    .legend(Legend::Right),
            )
    }
}

#[cfg(test)]
mod tests {
    use super::plot::*;

    #[test]
    fn wraps_break_the_line() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let psi = [170.0, 179.0, -172.0, -160.0];
        let (ts, ys, wrapped) = break_wraps(&t, &psi);
        assert!(wrapped);
        assert_eq!(ts, [0.0, 1.0, 1.5, 2.0, 3.0]);
        assert!(ys[2].is_nan());
        assert_eq!(ys[3], -172.0);
        let (ts, _, wrapped) = break_wraps(&t, &[0.0, 90.0, 179.0, 10.0]);
        assert!(!wrapped);
        assert_eq!(ts.len(), 4);
    }

    #[test]
    fn trace_decimates_and_keeps_the_end() {
        let n = 3 * MAX_PLOT_SAMPLES + 5;
        let mut tr = Trace::new(2, n);
        for i in 0..n {
            tr.push(i as f64, &[i as f64, -(i as f64)]);
        }
        tr.finish();
        assert_eq!(tr.stride(), 4);
        assert_eq!(tr.t_s[1], 4.0);
        assert_eq!(*tr.t_s.last().unwrap(), (n - 1) as f64);
        assert_eq!(*tr.cols[1].last().unwrap(), -((n - 1) as f64));
        assert_eq!(tr.t_s.len(), tr.cols[0].len());
        // Short runs keep every sample.
        let mut tr = Trace::new(1, 10);
        for i in 0..10 {
            tr.push(i as f64, &[0.0]);
        }
        tr.finish();
        assert_eq!(tr.t_s.len(), 10);
    }

    fn trace(cols: usize) -> Trace {
        let mut tr = Trace::new(cols, 101);
        for i in 0..=100 {
            let t = i as f64 * 0.1;
            let v: Vec<f64> = (0..cols)
                .map(|c| ((c as f64 + 1.0) * t).sin() * 100.0 + 80.0 * c as f64 % 360.0 - 180.0)
                .collect();
            tr.push(t, &v);
        }
        tr.finish();
        tr
    }

    #[test]
    fn figures_have_their_panels() {
        let svg = attitude_figure("t", &trace(6)).to_svg().unwrap();
        assert_eq!(svg.matches("class=\"frame\"").count(), 2);
        assert_eq!(svg.matches("<path class=\"series\"").count(), 6);
        assert!(svg.contains("body rates (deg/s)") && svg.contains(">t (s)<"));
        let svg = six_dof_figure("t", &trace(SIX_DOF_COLS)).to_svg().unwrap();
        assert_eq!(svg.matches("class=\"frame\"").count(), 6);
        assert_eq!(svg.matches("<path class=\"series\"").count(), SIX_DOF_COLS);
        for l in [
            "α, β (deg)",
            "true airspeed (m/s)",
            "altitude (m)",
            "controls (deg)",
        ] {
            assert!(svg.contains(l), "{l}");
        }
    }
}
