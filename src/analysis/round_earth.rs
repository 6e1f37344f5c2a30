//! Six-degree-of-freedom flight over a round, rotating Earth (`physics::eom_ecef`): the same
//! phase loop, control schedules, output grid and ground-contact event as the flat-Earth
//! flight of `analysis::orient`, with the state propagated in ECEF and every sample given in
//! the local NED frame (geodetic latitude, longitude and altitude; Euler angles relative to
//! local NED; body rates relative to inertial space), as the NASA NESC check-cases print them.

use crate::analysis::orient::{
    fly, ControlSchedule, OrientError, RunSettings, SixDofModel, SixDofResult, SixDofSample,
};
use crate::integrate::Tolerances;
use crate::physics::aero::Controls;
use crate::physics::earth::{c_ned_from_ecef, Earth, Geodetic};
use crate::physics::eom::{Eom, EomError, State};
use crate::physics::eom_ecef::{
    ecef_state, local_view_at, EcefEom, EcefInitial, EcefState, RateFrame, Q, R, V, W,
};
use crate::physics::rigid_body::{quat_dot_stabilised, QUAT_NORM_GAIN_PER_S};
use crate::physics::turbulence::Disturbance;
use nalgebra::{Matrix3, Vector3, Vector4};

/// A validated round-Earth 6-DOF run.
#[derive(Clone, Debug)]
pub struct EarthFlightConfig {
    pub initial: EcefInitial,
    /// The controls of the whole run when `schedule` is `None`.
    pub controls: Controls,
    /// Absolute controls against time (as for the flat-Earth run).
    pub schedule: Option<ControlSchedule>,
    /// ISA + ΔT, K.
    pub temperature_offset_k: f64,
    pub duration_s: f64,
    pub output_dt_s: f64,
    pub tolerances: Tolerances,
    /// Turbulence and gusts; `None` for still air.
    pub disturbance: Option<Disturbance>,
}

/// One output sample of a round-Earth run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EarthSample {
    /// The flat-Earth-compatible view: x = [u v w (Earth-relative velocity, body axes)
    /// p q r (relative to inertial space) q0..q3 (body relative to local NED) north east
    /// (displacement from the start in the start's tangent plane) −altitude], the Euler
    /// angles relative to local NED, air data, the moment and the controls.
    pub six: SixDofSample,
    pub geodetic: Geodetic,
    /// Velocity relative to the Earth, local NED axes, m/s.
    pub velocity_ned_m_s: Vector3<f64>,
    /// Body rates relative to the Earth, rad/s.
    pub rates_earth_rad_s: Vector3<f64>,
    /// ECEF position, m.
    pub position_ecef_m: Vector3<f64>,
    pub density_kg_m3: f64,
    pub pressure_pa: f64,
    pub temperature_k: f64,
    pub speed_of_sound_m_s: f64,
    pub mach: f64,
    pub dynamic_pressure_pa: f64,
    /// |gravitational acceleration| (mass attraction), m/s².
    pub gravitation_m_s2: f64,
}

impl AsRef<SixDofSample> for EarthSample {
    fn as_ref(&self) -> &SixDofSample {
        &self.six
    }
}

/// The round-Earth model of one run.
struct EarthModel<'a> {
    eom: &'a EcefEom,
    dt_k: f64,
    disturbance: Option<&'a Disturbance>,
    /// Start point and its NED frame (for the tangent-plane north/east of the samples).
    r0: Vector3<f64>,
    c_ne0: Matrix3<f64>,
}

impl EarthModel<'_> {
    fn evaluate(
        &self,
        t: f64,
        y: &EcefState,
        c: &Controls,
    ) -> Result<crate::physics::eom_ecef::EcefEvaluation, EomError> {
        let air = self.disturbance.map(|d| {
            let (c_bn, g) = self.eom.local_attitude(y);
            d.at(t, g.altitude_m, &c_bn)
        });
        self.eom.evaluate(y, c, self.dt_k, air.as_ref())
    }
}

impl SixDofModel for EarthModel<'_> {
    type Sample = EarthSample;
    fn derivative(&self, t: f64, y: &State, c: &Controls) -> Result<State, EomError> {
        let mut d = self.evaluate(t, y, c)?.y_dot;
        // Norm-stabilised quaternion kinematics with the rates relative to the Earth.
        let q = Vector4::new(y[Q], y[Q + 1], y[Q + 2], y[Q + 3]);
        let w_be = local_rates_earth(&self.eom.earth, y);
        let qd = quat_dot_stabilised(&q, &w_be, QUAT_NORM_GAIN_PER_S);
        for k in 0..4 {
            d[Q + k] = qd[k];
        }
        Ok(d)
    }
    fn sample(&self, t: f64, y: &State, c: &Controls) -> Result<EarthSample, EomError> {
        let ev = self.evaluate(t, y, c)?;
        let l = local_view_at(&self.eom.earth, y, ev.geodetic);
        let r = Vector3::new(y[R], y[R + 1], y[R + 2]);
        let ne = self.c_ne0 * (r - self.r0);
        let mut x = State::zeros();
        for k in 0..3 {
            x[k] = l.velocity_body_m_s[k];
            x[3 + k] = l.rates_inertial_rad_s[k];
        }
        for k in 0..4 {
            x[6 + k] = l.quat_ned_body[k];
        }
        x[10] = ne.x;
        x[11] = ne.y;
        x[12] = -l.geodetic.altitude_m;
        let atm = ev.atmosphere;
        let (v_air, alpha, beta) = ev.air.map_or((0.0, 0.0, 0.0), |a| {
            (a.airspeed_m_s, a.alpha_rad, a.beta_rad)
        });
        let six = SixDofSample {
            t_s: t,
            x,
            euler_rad: l.euler_ned_rad,
            airspeed_m_s: v_air,
            alpha_rad: alpha,
            beta_rad: beta,
            altitude_m: l.geodetic.altitude_m,
            moment_body_n_m: ev.aero.moment_body_n_m + ev.thrust_moment_body_n_m,
            controls: *c,
        };
        Ok(EarthSample {
            six,
            geodetic: l.geodetic,
            velocity_ned_m_s: l.velocity_ned_m_s,
            rates_earth_rad_s: l.rates_earth_rad_s,
            position_ecef_m: r,
            density_kg_m3: atm.density_kg_m3,
            pressure_pa: atm.pressure_pa,
            temperature_k: atm.temperature_k,
            speed_of_sound_m_s: atm.speed_of_sound_m_s,
            mach: v_air / atm.speed_of_sound_m_s,
            dynamic_pressure_pa: 0.5 * atm.density_kg_m3 * v_air * v_air,
            gravitation_m_s2: ev.gravitation_ecef_m_s2.norm(),
        })
    }
    fn altitude_m(&self, y: &State) -> f64 {
        self.eom
            .earth
            .geodetic_from_ecef(&Vector3::new(y[R], y[R + 1], y[R + 2]))
            .altitude_m
    }
    fn disturbance(&self) -> Option<&Disturbance> {
        self.disturbance
    }
}

/// Body rates relative to the Earth of state y: ω − C_be Ω.
fn local_rates_earth(earth: &Earth, y: &EcefState) -> Vector3<f64> {
    let q = Vector4::new(y[Q], y[Q + 1], y[Q + 2], y[Q + 3]);
    let w = Vector3::new(y[W], y[W + 1], y[W + 2]);
    w - crate::physics::rigid_body::dcm_body_from_ned(&q) * earth.omega_ecef_rad_s()
}

/// Integrate a round-Earth 6-DOF run; `on_sample` sees t = 0, dt, 2dt, … and the end (the
/// duration or ground contact at geodetic altitude 0), once each.
pub fn simulate_earth(
    eom: &EcefEom,
    cfg: &EarthFlightConfig,
    on_sample: &mut dyn FnMut(&EarthSample),
) -> Result<SixDofResult, OrientError> {
    let i = &cfg.initial;
    let finite = [
        i.position.latitude_rad,
        i.position.longitude_rad,
        i.position.altitude_m,
    ]
    .iter()
    .chain(i.velocity_ned_m_s.iter())
    .chain(i.euler_ned_rad.iter())
    .chain(i.rates_body_rad_s.iter())
    .all(|v| v.is_finite());
    if !finite {
        return Err(OrientError::Input(
            "the initial position, velocity, attitude and rates must be finite".into(),
        ));
    }
    if i.position.latitude_rad.abs() > std::f64::consts::FRAC_PI_2 {
        return Err(OrientError::Input(format!(
            "latitude {} deg is outside [−90, 90] deg",
            i.position.latitude_rad.to_degrees()
        )));
    }
    let x0 = ecef_state(&eom.earth, i);
    let model = EarthModel {
        eom,
        dt_k: cfg.temperature_offset_k,
        disturbance: cfg.disturbance.as_ref(),
        r0: Vector3::new(x0[R], x0[R + 1], x0[R + 2]),
        c_ne0: c_ned_from_ecef(i.position.latitude_rad, i.position.longitude_rad),
    };
    let run = RunSettings {
        x0,
        controls: cfg.controls,
        schedule: cfg.schedule.as_ref(),
        duration_s: cfg.duration_s,
        output_dt_s: cfg.output_dt_s,
        tolerances: cfg.tolerances,
    };
    fly(&model, &run, on_sample)
}

/// The initial condition of a round-Earth run that starts from a flat-Earth state (a trim):
/// the same air-relative body velocity, attitude (relative to local NED, heading turned by
/// `heading_rad`) and rates, now relative to the Earth, at `position`.
pub fn initial_from_flat(x: &State, position: Geodetic, heading_rad: f64) -> EcefInitial {
    use crate::physics::rigid_body::{dcm_body_from_ned, euler321_from_quat};
    let q = Vector4::new(x[6], x[7], x[8], x[9]);
    let (phi, theta, psi) = euler321_from_quat(&q);
    let euler = Vector3::new(phi, theta, psi + heading_rad);
    let q2 = crate::physics::rigid_body::quat_from_euler321(euler.x, euler.y, euler.z);
    let vb = Vector3::new(x[0], x[1], x[2]);
    EcefInitial {
        position,
        velocity_ned_m_s: dcm_body_from_ned(&q2).transpose() * vb,
        euler_ned_rad: euler,
        rates_body_rad_s: Vector3::new(x[3], x[4], x[5]),
        rates_relative_to: RateFrame::Earth,
    }
}

/// Build the round-Earth equations of an aircraft's `Eom` on `earth`.
pub fn earth_eom(eom: &Eom, earth: Earth) -> Result<EcefEom, OrientError> {
    EcefEom::new(eom.clone(), earth).map_err(|e| OrientError::Input(e.to_string()))
}

/// A wings-level, unaccelerated trim on the round, rotating Earth: the request.
#[derive(Clone, Debug)]
pub struct EarthTrimRequest {
    pub position: Geodetic,
    /// Airspeed (true), m/s; the Earth-relative velocity adds the wind at the start.
    pub airspeed_m_s: f64,
    /// True heading, which is also the course in still air, rad.
    pub heading_rad: f64,
    /// The flat-Earth trim the solution starts from: [α, δe, throttle] and the other
    /// controls (held).
    pub guess_alpha_rad: f64,
    pub guess_controls: Controls,
    pub temperature_offset_k: f64,
    /// The steady wind: the trim is relative to the air, the Earth-relative velocity adds
    /// the wind at the start (turbulence and gusts are perturbations of the trimmed flight,
    /// not part of it).
    pub wind: Option<crate::physics::wind::WindProfile>,
    /// `true`: the body starts at rest in the local NED frame (its rates relative to the
    /// Earth are the transport rate, so it stays level as it flies); `false`: at rest
    /// relative to the Earth (zero Earth-relative rates — the NESC check-cases' initial
    /// condition, as their tools' first rows show), so the attitude drifts relative to the
    /// turning local frame.
    pub follow_local_level: bool,
}

/// A round-Earth trim: the initial condition and the controls.
#[derive(Clone, Copy, Debug)]
pub struct EarthTrim {
    pub initial: EcefInitial,
    pub controls: Controls,
    pub alpha_rad: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Final residual [V̇ (m/s²), v̇_down (m/s²), q̇ (rad/s²)].
    pub residual: [f64; 3],
}

/// Transport rate of the local NED frame relative to the Earth, NED axes, rad/s
/// (Titterton & Weston, *Strapdown Inertial Navigation Technology*, 2nd ed., eq. 3.52):
/// ρ = (v_E/(R_N + h), −v_N/(R_M + h), −v_E tan φ/(R_N + h)), with the prime-vertical radius
/// R_N = a/√(1 − e² sin²φ) and the meridian radius R_M = a(1 − e²)/(1 − e² sin²φ)^{3/2}.
pub fn transport_rate_ned(earth: &Earth, g: &Geodetic, v_ned: &Vector3<f64>) -> Vector3<f64> {
    let e2 = earth.eccentricity_squared();
    let s = g.latitude_rad.sin();
    let d = 1.0 - e2 * s * s;
    let rn = earth.equatorial_radius_m / d.sqrt() + g.altitude_m;
    let rm = earth.equatorial_radius_m * (1.0 - e2) / (d * d.sqrt()) + g.altitude_m;
    Vector3::new(
        v_ned.y / rn,
        -v_ned.x / rm,
        -v_ned.y * g.latitude_rad.tan() / rn,
    )
}

impl EarthTrimRequest {
    /// The initial condition of pitch attitude θ = α (γ = 0, wings level) at this request,
    /// with the rates of [`EarthTrimRequest::follow_local_level`].
    fn initial(&self, earth: &Earth, alpha_rad: f64) -> EcefInitial {
        use crate::physics::rigid_body::{dcm_body_from_ned, quat_from_euler321};
        let euler = Vector3::new(0.0, alpha_rad, self.heading_rad);
        let c_bn = dcm_body_from_ned(&quat_from_euler321(euler.x, euler.y, euler.z));
        let (sa, ca) = alpha_rad.sin_cos();
        let air_body = Vector3::new(ca, 0.0, sa) * self.airspeed_m_s;
        let wind_ned = self.wind.as_ref().map_or(Vector3::zeros(), |w| {
            w.wind_ned_m_s(self.position.altitude_m)
        });
        let v_ned = c_bn.transpose() * air_body + wind_ned;
        EcefInitial {
            position: self.position,
            velocity_ned_m_s: v_ned,
            euler_ned_rad: euler,
            rates_body_rad_s: if self.follow_local_level {
                c_bn * transport_rate_ned(earth, &self.position, &v_ned)
            } else {
                Vector3::zeros()
            },
            rates_relative_to: RateFrame::Earth,
        }
    }
}

/// Trim wings-level, unaccelerated flight on `eom`'s round Earth: find α (= θ), δe and the
/// throttle that zero the rate of the Earth-relative speed, the vertical acceleration in
/// local NED (d v_NED/dt = C_ne v̇_ECEF − ρ × v_NED, ρ the transport rate) and the pitch
/// acceleration, by Newton's method with a finite-difference Jacobian from the flat-Earth
/// trim (at most 30 iterations; converged when every residual is below 1e-9 in SI units).
/// The lateral balance is not trimmed (as NESC's README trims cases 11–12).
pub fn trim_earth(eom: &EcefEom, req: &EarthTrimRequest) -> Result<EarthTrim, OrientError> {
    let residual = |z: &[f64; 3]| -> Result<[f64; 3], OrientError> {
        let init = req.initial(&eom.earth, z[0]);
        let y = ecef_state(&eom.earth, &init);
        let mut c = req.guess_controls;
        c.elevator_rad = z[1];
        c.throttle = z[2];
        let air = req.wind.as_ref().map(|w| {
            let (c_bn, g) = eom.local_attitude(&y);
            crate::physics::turbulence::AirDisturbance {
                velocity_body_m_s: c_bn * w.wind_ned_m_s(g.altitude_m),
                rates_body_rad_s: Vector3::zeros(),
            }
        });
        let ev = eom
            .evaluate(&y, &c, req.temperature_offset_k, air.as_ref())
            .map_err(|e| OrientError::Numerical6(format!("round-Earth trim: {e}")))?;
        let g = &req.position;
        let c_ne = c_ned_from_ecef(g.latitude_rad, g.longitude_rad);
        let v = init.velocity_ned_m_s;
        let a_ecef = Vector3::new(ev.y_dot[V], ev.y_dot[V + 1], ev.y_dot[V + 2]);
        let a_ned = c_ne * a_ecef - transport_rate_ned(&eom.earth, g, &v).cross(&v);
        Ok([v.dot(&a_ned) / v.norm(), a_ned.z, ev.y_dot[W + 1]])
    };
    if !(req.airspeed_m_s.is_finite() && req.airspeed_m_s > 0.0) {
        return Err(OrientError::Input(format!(
            "round-Earth trim: the airspeed must be positive (got {} m/s)",
            req.airspeed_m_s
        )));
    }
    let mut z = [
        req.guess_alpha_rad,
        req.guess_controls.elevator_rad,
        req.guess_controls.throttle,
    ];
    const STEPS: [f64; 3] = [1e-7, 1e-7, 1e-7];
    const MAX_ITER: usize = 30;
    for it in 0..MAX_ITER {
        let r0 = residual(&z)?;
        if r0.iter().all(|r| r.abs() < 1e-9) {
            let mut c = req.guess_controls;
            c.elevator_rad = z[1];
            c.throttle = z[2];
            return Ok(EarthTrim {
                initial: req.initial(&eom.earth, z[0]),
                controls: c,
                alpha_rad: z[0],
                iterations: it,
                residual: r0,
            });
        }
        let mut jac = Matrix3::zeros();
        for k in 0..3 {
            let mut zk = z;
            zk[k] += STEPS[k];
            let rk = residual(&zk)?;
            for i in 0..3 {
                jac[(i, k)] = (rk[i] - r0[i]) / STEPS[k];
            }
        }
        let dz = jac
            .lu()
            .solve(&-Vector3::from(r0))
            .ok_or_else(|| {
                OrientError::Numerical6(
                    "round-Earth trim: singular Jacobian (α, δe and the throttle do not control the speed, climb and pitch)".into(),
                )
            })?;
        for k in 0..3 {
            z[k] += dz[k];
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(OrientError::Numerical6(
                "round-Earth trim: the Newton iteration diverged".into(),
            ));
        }
    }
    Err(OrientError::Numerical6(format!(
        "round-Earth trim: no convergence in {MAX_ITER} Newton iterations (last α {} deg, δe {} deg, throttle {})",
        z[0].to_degrees(),
        z[1].to_degrees(),
        z[2]
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::trim::{TrimCondition, TrimRequest, Trimmer};

    /// On a sphere the transport rate of a northward flight is V/(R + h) about −east, and of
    /// an eastward one V/(R + h) about north with −V tan φ/(R + h) about down.
    #[test]
    fn transport_rate_on_a_sphere() {
        let e = Earth::SPHERE;
        let g = Geodetic {
            latitude_rad: 0.5,
            longitude_rad: 0.0,
            altitude_m: 1000.0,
        };
        let r = e.equatorial_radius_m + 1000.0;
        let n = transport_rate_ned(&e, &g, &Vector3::new(100.0, 0.0, 0.0));
        assert!((n - Vector3::new(0.0, -100.0 / r, 0.0)).norm() < 1e-18);
        let n = transport_rate_ned(&e, &g, &Vector3::new(0.0, 100.0, 0.0));
        let want = Vector3::new(100.0 / r, 0.0, -100.0 * 0.5f64.tan() / r);
        assert!((n - want).norm() < 1e-18);
    }

    /// The 747 trimmed on rotating WGS-84 (45° N, heading 45°) converges, and its flight
    /// then holds speed and altitude: over 20 s the altitude moves by less than 0.05 m and
    /// the airspeed by less than 1e-3 m/s (a trimmed flight; the tolerance is far above the
    /// integration error at rtol 1e-10 and far below a phugoid's metres).
    #[test]
    fn round_earth_trim_holds_the_747_level() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft/b747.toml");
        let ac = crate::input::vehicle::load_aircraft(&path).unwrap();
        let cond = TrimCondition {
            request: TrimRequest::Level,
            airspeed_m_s: 235.9,
            altitude_m: ac.condition.altitude_m,
            temperature_offset_k: 0.0,
        };
        let flat = Trimmer::new(&ac).unwrap().trim(&cond, None).unwrap();
        let eom = earth_eom(&Eom::new(&ac).unwrap(), Earth::WGS84).unwrap();
        let req = EarthTrimRequest {
            position: Geodetic {
                latitude_rad: 45f64.to_radians(),
                longitude_rad: 0.0,
                altitude_m: -flat.state[12],
            },
            airspeed_m_s: cond.airspeed_m_s,
            heading_rad: 45f64.to_radians(),
            guess_alpha_rad: flat.alpha_rad,
            guess_controls: flat.controls,
            temperature_offset_k: 0.0,
            wind: None,
            follow_local_level: true,
        };
        let t = trim_earth(&eom, &req).unwrap();
        assert!(t.iterations < 10 && t.residual.iter().all(|r| r.abs() < 1e-9));
        assert!(
            (t.alpha_rad - flat.alpha_rad).abs() > 1e-6,
            "the relief changes α"
        );
        let cfg = EarthFlightConfig {
            initial: t.initial,
            controls: t.controls,
            schedule: None,
            temperature_offset_k: 0.0,
            duration_s: 20.0,
            output_dt_s: 1.0,
            tolerances: Tolerances {
                rtol: 1e-10,
                atol: 1e-10,
                ..Default::default()
            },
            disturbance: None,
        };
        let (mut h, mut v) = (Vec::new(), Vec::new());
        simulate_earth(&eom, &cfg, &mut |s| {
            h.push(s.geodetic.altitude_m);
            v.push(s.six.airspeed_m_s);
        })
        .unwrap();
        let span = |x: &[f64]| {
            x.iter().cloned().fold(f64::MIN, f64::max) - x.iter().cloned().fold(f64::MAX, f64::min)
        };
        assert!(span(&h) < 0.05, "altitude span {} m", span(&h));
        assert!(span(&v) < 1e-3, "airspeed span {} m/s", span(&v));
    }
}
