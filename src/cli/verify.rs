//! `flightmech verify`: run the built-in verification suite (`crate::verify`) and print
//! case, reference and source, tolerance, our value, error and PASS/FAIL.
//!
//! Printed precision is chosen so that the output is the same on every machine: our value
//! to 6 significant digits, the error to 2, and an error below a thousandth of its
//! tolerance (noise that a different CPU or libm may change in its last digits) as
//! "< 1e-N"; the sample where the error is largest is named only when the errors of the
//! samples differ by more than that noise level. `docs/validation.md` is this
//! command's `--format markdown` output, and a test holds it to that.

use super::{CliError, Outcome};
use crate::report::table::{num, Table};
use crate::verify::report::verify_report;
use crate::verify::{
    all_cases, matches, parse_references, CaseResult, References, Shape, Tolerance,
    REFERENCES_NAME, REFERENCES_TOML,
};
use clap::{Args as ClapArgs, ValueEnum};
use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The fixed header of docs/validation.md (how it is generated, what a row means, notes).
const VALIDATION_HEADER: &str = include_str!("../verify/validation_header.md");

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum VerifyFormat {
    #[default]
    Table,
    Json,
    /// The tables of docs/validation.md.
    Markdown,
}

#[derive(ClapArgs, Debug)]
pub struct Args {
    /// Output format.
    #[arg(long, value_enum, default_value_t = VerifyFormat::Table)]
    pub format: VerifyFormat,
    /// Run only the cases whose id contains PATTERN, or matches it as a glob with `*`
    /// (e.g. `nesc02`, `b747.*.re`).
    #[arg(long = "case", value_name = "PATTERN")]
    pub case: Option<String>,
    /// List the cases (id, quantity, unit, source, tolerance) without running them.
    #[arg(long)]
    pub list: bool,
    /// Read the references from FILE instead of the compiled-in copy of
    /// src/verify/references.toml.
    #[arg(long, value_name = "FILE")]
    pub references: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    let refs = load_references(&args)?;
    if let Some(p) = &args.case {
        if !all_cases().iter().any(|c| matches(c.id, p)) {
            return Err(CliError::input_msg(format!(
                "--case {p}: no case matches (`flightmech verify --list` lists them)"
            )));
        }
    }
    if args.list {
        print(&list(&refs, args.case.as_deref()))?;
        return Ok(Outcome::Success);
    }
    let start = Instant::now();
    let results = crate::verify::run(&refs, args.case.as_deref(), &mut |i, n, id| {
        // Progress only when the run is long.
        if start.elapsed().as_secs_f64() > 1.0 {
            eprintln!("verify: case {}/{n}: {id}", i + 1);
        }
    });
    let text = match args.format {
        VerifyFormat::Table => table(&results),
        // The whole suite is docs/validation.md: its fixed header, then the tables.
        VerifyFormat::Markdown if args.case.is_none() => {
            format!("{}{}", VALIDATION_HEADER, markdown(&results))
        }
        VerifyFormat::Markdown => markdown(&results),
        VerifyFormat::Json => {
            let references = args
                .references
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| format!("{REFERENCES_NAME} (compiled in)"));
            let report = verify_report(&results, references, args.case.clone());
            let mut s = crate::report::output::to_json("verify", &report)
                .map_err(|e| CliError::numerical(e.to_string()))?;
            s.push('\n');
            s
        }
    };
    print(&text)?;
    let failed: Vec<&CaseResult> = results.iter().filter(|r| !r.pass).collect();
    if failed.is_empty() {
        return Ok(Outcome::Success);
    }
    for r in &failed {
        eprintln!("FAIL {}: {}", r.id, why(r));
    }
    eprintln!("{}", summary(&results));
    Ok(Outcome::No)
}

fn load_references(args: &Args) -> Result<References, CliError> {
    match &args.references {
        None => parse_references(REFERENCES_TOML, REFERENCES_NAME).map_err(CliError::input),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                CliError::input_msg(format!("cannot read the references `{}`: {e}", p.display()))
            })?;
            parse_references(&text, &p.display().to_string()).map_err(CliError::input)
        }
    }
}

fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| CliError::io("writing stdout", e))
}

/// A number as written in a reference file: shortest round-trip decimal, exponent form
/// for very small or large magnitudes.
fn short(x: f64) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit == "1" {
        String::new()
    } else {
        format!(" {unit}")
    }
}

fn tolerance(t: Tolerance, unit: &str) -> String {
    match t {
        Tolerance::Absolute(b) => format!("{}{}", short(b), unit_suffix(unit)),
        Tolerance::Relative(b) => format!("{} rel", short(b)),
    }
}

/// Errors below this fraction of their tolerance are printed as a bound only.
const NOISE: f64 = 1e-2;

/// Is the error at noise level (below a hundredth of its tolerance)?
fn noise(r: &CaseResult) -> bool {
    r.error.is_finite() && r.error < NOISE * r.reference.tolerance.bound()
}

/// Is the worst sample meaningful: do the samples' errors differ by more than noise?
fn worst_is_resolved(r: &CaseResult) -> bool {
    r.samples > 1 && !noise(r) && r.error_spread >= NOISE * r.reference.tolerance.bound()
}

fn error_cell(r: &CaseResult) -> String {
    if !r.error.is_finite() {
        return "—".into();
    }
    if noise(r) {
        let floor = 10f64.powf((NOISE * r.reference.tolerance.bound()).log10().ceil());
        return format!("< {floor:e}");
    }
    format!("{:.1e}", r.error)
}

/// Cells of one result: reference, ours, worst-at (stable across machines, see the module doc).
fn value_cells(r: &CaseResult) -> (String, String, String) {
    let Some(w) = &r.worst else {
        return ("—".into(), "—".into(), "—".into());
    };
    if r.samples > 1 && noise(r) {
        let n = format!("{} samples", r.samples);
        return (n.clone(), n, "—".into());
    }
    let at = if worst_is_resolved(r) {
        w.label.clone()
    } else if r.samples > 1 {
        format!("all {} samples", r.samples)
    } else {
        "—".to_string()
    };
    (short(w.reference), num(w.ours, 6), at)
}

fn verdict(r: &CaseResult) -> &'static str {
    if r.pass {
        "PASS"
    } else {
        "FAIL"
    }
}

fn why(r: &CaseResult) -> String {
    if let Some(f) = &r.failure {
        return f.clone();
    }
    let w = r
        .worst
        .as_ref()
        .expect("a result without failure has a worst sample");
    let at = if w.label.is_empty() {
        String::new()
    } else {
        format!(" at {}", w.label)
    };
    format!(
        "ours {} vs reference {}{}: error {:.3e} > tolerance {}",
        w.ours,
        w.reference,
        at,
        r.error,
        tolerance(r.reference.tolerance, r.unit)
    )
}

fn summary(results: &[CaseResult]) -> String {
    let pass = results.iter().filter(|r| r.pass).count();
    format!("{pass} of {} cases pass", results.len())
}

const HEADERS: [&str; 9] = [
    "case",
    "quantity",
    "reference",
    "source",
    "tolerance",
    "ours",
    "error",
    "worst at",
    "result",
];

fn row(r: &CaseResult) -> [String; 9] {
    let (reference, ours, at) = value_cells(r);
    [
        r.id.to_string(),
        format!(
            "{}{}",
            r.quantity,
            if r.unit == "1" {
                String::new()
            } else {
                format!(", {}", r.unit)
            }
        ),
        reference,
        r.reference.source.clone(),
        tolerance(r.reference.tolerance, r.unit),
        ours,
        error_cell(r),
        at,
        verdict(r).to_string(),
    ]
}

/// Results grouped, in case order, keeping each group's first position.
fn groups(results: &[CaseResult]) -> Vec<(&'static str, Vec<&CaseResult>)> {
    let mut out: Vec<(&'static str, Vec<&CaseResult>)> = Vec::new();
    for r in results {
        match out.iter_mut().find(|(g, _)| *g == r.group) {
            Some((_, v)) => v.push(r),
            None => out.push((r.group, vec![r])),
        }
    }
    out
}

fn table(results: &[CaseResult]) -> String {
    let mut s = String::new();
    for (g, rs) in groups(results) {
        let mut t = Table::new(HEADERS).with_title(g);
        for r in rs {
            t.push(row(r));
        }
        s.push_str(&t.render());
        s.push('\n');
    }
    s.push_str(&summary(results));
    s.push('\n');
    s
}

fn md_cell(c: &str) -> String {
    c.replace('|', "\\|")
}

fn markdown(results: &[CaseResult]) -> String {
    let mut s = String::new();
    for (g, rs) in groups(results) {
        s.push_str(&format!("### {g}\n\n"));
        s.push_str(&format!("| {} |\n", HEADERS.join(" | ")));
        s.push_str(&format!("|{}\n", "---|".repeat(HEADERS.len())));
        for r in &rs {
            let cells: Vec<String> = row(r).iter().map(|c| md_cell(c)).collect();
            s.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        s.push('\n');
        for r in rs {
            s.push_str(&format!(
                "- `{}`: {}.\n",
                r.id,
                md_cell(&r.reference.reason)
            ));
        }
        s.push('\n');
    }
    s.push_str(&format!("**{}.**\n", summary(results)));
    s
}

fn list(refs: &References, pattern: Option<&str>) -> String {
    let mut t = Table::new([
        "case",
        "group",
        "quantity",
        "unit",
        "reference",
        "source",
        "tolerance",
    ]);
    for c in all_cases()
        .iter()
        .filter(|c| pattern.is_none_or(|p| matches(c.id, p)))
    {
        let r = refs.get(c.id).expect("references cover every case");
        let reference = match c.shape {
            Shape::Value => short(r.values[0]),
            Shape::Values(labels) => labels
                .iter()
                .zip(&r.values)
                .map(|(l, v)| format!("{l} {}", short(*v)))
                .collect::<Vec<_>>()
                .join(", "),
            Shape::Rows { input, input_unit } => {
                format!("{} rows by {input} ({input_unit})", r.values.len())
            }
            Shape::Data(d) => d.to_string(),
        };
        t.push([
            c.id.to_string(),
            c.group.to_string(),
            c.quantity.to_string(),
            c.unit.to_string(),
            reference,
            r.source.clone(),
            tolerance(r.tolerance, c.unit),
        ]);
    }
    let mut s = t.render();
    s.push('\n');
    s
}
