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

fn trim(x: f64) -> String {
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
    let (lo, hi) = b.err;
    let bad = if b.inclusive {
        x < lo || x > hi
    } else {
        x <= lo || x >= hi
    };
    if bad {
        let range = interval(b.err, b.inclusive, b.show);
        return Err(v
            .error(
                ErrorKind::Implausible,
                format!(
                    "{what} of {} is not physically possible: it must be {range}",
                    b.show.fmt(x)
                ),
            )
            .with_help(format!("give {what} {range}")));
    }
    if x < b.warn.0 || x > b.warn.1 {
        v.warn(format!(
            "{what} of {} is unusual (usually {} … {}); check it",
            b.show.fmt(x),
            b.show.fmt(b.warn.0),
            b.show.fmt(b.warn.1)
        ));
    }
    Ok(x)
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
    }
}
