//! Viscous coupling of the lattice with the section polars, strip by strip.
//!
//! For each spanwise strip, from its lattice circulation Γ_s (the sum over its chordwise
//! panels) and the onset velocity normal to its span U_n (simple sweep theory):
//! - lattice section lift c_l = 2Γ_s/(|U_n| c) (Kutta–Joukowski per unit span);
//! - effective angle α_eff = α₀ + c_l/a₀ (the inverse of the polar's linear lift curve) and
//!   Reynolds number Re = |U_n| c/ν; the polar at (α_eff, Re) gives c_d and c_m (quarter
//!   chord), added as a profile drag q_n S_s c_d along Û_n and a section moment
//!   q_n S_s c c_m about the span axis;
//! - the lift is limited by the polar's: c_l,used = min(c_l, L(α_eff)) with L = c_l,max up to
//!   α(c_l,max) and the polar's own (post-stall) c_l beyond it (and the mirror image at
//!   negative lift), the difference applied along Û_n × l̂. This is the first, non-iterative
//!   step of the α-correction methods of nonlinear lifting-line and vortex-lattice codes
//!   (Tseng & Lan, NASA TP-2778, 1988; Mukherjee & Gopalarathnam, *J. Aircraft* 43(5),
//!   2006): the strip's load is capped where its section stalls, but the lost load is not
//!   redistributed to its neighbours (their iteration is not done), so beyond the onset of
//!   stall the result is an estimate.

use crate::model::polar::PolarSet;

/// Polar constants of a surface used by the coupling.
#[derive(Clone, Debug)]
pub struct SectionPolar {
    pub polar: PolarSet,
    pub alpha0_rad: f64,
    pub lift_slope_per_rad: f64,
    pub cl_max: f64,
    pub alpha_cl_max_rad: f64,
    pub cl_min: f64,
    pub alpha_cl_min_rad: f64,
}

impl SectionPolar {
    pub fn new(polar: &PolarSet) -> SectionPolar {
        // Most negative c_l of each polar; the set's is the one closest to zero (the
        // conservative one, as `cl_max` is the smallest c_l,max).
        let (mut cl_min, mut a_min) = (f64::NEG_INFINITY, 0.0);
        for p in &polar.polars {
            let (mut m, mut am) = (f64::INFINITY, 0.0);
            for (a, c) in p.alpha_rad.iter().zip(&p.cl) {
                if *c < m {
                    m = *c;
                    am = *a;
                }
            }
            if m > cl_min {
                cl_min = m;
                a_min = am;
            }
        }
        SectionPolar {
            polar: polar.clone(),
            alpha0_rad: polar.zero_lift_alpha_rad(),
            lift_slope_per_rad: polar.lift_slope_per_rad(),
            cl_max: polar.cl_max(),
            alpha_cl_max_rad: polar.alpha_cl_max_rad(),
            cl_min,
            alpha_cl_min_rad: a_min,
        }
    }

    /// α_eff of a lattice c_l.
    #[inline]
    pub fn alpha_eff(&self, cl: f64) -> f64 {
        self.alpha0_rad + cl / self.lift_slope_per_rad
    }

    /// The lift the strip may carry: `cl` capped by L(α_eff) (see the module doc); `cl_polar`
    /// is the polar's c_l at α_eff.
    #[inline]
    pub fn limited(&self, cl: f64, alpha_eff: f64, cl_polar: f64) -> f64 {
        if cl >= 0.0 {
            let lim = if alpha_eff <= self.alpha_cl_max_rad {
                self.cl_max
            } else {
                self.cl_max.min(cl_polar)
            };
            cl.min(lim)
        } else {
            let lim = if alpha_eff >= self.alpha_cl_min_rad {
                self.cl_min
            } else {
                self.cl_min.max(cl_polar)
            };
            cl.max(lim)
        }
    }
}
