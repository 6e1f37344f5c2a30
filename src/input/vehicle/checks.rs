//! Plausibility checks: impossible values are errors, unusual ones warnings.

use super::doc::{Res, Table, Value};
use super::error::ErrorKind;
use crate::model::MassProperties;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// How to show a value in a message.
#[derive(Clone, Copy)]
pub(crate) enum Show {
    /// Radians shown in degrees.
    Deg,
    /// SI shown with this unit suffix.
    Si(&'static str),
}

impl Show {
    pub fn fmt(self, x: f64) -> String {
        match self {
            Show::Deg => format!("{} deg", trim(x.to_degrees())),
            Show::Si("") => trim(x),
            Show::Si(u) => format!("{} {u}", trim(x)),
        }
    }
}

/// `x` to six decimals without trailing zeros; beyond 1e9 or below 1e-4 in magnitude in
/// scientific notation with six significant digits (never the 300 digits of `1e300`).
fn trim(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-4..1e9).contains(&x.abs()) {
        let s = format!("{x:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The allowed and the usual interval of a quantity.
#[derive(Clone, Copy)]
pub(crate) struct Bounds {
    /// Outside: error. `inclusive` says whether the ends themselves are allowed.
    pub err: (f64, f64),
    pub inclusive: bool,
    /// Outside (but inside `err`): warning.
    pub warn: (f64, f64),
    pub show: Show,
}

impl Bounds {
    pub const fn new(err: (f64, f64), warn: (f64, f64), show: Show) -> Bounds {
        Bounds {
            err,
            inclusive: true,
            warn,
            show,
        }
    }
    pub const fn exclusive(err: (f64, f64), warn: (f64, f64), show: Show) -> Bounds {
        Bounds {
            err,
            inclusive: false,
            warn,
            show,
        }
    }
}

/// Check `x` (the parsed value of `v`) against `b`; `what` names the quantity.
/// An optional angle under `key`, checked against `b`; 0 when the key is absent.
pub(crate) fn opt_bounded_angle(t: &Table, key: &str, b: Bounds, what: &str) -> Res<f64> {
    match t.get(key) {
        None => Ok(0.0),
        Some(v) => bounded(&v, v.quantity(crate::units::Dim::ANGLE)?, b, what),
    }
}

pub(crate) fn bounded(v: &Value, x: f64, b: Bounds, what: &str) -> Res<f64> {
    match judge(x, b, what) {
        Err(e) => Err(v.error(ErrorKind::Implausible, e.message).with_help(e.help)),
        Ok(warning) => {
            if let Some(w) = warning {
                v.warn(w);
            }
            Ok(x)
        }
    }
}

/// A value outside the bounds of its quantity: what is wrong and how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct OutOfBounds {
    pub message: String,
    pub help: String,
}

/// `x` against `b`: an error outside `b.err` (NaN included), a warning outside `b.warn`.
/// The one judgement behind the file's checks and the same quantity given as a flag.
pub(crate) fn judge(x: f64, b: Bounds, what: &str) -> Result<Option<String>, OutOfBounds> {
    let (lo, hi) = b.err;
    let inside = if b.inclusive {
        x >= lo && x <= hi
    } else {
        x > lo && x < hi
    };
    if !inside {
        let range = interval(b.err, b.inclusive, b.show);
        return Err(OutOfBounds {
            message: format!(
                "{what} of {} is not physically possible: it must be {range}",
                b.show.fmt(x)
            ),
            help: format!("give {what} {range}"),
        });
    }
    if x < b.warn.0 || x > b.warn.1 {
        return Ok(Some(format!(
            "{what} of {} is unusual (usually {} … {}); check it",
            b.show.fmt(x),
            b.show.fmt(b.warn.0),
            b.show.fmt(b.warn.1)
        )));
    }
    Ok(None)
}

/// A quantity that both the vehicle file (`[condition]`, `[mass]`) and a command-line flag
/// can give: the same bounds and units apply to both (issue 17 item 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Checked {
    /// ISA geopotential altitude: the range of the US1976 model.
    Altitude,
    TrueAirspeed,
    EquivalentAirspeed,
    Mach,
    /// Flight-path angle: the trim's ±81° (γ beyond that is not steady flight here).
    FlightPathAngle,
    /// Bank angle: the trim's ±85°.
    BankAngle,
    /// ISA temperature offset, a difference in kelvin (degC/degF refused: absolute).
    TemperatureOffset,
    Mass,
}

impl Checked {
    /// What the messages call it.
    pub fn what(self) -> &'static str {
        match self {
            Checked::Altitude => "the altitude",
            Checked::TrueAirspeed => "the true airspeed",
            Checked::EquivalentAirspeed => "the equivalent airspeed",
            Checked::Mach => "the Mach number",
            Checked::FlightPathAngle => "the flight-path angle",
            Checked::BankAngle => "the bank angle",
            Checked::TemperatureOffset => "the ISA temperature offset",
            Checked::Mass => "the mass",
        }
    }

    /// The dimension of the quantity.
    pub fn dim(self) -> crate::units::Dim {
        use crate::units::Dim;
        match self {
            Checked::Altitude => Dim::LENGTH,
            Checked::TrueAirspeed | Checked::EquivalentAirspeed => Dim::VELOCITY,
            Checked::Mach => Dim::NONE,
            Checked::FlightPathAngle | Checked::BankAngle => Dim::ANGLE,
            Checked::TemperatureOffset => Dim::TEMPERATURE,
            Checked::Mass => Dim::MASS,
        }
    }

    pub(crate) fn bounds(self) -> Bounds {
        use crate::analysis::trim::{MAX_BANK_RAD, MAX_GAMMA_RAD};
        use crate::physics::atmosphere::{
            max_geopotential_altitude_m, MIN_GEOPOTENTIAL_ALTITUDE_M,
        };
        const DEG: f64 = std::f64::consts::PI / 180.0;
        let speed = Bounds::exclusive((0.0, 3000.0), (5.0, 700.0), Show::Si("m/s"));
        match self {
            Checked::Altitude => Bounds::new(
                (MIN_GEOPOTENTIAL_ALTITUDE_M, max_geopotential_altitude_m()),
                (-500.0, 20_000.0),
                Show::Si("m"),
            ),
            Checked::TrueAirspeed | Checked::EquivalentAirspeed => speed,
            Checked::Mach => Bounds::exclusive((0.0, 10.0), (0.02, 2.5), Show::Si("")),
            Checked::FlightPathAngle => Bounds::exclusive(
                (-MAX_GAMMA_RAD, MAX_GAMMA_RAD),
                (-30.0 * DEG, 30.0 * DEG),
                Show::Deg,
            ),
            Checked::BankAngle => Bounds::exclusive(
                (-MAX_BANK_RAD, MAX_BANK_RAD),
                (-75.0 * DEG, 75.0 * DEG),
                Show::Deg,
            ),
            Checked::TemperatureOffset => Bounds::new((-80.0, 80.0), (-40.0, 40.0), Show::Si("K")),
            Checked::Mass => {
                Bounds::exclusive((0.0, f64::INFINITY), (0.1, 700_000.0), Show::Si("kg"))
            }
        }
    }

    /// Check an SI value: the warning when it is unusual, the error when impossible.
    pub fn check(self, x: f64) -> Result<Option<String>, OutOfBounds> {
        judge(x, self.bounds(), self.what())
    }

    /// Parse the text of a flag (`"10 K"`, `"3000 ft"`) with the file's units and check it:
    /// the SI value and the warning, if unusual.
    pub fn parse(self, text: &str) -> Result<(f64, Option<String>), OutOfBounds> {
        if self == Checked::TemperatureOffset {
            absolute_temperature(text)?;
        }
        let x = crate::units::parse_expect(text, self.dim()).map_err(|e| OutOfBounds {
            message: e.to_string(),
            help: format!("e.g. \"{}\"", self.example()),
        })?;
        Ok((x, self.check(x)?))
    }

    fn example(self) -> &'static str {
        match self {
            Checked::Altitude => "3000 m",
            Checked::TrueAirspeed | Checked::EquivalentAirspeed => "60 m/s",
            Checked::Mach => "0.3",
            Checked::FlightPathAngle => "3 deg",
            Checked::BankAngle => "30 deg",
            Checked::TemperatureOffset => "10 K",
            Checked::Mass => "1100 kg",
        }
    }
}

/// An ISA offset is a difference: `"10 degC"` would read as 283.15 K, so degC and degF
/// are refused (the file's rule, and every flag's).
pub(crate) fn absolute_temperature(text: &str) -> Result<(), OutOfBounds> {
    let s = text.trim();
    if s.ends_with("degC") || s.ends_with("degF") {
        return Err(OutOfBounds {
            message: format!(
                "`{s}` is an absolute temperature, but an offset from ISA is expected"
            ),
            help: "give the offset in kelvin, e.g. \"10 K\" for ISA + 10 K".into(),
        });
    }
    Ok(())
}

fn interval(e: (f64, f64), inclusive: bool, show: Show) -> String {
    let (lo, hi) = e;
    let (l, h) = if inclusive {
        ("≥", "≤")
    } else {
        (">", "<")
    };
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) => format!("{l} {} and {h} {}", show.fmt(lo), show.fmt(hi)),
        (true, false) => format!("{l} {}", show.fmt(lo)),
        (false, true) => format!("{h} {}", show.fmt(hi)),
        (false, false) => "finite".into(),
    }
}

/// A strictly positive quantity (mass, area, length), warning outside `warn`.
pub(crate) fn positive(
    v: &Value,
    x: f64,
    warn: (f64, f64),
    unit: &'static str,
    what: &str,
) -> Res<f64> {
    // A thousand times the largest usual value is no vehicle (a rocket of 1,270 km diameter
    // made its flight so stiff it ran for minutes): refused, not warned about.
    bounded(
        v,
        x,
        Bounds::exclusive((0.0, 1e3 * warn.1), warn, Show::Si(unit)),
        what,
    )
}

/// Inertia tensor checks: positive definite, principal moments obeying the triangle
/// inequality I₁ + I₂ ≥ I₃ (any real mass distribution: I₁ + I₂ − I₃ = 2∫ρ r₃² dV ≥ 0,
/// Goldstein, *Classical Mechanics*, 3rd ed., §5.3). Returns the principal moments.
pub(crate) fn inertia(t: &Table, m: &MassProperties) -> Res<(Vector3<f64>, Matrix3<f64>)> {
    let j = m.inertia_body_kg_m2;
    let eig = SymmetricEigen::new(j);
    let ev = eig.eigenvalues;
    let scale = j.diagonal().abs().max().max(f64::MIN_POSITIVE);
    let fmt = |x: f64| format!("{x:.6}");
    let mut sorted = [ev[0], ev[1], ev[2]];
    sorted.sort_by(f64::total_cmp);
    if sorted[0] <= 1e-12 * scale {
        return Err(t
            .error(
                ErrorKind::Implausible,
                format!(
                    "[mass]: the inertia tensor is not positive definite: principal moments {}, {}, {} kg*m^2",
                    fmt(sorted[0]),
                    fmt(sorted[1]),
                    fmt(sorted[2])
                ),
            )
            .with_help(
                "every principal moment must be > 0: check the signs and size of the products of \
                 inertia Ixz, Ixy, Iyz (they must be small compared with Ixx, Iyy, Izz)",
            ));
    }
    if sorted[0] + sorted[1] < sorted[2] * (1.0 - 1e-9) {
        return Err(t
            .error(
                ErrorKind::Implausible,
                format!(
                    "[mass]: the inertia tensor is not physical: principal moments {} + {} < {} kg*m^2 \
                     break the triangle inequality I1 + I2 >= I3",
                    fmt(sorted[0]),
                    fmt(sorted[1]),
                    fmt(sorted[2])
                ),
            )
            .with_help(
                "no mass distribution has one moment larger than the sum of the other two; for an \
                 aircraft Izz is close to Ixx + Iyy. Check for a typo or mixed units (slug*ft^2 vs kg*m^2)",
            ));
    }
    Ok((eig.eigenvalues, eig.eigenvectors))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shows_values() {
        assert_eq!(Show::Deg.fmt(std::f64::consts::PI), "180 deg");
        assert_eq!(Show::Si("kg").fmt(1100.0), "1100 kg");
        assert_eq!(Show::Si("").fmt(0.25), "0.25");
        // huge and tiny values in a few digits, not hundreds
        assert_eq!(Show::Si("m").fmt(1e300), "1e300 m");
        assert_eq!(Show::Si("K").fmt(-1.234567e12), "-1.23457e12 K");
        assert_eq!(Show::Si("").fmt(2.5e-7), "2.5e-7");
        assert_eq!(Show::Si("kg").fmt(123456.5), "123456.5 kg");
    }
}
