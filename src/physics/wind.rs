//! Steady wind: a profile of speed and direction against altitude.
//!
//! A [`WindProfile`] is a table of rows (altitude, speed, direction the wind blows
//! **from**, clockwise from north — as meteorologists and soundings write it), with the
//! altitudes strictly increasing. Between two rows the speed and the direction are each
//! linear in altitude, the direction turning the shorter way round (350° → 10° passes
//! through north; exactly opposite directions turn clockwise; a calm row — speed 0 — takes
//! the direction of the other end of each of its segments, so that a shear through calm is
//! linear in each component). Below the first row and above
//! the last the wind is held at that row's value ([`WindProfile::covers`] tells a caller
//! when it is outside, so that it can say so). The constant wind is the one-row profile.
//!
//! The altitude reference is part of the profile ([`AltitudeReference`]): above the launch
//! site (rocket files' default) or above sea level. A caller converts its own altitude with
//! [`WindProfile::reference`] and asks for the air's velocity — the direction it blows *to*
//! — in east-north-up ([`WindProfile::wind_enu_m_s`]) or north-east-down
//! ([`WindProfile::wind_ned_m_s`]) axes, in m/s. The evaluation allocates nothing.
//!
//! For dispersions, [`WindProfile::scaled`] multiplies every speed and turns every
//! direction by an offset.

use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// What the altitudes of a profile are measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AltitudeReference {
    /// Above the launch site (the ground at the foot of the rail).
    #[default]
    Site,
    /// Above mean sea level.
    SeaLevel,
}

/// One row of a profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindRow {
    pub altitude_m: f64,
    /// Horizontal speed, m/s (≥ 0).
    pub speed_m_s: f64,
    /// Direction the wind blows from, clockwise from north, rad.
    pub from_rad: f64,
}

/// Why rows cannot make a profile.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WindError {
    #[error("a wind profile needs at least one row")]
    Empty,
    #[error("wind row {row}: a non-finite value (altitude {altitude_m} m, speed {speed_m_s} m/s, direction {from_deg} deg)")]
    NotFinite {
        row: usize,
        altitude_m: f64,
        speed_m_s: f64,
        from_deg: f64,
    },
    #[error("wind row {row}: a negative speed {speed_m_s} m/s (the direction carries the sign: give the direction it blows from)")]
    NegativeSpeed { row: usize, speed_m_s: f64 },
    #[error("wind row {row}: altitude {altitude_m} m is not above the previous row's {previous_m} m (list the rows by increasing altitude, without repeats)")]
    NotIncreasing {
        row: usize,
        altitude_m: f64,
        previous_m: f64,
    },
}

/// A steady wind profile (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct WindProfile {
    rows: Vec<WindRow>,
    reference: AltitudeReference,
}

impl Default for WindProfile {
    fn default() -> Self {
        WindProfile::calm()
    }
}

/// `a` reduced to [0, 2π).
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w >= TAU {
        0.0
    } else {
        w
    }
}

impl WindProfile {
    /// No wind anywhere.
    pub fn calm() -> WindProfile {
        WindProfile::constant(0.0, 0.0)
    }

    /// The same wind at every altitude: `speed_m_s` from the azimuth `from_rad`.
    pub fn constant(speed_m_s: f64, from_rad: f64) -> WindProfile {
        WindProfile {
            rows: vec![WindRow {
                altitude_m: 0.0,
                speed_m_s,
                from_rad,
            }],
            reference: AltitudeReference::Site,
        }
    }

    /// A profile from rows (altitudes strictly increasing, speeds ≥ 0, all finite).
    pub fn new(rows: Vec<WindRow>, reference: AltitudeReference) -> Result<WindProfile, WindError> {
        if rows.is_empty() {
            return Err(WindError::Empty);
        }
        for (i, r) in rows.iter().enumerate() {
            let row = i + 1;
            if !(r.altitude_m.is_finite() && r.speed_m_s.is_finite() && r.from_rad.is_finite()) {
                return Err(WindError::NotFinite {
                    row,
                    altitude_m: r.altitude_m,
                    speed_m_s: r.speed_m_s,
                    from_deg: r.from_rad.to_degrees(),
                });
            }
            if r.speed_m_s < 0.0 {
                return Err(WindError::NegativeSpeed {
                    row,
                    speed_m_s: r.speed_m_s,
                });
            }
            if i > 0 && r.altitude_m <= rows[i - 1].altitude_m {
                return Err(WindError::NotIncreasing {
                    row,
                    altitude_m: r.altitude_m,
                    previous_m: rows[i - 1].altitude_m,
                });
            }
        }
        Ok(WindProfile { rows, reference })
    }

    pub fn rows(&self) -> &[WindRow] {
        &self.rows
    }

    pub fn reference(&self) -> AltitudeReference {
        self.reference
    }

    /// One row: the same wind everywhere.
    pub fn is_constant(&self) -> bool {
        self.rows.len() == 1
    }

    /// No wind at any altitude.
    pub fn is_calm(&self) -> bool {
        self.rows.iter().all(|r| r.speed_m_s == 0.0)
    }

    /// Whether `altitude_m` (in the profile's reference) lies within the table's rows.
    /// A one-row profile covers every altitude.
    pub fn covers(&self, altitude_m: f64) -> bool {
        self.rows.len() == 1
            || (self.rows[0].altitude_m..=self.rows[self.rows.len() - 1].altitude_m)
                .contains(&altitude_m)
    }

    /// The altitudes of the first and last rows.
    pub fn altitude_range_m(&self) -> (f64, f64) {
        (
            self.rows[0].altitude_m,
            self.rows[self.rows.len() - 1].altitude_m,
        )
    }

    /// Every speed multiplied by `scale` (≥ 0) and every direction turned by `offset_rad`.
    pub fn scaled(&self, scale: f64, offset_rad: f64) -> WindProfile {
        WindProfile {
            rows: self
                .rows
                .iter()
                .map(|r| WindRow {
                    altitude_m: r.altitude_m,
                    speed_m_s: r.speed_m_s * scale,
                    from_rad: r.from_rad + offset_rad,
                })
                .collect(),
            reference: self.reference,
        }
    }

    /// Speed (m/s) and direction it blows from (rad, in [0, 2π)) at `altitude_m`: linear
    /// between rows (the direction along the shorter arc), held outside. NaN in, NaN out.
    pub fn at(&self, altitude_m: f64) -> (f64, f64) {
        let rows = &self.rows;
        let n = rows.len();
        if altitude_m.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        if n == 1 || altitude_m <= rows[0].altitude_m {
            return (rows[0].speed_m_s, wrap(rows[0].from_rad));
        }
        if altitude_m >= rows[n - 1].altitude_m {
            return (rows[n - 1].speed_m_s, wrap(rows[n - 1].from_rad));
        }
        // rows[k].altitude ≤ h < rows[k + 1].altitude (n is small: a linear scan is fastest
        // for the few rows of a forecast; a binary search beyond 16 rows).
        let k = if n <= 16 {
            rows.iter()
                .rposition(|r| r.altitude_m <= altitude_m)
                .unwrap_or(0)
        } else {
            rows.partition_point(|r| r.altitude_m <= altitude_m)
                .saturating_sub(1)
        };
        let (a, b) = (&rows[k], &rows[(k + 1).min(n - 1)]);
        let w = (altitude_m - a.altitude_m) / (b.altitude_m - a.altitude_m);
        // A calm row has no direction: the segment keeps its other end's direction, so
        // that a wind through calm (a shear reversing its sign) is linear in each component.
        let (a_from, b_from) = match (a.speed_m_s == 0.0, b.speed_m_s == 0.0) {
            (true, false) => (b.from_rad, b.from_rad),
            (false, true) => (a.from_rad, a.from_rad),
            _ => (a.from_rad, b.from_rad),
        };
        let mut turn = wrap(b_from - a_from);
        if turn > PI {
            turn -= TAU;
        }
        (
            a.speed_m_s + w * (b.speed_m_s - a.speed_m_s),
            wrap(a_from + w * turn),
        )
    }

    /// The air's velocity in east, north, up components, m/s: a wind from azimuth ψ_w moves
    /// the air towards ψ_w + 180°, w = −V (sin ψ_w, cos ψ_w, 0).
    #[inline]
    pub fn wind_enu_m_s(&self, altitude_m: f64) -> Vector3<f64> {
        let (v, from) = self.at(altitude_m);
        let (s, c) = from.sin_cos();
        Vector3::new(-v * s, -v * c, 0.0)
    }

    /// The air's velocity in north, east, down components, m/s: −V (cos ψ_w, sin ψ_w, 0).
    #[inline]
    pub fn wind_ned_m_s(&self, altitude_m: f64) -> Vector3<f64> {
        let w = self.wind_enu_m_s(altitude_m);
        Vector3::new(w.y, w.x, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(d: f64) -> f64 {
        d.to_radians()
    }

    fn profile() -> WindProfile {
        WindProfile::new(
            vec![
                WindRow {
                    altitude_m: 0.0,
                    speed_m_s: 2.0,
                    from_rad: deg(350.0),
                },
                WindRow {
                    altitude_m: 1000.0,
                    speed_m_s: 10.0,
                    from_rad: deg(10.0),
                },
                WindRow {
                    altitude_m: 3000.0,
                    speed_m_s: 20.0,
                    from_rad: deg(90.0),
                },
            ],
            AltitudeReference::Site,
        )
        .unwrap()
    }

    #[test]
    fn constant_wind_from_the_west_blows_east() {
        let w = WindProfile::constant(5.0, deg(270.0));
        let v = w.wind_enu_m_s(1234.0);
        assert!(
            (v.x - 5.0).abs() < 1e-12 && v.y.abs() < 1e-12 && v.z == 0.0,
            "{v}"
        );
        let n = w.wind_ned_m_s(0.0);
        assert!(n.x.abs() < 1e-12 && (n.y - 5.0).abs() < 1e-12);
        assert!(w.covers(1e6) && w.is_constant() && !w.is_calm());
    }

    #[test]
    fn linear_between_rows_the_short_way_round() {
        let p = profile();
        // Half way from (2 m/s, 350°) to (10 m/s, 10°): 6 m/s from 0°, blowing south.
        let (v, d) = p.at(500.0);
        assert!((v - 6.0).abs() < 1e-12);
        assert!(
            d.abs() < 1e-12 || (d - TAU).abs() < 1e-12,
            "{}",
            d.to_degrees()
        );
        let w = p.wind_enu_m_s(500.0);
        assert!(w.x.abs() < 1e-12 && (w.y + 6.0).abs() < 1e-12);
        // A quarter of the way from 10° to 90° at 1500 m: 30°, 12.5 m/s.
        let (v, d) = p.at(1500.0);
        assert!((v - 12.5).abs() < 1e-12 && (d - deg(30.0)).abs() < 1e-12);
        // Rows themselves are exact.
        let (v, d) = p.at(1000.0);
        assert!((v - 10.0).abs() < 1e-12 && (d - deg(10.0)).abs() < 1e-12);
    }

    #[test]
    fn held_outside_and_the_caller_can_tell() {
        let p = profile();
        assert_eq!(p.at(-50.0).0, 2.0);
        assert_eq!(p.at(9000.0).0, 20.0);
        assert!(!p.covers(9000.0) && !p.covers(-1.0) && p.covers(2999.0));
        assert_eq!(p.altitude_range_m(), (0.0, 3000.0));
        assert!(p.at(f64::NAN).0.is_nan());
    }

    #[test]
    fn scaled_multiplies_speeds_and_turns_directions() {
        let s = profile().scaled(0.5, deg(90.0));
        let (v, d) = s.at(3000.0);
        assert!((v - 10.0).abs() < 1e-12 && (d - deg(180.0)).abs() < 1e-12);
    }

    #[test]
    fn bad_rows_are_refused() {
        let r = |a: f64, v: f64| WindRow {
            altitude_m: a,
            speed_m_s: v,
            from_rad: 0.0,
        };
        let new = |rows| WindProfile::new(rows, AltitudeReference::SeaLevel);
        assert_eq!(new(vec![]), Err(WindError::Empty));
        assert!(matches!(
            new(vec![r(0.0, 1.0), r(0.0, 2.0)]),
            Err(WindError::NotIncreasing { row: 2, .. })
        ));
        assert!(matches!(
            new(vec![r(0.0, -1.0)]),
            Err(WindError::NegativeSpeed { row: 1, .. })
        ));
        assert!(matches!(
            new(vec![r(f64::NAN, 1.0)]),
            Err(WindError::NotFinite { .. })
        ));
    }

    #[test]
    fn many_rows_use_the_binary_search() {
        let rows: Vec<WindRow> = (0..100)
            .map(|i| WindRow {
                altitude_m: i as f64 * 100.0,
                speed_m_s: i as f64,
                from_rad: 0.0,
            })
            .collect();
        let p = WindProfile::new(rows, AltitudeReference::Site).unwrap();
        assert!((p.at(4250.0).0 - 42.5).abs() < 1e-12);
        assert_eq!(p.at(0.0).0, 0.0);
        assert_eq!(p.at(9900.0).0, 99.0);
    }

    /// A linear shear through calm — NESC check-case 8's east wind, −20 ft/s at 0 ft to
    /// +70 ft/s at 30,000 ft — is the three rows (0, 20 from the east), (h₀, calm),
    /// (30,000 ft, 70 from the west), and is linear in its east component everywhere.
    #[test]
    fn shear_through_calm_is_linear_per_component() {
        let ft = crate::units::FT_M;
        let h0 = 20.0 / 90.0 * 30_000.0 * ft;
        let p = WindProfile::new(
            vec![
                WindRow {
                    altitude_m: 0.0,
                    speed_m_s: 20.0 * ft,
                    from_rad: deg(90.0),
                },
                WindRow {
                    altitude_m: h0,
                    speed_m_s: 0.0,
                    from_rad: 0.0,
                },
                WindRow {
                    altitude_m: 30_000.0 * ft,
                    speed_m_s: 70.0 * ft,
                    from_rad: deg(270.0),
                },
            ],
            AltitudeReference::SeaLevel,
        )
        .unwrap();
        for k in 0..=30 {
            let h_ft = 1000.0 * k as f64;
            let e = p.wind_ned_m_s(h_ft * ft);
            let want = (-20.0 + 90.0 * h_ft / 30_000.0) * ft;
            assert!(
                (e.y - want).abs() < 1e-12 && e.x.abs() < 1e-12,
                "{h_ft} ft: {e}"
            );
        }
    }
}
