//! Issue 14: one typed report per command, rendered three ways. For every converted command
//! on the example vehicles:
//!
//! * its real `--format json` output validates against the published schema in docs/schema/,
//!   and that file is what `flightmech schema COMMAND` generates now (a field added to a
//!   report without regenerating the schema fails here: `flightmech schema all -o
//!   docs/schema`);
//! * every number in the JSON appears in the table (`--wide`, SI) to the digits printed
//!   there, and exactly (full precision) in the CSV where the CSV carries it: the one-row
//!   summary of `--format csv` and the sweep rows of `-o FILE`.

use assert_cmd::Command;
use serde_json::Value;
use std::path::Path;

fn fm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flightmech"))
}

/// Run in the repository root, expect success, return stdout.
fn ok(args: &[&str]) -> String {
    let out = fm()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

const AEROSONDE: [&str; 3] = ["aircraft/aerosonde.toml", "--polar", "0.0215,0.0255"];

/// (command, arguments) of the examples checked, the command name first. Few sweep points
/// keep the runs short; the lab4 turn exercises the trimmed-surfaces drag model.
fn examples() -> Vec<Vec<&'static str>> {
    let mut v: Vec<Vec<&str>> = vec![
        vec![
            "atmosphere",
            "--from",
            "0",
            "--to",
            "20000",
            "--step",
            "5000",
        ],
        vec![
            "atmosphere",
            "--altitude",
            "40000 ft",
            "--geometric",
            "--temperature-offset",
            "-10 K",
        ],
    ];
    for (cmd, extra) in [
        ("turn", &["--bank", "30 deg", "--points", "5"][..]),
        ("climb", &["--altitude-step", "2000 m"][..]),
        ("range", &["--points", "5"][..]),
    ] {
        let mut a = vec![cmd];
        a.extend(AEROSONDE);
        a.extend(extra);
        v.push(a);
    }
    v.push(vec![
        "turn",
        "aircraft/b747.toml",
        "--load-factor",
        "1.5",
        "--points",
        "4",
    ]);
    v.push(vec!["range", "aircraft/b747.toml", "--points", "4"]);
    v.push(vec!["trim", "aircraft/aerosonde.toml"]);
    v.push(vec!["trim", "aircraft/lab4.toml", "--bank", "30 deg"]);
    v
}

/// The schema file of an example: `trim --moments-only` has its own.
fn schema_name(args: &[&str]) -> String {
    if args.contains(&"--moments-only") {
        "trim_moments".into()
    } else {
        args[0].into()
    }
}

fn json_of(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    serde_json::from_str(&ok(&a)).unwrap()
}

#[test]
fn json_output_validates_against_the_published_schema() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        "atmosphere",
        "check",
        "turn",
        "climb",
        "range",
        "trim",
        "trim_moments",
    ] {
        let file = root.join(format!("docs/schema/{c}.json"));
        let published =
            std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(
            published,
            ok(&["schema", c]),
            "docs/schema/{c}.json is stale: regenerate it with `flightmech schema all -o docs/schema`"
        );
    }
    let mut all = examples();
    all.push(vec![
        "trim",
        "aircraft/aerosonde.toml",
        "--moments-only",
        "--alpha",
        "2 deg",
    ]);
    // check (not in `examples`: it has no CSV and its tables are not every JSON number): a
    // surfaces aircraft, a derivatives aircraft, a tables aircraft and a rocket.
    for v in [
        "aircraft/lab4.toml",
        "aircraft/b747.toml",
        "aircraft/f16_nesc.toml",
        "aircraft/rockets/calisto.toml",
    ] {
        all.push(vec!["check", v]);
    }
    for args in all {
        let schema: Value = serde_json::from_str(
            &std::fs::read_to_string(root.join(format!("docs/schema/{}.json", schema_name(&args))))
                .unwrap(),
        )
        .unwrap();
        let validator = jsonschema::validator_for(&schema).unwrap();
        let v = json_of(&args);
        let errors: Vec<String> = validator.iter_errors(&v).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{args:?}: {errors:#?}");
        assert_eq!(v["command"], args[0]);
        assert_eq!(v["schema_version"], 1);
    }
}

#[test]
fn a_report_that_breaks_the_schema_is_caught() {
    // The validator is not vacuous: a number where a string belongs, and a missing key.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let schema: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("docs/schema/turn.json")).unwrap())
            .unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let mut v = json_of(&[
        "turn",
        AEROSONDE[0],
        AEROSONDE[1],
        AEROSONDE[2],
        "--bank",
        "30 deg",
        "--points",
        "3",
    ]);
    assert!(validator.is_valid(&v));
    v["vehicle"] = 3.into();
    assert!(!validator.is_valid(&v));
    v["vehicle"] = "x".into();
    v.as_object_mut().unwrap().remove("radius_m");
    assert!(!validator.is_valid(&v));
}

/// Every number-like substring of a table: (text, value).
fn numbers_in(text: &str) -> Vec<(String, f64)> {
    let b: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == '-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i + 1;
        while j < b.len() && (b[j].is_ascii_digit() || b[j] == '.') {
            j += 1;
        }
        if j + 1 < b.len()
            && b[j] == 'e'
            && (b[j + 1].is_ascii_digit()
                || (b[j + 1] == '-' && j + 2 < b.len() && b[j + 2].is_ascii_digit()))
        {
            j += 2;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
        }
        let s: String = b[i..j].iter().collect();
        if let Ok(v) = s.parse::<f64>() {
            out.push((s, v));
        }
        i = j;
    }
    out
}

/// Half a unit in the last printed digit of `s` ("3.79021e-5" → 5e-11, "1500" → 0.5).
fn half_ulp(s: &str) -> f64 {
    let (mantissa, exp) = match s.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (s, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    0.5 * 10f64.powi(exp - decimals)
}

/// Every numeric leaf of `v` with its path.
fn leaves(v: &Value, path: String, out: &mut Vec<(String, f64)>) {
    match v {
        Value::Number(n) => out.push((path, n.as_f64().unwrap())),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| leaves(x, format!("{path}[{i}]"), out)),
        Value::Object(m) => m
            .iter()
            .for_each(|(k, x)| leaves(x, format!("{path}.{k}"), out)),
        _ => {}
    }
}

#[test]
fn same_numbers_in_json_table_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    for args in examples() {
        let json = json_of(&args);
        let mut t = args.clone();
        if args[0] != "atmosphere" {
            t.push("--wide");
        }
        let table = ok(&t);
        let printed = numbers_in(&table);
        let mut all = Vec::new();
        leaves(&json, String::new(), &mut all);
        for (path, v) in &all {
            if path == ".schema_version" {
                continue;
            }
            // A table cell rounds v to its printed digits (1e-12 relative for the binary
            // representation of the printed decimal).
            // Distances flown (`_m` keys of kind Distance) print in km in SI tables.
            let scales: &[f64] = if path.ends_with("_m") {
                &[1.0, 1e-3]
            } else {
                &[1.0]
            };
            let found = scales.iter().any(|k| {
                let v = v * k;
                printed
                    .iter()
                    .any(|(s, x)| (x - v).abs() <= half_ulp(s) * (1.0 + 1e-9) + 1e-12 * v.abs())
            });
            assert!(
                found,
                "{args:?}: JSON {path} = {v} is not in the table:\n{table}"
            );
        }
        check_csv(&args, &json, dir.path());
    }
}

/// The CSV carries the summary scalars (`--format csv`; atmosphere: its rows) and the sweep
/// rows (`-o`) at full precision: the same f64 as the JSON, bit for bit.
fn check_csv(args: &[&str], json: &Value, dir: &Path) {
    if args[0] == "trim" {
        return check_trim_csv(args, json);
    }
    let path = dir.join("rows.csv");
    let mut a = args.to_vec();
    let p = path.to_str().unwrap();
    a.extend(["-o", p]);
    ok(&a);
    let rows_key = match args[0] {
        "atmosphere" => "rows",
        "turn" => "envelope",
        "climb" => "altitudes",
        _ => "sweep",
    };
    let mut rdr = csv::Reader::from_path(&path).unwrap();
    let header = rdr.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    let expected = json[rows_key].as_array().unwrap();
    assert_eq!(rows.len(), expected.len(), "{args:?}");
    let mut compared = 0;
    for (r, e) in rows.iter().zip(expected) {
        for (k, cell) in header.iter().zip(r.iter()) {
            // The atmosphere CSV names the altitudes alt_m and (geometric|geopotential)_alt_m.
            let key = match k {
                "alt_m" => "altitude_m",
                "geometric_alt_m" => "geometric_altitude_m",
                "geopotential_alt_m" => "geopotential_altitude_m",
                k => k,
            };
            match &e[key] {
                Value::Number(n) => {
                    assert_eq!(
                        cell.parse::<f64>().unwrap(),
                        n.as_f64().unwrap(),
                        "{args:?} {k}"
                    );
                    compared += 1;
                }
                Value::Null => assert_eq!(cell, "", "{args:?} {k}"),
                Value::String(s) => assert_eq!(cell, s, "{args:?} {k}"),
                other => panic!("{args:?}: {k} = {other} in the JSON row"),
            }
        }
    }
    assert!(compared > 0, "{args:?}: no number compared");
    if args[0] == "atmosphere" {
        return;
    }
    let mut a = args.to_vec();
    a.extend(["--format", "csv"]);
    let text = ok(&a);
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header = rdr.headers().unwrap().clone();
    let row = rdr.records().next().unwrap().unwrap();
    let mut n = 0;
    for (k, cell) in header.iter().zip(row.iter()) {
        match &json[k] {
            Value::Number(x) => {
                assert_eq!(
                    cell.parse::<f64>().unwrap(),
                    x.as_f64().unwrap(),
                    "{args:?} {k}"
                );
                n += 1;
            }
            Value::Null => assert_eq!(cell, ""),
            _ => {}
        }
    }
    let scalars = json
        .as_object()
        .unwrap()
        .iter()
        .filter(|(k, v)| v.is_number() && k.as_str() != "schema_version")
        .count();
    assert_eq!(
        n, scalars,
        "{args:?}: the summary CSV lacks a number of the JSON"
    );
}

/// `trim --format csv`: one row, 13 significant digits (`{:.12e}`, the 0.1.0 format); its
/// columns are JSON keys or named after them.
fn check_trim_csv(args: &[&str], json: &Value) {
    let mut a = args.to_vec();
    a.extend(["--format", "csv"]);
    let text = ok(&a);
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header = rdr.headers().unwrap().clone();
    let row = rdr.records().next().unwrap().unwrap();
    for (k, cell) in header.iter().zip(row.iter()) {
        let j = match k {
            "tas_m_s" => &json["condition"]["airspeed_m_s"],
            "altitude_m" => &json["condition"]["altitude_m"],
            "q_pa" => &json["dynamic_pressure_pa"],
            k if k.starts_with("residual_") => &json["residuals"][&k["residual_".len()..]],
            k => &json[k],
        };
        let (x, v) = (
            cell.parse::<f64>().unwrap(),
            j.as_f64().unwrap_or_else(|| panic!("{k}")),
        );
        // 13 significant digits: half a unit in the 13th.
        assert!(
            (x - v).abs() <= 5e-13 * v.abs() + 1e-300,
            "{args:?} {k}: CSV {x} JSON {v}"
        );
    }
}
