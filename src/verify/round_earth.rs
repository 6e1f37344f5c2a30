//! Round-Earth verification cases: NASA NESC atmospheric check-cases 1, 3, 4, 5, 6, 9 and
//! 10 (NASA/TM-2015-218675), and the Coriolis deflection of a vacuum drop.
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
use crate::analysis::round_earth::{earth_eom, simulate_earth, EarthFlightConfig, EarthSample};
use crate::integrate::Tolerances;
use crate::model::Vehicle;
use crate::physics::aero::Controls;
use crate::physics::earth::{Earth, Geodetic};
use crate::physics::eom::Eom;
use crate::physics::eom_ecef::{EcefInitial, RateFrame};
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
        samples_csv,
    }
}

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
        samples_csv,
    }
}

const SPHERE: (&str, &str) = (SPHERE_TOML, "nesc/sphere.toml");
const TUMBLE_DEG_S: [f64; 3] = [10.0, 20.0, 30.0];

/// The seven cases, in the order of `Context::nesc_earth`.
static NESC_CASES: [NescCase; 7] = [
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
            disturbance: None,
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
    let q = &QUANTITIES[qty];
    let ours = nesc_run(ctx, case)?;
    let name = format!("atmos_{:02}_samples.csv", c.number);
    let (columns, rows) = parse_samples(c.samples_csv, &name)?;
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
        return Err(format!("case {}: no tool prints {}", c.number, q.name));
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
    "NESC check-cases 1, 3–6, 9, 10: round-Earth 6-DOF against the NASA tools' spread";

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
pub(super) static NESC_CASE_LIST: [Case; 56] = nesc_quantities!(
    "01" => 0, "03" => 1, "04" => 2, "05" => 3, "06" => 4, "09" => 5, "10" => 6,
);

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
    }
}
