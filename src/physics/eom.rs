//! Six-degree-of-freedom equations of motion: flat, non-rotating Earth, NED position,
//! quaternion attitude (scalar first, Hamilton, body-from-NED), constant gravity g0.
//!
//! State x = [u v w p q r q0 q1 q2 q3 north east down] (body velocity m/s, body rates rad/s,
//! attitude quaternion, NED position m). With F and M the sums of aerodynamics, thrust and
//! gravity (Stevens & Lewis, *Aircraft Control and Simulation*, 2nd ed., §1.7 and §2.5):
//!
//! ```text
//! V̇_b = F/m − ω × V_b                    (Newton in the rotating body frame)
//! ω̇   = J⁻¹ (M − ω × J ω)                (Euler, full inertia tensor; Etkin & Reid §4.8)
//! q̇   = ½ q ⊗ (0, ω)                     (quaternion kinematics)
//! ṗ_NED = C_bnᵀ V_b
//! ```
//!
//! The α̇ coupling: the aerodynamic force depends on α̇ (the α̇ derivatives, or the downwash
//! lag at the tail), while α̇ = (u ẇ − w u̇)/(u² + w²) depends on the force. The fixed point
//! is solved, not lagged: r(a) = α̇_kinematic(F(a)) − a is driven to zero by the secant
//! method from a = 0. Where the force is affine in α̇ (the derivative model; the strip model
//! while the tail polar is linear) the secant step is exact, so the cost is three
//! aerodynamic evaluations; otherwise it iterates to |Δα̇| < 1e-12 rad/s. A model whose
//! force cannot depend on α̇ (tables without an α̇ input) is evaluated once.

use crate::model::polar::OutOfRange;
use crate::model::{Aircraft, MassProperties, Propulsion};
use crate::physics::aero::{AeroError, AeroForces, AeroModel, AirState, Controls};
use crate::physics::turbulence::AirDisturbance;
use crate::physics::{atmosphere, propulsion};
use crate::units::G0_M_S2;
use nalgebra::{Matrix3, SVector, Vector3, Vector4};

/// Number of states.
pub const N_STATE: usize = 13;
/// The state vector.
pub type State = SVector<f64, N_STATE>;

#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum EomError {
    #[error(transparent)]
    Aero(#[from] AeroError),
    #[error("atmosphere at altitude {altitude_m} m: {message}")]
    Atmosphere { altitude_m: f64, message: String },
    #[error("the airspeed is zero: no aerodynamic frame")]
    ZeroAirspeed,
    #[error("non-finite state or derivative")]
    NonFinite,
    #[error("the inertia tensor is singular")]
    SingularInertia,
    #[error("the alpha-dot coupling did not converge (|residual| = {residual} rad/s)")]
    AlphaDot { residual: f64 },
    #[error("{0}")]
    InvalidEarth(String),
}

/// Everything evaluated at one state: the derivative and the pieces it is made of.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation {
    pub x_dot: State,
    pub air: AirState,
    pub aero: AeroForces,
    pub thrust_n: f64,
    pub thrust_force_body_n: Vector3<f64>,
    pub thrust_moment_body_n_m: Vector3<f64>,
    /// Fuel flow, kg/s.
    pub fuel_flow_kg_s: f64,
    /// Gravity force in body axes, N.
    pub gravity_body_n: Vector3<f64>,
}

/// The equations of motion of one aircraft, built once and evaluated allocation-free.
#[derive(Clone, Debug)]
pub struct Eom {
    pub aero: AeroModel,
    pub mass: MassProperties,
    j_inv: Matrix3<f64>,
    pub propulsion: Propulsion,
    /// What to do when a polar α is outside its table.
    pub policy: OutOfRange,
}

impl Eom {
    pub fn new(ac: &Aircraft) -> Result<Eom, EomError> {
        let j_inv = ac
            .mass
            .inertia_body_kg_m2
            .try_inverse()
            .ok_or(EomError::SingularInertia)?;
        Ok(Eom {
            aero: AeroModel::new(ac)?,
            mass: ac.mass.clone(),
            j_inv,
            propulsion: ac.propulsion.clone(),
            policy: OutOfRange::Clamp,
        })
    }

    /// Move the CG (geometry frame); aerodynamic and thrust moments follow.
    pub fn set_cg(&mut self, cg_geom_m: &Vector3<f64>) {
        self.mass.cg_geom_m = *cg_geom_m;
        self.aero.set_cg(cg_geom_m);
    }

    /// Change the mass (the inertia tensor is kept).
    pub fn set_mass(&mut self, mass_kg: f64) {
        self.mass.mass_kg = mass_kg;
    }

    /// ẋ = f(x, controls) for ISA + dT.
    pub fn derivative(&self, x: &State, c: &Controls, dt_k: f64) -> Result<State, EomError> {
        Ok(self.evaluate(x, c, dt_k)?.x_dot)
    }

    /// ẋ and its ingredients.
    pub fn evaluate(&self, x: &State, c: &Controls, dt_k: f64) -> Result<Evaluation, EomError> {
        self.evaluate_impl(x, c, dt_k, None, None)
    }

    /// ẋ with the aerodynamics evaluated at a given α̇ instead of the consistent one (used
    /// by trim, where the solution has α̇ = 0 either way: one aerodynamic call instead of
    /// three). `Evaluation.air.alpha_dot_rad_s` is the given value.
    pub fn evaluate_at_alpha_dot(
        &self,
        x: &State,
        c: &Controls,
        dt_k: f64,
        alpha_dot_rad_s: f64,
    ) -> Result<Evaluation, EomError> {
        self.evaluate_impl(x, c, dt_k, Some(alpha_dot_rad_s), None)
    }

    /// ẋ and its ingredients with the air moving (turbulence, gusts): the aerodynamics and
    /// the engine see the air-relative velocity V_b − v_air and rates ω − ω_air
    /// ([`AirDisturbance`]); α̇ is the kinematic rate of the vehicle's own velocity (the
    /// disturbance's rate of change is not fed to the α̇ derivatives).
    pub fn evaluate_in_air(
        &self,
        x: &State,
        c: &Controls,
        dt_k: f64,
        air_motion: &AirDisturbance,
    ) -> Result<Evaluation, EomError> {
        self.evaluate_impl(x, c, dt_k, None, Some(air_motion))
    }

    fn evaluate_impl(
        &self,
        x: &State,
        c: &Controls,
        dt_k: f64,
        fixed_alpha_dot: Option<f64>,
        air_motion: Option<&AirDisturbance>,
    ) -> Result<Evaluation, EomError> {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(EomError::NonFinite);
        }
        let vb = Vector3::new(x[0], x[1], x[2]);
        let omega = Vector3::new(x[3], x[4], x[5]);
        let quat = Vector4::new(x[6], x[7], x[8], x[9]);
        // Air-relative velocity and rates (the vehicle's own in still air).
        let (vb_air, omega_air) = match air_motion {
            Some(d) => (vb - d.velocity_body_m_s, omega - d.rates_body_rad_s),
            None => (vb, omega),
        };
        let vel = vb_air.norm();
        if vel <= 1e-9 {
            return Err(EomError::ZeroAirspeed);
        }
        let h_geometric = -x[12];
        let h_geo = atmosphere::geometric_to_geopotential_m(h_geometric);
        let atm = atmosphere::us1976(h_geo, dt_k).map_err(|e| EomError::Atmosphere {
            altitude_m: h_geometric,
            message: e.to_string(),
        })?;
        let c_bn = dcm_body_from_ned(&quat);
        let m = self.mass.mass_kg;
        let gravity = m * G0_M_S2 * c_bn.column(2).into_owned();

        let eng = propulsion::engine_output_at(
            &self.propulsion,
            c.throttle,
            &propulsion::EngineAir {
                density_kg_m3: atm.density_kg_m3,
                airspeed_m_s: vel,
                altitude_m: h_geometric,
                speed_of_sound_m_s: atm.speed_of_sound_m_s,
            },
        );
        let (f_t, m_t) = propulsion::thrust_body(&self.propulsion, &self.mass, eng.thrust_n);

        let mut air = air_state(&vb_air, &omega_air, &atm, h_geometric);
        let cross = omega.cross(&vb);
        // Translational acceleration and the α̇ it implies, for a trial α̇.
        let accel =
            |aero: &AeroForces| -> Vector3<f64> { (aero.force_body_n + f_t + gravity) / m - cross };
        let (ad, aero, acc) = self.solve_alpha_dot(&mut air, c, &vb_air, fixed_alpha_dot, accel)?;
        air.alpha_dot_rad_s = ad;
        let moment = aero.moment_body_n_m + m_t;
        let j = &self.mass.inertia_body_kg_m2;
        let omega_dot = self.j_inv * (moment - omega.cross(&(j * omega)));
        let q_dot = quat_dot(&quat, &omega);
        let p_dot = c_bn.transpose() * vb;

        let mut x_dot = State::zeros();
        x_dot[0] = acc.x;
        x_dot[1] = acc.y;
        x_dot[2] = acc.z;
        x_dot[3] = omega_dot.x;
        x_dot[4] = omega_dot.y;
        x_dot[5] = omega_dot.z;
        x_dot[6] = q_dot[0];
        x_dot[7] = q_dot[1];
        x_dot[8] = q_dot[2];
        x_dot[9] = q_dot[3];
        x_dot[10] = p_dot.x;
        x_dot[11] = p_dot.y;
        x_dot[12] = p_dot.z;
        if x_dot.iter().any(|v| !v.is_finite()) {
            return Err(EomError::NonFinite);
        }
        Ok(Evaluation {
            x_dot,
            air,
            aero,
            thrust_n: eng.thrust_n,
            thrust_force_body_n: f_t,
            thrust_moment_body_n_m: m_t,
            fuel_flow_kg_s: eng.fuel_flow_kg_s,
            gravity_body_n: gravity,
        })
    }

    /// The aerodynamic force at the consistent α̇: the secant iteration on
    /// r(a) = α̇_kinematic(F(a)) − a from a = 0 (module documentation). `vb_air` is the
    /// air-relative body velocity whose α is differentiated, `accel(F)` the body-axis rate
    /// of the velocity under the aerodynamic force F. With `fixed` the aerodynamics are
    /// evaluated once at that α̇. Returns (α̇, forces, acceleration).
    pub(crate) fn solve_alpha_dot(
        &self,
        air: &mut AirState,
        c: &Controls,
        vb_air: &Vector3<f64>,
        fixed: Option<f64>,
        accel: impl Fn(&AeroForces) -> Vector3<f64>,
    ) -> Result<(f64, AeroForces, Vector3<f64>), EomError> {
        let uw2 = vb_air.x * vb_air.x + vb_air.z * vb_air.z;
        let alpha_dot_of = |a: &Vector3<f64>| -> f64 {
            if uw2 > 0.0 {
                (vb_air.x * a.z - vb_air.z * a.x) / uw2
            } else {
                0.0
            }
        };
        let eval =
            |ad: f64, air: &mut AirState| -> Result<(AeroForces, Vector3<f64>, f64), EomError> {
                air.alpha_dot_rad_s = ad;
                let aero = self.aero.forces(air, c, self.policy)?;
                let a = accel(&aero);
                let r = alpha_dot_of(&a) - ad;
                Ok((aero, a, r))
            };
        // Secant iteration on r(α̇) = α̇_kin − α̇, from α̇ = 0.
        let (mut a0, mut r0): (f64, f64) = (0.0, 0.0);
        let a_start = fixed.unwrap_or(0.0);
        let (mut a1, (mut aero, mut acc, mut r1)): (f64, _) = (a_start, eval(a_start, air)?);
        let alpha_dot_free = !self.aero.depends_on_alpha_dot();
        for k in 0..20 {
            if fixed.is_some() {
                r1 = 0.0;
                break;
            }
            if alpha_dot_free {
                // The force does not depend on α̇: the kinematic α̇ of this force is the
                // consistent one, with no second evaluation.
                a1 = alpha_dot_of(&acc);
                r1 = 0.0;
                break;
            }
            if r1.abs() <= 1e-12 * (1.0 + a1.abs()) {
                break;
            }
            let a2 = if k == 0 {
                r1 // exact for a force independent of α̇; a secant point otherwise
            } else {
                let denom = r1 - r0;
                if denom == 0.0 || !denom.is_finite() {
                    break;
                }
                a1 - r1 * (a1 - a0) / denom
            };
            (a0, r0) = (a1, r1);
            a1 = a2;
            (aero, acc, r1) = eval(a1, air)?;
        }
        let (ad, res) = (a1, r1);
        if res.abs() > 1e-9 * (1.0 + ad.abs()) {
            return Err(EomError::AlphaDot {
                residual: res.abs(),
            });
        }
        Ok((ad, aero, acc))
    }

    /// The inverse inertia tensor, computed once.
    pub fn inertia_inverse(&self) -> &Matrix3<f64> {
        &self.j_inv
    }
}

/// The air state of an air-relative body velocity (|v| > 0) and rates in an atmosphere
/// (α̇ = 0 until solved): V = |v|, α = atan2(w, u), β = asin(v/V).
pub(crate) fn air_state(
    vb_air: &Vector3<f64>,
    omega_air: &Vector3<f64>,
    atm: &atmosphere::AtmosphereState,
    altitude_m: f64,
) -> AirState {
    let vel = vb_air.norm();
    AirState {
        airspeed_m_s: vel,
        alpha_rad: vb_air.z.atan2(vb_air.x),
        beta_rad: (vb_air.y / vel).clamp(-1.0, 1.0).asin(),
        p_rad_s: omega_air.x,
        q_rad_s: omega_air.y,
        r_rad_s: omega_air.z,
        alpha_dot_rad_s: 0.0,
        density_kg_m3: atm.density_kg_m3,
        speed_of_sound_m_s: atm.speed_of_sound_m_s,
        kinematic_viscosity_m2_s: atm.kinematic_viscosity_m2_s,
        altitude_m,
    }
}

/// One-shot ẋ (builds the model each call; use [`Eom`] in loops).
pub fn state_derivative(
    ac: &Aircraft,
    x: &State,
    c: &Controls,
    dt_k: f64,
) -> Result<State, EomError> {
    Eom::new(ac)?.derivative(x, c, dt_k)
}

/// Build a state from airspeed, α, β, Euler angles (3-2-1), body rates and NED position.
#[allow(clippy::too_many_arguments)]
pub fn state_from(
    airspeed_m_s: f64,
    alpha_rad: f64,
    beta_rad: f64,
    phi_rad: f64,
    theta_rad: f64,
    psi_rad: f64,
    omega_body_rad_s: &Vector3<f64>,
    ned_m: &Vector3<f64>,
) -> State {
    let (sa, ca) = alpha_rad.sin_cos();
    let (sb, cb) = beta_rad.sin_cos();
    let q = quat_from_euler321(phi_rad, theta_rad, psi_rad);
    let mut x = State::zeros();
    x[0] = airspeed_m_s * ca * cb;
    x[1] = airspeed_m_s * sb;
    x[2] = airspeed_m_s * sa * cb;
    x[3] = omega_body_rad_s.x;
    x[4] = omega_body_rad_s.y;
    x[5] = omega_body_rad_s.z;
    x[6] = q[0];
    x[7] = q[1];
    x[8] = q[2];
    x[9] = q[3];
    x[10] = ned_m.x;
    x[11] = ned_m.y;
    x[12] = ned_m.z;
    x
}

// Attitude kinematics are the rigid-body module's (one definition of the quaternion
// conventions for the whole crate); re-exported because the trim and modes code use them here.
pub use crate::physics::rigid_body::{
    dcm_body_from_ned, euler321_from_quat, quat_dot, quat_from_euler321,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_quaternion_roundtrip_and_dcm() {
        let (phi, theta, psi) = (0.3, -0.2, 1.1);
        let q = quat_from_euler321(phi, theta, psi);
        let (a, b, c) = euler321_from_quat(&q);
        assert!((a - phi).abs() < 1e-12 && (b - theta).abs() < 1e-12 && (c - psi).abs() < 1e-12);
        // DCM = R1(φ) R2(θ) R3(ψ).
        let r1 = Matrix3::new(
            1.0,
            0.0,
            0.0,
            0.0,
            phi.cos(),
            phi.sin(),
            0.0,
            -phi.sin(),
            phi.cos(),
        );
        let r2 = Matrix3::new(
            theta.cos(),
            0.0,
            -theta.sin(),
            0.0,
            1.0,
            0.0,
            theta.sin(),
            0.0,
            theta.cos(),
        );
        let r3 = Matrix3::new(
            psi.cos(),
            psi.sin(),
            0.0,
            -psi.sin(),
            psi.cos(),
            0.0,
            0.0,
            0.0,
            1.0,
        );
        assert!((dcm_body_from_ned(&q) - r1 * r2 * r3).norm() < 1e-12);
    }

    #[test]
    fn quaternion_rate_matches_euler_rates() {
        // φ̇ = p + tanθ (q sinφ + r cosφ) etc. (Etkin & Reid eq. 4.4,2): compare with q̇.
        let (phi, theta, psi) = (0.4_f64, 0.25_f64, -0.7_f64);
        let w = Vector3::new(0.1, -0.05, 0.2);
        let q = quat_from_euler321(phi, theta, psi);
        let qd = quat_dot(&q, &w);
        let h = 1e-6;
        let (a, b, c) = euler321_from_quat(&(q + h * qd));
        let phi_dot = w.x + theta.tan() * (w.y * phi.sin() + w.z * phi.cos());
        let theta_dot = w.y * phi.cos() - w.z * phi.sin();
        let psi_dot = (w.y * phi.sin() + w.z * phi.cos()) / theta.cos();
        assert!(((a - phi) / h - phi_dot).abs() < 1e-5);
        assert!(((b - theta) / h - theta_dot).abs() < 1e-5);
        assert!(((c - psi) / h - psi_dot).abs() < 1e-5);
    }
}
