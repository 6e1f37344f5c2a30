//! `flightmech atmosphere`: a US1976 table (docs/atmosphere.md).

use super::common::{emit, write_plot, write_rows, Format, OutputArgs, PlotArgs, UnitSystem};
use super::{CliError, Outcome};
use crate::analysis::atmosphere::{atmosphere_table, AtmosphereRow};
use crate::physics::atmosphere::{
    geopotential_to_geometric_m, max_geopotential_altitude_m, MAX_GEOMETRIC_ALTITUDE_M,
    MIN_GEOPOTENTIAL_ALTITUDE_M,
};
use crate::report::plot::{Figure, Legend, Panel};
use crate::report::render::csv_string;
use crate::report::views::atmosphere::csv_rows;
use crate::units::{parse_expect, Dim};
use std::io::Write;

/// Most rows one table may have (a step far too small for the range is a usage mistake).
const MAX_ROWS: usize = 1_000_000;

/// US Standard Atmosphere 1976 table: T, p, ρ, a, μ, ν.
///
/// Altitudes use the unit syntax of the vehicle file ("10000 ft"); bare numbers are metres.
/// They are geopotential unless `--geometric` is given. With no altitude flag the table runs
/// from 0 to 80 km every 5 km.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// One altitude, e.g. "3000 m" or "10000 ft".
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["from", "to", "step"])]
    pub altitude: Option<String>,
    /// First altitude of a sweep.
    #[arg(long, allow_hyphen_values = true, requires_all = ["to", "step"])]
    pub from: Option<String>,
    /// Last altitude of a sweep (included when it falls on the step grid).
    #[arg(long, allow_hyphen_values = true, requires = "from")]
    pub to: Option<String>,
    /// Altitude step of a sweep (> 0).
    #[arg(long, allow_hyphen_values = true, requires = "from")]
    pub step: Option<String>,
    /// ISA temperature offset dT (a difference, within ±80 K as in the vehicle file), e.g.
    /// "10 K" or "-15 K"; bare numbers are K. degC and degF are refused: absolute scales.
    #[arg(long = "temperature-offset", allow_hyphen_values = true)]
    pub temperature_offset: Option<String>,
    /// Altitudes are geometric (height above sea level) instead of geopotential.
    #[arg(long)]
    pub geometric: bool,
    /// Units of the table for people (CSV and JSON are always SI).
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    let d_t = match &args.temperature_offset {
        Some(s) => super::common::checked_flag(
            "temperature-offset",
            s,
            crate::input::vehicle::Checked::TemperatureOffset,
        )?,
        None => 0.0,
    };
    let report = atmosphere_table(&altitudes(&args)?, d_t, args.geometric)
        .map_err(|e| CliError::input_msg(e.to_string()))?;
    if let Some(path) = &args.output.output {
        write_rows(path, csv_rows(&report))?;
    }
    if let Some(path) = &args.plot.plot {
        write_plot(&figure(&report.rows, d_t, args.geometric)?, path)?;
    }
    if args.output.format == Format::Csv {
        let text =
            csv_string(csv_rows(&report)).map_err(|e| CliError::numerical(format!("CSV: {e}")))?;
        let mut out = std::io::stdout().lock();
        return out
            .write_all(text.as_bytes())
            .and_then(|_| out.flush())
            .map(|_| Outcome::Success)
            .map_err(|e| CliError::io("cannot write to stdout", e));
    }
    emit(
        &report,
        args.output.format,
        crate::report::render::View::units(args.units),
    )?;
    Ok(Outcome::Success)
}

/// T, p and ρ against altitude, side by side with a shared altitude axis (p and ρ on log
/// axes: they fall by five decades over 0–86 km). With an ISA offset the standard day is
/// drawn dashed beside it.
fn figure(rows: &[AtmosphereRow], d_t: f64, geometric: bool) -> Result<Figure, CliError> {
    let alt_km: Vec<f64> = rows.iter().map(|r| r.altitude_m / 1000.0).collect();
    let col = |f: fn(&AtmosphereRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let (t, p, rho) = (
        col(|s| s.temperature_k),
        col(|s| s.pressure_pa),
        col(|s| s.density_kg_m3),
    );
    let y_label = if geometric {
        "Z geometric altitude (km)"
    } else {
        "H geopotential altitude (km)"
    };
    let day = format!("ISA{d_t:+} K");
    let std_day = if d_t != 0.0 {
        let h: Vec<f64> = rows.iter().map(|r| r.geopotential_altitude_m).collect();
        let s = atmosphere_table(&h, 0.0, false).map_err(|e| CliError::input_msg(e.to_string()))?;
        Some(s.rows)
    } else {
        None
    };
    let single = rows.len() == 1;
    let panel = |x_label: &str, xs: &[f64], f: fn(&AtmosphereRow) -> f64, log: bool| {
        let mut p = Panel::new().x_label(x_label).legend(Legend::None);
        if log {
            p = p.x_log();
        }
        p = if single {
            p.scatter(&day, xs, &alt_km)
        } else {
            p.line(&day, xs, &alt_km)
        };
        if let Some(s) = &std_day {
            let xs0: Vec<f64> = s.iter().map(f).collect();
            p = p
                .series(
                    crate::report::plot::Series::line("ISA", &xs0, &alt_km)
                        .dashed()
                        .color("#777"),
                )
                .legend(Legend::TopRight);
        }
        p
    };
    Ok(Figure::new(&format!(
        "US Standard Atmosphere 1976{}",
        if d_t != 0.0 {
            format!(", {day}")
        } else {
            String::new()
        }
    ))
    .size(1000.0, 520.0)
    .columns(3)
    .share_y()
    .push(panel("T (K)", &t, |s| s.temperature_k, false).y_label(y_label))
    .push(panel("p (Pa)", &p, |s| s.pressure_pa, true))
    .push(panel("ρ (kg/m³)", &rho, |s| s.density_kg_m3, true)))
}

fn parse_altitude(flag: &str, text: &str) -> Result<f64, CliError> {
    parse_expect(text, Dim::LENGTH).map_err(|e| CliError::input_msg(format!("--{flag}: {e}")))
}

/// The altitudes asked for (as given: geopotential, or geometric with `--geometric`),
/// each checked against the model's range.
fn altitudes(args: &Args) -> Result<Vec<f64>, CliError> {
    let (lo, hi, kind) = if args.geometric {
        (
            geopotential_to_geometric_m(MIN_GEOPOTENTIAL_ALTITUDE_M),
            MAX_GEOMETRIC_ALTITUDE_M,
            "geometric",
        )
    } else {
        (
            MIN_GEOPOTENTIAL_ALTITUDE_M,
            max_geopotential_altitude_m(),
            "geopotential",
        )
    };
    let check = |flag: &str, v: f64| -> Result<f64, CliError> {
        // 1 mm of slack: "86 km" with --geometric, "84852 m" without.
        if v < lo - 1e-3 || v > hi + 1e-3 {
            return Err(CliError::input_msg(format!(
                "--{flag}: {v} m ({kind}) is outside the US1976 model, which covers {lo:.1} m \
                 to {hi:.1} m {kind} (−5 km … 86 km geometric){}",
                if args.geometric {
                    ""
                } else {
                    "; add --geometric to give heights above sea level"
                }
            )));
        }
        Ok(v.clamp(lo, hi))
    };
    if let Some(a) = &args.altitude {
        return Ok(vec![check("altitude", parse_altitude("altitude", a)?)?]);
    }
    let (from, to, step) = match (&args.from, &args.to, &args.step) {
        (Some(f), Some(t), Some(s)) => (
            check("from", parse_altitude("from", f)?)?,
            check("to", parse_altitude("to", t)?)?,
            parse_altitude("step", s)?,
        ),
        _ => (0.0, 80_000.0, 5_000.0),
    };
    if step <= 0.0 {
        return Err(CliError::input_msg(format!(
            "--step: the step must be positive, got {step} m"
        )));
    }
    if from > to {
        return Err(CliError::input_msg(format!(
            "--from {from} m is above --to {to} m; the sweep runs upwards with a positive step \
             (swap the two)"
        )));
    }
    // Number of steps; a `to` within 1e-9 of a step of the grid is included.
    let n_steps = ((to - from) / step * (1.0 + 1e-12) + 1e-9).floor();
    if n_steps + 1.0 > MAX_ROWS as f64 {
        return Err(CliError::input_msg(format!(
            "--step {step} m gives {} rows from {from} m to {to} m; at most {MAX_ROWS} are \
             allowed (use a larger step)",
            n_steps + 1.0
        )));
    }
    let n = n_steps as usize;
    Ok((0..=n)
        .map(|i| {
            if i == n && ((from + step * n as f64) - to).abs() <= 1e-9 * step.max(1.0) {
                to
            } else {
                from + step * i as f64
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(from: &str, to: &str, step: &str) -> Args {
        Args {
            altitude: None,
            from: Some(from.into()),
            to: Some(to.into()),
            step: Some(step.into()),
            temperature_offset: None,
            geometric: false,
            units: UnitSystem::Si,
            output: OutputArgs::default(),
            plot: PlotArgs::default(),
        }
    }

    #[test]
    fn sweep_grid() {
        let a = altitudes(&args("0", "20000", "1000")).unwrap();
        assert_eq!(a.len(), 21);
        assert_eq!(a[20], 20_000.0);
        let a = altitudes(&args("0", "1000", "300")).unwrap();
        assert_eq!(a, vec![0.0, 300.0, 600.0, 900.0]);
        // 0.1 steps do not lose the end point to rounding.
        let a = altitudes(&args("0", "0.3", "0.1")).unwrap();
        assert_eq!(a.len(), 4);
        assert_eq!(a[3], 0.3);
        let a = altitudes(&args("0 ft", "10000 ft", "1000 ft")).unwrap();
        assert_eq!(a.len(), 11);
        assert!((a[10] - 3048.0).abs() < 1e-9);
    }

    #[test]
    fn sweep_errors() {
        assert!(altitudes(&args("0", "1000", "0")).is_err());
        assert!(altitudes(&args("0", "1000", "-5")).is_err());
        assert!(altitudes(&args("1000", "0", "100")).is_err());
        assert!(altitudes(&args("0", "90000", "100")).is_err());
        assert!(altitudes(&args("0", "80000", "1 mm")).is_err());
        assert!(altitudes(&args("0", "1000", "5 s")).is_err());
    }

    #[test]
    fn temperature_offsets_follow_the_vehicle_file() {
        use crate::input::vehicle::Checked;
        let t = |s: &str| Checked::TemperatureOffset.parse(s).map(|(x, _)| x);
        assert_eq!(t("10 K").unwrap(), 10.0);
        assert_eq!(t("-15 K").unwrap(), -15.0);
        assert!((t("18 degR").unwrap() - 10.0).abs() < 1e-12);
        assert_eq!(t("5").unwrap(), 5.0);
        assert!(t("5 m").is_err());
        // absolute scales and offsets beyond the file's ±80 K are refused
        assert!(t("-15 degC").unwrap_err().message.contains("absolute"));
        assert!(t("18 degF").is_err());
        assert!(t("1000 K").unwrap_err().message.contains("≤ 80 K"));
        assert!(Checked::TemperatureOffset
            .parse("50 K")
            .unwrap()
            .1
            .is_some());
    }
}
