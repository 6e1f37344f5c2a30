//! Round-Earth verification cases: NASA NESC atmospheric check-cases 1, 3–10 (spheres,
//! bricks, cannonballs; 7 and 8 in a steady wind and a linear wind shear) and 11–12 (the F-16
//! trimmed on the round Earth and flown 180 s) of NASA/TM-2015-218675, and the Coriolis
//! deflection of a vacuum drop.
//!
//! **NESC cases.** Each vehicle (`tests/fixtures/nesc/*.toml`) is flown by the round-Earth
//! 6-DOF (`analysis::round_earth`) from the case's initial state for 30 s, and every 1 s
//! the quantities the check-cases print (geodetic latitude, longitude and altitude, the
//! Earth-relative velocity in NED, the Euler angles relative to local NED, the body rates
//! relative to inertial space, Mach number, dynamic pressure, air density) are compared
//! with the values of every NASA simulation tool that prints them
//! (`tests/fixtures/nesc/atmos_NN_samples.csv`, copied from the check-case files
//! `Atmos_NN_sim_MM.csv` by `scripts/nesc_extract.py`). At each sample the tools' values
//! span [lo, hi]; the compared reference is the point of that spread nearest to ours,
//! clamp(ours, lo, hi), so the error is our distance outside the NASA spread (0 inside it)
//! and the case passes when that distance stays within the tolerance of
//! `references.toml`. Angles are compared on the circle (each tool's value is taken within
//! ±180° of ours).
//!
//! **Coriolis.** A body dropped from rest relative to the Earth at 30,000 ft above the
//! equator in vacuum lands east of the point below its release by x = ⅓ ω g t³ cos φ
//! (the first-order Coriolis deflection in a uniform field; Goldstein, *Classical
//! Mechanics*, 3rd ed., §4.10), t = √(2h/g).

use super::cases::{shared, vehicle, Context};
use super::{Case, CaseReference, Sample, Shape};
use crate::analysis::round_earth::{
    earth_eom, simulate_earth, trim_earth, EarthFlightConfig, EarthSample, EarthTrimRequest,
};
use crate::integrate::Tolerances;
use crate::model::Vehicle;
use crate::physics::aero::Controls;
use crate::physics::earth::{Earth, Geodetic};
use crate::physics::eom::Eom;
use crate::physics::eom_ecef::{EcefInitial, RateFrame};
use crate::physics::turbulence::Disturbance;
use crate::physics::wind::{AltitudeReference, WindProfile, WindRow};
use crate::units::{FT_M, LBF_N, SLUG_KG};
use nalgebra::Vector3;

const SPHERE_TOML: &str = include_str!("../../tests/fixtures/nesc/sphere.toml");
const SPHERE_DRAGLESS_TOML: &str = include_str!("../../tests/fixtures/nesc/sphere_dragless.toml");
const BRICK_DAMPED_TOML: &str = include_str!("../../tests/fixtures/nesc/brick_damped.toml");

/// One NESC case: its vehicle, Earth, initial state and reference samples.
struct NescCase {
    /// Check-case number.
    number: u8,
    vehicle: (&'static str, &'static str),
    earth: Earth,
    /// Initial (NED velocity ft/s, ψ deg, rates deg/s, rates' frame, altitude ft).
    velocity_ned_ft_s: [f64; 3],
    heading_deg: f64,
    rates_deg_s: [f64; 3],
    rates_relative_to: RateFrame,
    altitude_ft: f64,
    /// Steady wind rows (altitude ft MSL, speed ft/s, direction it blows from deg); empty:
    /// still air.
    wind: &'static [[f64; 3]],
    samples_csv: &'static str,
}

/// Cases 1–6: dropped from rest relative to the Earth at 30,000 ft above (0°, 0°), attitude
/// level and north, with the given body rates relative to inertial space.
const fn dropped(
    number: u8,
    vehicle: (&'static str, &'static str),
    earth: Earth,
    rates_deg_s: [f64; 3],
    samples_csv: &'static str,
) -> NescCase {
    NescCase {
        number,
        vehicle,
        earth,
        velocity_ned_ft_s: [0.0; 3],
        heading_deg: 0.0,
        rates_deg_s,
        rates_relative_to: RateFrame::Inertial,
        altitude_ft: 30_000.0,
        wind: &[],
        samples_csv,
    }
}

/// Cases 7–8: case 6 (the sphere dropped on WGS-84) in a steady wind.
const fn in_wind(number: u8, wind: &'static [[f64; 3]], samples_csv: &'static str) -> NescCase {
    NescCase {
        wind,
        ..dropped(number, SPHERE, Earth::WGS84, [0.0; 3], samples_csv)
    }
}

/// Case 7's wind: 20 ft/s from due west at every altitude (NESC check-case table, as the
/// Atmos_07 files show it: Mach 0.0201 = 20 ft/s over a = 994.854 ft/s at t = 0).
const WIND_07: &[[f64; 3]] = &[[0.0, 20.0, 270.0]];

/// Case 8's wind: an east component linear in altitude, −20 ft/s at 0 ft to +70 ft/s at
/// 30,000 ft (the shear of nasa/simupy-flight's case 8; the Atmos_08 files agree: Mach
/// 0.07036 = 70 ft/s at t = 0), as the profile (0 ft, 20 ft/s from the east), calm at
/// 20/90 × 30,000 ft, (30,000 ft, 70 ft/s from the west): linear per component between rows.
const WIND_08: &[[f64; 3]] = &[
    [0.0, 20.0, 90.0],
    [20.0 / 90.0 * 30_000.0, 0.0, 270.0],
    [30_000.0, 70.0, 270.0],
];

/// Cases 9–10: the sphere shot from (0°, 0°, 0 ft) on WGS-84, at rest in attitude relative
/// to the Earth, pointing along its horizontal velocity.
const fn cannonball(
    number: u8,
    velocity_ned_ft_s: [f64; 3],
    heading_deg: f64,
    samples_csv: &'static str,
) -> NescCase {
    NescCase {
        number,
        vehicle: SPHERE,
        earth: Earth::WGS84,
        velocity_ned_ft_s,
        heading_deg,
        rates_deg_s: [0.0; 3],
        rates_relative_to: RateFrame::Earth,
        altitude_ft: 0.0,
        wind: &[],
        samples_csv,
    }
}

const SPHERE: (&str, &str) = (SPHERE_TOML, "nesc/sphere.toml");
const TUMBLE_DEG_S: [f64; 3] = [10.0, 20.0, 30.0];

/// The nine sphere and brick cases, in the order of `Context::nesc_earth`.
static NESC_CASES: [NescCase; 9] = [
    dropped(
        1,
        (SPHERE_DRAGLESS_TOML, "nesc/sphere_dragless.toml"),
        Earth::WGS84,
        [0.0; 3],
        include_str!("../../tests/fixtures/nesc/atmos_01_samples.csv"),
    ),
    dropped(
        3,
        (BRICK_DAMPED_TOML, "nesc/brick_damped.toml"),
        Earth::WGS84,
        TUMBLE_DEG_S,
        include_str!("../../tests/fixtures/nesc/atmos_03_samples.csv"),
    ),
    dropped(
        4,
        SPHERE,
        Earth::SPHERE_FIXED,
        TUMBLE_DEG_S,
        include_str!("../../tests/fixtures/nesc/atmos_04_samples.csv"),
    ),
    dropped(
        5,
        SPHERE,
        Earth::SPHERE,
        TUMBLE_DEG_S,
        include_str!("../../tests/fixtures/nesc/atmos_05_samples.csv"),
    ),
    dropped(
        6,
        SPHERE,
        Earth::WGS84,
        [0.0; 3],
        include_str!("../../tests/fixtures/nesc/atmos_06_samples.csv"),
    ),
    in_wind(
        7,
        WIND_07,
        include_str!("../../tests/fixtures/nesc/atmos_07_samples.csv"),
    ),
    in_wind(
        8,
        WIND_08,
        include_str!("../../tests/fixtures/nesc/atmos_08_samples.csv"),
    ),
    cannonball(
        9,
        [0.0, 1000.0, -1000.0],
        90.0,
        include_str!("../../tests/fixtures/nesc/atmos_09_samples.csv"),
    ),
    cannonball(
        10,
        [1000.0, 0.0, -1000.0],
        0.0,
        include_str!("../../tests/fixtures/nesc/atmos_10_samples.csv"),
    ),
];

/// Duration of every NESC atmospheric case, s.
const NESC_DURATION_S: f64 = 30.0;

/// Integration tolerances of the NESC runs: rtol 1e-12 holds the 30 s position to ~1e-6 ft,
/// far below the NASA tools' spread.
fn nesc_tolerances() -> Tolerances {
    Tolerances {
        rtol: 1e-12,
        atol: 1e-12,
        ..Default::default()
    }
}

/// The vehicle's round-Earth equations on `earth`.
fn earth_vehicle(
    text: &str,
    name: &str,
    earth: Earth,
) -> Result<crate::physics::eom_ecef::EcefEom, String> {
    let Vehicle::Aircraft(ac) = vehicle(text, name, &[])? else {
        return Err(format!("{name} is not an aircraft"));
    };
    let eom = Eom::new(&ac).map_err(|e| e.to_string())?;
    earth_eom(&eom, earth).map_err(|e| e.to_string())
}

/// A case's wind rows (ft, ft/s, deg) as a profile above sea level; `None` for still air.
fn nesc_wind(rows: &[[f64; 3]]) -> Result<Option<WindProfile>, String> {
    if rows.is_empty() {
        return Ok(None);
    }
    let rows = rows
        .iter()
        .map(|r| WindRow {
            altitude_m: r[0] * FT_M,
            speed_m_s: r[1] * FT_M,
            from_rad: r[2].to_radians(),
        })
        .collect();
    WindProfile::new(rows, AltitudeReference::SeaLevel)
        .map(Some)
        .map_err(|e| e.to_string())
}

/// Fly case `k` of [`NESC_CASES`] (once per context): samples every 1 s, 0–30 s.
fn nesc_run(ctx: &Context, k: usize) -> Result<&Vec<EarthSample>, String> {
    shared(&ctx.nesc_earth[k], || {
        let c = &NESC_CASES[k];
        let eom = earth_vehicle(c.vehicle.0, c.vehicle.1, c.earth)?;
        let cfg = EarthFlightConfig {
            initial: EcefInitial {
                position: Geodetic {
                    latitude_rad: 0.0,
                    longitude_rad: 0.0,
                    altitude_m: c.altitude_ft * FT_M,
                },
                velocity_ned_m_s: Vector3::from(c.velocity_ned_ft_s) * FT_M,
                euler_ned_rad: Vector3::new(0.0, 0.0, c.heading_deg.to_radians()),
                rates_body_rad_s: Vector3::from(c.rates_deg_s).map(f64::to_radians),
                rates_relative_to: c.rates_relative_to,
            },
            controls: Controls::default(),
            schedule: None,
            temperature_offset_k: 0.0,
            duration_s: NESC_DURATION_S,
            output_dt_s: 1.0,
            tolerances: nesc_tolerances(),
            disturbance: nesc_wind(c.wind)?.map(|w| Disturbance {
                wind: Some(w),
                ..Default::default()
            }),
        };
        let mut out = Vec::with_capacity(31);
        let r = simulate_earth(&eom, &cfg, &mut |s| out.push(*s)).map_err(|e| e.to_string())?;
        if let Some(t) = r.ground_contact_s {
            return Err(format!(
                "NESC case {}: ground contact at t = {t} s",
                c.number
            ));
        }
        Ok(out)
    })
}

/// A compared quantity: the check-case columns, labels, NESC unit and our values.
pub(super) struct Quantity {
    pub name: &'static str,
    pub unit: &'static str,
    columns: &'static [&'static str],
    labels: &'static [&'static str],
    /// Compare on the circle (degrees).
    angle: bool,
    ours: fn(&EarthSample) -> [f64; 3],
}

const PSF_PA: f64 = LBF_N / (FT_M * FT_M);
const SLUG_FT3_KG_M3: f64 = SLUG_KG / (FT_M * FT_M * FT_M);

pub(super) const QUANTITIES: [Quantity; 8] = [
    Quantity {
        name: "geodetic latitude and longitude",
        unit: "deg",
        columns: &["latitude_deg", "longitude_deg"],
        labels: &["latitude", "longitude"],
        angle: true,
        ours: |s| {
            [
                s.geodetic.latitude_rad.to_degrees(),
                s.geodetic.longitude_rad.to_degrees(),
                0.0,
            ]
        },
    },
    Quantity {
        name: "altitude above the ellipsoid (MSL)",
        unit: "ft",
        columns: &["altitudeMsl_ft"],
        labels: &["altitude"],
        angle: false,
        ours: |s| [s.geodetic.altitude_m / FT_M, 0.0, 0.0],
    },
    Quantity {
        name: "Earth-relative velocity, NED",
        unit: "ft/s",
        columns: &[
            "feVelocity_ft_s_X",
            "feVelocity_ft_s_Y",
            "feVelocity_ft_s_Z",
        ],
        labels: &["v_north", "v_east", "v_down"],
        angle: false,
        ours: |s| (s.velocity_ned_m_s / FT_M).into(),
    },
    Quantity {
        name: "Euler angles ψ, θ, φ relative to local NED",
        unit: "deg",
        columns: &[
            "eulerAngle_deg_Yaw",
            "eulerAngle_deg_Pitch",
            "eulerAngle_deg_Roll",
        ],
        labels: &["yaw", "pitch", "roll"],
        angle: true,
        ours: |s| {
            let e = s.six.euler_rad.map(f64::to_degrees);
            [e.z, e.y, e.x]
        },
    },
    Quantity {
        name: "body rates p, q, r relative to inertial space",
        unit: "deg/s",
        columns: &[
            "bodyAngularRateWrtEi_deg_s_Roll",
            "bodyAngularRateWrtEi_deg_s_Pitch",
            "bodyAngularRateWrtEi_deg_s_Yaw",
        ],
        labels: &["p", "q", "r"],
        angle: false,
        ours: |s| {
            [
                s.six.x[3].to_degrees(),
                s.six.x[4].to_degrees(),
                s.six.x[5].to_degrees(),
            ]
        },
    },
    Quantity {
        name: "Mach number",
        unit: "1",
        columns: &["mach"],
        labels: &["Mach"],
        angle: false,
        ours: |s| [s.mach, 0.0, 0.0],
    },
    Quantity {
        name: "dynamic pressure",
        unit: "lbf/ft²",
        columns: &["dynamicPressure_lbf_ft2"],
        labels: &["q̄"],
        angle: false,
        ours: |s| [s.dynamic_pressure_pa / PSF_PA, 0.0, 0.0],
    },
    Quantity {
        name: "air density",
        unit: "slug/ft³",
        columns: &["airDensity_slug_ft3"],
        labels: &["ρ"],
        angle: false,
        ours: |s| [s.density_kg_m3 / SLUG_FT3_KG_M3, 0.0, 0.0],
    },
];

/// One row of a samples file: tool, time, the value of each column (if printed).
struct Row {
    sim: String,
    t_s: f64,
    values: Vec<Option<f64>>,
}

fn parse_samples(text: &str, name: &str) -> Result<(Vec<String>, Vec<Row>), String> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{name}: empty"))?
        .split(',')
        .map(str::to_string)
        .collect();
    if header.len() < 3 || header[0] != "sim" || header[1] != "time" {
        return Err(format!("{name}: the header must start with sim,time"));
    }
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != header.len() {
            return Err(format!(
                "{name} line {}: {} cells, the header has {}",
                i + 2,
                cells.len(),
                header.len()
            ));
        }
        let num = |c: &str| -> Result<Option<f64>, String> {
            if c.is_empty() {
                Ok(None)
            } else {
                c.parse::<f64>()
                    .map(Some)
                    .map_err(|e| format!("{name} line {}: `{c}`: {e}", i + 2))
            }
        };
        let t_s = num(cells[1])?.ok_or_else(|| format!("{name} line {}: no time", i + 2))?;
        let values = cells[2..]
            .iter()
            .map(|c| num(c))
            .collect::<Result<_, _>>()?;
        rows.push(Row {
            sim: cells[0].to_string(),
            t_s,
            values,
        });
    }
    Ok((header[2..].to_vec(), rows))
}

/// Our samples of quantity `qty` in case `case` against the NASA tools' spread.
fn nesc_compare(ctx: &Context, case: usize, qty: usize) -> Result<Vec<Sample>, String> {
    let c = &NESC_CASES[case];
    compare(nesc_run(ctx, case)?, c.number, c.samples_csv, qty)
}

/// Our samples `ours` of quantity `qty` against the spread of the NASA tools of check-case
/// `number` (`samples_csv`) at the same times.
fn compare(
    ours: &[EarthSample],
    number: u8,
    samples_csv: &str,
    qty: usize,
) -> Result<Vec<Sample>, String> {
    let q = &QUANTITIES[qty];
    let name = format!("atmos_{number:02}_samples.csv");
    let (columns, rows) = parse_samples(samples_csv, &name)?;
    let col: Vec<usize> = q
        .columns
        .iter()
        .map(|want| {
            columns
                .iter()
                .position(|h| h == want)
                .ok_or_else(|| format!("{name}: no column {want}"))
        })
        .collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for s in ours {
        let mine = (q.ours)(s);
        let at_t: Vec<&Row> = rows
            .iter()
            .filter(|r| (r.t_s - s.six.t_s).abs() < 1e-6)
            .collect();
        for (k, &ci) in col.iter().enumerate() {
            let mut tools: Vec<(&str, f64)> = at_t
                .iter()
                .filter_map(|r| r.values[ci].map(|v| (r.sim.as_str(), v)))
                .collect();
            if q.angle {
                for (_, v) in tools.iter_mut() {
                    *v = mine[k] + (*v - mine[k] + 180.0).rem_euclid(360.0) - 180.0;
                }
            }
            if tools.len() < 2 {
                continue; // no spread at this time
            }
            let lo = tools.iter().map(|t| t.1).fold(f64::INFINITY, f64::min);
            let hi = tools.iter().map(|t| t.1).fold(f64::NEG_INFINITY, f64::max);
            out.push(Sample {
                label: format!(
                    "t = {} s, {} (NASA {} tools: {lo:.10e} … {hi:.10e})",
                    s.six.t_s,
                    q.labels[k],
                    tools.len()
                ),
                reference: mine[k].clamp(lo, hi),
                ours: mine[k],
            });
        }
    }
    if out.is_empty() {
        return Err(format!("case {number}: no two tools print {}", q.name));
    }
    Ok(out)
}

fn nesc_quantity<const CASE: usize, const QTY: usize>(
    ctx: &Context,
    _: &CaseReference,
) -> Result<Vec<Sample>, String> {
    nesc_compare(ctx, CASE, QTY)
}

pub(super) const NESC_GROUP: &str =
    "NESC check-cases 1, 3–10: round-Earth 6-DOF against the NASA tools' spread";

macro_rules! nesc_quantities {
    ($($num:literal => $k:literal),* $(,)?) => {
        [$(
            nesc_case!($num, $k, 0, "latlon"),
            nesc_case!($num, $k, 1, "altitude"),
            nesc_case!($num, $k, 2, "velocity"),
            nesc_case!($num, $k, 3, "euler"),
            nesc_case!($num, $k, 4, "rates"),
            nesc_case!($num, $k, 5, "mach"),
            nesc_case!($num, $k, 6, "qbar"),
            nesc_case!($num, $k, 7, "density"),
        )*]
    };
}

macro_rules! nesc_case {
    ($num:literal, $k:literal, $q:literal, $id:literal) => {
        Case {
            id: concat!("nesc", $num, ".", $id),
            group: NESC_GROUP,
            quantity: QUANTITIES[$q].name,
            unit: QUANTITIES[$q].unit,
            shape: Shape::Data(concat!(
                "NESC Atmos_",
                $num,
                " tools' spread every 1 s, 0–30 s (tests/fixtures/nesc/atmos_",
                $num,
                "_samples.csv)"
            )),
            compute: nesc_quantity::<$k, $q>,
        }
    };
}

/// The NESC round-Earth cases, 8 quantities per check-case.
pub(super) static NESC_CASE_LIST: [Case; 72] = nesc_quantities!(
    "01" => 0, "03" => 1, "04" => 2, "05" => 3, "06" => 4, "07" => 5, "08" => 6, "09" => 7,
    "10" => 8,
);

// ---------------------------------------------------------------------------------------
// NESC cases 11 and 12: the F-16 (aircraft/f16_nesc.toml, model = "tables" from the NESC
// DAVE-ML package) trimmed wings-level on the rotating WGS-84 Earth at the case's start —
// 36.019167° N, 75.674444° W (the tools' first rows), a 45° true heading, 10,013 ft and
// 400√2 ft/s (case 11) or 30,013 ft and 2000 ft/s (case 12) — and flown 180 s with the
// trim controls held, compared every 5 s with sim_02 and sim_04 (the two tools whose files
// cover 180 s: tests/fixtures/nesc/atmos_11_samples.csv, atmos_12_samples.csv).

/// (check-case, samples) of the two F-16 flights, in the order of `Context::nesc_f16`.
const F16_CASES: [(u8, &str); 2] = [
    (
        11,
        include_str!("../../tests/fixtures/nesc/atmos_11_samples.csv"),
    ),
    (
        12,
        include_str!("../../tests/fixtures/nesc/atmos_12_samples.csv"),
    ),
];

/// Start of both F-16 cases: geodetic latitude and longitude, deg, true heading, deg.
const F16_START_DEG: [f64; 3] = [36.019_166_666_7, -75.674_444_444_4, 45.0];

/// Duration of the F-16 flights, s.
pub(super) const F16_DURATION_S: f64 = 180.0;

/// The F-16 of case 11 or 12 trimmed on the round, rotating Earth (from the flat-Earth trim
/// of the `f16.*` cases), ready to fly.
pub(super) fn f16_trimmed(
    ctx: &Context,
    k: usize,
) -> Result<
    (
        crate::physics::eom_ecef::EcefEom,
        crate::analysis::round_earth::EarthTrim,
    ),
    String,
> {
    let (number, _) = F16_CASES[k];
    let (h_ft, v_ft_s) = if number == 11 {
        (10_013.0, 400.0 * std::f64::consts::SQRT_2)
    } else {
        (30_013.0, 2000.0)
    };
    let ac = super::cases::f16(ctx)?;
    let flat = super::cases::f16_case(ctx, number)?;
    let eom = Eom::new(ac).map_err(|e| e.to_string())?;
    let eom = earth_eom(&eom, Earth::WGS84).map_err(|e| e.to_string())?;
    let req = EarthTrimRequest {
        position: Geodetic {
            latitude_rad: F16_START_DEG[0].to_radians(),
            longitude_rad: F16_START_DEG[1].to_radians(),
            altitude_m: h_ft * FT_M,
        },
        airspeed_m_s: v_ft_s * FT_M,
        heading_rad: F16_START_DEG[2].to_radians(),
        guess_alpha_rad: flat.alpha_rad,
        guess_controls: flat.controls,
        temperature_offset_k: 0.0,
        wind: None,
        follow_local_level: false,
    };
    let trim = trim_earth(&eom, &req).map_err(|e| e.to_string())?;
    Ok((eom, trim))
}

/// Fly F-16 case `k` of [`F16_CASES`] (once per context): samples every 5 s, 0–180 s.
fn f16_run(ctx: &Context, k: usize) -> Result<&Vec<EarthSample>, String> {
    shared(&ctx.nesc_f16[k], || {
        let (eom, trim) = f16_trimmed(ctx, k)?;
        let cfg = EarthFlightConfig {
            initial: trim.initial,
            controls: trim.controls,
            schedule: None,
            temperature_offset_k: 0.0,
            duration_s: F16_DURATION_S,
            output_dt_s: 5.0,
            // rtol 1e-10 holds 180 s of the trimmed flight to ~1e-5 ft (halving it changes
            // no compared digit), far below the tools' spread
            tolerances: Tolerances {
                rtol: 1e-10,
                atol: 1e-10,
                ..Default::default()
            },
            disturbance: None,
        };
        let mut out = Vec::with_capacity(37);
        let r = simulate_earth(&eom, &cfg, &mut |s| out.push(*s)).map_err(|e| e.to_string())?;
        if let Some(t) = r.ground_contact_s {
            return Err(format!(
                "NESC case {}: ground contact at t = {t} s",
                F16_CASES[k].0
            ));
        }
        Ok(out)
    })
}

fn f16_quantity<const CASE: usize, const QTY: usize>(
    ctx: &Context,
    _: &CaseReference,
) -> Result<Vec<Sample>, String> {
    let (number, csv) = F16_CASES[CASE];
    compare(f16_run(ctx, CASE)?, number, csv, QTY)
}

pub(super) const F16_GROUP: &str =
    "NESC check-cases 11, 12: F-16 (DAVE-ML tables) trimmed on the round Earth, 180 s, against the NASA tools' spread";

macro_rules! f16_quantities {
    ($($num:literal => $k:literal),* $(,)?) => {
        [$(
            f16_case!($num, $k, 0, "latlon"),
            f16_case!($num, $k, 1, "altitude"),
            f16_case!($num, $k, 2, "velocity"),
            f16_case!($num, $k, 3, "euler"),
            f16_case!($num, $k, 4, "rates"),
            f16_case!($num, $k, 5, "mach"),
            f16_case!($num, $k, 7, "density"),
        )*]
    };
}

macro_rules! f16_case {
    ($num:literal, $k:literal, $q:literal, $id:literal) => {
        Case {
            id: concat!("nesc", $num, ".", $id),
            group: F16_GROUP,
            quantity: QUANTITIES[$q].name,
            unit: QUANTITIES[$q].unit,
            shape: Shape::Data(concat!(
                "NESC Atmos_",
                $num,
                " sim_02 and sim_04 every 5 s, 0–180 s (tests/fixtures/nesc/atmos_",
                $num,
                "_samples.csv)"
            )),
            compute: f16_quantity::<$k, $q>,
        }
    };
}

/// The F-16 cases, 7 quantities each (dynamic pressure: only sim_04 prints it).
pub(super) static F16_CASE_LIST: [Case; 14] = f16_quantities!("11" => 0, "12" => 1);

// ---------------------------------------------------------------------------------------
// Coriolis: a vacuum drop from 30,000 ft at the equator.

/// Drop height, ft.
pub(super) const CORIOLIS_DROP_FT: f64 = 30_000.0;

/// The drop: dragless sphere on rotating WGS-84, from rest relative to the Earth at
/// (0°, 0°, 30,000 ft) to the ground. Returns (east displacement of the impact point
/// along the equator, m; fall time, s).
fn coriolis_drop(ctx: &Context) -> Result<(f64, f64), String> {
    shared(&ctx.coriolis, || {
        let earth = Earth::WGS84;
        let eom = earth_vehicle(SPHERE_DRAGLESS_TOML, "nesc/sphere_dragless.toml", earth)?;
        let cfg = EarthFlightConfig {
            initial: EcefInitial {
                position: Geodetic {
                    latitude_rad: 0.0,
                    longitude_rad: 0.0,
                    altitude_m: CORIOLIS_DROP_FT * FT_M,
                },
                velocity_ned_m_s: Vector3::zeros(),
                euler_ned_rad: Vector3::zeros(),
                rates_body_rad_s: Vector3::zeros(),
                rates_relative_to: RateFrame::Earth,
            },
            controls: Controls::default(),
            schedule: None,
            temperature_offset_k: 0.0,
            duration_s: 120.0,
            output_dt_s: 1.0,
            tolerances: nesc_tolerances(),
            disturbance: None,
        };
        let mut last = None;
        let r = simulate_earth(&eom, &cfg, &mut |s| last = Some(*s)).map_err(|e| e.to_string())?;
        let t = r
            .ground_contact_s
            .ok_or("the drop did not reach the ground in 120 s")?;
        let s = last.ok_or("no sample")?;
        Ok((s.geodetic.longitude_rad * earth.equatorial_radius_m, t))
    })
    .copied()
}

fn coriolis_east(ctx: &Context, r: &CaseReference) -> Result<Vec<Sample>, String> {
    let (x, t) = coriolis_drop(ctx)?;
    Ok(vec![Sample {
        label: format!("impact after {t:.3} s"),
        reference: r.values[0],
        ours: x,
    }])
}

pub(super) static CORIOLIS_CASES: [Case; 1] = [Case {
    id: "coriolis.drop_east",
    group: "Coriolis: vacuum drop from 30,000 ft at the equator",
    quantity: "eastward deflection at impact",
    unit: "m",
    shape: Shape::Value,
    compute: coriolis_east,
}];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::{parse_references, REFERENCES_TOML};

    /// The Coriolis reference of `references.toml` is the closed form of its comment:
    /// x = ⅓ ω ḡ t³, t = √(2h/ḡ), ḡ the mean of the effective gravity (J2 gravitation minus
    /// the centrifugal term, both radial at the equator) at 30,000 ft and at the surface.
    #[test]
    fn coriolis_reference_is_the_closed_form() {
        let e = Earth::WGS84;
        let g_eff = |h_m: f64| {
            let r = e.ecef_from_geodetic(&Geodetic {
                latitude_rad: 0.0,
                longitude_rad: 0.0,
                altitude_m: h_m,
            });
            -e.gravity_ecef_m_s2(&r).x
        };
        let h = CORIOLIS_DROP_FT * FT_M;
        let g = 0.5 * (g_eff(h) + g_eff(0.0));
        let t = (2.0 * h / g).sqrt();
        let x = e.rotation_rad_s * g * t.powi(3) / 3.0;
        let refs = parse_references(REFERENCES_TOML, "x").unwrap();
        let v = refs.get("coriolis.drop_east").unwrap().values[0];
        assert!(
            (v - x).abs() < 5e-4,
            "references.toml {v} vs closed form {x}"
        );
    }

    #[test]
    fn sample_files_parse_and_hold_every_second() {
        for c in &NESC_CASES {
            let (cols, rows) = parse_samples(c.samples_csv, "x").unwrap();
            assert!(cols.iter().any(|h| h == "altitudeMsl_ft"));
            let tools: std::collections::BTreeSet<&str> =
                rows.iter().map(|r| r.sim.as_str()).collect();
            assert!(tools.len() >= 3, "case {}: {tools:?}", c.number);
            assert_eq!(rows.len(), 31 * tools.len());
        }
        for (_, csv) in F16_CASES {
            let (_, rows) = parse_samples(csv, "x").unwrap();
            assert_eq!(rows.len(), 2 * 37, "sim_02 and sim_04, every 5 s to 180 s");
        }
    }

    /// The wind acts and the comparison sees it: case 6 is case 7 without the wind, and its
    /// flight lies outside case 7's spread by far more than the tolerance (0.002 ft/s: the
    /// tools' sphere drifts 4.7 ft/s east by 30 s, ours without the wind only the Coriolis
    /// 2.1 ft/s), while case 7's own flight is inside.
    #[test]
    fn case_7_without_its_wind_leaves_the_spread() {
        let ctx = Context::default();
        let (k6, k7) = (4, 5);
        assert_eq!((NESC_CASES[k6].number, NESC_CASES[k7].number), (6, 7));
        let worst = |k: usize| {
            compare(nesc_run(&ctx, k).unwrap(), 7, NESC_CASES[k7].samples_csv, 2)
                .unwrap()
                .iter()
                .map(|s| (s.ours - s.reference).abs())
                .fold(0.0, f64::max)
        };
        assert!(worst(k6) > 2.0, "still air: {} ft/s", worst(k6));
        assert!(worst(k7) < 2e-3, "in the wind: {} ft/s", worst(k7));
    }

    /// Case 8's profile is the linear east shear −20 + 90 h/30,000 ft/s of its comment.
    #[test]
    fn case_8_wind_is_the_linear_shear() {
        let p = nesc_wind(WIND_08).unwrap().unwrap();
        for h_ft in [0.0, 3000.0, 6666.0, 6667.0, 15_000.0, 29_999.0] {
            let e = p.wind_ned_m_s(h_ft * FT_M).y / FT_M;
            let want = -20.0 + 90.0 * h_ft / 30_000.0;
            assert!((e - want).abs() < 1e-9, "{h_ft} ft: {e} vs {want}");
        }
        assert!(nesc_wind(&[]).unwrap().is_none());
    }
}
