//! Integration tests: the round-Earth 6-DOF through `orient --six-dof --earth …` (the
//! physics is validated by the NESC cases and the Coriolis drop of `flightmech verify`,
//! tests/integration/verify.rs): the start point and heading, the latitude/longitude
//! columns, the great-circle progress of a trimmed flight, and the refusals.

use assert_cmd::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::cargo_bin("flightmech")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

fn b747() -> String {
    format!("{}/aircraft/b747.toml", env!("CARGO_MANIFEST_DIR"))
}

/// (header, rows) of a CSV file.
fn csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

#[test]
fn wgs84_flight_starts_where_asked_and_follows_its_heading() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("h.csv");
    let b = b747();
    let (code, _, err) = run(&[
        "orient",
        &b,
        "--six-dof",
        "--earth",
        "wgs84",
        "--latitude",
        "37.6 deg",
        "--longitude",
        "-122.4 deg",
        "--heading",
        "90 deg",
        "--duration",
        "60 s",
        "--dt",
        "1 s",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (h, rows) = csv(&p);
    assert_eq!(&h[h.len() - 2..], ["lat_deg", "lon_deg"]);
    let (lat, lon, psi, east, alt) = (
        col(&h, "lat_deg"),
        col(&h, "lon_deg"),
        col(&h, "psi_deg"),
        col(&h, "east_m"),
        col(&h, "alt_m"),
    );
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert!((first[lat] - 37.6).abs() < 1e-12 && (first[lon] + 122.4).abs() < 1e-12);
    assert!((first[psi] - 90.0).abs() < 1e-9, "heading {}", first[psi]);
    // East at 236 m/s for 60 s: 14.15 km east in the start's tangent plane, i.e. a
    // longitude change of 14.15 km / (N cos φ) = 0.1606 deg (N = 6.386e6 m at 37.6°).
    assert!(
        (last[east] - 235.9 * 60.0).abs() < 100.0,
        "east {}",
        last[east]
    );
    let n = 6_378_137.0 / (1.0 - 0.006_694_38 * 37.6f64.to_radians().sin().powi(2)).sqrt();
    let dlon = (last[east] / (n * 37.6f64.to_radians().cos())).to_degrees();
    assert!(
        (last[lon] - first[lon] - dlon).abs() < 1e-3,
        "Δlon {}",
        last[lon] - first[lon]
    );
    // Still at cruise altitude (the trim was flat-Earth: a small phugoid, no dive).
    assert!((last[alt] - first[alt]).abs() < 100.0);
}

#[test]
fn condition_keys_set_the_start_and_flags_override_them() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(b747()).unwrap().replace(
        "[condition]",
        "[condition]\nlatitude = \"-33.9 deg\"\nlongitude = \"151.2 deg\"\nheading = \"180 deg\"",
    );
    let f = dir.path().join("b747_sydney.toml");
    std::fs::write(&f, text).unwrap();
    let p = dir.path().join("h.csv");
    let (code, _, err) = run(&[
        "orient",
        f.to_str().unwrap(),
        "--six-dof",
        "--earth",
        "sphere",
        "--duration",
        "2 s",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (h, rows) = csv(&p);
    assert!((rows[0][col(&h, "lat_deg")] + 33.9).abs() < 1e-12);
    assert!((rows[0][col(&h, "lon_deg")] - 151.2).abs() < 1e-12);
    assert!((rows[0][col(&h, "psi_deg")].abs() - 180.0).abs() < 1e-9);
    let (code, _, err) = run(&[
        "orient",
        f.to_str().unwrap(),
        "--six-dof",
        "--earth",
        "sphere",
        "--latitude",
        "10 deg",
        "--duration",
        "2 s",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (h, rows) = csv(&p);
    assert!((rows[0][col(&h, "lat_deg")] - 10.0).abs() < 1e-12);
    // The flat Earth ignores the position (and keeps its columns).
    let (code, _, err) = run(&[
        "orient",
        f.to_str().unwrap(),
        "--six-dof",
        "--duration",
        "2 s",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (h, _) = csv(&p);
    assert_eq!(h.last().unwrap(), "throttle");
}

#[test]
fn non_rotating_and_rotating_earths_differ_by_the_earth_rate() {
    // At t = 0 the body rates relative to inertial space are the Earth's rate in body axes
    // on a rotating Earth (the trim is at rest relative to the air) and zero otherwise.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("h.csv");
    let b = b747();
    for (extra, expect) in [
        (None, 7.292115e-5f64.to_degrees()),
        (Some("--no-earth-rotation"), 0.0),
    ] {
        let mut args = vec![
            "orient",
            &b,
            "--six-dof",
            "--earth",
            "wgs84",
            "--latitude",
            "45 deg",
            "--duration",
            "1 s",
            "-o",
            p.to_str().unwrap(),
        ];
        args.extend(extra);
        let (code, _, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let (h, rows) = csv(&p);
        let w: f64 = ["p_deg_s", "q_deg_s", "r_deg_s"]
            .iter()
            .map(|n| rows[0][col(&h, n)].powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((w - expect).abs() < 1e-9, "{extra:?}: |ω| = {w} deg/s");
    }
}

#[test]
fn earth_flags_refuse_what_does_not_apply() {
    let b = b747();
    for (args, needle) in [
        (
            vec!["orient", &b, "--six-dof", "--no-earth-rotation"],
            "--earth sphere",
        ),
        (
            vec!["orient", &b, "--six-dof", "--latitude", "10 deg"],
            "--earth sphere",
        ),
        (
            vec![
                "orient",
                &b,
                "--six-dof",
                "--earth",
                "wgs84",
                "--latitude",
                "95 deg",
            ],
            "[-90, 90]",
        ),
        (
            vec![
                "orient",
                &b,
                "--six-dof",
                "--earth",
                "wgs84",
                "--latitude",
                "10",
            ],
            "--latitude",
        ),
        (
            vec!["orient", &b, "--six-dof", "--heading", "400 deg"],
            "--heading",
        ),
        (vec!["orient", &b, "--earth", "wgs84"], "--six-dof"),
        (vec!["orient", &b, "--six-dof", "--earth", "mars"], "mars"),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn a_bad_condition_latitude_names_its_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(b747())
        .unwrap()
        .replace("[condition]", "[condition]\nlatitude = \"100 deg\"");
    let f = dir.path().join("bad.toml");
    std::fs::write(&f, &text).unwrap();
    let (code, _, err) = run(&["orient", f.to_str().unwrap(), "--six-dof"]);
    assert_eq!(code, 2, "{err}");
    let line = text
        .lines()
        .position(|l| l.starts_with("latitude"))
        .unwrap()
        + 1;
    assert!(err.contains(&format!("bad.toml:{line}:")), "{err}");
    assert!(err.contains("latitude"), "{err}");
}
