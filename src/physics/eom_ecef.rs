//! Six-degree-of-freedom equations of motion over a round, rotating Earth, propagated in
//! ECEF (Earth-centred, Earth-fixed) axes (`docs/theory.md` §20 says why ECEF).
//!
//! State y = [r v q ω] (13): r the ECEF position (m), v the velocity relative to the Earth in
//! ECEF axes (m/s), q the attitude of the body relative to ECEF (scalar first, Hamilton,
//! v_ecef = q ⊗ v_b ⊗ q*, the convention of `physics::rigid_body`), ω the body rates
//! relative to inertial space in body axes (rad/s; NESC's `bodyAngularRateWrtEi`).
//! With F, M the aerodynamic and thrust force and moment (body axes), Ω = (0, 0, ω_E) and
//! C_be = C(q) (Stevens, Lewis & Johnson, 3rd ed., ch. 1, the ECEF equations; Zipfel 2007,
//! §10.1):
//!
//! ```text
//! ṙ = v
//! v̇ = C_beᵀ F/m + G(r) − 2 Ω × v − Ω × (Ω × r)      (Earth::acceleration_ecef_m_s2)
//! q̇ = ½ q ⊗ (0, ω_be),   ω_be = ω − C_be Ω          (rates relative to the Earth)
//! ω̇ = J⁻¹ (M − ω × J ω)                              (Euler, inertial rates)
//! ```
//!
//! The atmosphere is at rest relative to the Earth (US1976 at the geodetic height h taken as
//! geometric altitude, plus ΔT). The aerodynamics see v_air = C_be v − v_gust and the rates
//! ω_be − ω_gust; α̇ is solved consistently as in `physics::eom` from the body-axis rate
//! d(C_be v)/dt = C_be v̇ − ω_be × C_be v. Below 1e-9 m/s of airspeed (a drop from rest at
//! t = 0) the aerodynamic force and moment are zero, their limit (q̄ ∝ V², rate damping ∝ V).

use crate::physics::aero::{AeroForces, AirState, Controls};
use crate::physics::atmosphere::{self, AtmosphereState};
use crate::physics::earth::{c_ned_from_ecef, quat_ecef_from_ned, Earth, Geodetic};
use crate::physics::eom::{air_state, Eom, EomError};
use crate::physics::propulsion;
use crate::physics::rigid_body::{
    dcm_body_from_ned, euler321_from_quat, quat_dot, quat_from_euler321, quat_mul,
};
use crate::physics::turbulence::AirDisturbance;
use nalgebra::{Matrix3, SVector, Vector3, Vector4};

/// Number of states.
pub const N_ECEF: usize = 13;
/// The ECEF state vector [r v q ω].
pub type EcefState = SVector<f64, N_ECEF>;

/// Airspeed below which the aerodynamic force and moment are taken as zero, m/s.
pub const MIN_AIRSPEED_M_S: f64 = 1e-9;

/// Position of the state's parts.
pub const R: usize = 0;
pub const V: usize = 3;
pub const Q: usize = 6;
pub const W: usize = 10;

fn v3(y: &EcefState, k: usize) -> Vector3<f64> {
    Vector3::new(y[k], y[k + 1], y[k + 2])
}

fn quat(y: &EcefState) -> Vector4<f64> {
    Vector4::new(y[Q], y[Q + 1], y[Q + 2], y[Q + 3])
}

/// The initial condition of a round-Earth flight in the terms the NESC check-cases give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EcefInitial {
    pub position: Geodetic,
    /// Velocity relative to the Earth in local NED axes, m/s.
    pub velocity_ned_m_s: Vector3<f64>,
    /// 3-2-1 Euler angles (φ, θ, ψ) relative to the local NED frame, rad.
    pub euler_ned_rad: Vector3<f64>,
    /// Body rates (p, q, r), rad/s, relative to the frame `rates_relative_to` names.
    pub rates_body_rad_s: Vector3<f64>,
    pub rates_relative_to: RateFrame,
}

/// The frame body rates are relative to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RateFrame {
    /// Inertial space (NESC's `bodyAngularRateWrtEi`).
    Inertial,
    /// The Earth (ECEF): a body "at rest" on the rotating Earth has zero rates.
    Earth,
}

/// The ECEF state of an initial condition on `earth`.
pub fn ecef_state(earth: &Earth, init: &EcefInitial) -> EcefState {
    let g = &init.position;
    let r = earth.ecef_from_geodetic(g);
    let c_ne = c_ned_from_ecef(g.latitude_rad, g.longitude_rad);
    let v = c_ne.transpose() * init.velocity_ned_m_s;
    let q_nb = quat_from_euler321(
        init.euler_ned_rad.x,
        init.euler_ned_rad.y,
        init.euler_ned_rad.z,
    );
    let q = quat_mul(&quat_ecef_from_ned(g.latitude_rad, g.longitude_rad), &q_nb);
    let w = match init.rates_relative_to {
        RateFrame::Inertial => init.rates_body_rad_s,
        RateFrame::Earth => {
            init.rates_body_rad_s + dcm_body_from_ned(&q) * earth.omega_ecef_rad_s()
        }
    };
    let mut y = EcefState::zeros();
    for k in 0..3 {
        y[R + k] = r[k];
        y[V + k] = v[k];
        y[W + k] = w[k];
    }
    for k in 0..4 {
        y[Q + k] = q[k];
    }
    y
}

/// The local-frame view of an ECEF state: what the NESC check-cases print.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalView {
    pub geodetic: Geodetic,
    /// Velocity relative to the Earth, NED axes, m/s.
    pub velocity_ned_m_s: Vector3<f64>,
    /// Body attitude relative to the local NED frame (unit quaternion, v_ned = q v_b q*).
    pub quat_ned_body: Vector4<f64>,
    /// 3-2-1 Euler angles (φ, θ, ψ) relative to local NED, rad.
    pub euler_ned_rad: Vector3<f64>,
    /// Velocity relative to the Earth in body axes, m/s.
    pub velocity_body_m_s: Vector3<f64>,
    /// Body rates relative to inertial space, rad/s.
    pub rates_inertial_rad_s: Vector3<f64>,
    /// Body rates relative to the Earth, rad/s.
    pub rates_earth_rad_s: Vector3<f64>,
}

/// The local view of state y on `earth`.
pub fn local_view(earth: &Earth, y: &EcefState) -> LocalView {
    local_view_at(earth, y, earth.geodetic_from_ecef(&v3(y, R)))
}

/// [`local_view`] with the geodetic position of y already known (an evaluation has it).
pub fn local_view_at(earth: &Earth, y: &EcefState, g: Geodetic) -> LocalView {
    let v = v3(y, V);
    let q = quat(y);
    let q = q / q.norm();
    let c_ne = c_ned_from_ecef(g.latitude_rad, g.longitude_rad);
    let q_en = quat_ecef_from_ned(g.latitude_rad, g.longitude_rad);
    let q_en_conj = Vector4::new(q_en[0], -q_en[1], -q_en[2], -q_en[3]);
    let q_nb = quat_mul(&q_en_conj, &q);
    let (phi, theta, psi) = euler321_from_quat(&q_nb);
    let c_be = dcm_body_from_ned(&q);
    let w = v3(y, W);
    LocalView {
        geodetic: g,
        velocity_ned_m_s: c_ne * v,
        quat_ned_body: q_nb,
        euler_ned_rad: Vector3::new(phi, theta, psi),
        velocity_body_m_s: c_be * v,
        rates_inertial_rad_s: w,
        rates_earth_rad_s: w - c_be * earth.omega_ecef_rad_s(),
    }
}

/// Everything evaluated at one state.
#[derive(Clone, Copy, Debug)]
pub struct EcefEvaluation {
    pub y_dot: EcefState,
    /// The air state (`None` below [`MIN_AIRSPEED_M_S`]).
    pub air: Option<AirState>,
    pub aero: AeroForces,
    pub atmosphere: AtmosphereState,
    pub geodetic: Geodetic,
    /// Gravitational acceleration (mass attraction), ECEF axes, m/s².
    pub gravitation_ecef_m_s2: Vector3<f64>,
    pub thrust_n: f64,
    pub thrust_moment_body_n_m: Vector3<f64>,
    pub fuel_flow_kg_s: f64,
}

/// The round-Earth equations of one vehicle on one Earth, evaluated allocation-free.
#[derive(Clone, Debug)]
pub struct EcefEom {
    /// Aerodynamics, mass, propulsion (the flat-Earth model's parts).
    pub eom: Eom,
    pub earth: Earth,
}

impl EcefEom {
    pub fn new(eom: Eom, earth: Earth) -> Result<EcefEom, EomError> {
        earth.validate().map_err(EomError::InvalidEarth)?;
        Ok(EcefEom { eom, earth })
    }

    /// ẏ at time-independent controls and an optional moving air.
    pub fn evaluate(
        &self,
        y: &EcefState,
        c: &Controls,
        dt_k: f64,
        air_motion: Option<&AirDisturbance>,
    ) -> Result<EcefEvaluation, EomError> {
        if y.iter().any(|v| !v.is_finite()) {
            return Err(EomError::NonFinite);
        }
        let earth = &self.earth;
        let r = v3(y, R);
        let v = v3(y, V);
        let q = quat(y);
        let w = v3(y, W);
        let g = earth.geodetic_from_ecef(&r);
        let h_geo = atmosphere::geometric_to_geopotential_m(g.altitude_m);
        let atm = atmosphere::us1976(h_geo, dt_k).map_err(|e| EomError::Atmosphere {
            altitude_m: g.altitude_m,
            message: e.to_string(),
        })?;
        let c_be = dcm_body_from_ned(&q);
        let omega_e = earth.omega_ecef_rad_s();
        let w_be = w - c_be * omega_e;
        let vb = c_be * v;
        let (vb_air, w_air) = match air_motion {
            Some(d) => (vb - d.velocity_body_m_s, w_be - d.rates_body_rad_s),
            None => (vb, w_be),
        };
        let eom = &self.eom;
        let m = eom.mass.mass_kg;
        let vel = vb_air.norm();
        let eng = propulsion::engine_output_at(
            &eom.propulsion,
            c.throttle,
            &propulsion::EngineAir {
                density_kg_m3: atm.density_kg_m3,
                airspeed_m_s: vel,
                altitude_m: g.altitude_m,
                speed_of_sound_m_s: atm.speed_of_sound_m_s,
            },
        );
        let (f_t, m_t) = propulsion::thrust_body(&eom.propulsion, &eom.mass, eng.thrust_n);
        let grav = earth.gravitation_ecef_m_s2(&r);
        // Everything of v̇ but the body forces, in body axes.
        let non_body_e = grav - 2.0 * omega_e.cross(&v) - omega_e.cross(&omega_e.cross(&r));
        let non_body_b = c_be * non_body_e;
        let transport = w_be.cross(&vb);
        let (air, aero) = if vel < MIN_AIRSPEED_M_S {
            (None, zero_aero())
        } else {
            let mut air = air_state(&vb_air, &w_air, &atm, g.altitude_m);
            let accel = |aero: &AeroForces| -> Vector3<f64> {
                (aero.force_body_n + f_t) / m + non_body_b - transport
            };
            let (ad, aero, _) = eom.solve_alpha_dot(&mut air, c, &vb_air, None, accel)?;
            air.alpha_dot_rad_s = ad;
            (Some(air), aero)
        };
        let v_dot = c_be.transpose() * ((aero.force_body_n + f_t) / m) + non_body_e;
        let j = &eom.mass.inertia_body_kg_m2;
        let w_dot = eom.inertia_inverse() * (aero.moment_body_n_m + m_t - w.cross(&(j * w)));
        let q_dot = quat_dot(&q, &w_be);
        let mut y_dot = EcefState::zeros();
        for k in 0..3 {
            y_dot[R + k] = v[k];
            y_dot[V + k] = v_dot[k];
            y_dot[W + k] = w_dot[k];
        }
        for k in 0..4 {
            y_dot[Q + k] = q_dot[k];
        }
        if y_dot.iter().any(|v| !v.is_finite()) {
            return Err(EomError::NonFinite);
        }
        Ok(EcefEvaluation {
            y_dot,
            air,
            aero,
            atmosphere: atm,
            geodetic: g,
            gravitation_ecef_m_s2: grav,
            thrust_n: eng.thrust_n,
            thrust_moment_body_n_m: m_t,
            fuel_flow_kg_s: eng.fuel_flow_kg_s,
        })
    }

    /// The attitude of state y relative to local NED, as a DCM (body from NED).
    pub fn c_body_from_ned(&self, y: &EcefState) -> Matrix3<f64> {
        self.local_attitude(y).0
    }

    /// The attitude of state y relative to local NED (body from NED) and the geodetic
    /// position it is relative to.
    pub fn local_attitude(&self, y: &EcefState) -> (Matrix3<f64>, Geodetic) {
        let g = self.earth.geodetic_from_ecef(&v3(y, R));
        let c = dcm_body_from_ned(&quat(y))
            * c_ned_from_ecef(g.latitude_rad, g.longitude_rad).transpose();
        (c, g)
    }
}

fn zero_aero() -> AeroForces {
    AeroForces {
        force_body_n: Vector3::zeros(),
        moment_body_n_m: Vector3::zeros(),
        clamped: false,
        alpha_clamped: false,
        stalled: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::vehicle::parse_vehicle_with_files;
    use crate::model::Vehicle;
    use approx::assert_relative_eq;
    use std::path::Path;

    fn sphere() -> Eom {
        let text = r#"
name = "test sphere"
[reference]
area = "0.1963495 ft^2"
span = "0.5 ft"
chord = "0.5 ft"
[mass]
mass = "1 slug"
cg = ["0 m", "0 m", "0 m"]
Ixx = "3.6 slug*ft^2"
Iyy = "3.6 slug*ft^2"
Izz = "3.6 slug*ft^2"
[condition]
altitude = "0 m"
airspeed = "100 m/s"
[aero]
model = "derivatives"
[derivatives]
CD0 = 0.1
"#;
        let Vehicle::Aircraft(ac) =
            parse_vehicle_with_files(text, Path::new("s.toml"), &[]).unwrap()
        else {
            panic!()
        };
        Eom::new(&ac).unwrap()
    }

    fn init(lat: f64, lon: f64, h: f64, v_ned: Vector3<f64>, euler: Vector3<f64>) -> EcefInitial {
        EcefInitial {
            position: Geodetic {
                latitude_rad: lat.to_radians(),
                longitude_rad: lon.to_radians(),
                altitude_m: h,
            },
            velocity_ned_m_s: v_ned,
            euler_ned_rad: euler,
            rates_body_rad_s: Vector3::zeros(),
            rates_relative_to: RateFrame::Earth,
        }
    }

    #[test]
    fn initial_state_round_trips_through_the_local_view() {
        let e = Earth::WGS84;
        let i = EcefInitial {
            rates_body_rad_s: Vector3::new(0.1, -0.2, 0.3),
            ..init(
                37.6,
                -122.4,
                3000.0,
                Vector3::new(50.0, -20.0, 3.0),
                Vector3::new(0.2, -0.1, 2.5),
            )
        };
        let y = ecef_state(&e, &i);
        let l = local_view(&e, &y);
        assert_relative_eq!(
            l.geodetic.latitude_rad,
            i.position.latitude_rad,
            epsilon = 1e-14
        );
        assert_relative_eq!(l.geodetic.altitude_m, 3000.0, epsilon = 1e-8);
        assert_relative_eq!(l.velocity_ned_m_s, i.velocity_ned_m_s, epsilon = 1e-12);
        assert_relative_eq!(l.euler_ned_rad, i.euler_ned_rad, epsilon = 1e-12);
        assert_relative_eq!(l.rates_earth_rad_s, i.rates_body_rad_s, epsilon = 1e-15);
        // Body at rest on the Earth: inertial rates are the Earth's rate, body axes.
        let rest = ecef_state(
            &e,
            &init(
                0.0,
                0.0,
                0.0,
                Vector3::zeros(),
                Vector3::new(0.0, 0.0, 0.5 * std::f64::consts::PI),
            ),
        );
        let w = v3(&rest, W);
        // Heading east at the equator: north (Earth's axis) is −y body.
        assert_relative_eq!(
            w,
            Vector3::new(0.0, -e.rotation_rad_s, 0.0),
            epsilon = 1e-18
        );
    }

    #[test]
    fn derivative_at_rest_is_gravity_plus_centrifugal() {
        let e = EcefEom::new(sphere(), Earth::WGS84).unwrap();
        let y = ecef_state(
            &e.earth,
            &init(45.0, 10.0, 1000.0, Vector3::zeros(), Vector3::zeros()),
        );
        let ev = e.evaluate(&y, &Controls::default(), 0.0, None).unwrap();
        assert!(ev.air.is_none());
        let r = v3(&y, R);
        assert_relative_eq!(
            v3(&ev.y_dot, V),
            e.earth.gravity_ecef_m_s2(&r),
            epsilon = 1e-12
        );
        // ω × Jω of a spherical J: zero to round-off.
        assert!(v3(&ev.y_dot, W).norm() < 1e-20);
    }

    #[test]
    fn drag_opposes_the_airspeed_in_any_attitude() {
        let e = EcefEom::new(sphere(), Earth::SPHERE_FIXED).unwrap();
        let i = init(
            10.0,
            20.0,
            0.0,
            Vector3::new(30.0, 40.0, 0.0),
            Vector3::new(1.0, 0.5, -2.0),
        );
        let y = ecef_state(&e.earth, &i);
        let ev = e.evaluate(&y, &Controls::default(), 0.0, None).unwrap();
        let air = ev.air.unwrap();
        assert_relative_eq!(air.airspeed_m_s, 50.0, epsilon = 1e-9);
        // D = q̄ S CD against v: a_drag = −D/m v̂.
        let q_bar = air.dynamic_pressure_pa();
        let s = 0.1963495 * crate::units::FT_M * crate::units::FT_M;
        let m = crate::units::SLUG_KG;
        let drag_e = v3(&ev.y_dot, V) - ev.gravitation_ecef_m_s2;
        let vhat = v3(&y, V).normalize();
        assert_relative_eq!(drag_e, -q_bar * s * 0.1 / m * vhat, epsilon = 1e-9);
    }
}
