//! The typed results of `flightmech rocket`: [`RocketReport`] for one flight and
//! [`MonteCarloReport`] for a study (or a merge of studies), built here from the analysis'
//! own types and serialised as they stand (`crate::report::output::to_json`). Every key
//! carries its unit (docs/conventions.md): SI, angles in degrees (`_deg`), stations in m
//! aft of the nose tip, positions east/north of the rail foot (ENU). A number that is not
//! finite serialises as `null`, never as an answer.
//!
//! Also the columns of the time-history CSV ([`TRAJECTORY_COLUMNS`], [`trajectory_fields`]).

use super::flight::{
    AoaPoint, Flight, FlightEvent, Gravity, Landing, MarginPoint, ParachuteReport, RocketModel,
    RunParams, Settings, StageBudget, TrajectoryPoint,
};
use super::montecarlo::{ellipse_scale, Ellipse, Statistics, Summary};
use serde::Serialize;

/// The solver and physics switches of a run, echoed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettingsEcho {
    pub integrator: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub dt_s: f64,
    pub t_max_s: f64,
    pub gravity: &'static str,
    pub drag: bool,
    pub frame: &'static str,
}

impl SettingsEcho {
    pub fn new(s: &Settings) -> SettingsEcho {
        SettingsEcho {
            integrator: "dopri5",
            rtol: s.rtol,
            atol: s.atol,
            dt_s: s.output_dt_s,
            t_max_s: s.t_max_s,
            gravity: match s.gravity {
                Gravity::InverseSquare => "inverse_square",
                Gravity::Constant => "constant",
            },
            drag: s.drag,
            frame: "ENU at the rail foot (x east, y north, z up)",
        }
    }
}

/// The launch of a run (the nominal one, or a dispersed one), echoed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LaunchEcho {
    pub site_altitude_m: f64,
    pub rail_length_m: f64,
    pub elevation_deg: f64,
    pub heading_deg: f64,
    /// A constant wind's speed and direction (it blows from); a profile's first row.
    pub wind_speed_m_s: f64,
    pub wind_from_deg: f64,
    /// Rows of the wind profile (1: a constant wind).
    pub wind_profile_rows: usize,
    pub temperature_offset_k: f64,
    pub dry_mass_kg: f64,
}

impl LaunchEcho {
    pub fn new(model: &RocketModel, p: &RunParams) -> LaunchEcho {
        LaunchEcho {
            site_altitude_m: model.site_altitude_m,
            rail_length_m: model.rail_length_m,
            elevation_deg: p.elevation_rad.to_degrees(),
            heading_deg: p.heading_rad.to_degrees(),
            wind_speed_m_s: p.wind_speed_m_s,
            wind_from_deg: p.wind_from_rad.to_degrees(),
            wind_profile_rows: model.wind.rows().len(),
            temperature_offset_k: model.temperature_offset_k,
            dry_mass_kg: p.dry_mass_kg,
        }
    }
}

/// One event of the flight: its key, and the state then (time, altitude above the site,
/// east/north/downrange of the rail, speeds, Mach, q̄, mass).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventReport {
    /// snake_case key ("rail_exit", "deployment_2", "impact").
    pub event: String,
    /// The label for people, with the devices' names ("deploy main").
    #[serde(skip)]
    pub label: String,
    #[serde(flatten)]
    pub state: FlightEvent,
}

impl EventReport {
    fn new(f: &Flight, e: &FlightEvent) -> EventReport {
        EventReport {
            event: e.kind.key(),
            label: f.event_label(&e.kind),
            state: *e,
        }
    }
}

/// The ΔV budget of one stage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageReport {
    pub stage: usize,
    pub motor: Option<String>,
    pub ignition_time_s: f64,
    pub burnout_time_s: f64,
    pub ignition_mass_kg: f64,
    pub burnout_mass_kg: f64,
    pub separation_mass_kg: f64,
    pub isp_s: f64,
    pub total_impulse_n_s: f64,
    pub delta_v_ideal_m_s: f64,
    pub delta_v_delivered_m_s: f64,
    pub gravity_loss_m_s: f64,
    pub drag_loss_m_s: f64,
    pub steering_loss_m_s: f64,
    pub delta_v_flown_m_s: f64,
}

impl StageReport {
    fn new(model: &RocketModel, b: &StageBudget) -> StageReport {
        let s = &model.stages[b.stage - 1];
        StageReport {
            stage: b.stage,
            motor: s.motor_name.clone(),
            ignition_time_s: b.ignition_time_s,
            burnout_time_s: b.burnout_time_s,
            ignition_mass_kg: b.ignition_mass_kg,
            burnout_mass_kg: b.burnout_mass_kg,
            separation_mass_kg: s.separation_mass_kg,
            isp_s: b.isp_s,
            total_impulse_n_s: b.total_impulse_n_s,
            delta_v_ideal_m_s: b.delta_v_ideal_m_s,
            delta_v_delivered_m_s: b.delta_v_delivered_m_s,
            gravity_loss_m_s: b.gravity_loss_m_s,
            drag_loss_m_s: b.drag_loss_m_s,
            steering_loss_m_s: b.steering_loss_m_s,
            delta_v_flown_m_s: b.delta_v_flown_m_s,
        }
    }
}

/// What one recovery device did: trigger, deployment (trigger + lag), full inflation, and
/// the descent rate at the end of the time under it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParachuteOut {
    pub name: String,
    pub cd_s_m2: f64,
    /// The trigger as written in the file.
    pub trigger: String,
    pub lag_s: f64,
    pub inflation_s: f64,
    pub deployed: bool,
    pub trigger_time_s: Option<f64>,
    pub trigger_altitude_m: Option<f64>,
    pub deployment_time_s: Option<f64>,
    pub deployment_altitude_m: Option<f64>,
    /// Airspeed at deployment (the opening load's speed).
    pub deployment_airspeed_m_s: Option<f64>,
    pub inflated_time_s: Option<f64>,
    /// Descent rate (positive down) when the next device deploys or at landing.
    pub descent_rate_m_s: Option<f64>,
    /// √(2 m g/(ρ C_D·S)) at that point.
    pub terminal_speed_m_s: Option<f64>,
    /// Why it never deployed.
    pub never_deployed: Option<String>,
}

impl ParachuteOut {
    fn new(p: &ParachuteReport) -> ParachuteOut {
        ParachuteOut {
            name: p.name.clone(),
            cd_s_m2: p.cd_s_m2,
            trigger: p.trigger.clone(),
            lag_s: p.lag_s,
            inflation_s: p.inflation_s,
            deployed: p.deployed.is_some(),
            trigger_time_s: p.triggered.map(|e| e.t_s),
            trigger_altitude_m: p.triggered.map(|e| e.altitude_m),
            deployment_time_s: p.deployed.map(|e| e.t_s),
            deployment_altitude_m: p.deployed.map(|e| e.altitude_m),
            deployment_airspeed_m_s: p.deployed.map(|e| e.airspeed_m_s),
            inflated_time_s: p.inflated_time_s,
            descent_rate_m_s: p.descent_rate_m_s,
            terminal_speed_m_s: p.terminal_speed_m_s,
            never_deployed: p.never_deployed.clone(),
        }
    }
}

/// The landing point, speed and drift.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LandingOut {
    pub time_s: f64,
    pub east_m: f64,
    pub north_m: f64,
    /// Horizontal distance from the rail.
    pub range_m: f64,
    pub speed_m_s: f64,
    /// Negative: down.
    pub vertical_speed_m_s: f64,
    /// Horizontal distance from the apogee's ground point to the landing point.
    pub drift_m: f64,
    /// The device it landed under (None: no canopy open).
    pub under_parachute: Option<String>,
}

impl LandingOut {
    fn new(f: &Flight, l: &Landing) -> LandingOut {
        LandingOut {
            time_s: l.t_s,
            east_m: l.east_m,
            north_m: l.north_m,
            range_m: l.range_m,
            speed_m_s: l.speed_m_s,
            vertical_speed_m_s: l.vertical_speed_m_s,
            drift_m: l.drift_m,
            under_parachute: l
                .under_device
                .and_then(|d| f.parachutes.get(d))
                .map(|p| p.name.clone()),
        }
    }
}

/// One component of Barrowman's build-up at Mach 0.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ComponentOut {
    pub name: String,
    pub cn_alpha_per_rad: f64,
    pub cp_m: f64,
}

/// The static stability: Barrowman's build-up at Mach 0 with the margins at lift-off and
/// burnout mass, and the flight's margins at its own Mach number at lift-off, rail exit,
/// burnout and their minimum over the ascent.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct StabilityOut {
    pub reference_diameter_m: f64,
    pub components: Vec<ComponentOut>,
    /// Of the whole rocket at Mach 0.
    pub cn_alpha_per_rad: f64,
    pub cp_m: f64,
    pub cg_lift_off_m: f64,
    pub cg_burnout_m: f64,
    pub lift_off: MarginPoint,
    pub rail_exit: Option<MarginPoint>,
    pub burnout: Option<MarginPoint>,
    pub minimum: MarginPoint,
}

/// The largest angle of attack of the ascent (6-DOF).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AoaOut {
    pub t_s: f64,
    pub alpha_deg: f64,
    pub altitude_m: f64,
    pub airspeed_m_s: f64,
}

impl From<&AoaPoint> for AoaOut {
    fn from(a: &AoaPoint) -> AoaOut {
        AoaOut {
            t_s: a.t_s,
            alpha_deg: a.alpha_rad.to_degrees(),
            altitude_m: a.altitude_m,
            airspeed_m_s: a.airspeed_m_s,
        }
    }
}

/// The integrator's work.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolverStats {
    pub steps_accepted: usize,
    pub steps_rejected: usize,
    pub rhs_evals: usize,
}

/// Everything `flightmech rocket` reports about one flight.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RocketReport {
    pub version: &'static str,
    pub vehicle: String,
    pub file: String,
    /// "3dof" or "6dof".
    pub mode: &'static str,
    #[serde(skip)]
    pub mode_label: &'static str,
    pub settings: SettingsEcho,
    pub launch: LaunchEcho,
    pub lift_off_mass_kg: f64,
    pub apogee_m: Option<f64>,
    pub apogee_asl_m: Option<f64>,
    pub apogee_time_s: Option<f64>,
    pub apogee_downrange_m: Option<f64>,
    pub max_q_pa: f64,
    pub max_q_time_s: f64,
    pub max_speed_m_s: f64,
    pub max_speed_time_s: f64,
    pub max_mach: f64,
    pub max_mach_time_s: f64,
    pub rail_exit_speed_m_s: Option<f64>,
    pub rail_exit_time_s: Option<f64>,
    pub burnout_time_s: Option<f64>,
    pub burnout_speed_m_s: Option<f64>,
    pub burnout_altitude_m: Option<f64>,
    pub impact_time_s: Option<f64>,
    pub impact_range_m: Option<f64>,
    pub impact_east_m: Option<f64>,
    pub impact_north_m: Option<f64>,
    pub impact_speed_m_s: Option<f64>,
    pub delta_v_ideal_m_s: f64,
    pub delta_v_delivered_m_s: f64,
    pub gravity_loss_m_s: f64,
    pub drag_loss_m_s: f64,
    pub steering_loss_m_s: f64,
    pub stages: Vec<StageReport>,
    pub events: Vec<EventReport>,
    pub parachutes: Vec<ParachuteOut>,
    pub landing: Option<LandingOut>,
    pub stability: Option<StabilityOut>,
    pub max_angle_of_attack: Option<AoaOut>,
    pub warnings: Vec<String>,
    pub solver: SolverStats,
}

impl RocketReport {
    /// The report of flight `f` of `model` (read from `file`) under `s`.
    pub fn new(file: &str, model: &RocketModel, s: &Settings, f: &Flight) -> RocketReport {
        let last_bo = f.burnouts.last();
        let sum = |g: fn(&StageBudget) -> f64| -> f64 { f.stages.iter().map(g).sum() };
        RocketReport {
            version: env!("CARGO_PKG_VERSION"),
            vehicle: model.name.clone(),
            file: file.to_string(),
            mode: f.mode.key(),
            mode_label: f.mode.label(),
            settings: SettingsEcho::new(s),
            launch: LaunchEcho::new(model, &f.params),
            lift_off_mass_kg: f.lift_off_mass_kg,
            apogee_m: f.apogee.map(|a| a.altitude_m),
            apogee_asl_m: f.apogee.map(|a| a.altitude_m + model.site_altitude_m),
            apogee_time_s: f.apogee.map(|a| a.t_s),
            apogee_downrange_m: f.apogee.map(|a| a.downrange_m),
            max_q_pa: f.max_q.q_pa,
            max_q_time_s: f.max_q.t_s,
            max_speed_m_s: f.max_speed.speed_m_s,
            max_speed_time_s: f.max_speed.t_s,
            max_mach: f.max_mach.mach,
            max_mach_time_s: f.max_mach.t_s,
            rail_exit_speed_m_s: f.rail_exit.map(|r| r.speed_m_s),
            rail_exit_time_s: f.rail_exit.map(|r| r.t_s),
            burnout_time_s: last_bo.map(|b| b.t_s),
            burnout_speed_m_s: last_bo.map(|b| b.speed_m_s),
            burnout_altitude_m: last_bo.map(|b| b.altitude_m),
            impact_time_s: f.impact.map(|i| i.t_s),
            impact_range_m: f.impact.map(|i| i.downrange_m),
            impact_east_m: f.impact.map(|i| i.east_m),
            impact_north_m: f.impact.map(|i| i.north_m),
            impact_speed_m_s: f.impact.map(|i| i.speed_m_s),
            delta_v_ideal_m_s: f.delta_v_ideal_m_s,
            delta_v_delivered_m_s: sum(|b| b.delta_v_delivered_m_s),
            gravity_loss_m_s: sum(|b| b.gravity_loss_m_s),
            drag_loss_m_s: sum(|b| b.drag_loss_m_s),
            steering_loss_m_s: sum(|b| b.steering_loss_m_s),
            stages: f
                .stages
                .iter()
                .map(|b| StageReport::new(model, b))
                .collect(),
            events: f.events.iter().map(|e| EventReport::new(f, e)).collect(),
            parachutes: f.parachutes.iter().map(ParachuteOut::new).collect(),
            landing: f.landing.as_ref().map(|l| LandingOut::new(f, l)),
            stability: stability(model, f),
            max_angle_of_attack: f.max_aoa.as_ref().map(AoaOut::from),
            warnings: f.warnings.clone(),
            solver: SolverStats {
                steps_accepted: f.steps_accepted,
                steps_rejected: f.steps_rejected,
                rhs_evals: f.rhs_evals,
            },
        }
    }

    /// The ascent's minimum static margin (located exactly: when and where) when it is
    /// below `required_cal`; None when the margin holds or the rocket has no geometry.
    pub fn stability_shortfall(&self, required_cal: f64) -> Option<&MarginPoint> {
        let s = self.stability.as_ref()?;
        (s.minimum.margin_cal < required_cal).then_some(&s.minimum)
    }
}

fn stability(model: &RocketModel, f: &Flight) -> Option<StabilityOut> {
    let track = f.stability.as_ref()?;
    let st = model.static_stability(f.params.dry_mass_kg)?;
    Some(StabilityOut {
        reference_diameter_m: st.reference_diameter_m,
        components: st
            .components
            .iter()
            .map(|c| ComponentOut {
                name: c.name.clone(),
                cn_alpha_per_rad: c.cn_alpha_per_rad,
                cp_m: c.cp_m,
            })
            .collect(),
        cn_alpha_per_rad: st.cn_alpha_per_rad,
        cp_m: st.cp_m,
        cg_lift_off_m: st.lift_off.cg_m,
        cg_burnout_m: st.burnout.cg_m,
        lift_off: track.lift_off,
        rail_exit: track.rail_exit,
        burnout: track.burnout,
        minimum: track.minimum,
    })
}

/// What `flightmech check` reports of a rocket's stability: the build-up and the margins of
/// [`StabilityOut`] from the nominal flight (default settings, its default mode; the rail-exit
/// margin needs the flight's Mach number there). `Ok(None)`: the file gives no geometry;
/// `Err`: the vehicle cannot be flown (the reason, for a warning).
pub fn check_stability(r: &crate::model::Rocket) -> Result<Option<StabilityOut>, String> {
    let model = RocketModel::new(r).map_err(|e| e.to_string())?;
    if model.static_stability(model.nominal.dry_mass_kg).is_none() {
        return Ok(None);
    }
    let f = super::flight::fly(&model, &model.nominal, &Settings::default(), None)
        .map_err(|e| format!("the nominal flight failed: {e}"))?;
    Ok(stability(&model, &f))
}

// ---------------------------------------------------------------------------------------
// Monte Carlo

/// The landing ellipse of a study (under the parachutes when the rocket has them).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EllipseOut {
    pub mean_east_m: f64,
    pub mean_north_m: f64,
    pub covariance_m2: [[f64; 2]; 2],
    pub semi_major_1sigma_m: f64,
    pub semi_minor_1sigma_m: f64,
    /// The ellipse holding 95 % of a bivariate normal: k = √(−2 ln 0.05) = 2.448 σ.
    pub semi_major_95_m: f64,
    pub semi_minor_95_m: f64,
    pub major_axis_azimuth_deg: f64,
}

impl From<&Ellipse> for EllipseOut {
    fn from(l: &Ellipse) -> EllipseOut {
        let k95 = ellipse_scale(0.95);
        EllipseOut {
            mean_east_m: l.mean_east_m,
            mean_north_m: l.mean_north_m,
            covariance_m2: l.covariance_m2,
            semi_major_1sigma_m: l.semi_major_m,
            semi_minor_1sigma_m: l.semi_minor_m,
            semi_major_95_m: k95 * l.semi_major_m,
            semi_minor_95_m: k95 * l.semi_minor_m,
            major_axis_azimuth_deg: l.major_axis_azimuth_rad.to_degrees(),
        }
    }
}

/// The statistics of a study: mean, sd and percentiles of each quantity, and the landing
/// ellipse.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyStats {
    pub apogee_m: Summary,
    pub apogee_time_s: Summary,
    pub max_q_pa: Summary,
    pub max_mach: Summary,
    pub impact_range_m: Summary,
    /// The landing speed (under the parachutes, if any).
    pub impact_speed_m_s: Summary,
    /// The minimum static margin of each run's ascent (rockets with a geometry).
    pub min_static_margin_cal: Option<Summary>,
    /// The maximum angle of attack of each run's ascent (6-DOF).
    pub max_aoa_deg: Option<Summary>,
    pub landing: EllipseOut,
}

impl StudyStats {
    pub fn new(st: &Statistics) -> StudyStats {
        StudyStats {
            apogee_m: st.apogee_m,
            apogee_time_s: st.apogee_time_s,
            max_q_pa: st.max_q_pa,
            max_mach: st.max_mach,
            impact_range_m: st.impact_range_m,
            impact_speed_m_s: st.impact_speed_m_s,
            min_static_margin_cal: st.min_static_margin_cal,
            max_aoa_deg: st.max_aoa_rad.map(|s| s.scaled(1f64.to_degrees())),
            landing: (&st.landing).into(),
        }
    }

    /// The summarised quantities with their keys, in report order.
    pub fn quantities(&self) -> Vec<(&'static str, &Summary)> {
        let mut q = vec![
            ("apogee_m", &self.apogee_m),
            ("apogee_time_s", &self.apogee_time_s),
            ("max_q_pa", &self.max_q_pa),
            ("max_mach", &self.max_mach),
            ("impact_range_m", &self.impact_range_m),
            ("impact_speed_m_s", &self.impact_speed_m_s),
        ];
        if let Some(s) = &self.min_static_margin_cal {
            q.push(("min_static_margin_cal", s));
        }
        if let Some(s) = &self.max_aoa_deg {
            q.push(("max_aoa_deg", s));
        }
        q
    }
}

/// Where a study's runs came from: one invocation (`--monte-carlo`, maybe a shard) or the
/// `runs.csv` files of `rocket merge`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudySource {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<String>,
    pub seed: u64,
    pub runs_total: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub files: Option<Vec<String>>,
    pub run_first: Option<u64>,
    pub run_last: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settings: Option<SettingsEcho>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub launch_nominal: Option<LaunchEcho>,
    /// The recovery devices every run flies (names, in deployment order of the file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recovery: Option<Vec<String>>,
    /// The nominal mode of flight ("3dof", "6dof").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<&'static str>,
}

/// Everything a Monte Carlo study (or a merge) reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarloReport {
    pub version: &'static str,
    #[serde(flatten)]
    pub source: StudySource,
    pub runs: usize,
    pub failed: usize,
    /// None: no successful run in this shard (an empty shard).
    #[serde(flatten)]
    pub stats: Option<StudyStats>,
}

impl MonteCarloReport {
    pub fn new(source: StudySource, st: &Statistics) -> MonteCarloReport {
        MonteCarloReport {
            version: env!("CARGO_PKG_VERSION"),
            source,
            runs: st.runs,
            failed: st.failed,
            stats: Some(StudyStats::new(st)),
        }
    }

    /// A shard holding no run.
    pub fn empty(source: StudySource) -> MonteCarloReport {
        MonteCarloReport {
            version: env!("CARGO_PKG_VERSION"),
            source,
            runs: 0,
            failed: 0,
            stats: None,
        }
    }
}

/// The echo of a study run from a vehicle file.
pub fn study_source(
    model: &RocketModel,
    settings: &Settings,
    seed: u64,
    runs_total: u64,
    shard: (u64, u64),
    runs: std::ops::Range<u64>,
) -> StudySource {
    StudySource {
        vehicle: Some(model.name.clone()),
        seed,
        runs_total,
        shard: Some(format!("{}/{}", shard.0, shard.1)),
        files: None,
        run_first: (runs.end > runs.start).then_some(runs.start),
        run_last: (runs.end > runs.start).then(|| runs.end - 1),
        settings: Some(SettingsEcho::new(settings)),
        launch_nominal: Some(LaunchEcho::new(model, &model.nominal)),
        recovery: (!model.parachutes.is_empty())
            .then(|| model.parachutes.iter().map(|p| p.name.clone()).collect()),
        mode: Some(settings.mode.unwrap_or_else(|| model.default_mode()).key()),
    }
}

// ---------------------------------------------------------------------------------------
// Time-history CSV

/// Columns of the time-history CSV (`rocket -o FILE`), units in the names: the point-mass
/// state, then east/north of the rail, the attitude (3-2-1 Euler angles from NED and the
/// body-from-NED quaternion, scalar first), the body rates, the angle of attack, the static
/// margin, the recovery drag area and the event at the sample. Empty fields: not defined
/// for this sample (attitude before rail exit or under a canopy, margin without a geometry).
pub const TRAJECTORY_COLUMNS: [&str; 27] = [
    "t_s",
    "downrange_m",
    "alt_m",
    "v_m_s",
    "mach",
    "q_pa",
    "mass_kg",
    "thrust_n",
    "drag_n",
    "gamma_deg",
    "east_m",
    "north_m",
    "vertical_speed_m_s",
    "airspeed_m_s",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "quat_0",
    "quat_1",
    "quat_2",
    "quat_3",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "alpha_deg",
    "static_margin_cal",
    "drag_area_m2",
];

/// The numeric fields of one sample in [`TRAJECTORY_COLUMNS`] order (None: empty field);
/// the `event` column follows them ([`trajectory_event`]).
pub fn trajectory_fields(p: &TrajectoryPoint) -> [Option<f64>; 27] {
    let a = p.attitude;
    let att = |g: fn(&super::flight::Attitude) -> f64| a.as_ref().map(g);
    [
        Some(p.t_s),
        Some(p.downrange_m),
        Some(p.altitude_m),
        Some(p.speed_m_s),
        Some(p.mach),
        Some(p.q_pa),
        Some(p.mass_kg),
        Some(p.thrust_n),
        Some(p.drag_n),
        Some(p.gamma_rad.to_degrees()),
        Some(p.east_m),
        Some(p.north_m),
        Some(p.vertical_speed_m_s),
        Some(p.airspeed_m_s),
        att(|a| a.roll_rad.to_degrees()),
        att(|a| a.pitch_rad.to_degrees()),
        att(|a| a.yaw_rad.to_degrees()),
        att(|a| a.quaternion[0]),
        att(|a| a.quaternion[1]),
        att(|a| a.quaternion[2]),
        att(|a| a.quaternion[3]),
        att(|a| a.p_rad_s.to_degrees()),
        att(|a| a.q_rad_s.to_degrees()),
        att(|a| a.r_rad_s.to_degrees()),
        p.alpha_rad.map(f64::to_degrees),
        p.static_margin_cal,
        Some(p.drag_area_m2),
    ]
}

/// The `event` column of a sample: the event's key, or empty.
pub fn trajectory_event(p: &TrajectoryPoint) -> String {
    p.event.map(|k| k.key()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::rocket::flight::{Attitude, EventKind};

    #[test]
    fn trajectory_fields_follow_the_columns_and_leave_the_undefined_empty() {
        let p = TrajectoryPoint {
            t_s: 1.5,
            gamma_rad: std::f64::consts::FRAC_PI_2,
            alpha_rad: Some(0.01),
            attitude: Some(Attitude {
                quaternion: [1.0, 0.0, 0.0, 0.0],
                q_rad_s: 1.0,
                ..Default::default()
            }),
            event: Some(EventKind::Deployment { device: 1 }),
            ..Default::default()
        };
        let f = trajectory_fields(&p);
        assert_eq!(f.len(), TRAJECTORY_COLUMNS.len());
        let col = |name: &str| f[TRAJECTORY_COLUMNS.iter().position(|c| *c == name).unwrap()];
        assert_eq!(col("t_s"), Some(1.5));
        assert!((col("gamma_deg").unwrap() - 90.0).abs() < 1e-12);
        assert!((col("alpha_deg").unwrap() - 0.01f64.to_degrees()).abs() < 1e-12);
        assert!((col("q_deg_s").unwrap() - 1f64.to_degrees()).abs() < 1e-12);
        assert_eq!(col("quat_0"), Some(1.0));
        assert_eq!(col("static_margin_cal"), None);
        assert_eq!(trajectory_event(&p), "deployment_2");
        // A point mass: no attitude, no α.
        let q = TrajectoryPoint::default();
        let f = trajectory_fields(&q);
        assert!(f[14..25].iter().all(Option::is_none));
        assert_eq!(trajectory_event(&q), "");
        // Every column name carries a unit or is dimensionless by name.
        for c in TRAJECTORY_COLUMNS {
            assert!(
                ["_s", "_m", "_kg", "_n", "_pa", "_deg", "_deg_s", "_m_s", "_m2", "_cal"]
                    .iter()
                    .any(|u| c.ends_with(u))
                    || c == "mach"
                    || c.starts_with("quat_"),
                "{c}"
            );
        }
    }

    #[test]
    fn the_monte_carlo_degrees_are_converted_and_the_ellipse_scaled() {
        let s = Summary {
            n: 2,
            mean: 0.1,
            sd: 0.01,
            min: 0.05,
            p05: 0.06,
            p50: 0.1,
            p95: 0.14,
            max: 0.15,
        };
        let d = s.scaled(1f64.to_degrees());
        assert!((d.mean - 0.1f64.to_degrees()).abs() < 1e-12);
        assert_eq!(d.n, 2);
        let e = Ellipse {
            mean_east_m: 1.0,
            mean_north_m: 2.0,
            covariance_m2: [[4.0, 0.0], [0.0, 1.0]],
            semi_major_m: 2.0,
            semi_minor_m: 1.0,
            major_axis_azimuth_rad: std::f64::consts::FRAC_PI_2,
        };
        let o = EllipseOut::from(&e);
        assert!((o.semi_major_95_m - 2.0 * 2.447_746_830_680_816).abs() < 1e-12);
        assert!((o.major_axis_azimuth_deg - 90.0).abs() < 1e-12);
    }
}
