//! Issue 17 regressions through the binary: each test reproduces one sub-point of the issue
//! exactly as it was reported and checks the fixed behaviour.

use assert_cmd::Command;
use predicates::prelude::*;
use predicates::str::contains;
use std::path::{Path, PathBuf};

fn bin() -> Command {
    Command::cargo_bin("flightmech").expect("binary")
}

fn aircraft(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("aircraft")
        .join(name)
}

/// A copy of `aircraft/` to edit (relative file references keep resolving).
fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&aircraft(""), &dir.path().join("aircraft"));
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Item 6: `orient lab4.toml -o lab4.toml` overwrote the vehicle file; `-o X --plot X` and
/// `-o X --matrices X` let one output replace the other. Refused before anything runs.
#[test]
fn an_output_path_equal_to_an_input_or_another_output_is_refused() {
    let dir = scratch();
    let lab4 = dir.path().join("aircraft/lab4.toml");
    let before = std::fs::read(&lab4).unwrap();
    bin()
        .arg("orient")
        .arg(&lab4)
        .arg("-o")
        .arg(&lab4)
        .assert()
        .code(2)
        .stderr(contains("input"));
    assert_eq!(
        std::fs::read(&lab4).unwrap(),
        before,
        "the vehicle file was changed"
    );
    let x = dir.path().join("x.out");
    std::fs::write(&x, "keep").unwrap();
    bin()
        .args(["turn", "--bank", "30 deg"])
        .arg(&lab4)
        .arg("-o")
        .arg(&x)
        .arg("--plot")
        .arg(&x)
        .assert()
        .code(2)
        .stderr(contains("--plot"));
    bin()
        .arg("modes")
        .arg(&lab4)
        .arg("-o")
        .arg(&x)
        .arg("--matrices")
        .arg(&x)
        .assert()
        .code(2)
        .stderr(contains("--matrices"));
    assert_eq!(std::fs::read_to_string(&x).unwrap(), "keep");
}

/// Item 3: `climb` starting above the service ceiling exited 2 blaming `--to-altitude`, a flag
/// never given; it is a "no" with the ceiling.
#[test]
fn climb_above_the_service_ceiling_is_a_no_with_the_ceiling() {
    bin()
        .arg("climb")
        .arg(aircraft("lab4.toml"))
        .args(["--altitude", "12000 m"])
        .assert()
        .code(1)
        .stderr(contains("service ceiling is 7"))
        .stderr(contains("--to-altitude").not());
}

/// Item 3: `climb --cl-max 0.1` exited 0 with V_y above V_NE and a negative best rate of
/// climb: there is no speed to climb at.
#[test]
fn climb_with_a_stall_speed_above_vne_is_a_no() {
    bin()
        .arg("climb")
        .arg(aircraft("lab4.toml"))
        .args(["--cl-max", "0.1"])
        .assert()
        .code(1)
        .stderr(contains("V_NE"));
}

/// Item 5: `turn/range --points 100000000` ran without end.
#[test]
fn points_are_bounded() {
    for cmd in ["turn", "range"] {
        let mut c = bin();
        c.arg(cmd).arg(aircraft("lab4.toml"));
        if cmd == "turn" {
            c.args(["--bank", "30 deg"]);
        }
        c.args(["--points", "100000000"])
            .timeout(std::time::Duration::from_secs(60))
            .assert()
            .code(2)
            .stderr(contains("100000"));
    }
}

/// Item 1: the integrator tolerances have the same bounds on every command ([1e-14, 1));
/// `orient --six-dof --atol 1e-30` ran for minutes, `rocket` accepted 2.2e-308.
#[test]
fn tolerances_have_the_same_bounds_on_every_command() {
    for (flag, v) in [
        ("--rtol", "1"),
        ("--atol", "1"),
        ("--atol", "1e-30"),
        ("--rtol", "0"),
    ] {
        for (cmd, file) in [
            (&["orient", "--six-dof"][..], aircraft("lab4.toml")),
            (&["rocket"][..], aircraft("rockets/calisto.toml")),
        ] {
            bin()
                .args(cmd)
                .arg(&file)
                .args([flag, v])
                .timeout(std::time::Duration::from_secs(60))
                .assert()
                .code(2)
                .stderr(contains("[1e-14, 1)"));
        }
    }
}

/// Item 5: a fin of span 1e6 m was accepted with a warning and made `orient --aero` run for
/// minutes; a span of 1 km or more is not a surface.
#[test]
fn a_surface_span_of_a_kilometre_is_refused() {
    let dir = scratch();
    let text = std::fs::read_to_string(dir.path().join("aircraft/lab4.toml")).unwrap();
    assert!(text.contains("span = \"1.5 m\""));
    let f = dir.path().join("aircraft/fin.toml");
    std::fs::write(&f, text.replace("span = \"1.5 m\"", "span = \"1e6 m\"")).unwrap();
    bin()
        .args(["orient", "--aero"])
        .arg(&f)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .code(2)
        .stderr(contains("the span"))
        .stderr(contains("fin.toml:"));
}

/// Found by the property test: a tail flaring from 127 mm to 8.7 km (a mistyped unit) was
/// accepted and made Calisto's flight too stiff to integrate (200,000 steps, exit 3 after
/// seconds of work). It is refused at its file:line:col.
#[test]
fn a_tail_flaring_to_ten_body_diameters_is_refused() {
    let dir = scratch();
    let f = dir.path().join("aircraft/rockets/calisto.toml");
    let text = std::fs::read_to_string(&f).unwrap();
    assert!(text.contains("aft_diameter = \"87 mm\""));
    let m = dir.path().join("aircraft/rockets/flare.toml");
    std::fs::write(
        &m,
        text.replace("aft_diameter = \"87 mm\"", "aft_diameter = \"8.7e6 mm\""),
    )
    .unwrap();
    bin()
        .arg("rocket")
        .arg(&m)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .code(2)
        .stderr(contains("aft diameter"))
        .stderr(contains("flare.toml:"));
}
