//! One rocket flight over a flat, non-rotating Earth: rail, powered flight, coast, recovery
//! under parachutes, landing.
//!
//! Axes: **ENU** at the foot of the rail: x east, y north, z up (altitude above the site).
//! Two models of the free flight (`dynamics.rs` gives the equations):
//! * the **point mass** (3-DOF): m v̇ = T t̂ − D v̂_a + m g with t̂ = v̂_a (a gravity turn)
//!   or the pitch programme's direction — Sutton & Biblarz §4.3, Curtis *Orbital Mechanics*
//!   §11.3, RocketPy's rail and free-flight phases;
//! * the **rigid body** (6-DOF), with the rocket's aerodynamics from its geometry
//!   (Barrowman, `aero.rs`) and its mass properties over the burn (`mass.rs`).
//!
//! Under a parachute the rocket is a point mass in either mode. Gravity is
//! g = (0, 0, −g0 (R/(R + z_site + z))²) (or g0) — one function ([`Gravity`]), so that an
//! Earth model can replace it. Events are located on the integrator's dense output.

use super::aero::{AeroError, AeroModel};
use super::drag::{CdLaw, DragError};
use super::dynamics::{
    body_x_enu, quat, ChuteRamp, Diagnostics, Dynamics, Eval, Phase, RateCache, State,
    ATMOSPHERE_TOP_M,
};
use super::mass::MassModel;
use super::motor::{tsiolkovsky_delta_v_m_s, Motor, MotorError};
use crate::integrate::{dopri5, Direction, Event, IntegrateError, Output, Tolerances};
use crate::model::{Parachute, Rocket, Thrust, Trigger, TriggerEvent};
use crate::physics::atmosphere::{geometric_to_geopotential_m, us1976};
use crate::physics::rigid_body::{dcm_body_from_ned, euler321_from_quat, quat_from_euler321};
use crate::physics::wind::{AltitudeReference, WindProfile};
use crate::units::G0_M_S2;
use nalgebra::Vector3;

/// Number of integrated states: position 3, velocity 3, quaternion 4, body rates 3, ΔV
/// budget 3.
pub const N_STATE: usize = 16;

/// Shortest rail flown, m (a zero-length rail still holds the rocket until lift-off).
const MIN_RAIL_M: f64 = 1e-6;
/// Most integration calls of one flight (phases, thrust-curve knots, events): a bound on
/// the driver's loop; a real flight needs a few dozen.
const MAX_CALLS: usize = 100_000;

/// Gravity law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Gravity {
    /// g = g0 (R/(R + h))², R = 6 356 766 m (US1976), h geometric altitude above sea level.
    #[default]
    InverseSquare,
    /// g = g0 everywhere (for closed-form checks).
    Constant,
}

/// The air the rocket flies through.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum AirModel {
    /// US Standard Atmosphere 1976 with the file's temperature offset.
    #[default]
    Us1976,
    /// The same density and speed of sound everywhere (closed-form checks).
    Uniform {
        density_kg_m3: f64,
        speed_of_sound_m_s: f64,
    },
}

/// Which equations fly the rocket off the rail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlightMode {
    /// Point mass (3-DOF), the thrust along the airspeed.
    PointMass,
    /// Rigid body (6-DOF) with Barrowman aerodynamics.
    SixDof,
}

impl FlightMode {
    pub fn key(self) -> &'static str {
        match self {
            FlightMode::PointMass => "3dof",
            FlightMode::SixDof => "6dof",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            FlightMode::PointMass => "point mass (3-DOF)",
            FlightMode::SixDof => "rigid body (6-DOF)",
        }
    }
}

/// Solver and physics switches of a flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub gravity: Gravity,
    /// false: no aerodynamic force at all (vacuum).
    pub drag: bool,
    pub rtol: f64,
    pub atol: f64,
    /// Longest coast after the last burnout, s.
    pub t_max_s: f64,
    /// Time step of the trajectory samples handed to the sink, s.
    pub output_dt_s: f64,
    /// None: the model's default ([`RocketModel::default_mode`]).
    pub mode: Option<FlightMode>,
    pub air: AirModel,
    /// Most integrator steps of the flight ([`MAX_FLIGHT_STEPS`]).
    pub max_steps: usize,
    /// Most rows of the time history handed to the sink ([`MAX_HISTORY_ROWS`]).
    pub max_history_rows: usize,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            gravity: Gravity::InverseSquare,
            drag: true,
            rtol: 1e-8,
            // A micrometre, a micrometre per second, a microradian: the attitude and the
            // cross-range motion of a 6-DOF flight sit near zero, and a smaller absolute
            // tolerance would resolve their decayed oscillations for nothing (three times
            // the steps of Calisto's flight for a millimetre of apogee).
            atol: 1e-6,
            t_max_s: 86_400.0,
            output_dt_s: 0.01,
            mode: None,
            air: AirModel::Us1976,
            max_steps: MAX_FLIGHT_STEPS,
            max_history_rows: MAX_HISTORY_ROWS,
        }
    }
}

/// A stage ready to fly.
#[derive(Clone, Debug, PartialEq)]
pub struct StageModel {
    pub motor: Motor,
    pub separation_mass_kg: f64,
    /// Drag and area in effect from this stage's ignition on (None: keep the previous).
    pub cd: Option<CdLaw>,
    pub area_m2: Option<f64>,
    pub motor_name: Option<String>,
}

/// A rocket checked and compiled for flight (built once; shared by Monte Carlo runs).
#[derive(Clone, Debug, PartialEq)]
pub struct RocketModel {
    pub name: String,
    pub dry_mass_kg: f64,
    pub cd: CdLaw,
    pub area_m2: f64,
    pub stages: Vec<StageModel>,
    pub site_altitude_m: f64,
    pub temperature_offset_k: f64,
    pub rail_length_m: f64,
    /// Distance the rocket travels along the rail before it is free: the rail length, or
    /// less when a rail button is given (`Geometry::rail_button_m`), m.
    pub rail_travel_m: f64,
    /// (t s, angle above the horizon rad) of the thrust axis in the launch azimuth plane.
    pub pitch_program: Vec<(f64, f64)>,
    /// Barrowman's model of the geometry, if the file gives one.
    pub aero: Option<AeroModel>,
    /// Mass properties over the burn (with a geometry).
    pub mass: Option<MassModel>,
    /// Recovery devices, in file order.
    pub parachutes: Vec<Parachute>,
    /// The nominal wind profile.
    pub wind: WindProfile,
    /// The nominal values of the dispersible parameters.
    pub nominal: RunParams,
}

/// The parameters Monte Carlo disperses, at their values for one flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunParams {
    pub thrust_scale: f64,
    pub cd_scale: f64,
    pub dry_mass_kg: f64,
    /// Rail angle above the horizon, rad.
    pub elevation_rad: f64,
    /// Rail azimuth from north, clockwise, rad.
    pub heading_rad: f64,
    /// A constant wind's speed (the first row of a profile, for information), m/s.
    pub wind_speed_m_s: f64,
    /// A constant wind's direction it blows from, clockwise from north, rad.
    pub wind_from_rad: f64,
    /// Multiplies every speed of the wind profile.
    pub wind_scale: f64,
    /// Added to every direction of the wind profile, rad.
    pub wind_direction_offset_rad: f64,
}

/// A vehicle that cannot be flown: bad input (exit 2).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("stage {stage}: {source}")]
    Motor {
        stage: usize,
        #[source]
        source: MotorError,
    },
    #[error("drag{}: {source}", .stage.map(|s| format!(" of stage {s}")).unwrap_or_default())]
    Drag {
        stage: Option<usize>,
        #[source]
        source: DragError,
    },
    #[error("the rocket has no stage; add a [[rocket.stage]] with a motor")]
    NoStage,
    #[error("{what} must be {expect}, got {value}")]
    Value {
        what: &'static str,
        expect: &'static str,
        value: f64,
    },
    #[error(
        "the separation masses add up to {separated_kg} kg, not less than the dry mass {dry_kg} kg"
    )]
    SeparationTooHeavy { separated_kg: f64, dry_kg: f64 },
    #[error("geometry: {0}")]
    Geometry(String),
    #[error("parachute `{name}`: {message}")]
    Parachute { name: String, message: String },
}

impl From<AeroError> for ModelError {
    fn from(e: AeroError) -> ModelError {
        ModelError::Geometry(e.to_string())
    }
}

/// A flight that could not be completed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlightError {
    /// The physics says no (exit 1): the rocket never leaves the rail.
    #[error("{0}")]
    Infeasible(String),
    /// The integration failed (exit 3).
    #[error("{0}")]
    Numerical(String),
    /// A dispersed parameter set is not physical, or a mode the vehicle cannot fly (exit 2
    /// for a nominal flight).
    #[error("{0}")]
    Input(String),
}

impl From<IntegrateError> for FlightError {
    fn from(e: IntegrateError) -> FlightError {
        FlightError::Numerical(format!("integration failed: {e}"))
    }
}

fn check(what: &'static str, expect: &'static str, value: f64, ok: bool) -> Result<(), ModelError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::Value {
            what,
            expect,
            value,
        })
    }
}

/// Check the recovery devices: finite positive drag areas, lags and inflation times ≥ 0,
/// a delayed trigger naming another device, and no device waiting on itself.
fn check_parachutes(list: &[Parachute]) -> Result<(), ModelError> {
    let err = |p: &Parachute, message: String| {
        Err(ModelError::Parachute {
            name: p.name.clone(),
            message,
        })
    };
    for (i, p) in list.iter().enumerate() {
        if !(p.cd_s_m2.is_finite() && p.cd_s_m2 > 0.0) {
            return err(p, format!("C_D·S must be positive, got {} m²", p.cd_s_m2));
        }
        if !(p.lag_s.is_finite()
            && p.lag_s >= 0.0
            && p.inflation_s.is_finite()
            && p.inflation_s >= 0.0)
        {
            return err(p, "lag and inflation time must be ≥ 0".into());
        }
        match &p.trigger {
            Trigger::Altitude(h) if !(h.is_finite() && *h > 0.0) => {
                return err(
                    p,
                    format!("a trigger altitude must be above the site, got {h} m"),
                )
            }
            Trigger::After { delay_s, .. } if !(delay_s.is_finite() && *delay_s >= 0.0) => {
                return err(p, format!("a trigger delay must be ≥ 0, got {delay_s} s"))
            }
            _ => {}
        }
        // Follow the chain of "after deployment of" links: it must end (no cycle).
        let mut j = i;
        for _ in 0..=list.len() {
            match &list[j].trigger {
                Trigger::After {
                    event: TriggerEvent::Deployment(k),
                    ..
                } => {
                    if *k >= list.len() {
                        return err(
                            p,
                            format!("its trigger names device {} of {}", k + 1, list.len()),
                        );
                    }
                    if *k == i {
                        return err(
                            p,
                            "its trigger waits (through others) for its own deployment".into(),
                        );
                    }
                    j = *k;
                }
                _ => break,
            }
        }
    }
    Ok(())
}

impl RocketModel {
    /// Check a model rocket and prepare its motors, drag laws and geometry.
    pub fn new(r: &Rocket) -> Result<RocketModel, ModelError> {
        if r.stages.is_empty() {
            return Err(ModelError::NoStage);
        }
        check(
            "the dry mass",
            "positive",
            r.dry_mass_kg,
            r.dry_mass_kg > 0.0,
        )?;
        check("the reference area", "positive", r.area_m2, r.area_m2 > 0.0)?;
        let l = &r.launch;
        check(
            "the launch elevation (rail angle above the horizon)",
            "in (0°, 90°]",
            l.elevation_rad.to_degrees(),
            l.elevation_rad > 0.0 && l.elevation_rad <= std::f64::consts::FRAC_PI_2 + 1e-12,
        )?;
        check(
            "the rail length",
            "≥ 0 m",
            l.rail_length_m,
            l.rail_length_m >= 0.0,
        )?;
        check(
            "the site altitude",
            "within the US1976 range −5 km … 86 km",
            l.altitude_m,
            (-5000.0..ATMOSPHERE_TOP_M).contains(&l.altitude_m),
        )?;
        check("the heading", "finite", l.heading_rad, true)?;
        check(
            "the temperature offset",
            "finite",
            l.temperature_offset_k,
            true,
        )?;
        for w in l.pitch_program.windows(2) {
            check(
                "the pitch programme times",
                "strictly increasing",
                w[1].0,
                w[1].0 > w[0].0,
            )?;
        }
        let cd = CdLaw::from_model(&r.drag).map_err(|source| ModelError::Drag {
            stage: None,
            source,
        })?;
        let mut stages = Vec::with_capacity(r.stages.len());
        let mut separated = 0.0;
        for (i, s) in r.stages.iter().enumerate() {
            let stage = i + 1;
            let motor = match &s.thrust {
                Thrust::Curve { t_s, thrust_n } => {
                    Motor::from_curve(t_s, thrust_n, s.burn_time_s, s.propellant_mass_kg)
                }
                Thrust::Constant { thrust_n, isp_s } => {
                    Motor::constant(*thrust_n, *isp_s, s.burn_time_s, s.propellant_mass_kg)
                }
            }
            .map_err(|source| ModelError::Motor { stage, source })?;
            check(
                "a separation mass",
                "≥ 0 kg",
                s.separation_mass_kg,
                s.separation_mass_kg >= 0.0,
            )?;
            separated += s.separation_mass_kg;
            let cd = s
                .drag
                .as_ref()
                .map(CdLaw::from_model)
                .transpose()
                .map_err(|source| ModelError::Drag {
                    stage: Some(stage),
                    source,
                })?;
            let area_m2 = match s.diameter_m {
                Some(d) => {
                    check("a stage diameter", "positive", d, d > 0.0)?;
                    Some(std::f64::consts::PI * d * d / 4.0)
                }
                None => None,
            };
            stages.push(StageModel {
                motor,
                separation_mass_kg: s.separation_mass_kg,
                cd,
                area_m2,
                motor_name: s.motor_name.clone(),
            });
        }
        if separated >= r.dry_mass_kg {
            return Err(ModelError::SeparationTooHeavy {
                separated_kg: separated,
                dry_kg: r.dry_mass_kg,
            });
        }
        let (aero, mass) = match &r.geometry {
            None => (None, None),
            Some(g) => {
                if r.stages.len() != 1 || separated > 0.0 {
                    return Err(ModelError::Geometry(
                        "a rocket with a geometry flies one stage without separation; remove the geometry to fly the stages as a point mass".into(),
                    ));
                }
                let grain = r.stages[0].grain.ok_or_else(|| {
                    ModelError::Geometry(
                        "a rocket with a geometry needs the stage's `grain` (its centre station, length and diameter)".into(),
                    )
                })?;
                for (what, v) in [
                    ("the dry Ixx", g.dry_ixx_kg_m2),
                    ("the dry Iyy", g.dry_iyy_kg_m2),
                    ("the dry Izz", g.dry_izz_kg_m2),
                ] {
                    check(what, "positive", v, v > 0.0)?;
                }
                (
                    Some(AeroModel::new(g, r.diameter_m)?),
                    Some(MassModel::new(g, grain)),
                )
            }
        };
        check_parachutes(&r.parachutes)?;
        let rail_travel_m = match r
            .geometry
            .as_ref()
            .and_then(|g| g.rail_button_m.map(|b| (g, b)))
        {
            None => l.rail_length_m,
            Some((g, b)) => {
                let travel = l.rail_length_m - (g.length_m - b);
                if travel <= 0.0 {
                    return Err(ModelError::Geometry(format!(
                        "the rail button is {} m ahead of the aft end, not less than the {} m rail: the rocket would start off the rail",
                        g.length_m - b,
                        l.rail_length_m
                    )));
                }
                travel
            }
        };
        let first = r.launch.wind.rows()[0];
        Ok(RocketModel {
            name: r.name.clone(),
            dry_mass_kg: r.dry_mass_kg,
            cd,
            area_m2: r.area_m2,
            stages,
            site_altitude_m: l.altitude_m,
            temperature_offset_k: l.temperature_offset_k,
            rail_length_m: l.rail_length_m,
            rail_travel_m,
            pitch_program: l.pitch_program.clone(),
            aero,
            mass,
            parachutes: r.parachutes.clone(),
            wind: l.wind.clone(),
            nominal: RunParams {
                thrust_scale: 1.0,
                cd_scale: 1.0,
                dry_mass_kg: r.dry_mass_kg,
                elevation_rad: l.elevation_rad,
                heading_rad: l.heading_rad,
                wind_speed_m_s: first.speed_m_s,
                wind_from_rad: first.from_rad,
                wind_scale: 1.0,
                wind_direction_offset_rad: 0.0,
            },
        })
    }

    /// 6-DOF when the file gives the geometry, else the point mass.
    pub fn default_mode(&self) -> FlightMode {
        if self.aero.is_some() && self.mass.is_some() {
            FlightMode::SixDof
        } else {
            FlightMode::PointMass
        }
    }

    /// The wind of one flight: a constant wind takes the run's speed and direction; then
    /// every speed is scaled and every direction turned by the run's factors.
    pub fn wind_for(&self, p: &RunParams) -> WindProfile {
        let base = if self.wind.is_constant() {
            WindProfile::constant(p.wind_speed_m_s, p.wind_from_rad)
        } else {
            self.wind.clone()
        };
        if p.wind_scale == 1.0 && p.wind_direction_offset_rad == 0.0 {
            base
        } else {
            base.scaled(p.wind_scale, p.wind_direction_offset_rad)
        }
    }

    /// Total propellant loaded, kg.
    pub fn propellant_kg(&self) -> f64 {
        self.stages
            .iter()
            .map(|s| s.motor.propellant_burnt_kg + s.motor.propellant_unburnt_kg)
            .sum()
    }

    /// Lift-off mass for a dry mass, kg.
    pub fn lift_off_mass_kg(&self, dry_mass_kg: f64) -> f64 {
        dry_mass_kg + self.propellant_kg()
    }

    /// Ideal (Tsiolkovsky) ΔV of each stage and the masses at its ignition and burnout, for
    /// the given parameters: ΔV_k = Isp_k g0 ln(m_ign,k / m_bo,k).
    pub fn ideal_budget(&self, p: &RunParams) -> Vec<IdealStage> {
        let mut m = self.lift_off_mass_kg(p.dry_mass_kg);
        let mut out = Vec::with_capacity(self.stages.len());
        for s in &self.stages {
            let m_bo = m - s.motor.propellant_burnt_kg;
            let isp = s.motor.isp_s() * p.thrust_scale;
            out.push(IdealStage {
                isp_s: isp,
                ignition_mass_kg: m,
                burnout_mass_kg: m_bo,
                delta_v_m_s: tsiolkovsky_delta_v_m_s(isp, m, m_bo),
            });
            m = m_bo - dropped_kg(s);
        }
        out
    }
}

/// One component of Barrowman's build-up, at Mach 0.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentStability {
    pub name: String,
    pub cn_alpha_per_rad: f64,
    /// Station of its CP, m.
    pub cp_m: f64,
}

/// The CG and static margin (at Mach 0) with a given propellant load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassMargin {
    pub mass_kg: f64,
    /// Station of the CG, m.
    pub cg_m: f64,
    pub margin_cal: f64,
}

/// Barrowman's build-up at Mach 0 and the static margins at lift-off and burnout — what
/// RocketPy prints as the initial and final static margins; the flight adds the margin at
/// its own Mach number at rail exit and its minimum (`Flight::stability`).
#[derive(Clone, Debug, PartialEq)]
pub struct StaticStability {
    pub reference_diameter_m: f64,
    pub components: Vec<ComponentStability>,
    pub cn_alpha_per_rad: f64,
    /// Station of the rocket's CP at Mach 0, m.
    pub cp_m: f64,
    pub lift_off: MassMargin,
    pub burnout: MassMargin,
}

impl RocketModel {
    /// The static stability of a rocket with a geometry (None without one), for the dry
    /// mass `dry_mass_kg`.
    pub fn static_stability(&self, dry_mass_kg: f64) -> Option<StaticStability> {
        let (a, mm) = (self.aero.as_ref()?, self.mass.as_ref()?);
        let st = a.stability(0.0);
        let margin = |prop: f64| {
            let m = mm.at(dry_mass_kg, prop);
            MassMargin {
                mass_kg: m.mass_kg,
                cg_m: m.cg_m,
                margin_cal: (st.cp_m - m.cg_m) / a.reference_diameter_m,
            }
        };
        Some(StaticStability {
            reference_diameter_m: a.reference_diameter_m,
            components: a
                .components
                .iter()
                .map(|c| ComponentStability {
                    name: c.name.clone(),
                    cn_alpha_per_rad: c.cn_alpha0_per_rad,
                    cp_m: c.cp0_m,
                })
                .collect(),
            cn_alpha_per_rad: st.cn_alpha_per_rad,
            cp_m: st.cp_m,
            lift_off: margin(self.propellant_kg()),
            burnout: margin(0.0),
        })
    }
}

/// Mass dropped at burnout: the separation mass, and the unburnt propellant with it when the
/// stage separates.
fn dropped_kg(s: &StageModel) -> f64 {
    if s.separation_mass_kg > 0.0 {
        s.separation_mass_kg + s.motor.propellant_unburnt_kg
    } else {
        0.0
    }
}

/// Tsiolkovsky figures of one stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealStage {
    pub isp_s: f64,
    pub ignition_mass_kg: f64,
    pub burnout_mass_kg: f64,
    pub delta_v_m_s: f64,
}

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    Ignition {
        stage: usize,
    },
    RailExit,
    Burnout {
        stage: usize,
    },
    MaxQ,
    MaxSpeed,
    MaxMach,
    Apogee,
    /// A recovery device's trigger fired (index into `RocketModel::parachutes`).
    Trigger {
        device: usize,
    },
    /// A device starts to inflate (trigger + lag).
    Deployment {
        device: usize,
    },
    /// A device is fully open (deployment + inflation time).
    Inflated {
        device: usize,
    },
    Impact,
}

impl EventKind {
    pub fn label(&self) -> String {
        match self {
            EventKind::Ignition { stage } => format!("ignition stage {stage}"),
            EventKind::RailExit => "rail exit".into(),
            EventKind::Burnout { stage } => format!("burnout stage {stage}"),
            EventKind::MaxQ => "max q".into(),
            EventKind::MaxSpeed => "max speed".into(),
            EventKind::MaxMach => "max Mach".into(),
            EventKind::Apogee => "apogee".into(),
            EventKind::Trigger { device } => format!("trigger {}", device + 1),
            EventKind::Deployment { device } => format!("deployment {}", device + 1),
            EventKind::Inflated { device } => format!("inflated {}", device + 1),
            EventKind::Impact => "ground impact".into(),
        }
    }
    /// snake_case key for JSON.
    pub fn key(&self) -> String {
        match self {
            EventKind::Ignition { stage } => format!("ignition_stage_{stage}"),
            EventKind::RailExit => "rail_exit".into(),
            EventKind::Burnout { stage } => format!("burnout_stage_{stage}"),
            EventKind::MaxQ => "max_q".into(),
            EventKind::MaxSpeed => "max_speed".into(),
            EventKind::MaxMach => "max_mach".into(),
            EventKind::Apogee => "apogee".into(),
            EventKind::Trigger { device } => format!("trigger_{}", device + 1),
            EventKind::Deployment { device } => format!("deployment_{}", device + 1),
            EventKind::Inflated { device } => format!("inflated_{}", device + 1),
            EventKind::Impact => "impact".into(),
        }
    }
}

/// The state of the flight at an event (serialised without its kind, which the report
/// keys).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FlightEvent {
    #[serde(skip)]
    pub kind: EventKind,
    pub t_s: f64,
    /// Above the site, m.
    pub altitude_m: f64,
    pub east_m: f64,
    pub north_m: f64,
    /// Horizontal distance from the rail, m.
    pub downrange_m: f64,
    /// Inertial speed, m/s.
    pub speed_m_s: f64,
    pub vertical_speed_m_s: f64,
    pub airspeed_m_s: f64,
    pub mach: f64,
    pub q_pa: f64,
    pub mass_kg: f64,
}

/// The rigid body's attitude and rates at a sample (6-DOF only).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Attitude {
    /// Quaternion body-from-NED, scalar first.
    pub quaternion: [f64; 4],
    /// 3-2-1 Euler angles relative to NED: roll φ, pitch θ, yaw (heading) ψ, rad.
    pub roll_rad: f64,
    pub pitch_rad: f64,
    pub yaw_rad: f64,
    /// Body rates p, q, r, rad/s.
    pub p_rad_s: f64,
    pub q_rad_s: f64,
    pub r_rad_s: f64,
}

/// One sample of the trajectory (inputs of the CSV time history).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TrajectoryPoint {
    pub t_s: f64,
    pub east_m: f64,
    pub north_m: f64,
    pub downrange_m: f64,
    /// Above the site, m.
    pub altitude_m: f64,
    /// Inertial speed, m/s.
    pub speed_m_s: f64,
    pub vertical_speed_m_s: f64,
    pub airspeed_m_s: f64,
    pub mach: f64,
    pub q_pa: f64,
    pub mass_kg: f64,
    pub thrust_n: f64,
    /// Zero-α body drag, or the parachute's drag under a canopy, N.
    pub drag_n: f64,
    /// Flight-path angle of the inertial velocity, rad.
    pub gamma_rad: f64,
    /// 6-DOF (off the rail, before a parachute opens): attitude and rates.
    pub attitude: Option<Attitude>,
    /// 6-DOF free flight: angle between the body axis and the airspeed, rad.
    pub alpha_rad: Option<f64>,
    /// With a geometry, before the first deployment: (x_cp(M) − x_cg)/d, calibres.
    pub static_margin_cal: Option<f64>,
    /// Drag area of the recovery system in effect, m² (0 before the first deployment).
    pub drag_area_m2: f64,
    /// The event or phase boundary at this sample, if any.
    pub event: Option<EventKind>,
}

/// ΔV budget of one stage: ideal beside flown, losses split out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageBudget {
    pub stage: usize,
    pub ignition_time_s: f64,
    pub burnout_time_s: f64,
    pub ignition_mass_kg: f64,
    pub burnout_mass_kg: f64,
    pub isp_s: f64,
    pub total_impulse_n_s: f64,
    /// Tsiolkovsky Isp g0 ln(m_ign/m_bo).
    pub delta_v_ideal_m_s: f64,
    /// ∫ T/m dt over the burn.
    pub delta_v_delivered_m_s: f64,
    /// ∫ g sin γ dt over the burn.
    pub gravity_loss_m_s: f64,
    /// ∫ D/m dt over the burn.
    pub drag_loss_m_s: f64,
    /// |v| at burnout − |v| at ignition.
    pub delta_v_flown_m_s: f64,
    /// delivered − gravity − drag − flown: thrust not along the velocity (wind, pitch
    /// programme, angle of attack) and the rail's reaction while held on the pad.
    pub steering_loss_m_s: f64,
}

/// What one recovery device did.
#[derive(Clone, Debug, PartialEq)]
pub struct ParachuteReport {
    pub name: String,
    pub cd_s_m2: f64,
    /// The trigger as written ("apogee", "800 m", "apogee + 2 s", "after drogue + 1 s").
    pub trigger: String,
    pub lag_s: f64,
    pub inflation_s: f64,
    /// When the trigger fired.
    pub triggered: Option<FlightEvent>,
    /// When the device began to inflate (trigger + lag): the deployment.
    pub deployed: Option<FlightEvent>,
    /// When it was fully open, s.
    pub inflated_time_s: Option<f64>,
    /// Descent rate (positive downwards) at the end of the time under this device — when
    /// the next device deploys, or at landing — m/s.
    pub descent_rate_m_s: Option<f64>,
    /// The equilibrium descent speed √(2 m g/(ρ C_D·S)) at that point, m/s.
    pub terminal_speed_m_s: Option<f64>,
    /// Why it never deployed (e.g. a trigger altitude above the apogee).
    pub never_deployed: Option<String>,
}

/// The landing (the ground impact, under parachutes or not).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    pub t_s: f64,
    /// East and north of the rail, m.
    pub east_m: f64,
    pub north_m: f64,
    /// Horizontal distance from the rail, m.
    pub range_m: f64,
    /// Inertial speed and vertical velocity (negative: down), m/s.
    pub speed_m_s: f64,
    pub vertical_speed_m_s: f64,
    /// Horizontal distance from the apogee's ground point to the landing point, m.
    pub drift_m: f64,
    /// The device the rocket landed under (index), if any.
    pub under_device: Option<usize>,
}

/// The static margin at one instant.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct MarginPoint {
    pub t_s: f64,
    pub altitude_m: f64,
    pub mach: f64,
    /// Stations of the CG and the CP, m.
    pub cg_m: f64,
    pub cp_m: f64,
    pub cn_alpha_per_rad: f64,
    /// (x_cp − x_cg)/d, calibres.
    pub margin_cal: f64,
}

/// The static margin over the ascent (lift-off to apogee or the first deployment).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityTrack {
    pub lift_off: MarginPoint,
    pub rail_exit: Option<MarginPoint>,
    pub burnout: Option<MarginPoint>,
    /// The minimum, located exactly (a zero of its rate on the dense output, or a phase
    /// boundary).
    pub minimum: MarginPoint,
}

/// The largest angle of attack of the ascent (6-DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoaPoint {
    pub t_s: f64,
    pub alpha_rad: f64,
    pub altitude_m: f64,
    pub airspeed_m_s: f64,
}

/// Everything one flight produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    pub params: RunParams,
    pub mode: FlightMode,
    /// All events in time order (the maxima only once, at the global maximum).
    pub events: Vec<FlightEvent>,
    pub rail_exit: Option<FlightEvent>,
    pub burnouts: Vec<FlightEvent>,
    pub max_q: FlightEvent,
    pub max_speed: FlightEvent,
    pub max_mach: FlightEvent,
    pub apogee: Option<FlightEvent>,
    pub impact: Option<FlightEvent>,
    pub stages: Vec<StageBudget>,
    pub delta_v_ideal_m_s: f64,
    pub lift_off_mass_kg: f64,
    pub end_time_s: f64,
    /// One report per device of the file, in file order.
    pub parachutes: Vec<ParachuteReport>,
    pub landing: Option<Landing>,
    /// With a geometry.
    pub stability: Option<StabilityTrack>,
    /// 6-DOF.
    pub max_aoa: Option<AoaPoint>,
    pub warnings: Vec<String>,
    pub steps_accepted: usize,
    pub steps_rejected: usize,
    pub rhs_evals: usize,
}

impl Flight {
    /// An event's label with the device names ("deployment of drogue").
    pub fn event_label(&self, k: &EventKind) -> String {
        let name = |d: usize| self.parachutes.get(d).map_or("?", |p| p.name.as_str());
        match k {
            EventKind::Trigger { device } => format!("trigger {}", name(*device)),
            EventKind::Deployment { device } => format!("deploy {}", name(*device)),
            EventKind::Inflated { device } => format!("{} open", name(*device)),
            EventKind::Impact if self.landing.is_some_and(|l| l.under_device.is_some()) => {
                "landing".into()
            }
            other => other.label(),
        }
    }
}

/// The index of each kind of event inside one `dopri5` call.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Ev {
    RailExit,
    RailStall,
    Apogee,
    MaxQ,
    MaxSpeed,
    MaxMach,
    MaxAoa,
    MinMargin,
    Altitude(usize),
    Impact,
}

/// A time-scheduled item of the flight.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Sched {
    Burnout(usize),
    Trigger(usize),
    Deploy(usize),
    Inflated(usize),
}

/// Keep the larger of a running maximum and a candidate.
fn keep_max(best: &mut FlightEvent, cand: FlightEvent, value: impl Fn(&FlightEvent) -> f64) {
    if value(&cand) > value(best) {
        let kind = best.kind;
        *best = cand;
        best.kind = kind;
    }
}

fn update_max(
    q: &mut Option<FlightEvent>,
    s: &mut Option<FlightEvent>,
    m: &mut Option<FlightEvent>,
    e: FlightEvent,
) {
    for (slot, f) in [
        (q, (|e: &FlightEvent| e.q_pa) as fn(&FlightEvent) -> f64),
        (s, |e: &FlightEvent| e.speed_m_s),
        (m, |e: &FlightEvent| e.mach),
    ] {
        match slot {
            None => *slot = Some(e),
            Some(best) => keep_max(best, e, f),
        }
    }
}

/// A trigger as the user wrote it.
fn trigger_text(list: &[Parachute], t: &Trigger) -> String {
    match t {
        Trigger::Apogee => "apogee".into(),
        Trigger::Altitude(h) => format!("{h} m"),
        Trigger::After { event, delay_s } => {
            let e = match event {
                TriggerEvent::RailExit => "rail exit".to_string(),
                TriggerEvent::Burnout => "burnout".to_string(),
                TriggerEvent::Apogee => "apogee".to_string(),
                TriggerEvent::Deployment(k) => list
                    .get(*k)
                    .map_or_else(|| format!("device {}", k + 1), |p| p.name.clone()),
            };
            format!("{e} + {delay_s} s")
        }
    }
}

/// The mutable state of the driver between integration calls.
struct Run<'m> {
    model: &'m RocketModel,
    t: f64,
    y: State,
    on_rail: bool,
    stage: Option<usize>,
    t_ign: f64,
    m_stage_start: f64,
    propellant_start: f64,
    cd: &'m CdLaw,
    area: f64,
    under_chute: Option<usize>,
    chute: ChuteRamp,
    schedule: Vec<(f64, Sched)>,
    reports: Vec<ParachuteReport>,
    apogee: Option<FlightEvent>,
    /// The apogee triggers have fired.
    apogee_fired: bool,
}

impl<'m> Run<'m> {
    fn schedule(&mut self, t: f64, s: Sched) {
        self.schedule.push((t, s));
    }

    /// The next scheduled time after now.
    fn next_scheduled(&self) -> f64 {
        self.schedule
            .iter()
            .map(|(t, _)| *t)
            .fold(f64::INFINITY, f64::min)
    }

    /// Schedule the triggers that follow `ev` (happening at `t`).
    fn follow(&mut self, ev: TriggerEvent, t: f64) {
        let list = &self.model.parachutes;
        let due: Vec<(usize, f64)> = list
            .iter()
            .enumerate()
            .filter(|(i, _)| self.reports[*i].triggered.is_none())
            .filter_map(|(i, p)| match &p.trigger {
                Trigger::After { event, delay_s } if *event == ev => Some((i, *delay_s)),
                _ => None,
            })
            .collect();
        for (i, d) in due {
            if !self.schedule.iter().any(|(_, s)| *s == Sched::Trigger(i)) {
                self.schedule(t + d, Sched::Trigger(i));
            }
        }
    }
}

/// Fly one trajectory. `sink` receives samples every `settings.output_dt_s` and at every
/// phase boundary and terminal event, in increasing time.
pub fn fly(
    model: &RocketModel,
    p: &RunParams,
    settings: &Settings,
    mut sink: Option<&mut dyn FnMut(&TrajectoryPoint)>,
) -> Result<Flight, FlightError> {
    validate_params(model, p)?;
    let mode = settings.mode.unwrap_or_else(|| model.default_mode());
    if mode == FlightMode::SixDof && model.default_mode() != FlightMode::SixDof {
        return Err(FlightError::Input(
            "the 6-DOF flight needs the rocket's geometry ([rocket.nose], [[rocket.fins]], the dry CG and inertia, the stage's grain); this file has none, so only the point mass can fly".into(),
        ));
    }
    let six = mode == FlightMode::SixDof;
    let (se, ce) = p.elevation_rad.sin_cos();
    let (sh, ch) = p.heading_rad.sin_cos();
    let rail_dir = Vector3::new(ce * sh, ce * ch, se);
    let wind = model.wind_for(p);
    let wind_offset_m = match wind.reference() {
        AltitudeReference::Site => 0.0,
        AltitudeReference::SeaLevel => model.site_altitude_m,
    };
    let sound_top_m_s = us1976(
        geometric_to_geopotential_m(ATMOSPHERE_TOP_M),
        model.temperature_offset_k,
    )
    .map(|s| s.speed_of_sound_m_s)
    .unwrap_or(f64::NAN);
    let ideal = model.ideal_budget(p);
    let mut tol = Tolerances {
        rtol: settings.rtol,
        atol: settings.atol,
        ..Tolerances::default()
    };
    let diag = Diagnostics::default();
    let shared = Shared {
        model,
        settings,
        p,
        wind: &wind,
        wind_offset_m,
        rail_dir,
        sound_top_m_s,
        diag: &diag,
        rigid: six,
    };
    let q_rail = quat_from_euler321(0.0, p.elevation_rad, p.heading_rad);
    let mut y0 = State::zeros();
    for i in 0..4 {
        y0[6 + i] = q_rail[i];
    }
    let burn_total: f64 = model.stages.iter().map(|s| s.motor.burn_time_s).sum();
    let t_end = burn_total + settings.t_max_s;
    let mut run = Run {
        model,
        t: 0.0,
        y: y0,
        on_rail: true,
        stage: Some(0),
        t_ign: 0.0,
        m_stage_start: model.lift_off_mass_kg(p.dry_mass_kg),
        propellant_start: model.stages[0].motor.propellant_burnt_kg
            + model.stages[0].motor.propellant_unburnt_kg,
        cd: &model.cd,
        area: model.area_m2,
        under_chute: None,
        chute: ChuteRamp::default(),
        schedule: Vec::with_capacity(8),
        reports: model
            .parachutes
            .iter()
            .map(|c| ParachuteReport {
                name: c.name.clone(),
                cd_s_m2: c.cd_s_m2,
                trigger: trigger_text(&model.parachutes, &c.trigger),
                lag_s: c.lag_s,
                inflation_s: c.inflation_s,
                triggered: None,
                deployed: None,
                inflated_time_s: None,
                descent_rate_m_s: None,
                terminal_speed_m_s: None,
                never_deployed: None,
            })
            .collect(),
        apogee: None,
        apogee_fired: false,
    };
    if let Some(c) = &model.stages[0].cd {
        run.cd = c;
    }
    if let Some(a) = model.stages[0].area_m2 {
        run.area = a;
    }
    run.schedule(model.stages[0].motor.burn_time_s, Sched::Burnout(0));

    let mut last_out = f64::NEG_INFINITY;
    let mut stats = (0usize, 0usize, 0usize);
    let mut events: Vec<FlightEvent> = Vec::new();
    let mut rail_exit = None;
    let mut burnouts = Vec::new();
    let mut impact = None;
    let mut stages_budget = Vec::new();
    let mut warnings = Vec::new();
    // Candidates for the maxima: the extremum events and every phase boundary.
    let mut candidates: Vec<FlightEvent> = Vec::new();
    // Candidates for the minimum static margin and the maximum angle of attack.
    let mut margins: Vec<(f64, State, Phase)> = Vec::new();
    let mut aoas: Vec<(f64, State)> = Vec::new();
    let (mut y_ign, mut t_ign_budget, mut m_ign_budget) = (run.y, 0.0, run.m_stage_start);
    let mut lift_off_margin = None;
    let mut rail_exit_margin = None;
    let mut burnout_margin = None;
    let mut calls = 0usize;
    // The time history holds at most MAX_HISTORY_ROWS rows: the flight stops short of the
    // time the grid would pass it, and is refused there.
    let rows_t = if sink.is_some() {
        settings.max_history_rows as f64 * settings.output_dt_s
    } else {
        f64::INFINITY
    };

    loop {
        if run.t >= rows_t {
            return Err(FlightError::Input(format!(
                "the time history would have more than {} rows (reached at t = {:.3} s with a step of {} s): give a larger --dt",
                settings.max_history_rows, run.t, settings.output_dt_s
            )));
        }
        calls += 1;
        if calls > MAX_CALLS {
            return Err(FlightError::Numerical(format!(
                "the flight needed more than {MAX_CALLS} integration phases (stopped at t = {} s)",
                run.t
            )));
        }
        let phase = if run.on_rail {
            Phase::Rail
        } else if run.under_chute.is_some() {
            Phase::Parachute
        } else if six {
            Phase::RigidBody
        } else {
            Phase::PointMass
        };
        let motor = run.stage.map(|k| (&model.stages[k].motor, run.t_ign));
        let dynamics = shared.dynamics(
            motor,
            run.m_stage_start,
            run.propellant_start,
            run.cd,
            run.area,
            phase,
            run.chute,
        );
        let d = &dynamics;
        let t0 = run.t;
        let ascent = run.apogee.is_none();
        let before_chute =
            run.under_chute.is_none() && run.reports.iter().all(|r| r.deployed.is_none());
        if calls == 1 {
            let e = d.eval(t0, &run.y);
            lift_off_margin = margin_point(d, t0, &run.y, &e);
        }
        if ascent {
            candidates.push(d.event(EventKind::MaxQ, t0, &run.y));
        }
        if before_chute && ascent && model.aero.is_some() {
            margins.push((t0, run.y, phase));
        }
        let rate_cache = RateCache::default();
        let cache = &rate_cache;
        let mut kinds: Vec<Ev> = Vec::with_capacity(10);
        let mut evs: Vec<Event<'_, N_STATE>> = Vec::with_capacity(10);
        let rail_len = model.rail_travel_m.max(MIN_RAIL_M);
        if run.on_rail {
            kinds.push(Ev::RailExit);
            evs.push(Event::new(
                "rail exit",
                Direction::Rising,
                true,
                move |_t, y: &State| {
                    y[0] * rail_dir.x + y[1] * rail_dir.y + y[2] * rail_dir.z - rail_len
                },
            ));
            kinds.push(Ev::RailStall);
            evs.push(Event::new(
                "rail stall",
                Direction::Falling,
                true,
                move |_t, y: &State| {
                    y[3] * rail_dir.x + y[4] * rail_dir.y + y[5] * rail_dir.z + 1e-6
                },
            ));
        }
        if !run.on_rail && (run.apogee.is_none() || run.stage.is_some()) {
            kinds.push(Ev::Apogee);
            evs.push(Event::new(
                "apogee",
                Direction::Falling,
                true,
                |_t, y: &State| y[5],
            ));
        }
        if ascent {
            kinds.push(Ev::MaxQ);
            evs.push(Event::new(
                "max q",
                Direction::Falling,
                false,
                move |t, y: &State| cache.get(d, t, y)[1],
            ));
            kinds.push(Ev::MaxSpeed);
            evs.push(Event::new(
                "max speed",
                Direction::Falling,
                false,
                move |t, y: &State| cache.get(d, t, y)[0],
            ));
            kinds.push(Ev::MaxMach);
            evs.push(Event::new(
                "max Mach",
                Direction::Falling,
                false,
                move |t, y: &State| cache.get(d, t, y)[2],
            ));
            if phase == Phase::RigidBody {
                kinds.push(Ev::MaxAoa);
                evs.push(Event::new(
                    "max alpha",
                    Direction::Falling,
                    false,
                    move |t, y: &State| cache.get(d, t, y)[3],
                ));
            }
            if before_chute && model.aero.is_some() && model.mass.is_some() {
                kinds.push(Ev::MinMargin);
                evs.push(Event::new(
                    "min margin",
                    Direction::Rising,
                    false,
                    move |t, y: &State| cache.get(d, t, y)[4],
                ));
            }
        }
        if !run.on_rail {
            for (i, c) in model.parachutes.iter().enumerate() {
                if let Trigger::Altitude(h) = c.trigger {
                    if run.reports[i].triggered.is_none() {
                        kinds.push(Ev::Altitude(i));
                        evs.push(Event::new(
                            "trigger altitude",
                            Direction::Falling,
                            true,
                            move |_t, y: &State| y[2] - h,
                        ));
                    }
                }
            }
            kinds.push(Ev::Impact);
            evs.push(Event::new(
                "ground impact",
                Direction::Falling,
                true,
                |_t, y: &State| y[2],
            ));
        }
        let mut sys = |t: f64, y: &State| d.rhs(t, y);
        // Stop at the next knot of the thrust curve (a kink of the right-hand side: a
        // restart costs less than the rejected steps), the next scheduled item, or the end.
        let knot = motor
            .and_then(|(m, ti)| m.knots_s().iter().map(|k| k + ti).find(|&k| k > t0 + 1e-9))
            .unwrap_or(f64::INFINITY);
        let t_stop = run.next_scheduled().min(knot).min(t_end).min(rows_t);
        let output = if sink.is_some() {
            Output::Grid {
                origin: 0.0,
                dt: settings.output_dt_s,
            }
        } else {
            Output::None
        };
        if let Some(s) = sink.as_mut() {
            if t0 > last_out {
                last_out = t0;
                s(&d.point(t0, &run.y, None));
            }
        }
        // The whole flight shares one step budget (a bound known before the flight starts).
        tol.max_steps = settings.max_steps.saturating_sub(stats.0 + stats.1).max(1);
        let result = if t_stop > t0 {
            let mut observer = |tt: f64, yy: &State| {
                if let Some(s) = sink.as_mut() {
                    if tt > last_out + 1e-9 * settings.output_dt_s {
                        last_out = tt;
                        s(&d.point(tt, yy, None));
                    }
                }
            };
            dopri5(
                &mut sys,
                t0,
                run.y,
                t_stop,
                &tol,
                &mut evs,
                output,
                &mut observer,
            )
            .map_err(|e| numerical_error(e, &diag, settings.max_steps))?
        } else {
            // Scheduled items due now (a zero lag, a zero inflation time).
            crate::integrate::Solution {
                t: t0,
                y: run.y,
                events: Vec::new(),
                stats: Default::default(),
                terminated_by: None,
            }
        };
        drop(evs);
        stats.0 += result.stats.accepted;
        stats.1 += result.stats.rejected;
        stats.2 += result.stats.rhs_evals;
        if !result.y.iter().all(|v| v.is_finite()) {
            return Err(numerical_error(
                IntegrateError::NonFinite { t: result.t },
                &diag,
                settings.max_steps,
            ));
        }
        for hit in &result.events {
            match kinds[hit.index] {
                Ev::MaxQ | Ev::MaxSpeed | Ev::MaxMach => {
                    candidates.push(d.event(EventKind::MaxQ, hit.t, &hit.y));
                }
                Ev::MaxAoa => aoas.push((hit.t, hit.y)),
                Ev::MinMargin => margins.push((hit.t, hit.y, phase)),
                _ => {}
            }
        }
        run.t = result.t;
        run.y = result.y;
        let t = run.t;
        let y = run.y;
        if ascent {
            candidates.push(d.event(EventKind::MaxQ, t, &y));
        }
        if before_chute && ascent && model.aero.is_some() {
            margins.push((t, y, phase));
        }
        if phase == Phase::RigidBody && ascent {
            aoas.push((t, y));
        }
        // What stopped the integration: a terminal event, or the scheduled time.
        let terminal = result.terminated_by.map(|i| kinds[i]);
        let mut label: Option<EventKind> = None;
        match terminal {
            Some(Ev::RailExit) => {
                let e = d.event(EventKind::RailExit, t, &y);
                rail_exit = Some(e);
                rail_exit_margin = margin_point(d, t, &y, &d.eval(t, &y));
                events.push(e);
                run.on_rail = false;
                label = Some(EventKind::RailExit);
                run.follow(TriggerEvent::RailExit, t);
            }
            Some(Ev::RailStall) => {
                return Err(FlightError::Infeasible(format!(
                    "the rocket does not leave the rail: it stops after {:.3} m of the {:.3} m it must travel along the rail, at t = {:.3} s",
                    y[0] * rail_dir.x + y[1] * rail_dir.y + y[2] * rail_dir.z,
                    model.rail_travel_m,
                    t
                )));
            }
            Some(Ev::Apogee) => {
                let e = d.event(EventKind::Apogee, t, &y);
                if run.apogee.is_none_or(|a| e.altitude_m > a.altitude_m) {
                    run.apogee = Some(e);
                }
                label = Some(EventKind::Apogee);
                // The recovery system waits for the apogee of the coast (a zero of the
                // vertical speed during a burn is handed over at burnout, below).
                if run.stage.is_none() {
                    fire_apogee(&mut run, d, t, &y);
                }
            }
            Some(Ev::Altitude(i)) => {
                label = Some(EventKind::Trigger { device: i });
                fire_trigger(&mut run, d, i, t, &y);
            }
            Some(Ev::Impact) => {
                let e = d.event(EventKind::Impact, t, &y);
                impact = Some(e);
                if let Some(k) = run.stage {
                    warnings.push(format!(
                        "ground impact at t = {t:.3} s during the burn of stage {}",
                        k + 1
                    ));
                }
                if let Some(s) = sink.as_mut() {
                    if t > last_out {
                        s(&d.point(t, &y, Some(EventKind::Impact)));
                    }
                }
                break;
            }
            _ => {}
        }
        // Scheduled items due now, in time order (each may schedule more, at now or later).
        let mut guard = 0;
        loop {
            guard += 1;
            let due = run
                .schedule
                .iter()
                .enumerate()
                .filter(|(_, (ts, _))| *ts <= t)
                .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
                .map(|(i, _)| i);
            let Some(idx) = due else { break };
            if guard > 4 * (model.parachutes.len() + model.stages.len()) + 8 {
                break;
            }
            let (_, item) = run.schedule.remove(idx);
            match item {
                Sched::Burnout(k) => {
                    let e = d.event(EventKind::Burnout { stage: k + 1 }, t, &y);
                    if run.on_rail {
                        warnings.push(format!(
                            "stage {} burns out at t = {t:.3} s while still on the rail",
                            k + 1
                        ));
                    }
                    burnouts.push(e);
                    events.push(e);
                    label.get_or_insert(EventKind::Burnout { stage: k + 1 });
                    if k + 1 == model.stages.len() {
                        burnout_margin = margin_point(d, t, &y, &d.eval(t, &y));
                    }
                    let st = &model.stages[k];
                    let m_bo = m_ign_budget - st.motor.propellant_burnt_kg;
                    let speed = |y: &State| (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]).sqrt();
                    let delivered = y[15] - y_ign[15];
                    let grav = y[13] - y_ign[13];
                    let drag = y[14] - y_ign[14];
                    let flown = speed(&y) - speed(&y_ign);
                    stages_budget.push(StageBudget {
                        stage: k + 1,
                        ignition_time_s: t_ign_budget,
                        burnout_time_s: t,
                        ignition_mass_kg: m_ign_budget,
                        burnout_mass_kg: m_bo,
                        isp_s: ideal[k].isp_s,
                        total_impulse_n_s: st.motor.total_impulse_n_s * p.thrust_scale,
                        delta_v_ideal_m_s: ideal[k].delta_v_m_s,
                        delta_v_delivered_m_s: delivered,
                        gravity_loss_m_s: grav,
                        drag_loss_m_s: drag,
                        delta_v_flown_m_s: flown,
                        steering_loss_m_s: delivered - grav - drag - flown,
                    });
                    let m_next = m_bo - dropped_kg(st);
                    if k + 1 < model.stages.len() {
                        let next = &model.stages[k + 1];
                        run.stage = Some(k + 1);
                        run.t_ign = t;
                        run.m_stage_start = m_next;
                        run.propellant_start =
                            next.motor.propellant_burnt_kg + next.motor.propellant_unburnt_kg;
                        if let Some(c) = &next.cd {
                            run.cd = c;
                        }
                        if let Some(a) = next.area_m2 {
                            run.area = a;
                        }
                        run.schedule(t + next.motor.burn_time_s, Sched::Burnout(k + 1));
                        let dn = shared.dynamics(
                            Some((&next.motor, t)),
                            m_next,
                            run.propellant_start,
                            run.cd,
                            run.area,
                            phase,
                            run.chute,
                        );
                        events.push(dn.event(EventKind::Ignition { stage: k + 2 }, t, &y));
                        y_ign = y;
                        t_ign_budget = t;
                        m_ign_budget = m_next;
                    } else {
                        run.stage = None;
                        run.m_stage_start = m_next;
                        run.propellant_start = 0.0;
                        // Still climbing at burnout: an apogee seen during the burn was not
                        // the last one; already falling: it was, and the recovery system
                        // fires now.
                        if y[5] > 0.0 && run.apogee.is_some() {
                            run.apogee = None;
                        } else if run.apogee.is_some() {
                            warnings.push(format!(
                                "the apogee came during the burn; the apogee triggers fire at burnout (t = {t:.3} s)"
                            ));
                            fire_apogee(&mut run, d, t, &y);
                        }
                        if run.on_rail
                            && y[3] * rail_dir.x + y[4] * rail_dir.y + y[5] * rail_dir.z <= 0.0
                        {
                            return Err(FlightError::Infeasible(format!(
                                "the rocket does not leave the rail: its thrust never exceeds the weight component along the rail ({:.1} N at lift-off)",
                                model.lift_off_mass_kg(p.dry_mass_kg) * G0_M_S2 * p.elevation_rad.sin()
                            )));
                        }
                        run.follow(TriggerEvent::Burnout, t);
                    }
                }
                Sched::Trigger(i) => {
                    label.get_or_insert(EventKind::Trigger { device: i });
                    fire_trigger(&mut run, d, i, t, &y);
                }
                Sched::Deploy(i) => {
                    label.get_or_insert(EventKind::Deployment { device: i });
                    let e = d.event(EventKind::Deployment { device: i }, t, &y);
                    events.push(e);
                    // The device before this one ends here.
                    if let Some(prev) = run.under_chute {
                        close_phase(&mut run, d, prev, t, &y);
                    }
                    let from = match run.under_chute {
                        Some(_) => run.chute.area_m2(t),
                        None => {
                            let ev = d.eval(t, &y);
                            p.cd_scale * run.cd.cd(ev.mach) * run.area
                        }
                    };
                    let c = &model.parachutes[i];
                    run.chute = ChuteRamp {
                        from_m2: from,
                        to_m2: c.cd_s_m2,
                        t0_s: t,
                        t1_s: t + c.inflation_s,
                    };
                    run.under_chute = Some(i);
                    run.reports[i].deployed = Some(e);
                    // The point mass under a canopy does not rotate.
                    for k in 10..13 {
                        run.y[k] = 0.0;
                    }
                    run.schedule(t + c.inflation_s, Sched::Inflated(i));
                    run.follow(TriggerEvent::Deployment(i), t);
                }
                Sched::Inflated(i) => {
                    if run.reports[i].inflated_time_s.is_none() {
                        run.reports[i].inflated_time_s = Some(t);
                        if model.parachutes[i].inflation_s > 0.0 {
                            events.push(d.event(EventKind::Inflated { device: i }, t, &y));
                        }
                    }
                }
            }
        }
        if let Some(s) = sink.as_mut() {
            if t > last_out {
                last_out = t;
                s(&d.point(t, &y, label));
            }
        }
        if t >= t_end && terminal.is_none() {
            if run.on_rail {
                return Err(FlightError::Infeasible(format!(
                    "the rocket does not leave the rail: after {t:.3} s (--t-max after burnout) it has travelled {:.3} m of the {:.3} m",
                    y[0] * rail_dir.x + y[1] * rail_dir.y + y[2] * rail_dir.z,
                    model.rail_travel_m
                )));
            }
            warnings.push(format!(
                "no ground impact within {} s of flight; the flight was stopped there",
                settings.t_max_s
            ));
            break;
        }
    }

    // The device the rocket landed under ends at the landing.
    let end_t = run.t;
    let end_y = run.y;
    if let Some(i) = run.under_chute {
        let dd = shared.dynamics(
            run.stage.map(|k| (&model.stages[k].motor, run.t_ign)),
            run.m_stage_start,
            run.propellant_start,
            run.cd,
            run.area,
            Phase::Parachute,
            run.chute,
        );
        close_phase(&mut run, &dd, i, end_t, &end_y);
    }
    let apogee = run.apogee;
    if let Some(a) = apogee {
        events.push(a);
    }
    for (i, r) in run.reports.iter_mut().enumerate() {
        if r.deployed.is_some() {
            continue;
        }
        let why = match (&model.parachutes[i].trigger, apogee, r.triggered) {
            (Trigger::Altitude(h), Some(a), None) if *h >= a.altitude_m => format!(
                "its trigger altitude {h} m is above the apogee {:.1} m",
                a.altitude_m
            ),
            (_, _, Some(tr)) => format!(
                "triggered at t = {:.3} s, but the rocket landed before the {} s lag ended",
                tr.t_s, model.parachutes[i].lag_s
            ),
            _ => "its trigger never came before the landing".to_string(),
        };
        warnings.push(format!("parachute `{}` never deployed: {why}", r.name));
        r.never_deployed = Some(why);
    }

    // The maxima of the ascent (to apogee); beyond it the descent would set them.
    let t_top = apogee.map_or(f64::INFINITY, |a| a.t_s);
    let (mut max_q, mut max_speed, mut max_mach) = (None, None, None);
    for c in candidates.iter().filter(|c| c.t_s <= t_top) {
        update_max(&mut max_q, &mut max_speed, &mut max_mach, *c);
    }
    let (max_q, max_speed, max_mach) = match (max_q, max_speed, max_mach) {
        (Some(a), Some(b), Some(c)) => (
            FlightEvent {
                kind: EventKind::MaxQ,
                ..a
            },
            FlightEvent {
                kind: EventKind::MaxSpeed,
                ..b
            },
            FlightEvent {
                kind: EventKind::MaxMach,
                ..c
            },
        ),
        _ => return Err(FlightError::Numerical("no flight was integrated".into())),
    };
    let max_mach_seen = candidates.iter().map(|c| c.mach).fold(0.0, f64::max);
    if settings.drag {
        let mut cds = vec![&model.cd];
        cds.extend(model.stages.iter().filter_map(|s| s.cd.as_ref()));
        for c in cds {
            if let Some((lo, hi)) = c.mach_range() {
                if max_mach_seen > hi {
                    warnings.push(format!(
                        "the flight reaches Mach {max_mach_seen:.3}, beyond the drag table (Mach {lo} … {hi}); C_D is held at its last value there"
                    ));
                }
            }
        }
    }
    if let Some(h) = diag.wind_outside_m.get() {
        let (lo, hi) = wind.altitude_range_m();
        warnings.push(format!(
            "the flight reaches {:.1} m ({}), outside the wind table ({lo} … {hi} m); the wind is held at the nearest row there",
            h,
            match wind.reference() {
                AltitudeReference::Site => "above the site",
                AltitudeReference::SeaLevel => "above sea level",
            }
        ));
    }
    if diag.below_floor.get() {
        warnings.push(
            "the flight went below the US1976 floor (−5 km geopotential); the air there was held at the floor's values".into(),
        );
    }
    events.push(max_q);
    events.push(max_speed);
    events.push(max_mach);
    if let Some(i) = impact {
        events.push(i);
    }
    events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));

    let landing = impact.map(|i| {
        let (ae, an) = apogee.map_or((0.0, 0.0), |a| (a.east_m, a.north_m));
        Landing {
            t_s: i.t_s,
            east_m: i.east_m,
            north_m: i.north_m,
            range_m: i.downrange_m,
            speed_m_s: i.speed_m_s,
            vertical_speed_m_s: i.vertical_speed_m_s,
            drift_m: (i.east_m - ae).hypot(i.north_m - an),
            under_device: run.under_chute,
        }
    });
    let stability = stability_track(
        &shared,
        lift_off_margin,
        rail_exit_margin,
        burnout_margin,
        &margins,
    );
    let max_aoa = max_alpha(&shared, &aoas, t_top, rail_exit.map(|r| r.airspeed_m_s));
    Ok(Flight {
        params: *p,
        mode,
        events,
        rail_exit,
        burnouts,
        max_q,
        max_speed,
        max_mach,
        apogee,
        impact,
        delta_v_ideal_m_s: ideal.iter().map(|s| s.delta_v_m_s).sum(),
        stages: stages_budget,
        lift_off_mass_kg: model.lift_off_mass_kg(p.dry_mass_kg),
        end_time_s: run.t,
        parachutes: run.reports,
        landing,
        stability,
        max_aoa,
        warnings,
        steps_accepted: stats.0,
        steps_rejected: stats.1,
        rhs_evals: stats.2,
    })
}

/// What every phase of one flight shares.
struct Shared<'a> {
    model: &'a RocketModel,
    settings: &'a Settings,
    p: &'a RunParams,
    wind: &'a WindProfile,
    wind_offset_m: f64,
    rail_dir: Vector3<f64>,
    sound_top_m_s: f64,
    diag: &'a Diagnostics,
    rigid: bool,
}

impl<'a> Shared<'a> {
    /// The right-hand side of one phase.
    #[allow(clippy::too_many_arguments)]
    fn dynamics(
        &self,
        motor: Option<(&'a Motor, f64)>,
        m_start_kg: f64,
        propellant_start_kg: f64,
        cd: &'a CdLaw,
        area_m2: f64,
        phase: Phase,
        chute: ChuteRamp,
    ) -> Dynamics<'a> {
        Dynamics {
            model: self.model,
            settings: self.settings,
            p: self.p,
            wind: self.wind,
            wind_offset_m: self.wind_offset_m,
            rail_dir: self.rail_dir,
            sound_top_m_s: self.sound_top_m_s,
            motor,
            m_start_kg,
            propellant_start_kg,
            cd,
            area_m2,
            phase,
            rigid: self.rigid,
            chute,
            diag: self.diag,
        }
    }

    /// The single stage of a rocket with a geometry at time t (burning or burnt out), in
    /// `phase`: to re-evaluate the candidates of the margin and angle-of-attack extrema.
    fn first_stage(&self, t: f64, phase: Phase) -> Dynamics<'a> {
        let m = self.model;
        let st = &m.stages[0];
        self.dynamics(
            (t < st.motor.burn_time_s).then_some((&st.motor, 0.0)),
            m.lift_off_mass_kg(self.p.dry_mass_kg),
            st.motor.propellant_burnt_kg + st.motor.propellant_unburnt_kg,
            &m.cd,
            m.area_m2,
            phase,
            ChuteRamp::default(),
        )
    }
}

/// The apogee's triggers fire (once).
fn fire_apogee(run: &mut Run<'_>, d: &Dynamics<'_>, t: f64, y: &State) {
    if run.apogee_fired {
        return;
    }
    run.apogee_fired = true;
    for i in 0..run.model.parachutes.len() {
        if run.model.parachutes[i].trigger == Trigger::Apogee {
            fire_trigger(run, d, i, t, y);
        }
    }
    run.follow(TriggerEvent::Apogee, t);
}

/// Device `i`'s trigger fires at `t`: record it, schedule its deployment after the lag.
fn fire_trigger(run: &mut Run<'_>, d: &Dynamics<'_>, i: usize, t: f64, y: &State) {
    if run.reports[i].triggered.is_some() {
        return;
    }
    run.reports[i].triggered = Some(d.event(EventKind::Trigger { device: i }, t, y));
    let lag = run.model.parachutes[i].lag_s;
    run.schedule(t + lag, Sched::Deploy(i));
}

/// The descent under device `i` ends at (t, y): its descent rate there, and the
/// equilibrium speed √(2 m g/(ρ C_D·S)).
fn close_phase(run: &mut Run<'_>, d: &Dynamics<'_>, i: usize, t: f64, y: &State) {
    let e = d.eval(t, y);
    let s = run.model.parachutes[i].cd_s_m2;
    run.reports[i].descent_rate_m_s = Some(-y[5]);
    run.reports[i].terminal_speed_m_s = if e.rho > 0.0 {
        Some((2.0 * e.mass_kg * e.g_m_s2 / (e.rho * s)).sqrt())
    } else {
        None
    };
}

/// The static margin at (t, y) as a [`MarginPoint`] (with a geometry).
fn margin_point(d: &Dynamics<'_>, t: f64, y: &State, e: &Eval) -> Option<MarginPoint> {
    let (m, cp, cg, cn) = d.static_margin_cal(e)?;
    Some(MarginPoint {
        t_s: t,
        altitude_m: y[2],
        mach: e.mach,
        cg_m: cg,
        cp_m: cp,
        cn_alpha_per_rad: cn,
        margin_cal: m,
    })
}

/// The margin at lift-off, rail exit, burnout, and its minimum over the candidates.
fn stability_track(
    shared: &Shared<'_>,
    lift_off: Option<MarginPoint>,
    rail_exit: Option<MarginPoint>,
    burnout: Option<MarginPoint>,
    candidates: &[(f64, State, Phase)],
) -> Option<StabilityTrack> {
    let lift_off = lift_off?;
    let mut minimum = lift_off;
    let evaluated = candidates.iter().filter_map(|(t, y, phase)| {
        let d = shared.first_stage(*t, *phase);
        margin_point(&d, *t, y, &d.eval(*t, y))
    });
    for mp in evaluated.chain([rail_exit, burnout].into_iter().flatten()) {
        if mp.margin_cal < minimum.margin_cal {
            minimum = mp;
        }
    }
    Some(StabilityTrack {
        lift_off,
        rail_exit,
        burnout,
        minimum,
    })
}

/// The largest angle of attack among the candidates of the ascent, counted only while the
/// airspeed is at least the rail-exit speed: below it (the coast into apogee) the fins no
/// longer hold the nose into the wind and α runs to 90° as V → 0, which says nothing about
/// the design (the same speed is the one the stability criteria are stated at). With no rail
/// exit (still on the rail) nothing is reported.
fn max_alpha(
    shared: &Shared<'_>,
    candidates: &[(f64, State)],
    t_top: f64,
    rail_exit_speed_m_s: Option<f64>,
) -> Option<AoaPoint> {
    let v_min = rail_exit_speed_m_s?;
    let mut best: Option<AoaPoint> = None;
    for (t, y) in candidates.iter().filter(|(t, _)| *t <= t_top) {
        let d = shared.first_stage(*t, Phase::RigidBody);
        let e = d.eval(*t, y);
        if e.airspeed < v_min {
            continue;
        }
        if let Some(a) = d.alpha_rad(y, &e) {
            if best.is_none_or(|b| a > b.alpha_rad) {
                best = Some(AoaPoint {
                    t_s: *t,
                    alpha_rad: a,
                    altitude_m: y[2],
                    airspeed_m_s: e.airspeed,
                });
            }
        }
    }
    best
}

/// Most rows of a time history (`-o`): 10⁶ rows are about 250 MB of CSV, 10⁴ s of flight at
/// the default 0.01 s.
pub const MAX_HISTORY_ROWS: usize = 1_000_000;

/// Most integrator steps (accepted plus rejected) of one flight, all its segments together.
/// A nominal flight takes a few hundred to a few thousand (Calisto's 6-DOF flight: about
/// 600); a flight that needs more is stiff beyond what the model describes (a body spinning
/// at thousands of radians per second after an absurd thrust, mass or inertia), and would
/// otherwise run for hours.
pub const MAX_FLIGHT_STEPS: usize = 200_000;

/// An integration failure, naming the quantity that became non-finite when one did.
fn numerical_error(e: IntegrateError, diag: &Diagnostics, max_steps: usize) -> FlightError {
    match (e, diag.non_finite.get()) {
        (IntegrateError::MaxSteps { t }, _) => FlightError::Numerical(format!(
            "the integrator needed more than {max_steps} steps and stopped at t = {t:.6} s: the flight is too stiff to integrate (a body spinning or oscillating thousands of times a second); check the thrust, masses and inertias"
        )),
        (IntegrateError::NonFinite { t }, Some((what, tq))) => FlightError::Numerical(format!(
            "the {what} became non-finite at t = {tq:.6} s (the integration stopped at t = {t:.6} s); check the motor, drag and dispersion values"
        )),
        (e, _) => FlightError::from(e),
    }
}

impl<'a> Dynamics<'a> {
    pub(crate) fn event(&self, kind: EventKind, t: f64, y: &State) -> FlightEvent {
        let e = self.eval(t, y);
        let v = Vector3::new(y[3], y[4], y[5]);
        FlightEvent {
            kind,
            t_s: t,
            altitude_m: y[2],
            east_m: y[0],
            north_m: y[1],
            downrange_m: y[0].hypot(y[1]),
            speed_m_s: v.norm(),
            vertical_speed_m_s: y[5],
            airspeed_m_s: e.airspeed,
            mach: e.mach,
            q_pa: e.q_pa,
            mass_kg: e.mass_kg,
        }
    }

    pub(crate) fn point(&self, t: f64, y: &State, event: Option<EventKind>) -> TrajectoryPoint {
        let e = self.eval(t, y);
        let horiz = y[3].hypot(y[4]);
        let attitude = (self.phase == Phase::RigidBody).then(|| {
            let q = quat(y);
            let n = q.norm();
            let (roll, pitch, yaw) = euler321_from_quat(&q);
            Attitude {
                quaternion: [q[0] / n, q[1] / n, q[2] / n, q[3] / n],
                roll_rad: roll,
                pitch_rad: pitch,
                yaw_rad: yaw,
                p_rad_s: y[10],
                q_rad_s: y[11],
                r_rad_s: y[12],
            }
        });
        let before_chute = self.phase != Phase::Parachute && self.chute == ChuteRamp::default();
        TrajectoryPoint {
            t_s: t,
            east_m: y[0],
            north_m: y[1],
            downrange_m: y[0].hypot(y[1]),
            altitude_m: y[2],
            speed_m_s: (horiz * horiz + y[5] * y[5]).sqrt(),
            vertical_speed_m_s: y[5],
            airspeed_m_s: e.airspeed,
            mach: e.mach,
            q_pa: e.q_pa,
            mass_kg: e.mass_kg,
            thrust_n: e.thrust_n,
            drag_n: e.drag_n,
            gamma_rad: if horiz == 0.0 && y[5] == 0.0 {
                self.p.elevation_rad
            } else {
                y[5].atan2(horiz)
            },
            attitude,
            alpha_rad: self.alpha_rad(y, &e),
            static_margin_cal: if before_chute {
                self.static_margin_cal(&e).map(|m| m.0)
            } else {
                None
            },
            drag_area_m2: e.drag_area_m2,
            event,
        }
    }

    /// The body axis (ENU) at a state (the rail direction on the rail).
    pub fn body_axis(&self, y: &State) -> Vector3<f64> {
        body_x_enu(&dcm_body_from_ned(&quat(y)))
    }
}

/// Check the parameters of one flight (a Monte Carlo sample may fall outside the physical
/// range; such a run fails). The bounds are the vehicle file's for the same quantity; the
/// elevation may exceed 90° here: the rail then leans over the other way (the same rail as
/// 180° − θ at the opposite heading).
pub fn validate_params(model: &RocketModel, p: &RunParams) -> Result<(), FlightError> {
    let bad = |what: &str, v: f64, range: &str| {
        Err(FlightError::Input(format!(
            "{what} = {v} is outside the physical range {range}"
        )))
    };
    if !(p.thrust_scale.is_finite() && p.thrust_scale > 0.0) {
        return bad("thrust scale", p.thrust_scale, "(0, ∞)");
    }
    if !(p.cd_scale.is_finite() && p.cd_scale >= 0.0) {
        return bad("Cd scale", p.cd_scale, "[0, ∞)");
    }
    let separated: f64 = model.stages.iter().map(|s| s.separation_mass_kg).sum();
    if !(p.dry_mass_kg.is_finite() && p.dry_mass_kg > separated) {
        return bad(
            "dry mass (kg)",
            p.dry_mass_kg,
            &format!("({separated} kg, ∞): above the separation masses"),
        );
    }
    if !(p.elevation_rad > 0.0 && p.elevation_rad < std::f64::consts::PI) {
        return bad(
            "launch elevation (deg)",
            p.elevation_rad.to_degrees(),
            "(0°, 180°)",
        );
    }
    if !p.heading_rad.is_finite() {
        return bad("heading (deg)", p.heading_rad.to_degrees(), "finite");
    }
    if !(p.wind_speed_m_s.is_finite() && (0.0..=100.0).contains(&p.wind_speed_m_s)) {
        return bad(
            "wind speed (m/s)",
            p.wind_speed_m_s,
            "[0, 100] m/s (the file's bounds)",
        );
    }
    if !p.wind_from_rad.is_finite() {
        return bad(
            "wind direction (deg)",
            p.wind_from_rad.to_degrees(),
            "finite",
        );
    }
    if !(p.wind_scale.is_finite() && p.wind_scale >= 0.0) {
        return bad("wind scale", p.wind_scale, "[0, ∞)");
    }
    let fastest = if model.wind.is_constant() {
        p.wind_speed_m_s
    } else {
        model
            .wind
            .rows()
            .iter()
            .map(|r| r.speed_m_s)
            .fold(0.0, f64::max)
    } * p.wind_scale;
    if fastest > 100.0 {
        return bad(
            "the fastest wind of the scaled profile (m/s)",
            fastest,
            "[0, 100] m/s (the file's bounds)",
        );
    }
    if !p.wind_direction_offset_rad.is_finite() {
        return bad(
            "wind direction offset (deg)",
            p.wind_direction_offset_rad.to_degrees(),
            "finite",
        );
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::{Drag, Launch, Stage};
    use crate::physics::wind::WindProfile;

    pub(crate) fn bella_lui() -> Rocket {
        // rocket_reference.md §1: RocketPy test_bella_lui_rocket.py and the K828FJ .eng
        // (RocketPy, MIT licence): 19.051 → 18.227 kg, curve cut at 2.43 s, Cd(M) table,
        // 156 mm body, 4.2 m rail at 89°, heading 45°, site 407 m.
        Rocket {
            name: "Bella Lui".into(),
            description: None,
            source: Default::default(),
            diameter_m: 0.156,
            area_m2: std::f64::consts::PI * 0.078 * 0.078,
            dry_mass_kg: 18.227,
            drag: Drag::Table {
                mach: vec![0.01, 0.02, 0.04, 0.28, 0.29, 0.45, 0.49],
                cd: vec![0.51, 0.46, 0.43, 0.43, 0.44, 0.44, 0.46],
                file: Default::default(),
            },
            stages: vec![Stage {
                thrust: Thrust::Curve {
                    t_s: super::super::motor::tests::K828_T.to_vec(),
                    thrust_n: super::super::motor::tests::K828_F.to_vec(),
                },
                propellant_mass_kg: 0.824,
                burn_time_s: 2.43,
                separation_mass_kg: 0.0,
                motor_name: Some("K828FJ".into()),
                motor_file: None,
                drag: None,
                diameter_m: None,
                grain: None,
            }],
            launch: Launch {
                altitude_m: 407.0,
                rail_length_m: 4.2,
                elevation_rad: 89f64.to_radians(),
                heading_rad: 45f64.to_radians(),
                wind: WindProfile::calm(),
                pitch_program: vec![],
                temperature_offset_k: 0.0,
            },
            dispersion: None,
            geometry: None,
            parachutes: vec![],
            warnings: vec![],
        }
    }

    /// Constant thrust 30 kN, Isp 250 s, 1000 kg → 400 kg, vertical, no drag, g = g0.
    pub(crate) fn vacuum_rocket() -> Rocket {
        let mut r = bella_lui();
        r.dry_mass_kg = 400.0;
        r.drag = Drag::Constant(0.0);
        r.stages = vec![Stage {
            thrust: Thrust::Constant {
                thrust_n: 30_000.0,
                isp_s: 250.0,
            },
            propellant_mass_kg: 600.0,
            burn_time_s: 600.0 * 250.0 * G0_M_S2 / 30_000.0,
            separation_mass_kg: 0.0,
            motor_name: None,
            motor_file: None,
            drag: None,
            diameter_m: None,
            grain: None,
        }];
        r.launch.altitude_m = 0.0;
        r.launch.elevation_rad = std::f64::consts::FRAC_PI_2;
        r.launch.rail_length_m = 10.0;
        r
    }

    #[test]
    fn vacuum_vertical_constant_thrust_matches_closed_form() {
        let model = RocketModel::new(&vacuum_rocket()).unwrap();
        let s = Settings {
            gravity: Gravity::Constant,
            drag: false,
            rtol: 1e-12,
            atol: 1e-12,
            ..Settings::default()
        };
        let f = fly(&model, &model.nominal, &s, None).unwrap();
        let (m0, mf, t, c) = (1000.0, 400.0, 30_000.0, 250.0 * G0_M_S2);
        let mdot = t / c;
        let tb = (m0 - mf) / mdot;
        let v_exact = c * (m0 / mf).ln() - G0_M_S2 * tb;
        let h_exact = c * tb - c * mf / mdot * (m0 / mf).ln() - 0.5 * G0_M_S2 * tb * tb;
        let bo = f.burnouts[0];
        assert!((bo.t_s - tb).abs() < 1e-12 * tb);
        assert!(
            (bo.speed_m_s - v_exact).abs() < 1e-9 * v_exact,
            "{} vs {v_exact}",
            bo.speed_m_s
        );
        assert!(
            (bo.altitude_m - h_exact).abs() < 1e-9 * h_exact,
            "{} vs {h_exact}",
            bo.altitude_m
        );
        let b = f.stages[0];
        assert!((b.delta_v_ideal_m_s - G0_M_S2 * tb - bo.speed_m_s).abs() < 1e-9 * v_exact);
        assert!((b.delta_v_delivered_m_s - b.delta_v_ideal_m_s).abs() < 1e-9 * v_exact);
        assert!((b.gravity_loss_m_s - G0_M_S2 * tb).abs() < 1e-9 * G0_M_S2 * tb);
        assert_eq!(b.drag_loss_m_s, 0.0);
        // Coast: apogee h_bo + v²/2g.
        let ap = f.apogee.unwrap();
        let h_ap = h_exact + v_exact * v_exact / (2.0 * G0_M_S2);
        assert!((ap.altitude_m - h_ap).abs() < 1e-9 * h_ap);
        assert!(ap.vertical_speed_m_s.abs() < 1e-6);
    }

    #[test]
    fn bella_lui_point_mass() {
        let model = RocketModel::new(&bella_lui()).unwrap();
        let f = fly(&model, &model.nominal, &Settings::default(), None).unwrap();
        let ap = f.apogee.unwrap();
        eprintln!("{:#?}", f.events);
        eprintln!("{:#?}", f.stages);
        // Against the measured flight: the verification cases bella_lui.* (src/verify).
        assert!(ap.altitude_m > 400.0 && ap.t_s > 9.0, "{ap:?}");
        assert!(ap.vertical_speed_m_s.abs() < 1e-6);
    }

    /// Issue 17 item 5: the flight's step budget is a bound on its work, whatever the
    /// trajectory; past it the flight is a numerical failure naming the time. (The default,
    /// 2·10⁵, stops a 6-DOF flight spinning after a 9e8 N motor; Bella Lui's nominal flight
    /// takes about 100 steps, so a budget of 20 must stop it on its way up.)
    #[test]
    fn the_step_budget_ends_the_flight_with_a_numerical_error() {
        let model = RocketModel::new(&bella_lui()).unwrap();
        let s = Settings {
            max_steps: 20,
            ..Settings::default()
        };
        match fly(&model, &model.nominal, &s, None) {
            Err(FlightError::Numerical(m)) => {
                assert!(
                    m.contains("more than 20 steps") && m.contains("t = "),
                    "{m}"
                )
            }
            other => panic!("{other:?}"),
        }
        // The default budget is far above a nominal flight.
        assert!(fly(&model, &model.nominal, &Settings::default(), None).is_ok());
    }

    /// Issue 17 item 5: the time history stops at its row cap (`rocket --dt 1e-9 -o` wrote
    /// 2 GB in 20 s): bad usage, exit 2, with the time it was reached; the sink got no more
    /// than the cap's rows.
    #[test]
    fn the_time_history_row_cap_refuses_a_tiny_dt() {
        let model = RocketModel::new(&bella_lui()).unwrap();
        let s = Settings {
            output_dt_s: 1e-6,
            max_history_rows: 5000,
            ..Settings::default()
        };
        let mut rows = 0usize;
        let mut sink = |_p: &TrajectoryPoint| rows += 1;
        match fly(&model, &model.nominal, &s, Some(&mut sink)) {
            Err(FlightError::Input(m)) => {
                assert!(
                    m.contains("more than 5000 rows") && m.contains("--dt"),
                    "{m}"
                )
            }
            other => panic!("{other:?}"),
        }
        // Grid rows up to t = 5000·dt plus the rows at phase boundaries (a few).
        assert!(rows <= 5000 + 10, "{rows}");
    }
}

#[cfg(test)]
mod more_tests {
    use super::tests::{bella_lui, vacuum_rocket};
    use super::*;

    #[test]
    fn apogee_converges_with_tolerance() {
        let model = RocketModel::new(&bella_lui()).unwrap();
        let at = |rtol: f64| {
            let s = Settings {
                rtol,
                ..Settings::default()
            };
            fly(&model, &model.nominal, &s, None)
                .unwrap()
                .apogee
                .unwrap()
        };
        let (a8, a10) = (at(1e-8), at(1e-10));
        assert!((a8.altitude_m - a10.altitude_m).abs() < 1e-3);
        assert!(a8.vertical_speed_m_s.abs() < 1e-6 && a10.vertical_speed_m_s.abs() < 1e-6);
    }

    #[test]
    fn ascent_maxima_and_events_are_consistent() {
        let model = RocketModel::new(&bella_lui()).unwrap();
        let mut pts = Vec::new();
        let mut sink = |p: &TrajectoryPoint| pts.push(*p);
        let s = Settings {
            output_dt_s: 0.001,
            ..Settings::default()
        };
        let f = fly(&model, &model.nominal, &s, Some(&mut sink)).unwrap();
        let ap = f.apogee.unwrap();
        // No sample of the ascent beats the located maxima (they are the true maxima).
        for p in pts.iter().filter(|p| p.t_s <= ap.t_s) {
            assert!(p.q_pa <= f.max_q.q_pa * (1.0 + 1e-9));
            assert!(p.speed_m_s <= f.max_speed.speed_m_s * (1.0 + 1e-9));
            assert!(p.mach <= f.max_mach.mach * (1.0 + 1e-9));
            assert!(p.altitude_m <= ap.altitude_m + 1e-9);
        }
        // Max speed comes before burnout here (thrust falls below drag + weight).
        assert!(
            f.max_speed.t_s < 2.43 && f.max_speed.t_s > 2.0,
            "{}",
            f.max_speed.t_s
        );
        // Samples are strictly increasing in time and include the boundaries.
        assert!(pts.windows(2).all(|w| w[1].t_s > w[0].t_s));
        let rail = f.rail_exit.unwrap();
        assert!(pts.iter().any(|p| p.t_s == rail.t_s));
        assert!((rail.altitude_m - 4.2 * 89f64.to_radians().sin()).abs() < 1e-9);
        let imp = f.impact.unwrap();
        assert!(imp.altitude_m.abs() < 1e-6);
        assert_eq!(pts.last().unwrap().t_s, imp.t_s);
        // Mass at burnout is the dry mass; thrust zero after it.
        assert!((f.burnouts[0].mass_kg - 18.227).abs() < 1e-9);
        assert!(pts
            .iter()
            .filter(|p| p.t_s > 2.43)
            .all(|p| p.thrust_n == 0.0));
    }

    #[test]
    fn wind_drifts_the_landing_downwind() {
        let mut r = bella_lui();
        r.launch.elevation_rad = std::f64::consts::FRAC_PI_2;
        r.launch.wind =
            crate::physics::wind::WindProfile::constant(5.0, std::f64::consts::FRAC_PI_2); // from the east
        let model = RocketModel::new(&r).unwrap();
        let f = fly(&model, &model.nominal, &Settings::default(), None).unwrap();
        let imp = f.impact.unwrap();
        // Gravity turn into the wind: the rocket heads east on the way up (weathercocking);
        // all motion is in the east-up plane.
        assert!(imp.north_m.abs() < 1e-6);
        assert!(imp.east_m.abs() > 1.0);
        // The airspeed turns the thrust, so there is a steering loss.
        assert!(f.stages[0].steering_loss_m_s.abs() > 1e-4);
    }

    #[test]
    fn two_stages_separate_and_ignite_in_turn() {
        let mut r = vacuum_rocket();
        let s1 = r.stages[0].clone();
        let mut s2 = s1.clone();
        r.stages[0].separation_mass_kg = 100.0;
        s2.propellant_mass_kg = 200.0;
        s2.burn_time_s = 200.0 * 250.0 * G0_M_S2 / 30_000.0;
        r.stages.push(s2);
        r.dry_mass_kg = 400.0;
        let model = RocketModel::new(&r).unwrap();
        let ideal = model.ideal_budget(&model.nominal);
        // 400 + 600 + 200 = 1200 → 600 kg, drop 100, 500 → 300 kg.
        assert!((ideal[0].ignition_mass_kg - 1200.0).abs() < 1e-9);
        assert!((ideal[0].burnout_mass_kg - 600.0).abs() < 1e-9);
        assert!((ideal[1].ignition_mass_kg - 500.0).abs() < 1e-9);
        assert!((ideal[1].burnout_mass_kg - 300.0).abs() < 1e-9);
        let s = Settings {
            gravity: Gravity::Constant,
            drag: false,
            rtol: 1e-11,
            ..Settings::default()
        };
        let f = fly(&model, &model.nominal, &s, None).unwrap();
        assert_eq!(f.burnouts.len(), 2);
        let c = 250.0 * G0_M_S2;
        let tb = f.burnouts[1].t_s;
        let v = c * (1200.0f64 / 600.0).ln() + c * (500.0f64 / 300.0).ln() - G0_M_S2 * tb;
        assert!((f.burnouts[1].speed_m_s - v).abs() < 1e-8 * v);
        assert!(f
            .events
            .iter()
            .any(|e| e.kind == EventKind::Ignition { stage: 2 }));
    }

    #[test]
    fn pitch_programme_holds_the_thrust_angle() {
        // No rail, no drag, g = g0, thrust held at 60° above the horizon towards the east:
        // the thrust acceleration has a fixed direction, so at burnout
        // v_east = c ln(m0/mf) cos 60°, v_up = c ln(m0/mf) sin 60° − g0 t_b.
        let mut r = vacuum_rocket();
        r.launch.rail_length_m = 0.0;
        r.launch.heading_rad = std::f64::consts::FRAC_PI_2;
        let a = 60f64.to_radians();
        r.launch.elevation_rad = a; // the (1 µm) rail points along the programme
        r.launch.pitch_program = vec![(0.0, a), (100.0, a)];
        let model = RocketModel::new(&r).unwrap();
        let s = Settings {
            gravity: Gravity::Constant,
            drag: false,
            rtol: 1e-12,
            atol: 1e-12,
            ..Settings::default()
        };
        let mut bo_state = None;
        let mut sink = |p: &TrajectoryPoint| {
            if (p.t_s - 49.0).abs() < 1e-9 {
                bo_state = Some(*p);
            }
        };
        let f = fly(&model, &model.nominal, &s, Some(&mut sink)).unwrap();
        let c = 250.0 * G0_M_S2;
        let tb = f.burnouts[0].t_s;
        let dv = c * (1000.0f64 / 400.0).ln();
        let (ve, vu) = (dv * a.cos(), dv * a.sin() - G0_M_S2 * tb);
        let bo = f.burnouts[0];
        // The 1 µm rail holds the rocket against the part of gravity across it for
        // t_rail ≈ 3e-4 s: the reaction changes the velocity by at most g0 cos 60° t_rail.
        let t_rail = f.rail_exit.unwrap().t_s;
        assert!(t_rail < 1e-3);
        let bound = G0_M_S2 * a.cos() * t_rail * (1.0 + 1e-6) + 1e-9 * dv;
        assert!((bo.speed_m_s - ve.hypot(vu)).abs() < bound);
        assert!((bo.vertical_speed_m_s - vu).abs() < bound);
        assert!(bo.north_m.abs() < 1e-6 && bo.east_m > 0.0);
        assert!(bo_state.is_some());
        // The thrust is not along the velocity: the budget shows a steering loss.
        assert!(f.stages[0].steering_loss_m_s > 1.0);
    }

    #[test]
    fn a_rocket_too_heavy_for_its_motor_stays_on_the_rail() {
        let mut r = bella_lui();
        r.dry_mass_kg = 200.0; // weight 1960 N > the K828's 1304 N peak
        let model = RocketModel::new(&r).unwrap();
        match fly(&model, &model.nominal, &Settings::default(), None) {
            Err(FlightError::Infeasible(m)) => assert!(m.contains("rail"), "{m}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_models_are_rejected() {
        let mut r = bella_lui();
        r.launch.elevation_rad = 95f64.to_radians();
        assert!(matches!(
            RocketModel::new(&r),
            Err(ModelError::Value { .. })
        ));
        let mut r = bella_lui();
        r.stages[0].propellant_mass_kg = 0.0;
        assert!(matches!(
            RocketModel::new(&r),
            Err(ModelError::Motor {
                source: MotorError::NoPropellant(_),
                ..
            })
        ));
        let mut r = bella_lui();
        r.stages.clear();
        assert_eq!(RocketModel::new(&r), Err(ModelError::NoStage));
    }
}

#[cfg(test)]
mod recovery_tests {
    use super::tests::vacuum_rocket;
    use super::*;
    use crate::model::Drag;

    /// A vertical rocket in still, uniform air (ρ = 1.2 kg/m³) under constant gravity: at
    /// apogee it is at rest, so the descent has closed forms.
    fn drop_rocket(parachutes: Vec<Parachute>) -> (RocketModel, Settings) {
        // 20 kN for 4.9 s (50 kg at Isp 200 s) lifts 400 kg dry to about 1.9 km.
        let mut r = vacuum_rocket();
        r.drag = Drag::Constant(0.5);
        r.stages[0].thrust = crate::model::Thrust::Constant {
            thrust_n: 20_000.0,
            isp_s: 200.0,
        };
        r.stages[0].propellant_mass_kg = 50.0;
        r.stages[0].burn_time_s = 50.0 * 200.0 * G0_M_S2 / 20_000.0;
        r.parachutes = parachutes;
        let m = RocketModel::new(&r).unwrap();
        let s = Settings {
            gravity: Gravity::Constant,
            air: AirModel::Uniform {
                density_kg_m3: RHO,
                speed_of_sound_m_s: 340.0,
            },
            rtol: 1e-12,
            atol: 1e-12,
            ..Settings::default()
        };
        (m, s)
    }

    const RHO: f64 = 1.2;

    fn chute(name: &str, cd_s: f64, trigger: Trigger, lag_s: f64) -> Parachute {
        Parachute {
            name: name.into(),
            cd_s_m2: cd_s,
            trigger,
            lag_s,
            inflation_s: 0.0,
        }
    }

    /// Equilibrium descent speed √(2 m g/(ρ C_D S)).
    fn terminal(m: f64, cd_s: f64) -> f64 {
        (2.0 * m * G0_M_S2 / (RHO * cd_s)).sqrt()
    }

    /// acosh(eˣ) = x + ln(1 + √(1 − e^(−2x))), without overflow.
    fn acosh_exp(x: f64) -> f64 {
        x + (1.0 + (1.0 - (-2.0 * x).exp()).sqrt()).ln()
    }

    /// asinh(sinh(a) eᵇ) = ln y + ln(1 + √(1 + y⁻²)), ln y = ln sinh(a) + b.
    fn asinh_sinh_exp(a: f64, b: f64) -> f64 {
        let ln_y = a.sinh().ln() + b;
        ln_y + (1.0 + (1.0 + (-2.0 * ln_y).exp()).sqrt()).ln()
    }

    #[test]
    fn terminal_descent_speed_is_the_closed_form() {
        // 400 kg under 400 m²: v_t = √(2·400·g0/(1.2·400)) = 4.0427 m/s; the descent from
        // rest approaches it as tanh, within 1e-9 after a few hundred seconds.
        let (m, s) = drop_rocket(vec![chute("main", 400.0, Trigger::Apogee, 0.0)]);
        let f = fly(&m, &m.nominal, &s, None).unwrap();
        let vt = terminal(400.0, 400.0);
        let p = &f.parachutes[0];
        let l = f.landing.unwrap();
        assert_eq!(l.under_device, Some(0));
        assert!(
            (-l.vertical_speed_m_s - vt).abs() < 1e-6 * vt,
            "{} vs {vt}",
            l.vertical_speed_m_s
        );
        assert!((p.descent_rate_m_s.unwrap() - vt).abs() < 1e-6 * vt);
        assert!((p.terminal_speed_m_s.unwrap() - vt).abs() < 1e-12 * vt);
        // Landing time from the apogee: h = (v²/g) ln cosh(gτ/v) ⇒ τ = (v/g) acosh(e^(g h/v²)).
        let a = f.apogee.unwrap();
        let tau = vt / G0_M_S2 * acosh_exp(G0_M_S2 * a.altitude_m / (vt * vt));
        assert!(
            (l.t_s - a.t_s - tau).abs() < 1e-8 * tau,
            "{} vs {tau}",
            l.t_s - a.t_s
        );
        assert!(a.vertical_speed_m_s.abs() < 1e-9 && l.drift_m < 1e-6);
    }

    #[test]
    fn two_device_event_times_match_the_closed_form() {
        // Drogue 20 m² at apogee (no lag), main 400 m² triggered at 1000 m with a 2 s lag.
        // Under the drogue from rest: v = v₁ tanh(gτ/v₁), fallen (v₁²/g) ln cosh(gτ/v₁).
        // Under the main from v₀ > v₂: v = v₂ coth(g(τ + c)/v₂), coth(g c/v₂) = v₀/v₂,
        // fallen (v₂²/g) ln(sinh(g(τ + c)/v₂)/sinh(g c/v₂)).
        let (m, s) = drop_rocket(vec![
            chute("drogue", 20.0, Trigger::Apogee, 0.0),
            chute("main", 400.0, Trigger::Altitude(1000.0), 2.0),
        ]);
        let f = fly(&m, &m.nominal, &s, None).unwrap();
        let g = G0_M_S2;
        let (v1, v2) = (terminal(400.0, 20.0), terminal(400.0, 400.0));
        let a = f.apogee.unwrap();
        let h_ap = a.altitude_m;
        let t_trigger = a.t_s + v1 / g * acosh_exp(g * (h_ap - 1000.0) / (v1 * v1));
        let t_deploy = t_trigger + 2.0;
        let tau = t_deploy - a.t_s;
        let h_deploy = h_ap - v1 * v1 / g * (g * tau / v1).cosh().ln();
        let v0 = v1 * (g * tau / v1).tanh();
        // coth(x) = v₀/v₂ ⇒ x = atanh(v₂/v₀).
        let c = v2 / g * (v2 / v0).atanh();
        let t_land = t_deploy + v2 / g * asinh_sinh_exp(g * c / v2, g * h_deploy / (v2 * v2)) - c;
        let main = &f.parachutes[1];
        let tr = main.triggered.unwrap();
        let de = main.deployed.unwrap();
        let close = |x: f64, y: f64| (x - y).abs() < 1e-9 * y;
        assert!(close(tr.t_s, t_trigger), "{} vs {t_trigger}", tr.t_s);
        assert!((tr.altitude_m - 1000.0).abs() < 1e-6);
        assert!(close(de.t_s, t_deploy));
        assert!(
            close(de.altitude_m, h_deploy),
            "{} vs {h_deploy}",
            de.altitude_m
        );
        let l = f.landing.unwrap();
        assert!(close(l.t_s, t_land), "{} vs {t_land}", l.t_s);
        // The drogue's descent rate is read when the main deploys: v₀.
        assert!(close(f.parachutes[0].descent_rate_m_s.unwrap(), v0));
        assert_eq!(l.under_device, Some(1));
    }

    #[test]
    fn a_trigger_above_apogee_never_deploys_and_says_so() {
        let (m, s) = drop_rocket(vec![chute("main", 400.0, Trigger::Altitude(1e5), 0.0)]);
        let f = fly(&m, &m.nominal, &s, None).unwrap();
        let p = &f.parachutes[0];
        assert!(p.deployed.is_none());
        let why = p.never_deployed.as_deref().unwrap();
        assert!(why.contains("above the apogee"), "{why}");
        assert!(f.warnings.iter().any(|w| w.contains("never deployed")));
        assert_eq!(f.landing.unwrap().under_device, None);
    }

    #[test]
    fn delayed_triggers_and_inflation() {
        // The drogue 5 s after apogee, inflating over 2 s; the main 3 s after the drogue's
        // deployment. Event times follow exactly.
        let mut d = chute(
            "drogue",
            20.0,
            Trigger::After {
                event: TriggerEvent::Apogee,
                delay_s: 5.0,
            },
            0.5,
        );
        d.inflation_s = 2.0;
        let mm = chute(
            "main",
            400.0,
            Trigger::After {
                event: TriggerEvent::Deployment(0),
                delay_s: 3.0,
            },
            0.0,
        );
        let (m, s) = drop_rocket(vec![d, mm]);
        let mut areas = Vec::new();
        let mut sink = |p: &TrajectoryPoint| areas.push((p.t_s, p.drag_area_m2));
        let f = fly(&m, &m.nominal, &s, Some(&mut sink)).unwrap();
        let a = f.apogee.unwrap().t_s;
        let dr = &f.parachutes[0];
        assert!((dr.triggered.unwrap().t_s - (a + 5.0)).abs() < 1e-12);
        assert!((dr.deployed.unwrap().t_s - (a + 5.5)).abs() < 1e-12);
        assert!((dr.inflated_time_s.unwrap() - (a + 7.5)).abs() < 1e-12);
        let mn = &f.parachutes[1];
        assert!((mn.deployed.unwrap().t_s - (a + 8.5)).abs() < 1e-12);
        // Half-way through the inflation the drag area is half way from the body's C_D·A.
        let body = 0.5 * m.area_m2;
        let inside: Vec<&(f64, f64)> = areas
            .iter()
            .filter(|(t, _)| *t > a + 5.6 && *t < a + 7.4)
            .collect();
        assert!(inside.len() > 100);
        for (t, s) in inside {
            let expect = body + (20.0 - body) * (t - (a + 5.5)) / 2.0;
            assert!((s - expect).abs() < 1e-9, "{t}: {s} vs {expect}");
        }
        assert!(f
            .events
            .iter()
            .any(|e| e.kind == EventKind::Inflated { device: 0 }));
    }
}
