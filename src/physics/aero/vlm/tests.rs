//! Lattice tests: consistency, symmetry, convergence, and the validation cases (elliptic and
//! rectangular wings against their published values).
use super::*;
use crate::model::aircraft::{Control, ControlKind, Section};
use crate::model::polar::{Polar, PolarKind, PolarSet};
use std::f64::consts::PI;

/// A thin-aerofoil section: c_l = 2πα over ±12°, no drag, no moment (so the lattice alone
/// is tested).
pub(crate) fn thin_polar() -> PolarSet {
    let alpha: Vec<f64> = (-12..=12).map(|d| (d as f64).to_radians()).collect();
    let cl: Vec<f64> = alpha.iter().map(|a| 2.0 * PI * a).collect();
    let n = alpha.len();
    PolarSet::new(vec![Polar {
        file: "thin.txt".into(),
        kind: PolarKind::Xfoil,
        name: "thin".into(),
        program: None,
        reynolds: Some(1e6),
        mach: None,
        ncrit: None,
        polar_type: Some(1),
        freestream_m_s: None,
        alpha_rad: alpha,
        cl,
        cd: vec![0.0; n],
        cm: vec![0.0; n],
        cy: None,
        croll: None,
        cn: None,
        warnings: vec![],
    }])
    .unwrap()
}

pub(crate) fn wing(span: f64, root: f64, tip: f64, sweep_deg: f64) -> Surface {
    Surface {
        name: "wing".into(),
        role: SurfaceRole::Wing,
        polar: thin_polar(),
        root_le_geom_m: Vector3::zeros(),
        root_chord_m: root,
        tip_chord_m: tip,
        span_m: span,
        sweep_rad: sweep_deg.to_radians(),
        dihedral_rad: 0.0,
        incidence_rad: 0.0,
        twist_rad: 0.0,
        symmetric: true,
        vertical: false,
        strips: None,
        chordwise: None,
        oswald: None,
        downwash_gradient: None,
        controls: Vec::new(),
        sections: Vec::new(),
    }
}

/// Elliptic planform of span b and aspect ratio A, straight quarter-chord line, sections at
/// the cosine nodes of `n` spanwise panels.
pub(crate) fn elliptic(b: f64, ar: f64, n: usize) -> Surface {
    let c0 = 4.0 * b / (PI * ar);
    let s = 0.5 * b;
    let sections = (0..=n)
        .map(|k| {
            let y = s * 0.5 * (1.0 - (PI * k as f64 / n as f64).cos());
            let c = c0 * (1.0 - (y / s).powi(2)).max(0.0).sqrt();
            Section {
                y_m: y,
                chord_m: c,
                x_le_m: 0.25 * (c0 - c),
                dihedral_rad: 0.0,
                twist_rad: 0.0,
            }
        })
        .collect();
    let mut w = wing(b, c0, 0.0, 0.0);
    w.sections = sections;
    w.strips = Some(n);
    w
}

pub(crate) fn air(alpha_deg: f64, v: f64) -> AirState {
    let a = alpha_deg.to_radians();
    AirState {
        airspeed_m_s: v,
        alpha_rad: a,
        beta_rad: 0.0,
        p_rad_s: 0.0,
        q_rad_s: 0.0,
        r_rad_s: 0.0,
        alpha_dot_rad_s: 0.0,
        density_kg_m3: 1.2,
        // No compressibility in the reference cases.
        speed_of_sound_m_s: 1e12,
        kinematic_viscosity_m2_s: 1.5e-5,
        altitude_m: 0.0,
    }
}

/// Lift and drag of a geometry-frame force (freestream from the body velocity).
fn lift_drag(f: &Vector3<f64>, a: &AirState) -> (f64, f64) {
    let fb = Vector3::new(-f.x, f.y, -f.z);
    let (l, d, _) = super::super::lift_drag_side_n(&fb, a);
    (l, d)
}

fn cl_of(lat: &Lattice, a: &AirState, s: f64) -> f64 {
    let f = lat.inviscid_force_geom_n(a, &Controls::default()).unwrap();
    lift_drag(&f, a).0 / (a.dynamic_pressure_pa() * s)
}

#[test]
fn elliptic_wing_lifting_line_limit() {
    // Elliptic planform, A = 8: Prandtl's lifting-line C_Lα = 2πA/(A + 2) = 5.0265 /rad
    // (Anderson, Fundamentals of Aerodynamics, 6th ed., eq. 5.69) and e = 1. A lifting
    // surface of finite A sits slightly below lifting-line theory; one chordwise panel (the
    // lifting-line limit of the lattice, Weissinger's ¾-chord method) is compared.
    let (b, ar) = (8.0, 8.0);
    let s_ref = b * b / ar;
    let mut w = elliptic(b, ar, 40);
    w.chordwise = Some(1);
    let lat = Lattice::build(&[w], &Vector3::zeros(), b).unwrap();
    let a = air(2.0, 30.0);
    let cla = cl_of(&lat, &a, s_ref) / a.alpha_rad;
    let ll = 2.0 * PI * ar / (ar + 2.0);
    eprintln!("elliptic A=8: C_La {cla:.4} vs lifting line {ll:.4}");
    assert!((cla - ll).abs() / ll < 0.01, "{cla} vs {ll}");
}

#[test]
fn elliptic_wing_span_efficiency_and_trefftz() {
    let (b, ar) = (8.0, 8.0);
    let s_ref = b * b / ar;
    let lat = Lattice::build(&[elliptic(b, ar, 40)], &Vector3::zeros(), b).unwrap();
    let a = air(4.0, 30.0);
    let q = a.dynamic_pressure_pa();
    let c = Controls::default();
    let f = lat.inviscid_force_geom_n(&a, &c).unwrap();
    let (l, d_near) = lift_drag(&f, &a);
    let cl = l / (q * s_ref);
    let cdi_ff = lat.trefftz_drag_n(&a, &c).unwrap() / (q * s_ref);
    let cdi_near = d_near / (q * s_ref);
    let e = cl * cl / (PI * ar * cdi_ff);
    eprintln!("elliptic A=8: CL {cl:.4}, CDi Trefftz {cdi_ff:.6}, near field {cdi_near:.6}, e {e:.4}");
    // Elliptic loading: e = 1 (Anderson §5.3.2); the lattice's discretisation ≥ 0.99.
    assert!(e >= 0.99 && e <= 1.01, "e = {e}");
    // Near field (Kutta–Joukowski on the bound legs) vs far field: within 2 %.
    assert!((cdi_near - cdi_ff).abs() / cdi_ff < 0.02, "{cdi_near} vs {cdi_ff}");
}
