//! The typed result of `flightmech orient` (`--format json`): an [`OrientReport`] built from
//! a run's configuration and result, serialised by `report::output::to_json`. Keys carry
//! their unit (`_deg`, `_deg_s`, `_m`, `_m_s`, `_n_m`, `_pa`, `_kg_m3`, `_s`); angles in
//! degrees; frames: body axes x forward, y right, z down; Euler angles 3-2-1 relative to the
//! (local) NED frame.

use crate::analysis::orient::{
    AeroMoments, Extreme, OrientConfig, OrientResult, Sample, SixDofResult, SixDofSample,
    TorqueInterp, TorqueSchedule,
};
use crate::analysis::round_earth::EarthSample;
use crate::physics::aero::{Controls, Half, PartKind};
use nalgebra::Vector3;
use serde::Serialize;
use std::collections::BTreeMap;

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The whole report: the rotational run or the 6-DOF flight.
#[derive(Serialize, Debug)]
pub struct OrientReport {
    pub version: &'static str,
    /// "rotation" (J ω̇ = τ − ω × Jω under prescribed torques) or "six-dof".
    pub mode: &'static str,
    pub vehicle: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle_file: Option<String>,
    #[serde(flatten)]
    pub body: OrientBody,
    pub warnings: Vec<String>,
}

/// The mode's part of the report.
#[derive(Serialize, Debug)]
#[serde(untagged)]
pub enum OrientBody {
    Rotation(Box<RotationReport>),
    SixDof(Box<SixDofReport>),
}

// ---------------------------------------------------------------------------------------
// Rotation (prescribed torques).

#[derive(Serialize, Debug)]
pub struct RotationReport {
    pub inputs: RotationInputs,
    pub initial: RotationSample,
    #[serde(rename = "final")]
    pub last: RotationSample,
    /// Extremes over the output samples of p_deg_s … psi_deg (the key names the unit).
    pub extremes: BTreeMap<&'static str, ExtremeReport>,
    pub energy_drift_rel: Option<f64>,
    pub momentum_drift_rel: Option<f64>,
    pub quaternion_norm_error: f64,
    pub solver: SolverReport,
    /// `--aero`: the moment balance at t = 0, part by part.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surfaces: Option<Vec<PartReport>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surfaces_axes: Option<&'static str>,
}

#[derive(Serialize, Debug)]
pub struct RotationInputs {
    /// The inertia tensor about the CG, body axes (rows), kg·m².
    pub inertia_kg_m2: [[f64; 3]; 3],
    pub rates_deg_s: [f64; 3],
    /// Initial 3-2-1 attitude (φ, θ, ψ).
    pub attitude_deg: [f64; 3],
    pub torque: TorqueReport,
    pub duration_s: f64,
    pub output_dt_s: f64,
    pub rtol: f64,
    pub atol: f64,
    pub integrator: &'static str,
}

/// What drove the body.
#[derive(Serialize, Debug)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum TorqueReport {
    Constant {
        torque_n_m: [f64; 3],
    },
    Aero {
        alpha_deg: f64,
        beta_deg: f64,
        airspeed_m_s: f64,
        density_kg_m3: f64,
        elevator_deg: f64,
        aileron_deg: f64,
        rudder_deg: f64,
        balance_t0: Option<BalanceReport>,
    },
    Table {
        file: Option<String>,
        rows: usize,
        interp: &'static str,
    },
}

/// Lift, drag, side force (freestream wind axes) and L, M, N (body axes) at t = 0.
#[derive(Serialize, Debug, Clone, Copy)]
pub struct BalanceReport {
    pub lift_n: f64,
    pub drag_n: f64,
    pub side_force_n: f64,
    pub l_n_m: f64,
    pub m_n_m: f64,
    pub n_n_m: f64,
}

#[derive(Serialize, Debug)]
pub struct RotationSample {
    pub t_s: f64,
    pub p_deg_s: f64,
    pub q_deg_s: f64,
    pub r_deg_s: f64,
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    /// Unit attitude quaternion (q0 scalar), body relative to NED.
    pub quaternion: [f64; 4],
    pub l_n_m: f64,
    pub m_n_m: f64,
    pub n_n_m: f64,
    pub kinetic_energy_j: f64,
    pub h_inertial_kg_m2_s: [f64; 3],
}

impl RotationSample {
    pub fn new(s: &Sample) -> RotationSample {
        RotationSample {
            t_s: s.t_s,
            p_deg_s: deg(s.rates_rad_s.x),
            q_deg_s: deg(s.rates_rad_s.y),
            r_deg_s: deg(s.rates_rad_s.z),
            phi_deg: deg(s.euler_rad.x),
            theta_deg: deg(s.euler_rad.y),
            psi_deg: deg(s.euler_rad.z),
            quaternion: [
                s.quaternion[0],
                s.quaternion[1],
                s.quaternion[2],
                s.quaternion[3],
            ],
            l_n_m: s.torque_n_m.x,
            m_n_m: s.torque_n_m.y,
            n_n_m: s.torque_n_m.z,
            kinetic_energy_j: s.kinetic_energy_j,
            h_inertial_kg_m2_s: v3(&s.h_inertial_kg_m2_s),
        }
    }
}

/// Minimum and maximum over the output samples, in the unit of the key it sits under.
#[derive(Serialize, Debug, Clone, Copy)]
pub struct ExtremeReport {
    pub min: f64,
    pub t_min_s: f64,
    pub max: f64,
    pub t_max_s: f64,
}

impl ExtremeReport {
    /// `e` scaled by `f` (radians to degrees, or 1).
    pub fn new(e: &Extreme, f: fn(f64) -> f64) -> ExtremeReport {
        ExtremeReport {
            min: f(e.min),
            t_min_s: e.t_min_s,
            max: f(e.max),
            t_max_s: e.t_max_s,
        }
    }
}

#[derive(Serialize, Debug)]
pub struct SolverReport {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub rhs_evaluations: usize,
    pub phases: usize,
    pub output_samples: usize,
}

/// The names of the six rotational quantities, in the order of `OrientResult::extremes`.
pub const ROTATION_NAMES: [&str; 6] = [
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "phi_deg",
    "theta_deg",
    "psi_deg",
];

/// One part's share of the moment balance at t = 0 (`orient --aero`).
#[derive(Serialize, Debug, Clone)]
pub struct PartReport {
    pub name: String,
    pub kind: &'static str,
    pub half: &'static str,
    /// Lift, drag, side force in the freestream wind axes, N.
    pub lift_n: f64,
    pub drag_n: f64,
    pub side_force_n: f64,
    pub force_body_n: [f64; 3],
    /// Area-weighted quarter-chord point from the CG, body axes, m.
    pub arm_body_m: [f64; 3],
    pub l_n_m: f64,
    pub m_n_m: f64,
    pub n_n_m: f64,
    pub area_m2: f64,
    pub downwash_deg: Option<f64>,
}

/// The axes of [`PartReport`]'s quantities.
pub const SURFACES_AXES: &str = "lift_n, drag_n, side_force_n: freestream wind axes; force_body_n, arm_body_m (area-weighted quarter-chord point from the CG), l_n_m, m_n_m, n_n_m (about the CG): body axes x forward, y right, z down";

/// The moment balance at t = 0, part by part, from one full evaluation of the model (so the
/// tail sees the wing's downwash), with the model's total force and moment; `None` if the
/// model fails at this state.
pub fn aero_parts(
    a: &AeroMoments,
    w0: &Vector3<f64>,
) -> Option<(Vec<PartReport>, crate::physics::aero::AeroForces)> {
    let air = a.air_at(w0);
    let mut rows = Vec::new();
    let total = a
        .forces_by_part(w0, &mut |p| {
            let (l, d, y) = p.lift_drag_side_n(&air);
            rows.push(PartReport {
                name: p.name.to_string(),
                kind: match p.kind {
                    PartKind::Surface(_) => "surface",
                    PartKind::Body => "body",
                    PartKind::Derivatives => "derivatives",
                },
                half: match p.half {
                    Half::Right => "right",
                    Half::Left => "left",
                    Half::Whole => "whole",
                },
                lift_n: l,
                drag_n: d,
                side_force_n: y,
                force_body_n: v3(&p.force_body_n),
                arm_body_m: v3(&p.arm_body_m),
                l_n_m: p.moment_body_n_m.x,
                m_n_m: p.moment_body_n_m.y,
                n_n_m: p.moment_body_n_m.z,
                area_m2: p.area_m2,
                downwash_deg: p.downwash_rad.map(deg),
            })
        })
        .ok()?;
    Some((rows, total))
}

/// The aerodynamic balance at t = 0 (the study's hand calculation).
pub fn aero_balance(a: &AeroMoments, w0: &Vector3<f64>) -> Option<BalanceReport> {
    let f = a.forces(w0).ok()?;
    let air = a.air_at(w0);
    let (l, d, y) = f.lift_drag_side_n(&air);
    let m = f.moment_body_n_m;
    Some(BalanceReport {
        lift_n: l,
        drag_n: d,
        side_force_n: y,
        l_n_m: m.x,
        m_n_m: m.y,
        n_n_m: m.z,
    })
}

impl TorqueReport {
    pub fn new(cfg: &OrientConfig, torque_file: Option<String>) -> TorqueReport {
        match &cfg.torque {
            TorqueSchedule::Constant(v) => TorqueReport::Constant { torque_n_m: v3(v) },
            TorqueSchedule::Aero(a) => TorqueReport::Aero {
                alpha_deg: deg(a.air.alpha_rad),
                beta_deg: deg(a.air.beta_rad),
                airspeed_m_s: a.air.airspeed_m_s,
                density_kg_m3: a.air.density_kg_m3,
                elevator_deg: deg(a.controls.elevator_rad),
                aileron_deg: deg(a.controls.aileron_rad),
                rudder_deg: deg(a.controls.rudder_rad),
                balance_t0: aero_balance(a, &cfg.rates_rad_s),
            },
            TorqueSchedule::Table(t) => TorqueReport::Table {
                file: torque_file,
                rows: t.times_s().len(),
                interp: match t.interp() {
                    TorqueInterp::Linear => "linear",
                    TorqueInterp::Step => "step",
                },
            },
        }
    }
}

impl RotationReport {
    /// The report of a rotational run (`torque_file`: the table's path, for the echo).
    pub fn new(cfg: &OrientConfig, r: &OrientResult, torque_file: Option<String>) -> Self {
        let j = cfg.inertia_kg_m2;
        let inertia = [0, 1, 2].map(|i| [j[(i, 0)], j[(i, 1)], j[(i, 2)]]);
        let parts = match &cfg.torque {
            TorqueSchedule::Aero(a) => Some(
                aero_parts(a, &cfg.rates_rad_s)
                    .map(|p| p.0)
                    .unwrap_or_default(),
            ),
            _ => None,
        };
        let rates = RotationSample::new(&r.initial);
        RotationReport {
            inputs: RotationInputs {
                inertia_kg_m2: inertia,
                rates_deg_s: [rates.p_deg_s, rates.q_deg_s, rates.r_deg_s],
                attitude_deg: v3(&cfg.attitude_rad.map(deg)),
                torque: TorqueReport::new(cfg, torque_file),
                duration_s: cfg.duration_s,
                output_dt_s: cfg.output_dt_s,
                rtol: cfg.tolerances.rtol,
                atol: cfg.tolerances.atol,
                integrator: "dopri5",
            },
            initial: rates,
            last: RotationSample::new(&r.last),
            extremes: ROTATION_NAMES
                .iter()
                .zip(&r.extremes)
                .map(|(n, e)| (*n, ExtremeReport::new(e, deg)))
                .collect(),
            energy_drift_rel: r.energy_drift_rel,
            momentum_drift_rel: r.momentum_drift_rel,
            quaternion_norm_error: r.quaternion_norm_error,
            solver: SolverReport {
                accepted_steps: r.stats.accepted,
                rejected_steps: r.stats.rejected,
                rhs_evaluations: r.stats.rhs_evals,
                phases: r.phases,
                output_samples: r.samples,
            },
            surfaces_axes: parts.as_ref().map(|_| SURFACES_AXES),
            surfaces: parts,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Six-DOF flight.

#[derive(Serialize, Debug)]
pub struct SixDofReport {
    pub inputs: SixDofInputs,
    pub initial: SixDofSampleReport,
    #[serde(rename = "final")]
    pub last: SixDofSampleReport,
    pub ground_contact_s: Option<f64>,
    pub solver: SolverReport,
    /// Round Earth: the start and end in geodetic terms, with air data.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub earth: Option<EarthReport>,
}

/// The inputs that matter of a 6-DOF run.
#[derive(Serialize, Debug)]
pub struct SixDofInputs {
    pub altitude_m: f64,
    pub airspeed_m_s: f64,
    pub temperature_offset_k: f64,
    pub trim_alpha_deg: f64,
    pub trim_theta_deg: f64,
    pub elevator_deg: f64,
    pub aileron_deg: f64,
    pub rudder_deg: f64,
    pub throttle: f64,
    pub duration_s: f64,
    pub output_dt_s: f64,
    pub rtol: f64,
    pub atol: f64,
    pub trim_elevator_deg: f64,
    pub trim_aileron_deg: f64,
    pub trim_rudder_deg: f64,
    pub trim_throttle: f64,
    pub control_file: Option<String>,
    pub control_rows: Option<usize>,
    pub controls_mode: &'static str,
    /// "flat", "sphere" or "wgs84" (with " (not rotating)").
    pub earth_model: String,
    /// The steady wind: rows (altitude above sea level m, speed m/s, direction it blows
    /// from deg); empty for still air.
    pub wind_rows: Vec<[f64; 3]>,
}

impl SixDofInputs {
    /// The controls applied (trim + increments) into the report's fields.
    pub fn set_controls(&mut self, c: &Controls) {
        self.elevator_deg = deg(c.elevator_rad);
        self.aileron_deg = deg(c.aileron_rad);
        self.rudder_deg = deg(c.rudder_rad);
        self.throttle = c.throttle;
    }
}

/// One 6-DOF sample: body rates, Euler angles (relative to the local NED frame), body
/// velocity relative to the Earth, position, air data, moments, controls.
#[derive(Serialize, Debug, Clone, Copy)]
pub struct SixDofSampleReport {
    pub t_s: f64,
    pub p_deg_s: f64,
    pub q_deg_s: f64,
    pub r_deg_s: f64,
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    pub u_m_s: f64,
    pub v_m_s: f64,
    pub w_m_s: f64,
    pub north_m: f64,
    pub east_m: f64,
    pub alt_m: f64,
    pub tas_m_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    pub l_n_m: f64,
    pub m_n_m: f64,
    pub n_n_m: f64,
    pub elevator_deg: f64,
    pub aileron_deg: f64,
    pub rudder_deg: f64,
    pub throttle: f64,
}

impl SixDofSampleReport {
    pub fn new(s: &SixDofSample) -> SixDofSampleReport {
        let x = &s.x;
        SixDofSampleReport {
            t_s: s.t_s,
            p_deg_s: deg(x[3]),
            q_deg_s: deg(x[4]),
            r_deg_s: deg(x[5]),
            phi_deg: deg(s.euler_rad.x),
            theta_deg: deg(s.euler_rad.y),
            psi_deg: deg(s.euler_rad.z),
            u_m_s: x[0],
            v_m_s: x[1],
            w_m_s: x[2],
            north_m: x[10],
            east_m: x[11],
            alt_m: s.altitude_m,
            tas_m_s: s.airspeed_m_s,
            alpha_deg: deg(s.alpha_rad),
            beta_deg: deg(s.beta_rad),
            l_n_m: s.moment_body_n_m.x,
            m_n_m: s.moment_body_n_m.y,
            n_n_m: s.moment_body_n_m.z,
            elevator_deg: deg(s.controls.elevator_rad),
            aileron_deg: deg(s.controls.aileron_rad),
            rudder_deg: deg(s.controls.rudder_rad),
            throttle: s.controls.throttle,
        }
    }

    /// The values of the history CSV, in [`SixDofSampleReport::CSV_HEADER`]'s order.
    pub fn csv_values(&self) -> [f64; 23] {
        [
            self.t_s,
            self.p_deg_s,
            self.q_deg_s,
            self.r_deg_s,
            self.phi_deg,
            self.theta_deg,
            self.psi_deg,
            self.l_n_m,
            self.m_n_m,
            self.n_n_m,
            self.u_m_s,
            self.v_m_s,
            self.w_m_s,
            self.north_m,
            self.east_m,
            self.alt_m,
            self.tas_m_s,
            self.alpha_deg,
            self.beta_deg,
            self.elevator_deg,
            self.aileron_deg,
            self.rudder_deg,
            self.throttle,
        ]
    }

    /// The history CSV's columns (units in the names).
    pub const CSV_HEADER: &'static str = "t_s,p_deg_s,q_deg_s,r_deg_s,phi_deg,theta_deg,psi_deg,l_n_m,m_n_m,n_n_m,u_m_s,v_m_s,w_m_s,north_m,east_m,alt_m,tas_m_s,alpha_deg,beta_deg,elevator_deg,aileron_deg,rudder_deg,throttle";
}

/// A round-Earth sample in the terms of the NESC check-cases.
#[derive(Serialize, Debug, Clone, Copy)]
pub struct EarthSampleReport {
    pub t_s: f64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    /// Height above the ellipsoid (sphere), m.
    pub altitude_m: f64,
    /// Earth-relative velocity, local NED axes.
    pub v_north_m_s: f64,
    pub v_east_m_s: f64,
    pub v_down_m_s: f64,
    /// 3-2-1 Euler angles relative to the local NED frame.
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    /// Body rates relative to inertial space.
    pub p_inertial_deg_s: f64,
    pub q_inertial_deg_s: f64,
    pub r_inertial_deg_s: f64,
    pub tas_m_s: f64,
    pub mach: f64,
    pub dynamic_pressure_pa: f64,
    pub density_kg_m3: f64,
    pub pressure_pa: f64,
    pub temperature_k: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
}

impl EarthSampleReport {
    pub fn new(s: &EarthSample) -> EarthSampleReport {
        let e = s.six.euler_rad;
        EarthSampleReport {
            t_s: s.six.t_s,
            latitude_deg: deg(s.geodetic.latitude_rad),
            longitude_deg: deg(s.geodetic.longitude_rad),
            altitude_m: s.geodetic.altitude_m,
            v_north_m_s: s.velocity_ned_m_s.x,
            v_east_m_s: s.velocity_ned_m_s.y,
            v_down_m_s: s.velocity_ned_m_s.z,
            phi_deg: deg(e.x),
            theta_deg: deg(e.y),
            psi_deg: deg(e.z),
            p_inertial_deg_s: deg(s.six.x[3]),
            q_inertial_deg_s: deg(s.six.x[4]),
            r_inertial_deg_s: deg(s.six.x[5]),
            tas_m_s: s.six.airspeed_m_s,
            mach: s.mach,
            dynamic_pressure_pa: s.dynamic_pressure_pa,
            density_kg_m3: s.density_kg_m3,
            pressure_pa: s.pressure_pa,
            temperature_k: s.temperature_k,
            alpha_deg: deg(s.six.alpha_rad),
            beta_deg: deg(s.six.beta_rad),
        }
    }
}

/// The round-Earth start and end, and the round-Earth trim.
#[derive(Serialize, Debug, Clone, Copy)]
pub struct EarthReport {
    pub initial: EarthSampleReport,
    #[serde(rename = "final")]
    pub last: EarthSampleReport,
    /// Newton iterations of the round-Earth trim.
    pub trim_iterations: usize,
}

impl SixDofReport {
    /// The report of a 6-DOF run; `earth`: the first and last round-Earth samples and the
    /// trim's iterations.
    pub fn new(
        inputs: SixDofInputs,
        r: &SixDofResult,
        earth: Option<(&EarthSample, &EarthSample, usize)>,
    ) -> SixDofReport {
        SixDofReport {
            inputs,
            initial: SixDofSampleReport::new(&r.initial),
            last: SixDofSampleReport::new(&r.last),
            ground_contact_s: r.ground_contact_s,
            solver: SolverReport {
                accepted_steps: r.stats.accepted,
                rejected_steps: r.stats.rejected,
                rhs_evaluations: r.stats.rhs_evals,
                phases: r.phases,
                output_samples: r.samples,
            },
            earth: earth.map(|(a, b, n)| EarthReport {
                initial: EarthSampleReport::new(a),
                last: EarthSampleReport::new(b),
                trim_iterations: n,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_kinds_serialise_with_their_tag() {
        let t = TorqueReport::Constant {
            torque_n_m: [1.0, 2.0, 3.0],
        };
        let v = serde_json::to_value(&t).unwrap();
        assert_eq!(v["kind"], "constant");
        assert_eq!(v["torque_n_m"][2], 3.0);
        let t = TorqueReport::Table {
            file: None,
            rows: 3,
            interp: "step",
        };
        let v = serde_json::to_value(&t).unwrap();
        assert_eq!(v["kind"], "table");
        assert_eq!(v["rows"], 3);
    }

    #[test]
    fn csv_header_matches_the_values() {
        let n = SixDofSampleReport::CSV_HEADER.split(',').count();
        let s = SixDofSample {
            t_s: 1.5,
            x: crate::physics::eom::State::zeros(),
            euler_rad: Vector3::zeros(),
            airspeed_m_s: 50.0,
            alpha_rad: 0.0,
            beta_rad: 0.0,
            altitude_m: 100.0,
            moment_body_n_m: Vector3::zeros(),
            controls: Controls::default(),
        };
        let v = SixDofSampleReport::new(&s).csv_values();
        assert_eq!(v.len(), n);
        assert_eq!(v[0], 1.5);
        assert_eq!(v[15], 100.0);
        assert_eq!(v[16], 50.0);
    }
}
