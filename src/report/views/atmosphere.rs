//! `flightmech atmosphere`: the US1976 table for people, and its CSV rows.

use crate::analysis::atmosphere::{AtmosphereRow, AtmosphereTable};
use crate::physics::atmosphere::RHO0_KG_M3;
use crate::report::render::{format, number, Field, Kind, Render, Units, View};
use crate::report::table::Table;
use crate::units::KT_M_S;
use serde::Serialize;

/// Inch of mercury (conventional, 0 °C), Pa — NIST SP 811 B.8.
const INHG_PA: f64 = 3386.389;

/// A CSV row (`-o`, `--format csv`): the altitude as given, the other kind, the state.
#[derive(Serialize)]
pub struct CsvRow {
    pub alt_m: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometric_alt_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geopotential_alt_m: Option<f64>,
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kg_m3: f64,
    pub speed_of_sound_m_s: f64,
    pub dynamic_viscosity_pa_s: f64,
    pub kinematic_viscosity_m2_s: f64,
}

/// The CSV rows of a table: SI, full precision.
pub fn csv_rows(t: &AtmosphereTable) -> impl Iterator<Item = CsvRow> + '_ {
    let geometric = t.geometric();
    t.rows.iter().map(move |r| CsvRow {
        alt_m: r.altitude_m,
        geometric_alt_m: (!geometric).then_some(r.geometric_altitude_m),
        geopotential_alt_m: geometric.then_some(r.geopotential_altitude_m),
        temperature_k: r.temperature_k,
        pressure_pa: r.pressure_pa,
        density_kg_m3: r.density_kg_m3,
        speed_of_sound_m_s: r.speed_of_sound_m_s,
        dynamic_viscosity_pa_s: r.dynamic_viscosity_pa_s,
        kinematic_viscosity_m2_s: r.kinematic_viscosity_m2_s,
    })
}

impl Render for AtmosphereTable {
    const COMMAND: &'static str = "atmosphere";

    fn title(&self) -> String {
        format!(
            "US Standard Atmosphere 1976, ISA{:+} K, σ = ρ/{RHO0_KG_M3} kg/m³; altitudes {}",
            self.temperature_offset_k,
            if self.geometric() {
                "geometric (given) and geopotential"
            } else {
                "geopotential (given) and geometric"
            }
        )
    }

    fn fields(&self) -> &'static [Field] {
        &[]
    }

    /// One table, a row per altitude: SI, or imperial (pilot units are the imperial table:
    /// the speed of sound is in kt there too).
    fn tables(&self, view: View) -> Vec<Table> {
        let units = view.units;
        let imperial = units != Units::Si;
        let u = |k: Kind| k.unit(units).label;
        let mut headers = vec![
            format!("H geopotential ({})", u(Kind::Length)),
            format!("Z geometric ({})", u(Kind::Length)),
            format!("T ({})", u(Kind::Temperature)),
            if imperial { "T (°F)" } else { "T (°C)" }.to_string(),
            format!("p ({})", u(Kind::Pressure)),
        ];
        if imperial {
            headers.push("p (inHg)".into());
        }
        headers.push(format!("ρ ({})", u(Kind::Density)));
        headers.push("σ = ρ/ρ0 (-)".into());
        headers.push(format!("a ({})", if imperial { "ft/s" } else { "m/s" }));
        if imperial {
            headers.push("a (kt)".into());
        }
        headers.push(format!("μ ({})", u(Kind::DynamicViscosity)));
        headers.push(format!("ν ({})", u(Kind::KinematicViscosity)));
        let mut t = Table::new(headers).with_title(self.title());
        for r in &self.rows {
            t.push(row(r, units));
        }
        vec![t]
    }
}

fn row(r: &AtmosphereRow, units: Units) -> Vec<String> {
    let imperial = units != Units::Si;
    let f = |v: f64, k: Kind| format(v, k, units);
    let (t_abs, t_rel) = if imperial {
        (r.temperature_k * 1.8, r.temperature_k * 1.8 - 459.67)
    } else {
        (r.temperature_k, r.temperature_k - 273.15)
    };
    let mut c = vec![
        f(r.geopotential_altitude_m, Kind::Length),
        f(r.geometric_altitude_m, Kind::Length),
        number(t_abs, 6),
        number(t_rel, 6),
        f(r.pressure_pa, Kind::Pressure),
    ];
    if imperial {
        c.push(number(r.pressure_pa / INHG_PA, 6));
    }
    c.push(f(r.density_kg_m3, Kind::Density));
    c.push(number(r.density_kg_m3 / RHO0_KG_M3, 6));
    c.push(f(r.speed_of_sound_m_s, Kind::Length));
    if imperial {
        c.push(number(r.speed_of_sound_m_s / KT_M_S, 6));
    }
    c.push(f(r.dynamic_viscosity_pa_s, Kind::DynamicViscosity));
    c.push(f(r.kinematic_viscosity_m2_s, Kind::KinematicViscosity));
    c
}
