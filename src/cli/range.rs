//! `flightmech range`: Breguet range and endurance, best-range and best-endurance speeds,
//! and the cruise integrated step by step in fuel burned.

use super::common::{emit, write_rows, ConditionArgs, OutputArgs, UnitArgs};
use super::performance::{perf_error, setup, warn, PolarArgs};
use super::{CliError, Outcome};
use crate::analysis::performance::range::{range_report, Cruise};
use crate::units::{parse_expect, Dim};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Vehicle file (TOML).
    pub vehicle: PathBuf,
    #[command(flatten)]
    pub condition: ConditionArgs,
    #[command(flatten)]
    pub polar: PolarArgs,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Fuel burned in the cruise, e.g. "4000 lb" (default: [propulsion] fuel).
    #[arg(long, allow_hyphen_values = true)]
    pub fuel: Option<String>,
    /// Cruise at the best-range speed instead of the given airspeed.
    #[arg(long)]
    pub optimum: bool,
    /// Number of speeds in the range-against-speed table (-o).
    #[arg(long, default_value_t = 41, allow_hyphen_values = true)]
    pub points: usize,
    #[command(flatten)]
    pub units: UnitArgs,
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    let s = setup(&args.vehicle, &args.condition, &args.polar)?;
    if args.optimum && s.airspeed_from_flag {
        return Err(CliError::input_msg(
            "--optimum cruises at the best-range speed: give it or --airspeed/--eas/--mach, \
             not both",
        ));
    }
    warn(&s);
    let model = s.model();
    model.require_engine("range").map_err(perf_error)?;
    let fuel_kg = match &args.fuel {
        Some(t) => parse_expect(t, Dim::MASS)
            .map_err(|e| CliError::input_msg(format!("--fuel \"{t}\": {e}")))?,
        None => s.aircraft.propulsion.fuel_kg,
    };
    let cruise = Cruise {
        altitude_m: s.altitude_m,
        airspeed_m_s: s.airspeed_m_s,
        mass_start_kg: s.mass_kg,
        fuel_kg,
    };
    let report = range_report(
        &model,
        s.report_echo(),
        cruise,
        args.optimum,
        super::common::table_points(args.points)?,
    )
    .map_err(perf_error)?;
    if let Some(path) = &args.output.output {
        write_rows(path, &report.sweep)?;
    }
    emit(&report, args.output.format, args.units.view())?;
    Ok(Outcome::Success)
}
