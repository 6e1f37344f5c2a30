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
