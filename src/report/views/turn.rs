//! `flightmech turn`: the summary and the envelope table for people.

use crate::analysis::performance::turn::{TurnEnvelopeRow, TurnReport};
use crate::report::render::{
    column, field, sweep_row, sweep_table, AirData, Column, Field, Kind, Render, Units, View,
};
use crate::report::table::Table;

const FIELDS: [Field; 19] = [
    field("airspeed_m_s", "airspeed (true)", Kind::Airspeed),
    field(
        "load_factor",
        "load factor n = 1/cos(bank)",
        Kind::LoadFactor,
    ),
    field("bank_deg", "bank angle", Kind::AngleDeg),
    field("radius_m", "turn radius", Kind::Length),
    field("turn_rate_deg_s", "turn rate", Kind::AngularRateDeg),
    field("time_for_360_s", "time for a 360 deg turn", Kind::Time),
    field(
        "stall_speed_m_s",
        "stall speed in the turn (V_s*sqrt(n))",
        Kind::Airspeed,
    ),
    field(
        "stall_speed_1g_m_s",
        "stall speed, wings level (1 g)",
        Kind::Airspeed,
    ),
    field(
        "stall_speed_ratio",
        "stall-speed ratio turn/level",
        Kind::Ratio,
    ),
    field("cl", "lift coefficient in the turn", Kind::Ratio),
    field("drag_n", "drag in the turn", Kind::Force),
    field("thrust_available_n", "thrust available", Kind::Force),
    field("sustainable", "sustainable (thrust >= drag)", Kind::Ratio),
    field(
        "specific_excess_power_m_s",
        "specific excess power (T-D)V/W",
        Kind::VerticalSpeed,
    ),
    field(
        "load_factor_limit",
        "structural load-factor limit",
        Kind::LoadFactor,
    ),
    field("corner_speed_m_s", "corner speed", Kind::Airspeed),
    field(
        "max_instantaneous_turn_rate_deg_s",
        "max instantaneous turn rate (at corner speed)",
        Kind::AngularRateDeg,
    ),
    field(
        "max_sustained_turn_rate_deg_s",
        "max sustained turn rate",
        Kind::AngularRateDeg,
    ),
    field(
        "max_sustained_turn_rate_airspeed_m_s",
        "speed of max sustained turn rate",
        Kind::Airspeed,
    ),
];

/// Columns of the envelope table (the limit names follow as text).
const ENVELOPE: [Column; 7] = [
    column("V", Kind::Airspeed),
    column("n sust.", Kind::LoadFactor),
    column("ω sust.", Kind::AngularRateDeg),
    column("R sust.", Kind::Length),
    column("n inst.", Kind::LoadFactor),
    column("ω inst.", Kind::AngularRateDeg),
    column("R inst.", Kind::Length),
];

impl Render for TurnReport {
    const COMMAND: &'static str = "turn";

    fn title(&self) -> String {
        format!("flightmech turn — {}", self.echo.vehicle)
    }

    fn fields(&self) -> &'static [Field] {
        &FIELDS
    }

    fn air(&self) -> Option<AirData> {
        Some(AirData {
            altitude_m: self.altitude_m,
            temperature_offset_k: self.echo.temperature_offset_k,
        })
    }

    fn extra_tables(&self, view: View) -> Vec<Table> {
        let mut t = sweep_table(
            "Turn envelope against true airspeed (— : cannot sustain level flight)",
            &ENVELOPE,
            view.units,
        );
        t.headers.push("instantaneous limit".into());
        for r in self
            .envelope
            .iter()
            .step_by(view.every(self.envelope.len()))
        {
            t.push(envelope_row(r, view.units));
        }
        vec![t]
    }
}

fn envelope_row(r: &TurnEnvelopeRow, units: Units) -> Vec<String> {
    let values = [
        Some(r.airspeed_m_s),
        r.sustained_load_factor,
        r.sustained_turn_rate_deg_s,
        r.sustained_radius_m,
        r.instantaneous_load_factor,
        r.instantaneous_turn_rate_deg_s,
        r.instantaneous_radius_m,
    ];
    let mut cells = sweep_row(&ENVELOPE, &values, units);
    cells.push(r.instantaneous_limit.clone().unwrap_or_else(|| "—".into()));
    cells
}
