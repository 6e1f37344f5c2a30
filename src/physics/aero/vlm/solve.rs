//! The lattice's linear system and its unit solutions.
//!
//! Flow tangency at every control point i: (U(cᵢ) + Σⱼ vⱼ(cᵢ) Γⱼ)·n̂ᵢ(δ) = 0, i.e.
//! A Γ = −U(cᵢ)·n̂ᵢ − Σ_c δ_c U(cᵢ)·∂n̂ᵢ/∂δ_c, with Aᵢⱼ = vⱼ(cᵢ)·n̂ᵢ the normalwash of
//! horseshoe j (unit Γ) at control point i (Katz & Plotkin §12.3; the control term
//! linearised in δ as in AVL). The onset flow is linear in six coefficients — the
//! translation T and the rotation Ω of the air relative to the airframe, geometry frame —
//! U(p) = T − Ω × p = Σₖ xₖ eₖ(p), so the right-hand side is linear in xₖ and in δ_c·xₖ.
//! A is factorised once (faer, LU with partial pivoting) and solved for the unit right-hand
//! side of every coefficient: Γ = Σ_a G_a c_a at run time, no solve.
//!
//! α̇ from the wake lag: the normalwash a panel receives from a horseshoe of another surface
//! upstream of it is the one of Δx/V earlier (the convection time of the wake, Δx the x
//! distance from the horseshoe's bound leg to the control point): Γⱼ(t − Δx/V) ≈ Γⱼ −
//! (Δx/V) Γ̇ⱼ with Γ̇ⱼ = (∂Γⱼ/∂w) V α̇, so the extra right-hand side per unit α̇ is
//! Σⱼ Aᵢⱼ Δxᵢⱼ ∂Γⱼ/∂w — the lag-of-downwash argument of Etkin & Reid, *Dynamics of Flight*,
//! 3rd ed., §5.5, applied panel by panel.

use super::influence::horseshoe;
use super::mesh::Mesh;
use faer::linalg::solvers::Solve;
use faer::Mat;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Onset basis vector k (0..6) at point p: translations x̂, ŷ, ẑ, then −ê × p.
#[inline]
pub fn basis(k: usize, p: &Vector3<f64>) -> Vector3<f64> {
    match k {
        0 => Vector3::x(),
        1 => Vector3::y(),
        2 => Vector3::z(),
        3 => -Vector3::x().cross(p),
        4 => -Vector3::y().cross(p),
        _ => -Vector3::z().cross(p),
    }
}

/// Unit solutions: G is N × K (row-major: `g[i*k + a]`), K = 6 + 6·(controls) + 1.
pub struct Solution {
    pub g: Vec<f64>,
    pub k: usize,
}

/// Assemble A, factorise it once and solve every unit right-hand side. `slots` are the
/// control slots present (in the coefficient order); `surface_of` maps a panel to its
/// surface (for the α̇ lag, which acts between surfaces only).
pub fn solve(
    mesh: &Mesh,
    slots: &[usize],
    surface_of: &[usize],
    core2: f64,
) -> Result<Solution, String> {
    let n = mesh.panels.len();
    let k = 6 + 6 * slots.len() + 1;
    let p = &mesh.panels;
    // Column j is horseshoe j's normalwash at every control point (column-major storage,
    // filled in parallel: the N² Biot–Savart evaluations are most of the set-up).
    let mut data = vec![0.0; n * n];
    data.par_chunks_mut(n.max(1))
        .enumerate()
        .for_each(|(j, col)| {
            for (i, x) in col.iter_mut().enumerate() {
                *x = horseshoe(&p[i].cp, &p[j].a, &p[j].b, core2).dot(&p[i].normal);
            }
        });
    let a = Mat::<f64>::from_fn(n, n, |i, j| data[j * n + i]);
    drop(data);
    let mut rhs = Mat::<f64>::zeros(n, k);
    for i in 0..n {
        for kk in 0..6 {
            let e = basis(kk, &p[i].cp);
            rhs[(i, kk)] = -e.dot(&p[i].normal);
            for (m, &slot) in slots.iter().enumerate() {
                rhs[(i, 6 + 6 * m + kk)] = -e.dot(&p[i].dnormal[slot]);
            }
        }
    }
    let lu = a.partial_piv_lu();
    let mut sol = rhs.clone();
    lu.solve_in_place(sol.as_mut());
    // α̇: Σⱼ Aᵢⱼ Δxᵢⱼ ∂Γⱼ/∂w over horseshoes of other surfaces upstream.
    let mut ad = Mat::<f64>::zeros(n, 1);
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..n {
            let dx = p[i].cp.x - p[j].mid().x;
            if surface_of[i] != surface_of[j] && dx > 0.0 {
                s += a[(i, j)] * dx * sol[(j, 2)];
            }
        }
        ad[(i, 0)] = s;
    }
    lu.solve_in_place(ad.as_mut());
    let mut g = vec![0.0; n * k];
    for i in 0..n {
        for c in 0..k - 1 {
            g[i * k + c] = sol[(i, c)];
        }
        g[i * k + k - 1] = ad[(i, 0)];
    }
    if g.iter().any(|x| !x.is_finite()) {
        return Err(
            "the lattice's influence matrix is singular (two surfaces coincide, or a panel has no area)"
                .into(),
        );
    }
    // Residual check of the base solutions: ‖AΓ − R‖ small against ‖R‖.
    let mut worst: f64 = 0.0;
    for c in 0..6 {
        let (mut r2, mut b2) = (0.0, 0.0);
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += a[(i, j)] * sol[(j, c)];
            }
            r2 += (s - rhs[(i, c)]).powi(2);
            b2 += rhs[(i, c)].powi(2);
        }
        if b2 > 0.0 {
            worst = worst.max((r2 / b2).sqrt());
        }
    }
    if !(worst < 1e-6) {
        return Err(format!(
            "the lattice's influence matrix is ill-conditioned (relative residual {worst:.1e}): two surfaces nearly coincide"
        ));
    }
    Ok(Solution { g, k })
}
