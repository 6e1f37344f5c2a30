//! Rotational dynamics of a rigid body under prescribed body torques: the FD Lab4 study's
//! J ω̇ = τ − ω × Jω, with quaternion attitude, integrated by Dormand–Prince 5(4).
//!
//! State x = [p q r q0 q1 q2 q3] (rad/s; unit quaternion, see `physics::rigid_body`).
//! A torque table is integrated phase by phase between its breakpoints, so a step change
//! (or the kink of a linear table) never falls inside a step; all phases share one output
//! grid t = 0, dt, 2dt, …

use crate::integrate::{dopri5, IntegrateError, Output, SVector, Stats, Tolerances};
use crate::physics::rigid_body::{
    angular_momentum_inertial, euler321_from_quat, kinetic_energy_j, near_gimbal_lock,
    quat_from_euler321, rotational_rhs, validate_inertia,
};
use nalgebra::{Matrix3, Vector3, Vector4};

/// Interpolation of a torque table between its rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TorqueInterp {
    /// Linear between rows.
    #[default]
    Linear,
    /// Each row's value holds until the next row (zero-order hold).
    Step,
}

/// Body torques (L, M, N) against time; held at the first/last row outside the table.
#[derive(Clone, Debug)]
pub struct TorqueTable {
    t_s: Vec<f64>,
    torque_n_m: Vec<Vector3<f64>>,
    interp: TorqueInterp,
}

impl TorqueTable {
    /// Rows must have strictly increasing finite times and finite torques; at least one.
    pub fn new(
        t_s: Vec<f64>,
        torque_n_m: Vec<Vector3<f64>>,
        interp: TorqueInterp,
    ) -> Result<TorqueTable, String> {
        if t_s.is_empty() || t_s.len() != torque_n_m.len() {
            return Err("a torque table needs at least one row of t, L, M, N".into());
        }
        for (i, t) in t_s.iter().enumerate() {
            if !t.is_finite() || !torque_n_m[i].iter().all(|v| v.is_finite()) {
                return Err(format!("row {}: non-finite value", i + 1));
            }
            if i > 0 && *t <= t_s[i - 1] {
                return Err(format!(
                    "row {}: time {t} s is not after the previous row's {} s (times must increase strictly)",
                    i + 1,
                    t_s[i - 1]
                ));
            }
        }
        Ok(TorqueTable {
            t_s,
            torque_n_m,
            interp,
        })
    }

    /// Index of the segment [t_k, t_{k+1}) holding t (0 before the table, n−1 after).
    fn segment(&self, t: f64) -> usize {
        self.t_s.partition_point(|&ti| ti <= t).saturating_sub(1)
    }

    /// Torque at t (right-continuous at the rows of a step table).
    pub fn eval(&self, t: f64) -> Vector3<f64> {
        self.eval_in_segment(self.segment(t), t)
    }

    /// Torque at t using the law of segment k (so that a phase [t_k, t_{k+1}] sees one
    /// smooth function, its end included).
    fn eval_in_segment(&self, k: usize, t: f64) -> Vector3<f64> {
        let n = self.t_s.len();
        if k + 1 >= n {
            return self.torque_n_m[n - 1]; // after the last row (or a one-row table)
        }
        if t < self.t_s[0] {
            return self.torque_n_m[0]; // before the first row
        }
        match self.interp {
            TorqueInterp::Step => self.torque_n_m[k],
            TorqueInterp::Linear => {
                let (t0, t1) = (self.t_s[k], self.t_s[k + 1]);
                let s = (t - t0) / (t1 - t0);
                self.torque_n_m[k] * (1.0 - s) + self.torque_n_m[k + 1] * s
            }
        }
    }

    pub fn times_s(&self) -> &[f64] {
        &self.t_s
    }
    pub fn interp(&self) -> TorqueInterp {
        self.interp
    }
}

/// What drives the body.
#[derive(Clone, Debug)]
pub enum TorqueSchedule {
    /// Constant body torque (L, M, N), N·m.
    Constant(Vector3<f64>),
    /// A table of torques against time.
    Table(TorqueTable),
    /// Aerodynamic moments at a fixed α, β, airspeed and density with fixed control
    /// deflections, evaluated at the current body rates (so the rate damping acts).
    Aero(Box<AeroMoments>),
}

/// The study's part 2: aerodynamic moments from the vehicle's aerodynamic model at a
/// fixed air-relative state; only p, q, r follow the integration.
#[derive(Clone, Debug)]
pub struct AeroMoments {
    pub model: crate::physics::aero::AeroModel,
    /// α, β, V, ρ, … (its rates are replaced by the current ω; α̇ = 0).
    pub air: crate::physics::aero::AirState,
    pub controls: crate::physics::aero::Controls,
}

impl AeroMoments {
    /// Aerodynamic force and moment at body rates ω (polars clamped at their tables).
    pub fn forces(
        &self,
        omega: &Vector3<f64>,
    ) -> Result<crate::physics::aero::AeroForces, crate::physics::aero::AeroError> {
        let mut air = self.air;
        air.p_rad_s = omega.x;
        air.q_rad_s = omega.y;
        air.r_rad_s = omega.z;
        air.alpha_dot_rad_s = 0.0;
        self.model
            .forces(&air, &self.controls, crate::model::polar::OutOfRange::Clamp)
    }
}

impl AeroMoments {
    /// As [`AeroMoments::forces`], reporting each part (surface half, single surface, body)
    /// from within the one evaluation: the surface-by-surface moment balance.
    pub fn forces_by_part(
        &self,
        omega: &Vector3<f64>,
        on_part: &mut dyn FnMut(&crate::physics::aero::PartContribution),
    ) -> Result<crate::physics::aero::AeroForces, crate::physics::aero::AeroError> {
        let air = self.air_at(omega);
        self.model.forces_by_part(
            &air,
            &self.controls,
            crate::model::polar::OutOfRange::Clamp,
            on_part,
        )
    }

    /// The fixed air state with body rates ω (α̇ = 0).
    pub fn air_at(&self, omega: &Vector3<f64>) -> crate::physics::aero::AirState {
        let mut air = self.air;
        air.p_rad_s = omega.x;
        air.q_rad_s = omega.y;
        air.r_rad_s = omega.z;
        air.alpha_dot_rad_s = 0.0;
        air
    }
}

impl TorqueSchedule {
    /// The torque at time t and body rates ω (ω matters for `Aero` only); NaN if the
    /// aerodynamic model fails there.
    pub fn eval_at(&self, t: f64, omega: &Vector3<f64>) -> Vector3<f64> {
        match self {
            TorqueSchedule::Constant(v) => *v,
            TorqueSchedule::Table(tab) => tab.eval(t),
            TorqueSchedule::Aero(a) => a
                .forces(omega)
                .map_or(Vector3::repeat(f64::NAN), |f| f.moment_body_n_m),
        }
    }
    /// The torque at time t for the prescribed schedules (at rest for `Aero`).
    pub fn eval(&self, t: f64) -> Vector3<f64> {
        self.eval_at(t, &Vector3::zeros())
    }
}

/// A validated rotational run.
#[derive(Clone, Debug)]
pub struct OrientConfig {
    /// Inertia tensor about the CG, body axes, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
    /// Initial body rates (p, q, r), rad/s.
    pub rates_rad_s: Vector3<f64>,
    /// Initial 3-2-1 attitude (φ, θ, ψ), rad.
    pub attitude_rad: Vector3<f64>,
    pub torque: TorqueSchedule,
    /// Simulated time, s (> 0).
    pub duration_s: f64,
    /// Output interval, s (> 0).
    pub output_dt_s: f64,
    pub tolerances: Tolerances,
}

/// The state at one output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    /// Body rates (p, q, r), rad/s.
    pub rates_rad_s: Vector3<f64>,
    /// 3-2-1 Euler angles (φ, θ, ψ), rad.
    pub euler_rad: Vector3<f64>,
    /// Unit attitude quaternion (normalised for output).
    pub quaternion: Vector4<f64>,
    /// Applied body torque (L, M, N), N·m.
    pub torque_n_m: Vector3<f64>,
    /// Rotational kinetic energy ½ωᵀJω, J.
    pub kinetic_energy_j: f64,
    /// Angular momentum in NED axes, kg·m²/s.
    pub h_inertial_kg_m2_s: Vector3<f64>,
}

/// Minimum and maximum of one output quantity over the samples, with their times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extreme {
    pub min: f64,
    pub t_min_s: f64,
    pub max: f64,
    pub t_max_s: f64,
}

impl Extreme {
    fn new(v: f64, t: f64) -> Extreme {
        Extreme {
            min: v,
            t_min_s: t,
            max: v,
            t_max_s: t,
        }
    }
    fn update(&mut self, v: f64, t: f64) {
        if v < self.min {
            self.min = v;
            self.t_min_s = t;
        }
        if v > self.max {
            self.max = v;
            self.t_max_s = t;
        }
    }
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct OrientResult {
    pub initial: Sample,
    pub last: Sample,
    /// Extremes over the output samples of p, q, r (rad/s) and φ, θ, ψ (rad).
    pub extremes: [Extreme; 6],
    /// max |T(t) − T(0)| / T(0) over the samples; `None` when T(0) = 0 (from rest).
    /// A conservation check only when no torque acts.
    pub energy_drift_rel: Option<f64>,
    /// max |H(t) − H(0)| / |H(0)| (NED vector) over the samples; `None` when H(0) = 0.
    pub momentum_drift_rel: Option<f64>,
    /// max | |q| − 1 | of the integrated quaternion before output normalisation.
    pub quaternion_norm_error: f64,
    /// First output time with |θ| within 1° of 90°, and the number of such samples.
    pub gimbal_lock: Option<(f64, usize)>,
    pub samples: usize,
    pub stats: Stats,
    pub phases: usize,
}

impl OrientResult {
    /// Human-readable warnings (gimbal lock) for the summary.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if let Some((t, n)) = self.gimbal_lock {
            w.push(format!(
                "|theta| came within 1 deg of 90 deg (gimbal lock of the 3-2-1 Euler angles) first at t = {t:.3} s, at {n} output sample(s); phi and psi are ill-defined there (the quaternion is not affected)"
            ));
        }
        w
    }
}

/// Why a run failed.
#[derive(thiserror::Error, Debug)]
pub enum OrientError {
    #[error("{0}")]
    Input(String),
    #[error("integration failed: {0}")]
    Numerical(#[from] IntegrateError),
    /// The 6-DOF model failed during the run (atmosphere left, non-finite…).
    #[error("6-DOF flight failed: {0}")]
    Numerical6(String),
}

/// Build the sample at time t from the raw state.
fn sample(j: &Matrix3<f64>, t: f64, x: &SVector<f64, 7>, torque: Vector3<f64>) -> Sample {
    let w = Vector3::new(x[0], x[1], x[2]);
    let q_raw = Vector4::new(x[3], x[4], x[5], x[6]);
    let q = q_raw / q_raw.norm();
    let (phi, theta, psi) = euler321_from_quat(&q);
    Sample {
        t_s: t,
        rates_rad_s: w,
        euler_rad: Vector3::new(phi, theta, psi),
        quaternion: q,
        torque_n_m: torque,
        kinetic_energy_j: kinetic_energy_j(j, &w),
        h_inertial_kg_m2_s: angular_momentum_inertial(j, &q, &w),
    }
}

/// Integrate the run; `on_sample` sees every output sample in time order (t = 0, dt, …,
/// and the final time).
pub fn simulate(
    cfg: &OrientConfig,
    on_sample: &mut dyn FnMut(&Sample),
) -> Result<OrientResult, OrientError> {
    let j = cfg.inertia_kg_m2;
    validate_inertia(&j).map_err(OrientError::Input)?;
    let j_inv = j
        .try_inverse()
        .ok_or_else(|| OrientError::Input("the inertia tensor is singular".into()))?;
    if !(cfg.duration_s.is_finite() && cfg.duration_s > 0.0) {
        return Err(OrientError::Input(format!(
            "the duration must be positive and finite (got {} s)",
            cfg.duration_s
        )));
    }
    if !(cfg.output_dt_s.is_finite() && cfg.output_dt_s > 0.0) {
        return Err(OrientError::Input(format!(
            "the output interval must be positive and finite (got {} s)",
            cfg.output_dt_s
        )));
    }
    if !cfg
        .rates_rad_s
        .iter()
        .chain(cfg.attitude_rad.iter())
        .all(|v| v.is_finite())
    {
        return Err(OrientError::Input(
            "initial rates and attitude must be finite".into(),
        ));
    }
    let q0 = quat_from_euler321(cfg.attitude_rad.x, cfg.attitude_rad.y, cfg.attitude_rad.z);
    let w0 = cfg.rates_rad_s;
    let mut x = SVector::<f64, 7>::from([w0.x, w0.y, w0.z, q0[0], q0[1], q0[2], q0[3]]);

    // Phase boundaries: the table rows strictly inside (0, duration).
    let mut bounds = vec![0.0];
    if let TorqueSchedule::Table(tab) = &cfg.torque {
        bounds.extend(
            tab.times_s()
                .iter()
                .copied()
                .filter(|&t| t > 0.0 && t < cfg.duration_s),
        );
    }
    bounds.push(cfg.duration_s);

    let initial = sample(&j, 0.0, &x, cfg.torque.eval_at(0.0, &w0));
    if !initial.torque_n_m.iter().all(|v| v.is_finite()) {
        if let TorqueSchedule::Aero(a) = &cfg.torque {
            if let Err(e) = a.forces(&w0) {
                return Err(OrientError::Input(format!("aerodynamic moments: {e}")));
            }
        }
        return Err(OrientError::Input(
            "the initial torque is not finite".into(),
        ));
    }
    let mut acc = Accumulator::new(&initial);
    on_sample(&initial);

    let mut stats = Stats::default();
    for (p, w) in bounds.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        // The torque law of this phase (one smooth function on [a, b], its end included).
        let seg = match &cfg.torque {
            TorqueSchedule::Table(tab) => tab.segment(0.5 * (a + b)),
            _ => 0,
        };
        let torque_at = |t: f64, w: &Vector3<f64>| match &cfg.torque {
            TorqueSchedule::Table(tab) => tab.eval_in_segment(seg, t),
            other => other.eval_at(t, w),
        };
        let mut rhs = |t: f64, y: &SVector<f64, 7>| {
            rotational_rhs(
                &j,
                &j_inv,
                y,
                &torque_at(t, &Vector3::new(y[0], y[1], y[2])),
            )
        };
        let last_phase = p + 2 == bounds.len();
        let sol = dopri5(
            &mut rhs,
            a,
            x,
            b,
            &cfg.tolerances,
            &mut [],
            Output::Grid {
                origin: 0.0,
                dt: cfg.output_dt_s,
            },
            &mut |t, y| {
                let s = sample(
                    &j,
                    t,
                    y,
                    cfg.torque.eval_at(t, &Vector3::new(y[0], y[1], y[2])),
                );
                acc.add(&s, y);
                on_sample(&s);
            },
        )?;
        stats.accepted += sol.stats.accepted;
        stats.rejected += sol.stats.rejected;
        stats.rhs_evals += sol.stats.rhs_evals;
        x = sol.y;
        if last_phase && acc.last.t_s != cfg.duration_s {
            // The end is off the output grid: emit it too.
            let w = Vector3::new(x[0], x[1], x[2]);
            let s = sample(
                &j,
                cfg.duration_s,
                &x,
                cfg.torque.eval_at(cfg.duration_s, &w),
            );
            acc.add(&s, &x);
            on_sample(&s);
        }
    }
    if !x.iter().all(|v| v.is_finite()) {
        return Err(OrientError::Numerical(IntegrateError::NonFinite {
            t: cfg.duration_s,
        }));
    }
    let t0 = initial.kinetic_energy_j;
    let h0 = initial.h_inertial_kg_m2_s.norm();
    Ok(OrientResult {
        initial,
        last: acc.last,
        extremes: acc.extremes,
        energy_drift_rel: (t0 > 0.0).then(|| acc.max_energy_dev / t0),
        momentum_drift_rel: (h0 > 0.0).then(|| acc.max_h_dev / h0),
        quaternion_norm_error: acc.max_qnorm_err,
        gimbal_lock: acc.gimbal_first.map(|t| (t, acc.gimbal_count)),
        samples: acc.count,
        stats,
        phases: bounds.len() - 1,
    })
}

/// Running summary over the samples.
struct Accumulator {
    first: Sample,
    last: Sample,
    extremes: [Extreme; 6],
    max_energy_dev: f64,
    max_h_dev: f64,
    max_qnorm_err: f64,
    gimbal_first: Option<f64>,
    gimbal_count: usize,
    count: usize,
}

impl Accumulator {
    fn new(s: &Sample) -> Accumulator {
        let v = values(s);
        let mut a = Accumulator {
            first: *s,
            last: *s,
            extremes: v.map(|x| Extreme::new(x, s.t_s)),
            max_energy_dev: 0.0,
            max_h_dev: 0.0,
            max_qnorm_err: 0.0,
            gimbal_first: None,
            gimbal_count: 0,
            count: 1,
        };
        a.check_gimbal(s);
        a
    }
    fn check_gimbal(&mut self, s: &Sample) {
        if near_gimbal_lock(s.euler_rad.y) {
            self.gimbal_first.get_or_insert(s.t_s);
            self.gimbal_count += 1;
        }
    }
    fn add(&mut self, s: &Sample, y: &SVector<f64, 7>) {
        for (e, v) in self.extremes.iter_mut().zip(values(s)) {
            e.update(v, s.t_s);
        }
        self.max_energy_dev = self
            .max_energy_dev
            .max((s.kinetic_energy_j - self.first.kinetic_energy_j).abs());
        self.max_h_dev = self
            .max_h_dev
            .max((s.h_inertial_kg_m2_s - self.first.h_inertial_kg_m2_s).norm());
        let qn = Vector4::new(y[3], y[4], y[5], y[6]).norm();
        self.max_qnorm_err = self.max_qnorm_err.max((qn - 1.0).abs());
        self.check_gimbal(s);
        self.last = *s;
        self.count += 1;
    }
}

fn values(s: &Sample) -> [f64; 6] {
    [
        s.rates_rad_s.x,
        s.rates_rad_s.y,
        s.rates_rad_s.z,
        s.euler_rad.x,
        s.euler_rad.y,
        s.euler_rad.z,
    ]
}

// ---------------------------------------------------------------------------------------
// Full 6-DOF flight (flat Earth, NED, quaternion): the equations of `physics::eom`.

use crate::integrate::{Direction, Event};
use crate::physics::aero::Controls;
use crate::physics::eom::{Eom, EomError, State, N_STATE};
use crate::physics::rigid_body::{quat_dot_stabilised, QUAT_NORM_GAIN_PER_S};
use crate::physics::turbulence::{AirDisturbance, Disturbance};

/// Control deflections against time for a 6-DOF run: linear between rows, held before the
/// first row and after the last. Two consecutive rows may share a time: the controls then
/// step there (right-continuous: the second row applies from that time on).
#[derive(Clone, Debug)]
pub struct ControlSchedule {
    t_s: Vec<f64>,
    controls: Vec<Controls>,
}

impl ControlSchedule {
    /// At least one row; finite values; times non-decreasing, at most two rows per time.
    /// An error names the 0-based row it concerns.
    pub fn new(t_s: Vec<f64>, controls: Vec<Controls>) -> Result<ControlSchedule, (usize, String)> {
        if t_s.is_empty() || t_s.len() != controls.len() {
            return Err((0, "a control schedule needs at least one row".into()));
        }
        for (i, t) in t_s.iter().enumerate() {
            let c = &controls[i];
            let vals = [
                c.elevator_rad,
                c.aileron_rad,
                c.rudder_rad,
                c.throttle,
                c.flap_rad,
            ];
            if !t.is_finite() || !vals.iter().all(|v| v.is_finite()) {
                return Err((i, "non-finite value".into()));
            }
            if !(0.0..=1.0).contains(&c.throttle) {
                return Err((i, format!("throttle {} is outside [0, 1]", c.throttle)));
            }
            if i > 0 && *t < t_s[i - 1] {
                return Err((
                    i,
                    format!(
                        "time {t} s is before the previous row's {} s (times must not decrease)",
                        t_s[i - 1]
                    ),
                ));
            }
            if i > 1 && *t == t_s[i - 1] && *t == t_s[i - 2] {
                return Err((
                    i,
                    format!("a third row at t = {t} s (a step takes two rows)"),
                ));
            }
        }
        Ok(ControlSchedule { t_s, controls })
    }

    pub fn times_s(&self) -> &[f64] {
        &self.t_s
    }
    pub fn rows(&self) -> usize {
        self.t_s.len()
    }

    /// Index k of the row that opens the segment [t_k, t_{k+1}) holding t.
    fn segment(&self, t: f64) -> usize {
        self.t_s.partition_point(|&ti| ti <= t).saturating_sub(1)
    }

    /// The controls at time t (right-continuous at a step).
    pub fn eval(&self, t: f64) -> Controls {
        self.eval_in_segment(self.segment(t), t)
    }

    /// The controls at t by the law of segment k (one smooth function on a phase, its end
    /// included).
    fn eval_in_segment(&self, k: usize, t: f64) -> Controls {
        let n = self.t_s.len();
        if k + 1 >= n {
            return self.controls[n - 1];
        }
        if t <= self.t_s[0] {
            return self.controls[0];
        }
        let (t0, t1) = (self.t_s[k], self.t_s[k + 1]);
        let (a, b) = (&self.controls[k], &self.controls[k + 1]);
        if t1 <= t0 {
            return *b;
        }
        let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let l = |x: f64, y: f64| x + s * (y - x);
        Controls {
            elevator_rad: l(a.elevator_rad, b.elevator_rad),
            aileron_rad: l(a.aileron_rad, b.aileron_rad),
            rudder_rad: l(a.rudder_rad, b.rudder_rad),
            throttle: l(a.throttle, b.throttle),
            flap_rad: l(a.flap_rad, b.flap_rad),
        }
    }
}

/// A validated 6-DOF run from an initial state under fixed controls or a control schedule.
#[derive(Clone, Debug)]
pub struct SixDofConfig {
    /// x = [u v w p q r q0 q1 q2 q3 north east down] (m/s, rad/s, unit quaternion, m).
    pub x0: State,
    /// The controls of the whole run when `schedule` is `None`.
    pub controls: Controls,
    /// Absolute controls against time; replaces `controls` when given. The run is
    /// integrated phase by phase between the schedule's rows, so a kink or step of the
    /// controls never falls inside a step.
    pub schedule: Option<ControlSchedule>,
    /// ISA + dT, K.
    pub temperature_offset_k: f64,
    pub duration_s: f64,
    pub output_dt_s: f64,
    pub tolerances: Tolerances,
}

/// One output sample of a 6-DOF run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SixDofSample {
    pub t_s: f64,
    /// The state (quaternion normalised).
    pub x: State,
    /// 3-2-1 Euler angles (φ, θ, ψ), rad.
    pub euler_rad: Vector3<f64>,
    pub airspeed_m_s: f64,
    pub alpha_rad: f64,
    pub beta_rad: f64,
    /// Geometric altitude −down, m.
    pub altitude_m: f64,
    /// Aerodynamic plus thrust moment about the CG, body axes, N·m.
    pub moment_body_n_m: Vector3<f64>,
    /// The controls applied at this time.
    pub controls: Controls,
}

/// The result of a 6-DOF run.
#[derive(Clone, Debug)]
pub struct SixDofResult {
    pub initial: SixDofSample,
    pub last: SixDofSample,
    /// Extremes over the samples of p, q, r (rad/s) and φ, θ, ψ (rad).
    pub extremes: [Extreme; 6],
    /// Extremes of altitude (m) and airspeed (m/s).
    pub altitude_m: Extreme,
    pub airspeed_m_s: Extreme,
    /// The run ended at ground contact (altitude 0) before the duration.
    pub ground_contact_s: Option<f64>,
    pub gimbal_lock: Option<(f64, usize)>,
    pub samples: usize,
    pub stats: Stats,
    /// Integration phases (1 under fixed controls; split at the schedule's rows).
    pub phases: usize,
}

fn six_sample(
    eom: &Eom,
    t: f64,
    x: &State,
    c: &Controls,
    dt_k: f64,
    air_motion: Option<&AirDisturbance>,
) -> Result<SixDofSample, EomError> {
    let mut x = *x;
    let qn = Vector4::new(x[6], x[7], x[8], x[9]).norm();
    for k in 6..10 {
        x[k] /= qn;
    }
    let ev = match air_motion {
        Some(d) => eom.evaluate_in_air(&x, c, dt_k, d)?,
        None => eom.evaluate(&x, c, dt_k)?,
    };
    let (phi, theta, psi) = euler321_from_quat(&Vector4::new(x[6], x[7], x[8], x[9]));
    Ok(SixDofSample {
        t_s: t,
        x,
        euler_rad: Vector3::new(phi, theta, psi),
        airspeed_m_s: ev.air.airspeed_m_s,
        alpha_rad: ev.air.alpha_rad,
        beta_rad: ev.air.beta_rad,
        altitude_m: -x[12],
        moment_body_n_m: ev.aero.moment_body_n_m + ev.thrust_moment_body_n_m,
        controls: *c,
    })
}

/// Running summary of a 6-DOF run over its samples.
struct SixAcc {
    extremes: [Extreme; 6],
    alt: Extreme,
    tas: Extreme,
    gimbal: Option<(f64, usize)>,
    last: SixDofSample,
    count: usize,
}

impl SixAcc {
    fn vals(s: &SixDofSample) -> [f64; 6] {
        [
            s.x[3],
            s.x[4],
            s.x[5],
            s.euler_rad.x,
            s.euler_rad.y,
            s.euler_rad.z,
        ]
    }
    fn new(s: &SixDofSample) -> SixAcc {
        let mut a = SixAcc {
            extremes: Self::vals(s).map(|x| Extreme::new(x, s.t_s)),
            alt: Extreme::new(s.altitude_m, s.t_s),
            tas: Extreme::new(s.airspeed_m_s, s.t_s),
            gimbal: None,
            last: *s,
            count: 0,
        };
        a.add(s);
        a
    }
    fn add(&mut self, s: &SixDofSample) {
        let t = s.t_s;
        for (e, val) in self.extremes.iter_mut().zip(Self::vals(s)) {
            e.update(val, t);
        }
        self.alt.update(s.altitude_m, t);
        self.tas.update(s.airspeed_m_s, t);
        if near_gimbal_lock(s.euler_rad.y) {
            let g = self.gimbal.get_or_insert((t, 0));
            g.1 += 1;
        }
        self.last = *s;
        self.count += 1;
    }
}

/// What a 6-DOF flight integrates: the flat-Earth equations of `physics::eom` or the
/// round-Earth ones of `physics::eom_ecef`, both 13 states. The phase loop
/// ([`fly`]) is shared.
pub(crate) trait SixDofModel {
    /// The output sample; its flat-compatible part feeds the summary.
    type Sample: AsRef<SixDofSample>;
    /// ẋ at time t under controls c (the quaternion rate norm-stabilised).
    fn derivative(&self, t: f64, x: &State, c: &Controls) -> Result<State, EomError>;
    /// The output sample at time t.
    fn sample(&self, t: f64, x: &State, c: &Controls) -> Result<Self::Sample, EomError>;
    /// Altitude of the ground-contact event, m.
    fn altitude_m(&self, x: &State) -> f64;
    /// The air's motion (turbulence, gusts), if any.
    fn disturbance(&self) -> Option<&Disturbance> {
        None
    }
    /// Times in (0, duration) the integration must stop at: the kinks of the air's motion.
    fn breakpoints(&self, duration_s: f64) -> Vec<f64> {
        self.disturbance()
            .map_or_else(Vec::new, |d| d.breakpoints(duration_s))
    }
}

impl AsRef<SixDofSample> for SixDofSample {
    fn as_ref(&self) -> &SixDofSample {
        self
    }
}

/// The flat-Earth model: `Eom` at ISA + ΔT, optionally in moving air.
struct FlatModel<'a> {
    eom: &'a Eom,
    dt_k: f64,
    disturbance: Option<&'a Disturbance>,
}

impl FlatModel<'_> {
    fn air(&self, t: f64, x: &State) -> Option<AirDisturbance> {
        self.disturbance.map(|d| {
            d.at(
                t,
                -x[12],
                &crate::physics::eom::dcm_body_from_ned(&Vector4::new(x[6], x[7], x[8], x[9])),
            )
        })
    }
}

impl SixDofModel for FlatModel<'_> {
    type Sample = SixDofSample;
    fn derivative(&self, t: f64, x: &State, c: &Controls) -> Result<State, EomError> {
        let mut d = match self.air(t, x) {
            Some(a) => self.eom.evaluate_in_air(x, c, self.dt_k, &a)?.x_dot,
            None => self.eom.derivative(x, c, self.dt_k)?,
        };
        // Norm-stabilised quaternion kinematics (as in the rotational mode).
        let q = Vector4::new(x[6], x[7], x[8], x[9]);
        let w = Vector3::new(x[3], x[4], x[5]);
        let qd = quat_dot_stabilised(&q, &w, QUAT_NORM_GAIN_PER_S);
        for k in 0..4 {
            d[6 + k] = qd[k];
        }
        Ok(d)
    }
    fn sample(&self, t: f64, x: &State, c: &Controls) -> Result<SixDofSample, EomError> {
        six_sample(self.eom, t, x, c, self.dt_k, self.air(t, x).as_ref())
    }
    fn altitude_m(&self, x: &State) -> f64 {
        -x[12]
    }
    fn disturbance(&self) -> Option<&Disturbance> {
        self.disturbance
    }
}

/// The flat-Earth state x turned by `dpsi_rad` about the NED vertical (its heading ψ
/// increased): body velocity and rates unchanged, the attitude's ψ + dψ. Used to fly a
/// level trim (trimmed heading north) on another heading.
pub fn turn_heading(x: &State, dpsi_rad: f64) -> State {
    let (phi, theta, psi) = euler321_from_quat(&Vector4::new(x[6], x[7], x[8], x[9]));
    let q = quat_from_euler321(phi, theta, psi + dpsi_rad);
    let mut y = *x;
    for k in 0..4 {
        y[6 + k] = q[k];
    }
    y
}

/// The time-dependent inputs of a 6-DOF run, common to the flat and round Earths.
pub(crate) struct RunSettings<'a> {
    pub x0: State,
    pub controls: Controls,
    pub schedule: Option<&'a ControlSchedule>,
    pub duration_s: f64,
    pub output_dt_s: f64,
    pub tolerances: Tolerances,
}

/// Integrate the 6-DOF equations of `eom` under fixed controls or a control schedule;
/// stops at ground contact (a terminal event on altitude). `on_sample` sees t = 0, dt,
/// 2dt, … and the end (the duration or the ground contact), once each.
pub fn simulate_six_dof(
    eom: &Eom,
    cfg: &SixDofConfig,
    on_sample: &mut dyn FnMut(&SixDofSample),
) -> Result<SixDofResult, OrientError> {
    simulate_six_dof_in_air(eom, cfg, None, on_sample)
}

/// [`simulate_six_dof`] in moving air: continuous turbulence and/or a discrete gust
/// (`physics::turbulence`); `None` is still air, exactly [`simulate_six_dof`].
pub fn simulate_six_dof_in_air(
    eom: &Eom,
    cfg: &SixDofConfig,
    disturbance: Option<&Disturbance>,
    on_sample: &mut dyn FnMut(&SixDofSample),
) -> Result<SixDofResult, OrientError> {
    let model = FlatModel {
        eom,
        dt_k: cfg.temperature_offset_k,
        disturbance,
    };
    let run = RunSettings {
        x0: cfg.x0,
        controls: cfg.controls,
        schedule: cfg.schedule.as_ref(),
        duration_s: cfg.duration_s,
        output_dt_s: cfg.output_dt_s,
        tolerances: cfg.tolerances,
    };
    fly(&model, &run, on_sample)
}

/// The phase loop of every 6-DOF run: integrate `model` from `run.x0` phase by phase
/// between the control schedule's rows, output on the grid t = 0, dt, 2dt, …, stop at the
/// duration or at ground contact.
pub(crate) fn fly<M: SixDofModel>(
    model: &M,
    run: &RunSettings,
    on_sample: &mut dyn FnMut(&M::Sample),
) -> Result<SixDofResult, OrientError> {
    if !(run.duration_s.is_finite() && run.duration_s > 0.0) {
        return Err(OrientError::Input(format!(
            "the duration must be positive (got {} s)",
            run.duration_s
        )));
    }
    if !(run.output_dt_s.is_finite() && run.output_dt_s > 0.0) {
        return Err(OrientError::Input(format!(
            "the output interval must be positive (got {} s)",
            run.output_dt_s
        )));
    }
    let sched = run.schedule;
    let controls_at = |seg: usize, t: f64| match sched {
        Some(s) => s.eval_in_segment(seg, t),
        None => run.controls,
    };
    let eom_err = |e: EomError| OrientError::Input(format!("at the initial state: {e}"));
    let c0 = sched.map_or(run.controls, |s| s.eval(0.0));
    let initial = model.sample(0.0, &run.x0, &c0).map_err(eom_err)?;
    on_sample(&initial);
    let initial = *initial.as_ref();
    let mut acc = SixAcc::new(&initial);

    // Phase boundaries: the schedule's distinct row times strictly inside (0, duration),
    // and the model's breakpoints (the air's kinks; none in still air).
    let mut bounds = vec![0.0];
    if let Some(s) = sched {
        for &t in s.times_s() {
            if t > 0.0 && t < run.duration_s && bounds.last() != Some(&t) {
                bounds.push(t);
            }
        }
    }
    let kinks = model.breakpoints(run.duration_s);
    let split_at_kinks = !kinks.is_empty();
    if split_at_kinks {
        bounds.extend(kinks);
        bounds.sort_by(f64::total_cmp);
        bounds.dedup();
    }
    bounds.push(run.duration_s);

    let mut stats = Stats::default();
    let mut x = run.x0;
    let mut ground_contact_s = None;
    let mut phases = 0;
    for w in bounds.windows(2) {
        let (a, b) = (w[0], w[1]);
        phases += 1;
        // The control law of this phase (right-continuous at a step at its start).
        let seg = sched.map_or(0, |s| s.segment(a));
        let mut sample_err: Option<EomError> = None;
        let mut rhs_err: Option<EomError> = None;
        let mut rhs = |t: f64, x: &SVector<f64, N_STATE>| -> SVector<f64, N_STATE> {
            match model.derivative(t, x, &controls_at(seg, t)) {
                Ok(d) => d,
                Err(e) => {
                    rhs_err.get_or_insert(e);
                    SVector::<f64, N_STATE>::repeat(f64::NAN)
                }
            }
        };
        let mut events = [Event::new(
            "ground",
            Direction::Falling,
            true,
            |_t, x: &State| model.altitude_m(x),
        )];
        // Samples report the controls right-continuously (the new value at a step).
        let sample_controls = |t: f64| sched.map_or(run.controls, |s| s.eval(t));
        let mut observer = |t: f64, x: &State| match model.sample(t, x, &sample_controls(t)) {
            Ok(s) => {
                acc.add(s.as_ref());
                on_sample(&s);
            }
            Err(e) => {
                sample_err.get_or_insert(e);
            }
        };
        // A short phase between two kinks of the air's motion is smooth: try it in one step
        // (a longer one, or any phase in still air, starts with Hairer's step selection).
        let tol = if split_at_kinks && run.tolerances.h_init.is_none() && b - a <= 0.1 {
            Tolerances {
                h_init: Some(b - a),
                ..run.tolerances
            }
        } else {
            run.tolerances
        };
        let sol = dopri5(
            &mut rhs,
            a,
            x,
            b,
            &tol,
            &mut events,
            Output::Grid {
                origin: 0.0,
                dt: run.output_dt_s,
            },
            &mut observer,
        );
        let sol = match sol {
            Ok(sol) => sol,
            Err(e) => {
                if let Some(m) = rhs_err.take() {
                    return Err(OrientError::Numerical6(format!("{e}: {m}")));
                }
                return Err(OrientError::Numerical(e));
            }
        };
        if let Some(e) = sample_err.take().or(rhs_err.take()) {
            return Err(OrientError::Numerical6(e.to_string()));
        }
        stats.accepted += sol.stats.accepted;
        stats.rejected += sol.stats.rejected;
        stats.rhs_evals += sol.stats.rhs_evals;
        x = sol.y;
        let end = sol.terminated_by.is_some() || b == run.duration_s;
        if end && acc.last.t_s != sol.t {
            // The end (duration or ground contact) is off the output grid: emit it too.
            let s = model
                .sample(sol.t, &x, &sched.map_or(run.controls, |s| s.eval(sol.t)))
                .map_err(|e| OrientError::Numerical6(e.to_string()))?;
            acc.add(s.as_ref());
            on_sample(&s);
        }
        if sol.terminated_by.is_some() {
            ground_contact_s = Some(sol.t);
            break;
        }
    }
    Ok(SixDofResult {
        initial,
        last: acc.last,
        extremes: acc.extremes,
        altitude_m: acc.alt,
        airspeed_m_s: acc.tas,
        ground_contact_s,
        gimbal_lock: acc.gimbal,
        samples: acc.count,
        stats,
        phases,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cfg(j: Matrix3<f64>, w: Vector3<f64>, torque: TorqueSchedule, dur: f64) -> OrientConfig {
        OrientConfig {
            inertia_kg_m2: j,
            rates_rad_s: w,
            attitude_rad: Vector3::zeros(),
            torque,
            duration_s: dur,
            output_dt_s: 0.1,
            tolerances: Tolerances {
                rtol: 1e-12,
                atol: 1e-14,
                ..Default::default()
            },
        }
    }

    #[test]
    fn torque_table_interpolation() {
        let tab = TorqueTable::new(
            vec![1.0, 2.0, 4.0],
            vec![
                Vector3::new(0.0, 0.0, 0.0),
                Vector3::new(10.0, 0.0, 0.0),
                Vector3::new(0.0, 0.0, 20.0),
            ],
            TorqueInterp::Linear,
        )
        .unwrap();
        assert_eq!(tab.eval(0.0), Vector3::zeros());
        assert_relative_eq!(tab.eval(1.5), Vector3::new(5.0, 0.0, 0.0));
        assert_relative_eq!(tab.eval(3.0), Vector3::new(5.0, 0.0, 10.0));
        assert_eq!(tab.eval(9.0), Vector3::new(0.0, 0.0, 20.0));
        // The law of segment [1, 2] evaluated at its end gives the row value.
        assert_relative_eq!(tab.eval_in_segment(0, 2.0), Vector3::new(10.0, 0.0, 0.0));
        let st = TorqueTable::new(
            vec![0.0, 2.0],
            vec![Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.0, 0.0)],
            TorqueInterp::Step,
        )
        .unwrap();
        assert_eq!(st.eval(1.999), Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(st.eval(2.0), Vector3::new(-1.0, 0.0, 0.0));
        // Segment 0's law at t = 2 (the phase end) still holds the old value.
        assert_eq!(st.eval_in_segment(0, 2.0), Vector3::new(1.0, 2.0, 3.0));
        assert!(TorqueTable::new(
            vec![1.0, 1.0],
            vec![Vector3::zeros(); 2],
            TorqueInterp::Step
        )
        .is_err());
        assert!(TorqueTable::new(vec![], vec![], TorqueInterp::Step).is_err());
    }

    #[test]
    fn step_torque_pitch_rate_ramps_exactly() {
        // Diagonal J, M = 100 N·m for 1 s then −100 N·m: q rises as M t / Iyy then falls
        // back to zero at t = 2 s (exact piecewise-linear solution; phases split at t = 1).
        let j = Matrix3::from_diagonal(&Vector3::new(2.0, 5.0, 6.0));
        let tab = TorqueTable::new(
            vec![0.0, 1.0],
            vec![
                Vector3::new(0.0, 100.0, 0.0),
                Vector3::new(0.0, -100.0, 0.0),
            ],
            TorqueInterp::Step,
        )
        .unwrap();
        let mut qs = Vec::new();
        let r = simulate(
            &cfg(j, Vector3::zeros(), TorqueSchedule::Table(tab), 2.0),
            &mut |s| qs.push((s.t_s, s.rates_rad_s.y)),
        )
        .unwrap();
        assert_eq!(r.phases, 2);
        assert_eq!(qs.len(), 21);
        for (t, q) in qs {
            let exact = if t <= 1.0 { 20.0 * t } else { 20.0 * (2.0 - t) };
            assert!((q - exact).abs() < 1e-11, "t={t}: {q} vs {exact}");
        }
        assert!(r.energy_drift_rel.is_none()); // from rest
    }

    #[test]
    fn rejects_bad_configs() {
        let j = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0)); // not a real body
        let e = simulate(
            &cfg(
                j,
                Vector3::zeros(),
                TorqueSchedule::Constant(Vector3::zeros()),
                1.0,
            ),
            &mut |_| {},
        );
        assert!(matches!(e, Err(OrientError::Input(_))));
        let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 2.5));
        let e = simulate(
            &cfg(
                j,
                Vector3::zeros(),
                TorqueSchedule::Constant(Vector3::zeros()),
                -1.0,
            ),
            &mut |_| {},
        );
        assert!(matches!(e, Err(OrientError::Input(_))));
    }
}
