//! Integration tests: the steady wind of `orient --six-dof` (`--wind` and `[condition]
//! wind`, the format of a rocket's `[launch] wind`) and the typed JSON report. The physics is
//! validated by NESC check-cases 7 and 8 of `flightmech verify`.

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

/// The last row of a history CSV as (header, values).
fn last_row(path: &std::path::Path) -> (Vec<String>, Vec<f64>) {
    let text = std::fs::read_to_string(path).unwrap();
    let header = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let last = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    (header, last)
}

fn get(h: &[String], row: &[f64], name: &str) -> f64 {
    row[h.iter().position(|c| c == name).unwrap()]
}

/// A uniform wind carries the trimmed 747 with it: the trim is relative to the air and the
/// start's wind is added to the ground speed, so after 20 s the aircraft (heading north) is
/// 20 m/s × 20 s = 400 m east of the still-air track, at the same altitude and airspeed.
#[test]
fn uniform_wind_carries_a_trimmed_flight() {
    let dir = tempfile::tempdir().unwrap();
    let (calm, windy) = (dir.path().join("calm.csv"), dir.path().join("windy.csv"));
    let b = b747();
    for (p, wind) in [(&calm, None), (&windy, Some("20 m/s from 270 deg"))] {
        let mut args = vec![
            "orient",
            &b,
            "--six-dof",
            "--duration",
            "20 s",
            "--dt",
            "1 s",
            "-o",
            p.to_str().unwrap(),
        ];
        if let Some(w) = wind {
            args.extend(["--wind", w]);
        }
        let (code, _, err) = run(&args);
        assert_eq!(code, 0, "{err}");
    }
    let (h, c) = last_row(&calm);
    let (_, w) = last_row(&windy);
    let d = |n: &str| get(&h, &w, n) - get(&h, &c, n);
    assert!((d("east_m") - 400.0).abs() < 1e-3, "east {}", d("east_m"));
    assert!(d("north_m").abs() < 1e-3, "north {}", d("north_m"));
    assert!(
        d("alt_m").abs() < 1e-6 && d("tas_m_s").abs() < 1e-9,
        "alt {} tas {}",
        d("alt_m"),
        d("tas_m_s")
    );
}

/// `[condition] wind` in the vehicle file is the same wind as the flag; the JSON report
/// echoes it (`inputs.wind_rows`) in the common envelope.
#[test]
fn condition_wind_equals_the_flag_and_is_echoed() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(b747()).unwrap();
    assert!(text.contains("[condition]\n"));
    let windy = text.replace(
        "[condition]\n",
        "[condition]\nwind = [\"20 m/s\", \"270 deg\"]\n",
    );
    let f = dir.path().join("b747_wind.toml");
    std::fs::write(&f, windy).unwrap();
    let fs = f.to_str().unwrap().to_string();
    let b = b747();
    let json = |args: &[&str]| -> serde_json::Value {
        let (code, out, err) = run(args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let common = ["--six-dof", "--duration", "5 s", "--format", "json"];
    let mut a = vec!["orient", fs.as_str()];
    a.extend(common);
    let from_file = json(&a);
    let mut a = vec!["orient", b.as_str(), "--wind", "20 m/s from 270 deg"];
    a.extend(common);
    let from_flag = json(&a);
    assert_eq!(from_file["schema_version"], 1);
    assert_eq!(from_file["command"], "orient");
    assert_eq!(from_file["mode"], "six-dof");
    assert_eq!(from_file["inputs"]["wind_rows"][0][1], 20.0);
    assert_eq!(from_file["inputs"]["wind_rows"][0][2], 270.0);
    assert_eq!(from_file["final"], from_flag["final"]);
    assert_eq!(from_file["inputs"]["earth_model"], "flat");
}

/// A round-Earth run reports its geodetic start and end with air data.
#[test]
fn round_earth_report_has_geodetic_ends_and_air_data() {
    let b = b747();
    let (code, out, err) = run(&[
        "orient",
        &b,
        "--six-dof",
        "--earth",
        "wgs84",
        "--latitude",
        "37.6 deg",
        "--duration",
        "5 s",
        "--wind",
        "10 m/s from 90 deg",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let e = &v["earth"];
    assert!((e["initial"]["latitude_deg"].as_f64().unwrap() - 37.6).abs() < 1e-9);
    assert!(e["final"]["mach"].as_f64().unwrap() > 0.5);
    assert!(e["final"]["dynamic_pressure_pa"].as_f64().unwrap() > 1000.0);
    assert!(e["trim_iterations"].as_u64().is_some());
    assert_eq!(v["inputs"]["earth_model"], "wgs84");
    let (code, out, err) = run(&[
        "orient",
        &b,
        "--six-dof",
        "--earth",
        "wgs84",
        "--duration",
        "2 s",
    ]);
    assert_eq!(code, 0, "{err}");
    for k in ["latitude_deg", "phi_ned_deg", "mach", "density_kg_m3"] {
        assert!(out.contains(k), "the table summary lacks {k}:\n{out}");
    }
}

#[test]
fn bad_wind_is_refused_with_exit_2() {
    let b = b747();
    for (args, needle) in [
        (vec!["orient", &b, "--six-dof", "--wind", "20 m/s"], "from"),
        (
            vec!["orient", &b, "--six-dof", "--wind", "200 m/s from 270 deg"],
            "100 m/s",
        ),
        (
            vec!["orient", &b, "--six-dof", "--wind", "20 m/s from north"],
            "--wind",
        ),
        (
            vec!["orient", &b, "--wind", "20 m/s from 270 deg"],
            "--six-dof",
        ),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // A profile with a repeated altitude names the file and the key.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&b).unwrap();
    let bad = text.replace(
        "[condition]\n",
        "[condition]\nwind = { profile = [[\"0 m\", \"5 m/s\", \"270 deg\"], [\"0 m\", \"6 m/s\", \"270 deg\"]] }\n",
    );
    let f = dir.path().join("bad_wind.toml");
    std::fs::write(&f, bad).unwrap();
    let (code, _, err) = run(&["orient", f.to_str().unwrap(), "--six-dof"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("bad_wind.toml") && err.contains("altitude"),
        "{err}"
    );
}
