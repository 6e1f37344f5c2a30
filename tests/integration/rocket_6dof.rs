//! Integration tests: the rocket's geometry, 6-DOF flight, recovery and wind profile through
//! the binary — Calisto (aircraft/rockets/calisto.toml), `--require-stability`, bad input
//! with file:line:col, and the robustness cases of issue 17 (no panic on a non-finite state,
//! bounded tolerances, time flags with units, Monte Carlo shards and merges).
//! The numbers against references are the verification cases (`src/verify`, `verify.rs`).

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn calisto() -> PathBuf {
    root().join("aircraft/rockets/calisto.toml")
}

fn bin() -> Command {
    Command::cargo_bin("flightmech").expect("binary")
}

/// stderr with miette's box drawing and line wrapping removed.
fn flat(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .replace(['│', '╭', '╰', '─', '·'], " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// A copy of Calisto in a temporary folder (with its motor and drag files), the TOML text
/// changed by `edit`.
fn calisto_variant(edit: impl Fn(&str) -> String) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let src = root().join("aircraft/rockets");
    for sub in ["motors", "drag"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
    }
    for f in ["motors/Cesaroni_M1670.eng", "drag/calisto_cd.csv"] {
        std::fs::copy(src.join(f), dir.path().join(f)).unwrap();
    }
    let text = std::fs::read_to_string(calisto()).unwrap();
    let out = dir.path().join("rocket.toml");
    std::fs::write(&out, edit(&text)).unwrap();
    (dir, out)
}

fn run(path: &Path, args: &[&str]) -> (i32, String, String) {
    let out = bin().arg("rocket").arg(path).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        flat(&out.stderr),
    )
}

fn json(path: &Path, args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let (code, out, err) = run(path, &a);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn calisto_flies_six_dof_by_default_and_lands_under_its_main() {
    // With a geometry the 6-DOF is the default; --three-dof flies the point mass. Both land
    // under the main at its terminal speed √(2 m g/(ρ C_D S)) ≈ 5.4 m/s at 1.4 km.
    let six = json(&calisto(), &[]);
    let three = json(&calisto(), &["--three-dof"]);
    for v in [&six, &three] {
        let speed = v["impact_speed_m_s"].as_f64().unwrap();
        assert!((5.3..5.6).contains(&speed), "{speed}");
        let events: Vec<&str> = v["events"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["event"].as_str().unwrap())
            .collect();
        assert!(events.contains(&"deployment_1") && events.contains(&"deployment_2"));
    }
    // In still air the two agree on the apogee to a fraction of a per cent: the body turns
    // with its flight path.
    let (a6, a3) = (
        six["apogee_m"].as_f64().unwrap(),
        three["apogee_m"].as_f64().unwrap(),
    );
    assert!((a6 - a3).abs() < 0.005 * a3, "{a6} vs {a3}");
    // --six-dof on a file without geometry is refused.
    let bella = root().join("aircraft/rockets/bella_lui.toml");
    let (code, out, err) = run(&bella, &["--six-dof"]);
    assert_eq!(code, 2);
    assert!(out.is_empty() && err.contains("geometry"), "{err}");
    let (code, _, _) = run(&calisto(), &["--six-dof", "--three-dof"]);
    assert_eq!(code, 2);
}

#[test]
fn require_stability_exits_1_saying_when() {
    // Calisto's margin is 2.19 cal at lift-off and grows as the propellant burns: 2 passes,
    // 2.5 fails at lift-off.
    let (code, _, _) = run(&calisto(), &["--require-stability", "2"]);
    assert_eq!(code, 0);
    let (code, out, err) = run(&calisto(), &["--require-stability", "2.5"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        !out.is_empty(),
        "the results are printed before the verdict"
    );
    assert!(
        err.contains("static margin falls to 2.19") && err.contains("t = 0.000 s"),
        "{err}"
    );
    // Without a geometry there is no margin to check.
    let bella = root().join("aircraft/rockets/bella_lui.toml");
    let (code, _, err) = run(&bella, &["--require-stability", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("geometry"), "{err}");
}

#[test]
fn a_wind_profile_blows_the_landing_downwind() {
    // The wind from the west, 2 m/s at the ground rising to 8 m/s at 3 km: the rocket lands
    // east of the rail; a profile file gives the same as the same rows inline.
    let rows =
        "profile = [[\"0 m\", \"2 m/s\", \"270 deg\"], [\"3000 m\", \"8 m/s\", \"270 deg\"]]";
    let (_d, inline) = calisto_variant(|t| {
        t.replace(
            "# Still air;",
            &format!("[launch.wind]\n{rows}\n# Still air;"),
        )
    });
    let a = json(&inline, &[]);
    let east = a["impact_east_m"].as_f64().unwrap();
    assert!(east > 500.0, "{east}");
    let (d, file) = calisto_variant(|t| {
        t.replace(
            "# Still air;",
            "[launch.wind]\nfile = \"wind.csv\"\n# Still air;",
        )
    });
    std::fs::write(
        d.path().join("wind.csv"),
        "altitude_m,speed_m_s,direction_deg\n0,2,270\n3000,8,270\n",
    )
    .unwrap();
    let b = json(&file, &[]);
    assert_eq!(a["impact_east_m"], b["impact_east_m"]);
}

#[test]
fn bad_geometry_recovery_and_wind_are_exit_2_at_their_place() {
    type Edit = Box<dyn Fn(&str) -> String>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "zero fin span",
            Box::new(|t: &str| t.replace("span = \"0.110 m\"", "span = \"0 m\"")),
            ":37:8: rocket.fins[0].span",
        ),
        (
            "negative C_D·S",
            Box::new(|t: &str| t.replace("cd_s = \"1 m^2\"", "cd_s = \"-1 m^2\"")),
            "rocket.parachute[0].cd_s",
        ),
        (
            "wind altitudes out of order",
            Box::new(|t: &str| {
                t.replace(
                    "# Still air;",
                    "[launch.wind]\nprofile = [[\"500 m\", \"2 m/s\", \"270 deg\"], [\"100 m\", \"3 m/s\", \"270 deg\"]]\n# Still air;",
                )
            }),
            "is not above the previous row's 500 m",
        ),
        (
            "a trigger naming no device",
            Box::new(|t: &str| t.replace("trigger = \"800 m\"", "trigger = \"drouge + 2 s\"")),
            "did you mean \"drogue + …\"",
        ),
        (
            "two fins",
            Box::new(|t: &str| t.replace("count = 4", "count = 2")),
            "rocket.fins[0].count",
        ),
        (
            "a grain wider than the body",
            Box::new(|t: &str| t.replace("diameter = \"66 mm\"", "diameter = \"200 mm\"")),
            "larger than the body",
        ),
        (
            "a geometry key without a nose",
            Box::new(|t: &str| {
                t.replace(
                    "[rocket.nose]\nshape = \"von karman\"\nlength = \"0.55829 m\"",
                    "",
                )
            }),
            "starts with [rocket.nose]",
        ),
    ];
    for (what, edit, needle) in cases {
        let (_d, file) = calisto_variant(edit);
        let (code, out, err) = run(&file, &[]);
        assert_eq!(code, 2, "{what}: {err}");
        assert!(out.is_empty(), "{what}");
        assert!(err.contains(needle), "{what}: `{needle}` not in {err}");
        assert!(!err.contains("panicked"), "{what}");
    }
    // A wind CSV out of order names its own line and column.
    let (d, file) = calisto_variant(|t| {
        t.replace(
            "# Still air;",
            "[launch.wind]\nfile = \"wind.csv\"\n# Still air;",
        )
    });
    std::fs::write(
        d.path().join("wind.csv"),
        "altitude_m,speed_m_s,direction_deg\n0,2,270\n500,3,270\n400,3,270\n",
    )
    .unwrap();
    let (code, _, err) = run(&file, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("wind.csv:4:1: altitude 400 m is not above"),
        "{err}"
    );
}

#[test]
fn a_trigger_above_the_apogee_warns_and_the_summary_says_so() {
    let (_d, file) = calisto_variant(|t| t.replace("trigger = \"800 m\"", "trigger = \"5000 m\""));
    let v = json(&file, &[]);
    let w = v["warnings"].as_array().unwrap();
    assert!(
        w.iter()
            .any(|w| w.as_str().unwrap().contains(
                "`main` never deployed: its trigger altitude 5000 m is above the apogee"
            )),
        "{w:?}"
    );
    // It lands under the drogue, faster.
    assert!(v["impact_speed_m_s"].as_f64().unwrap() > 15.0);
}

#[test]
fn non_finite_states_and_absurd_inputs_never_panic() {
    // Issue 17, item 1: a site near −5 km, tolerances of 1, thrusts and C_D of 1e300,
    // thrust_scale sd = 100 in the worker threads — each a clear exit, never 101.
    let fixtures = root().join("tests/fixtures/rockets");
    let bella = fixtures.join("bella_lui.toml");
    let low = |t: &str| t.replace("altitude = \"407 m\"", "altitude = \"-4999 m\"");
    let dir = tempfile::tempdir().unwrap();
    for sub in ["motors", "drag"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
    }
    std::fs::copy(
        fixtures.join("drag/bella_lui_cd.csv"),
        dir.path().join("drag/bella_lui_cd.csv"),
    )
    .unwrap();
    let eng = std::fs::read_to_string(fixtures.join("motors/AeroTech_K828FJ.eng")).unwrap();
    std::fs::write(dir.path().join("motors/AeroTech_K828FJ.eng"), &eng).unwrap();
    std::fs::write(
        dir.path().join("motors/big.eng"),
        eng.replace("1303.79", "1e300"),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("drag/big.csv"),
        "mach,cd\n0.1,0.5\n0.3,1e300\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(&bella).unwrap();
    let write = |name: &str, t: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, t).unwrap();
        p
    };
    let low_site = write("low.toml", low(&text));
    let (code, _, err) = run(&low_site, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("US1976 floor"), "{err}");
    for (file, needle) in [
        (
            write("big.toml", text.replace("AeroTech_K828FJ.eng", "big.eng")),
            "big.eng:5:12: a thrust of 1e300 N",
        ),
        (
            write("bigcd.toml", text.replace("bella_lui_cd.csv", "big.csv")),
            "big.csv:3:5: a drag coefficient of 1e300",
        ),
    ] {
        let (code, _, err) = run(&file, &[]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(needle), "{needle} not in {err}");
    }
    for args in [
        ["--rtol", "1"],
        ["--atol", "1"],
        ["--rtol", "1e-15"],
        ["--rtol", "NaN"],
    ] {
        let (code, _, err) = run(&bella, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
    }
    // The fixture's own [dispersion] replaced by wild ones.
    let nominal = &text[..text.find("[dispersion]").unwrap_or(text.len())];
    let wild = write(
        "wild.toml",
        format!(
            "{}\n[dispersion]\nthrust_scale = {{ distribution = \"normal\", mean = 1.0, sd = 100 }}\nwind_speed = {{ distribution = \"normal\", mean = \"1 m/s\", sd = \"3 m/s\" }}\n",
            nominal
        ),
    );
    let runs = dir.path().join("runs.csv");
    let out = bin()
        .arg("rocket")
        .arg(&wild)
        .args(["--monte-carlo", "40", "--seed", "3", "--threads", "2", "-o"])
        .arg(&runs)
        .output()
        .unwrap();
    let code = out.status.code().unwrap();
    assert!(code == 0 || code == 1, "{code}: {}", flat(&out.stderr));
    let csv = std::fs::read_to_string(&runs).unwrap();
    assert_eq!(csv.lines().count(), 41);
    // Issue 17, item 9: negative wind speeds and thrust scales are failed runs that say why.
    assert!(csv.contains("wind speed (m/s) = -") && csv.contains("outside the physical range"));
    assert!(csv.contains("thrust scale = -"));
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
}

#[test]
fn time_flags_take_units() {
    let bella = root().join("tests/fixtures/rockets/bella_lui.toml");
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    let ok = |args: &[&str], out: &Path| {
        let (code, _, err) = run(&bella, &[args, &["-o", out.to_str().unwrap()]].concat());
        assert_eq!(code, 0, "{args:?}: {err}");
    };
    ok(&["--dt", "100 ms", "--t-max", "1 h"], &a);
    ok(&["--dt", "0.1", "--t-max", "3600"], &b);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    for args in [
        ["--dt", "5 kg"],
        ["--dt", "-1 s"],
        ["--t-max", "0 s"],
        ["--t-max", "banana"],
    ] {
        let (code, out, err) = run(&bella, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty());
    }
}

#[test]
fn monte_carlo_empty_shards_missing_and_overlapping_shards_and_exact_merges() {
    let bella = root().join("tests/fixtures/rockets/bella_lui.toml");
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    let mc = |extra: &[&str], out: &Path| {
        let o = bin()
            .arg("rocket")
            .arg(&bella)
            .args(["--monte-carlo", "3", "--seed", "9"])
            .args(extra)
            .arg("-o")
            .arg(out)
            .output()
            .unwrap();
        (
            o.status.code().unwrap(),
            flat(&o.stderr),
            String::from_utf8_lossy(&o.stdout).into_owned(),
        )
    };
    // 3 runs over 4 shards: shard 1 holds none (⌊0·3/4⌋ … ⌊1·3/4⌋ = 0 … 0): a valid, empty
    // result with a header-only runs.csv.
    let (code, err, out) = mc(&["--shard", "1/4", "--format", "json"], &p("s1.csv"));
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["runs"], 0);
    assert_eq!(
        std::fs::read_to_string(p("s1.csv"))
            .unwrap()
            .lines()
            .count(),
        1
    );
    for k in 2..=4 {
        let (code, err, _) = mc(&["--shard", &format!("{k}/4")], &p(&format!("s{k}.csv")));
        assert_eq!(code, 0, "{err}");
    }
    let (code, err, _) = mc(&[], &p("all.csv"));
    assert_eq!(code, 0, "{err}");
    // merge -o of the shards gives back the single-machine file byte for byte.
    let merged = p("merged.csv");
    let files: Vec<PathBuf> = (1..=4).map(|k| p(&format!("s{k}.csv"))).collect();
    let o = bin()
        .args(["rocket", "merge"])
        .args(&files)
        .arg("-o")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", flat(&o.stderr));
    assert!(!flat(&o.stderr).contains("missing"));
    assert_eq!(
        std::fs::read(&merged).unwrap(),
        std::fs::read(p("all.csv")).unwrap()
    );
    // Without shard 3: a warning naming the missing run.
    let o = bin()
        .args(["rocket", "merge"])
        .args([&files[0], &files[1], &files[3]])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = flat(&o.stderr);
    assert!(
        err.contains("hold 2 of the study's 3 runs; missing: 1"),
        "{err}"
    );
    // Overlapping shards (the whole study and one of its shards) are refused.
    let o = bin()
        .args(["rocket", "merge"])
        .arg(p("all.csv"))
        .arg(&files[2])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        flat(&o.stderr).contains("the shards overlap"),
        "{}",
        flat(&o.stderr)
    );
    // A NaN apogee in an `ok` row is a bad file, with its line.
    let text = std::fs::read_to_string(p("all.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[2].split(',').map(String::from).collect();
    f[12] = "NaN".into();
    lines[2] = f.join(",");
    std::fs::write(p("nan.csv"), lines.join("\n") + "\n").unwrap();
    let o = bin()
        .args(["rocket", "merge"])
        .arg(p("nan.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        flat(&o.stderr).contains("nan.csv:3: column `apogee_m`"),
        "{}",
        flat(&o.stderr)
    );
}

// ---------------------------------------------------------------------------------------
// The typed report (issue 13, output): every quantity the flight computes, finite, with
// units in the keys; the time history; the plot panels; the Monte Carlo percentiles.

/// `v[path]` as a finite number (panics naming the path otherwise).
fn finite(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = &x[*p];
    }
    let n = x
        .as_f64()
        .unwrap_or_else(|| panic!("{path:?} is not a number: {x}"));
    assert!(n.is_finite(), "{path:?} = {n}");
    n
}

#[test]
fn the_json_report_holds_recovery_landing_stability_and_mode() {
    let v = json(&calisto(), &[]);
    assert_eq!(v["schema_version"], 1);
    assert_eq!(v["command"], "rocket");
    assert_eq!(v["mode"], "6dof");
    assert_eq!(json(&calisto(), &["--three-dof"])["mode"], "3dof");
    // Recovery: the drogue fires at the apogee, the main descending through 800 m; each
    // deploys 1.5 s (its lag) later; under each the descent rate is the equilibrium one
    // within 1 % (the main has 140 s to settle; the drogue is still decelerating into the
    // denser air when the main opens, so only the sign and size are checked for it).
    let apogee_t = finite(&v, &["apogee_time_s"]);
    let chutes = v["parachutes"].as_array().unwrap();
    assert_eq!(chutes.len(), 2);
    let (drogue, main) = (&chutes[0], &chutes[1]);
    assert_eq!(drogue["name"], "drogue");
    assert_eq!(drogue["deployed"], true);
    assert!((finite(drogue, &["trigger_time_s"]) - apogee_t).abs() < 1e-9);
    assert!((finite(main, &["trigger_altitude_m"]) - 800.0).abs() < 1e-6);
    for c in chutes {
        let lag = finite(c, &["deployment_time_s"]) - finite(c, &["trigger_time_s"]);
        assert!((lag - 1.5).abs() < 1e-9, "{lag}");
        assert!(finite(c, &["deployment_altitude_m"]) > 0.0);
        assert!(finite(c, &["descent_rate_m_s"]) > 0.0);
        assert!(c["never_deployed"].is_null());
    }
    let (rate, terminal) = (
        finite(main, &["descent_rate_m_s"]),
        finite(main, &["terminal_speed_m_s"]),
    );
    assert!(
        (rate - terminal).abs() < 0.01 * terminal,
        "{rate} vs {terminal}"
    );
    // Landing under the main, at its rate, on the ground east/north of the rail; the drift
    // is measured from the apogee's ground point.
    let l = &v["landing"];
    assert_eq!(l["under_parachute"], "main");
    assert!((finite(l, &["speed_m_s"]) - rate).abs() < 1e-3 * rate);
    assert!(finite(l, &["vertical_speed_m_s"]) < 0.0);
    assert!((finite(l, &["time_s"]) - finite(&v, &["impact_time_s"])).abs() < 1e-9);
    let (e, n) = (finite(l, &["east_m"]), finite(l, &["north_m"]));
    assert!((finite(l, &["range_m"]) - e.hypot(n)).abs() < 1e-6);
    assert!(finite(l, &["drift_m"]) >= 0.0);
    // Stability: the margin at lift-off, rail exit and burnout, and its minimum, which is
    // no larger than any of them; Barrowman's build-up at Mach 0 with its components.
    let s = &v["stability"];
    let m = |k: &str| finite(s, &[k, "margin_cal"]);
    for k in ["lift_off", "rail_exit", "burnout"] {
        assert!(m("minimum") <= m(k) + 1e-9, "{k}");
        assert!(finite(s, &[k, "t_s"]) >= 0.0 && finite(s, &[k, "cp_m"]) > 0.0);
    }
    assert!((2.0..2.4).contains(&m("lift_off")), "{}", m("lift_off"));
    assert!(finite(s, &["cn_alpha_per_rad"]) > 2.0);
    assert!(s["components"].as_array().unwrap().len() >= 3);
    let a = finite(&v, &["max_angle_of_attack", "alpha_deg"]);
    assert!(a > 0.0 && a < 90.0, "{a}");
    // The point mass has no angle of attack to report.
    assert!(json(&calisto(), &["--three-dof"])["max_angle_of_attack"].is_null());
}

#[test]
fn the_table_says_which_mode_ran_and_lists_recovery_landing_and_stability() {
    let (code, out, err) = run(&calisto(), &[]);
    assert_eq!(code, 0, "{err}");
    for needle in [
        "Calisto: rigid body (6-DOF)",
        "Recovery",
        "drogue",
        "deploy main",
        "Landing at t = ",
        "under main",
        "drift from the apogee",
        "Static stability",
        "rail exit",
        "minimum",
        "Maximum angle of attack",
    ] {
        assert!(out.contains(needle), "`{needle}` not in\n{out}");
    }
    let (_, out, _) = run(&calisto(), &["--three-dof"]);
    assert!(out.contains("Calisto: point mass (3-DOF)"), "{out}");
    // A trigger above the apogee: the summary itself says so (and stderr warns).
    let (_d, file) = calisto_variant(|t| t.replace("trigger = \"800 m\"", "trigger = \"5000 m\""));
    let (code, out, err) = run(&file, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("main never deployed: its trigger altitude 5000 m is above the apogee"),
        "{out}"
    );
    assert!(out.contains("under drogue"), "{out}");
    assert!(err.contains("never deployed"), "{err}");
    let v = json(&file, &[]);
    assert_eq!(v["parachutes"][1]["deployed"], false);
    assert!(v["parachutes"][1]["deployment_time_s"].is_null());
}

#[test]
fn the_time_history_has_attitude_alpha_margin_mach_and_events_with_units() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("history.csv");
    let (code, _, err) = run(&calisto(), &["--dt", "0.5 s", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    // Written through a temporary file: nothing else is left in the folder.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(!text.contains("NaN") && !text.contains(",inf") && !text.contains(",-inf"));
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    for c in [
        "t_s",
        "alt_m",
        "mach",
        "roll_deg",
        "pitch_deg",
        "yaw_deg",
        "quat_0",
        "p_deg_s",
        "q_deg_s",
        "r_deg_s",
        "alpha_deg",
        "static_margin_cal",
        "drag_area_m2",
        "east_m",
        "north_m",
        "event",
    ] {
        assert!(header.iter().any(|h| h == c), "{c} not in {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let num = |row: &csv::StringRecord, name: &str| -> Option<f64> {
        let f = &row[col(name)];
        (!f.is_empty()).then(|| f.parse::<f64>().unwrap())
    };
    // On the rail: the margin, no α yet; in free flight α and a unit quaternion; under
    // the canopies no attitude, the drag area of the device.
    assert!(num(&rows[0], "static_margin_cal").unwrap() > 2.0);
    assert!(num(&rows[0], "alpha_deg").is_none());
    let free = rows.iter().find(|x| num(x, "t_s").unwrap() > 2.0).unwrap();
    assert!(num(free, "alpha_deg").is_some() && num(free, "mach").unwrap() > 0.3);
    let q: f64 = (0..4)
        .map(|i| num(free, &format!("quat_{i}")).unwrap().powi(2))
        .sum();
    assert!((q - 1.0).abs() < 1e-6, "{q}");
    let last = rows.last().unwrap();
    assert!(num(last, "pitch_deg").is_none());
    assert!((num(last, "drag_area_m2").unwrap() - 10.0).abs() < 1e-9);
    let events: Vec<&str> = rows
        .iter()
        .map(|x| &x[col("event")])
        .filter(|e| !e.is_empty())
        .collect();
    for e in [
        "rail_exit",
        "burnout_stage_1",
        "apogee",
        "deployment_1",
        "deployment_2",
        "impact",
    ] {
        assert!(events.contains(&e), "{e} not in {events:?}");
    }
}

#[test]
fn the_plot_adds_descent_and_margin_panels() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("calisto.svg");
    let (code, _, err) = run(
        &calisto(),
        &[
            "--plot",
            svg.to_str().unwrap(),
            "--require-stability",
            "1.5",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = crate::svg::parse(&text);
    assert_eq!(
        crate::svg::frames(&doc).len(),
        5,
        "altitude, speed, trajectory, descent, margin"
    );
    let labels = crate::svg::texts(&doc, "axis-label");
    assert!(
        labels.iter().any(|l| l == "descent rate (m/s, down)"),
        "{labels:?}"
    );
    assert!(
        labels.iter().any(|l| l == "static margin (cal)"),
        "{labels:?}"
    );
    assert!(text.contains("deploy drogue") && text.contains("deploy main"));
    assert!(text.contains("required 1.5 cal"));
}

#[test]
fn require_stability_fails_end_to_end_after_writing_the_outputs() {
    // Exit 1 with the line saying when; the summary and the time history are still
    // written (the analysis ran; the answer is "no").
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("h.csv");
    let (code, stdout, err) = run(
        &calisto(),
        &[
            "--require-stability",
            "3",
            "--dt",
            "1 s",
            "-o",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 1, "{err}");
    assert!(stdout.contains("Static stability"));
    assert!(out.exists());
    assert!(
        err.contains("below the required 3 cal") && err.contains("t = "),
        "{err}"
    );
    // The same through the JSON: the minimum the message names.
    let v = json(&calisto(), &[]);
    let min = finite(&v, &["stability", "minimum", "margin_cal"]);
    assert!(
        err.contains(&format!("falls to {min:.3} cal")),
        "{min} {err}"
    );
}

#[test]
fn the_monte_carlo_summary_has_the_landing_ellipse_under_parachutes_and_margin_percentiles() {
    let disp = "\n[dispersion]\nthrust_scale = { distribution = \"normal\", mean = 1.0, sd = 0.03 }\n\
                wind_speed = { distribution = \"uniform\", min = \"0 m/s\", max = \"5 m/s\" }\n\
                wind_direction = { distribution = \"uniform\", min = \"0 deg\", max = \"360 deg\" }\n";
    let (_d, file) = calisto_variant(|t| format!("{t}{disp}"));
    let v = json(&file, &["--monte-carlo", "12", "--seed", "7"]);
    assert_eq!(v["command"], "rocket monte-carlo");
    assert_eq!(v["mode"], "6dof");
    assert_eq!(v["recovery"], serde_json::json!(["drogue", "main"]));
    assert_eq!(v["runs"], 12);
    for q in [
        "apogee_m",
        "min_static_margin_cal",
        "max_aoa_deg",
        "impact_speed_m_s",
    ] {
        let (p05, p50, p95) = (
            finite(&v, &[q, "p05"]),
            finite(&v, &[q, "p50"]),
            finite(&v, &[q, "p95"]),
        );
        assert!(p05 <= p50 && p50 <= p95, "{q}");
        assert_eq!(v[q]["n"], 12, "{q}");
    }
    // Landing under the main, drifting with the wind: the speed is the main's ≈ 5.5 m/s
    // down with at most the 5 m/s wind across, √(5.6² + 5²) < 7.6 m/s — not a ballistic
    // impact nor the drogue's ≈ 17 m/s.
    let (lo, hi) = (
        finite(&v, &["impact_speed_m_s", "min"]),
        finite(&v, &["impact_speed_m_s", "max"]),
    );
    assert!(lo > 5.3 && hi < 5.6f64.hypot(5.0), "{lo} … {hi}");
    assert!(finite(&v, &["landing", "semi_major_95_m"]) > 0.0);
    let (code, out, err) = run(&file, &["--monte-carlo", "12", "--seed", "7"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("min_static_margin_cal") && out.contains("max_aoa_deg"),
        "{out}"
    );
    assert!(
        out.contains("Landing ellipse under the parachutes (drogue, main)"),
        "{out}"
    );
    let (_, csv, _) = run(
        &file,
        &["--monte-carlo", "12", "--seed", "7", "--format", "csv"],
    );
    assert!(
        csv.lines()
            .any(|l| l.starts_with("min_static_margin_cal,12,")),
        "{csv}"
    );
}

#[test]
fn check_prints_cp_cn_alpha_cg_and_the_margins_of_a_rocket() {
    let out = bin().arg("check").arg(calisto()).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "Static stability",
        "CNα",
        "lift-off",
        "rail exit",
        "burnout",
        "minimum",
    ] {
        assert!(text.contains(needle), "`{needle}` not in\n{text}");
    }
    let out = bin()
        .arg("check")
        .arg(calisto())
        .args(["--format", "json"])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["stability"];
    // RocketPy 1.13 prints an initial static margin of 2.1939 cal for Calisto (docs/rocket.md,
    // "Calisto against RocketPy"; the calisto.* verification cases hold it): the same
    // Barrowman terms and CG, so 1e-3 cal is rounding room, not a model difference.
    assert!((finite(s, &["lift_off", "margin_cal"]) - 2.1939).abs() < 1e-3);
    assert!(finite(s, &["rail_exit", "margin_cal"]) > finite(s, &["lift_off", "margin_cal"]));
    assert!(finite(s, &["cp_m"]) > finite(s, &["cg_lift_off_m"]));
    // No geometry, no stability key.
    let bella = root().join("aircraft/rockets/bella_lui.toml");
    let out = bin()
        .arg("check")
        .arg(bella)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.get("stability").is_none());
}
