//! The computations of the verification cases. Each produces our value(s) with the
//! project's own code from a vehicle or data file compiled into the binary; the reference
//! numbers come from `references.toml`. Computations shared by several cases (one NESC run
//! gives the rates and both invariants) run once per [`Context`].

use super::{Case, CaseReference, Sample, Shape};
use crate::analysis::modes::eigen::Cplx;
use crate::analysis::modes::linearise::{linearise, StepSizes};
use crate::analysis::modes::naming::ModeKind;
use crate::analysis::modes::plant::TrimmedPlant;
use crate::analysis::modes::{analyse, AnalysisOptions};
use crate::analysis::orient::{self, OrientConfig, TorqueSchedule};
use crate::analysis::performance::solve::{brent_min, maximize};
use crate::analysis::performance::{Air, Isa, ParabolicPolar, PerformanceModel};
use crate::analysis::rocket::aero::AeroModel;
use crate::analysis::rocket::flight::{fly, AirModel, Flight, Gravity, RocketModel, Settings};
use crate::analysis::trim::{TrimCondition, TrimRequest, TrimResult, Trimmer};
use crate::input::vehicle::parse_vehicle_with_files;
use crate::integrate::{dopri5_step, rk4, Tolerances};
use crate::model::tables::binding::{InputQuantity, OutputQuantity};
use crate::model::{
    AeroModel as AeroSpec, Aircraft, AirspeedSpec, EngineKind, Propulsion, Vehicle,
};
use crate::physics::atmosphere::{geometric_to_geopotential_m, us1976_geometric};
use crate::units::{FT_M, LBF_N, LB_KG, SLUG_KG};
use nalgebra::{Vector1, Vector3};
use std::cell::OnceCell;
use std::path::Path;

// ---------------------------------------------------------------------------------------
// Compiled-in vehicles and data (paths relative to this file; see tests/fixtures/SOURCES.md
// and aircraft/rockets/SOURCES.md for their origin and licence).

/// NESC check-case 2 brick (NESC `brick_inertia.dml`).
const BRICK_TOML: &str = include_str!("../../tests/fixtures/nesc/brick.toml");
/// NESC Atmos_02 sim_01 body rates, all 301 samples 0–30 s: t_s, p, q, r (deg/s).
const NESC_RATES_CSV: &str = include_str!("../../tests/fixtures/nesc/atmos_02_sim_01_rates.csv");
const B747_TOML: &str = include_str!("../../aircraft/b747.toml");
const BELLA_LUI_TOML: &str = include_str!("../../aircraft/rockets/bella_lui.toml");
const BELLA_LUI_FILES: &[(&str, &[u8])] = &[
    (
        "drag/bella_lui_cd.csv",
        include_bytes!("../../aircraft/rockets/drag/bella_lui_cd.csv"),
    ),
    (
        "motors/AeroTech_K828FJ.eng",
        include_bytes!("../../aircraft/rockets/motors/AeroTech_K828FJ.eng"),
    ),
];
const VACUUM_TOML: &str = include_str!("../../tests/fixtures/rockets/vacuum_constant_thrust.toml");
const TWO_CHUTES_TOML: &str = include_str!("../../tests/fixtures/rockets/two_parachutes.toml");
const TWO_CHUTES_FILES: &[(&str, &[u8])] = &[(
    "drag/zero_cd.csv",
    include_bytes!("../../tests/fixtures/rockets/drag/zero_cd.csv"),
)];
const CALISTO_TOML: &str = include_str!("../../aircraft/rockets/calisto.toml");
const CALISTO_FILES: &[(&str, &[u8])] = &[
    (
        "drag/calisto_cd.csv",
        include_bytes!("../../aircraft/rockets/drag/calisto_cd.csv"),
    ),
    (
        "motors/Cesaroni_M1670.eng",
        include_bytes!("../../aircraft/rockets/motors/Cesaroni_M1670.eng"),
    ),
];
/// Bella Lui's measured ascent (t_s, altitude_m, vertical_speed_m_s), lift-off to apogee.
const BELLA_LUI_ASCENT_CSV: &str =
    include_str!("../../tests/fixtures/rockets/bella_lui_flight_ascent.csv");
const TWO_STAGE_TOML: &str = include_str!("../../tests/fixtures/rockets/nesc_two_stage.toml");

/// The NESC F-16 (aircraft/f16_nesc.toml) and its DAVE-ML package.
const F16_TOML: &str = include_str!("../../aircraft/f16_nesc.toml");
const F16_FILES: &[(&str, &[u8])] = &[
    (
        "nesc_f16/F16_aero.dml",
        include_bytes!("../../aircraft/nesc_f16/F16_aero.dml"),
    ),
    (
        "nesc_f16/F16_prop.dml",
        include_bytes!("../../aircraft/nesc_f16/F16_prop.dml"),
    ),
    (
        "nesc_f16/F16_inertia.dml",
        include_bytes!("../../aircraft/nesc_f16/F16_inertia.dml"),
    ),
];

/// slug·ft² → kg·m².
const SLUG_FT2: f64 = SLUG_KG * FT_M * FT_M;

/// Samples (t, altitude, vertical speed) of a trajectory.
type Track = Vec<(f64, f64, f64)>;

/// Results shared between cases, computed on first use.
#[derive(Default)]
pub struct Context {
    nesc: OnceCell<Result<Vec<orient::Sample>, String>>,
    /// The round-Earth NESC runs (`round_earth`), one per check-case.
    pub(super) nesc_earth:
        [OnceCell<Result<Vec<crate::analysis::round_earth::EarthSample>, String>>; 9],
    /// The F-16 flights of NESC cases 11 and 12 (`round_earth`).
    pub(super) nesc_f16:
        [OnceCell<Result<Vec<crate::analysis::round_earth::EarthSample>, String>>; 2],
    /// The Coriolis drop: (east deflection m, fall time s).
    pub(super) coriolis: OnceCell<Result<(f64, f64), String>>,
    b747: OnceCell<Result<(Cplx, Cplx), String>>,
    bella_lui: OnceCell<Result<Flight, String>>,
    bella_lui_track: OnceCell<Result<Track, String>>,
    vacuum: OnceCell<Result<Flight, String>>,
    recovery: OnceCell<Result<Flight, String>>,
    calisto: OnceCell<Result<(RocketModel, Flight), String>>,
    calisto_wind: OnceCell<Result<Flight, String>>,
    f16: OnceCell<Result<Aircraft, String>>,
    f16_case11: OnceCell<Result<TrimResult, String>>,
    f16_case12: OnceCell<Result<TrimResult, String>>,
    stevens: OnceCell<Result<Vec<(f64, TrimResult)>, String>>,
    /// The lattice derivative tables of lab4 and the Aerosonde (`vlm`).
    pub(super) vlm_tables:
        [OnceCell<Result<crate::analysis::derivatives::DerivativesReport, String>>; 2],
}

pub(super) fn shared<T: Clone>(
    cell: &OnceCell<Result<T, String>>,
    f: impl FnOnce() -> Result<T, String>,
) -> Result<&T, String> {
    cell.get_or_init(f).as_ref().map_err(Clone::clone)
}

fn one(reference: &CaseReference, ours: f64) -> Vec<Sample> {
    vec![Sample {
        label: String::new(),
        reference: reference.values[0],
        ours,
    }]
}

/// Parse a compiled-in vehicle.
pub(super) fn vehicle(text: &str, name: &str, files: &[(&str, &[u8])]) -> Result<Vehicle, String> {
    parse_vehicle_with_files(text, Path::new(name), files).map_err(|e| e.to_string())
}

// ---------------------------------------------------------------------------------------
// NESC check-case 2: the brick tumbling torque-free from (p, q, r) = (10, 20, 30) deg/s for
// 30 s, output every 0.1 s, rtol 1e-12 (as tests/integration/orient.rs ran it).

fn nesc_run(ctx: &Context) -> Result<&Vec<orient::Sample>, String> {
    shared(&ctx.nesc, || {
        let Vehicle::Aircraft(brick) = vehicle(BRICK_TOML, "nesc/brick.toml", &[])? else {
            return Err("the brick file is not an aircraft".into());
        };
        let cfg = OrientConfig {
            inertia_kg_m2: brick.mass.inertia_body_kg_m2,
            rates_rad_s: Vector3::new(10f64, 20.0, 30.0).map(f64::to_radians),
            attitude_rad: Vector3::zeros(),
            torque: TorqueSchedule::Constant(Vector3::zeros()),
            duration_s: 30.0,
            output_dt_s: 0.1,
            tolerances: Tolerances {
                rtol: 1e-12,
                atol: 1e-14,
                ..Default::default()
            },
        };
        let mut samples = Vec::with_capacity(301);
        orient::simulate(&cfg, &mut |s| samples.push(*s)).map_err(|e| e.to_string())?;
        Ok(samples)
    })
}

fn nesc_rates(ctx: &Context, _: &CaseReference) -> Result<Vec<Sample>, String> {
    let ours = nesc_run(ctx)?;
    let mut out = Vec::with_capacity(3 * ours.len());
    let mut rows = 0;
    for (i, line) in NESC_RATES_CSV.lines().skip(1).enumerate() {
        let f: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("NESC data line {}: {e}", i + 2))?;
        let s = ours
            .get(i)
            .ok_or_else(|| format!("the run has {} samples, the NESC data more", ours.len()))?;
        if f.len() != 4 || (s.t_s - f[0]).abs() > 1e-9 {
            return Err(format!(
                "NESC data line {}: time {} vs our {}",
                i + 2,
                f[0],
                s.t_s
            ));
        }
        for (k, name) in ["p", "q", "r"].iter().enumerate() {
            out.push(Sample {
                label: format!("t = {} s, {name}", f[0]),
                reference: f[k + 1],
                ours: s.rates_rad_s[k].to_degrees(),
            });
        }
        rows += 1;
    }
    if rows != ours.len() {
        return Err(format!("{rows} NESC samples, {} computed", ours.len()));
    }
    Ok(out)
}

/// The invariant `f` (in the reference's units) at every sample against the reference.
fn nesc_invariant(
    ctx: &Context,
    r: &CaseReference,
    f: impl Fn(&orient::Sample) -> f64,
) -> Result<Vec<Sample>, String> {
    Ok(nesc_run(ctx)?
        .iter()
        .map(|s| Sample {
            label: format!("t = {:.1} s", s.t_s),
            reference: r.values[0],
            ours: f(s),
        })
        .collect())
}

fn nesc_energy(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    // J → ft·lbf (1 ft·lbf = 1 slug·ft²/s²).
    nesc_invariant(ctx, r, |s| s.kinetic_energy_j / SLUG_FT2)
}

fn nesc_momentum(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    nesc_invariant(ctx, r, |s| s.h_inertial_kg_m2_s.norm() / SLUG_FT2)
}

// ---------------------------------------------------------------------------------------
// US1976 at geometric altitude Z.

fn us1976_rows(
    r: &CaseReference,
    f: impl Fn(f64) -> Result<f64, String>,
) -> Result<Vec<Sample>, String> {
    r.inputs
        .iter()
        .zip(&r.values)
        .map(|(&z, &x)| {
            Ok(Sample {
                label: format!("Z = {z} m"),
                reference: x,
                ours: f(z)?,
            })
        })
        .collect()
}

fn atm(z_m: f64) -> Result<crate::physics::atmosphere::AtmosphereState, String> {
    us1976_geometric(z_m, 0.0).map_err(|e| e.to_string())
}

fn us1976_temperature(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    us1976_rows(r, |z| Ok(atm(z)?.temperature_k))
}
fn us1976_pressure(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    us1976_rows(r, |z| Ok(atm(z)?.pressure_pa))
}
fn us1976_density(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    us1976_rows(r, |z| Ok(atm(z)?.density_kg_m3))
}

// ---------------------------------------------------------------------------------------
// Boeing 747: aircraft/b747.toml trimmed level at its [condition], linearised numerically,
// the short-period and phugoid roots (upper half-plane) of the named modes.

fn b747_roots(ctx: &Context) -> Result<(Cplx, Cplx), String> {
    shared(&ctx.b747, || {
        let Vehicle::Aircraft(ac) = vehicle(B747_TOML, "aircraft/b747.toml", &[])? else {
            return Err("b747.toml is not an aircraft".into());
        };
        let AirspeedSpec::Tas(tas) = ac.condition.airspeed else {
            return Err("b747.toml gives no true airspeed".into());
        };
        let cond = TrimCondition {
            request: TrimRequest::Level,
            airspeed_m_s: tas,
            altitude_m: ac.condition.altitude_m,
            temperature_offset_k: ac.condition.temperature_offset_k,
        };
        let mut plant = TrimmedPlant::new(&ac, &cond).map_err(|e| format!("trim: {e}"))?;
        let lin = linearise(&mut plant, &StepSizes::default()).map_err(|e| e.to_string())?;
        let modes = analyse(&lin, &AnalysisOptions::default()).map_err(|e| e.to_string())?;
        let root = |kind: ModeKind| {
            modes
                .find(kind)
                .map(|m| Cplx::new(m.eigenvalue.re, m.eigenvalue.im.abs()))
                .ok_or_else(|| format!("no {} mode found", kind.label()))
        };
        Ok((root(ModeKind::ShortPeriod)?, root(ModeKind::Phugoid)?))
    })
    .copied()
}

fn b747_sp_re(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, b747_roots(ctx)?.0.re))
}
fn b747_sp_im(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, b747_roots(ctx)?.0.im))
}
fn b747_ph_re(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, b747_roots(ctx)?.1.re))
}
fn b747_ph_im(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, b747_roots(ctx)?.1.im))
}

// ---------------------------------------------------------------------------------------
// Anderson APD, Gulfstream IV at 30,000 ft. Inputs as printed (APD pp. 205, 251):
// W = 73,000 lb, S = 950 ft², CD = 0.015 + 0.08 CL², ρ = 8.9068e-4 slug/ft³, a = 994.7 ft/s.

const GIV_W_LB: f64 = 73_000.0;
const GIV_S_FT2: f64 = 950.0;

fn giv_polar() -> Result<ParabolicPolar, String> {
    ParabolicPolar::new(0.015, 0.08, GIV_S_FT2 * FT_M * FT_M, None).map_err(|e| e.to_string())
}

/// Thrust does not enter thrust required; the Tay 611-8 pair (2 × 13,850 lb, σ^0.6) is
/// given so the point is complete.
fn giv_engines() -> Propulsion {
    Propulsion {
        kind: EngineKind::Jet {
            max_thrust_n: 2.0 * 13_850.0 * LBF_N,
            tsfc_kg_n_s: 0.0,
        },
        lapse: 0.6,
        position_geom_m: Vector3::zeros(),
        thrust_angle_rad: 0.0,
        fuel_kg: 0.0,
    }
}

fn giv_air() -> Air {
    Air {
        altitude_m: 30_000.0 * FT_M,
        density_kg_m3: 8.9068e-4 * SLUG_KG / (FT_M * FT_M * FT_M),
        speed_of_sound_m_s: 994.7 * FT_M,
        kinematic_viscosity_m2_s: 3.0e-5,
    }
}

/// Steady level flight of the G-IV at `v_m_s`: (CL, CD, L/D, T_R N).
fn giv_point(v_m_s: f64) -> Result<(f64, f64, f64, f64), String> {
    let polar = giv_polar()?;
    let engines = giv_engines();
    let model = PerformanceModel {
        drag: &polar,
        propulsion: &engines,
        atmosphere: Isa::default(),
        load_factor_limit: None,
        max_airspeed_m_s: None,
        // APD's Table 5.1 ignores compressibility.
        max_mach: None,
    };
    let p = model
        .point(GIV_W_LB * LB_KG, 1.0, v_m_s, &giv_air())
        .map_err(|e| e.to_string())?;
    Ok((p.cl, p.cd, p.lift_to_drag, p.drag_n))
}

fn anderson_rows(
    r: &CaseReference,
    pick: impl Fn((f64, f64, f64, f64)) -> f64,
) -> Result<Vec<Sample>, String> {
    r.inputs
        .iter()
        .zip(&r.values)
        .map(|(&v_ft_s, &x)| {
            Ok(Sample {
                label: format!("V = {v_ft_s} ft/s"),
                reference: x,
                ours: pick(giv_point(v_ft_s * FT_M)?),
            })
        })
        .collect()
}

fn anderson_cl(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    anderson_rows(r, |p| p.0)
}
fn anderson_cd(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    anderson_rows(r, |p| p.1)
}
fn anderson_thrust_required(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    anderson_rows(r, |p| p.3 / LBF_N)
}

/// (L/D)max by searching the airspeed numerically (not from the closed form).
fn anderson_ld_max(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let m = maximize(
        |v| {
            giv_point(v)
                .map(|p| p.2)
                .map_err(crate::analysis::performance::PerfError::Input)
        },
        50.0,
        400.0,
        64,
        1e-9,
    )
    .map_err(|e| e.to_string())?
    .ok_or("no maximum of L/D found")?;
    Ok(one(r, m.value))
}

/// T_R,min by Brent's minimisation of the thrust required over the airspeed.
fn anderson_thrust_required_min(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let (_, tr_n) = brent_min(
        |v| {
            giv_point(v)
                .map(|p| p.3)
                .map_err(crate::analysis::performance::PerfError::Input)
        },
        100.0,
        300.0,
        1e-9,
    )
    .map_err(|e| e.to_string())?;
    Ok(one(r, tr_n / LBF_N))
}

// ---------------------------------------------------------------------------------------
// The NESC F-16 (aircraft/f16_nesc.toml, the DAVE-ML package of NASA/TM-2015-218675),
// trimmed wings-level on the flat Earth with g0 by the `trim` command's solver.

pub(super) fn f16(ctx: &Context) -> Result<&Aircraft, String> {
    shared(&ctx.f16, || {
        match vehicle(F16_TOML, "aircraft/f16_nesc.toml", F16_FILES)? {
            Vehicle::Aircraft(a) => Ok(*a),
            Vehicle::Rocket(_) => Err("f16_nesc.toml is not an aircraft".into()),
        }
    })
}

/// Level trim at geometric altitude `h_ft`, true airspeed `v_ft_s`, CG at `cg_x_ft`
/// (geometry frame: the MAC leading edge; the NESC cases fly at 25 % MAC = 2.83 ft).
fn f16_trim(ac: &Aircraft, h_ft: f64, v_ft_s: f64, cg_x_ft: f64) -> Result<TrimResult, String> {
    let mut a = ac.clone();
    a.mass.cg_geom_m.x = cg_x_ft * FT_M;
    let t = Trimmer::new(&a).map_err(|e| e.to_string())?;
    let cond = TrimCondition {
        request: TrimRequest::Level,
        airspeed_m_s: v_ft_s * FT_M,
        altitude_m: geometric_to_geopotential_m(h_ft * FT_M),
        temperature_offset_k: 0.0,
    };
    t.trim(&cond, None).map_err(|e| e.to_string())
}

/// NESC case 11: 10,013 ft, 400√2 ft/s (335.15 KTAS); case 12: 30,013 ft, 2000 ft/s.
pub(super) fn f16_case(ctx: &Context, case: u8) -> Result<&TrimResult, String> {
    let (cell, h, v) = match case {
        11 => (&ctx.f16_case11, 10_013.0, 400.0 * std::f64::consts::SQRT_2),
        _ => (&ctx.f16_case12, 30_013.0, 2000.0),
    };
    shared(cell, || f16_trim(f16(ctx)?, h, v, 0.25 * 11.32))
}

fn theta_deg(r: &TrimResult) -> f64 {
    r.theta_rad.to_degrees()
}
fn elevator_deg(r: &TrimResult) -> f64 {
    r.controls.elevator_rad.to_degrees()
}
/// The power-lever angle of the NESC engine, % (= 100 × throttle).
fn pla_pct(r: &TrimResult) -> f64 {
    100.0 * r.controls.throttle
}

/// One of our trimmed quantities against each reference value (one per label).
fn against_each(r: &CaseReference, labels: &[&str], ours: f64) -> Result<Vec<Sample>, String> {
    if r.values.len() != labels.len() {
        return Err(format!(
            "{} reference values for {} labels",
            r.values.len(),
            labels.len()
        ));
    }
    Ok(labels
        .iter()
        .zip(&r.values)
        .map(|(l, &x)| Sample {
            label: l.to_string(),
            reference: x,
            ours,
        })
        .collect())
}

fn f16_c11_theta(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, theta_deg(f16_case(ctx, 11)?)))
}
fn f16_c11_elevator(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, elevator_deg(f16_case(ctx, 11)?)))
}
fn f16_c11_pla(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, pla_pct(f16_case(ctx, 11)?)))
}
const TOOLS: &[&str] = &["sim_02", "sim_04", "sim_05"];
fn f16_c11_theta_tools(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    against_each(r, TOOLS, theta_deg(f16_case(ctx, 11)?))
}
fn f16_c12_theta_tools(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    against_each(r, TOOLS, theta_deg(f16_case(ctx, 12)?))
}

/// The first row of a NESC F-16 time history (the trimmed state of that tool):
/// pitch θ (deg), aero body forces X and Z (lbf), density (slug/ft³), true airspeed (ft/s),
/// Mach, local gravity (ft/s²), altitude (ft).
struct FirstRow {
    tool: &'static str,
    theta_deg: f64,
    fx_lbf: f64,
    fz_lbf: f64,
    rho_slug_ft3: f64,
    v_ft_s: f64,
    mach: f64,
    g_ft_s2: f64,
    h_ft: f64,
}

/// Copied from the NESC check-case data (NASA/TM-2015-218675; nasa/simupy-flight,
/// NESC_data/Atmospheric_checkcases/Atmos_11_TrimCheckSubsonicF16 and
/// Atmos_12_TrimCheckSupersonicF16), the t = 0 rows of Atmos_1N_sim_0M.csv: columns
/// eulerAngle_deg_Pitch, aero_bodyForce_lbf_X/Z, airDensity_slug_ft3,
/// feVelocity_ft_s_X/Y (V = √(vN² + vE²), level), mach, localGravity_ft_s2, altitudeMsl_ft.
const CASE11_ROWS: [FirstRow; 2] = [
    FirstRow {
        tool: "sim_02",
        theta_deg: 2.643330876,
        fx_lbf: -1419.334281,
        fz_lbf: -20423.73475,
        rho_slug_ft3: 0.001754839,
        v_ft_s: 399.9999824 * std::f64::consts::SQRT_2,
        mach: 0.525070264,
        g_ft_s2: 32.18875534394339,
        h_ft: 10_013.0,
    },
    FirstRow {
        tool: "sim_04",
        theta_deg: 2.63872639635,
        fx_lbf: -1420.44198427,
        fz_lbf: -20401.3025899,
        rho_slug_ft3: 0.00175483349468,
        v_ft_s: 400.010306117 * std::f64::consts::SQRT_2,
        mach: 0.525083366639,
        g_ft_s2: 32.188575449212834,
        h_ft: 10_013.0,
    },
];
const CASE12_ROWS: [FirstRow; 2] = [
    FirstRow {
        tool: "sim_02",
        theta_deg: -0.736595403,
        fx_lbf: -12422.37685,
        fz_lbf: -20369.97601,
        rho_slug_ft3: 8.90259e-4,
        v_ft_s: 1414.200033 * std::f64::consts::SQRT_2,
        mach: 2.010450804,
        g_ft_s2: 32.12727444817824,
        h_ft: 30_013.0,
    },
    FirstRow {
        tool: "sim_04",
        theta_deg: -0.741575148285,
        fx_lbf: -12420.1876321,
        fz_lbf: -20193.8257947,
        rho_slug_ft3: 8.90260046232e-4,
        v_ft_s: 1414.21356237 * std::f64::consts::SQRT_2,
        mach: 2.01046717907,
        g_ft_s2: 32.12709524778666,
        h_ft: 30_013.0,
    },
];

/// The elevator and power-lever angle a tool's first row implies through the NESC models
/// themselves: δe solves CZ(α = θ, δe) = F_z/(q̄S) (F16_aero.dml, zero rates and sideslip;
/// CZ is linear in δe, so one secant step is exact), and the PLA solves
/// T(PLA, Mach, h) = m g sin θ − F_x (F16_prop.dml; the x-body balance of level flight) by
/// bisection.
fn implied_controls(ac: &Aircraft, row: &FirstRow) -> Result<(f64, f64), String> {
    let AeroSpec::Tables(t) = &ac.aero else {
        return Err("f16_nesc.toml is not a tables model".into());
    };
    let EngineKind::Tables(eng) = &ac.propulsion.kind else {
        return Err("f16_nesc.toml has no tables engine".into());
    };
    let q_pa = 0.5 * row.rho_slug_ft3 * row.v_ft_s * row.v_ft_s * LBF_N / (FT_M * FT_M);
    let s_m2 = ac.reference.area_m2;
    let cz_target = row.fz_lbf * LBF_N / (q_pa * s_m2);
    let cz = |de_rad: f64| {
        let out = t.model.evaluate(|q| match q {
            InputQuantity::Airspeed => row.v_ft_s * FT_M,
            InputQuantity::Alpha => row.theta_deg.to_radians(),
            InputQuantity::Elevator => de_rad,
            _ => 0.0,
        });
        out.get(&t.model.outputs, OutputQuantity::CZ)
    };
    let (c0, c1) = (cz(0.0), cz(0.01));
    let de_rad = 0.01 * (cz_target - c0) / (c1 - c0);
    let thrust_n = (ac.mass.mass_kg * row.g_ft_s2 * FT_M * row.theta_deg.to_radians().sin())
        - row.fx_lbf * LBF_N;
    let air = crate::physics::propulsion::EngineAir {
        density_kg_m3: row.rho_slug_ft3 * SLUG_KG / (FT_M * FT_M * FT_M),
        airspeed_m_s: row.v_ft_s * FT_M,
        altitude_m: row.h_ft * FT_M,
        speed_of_sound_m_s: row.v_ft_s * FT_M / row.mach,
    };
    let thrust = |th: f64| {
        crate::physics::propulsion_tables::output(eng, th, &air)
            .0
            .thrust_n
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    if !(thrust(lo) <= thrust_n && thrust_n <= thrust(hi)) {
        return Err(format!(
            "{}: thrust {thrust_n} N is outside the engine's range",
            row.tool
        ));
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if thrust(mid) < thrust_n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((de_rad.to_degrees(), 50.0 * (lo + hi)))
}

/// Our trimmed control against the one each tool's first row implies.
fn against_rows(
    ctx: &Context,
    case: u8,
    pick: impl Fn(&TrimResult) -> f64,
    implied: impl Fn((f64, f64)) -> f64,
) -> Result<Vec<Sample>, String> {
    let ac = f16(ctx)?;
    let ours = pick(f16_case(ctx, case)?);
    let rows = if case == 11 {
        &CASE11_ROWS
    } else {
        &CASE12_ROWS
    };
    rows.iter()
        .map(|row| {
            Ok(Sample {
                label: format!("{} (implied)", row.tool),
                reference: implied(implied_controls(ac, row)?),
                ours,
            })
        })
        .collect()
}

fn f16_c11_elevator_tools(ctx: &Context, _: &CaseReference) -> Result<Vec<Sample>, String> {
    against_rows(ctx, 11, elevator_deg, |c| c.0)
}
fn f16_c11_pla_tools(ctx: &Context, _: &CaseReference) -> Result<Vec<Sample>, String> {
    against_rows(ctx, 11, pla_pct, |c| c.1)
}
fn f16_c12_elevator_tools(ctx: &Context, _: &CaseReference) -> Result<Vec<Sample>, String> {
    against_rows(ctx, 12, elevator_deg, |c| c.0)
}
fn f16_c12_pla_tools(ctx: &Context, _: &CaseReference) -> Result<Vec<Sample>, String> {
    against_rows(ctx, 12, pla_pct, |c| c.1)
}

/// The airspeeds (ft/s) of Stevens, Lewis & Johnson Table 3.6-2 that the NESC tables cover
/// (at 130 ft/s the book's trim is at α = 45.6°, beyond the tables' 45°: Stevens's code
/// extrapolates, the DAVE-ML file holds the edge, so that row is not compared).
const STEVENS_SPEEDS: [f64; 15] = [
    140.0, 150.0, 170.0, 200.0, 260.0, 300.0, 350.0, 400.0, 440.0, 500.0, 540.0, 600.0, 640.0,
    700.0, 800.0,
];

/// Table 3.6-2 of Stevens, Lewis & Johnson: the same aero and engine data (Garza &
/// Morelli's tables are Stevens & Lewis's), trimmed at sea level with the CG at the moment
/// reference (35 % MAC), at every speed of [`STEVENS_SPEEDS`].
fn stevens(ctx: &Context) -> Result<&Vec<(f64, TrimResult)>, String> {
    shared(&ctx.stevens, || {
        let ac = f16(ctx)?;
        STEVENS_SPEEDS
            .iter()
            .map(|&v| Ok((v, f16_trim(ac, 0.0, v, 0.35 * 11.32)?)))
            .collect()
    })
}

/// Stevens & Lewis's throttle δt → power lever angle (their TGEAR, Stevens, Lewis &
/// Johnson 3rd ed., §3.6 / App. A): PLA = 64.94 δt (δt ≤ 0.77), 217.38 δt − 117.38 above;
/// its inverse gives the throttle of a trim from the NESC engine's PLA.
fn stevens_throttle(pla_pct: f64) -> f64 {
    if pla_pct <= 0.77 * 64.94 {
        pla_pct / 64.94
    } else {
        (pla_pct + 117.38) / 217.38
    }
}

fn stevens_rows(
    ctx: &Context,
    r: &CaseReference,
    pick: impl Fn(&TrimResult) -> f64,
) -> Result<Vec<Sample>, String> {
    let trims = stevens(ctx)?;
    r.inputs
        .iter()
        .zip(&r.values)
        .map(|(&v, &x)| {
            let (_, t) = trims
                .iter()
                .find(|(s, _)| *s == v)
                .ok_or_else(|| format!("no trim at {v} ft/s (speeds: {STEVENS_SPEEDS:?})"))?;
            Ok(Sample {
                label: format!("V = {v} ft/s"),
                reference: x,
                ours: pick(t),
            })
        })
        .collect()
}

fn stevens_alpha(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    stevens_rows(ctx, r, |t| t.alpha_rad.to_degrees())
}
fn stevens_elevator(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    stevens_rows(ctx, r, elevator_deg)
}
fn stevens_throttle_rows(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    stevens_rows(ctx, r, |t| stevens_throttle(pla_pct(t)))
}

// ---------------------------------------------------------------------------------------
// Rockets.

fn rocket_model(text: &str, name: &str, files: &[(&str, &[u8])]) -> Result<RocketModel, String> {
    let Vehicle::Rocket(r) = vehicle(text, name, files)? else {
        return Err(format!("{name} is not a rocket"));
    };
    RocketModel::new(&r).map_err(|e| e.to_string())
}

/// aircraft/rockets/bella_lui.toml with the `rocket` command's default settings.
fn bella_lui(ctx: &Context) -> Result<&Flight, String> {
    shared(&ctx.bella_lui, || {
        let m = rocket_model(
            BELLA_LUI_TOML,
            "aircraft/rockets/bella_lui.toml",
            BELLA_LUI_FILES,
        )?;
        fly(&m, &m.nominal, &Settings::default(), None).map_err(|e| e.to_string())
    })
}

fn bella_lui_apogee(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let a = bella_lui(ctx)?.apogee.ok_or("no apogee")?;
    Ok(one(r, a.altitude_m))
}
fn bella_lui_apogee_time(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let a = bella_lui(ctx)?.apogee.ok_or("no apogee")?;
    Ok(one(r, a.t_s))
}

/// The constant-thrust test rocket in vacuum with g = g0 (`--vacuum --constant-gravity
/// --rtol 1e-12 --atol 1e-12`).
fn vacuum(ctx: &Context) -> Result<&Flight, String> {
    shared(&ctx.vacuum, || {
        let m = rocket_model(VACUUM_TOML, "rockets/vacuum_constant_thrust.toml", &[])?;
        let s = Settings {
            gravity: Gravity::Constant,
            drag: false,
            rtol: 1e-12,
            atol: 1e-12,
            ..Settings::default()
        };
        fly(&m, &m.nominal, &s, None).map_err(|e| e.to_string())
    })
}

fn vacuum_burnout_speed(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let b = vacuum(ctx)?.burnouts.last().copied().ok_or("no burnout")?;
    Ok(one(r, b.speed_m_s))
}
fn vacuum_burnout_altitude(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let b = vacuum(ctx)?.burnouts.last().copied().ok_or("no burnout")?;
    Ok(one(r, b.altitude_m))
}
fn vacuum_apogee(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let a = vacuum(ctx)?.apogee.ok_or("no apogee")?;
    Ok(one(r, a.altitude_m))
}

/// Ideal ΔV of each stage of the NESC two-stage rocket and the total.
fn tsiolkovsky_two_stage(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let m = rocket_model(TWO_STAGE_TOML, "rockets/nesc_two_stage.toml", &[])?;
    let stages = m.ideal_budget(&m.nominal);
    if stages.len() != 2 {
        return Err(format!("{} stages, expected 2", stages.len()));
    }
    let dv: Vec<f64> = stages.iter().map(|s| s.delta_v_m_s).collect();
    let ours = [dv[0], dv[1], dv[0] + dv[1]];
    Ok(TWO_STAGE_LABELS
        .iter()
        .zip(ours.iter().zip(&r.values))
        .map(|(l, (&o, &x))| Sample {
            label: l.to_string(),
            reference: x,
            ours: o,
        })
        .collect())
}

const TWO_STAGE_LABELS: &[&str] = &["stage 1", "stage 2", "total"];

/// Bella Lui flown with the command's defaults, sampled every 0.01 s: (t, altitude,
/// vertical speed).
fn bella_lui_track(ctx: &Context) -> Result<&Track, String> {
    shared(&ctx.bella_lui_track, || {
        let m = rocket_model(
            BELLA_LUI_TOML,
            "aircraft/rockets/bella_lui.toml",
            BELLA_LUI_FILES,
        )?;
        let mut track = Vec::with_capacity(4000);
        let mut sink = |p: &crate::analysis::rocket::flight::TrajectoryPoint| {
            track.push((p.t_s, p.altitude_m, p.vertical_speed_m_s))
        };
        fly(&m, &m.nominal, &Settings::default(), Some(&mut sink)).map_err(|e| e.to_string())?;
        Ok(track)
    })
}

/// The measured ascent: (t, altitude, vertical speed) rows of the compiled-in CSV.
fn bella_lui_measured() -> Result<Track, String> {
    let mut out = Vec::with_capacity(200);
    for (i, line) in BELLA_LUI_ASCENT_CSV.lines().enumerate() {
        if line.starts_with('#') || line.starts_with("t_s") || line.trim().is_empty() {
            continue;
        }
        let f: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("Bella Lui data line {}: {e}", i + 1))?;
        out.push((f[0], f[1], f[2]));
    }
    Ok(out)
}

/// Our value at time t, linear between the samples of the track.
fn at(track: &[(f64, f64, f64)], t: f64, col: usize) -> f64 {
    let k = track
        .partition_point(|p| p.0 <= t)
        .clamp(1, track.len() - 1);
    let (a, b) = (track[k - 1], track[k]);
    let pick = |p: (f64, f64, f64)| if col == 1 { p.1 } else { p.2 };
    let w = (t - a.0) / (b.0 - a.0);
    pick(a) + w * (pick(b) - pick(a))
}

/// RMS over the measured ascent of (ours − measured) in column `col` (1 altitude, 2
/// vertical speed), divided by `scale(measured)`.
fn bella_lui_rms(ctx: &Context, r: &CaseReference, col: usize) -> Result<Vec<Sample>, String> {
    let track = bella_lui_track(ctx)?;
    let data = bella_lui_measured()?;
    let mut sum = 0.0;
    for p in &data {
        let meas = if col == 1 { p.1 } else { p.2 };
        let d = at(track, p.0, col) - meas;
        sum += d * d;
    }
    let rms = (sum / data.len() as f64).sqrt();
    // Altitude: as a fraction of the measured apogee; vertical speed: of its measured peak.
    let scale = data
        .iter()
        .map(|p| if col == 1 { p.1 } else { p.2 })
        .fold(0.0, f64::max);
    Ok(vec![Sample {
        label: format!(
            "{} samples, 0 … {:.2} s",
            data.len(),
            data.last().map_or(0.0, |p| p.0)
        ),
        reference: r.values[0],
        ours: rms / scale,
    }])
}

fn bella_lui_altitude_rms(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    bella_lui_rms(ctx, r, 1)
}
fn bella_lui_vertical_speed_rms(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    bella_lui_rms(ctx, r, 2)
}

// ---------------------------------------------------------------------------------------
// Recovery: the two-parachute test rocket in uniform air (ρ = 1.2 kg/m³), constant gravity,
// no body drag, rtol 1e-12: every event time is a closed form (references.toml).

fn recovery(ctx: &Context) -> Result<&Flight, String> {
    shared(&ctx.recovery, || {
        let m = rocket_model(
            TWO_CHUTES_TOML,
            "rockets/two_parachutes.toml",
            TWO_CHUTES_FILES,
        )?;
        let s = Settings {
            gravity: Gravity::Constant,
            air: AirModel::Uniform {
                density_kg_m3: 1.2,
                speed_of_sound_m_s: 340.0,
            },
            rtol: 1e-12,
            atol: 1e-12,
            ..Settings::default()
        };
        fly(&m, &m.nominal, &s, None).map_err(|e| e.to_string())
    })
}

fn recovery_apogee(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, recovery(ctx)?.apogee.ok_or("no apogee")?.altitude_m))
}
fn recovery_main_trigger(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let f = recovery(ctx)?;
    let t = f
        .parachutes
        .get(1)
        .and_then(|p| p.triggered)
        .ok_or("the main never triggered")?;
    Ok(one(r, t.t_s))
}
fn recovery_main_deploy_altitude(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let f = recovery(ctx)?;
    let d = f
        .parachutes
        .get(1)
        .and_then(|p| p.deployed)
        .ok_or("the main never deployed")?;
    Ok(one(r, d.altitude_m))
}
fn recovery_landing_time(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, recovery(ctx)?.landing.ok_or("no landing")?.t_s))
}
fn recovery_terminal_speed(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(
        r,
        -recovery(ctx)?
            .landing
            .ok_or("no landing")?
            .vertical_speed_m_s,
    ))
}

// ---------------------------------------------------------------------------------------
// Barrowman's worked example: the Centuri "Javelin" of J. S. Barrowman, *Calculating the
// Center of Pressure of a Model Rocket*, Centuri TIR-33 (1970), pp. 21–22: tangent-ogive
// nose 3.6 in long, 0.75 in body, 12.8 in overall; four fins, root 1.6 in, tip 0.85 in, span
// 1.65 in, leading-edge sweep 0.75 in, root leading edge at 11.2 in.

const INCH_M: f64 = 0.0254;

fn javelin() -> Result<AeroModel, String> {
    use crate::model::{FinSet, Geometry, NoseShape};
    let g = Geometry {
        nose_shape: NoseShape::Ogive,
        nose_length_m: 3.6 * INCH_M,
        length_m: 12.8 * INCH_M,
        transitions: vec![],
        fins: vec![FinSet {
            count: 4,
            root_chord_m: 1.6 * INCH_M,
            tip_chord_m: 0.85 * INCH_M,
            span_m: 1.65 * INCH_M,
            sweep_length_m: 0.75 * INCH_M,
            station_m: 11.2 * INCH_M,
            cant_rad: 0.0,
        }],
        dry_cg_m: 6.0 * INCH_M,
        dry_ixx_kg_m2: 1.0,
        dry_iyy_kg_m2: 1.0,
        dry_izz_kg_m2: 1.0,
        rail_button_m: None,
    };
    AeroModel::new(&g, 0.75 * INCH_M).map_err(|e| e.to_string())
}

fn javelin_cn_alpha(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, javelin()?.stability(0.0).cn_alpha_per_rad))
}
fn javelin_cp(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(r, javelin()?.stability(0.0).cp_m / INCH_M))
}
fn javelin_fins(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let a = javelin()?;
    let fins = a
        .components
        .iter()
        .find(|c| c.name.starts_with("fins"))
        .ok_or("no fins")?;
    Ok(one(r, fins.cn_alpha0_per_rad))
}

// ---------------------------------------------------------------------------------------
// RocketPy's Calisto (aircraft/rockets/calisto.toml) against RocketPy 1.13 flying the same
// inputs (scripts/rocketpy_calisto.py): standard atmosphere, no Earth rotation.

fn calisto(ctx: &Context) -> Result<&(RocketModel, Flight), String> {
    shared(&ctx.calisto, || {
        let m = rocket_model(CALISTO_TOML, "aircraft/rockets/calisto.toml", CALISTO_FILES)?;
        let f = fly(&m, &m.nominal, &Settings::default(), None).map_err(|e| e.to_string())?;
        Ok((m, f))
    })
}

/// The same with a constant 5 m/s wind from the west.
fn calisto_wind(ctx: &Context) -> Result<&Flight, String> {
    shared(&ctx.calisto_wind, || {
        let (m, _) = calisto(ctx)?;
        let p = crate::analysis::rocket::flight::RunParams {
            wind_speed_m_s: 5.0,
            wind_from_rad: 270f64.to_radians(),
            ..m.nominal
        };
        fly(m, &p, &Settings::default(), None).map_err(|e| e.to_string())
    })
}

fn values(r: &CaseReference, labels: &[&str], ours: &[f64]) -> Vec<Sample> {
    labels
        .iter()
        .zip(ours.iter().zip(&r.values))
        .map(|(l, (&o, &x))| Sample {
            label: l.to_string(),
            reference: x,
            ours: o,
        })
        .collect()
}

const MARGIN_LABELS: &[&str] = &["lift-off", "burnout"];
const LANDING_LABELS: &[&str] = &["east", "north"];

/// Static margins at Mach 0 (as RocketPy prints them): at lift-off and burnout.
fn calisto_static_margin(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let (m, _) = calisto(ctx)?;
    let s = m.static_stability(m.dry_mass_kg).ok_or("no geometry")?;
    Ok(values(
        r,
        MARGIN_LABELS,
        &[s.lift_off.margin_cal, s.burnout.margin_cal],
    ))
}
fn calisto_apogee(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(
        r,
        calisto(ctx)?.1.apogee.ok_or("no apogee")?.altitude_m,
    ))
}
fn calisto_landing(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let l = calisto(ctx)?.1.landing.ok_or("no landing")?;
    Ok(values(r, LANDING_LABELS, &[l.east_m, l.north_m]))
}
fn calisto_apogee_wind(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(
        r,
        calisto_wind(ctx)?.apogee.ok_or("no apogee")?.altitude_m,
    ))
}
fn calisto_drift_wind(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    Ok(one(
        r,
        calisto_wind(ctx)?.landing.ok_or("no landing")?.drift_m,
    ))
}

// ---------------------------------------------------------------------------------------
// Integrator order by step halving: y' = cos t · y, y(0) = 1 on [0, 2], y = exp(sin t).

/// Observed orders log2(e(h)/e(h/2)) from the global errors at t = 2 with steps h, h/2,
/// h/4; `solve(n)` integrates with n steps and returns y(2).
fn observed_orders(
    r: &CaseReference,
    h: f64,
    mut solve: impl FnMut(usize) -> Result<f64, String>,
) -> Result<Vec<Sample>, String> {
    let exact = 2f64.sin().exp();
    let n0 = (2.0 / h).round() as usize;
    let mut errs = Vec::with_capacity(3);
    for n in [n0, 2 * n0, 4 * n0] {
        errs.push((solve(n)? - exact).abs());
    }
    let labels = [
        format!("h = {h} → {}", h / 2.0),
        format!("h = {} → {}", h / 2.0, h / 4.0),
    ];
    Ok(errs
        .windows(2)
        .zip(labels)
        .map(|(w, label)| Sample {
            label,
            reference: r.values[0],
            ours: (w[0] / w[1]).log2(),
        })
        .collect())
}

fn rhs(t: f64, y: &Vector1<f64>) -> Vector1<f64> {
    Vector1::new(t.cos() * y[0])
}

/// Fixed steps of the 5th-order solution of the Dormand–Prince pair, h = 0.2, 0.1, 0.05.
fn dopri5_order(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    observed_orders(r, 0.2, |n| {
        let h = 2.0 / n as f64;
        let mut f = rhs;
        let mut y = Vector1::new(1.0);
        let mut k1 = f(0.0, &y);
        for i in 0..n {
            let st = dopri5_step(&mut f, i as f64 * h, &y, &k1, h);
            y = st.y1;
            k1 = st.k[6];
        }
        Ok(y[0])
    })
}

/// The classical RK4 at h = 0.1, 0.05, 0.025.
fn rk4_order(_: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    observed_orders(r, 0.1, |n| {
        let mut f = rhs;
        rk4(
            &mut f,
            0.0,
            Vector1::new(1.0),
            2.0,
            2.0 / n as f64,
            &mut |_, _| {},
        )
        .map(|sol| sol.y[0])
        .map_err(|e| e.to_string())
    })
}

// ---------------------------------------------------------------------------------------

const NESC: &str = "NESC check-case 2: tumbling brick, no damping";
const US1976: &str = "US Standard Atmosphere 1976";
const B747: &str = "Boeing 747, 40,000 ft: longitudinal roots (b747.toml → trim → linearisation)";
const ANDERSON: &str = "Anderson, APD Table 5.1: Gulfstream IV at 30,000 ft";
const BELLA: &str = "Bella Lui (EPFL, 2020): measured flight";
const VACUUM: &str = "Vacuum rocket, constant g: closed form";
const TSIOLKOVSKY: &str = "Tsiolkovsky ΔV";
const RECOVERY: &str = "Two parachutes in uniform air: closed forms";
const BARROWMAN: &str = "Barrowman, Centuri TIR-33 (1970) pp. 21–22: the Javelin";
const CALISTO: &str = "RocketPy's Calisto: RocketPy 1.13, same inputs";
const ORDER: &str = "Integrator order by step halving";
const F16: &str = "NESC F-16 trim, check-cases 11 and 12 (f16_nesc.toml, DAVE-ML, flat Earth)";
const STEVENS: &str = "F-16, Stevens & Lewis Table 3.6-2: level trim at sea level, CG 35 % MAC";

/// The suite, in report order.
pub static CASES: &[Case] = &[
    Case {
        id: "nesc02.rates",
        group: NESC,
        quantity: "body rates p, q, r",
        unit: "deg/s",
        shape: Shape::Data("NESC Atmos_02 sim_01 history, 301 samples × 3 rates"),
        compute: nesc_rates,
    },
    Case {
        id: "nesc02.energy",
        group: NESC,
        quantity: "rotational kinetic energy (all samples)",
        unit: "ft·lbf",
        shape: Shape::Value,
        compute: nesc_energy,
    },
    Case {
        id: "nesc02.momentum",
        group: NESC,
        quantity: "angular momentum |H| (all samples)",
        unit: "slug·ft²/s",
        shape: Shape::Value,
        compute: nesc_momentum,
    },
    Case {
        id: "us1976.temperature",
        group: US1976,
        quantity: "temperature",
        unit: "K",
        shape: Shape::Rows {
            input: "geometric altitude",
            input_unit: "m",
        },
        compute: us1976_temperature,
    },
    Case {
        id: "us1976.pressure",
        group: US1976,
        quantity: "pressure",
        unit: "Pa",
        shape: Shape::Rows {
            input: "geometric altitude",
            input_unit: "m",
        },
        compute: us1976_pressure,
    },
    Case {
        id: "us1976.density",
        group: US1976,
        quantity: "density",
        unit: "kg/m³",
        shape: Shape::Rows {
            input: "geometric altitude",
            input_unit: "m",
        },
        compute: us1976_density,
    },
    Case {
        id: "b747.short_period.re",
        group: B747,
        quantity: "short period, real part",
        unit: "1/s",
        shape: Shape::Value,
        compute: b747_sp_re,
    },
    Case {
        id: "b747.short_period.im",
        group: B747,
        quantity: "short period, imaginary part",
        unit: "rad/s",
        shape: Shape::Value,
        compute: b747_sp_im,
    },
    Case {
        id: "b747.phugoid.re",
        group: B747,
        quantity: "phugoid, real part",
        unit: "1/s",
        shape: Shape::Value,
        compute: b747_ph_re,
    },
    Case {
        id: "b747.phugoid.im",
        group: B747,
        quantity: "phugoid, imaginary part",
        unit: "rad/s",
        shape: Shape::Value,
        compute: b747_ph_im,
    },
    Case {
        id: "anderson.cl",
        group: ANDERSON,
        quantity: "lift coefficient CL",
        unit: "1",
        shape: Shape::Rows {
            input: "airspeed",
            input_unit: "ft/s",
        },
        compute: anderson_cl,
    },
    Case {
        id: "anderson.cd",
        group: ANDERSON,
        quantity: "drag coefficient CD",
        unit: "1",
        shape: Shape::Rows {
            input: "airspeed",
            input_unit: "ft/s",
        },
        compute: anderson_cd,
    },
    Case {
        id: "anderson.thrust_required",
        group: ANDERSON,
        quantity: "thrust required T_R",
        unit: "lbf",
        shape: Shape::Rows {
            input: "airspeed",
            input_unit: "ft/s",
        },
        compute: anderson_thrust_required,
    },
    Case {
        id: "anderson.ld_max",
        group: ANDERSON,
        quantity: "(L/D)max (speed searched)",
        unit: "1",
        shape: Shape::Value,
        compute: anderson_ld_max,
    },
    Case {
        id: "anderson.thrust_required_min",
        group: ANDERSON,
        quantity: "T_R,min (speed searched)",
        unit: "lbf",
        shape: Shape::Value,
        compute: anderson_thrust_required_min,
    },
    Case {
        id: "bella_lui.apogee",
        group: BELLA,
        quantity: "apogee above the site",
        unit: "m",
        shape: Shape::Value,
        compute: bella_lui_apogee,
    },
    Case {
        id: "bella_lui.apogee_time",
        group: BELLA,
        quantity: "time of apogee",
        unit: "s",
        shape: Shape::Value,
        compute: bella_lui_apogee_time,
    },
    Case {
        id: "bella_lui.altitude_rms",
        group: BELLA,
        quantity: "RMS altitude error over the ascent / apogee",
        unit: "1",
        shape: Shape::Value,
        compute: bella_lui_altitude_rms,
    },
    Case {
        id: "bella_lui.vertical_speed_rms",
        group: BELLA,
        quantity: "RMS vertical-speed error over the ascent / its peak",
        unit: "1",
        shape: Shape::Value,
        compute: bella_lui_vertical_speed_rms,
    },
    Case {
        id: "recovery.apogee",
        group: RECOVERY,
        quantity: "apogee (vacuum ascent)",
        unit: "m",
        shape: Shape::Value,
        compute: recovery_apogee,
    },
    Case {
        id: "recovery.main_trigger_time",
        group: RECOVERY,
        quantity: "main's trigger at 1000 m under the drogue",
        unit: "s",
        shape: Shape::Value,
        compute: recovery_main_trigger,
    },
    Case {
        id: "recovery.main_deploy_altitude",
        group: RECOVERY,
        quantity: "altitude at the main's deployment (2 s lag)",
        unit: "m",
        shape: Shape::Value,
        compute: recovery_main_deploy_altitude,
    },
    Case {
        id: "recovery.landing_time",
        group: RECOVERY,
        quantity: "landing time under the main",
        unit: "s",
        shape: Shape::Value,
        compute: recovery_landing_time,
    },
    Case {
        id: "recovery.terminal_speed",
        group: RECOVERY,
        quantity: "descent rate at landing: √(2mg/(ρ C_D S))",
        unit: "m/s",
        shape: Shape::Value,
        compute: recovery_terminal_speed,
    },
    Case {
        id: "barrowman.javelin_cn_alpha",
        group: BARROWMAN,
        quantity: "C_Nα of the rocket",
        unit: "1/rad",
        shape: Shape::Value,
        compute: javelin_cn_alpha,
    },
    Case {
        id: "barrowman.javelin_cp",
        group: BARROWMAN,
        quantity: "CP from the nose tip",
        unit: "in",
        shape: Shape::Value,
        compute: javelin_cp,
    },
    Case {
        id: "barrowman.javelin_fins",
        group: BARROWMAN,
        quantity: "C_Nα of the four fins with interference",
        unit: "1/rad",
        shape: Shape::Value,
        compute: javelin_fins,
    },
    Case {
        id: "calisto.static_margin",
        group: CALISTO,
        quantity: "static margin at Mach 0: lift-off, burnout",
        unit: "cal",
        shape: Shape::Values(MARGIN_LABELS),
        compute: calisto_static_margin,
    },
    Case {
        id: "calisto.apogee",
        group: CALISTO,
        quantity: "apogee, still air (6-DOF)",
        unit: "m",
        shape: Shape::Value,
        compute: calisto_apogee,
    },
    Case {
        id: "calisto.landing",
        group: CALISTO,
        quantity: "landing point under the main, still air",
        unit: "m",
        shape: Shape::Values(LANDING_LABELS),
        compute: calisto_landing,
    },
    Case {
        id: "calisto.apogee_wind",
        group: CALISTO,
        quantity: "apogee, 5 m/s wind from the west",
        unit: "m",
        shape: Shape::Value,
        compute: calisto_apogee_wind,
    },
    Case {
        id: "calisto.drift_wind",
        group: CALISTO,
        quantity: "drift apogee → landing under the parachutes, 5 m/s wind",
        unit: "m",
        shape: Shape::Value,
        compute: calisto_drift_wind,
    },
    Case {
        id: "vacuum.burnout_speed",
        group: VACUUM,
        quantity: "burnout speed",
        unit: "m/s",
        shape: Shape::Value,
        compute: vacuum_burnout_speed,
    },
    Case {
        id: "vacuum.burnout_altitude",
        group: VACUUM,
        quantity: "burnout altitude",
        unit: "m",
        shape: Shape::Value,
        compute: vacuum_burnout_altitude,
    },
    Case {
        id: "vacuum.apogee",
        group: VACUUM,
        quantity: "apogee",
        unit: "m",
        shape: Shape::Value,
        compute: vacuum_apogee,
    },
    Case {
        id: "tsiolkovsky.two_stage",
        group: TSIOLKOVSKY,
        quantity: "ideal ΔV: stage 1, stage 2, total",
        unit: "m/s",
        shape: Shape::Values(TWO_STAGE_LABELS),
        compute: tsiolkovsky_two_stage,
    },
    Case {
        id: "f16.case11.theta",
        group: F16,
        quantity: "case 11 trimmed pitch θ = α (10,013 ft, 335.15 KTAS)",
        unit: "deg",
        shape: Shape::Value,
        compute: f16_c11_theta,
    },
    Case {
        id: "f16.case11.elevator",
        group: F16,
        quantity: "case 11 trimmed horizontal tail δe",
        unit: "deg",
        shape: Shape::Value,
        compute: f16_c11_elevator,
    },
    Case {
        id: "f16.case11.pla",
        group: F16,
        quantity: "case 11 trimmed power-lever angle",
        unit: "%",
        shape: Shape::Value,
        compute: f16_c11_pla,
    },
    Case {
        id: "f16.case11.theta_tools",
        group: F16,
        quantity: "case 11 θ against the tools' rotating-Earth trims",
        unit: "deg",
        shape: Shape::Values(TOOLS),
        compute: f16_c11_theta_tools,
    },
    Case {
        id: "f16.case11.elevator_tools",
        group: F16,
        quantity: "case 11 δe against the tools' implied δe",
        unit: "deg",
        shape: Shape::Data(
            "sim_02 and sim_04 first rows (θ, aero F_z, ρ, V): δe with CZ(θ, δe) = F_z/(q̄S)",
        ),
        compute: f16_c11_elevator_tools,
    },
    Case {
        id: "f16.case11.pla_tools",
        group: F16,
        quantity: "case 11 PLA against the tools' implied PLA",
        unit: "%",
        shape: Shape::Data("sim_02 and sim_04 first rows: PLA with T(PLA) = m g sin θ − F_x"),
        compute: f16_c11_pla_tools,
    },
    Case {
        id: "f16.case12.theta_tools",
        group: F16,
        quantity: "case 12 θ (30,013 ft, 2000 ft/s, Mach 2.01) against the tools",
        unit: "deg",
        shape: Shape::Values(TOOLS),
        compute: f16_c12_theta_tools,
    },
    Case {
        id: "f16.case12.elevator_tools",
        group: F16,
        quantity: "case 12 δe against the tools' implied δe",
        unit: "deg",
        shape: Shape::Data(
            "sim_02 and sim_04 first rows (θ, aero F_z, ρ, V): δe with CZ(θ, δe) = F_z/(q̄S)",
        ),
        compute: f16_c12_elevator_tools,
    },
    Case {
        id: "f16.case12.pla_tools",
        group: F16,
        quantity: "case 12 PLA against the tools' implied PLA (engine held at Mach 1)",
        unit: "%",
        shape: Shape::Data("sim_02 and sim_04 first rows: PLA with T(PLA) = m g sin θ − F_x"),
        compute: f16_c12_pla_tools,
    },
    Case {
        id: "stevens.alpha_low",
        group: STEVENS,
        quantity: "trimmed α, 140–260 ft/s (printed to 0.1°)",
        unit: "deg",
        shape: Shape::Rows {
            input: "true airspeed",
            input_unit: "ft/s",
        },
        compute: stevens_alpha,
    },
    Case {
        id: "stevens.alpha_high",
        group: STEVENS,
        quantity: "trimmed α, 300–800 ft/s (printed to 0.01° or finer)",
        unit: "deg",
        shape: Shape::Rows {
            input: "true airspeed",
            input_unit: "ft/s",
        },
        compute: stevens_alpha,
    },
    Case {
        id: "stevens.elevator_low",
        group: STEVENS,
        quantity: "trimmed elevator δe, 140–260 ft/s",
        unit: "deg",
        shape: Shape::Rows {
            input: "true airspeed",
            input_unit: "ft/s",
        },
        compute: stevens_elevator,
    },
    Case {
        id: "stevens.elevator_high",
        group: STEVENS,
        quantity: "trimmed elevator δe, 300–800 ft/s",
        unit: "deg",
        shape: Shape::Rows {
            input: "true airspeed",
            input_unit: "ft/s",
        },
        compute: stevens_elevator,
    },
    Case {
        id: "stevens.throttle_low",
        group: STEVENS,
        quantity: "trimmed throttle δt (PLA by Stevens's TGEAR), 140–260 ft/s",
        unit: "1",
        shape: Shape::Rows {
            input: "true airspeed",
            input_unit: "ft/s",
        },
        compute: stevens_throttle_rows,
    },
    Case {
        id: "stevens.throttle_high",
        group: STEVENS,
        quantity: "trimmed throttle δt (PLA by Stevens's TGEAR), 300–800 ft/s",
        unit: "1",
        shape: Shape::Rows {
            input: "true airspeed",
            input_unit: "ft/s",
        },
        compute: stevens_throttle_rows,
    },
    Case {
        id: "integrator.dopri5_order",
        group: ORDER,
        quantity: "observed order, Dormand–Prince 5",
        unit: "1",
        shape: Shape::Value,
        compute: dopri5_order,
    },
    Case {
        id: "integrator.rk4_order",
        group: ORDER,
        quantity: "observed order, RK4",
        unit: "1",
        shape: Shape::Value,
        compute: rk4_order,
    },
];

#[cfg(test)]
mod tests {
    use super::super::{parse_references, REFERENCES_TOML};
    use crate::units::G0_M_S2;

    /// The closed-form numbers of `references.toml` are the formulas of its comment,
    /// evaluated for the test rocket (T = 30 kN, Isp = 250 s, 1000 kg → 400 kg).
    #[test]
    fn vacuum_references_are_the_closed_form() {
        let refs = parse_references(REFERENCES_TOML, "x").unwrap();
        let (m0, mf, thrust) = (1000.0f64, 400.0f64, 30_000.0);
        let c = 250.0 * G0_M_S2;
        let mdot = thrust / c;
        let tb = (m0 - mf) / mdot;
        let v = c * (m0 / mf).ln() - G0_M_S2 * tb;
        let h = c * tb - c * mf / mdot * (m0 / mf).ln() - 0.5 * G0_M_S2 * tb * tb;
        let rel = |id: &str, x: f64| (refs.get(id).unwrap().values[0] - x).abs() / x;
        assert!(rel("vacuum.burnout_speed", v) < 1e-15);
        assert!(rel("vacuum.burnout_altitude", h) < 1e-15);
        assert!(rel("vacuum.apogee", h + v * v / (2.0 * G0_M_S2)) < 1e-15);
    }

    /// The measured Bella Lui flight against itself: RMS over its rows of
    /// v(t) − (z(t + s + h) − z(t + s − h))/(2h), divided by the peak v, with z linear
    /// between the fresh samples (the held repeats of the logger dropped) and only rows whose
    /// window lies inside the data. h = 0.15 s: the logger refreshes every 0.06–0.21 s
    /// (0.12 s for half the samples), so a shorter window differentiates the steps of the
    /// held altitude, and a longer one smears the burn-out knee at 2.4 s.
    fn bella_lui_self_consistency(data: &[(f64, f64, f64)], h: f64, s: f64) -> f64 {
        let mut fresh: Vec<(f64, f64)> = vec![(data[0].0, data[0].1)];
        let mut last = (data[0].1, data[0].2);
        for p in &data[1..] {
            if (p.1, p.2) != last {
                fresh.push((p.0, p.1));
                last = (p.1, p.2);
            }
        }
        let z = |t: f64| {
            let k = fresh.partition_point(|p| p.0 < t).clamp(1, fresh.len() - 1);
            let (a, b) = (fresh[k - 1], fresh[k]);
            a.1 + (t - a.0) / (b.0 - a.0) * (b.1 - a.1)
        };
        let (t0, t1) = (fresh[0].0, fresh[fresh.len() - 1].0);
        let peak = data.iter().map(|p| p.2).fold(0.0, f64::max);
        let (mut sum, mut n) = (0.0, 0usize);
        for p in data {
            let t = p.0 + s;
            if t - h < t0 || t + h > t1 {
                continue;
            }
            let d = (z(t + h) - z(t - h)) / (2.0 * h) - p.2;
            sum += d * d;
            n += 1;
        }
        (sum / n as f64).sqrt() / peak
    }

    /// The tolerance of `bella_lui.vertical_speed_rms` is the measured flight's own
    /// inconsistency: its vertical speed and the slope of its own altitude disagree by
    /// 3.98 % of the peak, and by up to 4.65 % when its approximate time stamps are allowed
    /// to be off by ±0.1 s (the source labels them "time approx"); a model cannot be held
    /// closer to one channel than the two channels agree. 5 % is that 4.65 % rounded up to
    /// one significant figure. (Wider windows give less: 2.8 % at h = 0.3 s, 3.9 % with the
    /// shift — the figure depends on h, which is why h is fixed by the logger's refresh
    /// interval above and not chosen here.)
    #[test]
    fn bella_lui_vertical_speed_tolerance_is_the_datas_own_inconsistency() {
        let refs = parse_references(REFERENCES_TOML, "x").unwrap();
        let data = super::bella_lui_measured().unwrap();
        let base = bella_lui_self_consistency(&data, 0.15, 0.0);
        assert!((base - 0.0398).abs() < 5e-4, "{base}");
        let worst = [-0.1, -0.05, 0.0, 0.05, 0.1]
            .iter()
            .map(|&s| bella_lui_self_consistency(&data, 0.15, s))
            .fold(0.0, f64::max);
        assert!((worst - 0.0465).abs() < 5e-4, "{worst}");
        let tol = refs
            .get("bella_lui.vertical_speed_rms")
            .unwrap()
            .tolerance
            .bound();
        assert!(tol >= worst && tol - worst < 0.005, "{tol} vs {worst}");
    }

    /// The recovery references are the closed forms of their comment, evaluated for the
    /// two-parachute rocket.
    #[test]
    fn recovery_references_are_the_closed_form() {
        let refs = parse_references(REFERENCES_TOML, "x").unwrap();
        let g = G0_M_S2;
        let (thrust, isp, mp, md, rho) = (20_000.0, 200.0, 50.0, 400.0, 1.2);
        let c = isp * g;
        let mdot = thrust / c;
        let tb = mp / mdot;
        let (m0, mf): (f64, f64) = (md + mp, md);
        let vb = c * (m0 / mf).ln() - g * tb;
        let hb = c * tb - c * mf / mdot * (m0 / mf).ln() - 0.5 * g * tb * tb;
        let (hap, tap) = (hb + vb * vb / (2.0 * g), tb + vb / g);
        let v1 = (2.0 * md * g / (rho * 20.0)).sqrt();
        let v2 = (2.0 * md * g / (rho * 400.0)).sqrt();
        let acosh_exp = |x: f64| x + (1.0 + (1.0 - (-2.0 * x).exp()).sqrt()).ln();
        let t_tr = tap + v1 / g * acosh_exp(g * (hap - 1000.0) / (v1 * v1));
        let t_de = t_tr + 2.0;
        let tau = t_de - tap;
        let h_de = hap - v1 * v1 / g * (g * tau / v1).cosh().ln();
        let v0 = v1 * (g * tau / v1).tanh();
        let cc = v2 / g * (v2 / v0).atanh();
        let ln_y = (g * cc / v2).sinh().ln() + g * h_de / (v2 * v2);
        let t_land = t_de + v2 / g * (ln_y + (1.0 + (1.0 + (-2.0 * ln_y).exp()).sqrt()).ln()) - cc;
        let rel = |id: &str, x: f64| (refs.get(id).unwrap().values[0] - x).abs() / x;
        assert!(rel("recovery.apogee", hap) < 1e-14);
        assert!(rel("recovery.main_trigger_time", t_tr) < 1e-14);
        assert!(rel("recovery.main_deploy_altitude", h_de) < 1e-14);
        assert!(rel("recovery.landing_time", t_land) < 1e-14);
        assert!(rel("recovery.terminal_speed", v2) < 1e-14);
    }
}
