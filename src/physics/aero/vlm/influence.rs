//! Biot–Savart law for a horseshoe vortex of unit circulation: bound leg A → B and two
//! trailing legs parallel to +x (the body-fixed wake of AVL), from +∞ to A and from B to +∞.
//!
//! With a = P − A, b = P − B (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., §10.4.5 and
//! §12.3; Drela, AVL `VORVELC`):
//!
//!   v = (1/4π) [ (a × b)(|a| + |b|) / (|a||b|(|a||b| + a·b))
//!              + (a × x̂)/(|a|(|a| − a·x̂)) − (b × x̂)/(|b|(|b| − b·x̂)) ]
//!
//! The singular factors are written in their regularised forms: the bound leg as
//! (a × b)·r₀·(â − b̂)/(|a × b|² + ε²|r₀|²) and a trailing leg as (x̂ × b)(1 + b̂·x̂)/(h² + ε²)
//! (h the distance from the leg's line), with a core ε far below any panel size, so that a
//! point on a leg's line (a panel's own bound leg at its midpoint, a neighbour's collinear
//! leg) gets the exact limit 0 instead of 0/0.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// Velocity induced at `p` by a unit-circulation horseshoe with bound leg `a_pt` → `b_pt`
/// and trailing legs to +x infinity. `core2` is ε² (m²).
#[inline]
pub fn horseshoe(
    p: &Vector3<f64>,
    a_pt: &Vector3<f64>,
    b_pt: &Vector3<f64>,
    core2: f64,
) -> Vector3<f64> {
    let a = p - a_pt;
    let b = p - b_pt;
    let (la, lb) = (a.norm(), b.norm());
    let mut v = Vector3::zeros();
    // Bound leg.
    let r0 = b_pt - a_pt;
    let axb = a.cross(&b);
    let den = axb.norm_squared() + core2 * r0.norm_squared();
    if den > 0.0 && la > 0.0 && lb > 0.0 {
        v += axb * (r0.dot(&(a / la - b / lb)) / den);
    }
    // Trailing legs: from +∞ to A (minus the A → ∞ leg), and from B to +∞.
    v -= semi_infinite(&a, la, core2);
    v += semi_infinite(&b, lb, core2);
    v / (4.0 * PI)
}

/// (x̂ × r)(1 + r_x/|r|)/(h² + ε²): the leg from the point r is measured from to +x ∞.
#[inline]
fn semi_infinite(r: &Vector3<f64>, lr: f64, core2: f64) -> Vector3<f64> {
    if lr == 0.0 {
        return Vector3::zeros();
    }
    let h2 = r.y * r.y + r.z * r.z;
    // x̂ × r = (0, −r_z, r_y)
    Vector3::new(0.0, -r.z, r.y) * ((1.0 + r.x / lr) / (h2 + core2))
}

/// Velocity at `p` (in the y–z plane) induced by the far wake of a horseshoe in the Trefftz
/// plane: two infinite line vortices along x through the bound-leg ends, +1 at B and −1 at
/// A: v = Σ κ (x̂ × d)/(2π|d|²), d the y–z offset from the line.
#[inline]
pub fn trefftz(
    p: &Vector3<f64>,
    a_pt: &Vector3<f64>,
    b_pt: &Vector3<f64>,
    core2: f64,
) -> Vector3<f64> {
    let line = |q: &Vector3<f64>| {
        let (dy, dz) = (p.y - q.y, p.z - q.z);
        let d2 = dy * dy + dz * dz + core2;
        Vector3::new(0.0, -dz, dy) / (2.0 * PI * d2)
    };
    line(b_pt) - line(a_pt)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Straight finite segment A → B, Katz & Plotkin eq. (10.115), written independently.
    fn segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
        let (r1, r2) = (p - a, p - b);
        let r0 = b - a;
        let c = r1.cross(&r2);
        c / (4.0 * PI * c.norm_squared()) * r0.dot(&(r1 / r1.norm() - r2 / r2.norm()))
    }

    /// dv = dl × r/(4π|r|³) by the midpoint rule.
    fn quad(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
        let n = 200_000;
        let mut v = Vector3::zeros();
        let dl = (b - a) / n as f64;
        for k in 0..n {
            let x = a + dl * (k as f64 + 0.5);
            let r = p - x;
            v += dl.cross(&r) / (4.0 * PI * r.norm().powi(3));
        }
        v
    }

    #[test]
    fn horseshoe_matches_segments_and_quadrature() {
        let (a, b) = (Vector3::new(0.1, -0.5, 0.0), Vector3::new(0.0, 0.7, 0.1));
        // Legs to x = 1e7 m as finite segments stand for the semi-infinite ones (1e-7).
        let far = 1e7;
        let (fa, fb) = (Vector3::new(far, a.y, a.z), Vector3::new(far, b.y, b.z));
        for p in [
            Vector3::new(0.4, 0.05, 0.02),
            Vector3::new(-1.0, 2.0, 0.5),
            Vector3::new(3.0, -0.2, -0.3),
        ] {
            let exact = horseshoe(&p, &a, &b, 0.0);
            let segs = segment(&p, &fa, &a) + segment(&p, &a, &b) + segment(&p, &b, &fb);
            assert!(
                (exact - segs).norm() < 1e-6 * segs.norm(),
                "{exact} vs {segs}"
            );
            // The bound leg alone by quadrature.
            let q = quad(&p, &a, &b);
            assert!((segment(&p, &a, &b) - q).norm() < 1e-6 * q.norm());
        }
    }

    #[test]
    fn on_its_own_bound_leg_no_nan() {
        let (a, b) = (Vector3::new(0.0, -1.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
        let v = horseshoe(&Vector3::zeros(), &a, &b, 1e-16);
        // Only the trailing legs act: 2 × 1/(4π·1) downward (−z) at the middle.
        assert!(v.iter().all(|x| x.is_finite()));
        assert!((v.z + 2.0 / (4.0 * PI)).abs() < 1e-12, "{v}");
    }

    #[test]
    fn trefftz_is_twice_the_near_trailing_legs() {
        // Far downstream, the trailing legs look doubly infinite: twice their value at x = A's.
        let (a, b) = (Vector3::new(0.0, -1.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
        let p = Vector3::new(0.0, 0.3, 0.2);
        let far_p = Vector3::new(1e7, 0.3, 0.2);
        let v_far = horseshoe(&far_p, &a, &b, 0.0);
        let t = trefftz(&p, &a, &b, 0.0);
        assert!((v_far - t).norm() < 1e-6 * t.norm(), "{v_far} vs {t}");
    }
}
