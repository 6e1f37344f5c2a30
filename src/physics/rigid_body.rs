//! Rigid-body rotation: Euler's equations with the full inertia tensor, quaternion attitude
//! kinematics, 3-2-1 Euler angles, and the invariants (kinetic energy, angular momentum).
//!
//! Conventions (`docs/conventions.md`): body axes x forward, y right, z down; ω = (p, q, r)
//! relative to inertial space; J = [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]].
//! The attitude quaternion q = (q0, q1, q2, q3), scalar first, Hamilton product, is the
//! body attitude relative to NED reached by the 3-2-1 sequence (ψ about z, θ about y, φ
//! about x): v_ned = q ⊗ v_body ⊗ q*, so the direction-cosine matrix that takes NED
//! components to body components is C_body_from_ned = R(q)ᵀ (Stevens, Lewis & Johnson,
//! *Aircraft Control and Simulation*, 3rd ed., §1.8, Eqs. 1.8-16 to 1.8-18).

use nalgebra::{Matrix3, SVector, Vector3, Vector4};

/// Euler's equations with the full tensor: ω̇ = J⁻¹(τ − ω × Jω) (Etkin & Reid, *Dynamics
/// of Flight*, 3rd ed., 1996, §4.8, Eq. 4.8,1 with the products of inertia kept).
/// For Ixy = Iyz = 0 the components are the study's Eq. 4:
/// Ixx ṗ − Ixz ṙ = L + (Iyy − Izz) q r + Ixz p q,
/// Iyy q̇ = M + (Izz − Ixx) p r + Ixz (r² − p²),
/// Izz ṙ − Ixz ṗ = N + (Ixx − Iyy) p q − Ixz q r.
pub fn omega_dot(
    j: &Matrix3<f64>,
    j_inv: &Matrix3<f64>,
    omega: &Vector3<f64>,
    torque: &Vector3<f64>,
) -> Vector3<f64> {
    j_inv * (torque - omega.cross(&(j * omega)))
}

/// Quaternion kinematics q̇ = ½ q ⊗ (0, ω) (Stevens, Lewis & Johnson §1.8, Eq. 1.8-15):
/// q̇0 = −½(q1 p + q2 q + q3 r), q̇1 = ½(q0 p + q2 r − q3 q),
/// q̇2 = ½(q0 q + q3 p − q1 r), q̇3 = ½(q0 r + q1 q − q2 p).
pub fn quat_dot(q: &Vector4<f64>, omega: &Vector3<f64>) -> Vector4<f64> {
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let (p, qq, r) = (omega.x, omega.y, omega.z);
    0.5 * Vector4::new(
        -(q1 * p + q2 * qq + q3 * r),
        q0 * p + q2 * r - q3 * qq,
        q0 * qq + q3 * p - q1 * r,
        q0 * r + q1 * qq - q2 * p,
    )
}

/// Hamilton product a ⊗ b of quaternions (scalar first): (a₀b₀ − a·b, a₀b + b₀a + a × b).
/// With the convention v_A = q_AB ⊗ v_B ⊗ q_AB*, attitudes compose as q_AC = q_AB ⊗ q_BC.
pub fn quat_mul(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    )
}

/// Gain of the norm-stabilising term, 1/s (see [`quat_dot_stabilised`]).
pub const QUAT_NORM_GAIN_PER_S: f64 = 1.0;

/// Quaternion kinematics with a norm-stabilising term: q̇ = ½ q ⊗ (0, ω) + k (1 − |q|²) q
/// (Stevens, Lewis & Johnson §1.8, the "K λ q" term). |q| = 1 is invariant for the exact
/// solution, where the term vanishes; numerically it pulls |q| back towards 1 at the rate
/// 2k instead of letting the integration error accumulate. k = [`QUAT_NORM_GAIN_PER_S`]
/// keeps the term non-stiff (k·h ≪ 1 for every step an accurate integration takes).
pub fn quat_dot_stabilised(q: &Vector4<f64>, omega: &Vector3<f64>, k_per_s: f64) -> Vector4<f64> {
    quat_dot(q, omega) + q * (k_per_s * (1.0 - q.norm_squared()))
}

/// The quaternion of the 3-2-1 sequence (ψ, θ, φ) (Stevens, Lewis & Johnson Eq. 1.8-18):
/// q = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ).
pub fn quat_from_euler321(phi_rad: f64, theta_rad: f64, psi_rad: f64) -> Vector4<f64> {
    let (sf, cf) = (0.5 * phi_rad).sin_cos();
    let (st, ct) = (0.5 * theta_rad).sin_cos();
    let (sp, cp) = (0.5 * psi_rad).sin_cos();
    Vector4::new(
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    )
}

/// Direction-cosine matrix from NED to body components, v_b = C v_ned, of a (not
/// necessarily unit) quaternion; it is normalised first. Equals the 3-2-1 Euler DCM
/// (Etkin & Reid §4.4) for the angles of [`euler321_from_quat`].
pub fn dcm_body_from_ned(q: &Vector4<f64>) -> Matrix3<f64> {
    let q = q / q.norm();
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    #[rustfmt::skip]
    let c = Matrix3::new(
        1.0 - 2.0 * (q2 * q2 + q3 * q3), 2.0 * (q1 * q2 + q0 * q3),       2.0 * (q1 * q3 - q0 * q2),
        2.0 * (q1 * q2 - q0 * q3),       1.0 - 2.0 * (q1 * q1 + q3 * q3), 2.0 * (q2 * q3 + q0 * q1),
        2.0 * (q1 * q3 + q0 * q2),       2.0 * (q2 * q3 - q0 * q1),       1.0 - 2.0 * (q1 * q1 + q2 * q2),
    );
    c
}

/// 3-2-1 Euler angles (φ, θ, ψ) of a quaternion (normalised first), from the DCM
/// elements: θ = asin(−C13), φ = atan2(C23, C33), ψ = atan2(C12, C11); φ, ψ in (−π, π],
/// θ in [−π/2, π/2]. At θ = ±90° (gimbal lock) φ and ψ are not separately defined: φ is
/// then set to 0 and ψ carries the combined rotation. See [`near_gimbal_lock`].
pub fn euler321_from_quat(q: &Vector4<f64>) -> (f64, f64, f64) {
    let q = q / q.norm();
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let s = (2.0 * (q0 * q2 - q1 * q3)).clamp(-1.0, 1.0);
    let theta = s.asin();
    if s.abs() > 1.0 - 1e-12 {
        // C21 = 2(q1q2 − q0q3), C22 = 1 − 2(q1² + q3²); with φ = 0: ψ = atan2(−C21, C22).
        let psi = (-2.0 * (q1 * q2 - q0 * q3)).atan2(1.0 - 2.0 * (q1 * q1 + q3 * q3));
        return (0.0, theta, psi);
    }
    let phi = (2.0 * (q2 * q3 + q0 * q1)).atan2(1.0 - 2.0 * (q1 * q1 + q2 * q2));
    let psi = (2.0 * (q1 * q2 + q0 * q3)).atan2(1.0 - 2.0 * (q2 * q2 + q3 * q3));
    (phi, theta, psi)
}

/// Within 1° of θ = ±90°, where 3-2-1 Euler angles lose a degree of freedom.
pub fn near_gimbal_lock(theta_rad: f64) -> bool {
    theta_rad.abs() > (89.0f64).to_radians()
}

/// Rotational kinetic energy T = ½ ωᵀ J ω, J.
pub fn kinetic_energy_j(j: &Matrix3<f64>, omega: &Vector3<f64>) -> f64 {
    0.5 * omega.dot(&(j * omega))
}

/// Angular momentum in body axes H_b = J ω, kg·m²/s.
pub fn angular_momentum_body(j: &Matrix3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
    j * omega
}

/// Angular momentum in NED (inertial, flat non-rotating Earth) axes: H = Cᵀ J ω, with
/// C = C_body_from_ned. Constant when no torque acts.
pub fn angular_momentum_inertial(
    j: &Matrix3<f64>,
    q: &Vector4<f64>,
    omega: &Vector3<f64>,
) -> Vector3<f64> {
    dcm_body_from_ned(q).transpose() * (j * omega)
}

/// Check that an inertia tensor can belong to a real body: symmetric, positive definite,
/// and its principal moments satisfy the triangle inequalities I1 + I2 ≥ I3 (every
/// permutation; equality only for a flat body). Returns the reason it cannot.
pub fn validate_inertia(j: &Matrix3<f64>) -> Result<(), String> {
    if !j.iter().all(|v| v.is_finite()) {
        return Err("the inertia tensor has a non-finite component".into());
    }
    let scale = j.abs().max();
    if (j - j.transpose()).abs().max() > 1e-12 * scale {
        return Err("the inertia tensor is not symmetric".into());
    }
    let e = j.symmetric_eigenvalues();
    if e.iter().any(|&v| v <= 0.0) {
        return Err(format!(
            "the inertia tensor is not positive definite (principal moments {:.6e}, {:.6e}, {:.6e} kg·m²)",
            e[0], e[1], e[2]
        ));
    }
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        if e[a] + e[b] < e[c] * (1.0 - 1e-9) {
            return Err(format!(
                "the principal moments {:.6e}, {:.6e}, {:.6e} kg·m² violate the triangle inequality I1 + I2 ≥ I3: no real body has them",
                e[0], e[1], e[2]
            ));
        }
    }
    Ok(())
}

/// Right-hand side of the 7-state rotational problem x = [p q r q0 q1 q2 q3] under a body
/// torque τ: ω̇ from [`omega_dot`], q̇ from [`quat_dot_stabilised`].
pub fn rotational_rhs(
    j: &Matrix3<f64>,
    j_inv: &Matrix3<f64>,
    x: &SVector<f64, 7>,
    torque: &Vector3<f64>,
) -> SVector<f64, 7> {
    let w = Vector3::new(x[0], x[1], x[2]);
    let q = Vector4::new(x[3], x[4], x[5], x[6]);
    let wd = omega_dot(j, j_inv, &w, torque);
    let qd = quat_dot_stabilised(&q, &w, QUAT_NORM_GAIN_PER_S);
    SVector::<f64, 7>::from([wd.x, wd.y, wd.z, qd[0], qd[1], qd[2], qd[3]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn f16_tensor() -> Matrix3<f64> {
        // Stevens & Lewis F-16 (slug·ft², as numbers): Ixx 9496, Iyy 55814, Izz 63100,
        // Ixz 982 (Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed.).
        Matrix3::new(9496.0, 0.0, -982.0, 0.0, 55814.0, 0.0, -982.0, 0.0, 63100.0)
    }

    #[test]
    fn euler_equations_match_the_study_eq4() {
        // The component form (Ixy = Iyz = 0) of the study's Eq. 4, solved for ω̇.
        let j = f16_tensor();
        let ji = j.try_inverse().unwrap();
        let (ixx, iyy, izz, ixz) = (9496.0, 55814.0, 63100.0, 982.0);
        let w = Vector3::new(0.3, -0.2, 0.5);
        let tau = Vector3::new(1000.0, 1500.0, 850.0);
        let (p, q, r) = (w.x, w.y, w.z);
        let rhs = Vector3::new(
            tau.x + (iyy - izz) * q * r + ixz * p * q,
            tau.y + (izz - ixx) * p * r + ixz * (r * r - p * p),
            tau.z + (ixx - iyy) * p * q - ixz * q * r,
        );
        let m = Matrix3::new(ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz);
        let expected = m.try_inverse().unwrap() * rhs;
        let got = omega_dot(&j, &ji, &w, &tau);
        assert_relative_eq!(got, expected, max_relative = 1e-13);
    }

    #[test]
    fn quaternion_euler_round_trip_and_dcm() {
        for &(phi, theta, psi) in &[
            (0.1, 0.2, 0.3),
            (-2.5, 1.2, -3.0),
            (3.0, -0.7, 2.0),
            (0.0, 0.0, 0.0),
        ] {
            let q = quat_from_euler321(phi, theta, psi);
            assert_relative_eq!(q.norm(), 1.0, epsilon = 1e-15);
            let (a, b, c) = euler321_from_quat(&q);
            assert_relative_eq!(a, phi, epsilon = 1e-12);
            assert_relative_eq!(b, theta, epsilon = 1e-12);
            assert_relative_eq!(c, psi, epsilon = 1e-12);
            // DCM = R_x(φ) R_y(θ) R_z(ψ) (Etkin & Reid §4.4, frame rotations).
            let rx =
                |a: f64| Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), a.sin(), 0.0, -a.sin(), a.cos());
            let ry =
                |a: f64| Matrix3::new(a.cos(), 0.0, -a.sin(), 0.0, 1.0, 0.0, a.sin(), 0.0, a.cos());
            let rz =
                |a: f64| Matrix3::new(a.cos(), a.sin(), 0.0, -a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0);
            assert_relative_eq!(
                dcm_body_from_ned(&q),
                rx(phi) * ry(theta) * rz(psi),
                epsilon = 1e-14
            );
        }
        // Gimbal lock: θ = 90° exactly gives φ = 0 and ψ − φ preserved.
        let q = quat_from_euler321(0.3, std::f64::consts::FRAC_PI_2, 0.5);
        let (a, b, c) = euler321_from_quat(&q);
        assert_eq!(a, 0.0);
        assert_relative_eq!(b, std::f64::consts::FRAC_PI_2, epsilon = 1e-7);
        assert_relative_eq!(c, 0.5 - 0.3, epsilon = 1e-7);
        assert!(near_gimbal_lock(b) && !near_gimbal_lock(88.9f64.to_radians()));
    }

    #[test]
    fn quaternion_kinematics_match_euler_rates() {
        // Euler-angle rates (Etkin & Reid Eq. 4.4,2): φ̇ = p + (q sφ + r cφ) tθ,
        // θ̇ = q cφ − r sφ, ψ̇ = (q sφ + r cφ)/cθ. Compare with d/dt of the angles of q.
        let (phi, theta, psi) = (0.4, -0.3, 1.1);
        let w = Vector3::new(0.2, -0.5, 0.7);
        let q = quat_from_euler321(phi, theta, psi);
        let dt = 1e-6;
        let qp = q + quat_dot(&q, &w) * dt;
        let qm = q - quat_dot(&q, &w) * dt;
        let (a1, b1, c1) = euler321_from_quat(&qp);
        let (a0, b0, c0) = euler321_from_quat(&qm);
        let (sf, cf) = phi.sin_cos();
        let phid = w.x + (w.y * sf + w.z * cf) * theta.tan();
        let thetad = w.y * cf - w.z * sf;
        let psid = (w.y * sf + w.z * cf) / theta.cos();
        assert_relative_eq!((a1 - a0) / (2.0 * dt), phid, epsilon = 1e-8);
        assert_relative_eq!((b1 - b0) / (2.0 * dt), thetad, epsilon = 1e-8);
        assert_relative_eq!((c1 - c0) / (2.0 * dt), psid, epsilon = 1e-8);
        // The stabilising term vanishes on |q| = 1 and points back to it off it.
        assert_relative_eq!(
            quat_dot_stabilised(&q, &w, 1.0),
            quat_dot(&q, &w),
            epsilon = 1e-15
        );
        let big = q * 1.01;
        let d = quat_dot_stabilised(&big, &w, 1.0) - quat_dot(&big, &w);
        assert!(d.dot(&big) < 0.0);
    }

    #[test]
    fn quaternion_product_composes_rotations() {
        // q(φ, θ, ψ) = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ), and the DCMs multiply in reverse order.
        let (phi, theta, psi) = (0.3, -0.4, 1.2);
        let qz = quat_from_euler321(0.0, 0.0, psi);
        let qy = quat_from_euler321(0.0, theta, 0.0);
        let qx = quat_from_euler321(phi, 0.0, 0.0);
        let q = quat_mul(&quat_mul(&qz, &qy), &qx);
        assert_relative_eq!(q, quat_from_euler321(phi, theta, psi), epsilon = 1e-15);
        let a = quat_from_euler321(0.1, 0.2, 0.3);
        let b = quat_from_euler321(-0.5, 0.7, 2.0);
        assert_relative_eq!(
            dcm_body_from_ned(&quat_mul(&a, &b)),
            dcm_body_from_ned(&b) * dcm_body_from_ned(&a),
            epsilon = 1e-14
        );
    }

    #[test]
    fn inertia_validation() {
        assert!(validate_inertia(&f16_tensor()).is_ok());
        assert!(validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0))).is_err());
        assert!(validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0))).is_err());
        let mut skew = f16_tensor();
        skew[(0, 2)] = 0.0;
        assert!(validate_inertia(&skew).is_err());
    }

    #[test]
    fn invariants_helpers() {
        let j = f16_tensor();
        let w = Vector3::new(0.1, 0.2, 0.3);
        let t = kinetic_energy_j(&j, &w);
        let h = angular_momentum_body(&j, &w);
        assert_relative_eq!(t, 0.5 * w.dot(&h), epsilon = 1e-12);
        // At zero attitude the inertial and body H coincide; rotated, only the frame changes.
        let q0 = Vector4::new(1.0, 0.0, 0.0, 0.0);
        assert_relative_eq!(angular_momentum_inertial(&j, &q0, &w), h, epsilon = 1e-12);
        let q = quat_from_euler321(0.5, 0.2, -1.0);
        assert_relative_eq!(
            angular_momentum_inertial(&j, &q, &w).norm(),
            h.norm(),
            epsilon = 1e-10
        );
    }
}
