//! Flag groups shared by several subcommands.

use clap::{Args as ClapArgs, ValueEnum};
use std::path::PathBuf;

/// `--format table|csv|json` for the summary on stdout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    #[default]
    Table,
    Csv,
    Json,
}

/// `--units si|imperial|pilot` for human-readable tables (CSV and JSON are always SI).
pub use crate::report::render::Units as UnitSystem;

/// `--units` and `--wide`: flatten into the `Args` of a command whose tables follow them.
#[derive(ClapArgs, Debug, Clone, Copy, Default)]
pub struct UnitArgs {
    /// Units of the tables for people (pilot: kt, ft, ft/min, nm, lb, with KEAS and KCAS
    /// beside KTAS). CSV and JSON are always SI with unit-suffixed keys.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Every column and every row of the sweep tables (by default they fit 120 characters
    /// and show about a dozen rows; JSON and -o always carry everything).
    #[arg(long)]
    pub wide: bool,
}

impl UnitArgs {
    /// The table view these flags ask for.
    pub fn view(&self) -> crate::report::render::View {
        crate::report::render::View {
            units: self.units,
            wide: self.wide,
        }
    }
}

/// Print a typed report on stdout in `format`: its tables in `units`, its one-row summary
/// CSV, or its JSON (envelope with `schema_version` and `command`).
/// `view` (units, wide) changes the tables only.
pub fn emit<R: crate::report::render::Render>(
    report: &R,
    format: Format,
    view: crate::report::render::View,
) -> Result<(), super::CliError> {
    use std::io::Write;
    let text = match format {
        Format::Table => report.render_text(view),
        Format::Csv => crate::report::render::summary_csv(report)
            .map_err(|e| super::CliError::numerical(format!("CSV: {e}")))?,
        Format::Json => {
            let mut s = crate::report::output::to_json(R::COMMAND, report)
                .map_err(|e| super::CliError::numerical(format!("JSON: {e}")))?;
            s.push('\n');
            s
        }
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| super::CliError::io("cannot write to stdout", e))
}

/// Write CSV rows to `path` atomically (exit 2 if the file cannot be written).
pub fn write_rows<T: serde::Serialize>(
    path: &std::path::Path,
    rows: impl IntoIterator<Item = T>,
) -> Result<(), super::CliError> {
    crate::report::render::write_csv_rows(path, rows)
        .map_err(|e| super::CliError::input_msg(format!("cannot write {}: {e}", path.display())))
}

/// Output flags: summary format, CSV history, SVG plot.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct OutputArgs {
    /// Summary format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the time history or sweep as CSV to FILE.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `--plot FILE.svg`: draw the result as an SVG chart (docs/plots.md). Flatten it into the
/// `Args` of a command that draws one, and write the figure with [`write_plot`].
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct PlotArgs {
    /// Draw the result as an SVG chart into FILE (no fonts needed; any browser shows it).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Write `figure` to `path`: exit 2 if the file cannot be written, 3 if the figure cannot be
/// drawn (a series with no finite point is a numerical failure upstream, never an empty plot).
pub fn write_plot(
    figure: &crate::report::plot::Figure,
    path: &std::path::Path,
) -> Result<(), super::CliError> {
    use crate::report::plot::PlotError;
    figure.write_svg(path).map_err(|e| match e {
        PlotError::Io { .. } => super::CliError::input_msg(e),
        other => super::CliError::numerical(other),
    })
}

/// The condition flags shared by every aircraft command. Values use the same unit syntax as
/// the vehicle file (`--airspeed "120 kt"`); each overrides `[condition]`.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct ConditionArgs {
    /// ISA geopotential altitude, e.g. "3000 m" or "10000 ft".
    #[arg(long, allow_hyphen_values = true)]
    pub altitude: Option<String>,
    /// True airspeed, e.g. "60 m/s" or "116 kt".
    #[arg(long, conflicts_with_all = ["eas", "mach"])]
    pub airspeed: Option<String>,
    /// Equivalent airspeed.
    #[arg(long, conflicts_with = "mach")]
    pub eas: Option<String>,
    /// Mach number.
    #[arg(long)]
    pub mach: Option<f64>,
    /// Flight-path angle, e.g. "3 deg".
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<String>,
    /// Bank angle, e.g. "60 deg".
    #[arg(long, allow_hyphen_values = true)]
    pub bank: Option<String>,
    /// Load factor n = L/W, g.
    #[arg(long = "load-factor", allow_hyphen_values = true)]
    pub load_factor: Option<f64>,
    /// Mass, e.g. "1000 kg".
    #[arg(long)]
    pub mass: Option<String>,
    /// CG x position (geometry frame, aft of the datum), e.g. "2.3 m"; or a fraction of the
    /// MAC such as "25 %MAC".
    #[arg(long)]
    pub cg: Option<String>,
    /// ISA temperature offset, e.g. "10 K".
    #[arg(long = "temperature-offset", allow_hyphen_values = true)]
    pub temperature_offset: Option<String>,
}

/// Smallest integrator tolerance a command accepts: below 1e-14 the error estimate of a state
/// of order one is rounding noise (double precision resolves 2.2e-16), and the step size
/// collapses; an `--atol` of 1e-30 used to make `orient --six-dof` run for minutes.
pub const TOLERANCE_MIN: f64 = 1e-14;

/// An integrator tolerance (`--rtol` or `--atol`, `flag` without dashes): the same bounds on
/// every command, [1e-14, 1).
pub fn integrator_tolerance(flag: &str, v: f64) -> Result<f64, super::CliError> {
    if v.is_finite() && (TOLERANCE_MIN..1.0).contains(&v) {
        Ok(v)
    } else {
        Err(super::CliError::input_msg(format!(
            "--{flag} must be in [1e-14, 1), got {v:e}{}",
            if v > 0.0 && v < TOLERANCE_MIN {
                " (below what double precision can deliver)"
            } else {
                ""
            }
        )))
    }
}

/// Flags whose value is a file the command writes.
const OUTPUT_FLAGS: &[&str] = &[
    "-o",
    "--output",
    "--plot",
    "--matrices",
    "--export",
    "--curves",
];
/// Flags whose value is a file the command reads (besides its positional files).
const INPUT_FLAGS: &[&str] = &["--torque-file", "--control-file"];

/// The identity of a path for comparison: canonical when it exists, else its canonical
/// folder and its name (the file a write would create).
fn path_identity(p: &std::path::Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (std::fs::canonicalize(&parent), p.file_name()) {
        (Ok(d), Some(n)) => d.join(n),
        _ => p.to_path_buf(),
    }
}

/// Refuse, before anything runs, an output path that is one of the run's input files or
/// another of its outputs (`orient lab4.toml -o lab4.toml` used to overwrite the vehicle
/// file; `-o X --plot X` let one output replace the other). `args` are the command-line
/// arguments after the program name. Positional arguments that name existing files are the
/// inputs (vehicle files, `rocket merge` shards), with the values of `--torque-file` and
/// `--control-file`.
pub fn output_path_conflict(args: &[std::ffi::OsString]) -> Option<String> {
    let mut outputs: Vec<(String, PathBuf)> = Vec::new();
    let mut inputs: Vec<PathBuf> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let a = args[i].to_string_lossy().into_owned();
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
            _ => (a.clone(), None),
        };
        let is_out = OUTPUT_FLAGS.contains(&flag.as_str());
        let is_in = INPUT_FLAGS.contains(&flag.as_str());
        if is_out || is_in {
            let v = match inline {
                Some(v) => Some(PathBuf::from(v)),
                None => {
                    i += 1;
                    args.get(i).map(PathBuf::from)
                }
            };
            if let Some(v) = v {
                if is_out {
                    outputs.push((flag, v));
                } else {
                    inputs.push(v);
                }
            }
        } else if !a.starts_with('-') && std::path::Path::new(&a).is_file() {
            inputs.push(PathBuf::from(&a));
        }
        i += 1;
    }
    let ins: Vec<PathBuf> = inputs.iter().map(|p| path_identity(p)).collect();
    for (k, (flag, p)) in outputs.iter().enumerate() {
        let id = path_identity(p);
        if let Some(j) = ins.iter().position(|x| *x == id) {
            return Some(format!(
                "{flag} {} is one of the run's input files ({}): writing it would destroy the input; choose another output path",
                p.display(),
                inputs[j].display()
            ));
        }
        if let Some((other, _)) = outputs[..k].iter().find(|(_, q)| path_identity(q) == id) {
            return Some(format!(
                "{flag} {} is also the path given to {other}: one output would replace the other; give each output its own path",
                p.display()
            ));
        }
    }
    None
}

/// Most rows of a sweep table (`--points`): a bound on the work known before it starts, the
/// same as `climb`'s altitude table.
pub const MAX_TABLE_POINTS: usize = 100_000;

/// `--points`: in 2 … [`MAX_TABLE_POINTS`].
pub fn table_points(v: usize) -> Result<usize, super::CliError> {
    if (2..=MAX_TABLE_POINTS).contains(&v) {
        Ok(v)
    } else {
        Err(super::CliError::input_msg(format!(
            "--points {v}: give 2 … {MAX_TABLE_POINTS} speeds"
        )))
    }
}

#[cfg(test)]
mod output_path_tests {
    use super::*;
    use std::ffi::OsString;

    fn args(v: &[&str]) -> Vec<OsString> {
        v.iter().map(OsString::from).collect()
    }

    #[test]
    fn an_output_equal_to_an_input_or_another_output_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let vehicle = dir.path().join("v.toml");
        std::fs::write(&vehicle, "x").unwrap();
        let v = vehicle.to_str().unwrap();
        let o = dir.path().join("o.csv");
        let o = o.to_str().unwrap();
        let m = output_path_conflict(&args(&["orient", v, "-o", v])).unwrap();
        assert!(m.contains("input"), "{m}");
        // The same file by another spelling.
        let other = format!("{}/./v.toml", dir.path().display());
        assert!(output_path_conflict(&args(&["trim", v, &format!("--output={other}")])).is_some());
        let m = output_path_conflict(&args(&["turn", v, "-o", o, "--plot", o])).unwrap();
        assert!(m.contains("--plot") && m.contains("-o"), "{m}");
        assert!(output_path_conflict(&args(&["modes", v, "-o", o, "--matrices", o])).is_some());
        let tf = dir.path().join("t.csv");
        std::fs::write(&tf, "t").unwrap();
        let tf = tf.to_str().unwrap();
        assert!(output_path_conflict(&args(&["orient", "--torque-file", tf, "-o", tf])).is_some());
        // Distinct paths pass.
        let p = dir.path().join("p.svg");
        assert!(
            output_path_conflict(&args(&["turn", v, "-o", o, "--plot", p.to_str().unwrap()]))
                .is_none()
        );
    }
}
