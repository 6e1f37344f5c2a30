//! `flightmech derivatives` (issue 12): the lattice's table through the binary, its JSON, and
//! the `--export` round trip (the exported `model = "derivatives"` vehicle reproduces the
//! table it was written from).

use assert_cmd::Command;
use std::path::PathBuf;

fn aircraft_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("aircraft")
        .join(name)
}

fn bin() -> Command {
    Command::cargo_bin("flightmech").unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn get(v: &serde_json::Value, coefficient: &str, variable: &str) -> f64 {
    let t = &v["stability"];
    let j = t["variables"]
        .as_array()
        .unwrap()
        .iter()
        .position(|x| x == variable)
        .unwrap();
    let row = t["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["coefficient"] == coefficient)
        .unwrap();
    row["derivatives_per_rad"][j].as_f64().unwrap()
}

#[test]
fn lattice_table_json_and_export_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let export = dir.path().join("lab4_derivatives.toml");
    let lab4 = aircraft_path("lab4.toml");
    let args = [
        "derivatives",
        lab4.to_str().unwrap(),
        "--solver",
        "vlm",
        "--alpha",
        "3 deg",
        "--elevator",
        "-3 deg",
        "--format",
        "json",
        "--export",
        export.to_str().unwrap(),
    ];
    let v = json(&args);
    assert_eq!(v["command"], "derivatives");
    assert_eq!(v["model"], "vlm");
    // Lifting-surface values (docs/validation.md, vlm.lab4): C_Lα about 5.2, C_lp about −0.6.
    let cla = get(&v, "CL", "alpha");
    let clp = get(&v, "Cl", "p_hat");
    assert!((4.8..5.6).contains(&cla), "{cla}");
    assert!((-0.7..-0.5).contains(&clp), "{clp}");
    let e = v["span_efficiency"].as_f64().unwrap();
    assert!((0.8..=1.0).contains(&e), "{e}");
    assert!(!v["spanwise_load"].as_array().unwrap().is_empty());
    assert!(v["neutral_point_pct_mac"].as_f64().is_some());
    // The exported vehicle is a derivatives model whose table at the same point is the one
    // it was written from (its model is linear in every variable): 1e-6 relative.
    let w = json(&[
        "derivatives",
        export.to_str().unwrap(),
        "--alpha",
        "3 deg",
        "--elevator",
        "-3 deg",
        "--format",
        "json",
    ]);
    assert_eq!(w["model"], "derivatives");
    for (c, var) in [
        ("CL", "alpha"),
        ("Cm", "alpha"),
        ("CL", "q_hat"),
        ("Cm", "q_hat"),
        ("Cm", "alphadot_hat"),
        ("CY", "beta"),
        ("Cl", "beta"),
        ("Cn", "beta"),
        ("Cl", "p_hat"),
        ("Cn", "p_hat"),
        ("Cl", "r_hat"),
        ("Cn", "r_hat"),
        ("Cl", "da"),
        ("Cn", "dr"),
        ("Cm", "de"),
    ] {
        let (a, b) = (get(&v, c, var), get(&w, c, var));
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(1e-3),
            "d{c}/d{var}: {a} vs exported {b}"
        );
    }
}

#[test]
fn solver_flag_on_a_derivatives_model_is_refused() {
    let b747 = aircraft_path("b747.toml");
    bin()
        .args(["derivatives", b747.to_str().unwrap(), "--solver", "vlm"])
        .assert()
        .code(2);
}

#[test]
fn unknown_solver_in_the_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(aircraft_path("lab4.toml"))
        .unwrap()
        .replace(
            "model = \"surfaces\"",
            "model = \"surfaces\"\nsolver = \"panel\"",
        )
        .replace(
            "\"polars/",
            &format!("\"{}/polars/", aircraft_path("").display()),
        );
    let f = dir.path().join("lab4_bad_solver.toml");
    std::fs::write(&f, text).unwrap();
    let out = bin().args(["check", f.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("solver") && err.contains("vlm"), "{err}");
}
