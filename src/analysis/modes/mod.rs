//! Linearised dynamics and named modes (docs/modes.md).
//!
//! The pipeline: a nonlinear right-hand side ẋ = f(x, u) at a trim point →
//! [`linearise`] (central differences, 12 Euler-angle states) → decoupled longitudinal and
//! lateral subsystems → [`eigen`] (faer) → [`naming`] from eigenvector composition →
//! [`flying_qualities`] (MIL-F-8785C) and [`approximations`] (textbook formulas beside the
//! exact roots). [`export`] writes A and B for other tools; [`response`] integrates the
//! linear model; [`sweep`] tracks the modes across a CG sweep.

pub mod approximations;
pub mod eigen;
pub mod export;
pub mod flying_qualities;
pub mod linearise;
pub mod naming;
pub mod plant;
pub mod report;
pub mod response;
pub mod sweep;

use linearise::{Axes, LinearModel};
use naming::Mode;

/// Why a modal analysis failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ModesError {
    /// A numerical failure (non-finite derivative, QR not converging, singular E).
    #[error("{0}")]
    Numerical(String),
    /// The model could not be evaluated at the trim point or the input is unusable.
    #[error("{0}")]
    Input(String),
}

/// Options of a modal analysis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AnalysisOptions {
    pub axes: Axes,
    /// Use [V α q θ] and [β p r φ] rather than [u w q θ] and [v p r φ].
    pub angle_form: bool,
    /// Also analyse the full 12-state model.
    pub full: bool,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            axes: Axes::Body,
            angle_form: false,
            full: false,
        }
    }
}

/// The result: the models and their named modes.
#[derive(Clone, Debug)]
pub struct ModalAnalysis {
    /// Full 12-state model in the requested axes and form.
    pub full: LinearModel,
    pub longitudinal: LinearModel,
    pub lateral: LinearModel,
    pub longitudinal_modes: Vec<Mode>,
    pub lateral_modes: Vec<Mode>,
    /// Roots of the full model (with `--full`).
    pub full_modes: Option<Vec<Mode>>,
}

impl ModalAnalysis {
    /// The headline modes (decoupled subsystems): longitudinal then lateral.
    pub fn modes(&self) -> impl Iterator<Item = &Mode> {
        self.longitudinal_modes.iter().chain(&self.lateral_modes)
    }
    /// The first mode of this kind among the headline modes.
    pub fn find(&self, kind: naming::ModeKind) -> Option<&Mode> {
        self.modes().find(|m| m.kind == kind)
    }
}

/// Analyse a full 12-state body-axis linear model: transform as asked, decouple, solve,
/// name.
pub fn analyse(body: &LinearModel, opts: &AnalysisOptions) -> Result<ModalAnalysis, ModesError> {
    let mut full = match opts.axes {
        Axes::Body => body.clone(),
        Axes::Stability => body.to_stability_axes()?,
    };
    if opts.angle_form {
        full = full.to_angle_form()?;
    }
    let longitudinal = full.longitudinal()?;
    let lateral = full.lateral()?;
    let longitudinal_modes =
        naming::name_longitudinal(&longitudinal, &eigen::eigen(&longitudinal.a)?);
    let lateral_modes = naming::name_lateral(&lateral, &eigen::eigen(&lateral.a)?);
    let full_modes = if opts.full {
        let dec: Vec<Mode> = longitudinal_modes
            .iter()
            .chain(&lateral_modes)
            .cloned()
            .collect();
        Some(naming::name_full(&full, &eigen::eigen(&full.a)?, &dec))
    } else {
        None
    };
    Ok(ModalAnalysis {
        full,
        longitudinal,
        lateral,
        longitudinal_modes,
        lateral_modes,
        full_modes,
    })
}

#[cfg(test)]
mod tests {
    use super::eigen::Cplx;
    use super::linearise::*;
    use super::naming::*;
    use super::*;

    /// Boeing 747-100 at 40,000 ft, Etkin & Reid (1996) example data, as given in
    /// Etkin & Reid, *Dynamics of Flight*, 3rd ed., Table 6.6 (copied here): stability axes,
    /// θ0 = 0, g = 9.81 m/s².
    pub(crate) fn b747_etkin() -> LongitudinalDerivatives {
        let (w, s, c, iy, rho, u0, g) = (2.83176e6, 511.0, 8.324, 0.449e8, 0.3045, 235.9, 9.81);
        let cw0 = w / (0.5 * rho * u0 * u0 * s);
        let (cxu, cxa, czu, cza, czad, czq) = (-0.1080, 0.2193, -0.106, -4.92, 5.9, -5.92);
        let (cmu, cma, cmad, cmq) = (0.1043, -1.023, -6.314, -23.92);
        let h = 0.5 * rho * u0 * s;
        LongitudinalDerivatives {
            mass_kg: w / g,
            iy_kg_m2: iy,
            u0_m_s: u0,
            theta0_rad: 0.0,
            g_m_s2: g,
            xu: h * cxu,
            xw: h * cxa,
            xq: 0.0,
            zu: -rho * u0 * s * cw0 + h * czu,
            zw: h * cza,
            zq: 0.25 * rho * u0 * c * s * czq,
            zwdot: 0.25 * rho * c * s * czad,
            mu: h * c * cmu,
            mw: h * c * cma,
            mq: 0.25 * rho * u0 * c * c * s * cmq,
            mwdot: 0.25 * rho * c * c * s * cmad,
            ..Default::default()
        }
    }

    pub(crate) fn longitudinal_model(d: &LongitudinalDerivatives, c: f64, b: f64) -> LinearModel {
        let (a, bm) = d.descriptor().reduce().unwrap();
        let all = body_states();
        LinearModel {
            states: vec![
                all[0].clone(),
                all[2].clone(),
                all[4].clone(),
                all[7].clone(),
            ],
            inputs: vec![inputs()[0].clone()],
            a,
            b: bm,
            axes: Axes::Stability,
            trim: TrimPoint {
                u_m_s: d.u0_m_s,
                v_m_s: 0.0,
                w_m_s: 0.0,
                phi_rad: 0.0,
                theta_rad: d.theta0_rad,
                psi_rad: 0.0,
                chord_m: c,
                span_m: b,
                g_m_s2: d.g_m_s2,
            },
        }
    }

    fn rel(a: Cplx, re: f64, im: f64) -> f64 {
        ((a.re - re).powi(2) + (a.im - im).powi(2)).sqrt() / re.hypot(im)
    }

    /// Validation (issue 5): the eigen pipeline on Etkin's classical 4-state matrix of the
    /// 747 gives short period −0.3717 ± 0.8869i and phugoid −0.00329 ± 0.06721i
    /// (refdata table, 4 significant figures) within 0.5 %, named right.
    #[test]
    fn b747_etkin_longitudinal_roots_and_names() {
        let m = longitudinal_model(&b747_etkin(), 8.324, 59.64);
        let modes = name_longitudinal(&m, &eigen::eigen(&m.a).unwrap());
        assert_eq!(modes.len(), 2);
        let sp = modes
            .iter()
            .find(|m| m.kind == ModeKind::ShortPeriod)
            .unwrap();
        let ph = modes.iter().find(|m| m.kind == ModeKind::Phugoid).unwrap();
        let e_sp = rel(sp.eigenvalue, -0.3717, 0.8869);
        let e_ph = rel(ph.eigenvalue, -0.00329, 0.06721);
        assert!(
            e_sp < 0.005,
            "short period {:?} off by {e_sp}",
            sp.eigenvalue
        );
        assert!(e_ph < 0.005, "phugoid {:?} off by {e_ph}", ph.eigenvalue);
        // each part separately, too: the phugoid damping is the delicate one
        assert!((ph.eigenvalue.re / -0.00329 - 1.0).abs() < 0.01);
        assert!((sp.characteristics.zeta.unwrap() - 0.3865).abs() < 0.002);
        assert!((ph.characteristics.period_s.unwrap() - 93.49).abs() / 93.49 < 0.005);
    }

    /// Permuting the states leaves the eigenvalues and names unchanged.
    #[test]
    fn permutation_invariance_747() {
        let m = longitudinal_model(&b747_etkin(), 8.324, 59.64);
        let p = m.permuted(&[3, 1, 0, 2]);
        let n1 = name_longitudinal(&m, &eigen::eigen(&m.a).unwrap());
        let n2 = name_longitudinal(&p, &eigen::eigen(&p.a).unwrap());
        for k in [ModeKind::ShortPeriod, ModeKind::Phugoid] {
            let a = n1.iter().find(|m| m.kind == k).unwrap().eigenvalue;
            let b = n2.iter().find(|m| m.kind == k).unwrap().eigenvalue;
            assert!(rel(a, b.re, b.im) < 1e-10);
        }
    }

    /// Short period pushed to two real roots (strong pitch damping, weak stiffness): both
    /// real roots are named short period with a note; the phugoid stays.
    #[test]
    fn split_short_period_is_named() {
        let mut d = b747_etkin();
        d.mq *= 6.0;
        d.mw *= 0.05;
        let m = longitudinal_model(&d, 8.324, 59.64);
        let modes = name_longitudinal(&m, &eigen::eigen(&m.a).unwrap());
        let sp: Vec<_> = modes
            .iter()
            .filter(|m| m.kind == ModeKind::ShortPeriod)
            .collect();
        assert_eq!(sp.len(), 2, "{modes:#?}");
        assert!(sp
            .iter()
            .all(|m| m.eigenvalue.im == 0.0 && !m.notes.is_empty()));
        assert!(modes.iter().any(|m| m.kind == ModeKind::Phugoid));
    }

    /// Past the neutral point (Mw > 0) a real root diverges, and it is said.
    #[test]
    fn unstable_static_margin_diverges() {
        let mut d = b747_etkin();
        d.mw = -d.mw;
        let m = longitudinal_model(&d, 8.324, 59.64);
        let modes = name_longitudinal(&m, &eigen::eigen(&m.a).unwrap());
        let div = modes
            .iter()
            .find(|m| m.eigenvalue.im == 0.0 && m.eigenvalue.re > 0.0)
            .expect("a divergent real root");
        assert!(div.notes.iter().any(|n| n.contains("divergent")));
    }
}
