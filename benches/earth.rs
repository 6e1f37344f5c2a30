//! Round-Earth 6-DOF benchmarks (`analysis::round_earth`, ECEF on rotating WGS-84 with J2):
//! the Boeing 747 of aircraft/b747.toml from its level trim at 40,000 ft for 180 s with
//! 100 Hz output (18,001 samples), rtol 1e-10 — the same run as `flightmech orient
//! aircraft/b747.toml --six-dof --earth wgs84 --duration "180 s" --dt "0.01 s"` without
//! the CSV writing — next to the same flight on the flat Earth; and NESC check-case 9
//! (the cannonball, 30 s, rtol 1e-12, as `flightmech verify` flies it); and NESC check-case
//! 11, the F-16 of aircraft/f16_nesc.toml (DAVE-ML tables) trimmed on the rotating Earth
//! and flown 180 s with 100 Hz output at the CLI's default tolerances (the run of
//! `flightmech orient aircraft/f16_nesc.toml --six-dof --earth wgs84 --latitude 36.019167deg
//! --longitude -75.674444deg --heading 45deg --duration "180 s" --dt "0.01 s"`). Prints the
//! step and RHS counts; the real-time factor is 180 s over the measured time.

use criterion::{criterion_group, criterion_main, Criterion};
use flightmech::analysis::orient::{simulate_six_dof, SixDofConfig};
use flightmech::analysis::round_earth::{
    earth_eom, initial_from_flat, simulate_earth, trim_earth, EarthFlightConfig, EarthTrimRequest,
};
use flightmech::analysis::trim::{TrimCondition, TrimRequest, Trimmer};
use flightmech::integrate::Tolerances;
use flightmech::physics::earth::{Earth, Geodetic};
use flightmech::physics::eom::Eom;
use flightmech::physics::eom_ecef::{EcefInitial, RateFrame};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Duration;

fn b747_180s(c: &mut Criterion) {
    let ac = flightmech::input::vehicle::load_aircraft(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/b747.toml"
    )))
    .unwrap();
    let v = match ac.condition.airspeed {
        flightmech::model::AirspeedSpec::Tas(v) => v,
        _ => panic!("b747's [condition] gives a true airspeed"),
    };
    let cond = TrimCondition {
        request: TrimRequest::Level,
        airspeed_m_s: v,
        altitude_m: ac.condition.altitude_m,
        temperature_offset_k: ac.condition.temperature_offset_k,
    };
    let trim = Trimmer::new(&ac).unwrap().trim(&cond, None).unwrap();
    let eom = Eom::new(&ac).unwrap();
    let tolerances = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    };
    let flat = SixDofConfig {
        x0: trim.state,
        controls: trim.controls,
        schedule: None,
        temperature_offset_k: 0.0,
        duration_s: 180.0,
        output_dt_s: 0.01,
        tolerances,
    };
    let earth = earth_eom(&eom, Earth::WGS84).unwrap();
    let round = EarthFlightConfig {
        initial: initial_from_flat(
            &trim.state,
            Geodetic {
                latitude_rad: 37.6f64.to_radians(),
                longitude_rad: (-122.4f64).to_radians(),
                altitude_m: -trim.state[12],
            },
            45f64.to_radians(),
        ),
        controls: trim.controls,
        schedule: None,
        temperature_offset_k: 0.0,
        duration_s: 180.0,
        output_dt_s: 0.01,
        tolerances,
        disturbance: None,
    };
    let r = simulate_earth(&earth, &round, &mut |_| {}).unwrap();
    eprintln!(
        "b747 WGS-84 180 s, 100 Hz output: {} accepted steps, {} rejected, {} RHS evaluations, {} samples",
        r.stats.accepted, r.stats.rejected, r.stats.rhs_evals, r.samples
    );
    let r = simulate_six_dof(&eom, &flat, &mut |_| {}).unwrap();
    eprintln!(
        "b747 flat 180 s, 100 Hz output: {} accepted steps, {} rejected, {} RHS evaluations, {} samples",
        r.stats.accepted, r.stats.rejected, r.stats.rhs_evals, r.samples
    );
    let mut g = c.benchmark_group("earth_six_dof");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("b747_wgs84_180s_dt0.01_rtol1e-10", |b| {
        b.iter(|| {
            let r = simulate_earth(&earth, black_box(&round), &mut |s| {
                black_box(s);
            })
            .unwrap();
            black_box(r.last)
        })
    });
    g.bench_function("b747_flat_180s_dt0.01_rtol1e-10", |b| {
        b.iter(|| {
            let r = simulate_six_dof(&eom, black_box(&flat), &mut |s| {
                black_box(s);
            })
            .unwrap();
            black_box(r.last)
        })
    });
    g.finish();
}

fn nesc_cannonball(c: &mut Criterion) {
    let ac = flightmech::input::vehicle::load_aircraft(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/nesc/sphere.toml"
    )))
    .unwrap();
    let earth = earth_eom(&Eom::new(&ac).unwrap(), Earth::WGS84).unwrap();
    let ft = flightmech::units::FT_M;
    let cfg = EarthFlightConfig {
        initial: EcefInitial {
            position: Geodetic {
                latitude_rad: 0.0,
                longitude_rad: 0.0,
                altitude_m: 0.0,
            },
            velocity_ned_m_s: Vector3::new(0.0, 1000.0 * ft, -1000.0 * ft),
            euler_ned_rad: Vector3::new(0.0, 0.0, 90f64.to_radians()),
            rates_body_rad_s: Vector3::zeros(),
            rates_relative_to: RateFrame::Earth,
        },
        controls: Default::default(),
        schedule: None,
        temperature_offset_k: 0.0,
        duration_s: 30.0,
        output_dt_s: 0.1,
        tolerances: Tolerances {
            rtol: 1e-12,
            atol: 1e-12,
            ..Default::default()
        },
        disturbance: None,
    };
    let r = simulate_earth(&earth, &cfg, &mut |_| {}).unwrap();
    eprintln!(
        "NESC case 9, 30 s, rtol 1e-12: {} accepted steps, {} RHS evaluations",
        r.stats.accepted, r.stats.rhs_evals
    );
    c.bench_function("earth_nesc09_cannonball_30s_rtol1e-12", |b| {
        b.iter(|| {
            let r = simulate_earth(&earth, black_box(&cfg), &mut |s| {
                black_box(s);
            })
            .unwrap();
            black_box(r.last)
        })
    });
}

fn f16_case11(c: &mut Criterion) {
    let ac = flightmech::input::vehicle::load_aircraft(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/f16_nesc.toml"
    )))
    .unwrap();
    let ft = flightmech::units::FT_M;
    let cond = TrimCondition {
        request: TrimRequest::Level,
        airspeed_m_s: 400.0 * std::f64::consts::SQRT_2 * ft,
        altitude_m: ac.condition.altitude_m,
        temperature_offset_k: 0.0,
    };
    let trim = Trimmer::new(&ac).unwrap().trim(&cond, None).unwrap();
    let earth = earth_eom(&Eom::new(&ac).unwrap(), Earth::WGS84).unwrap();
    let req = EarthTrimRequest {
        position: Geodetic {
            latitude_rad: 36.019167f64.to_radians(),
            longitude_rad: (-75.674444f64).to_radians(),
            altitude_m: 10_013.0 * ft,
        },
        airspeed_m_s: cond.airspeed_m_s,
        heading_rad: 45f64.to_radians(),
        guess_alpha_rad: trim.alpha_rad,
        guess_controls: trim.controls,
        temperature_offset_k: 0.0,
        wind: None,
        follow_local_level: false,
    };
    let et = trim_earth(&earth, &req).unwrap();
    let cfg = EarthFlightConfig {
        initial: et.initial,
        controls: et.controls,
        schedule: None,
        temperature_offset_k: 0.0,
        duration_s: 180.0,
        output_dt_s: 0.01,
        tolerances: Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        },
        disturbance: None,
    };
    let r = simulate_earth(&earth, &cfg, &mut |_| {}).unwrap();
    eprintln!(
        "F-16 NESC case 11, 180 s, 100 Hz output: {} accepted steps, {} rejected, {} RHS evaluations, {} samples",
        r.stats.accepted, r.stats.rejected, r.stats.rhs_evals, r.samples
    );
    let mut g = c.benchmark_group("earth_six_dof");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("f16_nesc11_wgs84_180s_dt0.01_rtol1e-10", |b| {
        b.iter(|| {
            let r = simulate_earth(&earth, black_box(&cfg), &mut |s| {
                black_box(s);
            })
            .unwrap();
            black_box(r.last)
        })
    });
    g.bench_function("f16_nesc11_round_earth_trim", |b| {
        b.iter(|| black_box(trim_earth(&earth, black_box(&req)).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, b747_180s, nesc_cannonball, f16_case11);
criterion_main!(benches);
