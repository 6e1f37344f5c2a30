//! The atmosphere table: US Standard Atmosphere 1976 states at a list of altitudes
//! (docs/atmosphere.md). The physics is `crate::physics::atmosphere`; this module builds the
//! typed result `flightmech atmosphere` renders.

use crate::physics::atmosphere::{
    geometric_to_geopotential_m, geopotential_to_geometric_m, us1976, AtmosphereError,
};
use schemars::JsonSchema;
use serde::Serialize;

/// One altitude: as given, both altitude kinds, and the state there.
#[derive(Clone, Copy, Debug, Serialize, JsonSchema)]
pub struct AtmosphereRow {
    /// The altitude as given (geopotential, or geometric with `--geometric`), m.
    pub altitude_m: f64,
    pub geopotential_altitude_m: f64,
    pub geometric_altitude_m: f64,
    /// Kinetic temperature including the ISA offset, K.
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kg_m3: f64,
    pub speed_of_sound_m_s: f64,
    pub dynamic_viscosity_pa_s: f64,
    pub kinematic_viscosity_m2_s: f64,
}

/// The result of `flightmech atmosphere`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct AtmosphereTable {
    /// Program version.
    pub version: String,
    /// Always `US1976`.
    pub model: String,
    /// `geopotential` or `geometric`: which kind `altitude_m` is.
    pub altitude_kind: String,
    /// ISA temperature offset dT, K.
    pub temperature_offset_k: f64,
    pub rows: Vec<AtmosphereRow>,
}

impl AtmosphereTable {
    /// The altitudes were given as geometric heights.
    pub fn geometric(&self) -> bool {
        self.altitude_kind == "geometric"
    }
}

/// The US1976 state at each altitude (geometric heights if `geometric`), ISA + `d_t`.
pub fn atmosphere_table(
    altitudes_m: &[f64],
    d_t: f64,
    geometric: bool,
) -> Result<AtmosphereTable, AtmosphereError> {
    let rows = altitudes_m
        .iter()
        .map(|&alt| {
            let (h, z) = if geometric {
                (geometric_to_geopotential_m(alt), alt)
            } else {
                (alt, geopotential_to_geometric_m(alt))
            };
            let s = us1976(h, d_t)?;
            Ok(AtmosphereRow {
                altitude_m: alt,
                geopotential_altitude_m: h,
                geometric_altitude_m: z,
                temperature_k: s.temperature_k,
                pressure_pa: s.pressure_pa,
                density_kg_m3: s.density_kg_m3,
                speed_of_sound_m_s: s.speed_of_sound_m_s,
                dynamic_viscosity_pa_s: s.dynamic_viscosity_pa_s,
                kinematic_viscosity_m2_s: s.kinematic_viscosity_m2_s,
            })
        })
        .collect::<Result<Vec<_>, AtmosphereError>>()?;
    Ok(AtmosphereTable {
        version: env!("CARGO_PKG_VERSION").into(),
        model: "US1976".into(),
        altitude_kind: if geometric {
            "geometric"
        } else {
            "geopotential"
        }
        .into(),
        temperature_offset_k: d_t,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 11 km geopotential: T = 216.65 K, p = 2.2632e4 Pa (US1976, table I; printed to five
    /// digits, hence the 1 Pa tolerance).
    #[test]
    fn tropopause_row() {
        let t = atmosphere_table(&[11_000.0], 0.0, false).unwrap();
        let r = t.rows[0];
        assert!((r.temperature_k - 216.65).abs() < 1e-9);
        assert!((r.pressure_pa - 22_632.0).abs() < 1.0);
        assert!(r.geometric_altitude_m > r.geopotential_altitude_m);
        let g = atmosphere_table(&[11_000.0], 0.0, true).unwrap();
        assert!(g.geometric() && g.rows[0].geopotential_altitude_m < 11_000.0);
        assert!(atmosphere_table(&[1.0e6], 0.0, false).is_err());
    }
}
