//! Forces on the lattice: Kutta–Joukowski on the bound legs, and the induced drag in the
//! Trefftz plane.
//!
//! Near field (Katz & Plotkin §12.3; AVL): Fᵢ = ρ Γᵢ (U(mᵢ) + wᵢ) × lᵢ on the bound leg lᵢ
//! with midpoint mᵢ, U the onset flow (translation and rotation) and wᵢ the velocity induced
//! there by all horseshoes. With Γ = Σ_a G_a c_a and w = Σ_b W_b c_b (W_b the induced
//! velocity of unit solution b), the total force and moment about the reference point are
//! quadratic forms in the coefficient vector c:
//!
//!   F = ρ Σ_ab c_a c_b Σᵢ G_ia (E_ib + W_ib) × lᵢ,   M = ρ Σ_ab c_a c_b Σᵢ G_ia mᵢ × (…)
//!
//! (E_ib = e_b(mᵢ) the onset basis). The K × K coefficients are summed once at set-up, so an
//! evaluation costs K(K + 1)/2 × 12 multiply-adds, whatever the number of panels. The onset
//! (E) and induced (W) parts are kept apart for the compressibility scaling (Γ and w both
//! scale as 1/β).
//!
//! Trefftz plane (Katz & Plotkin §8.3, Drela *Flight Vehicle Aerodynamics* §5.5): far
//! downstream the trailing legs are infinite line vortices; the induced drag is
//! Dᵢ = ½ ρ Σᵢ Γᵢ (w_T(mᵢ) × lᵢ)·x̂, w_T the velocity of the 2-D wake at the projected bound
//! midpoint (twice the trailing legs' near-field value — hence the ½).

use super::influence::{horseshoe, trefftz};
use super::mesh::Mesh;
use super::solve::basis;
use nalgebra::Vector3;

/// Number of packed (a ≤ b) entries of a K × K symmetric form.
pub fn packed_len(k: usize) -> usize {
    k * (k + 1) / 2
}

/// The induced velocity at every bound midpoint for every unit solution: `w[i*k + b]`.
///
/// The three N × N matrices of the velocity components horseshoe j induces at midpoint i
/// (filled in parallel) times the N × K unit circulations (faer's blocked product).
pub fn induced_at_bound(mesh: &Mesh, g: &[f64], k: usize, core2: f64) -> Vec<Vector3<f64>> {
    use faer::Mat;
    use rayon::prelude::*;
    let n = mesh.panels.len();
    let p = &mesh.panels;
    // Column-major: column j holds horseshoe j's velocity at every midpoint.
    let mut vel = vec![Vector3::zeros(); n * n];
    vel.par_chunks_mut(n.max(1))
        .enumerate()
        .for_each(|(j, col)| {
            for (i, v) in col.iter_mut().enumerate() {
                *v = horseshoe(&p[i].mid(), &p[j].a, &p[j].b, core2);
            }
        });
    let gm = Mat::<f64>::from_fn(n, k, |j, a| g[j * k + a]);
    let comp: Vec<Mat<f64>> = (0..3)
        .into_par_iter()
        .map(|c| {
            let v = Mat::<f64>::from_fn(n, n, |i, j| vel[j * n + i][c]);
            &v * &gm
        })
        .collect();
    let mut w = vec![Vector3::zeros(); n * k];
    for i in 0..n {
        for b in 0..k {
            w[i * k + b] = Vector3::new(comp[0][(i, b)], comp[1][(i, b)], comp[2][(i, b)]);
        }
    }
    w
}

/// Packed quadratic-form coefficients: for each (a ≤ b), 12 numbers — force and moment of
/// the onset part, then force and moment of the induced part (per unit ρ).
pub fn quadratic_form(mesh: &Mesh, g: &[f64], w: &[Vector3<f64>], k: usize) -> Vec<[f64; 12]> {
    let mut q = vec![[0.0; 12]; packed_len(k)];
    for (i, pan) in mesh.panels.iter().enumerate() {
        let l = pan.bound();
        let m = pan.mid();
        let gi = &g[i * k..(i + 1) * k];
        let wi = &w[i * k..(i + 1) * k];
        // Per b: the onset (E) and induced (W) "velocity × l" vectors and their moments.
        let mut eb = [[0.0; 6]; 6];
        let mut wb = vec![[0.0; 6]; k];
        for b in 0..k {
            if b < 6 {
                let f = basis(b, &m).cross(&l);
                let mm = m.cross(&f);
                eb[b] = [f.x, f.y, f.z, mm.x, mm.y, mm.z];
            }
            let f = wi[b].cross(&l);
            let mm = m.cross(&f);
            wb[b] = [f.x, f.y, f.z, mm.x, mm.y, mm.z];
        }
        let mut idx = 0;
        for a in 0..k {
            for b in a..k {
                let e = &mut q[idx];
                idx += 1;
                // Entry (a, b) + (b, a) for a < b, (a, a) once.
                let (ga, gb) = (gi[a], gi[b]);
                for c in 0..6 {
                    let eab = ga * if b < 6 { eb[b][c] } else { 0.0 };
                    let eba = if a != b {
                        gb * if a < 6 { eb[a][c] } else { 0.0 }
                    } else {
                        0.0
                    };
                    e[c] += eab + eba;
                    let wab = ga * wb[b][c];
                    let wba = if a != b { gb * wb[a][c] } else { 0.0 };
                    e[6 + c] += wab + wba;
                }
            }
        }
    }
    q
}

/// Induced drag in the Trefftz plane for the circulations `gamma` (per unit ρ, along x̂), N/(kg/m³).
pub fn trefftz_drag(mesh: &Mesh, gamma: &[f64], core2: f64) -> f64 {
    let p = &mesh.panels;
    let mut d = 0.0;
    for (i, pi) in p.iter().enumerate() {
        let m = pi.mid();
        let mut v = Vector3::zeros();
        for (j, pj) in p.iter().enumerate() {
            v += trefftz(&m, &pj.a, &pj.b, core2) * gamma[j];
        }
        // Projected bound leg (y–z plane).
        let l = pi.bound();
        let lt = Vector3::new(0.0, l.y, l.z);
        d += 0.5 * gamma[i] * v.cross(&lt).x;
    }
    d
}
