//! Level turns: load factor, radius, rate, stall speed in the turn, and the turn envelope.
//!
//! Steady, level, coordinated turn (Anderson APD §5.15, eqs. 5.137–5.142):
//!
//! * n = L/W = 1/cos φ;
//! * radius R = V²/(g0·√(n² − 1)); rate ω = g0·√(n² − 1)/V;
//! * stall speed in the turn V_s,n = V_s·√n, V_s = √(2W/(ρ·S·CL_max));
//! * maximum instantaneous load factor n = min(q̄S·CL_max/W, n_limit);
//! * maximum sustained load factor: T_A(V) = D(n·W, V), capped by the instantaneous one;
//!   for a parabolic polar n = (q̄S/W)·√((T_A/(q̄S) − CD0)/K) (APD eq. 5.143);
//! * corner speed V* = √(2·n_limit·W/(ρ·S·CL_max)) (APD eq. 5.148).

use super::point::{Air, FlightPoint, PerformanceModel};
use super::solve::{brent_root, maximize, Maximum};
use super::{PerfError, G0_M_S2};

/// n = 1/cos φ for a level coordinated turn at bank φ (|φ| < 90°).
pub fn load_factor_for_bank(bank_rad: f64) -> Result<f64, PerfError> {
    if !(bank_rad.is_finite() && bank_rad.abs() < 89.9_f64.to_radians()) {
        return Err(PerfError::Input(format!(
            "bank angle must be between -89.9 and 89.9 deg for a level turn, got {:.3} deg",
            bank_rad.to_degrees()
        )));
    }
    Ok(1.0 / bank_rad.cos())
}

/// φ = acos(1/n), n ≥ 1.
pub fn bank_for_load_factor(load_factor: f64) -> Result<f64, PerfError> {
    if !(load_factor.is_finite() && load_factor >= 1.0) {
        return Err(PerfError::Input(format!(
            "a level turn needs a load factor of at least 1, got {load_factor}"
        )));
    }
    Ok((1.0 / load_factor).acos())
}

/// √(n² − 1) = tan φ, the horizontal lift per weight of a level turn. An n² − 1 below 1e-12
/// is the round-off of n = 1 (e.g. n = (V/V_s)² at V = V_s) and is taken as 0, so level flight
/// prints a turn rate of 0, not 7e-7 deg/s; n < 1 gives NaN (no level turn).
fn horizontal_lift_per_weight(load_factor: f64) -> f64 {
    let s = load_factor * load_factor - 1.0;
    if s.abs() < 1e-12 {
        0.0
    } else {
        s.sqrt()
    }
}

/// Turn radius V²/(g0·√(n² − 1)), m (infinite for n = 1).
pub fn turn_radius_m(airspeed_m_s: f64, load_factor: f64) -> f64 {
    airspeed_m_s * airspeed_m_s / (G0_M_S2 * horizontal_lift_per_weight(load_factor))
}

/// Turn rate g0·√(n² − 1)/V, rad/s.
pub fn turn_rate_rad_s(airspeed_m_s: f64, load_factor: f64) -> f64 {
    G0_M_S2 * horizontal_lift_per_weight(load_factor) / airspeed_m_s
}

/// What bounds the instantaneous load factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TurnLimit {
    /// CL_max (aerodynamic limit, below the corner speed).
    Lift,
    /// `[limits] load_factor` (structural limit, above the corner speed).
    Structure,
    /// Thrust = drag.
    Thrust,
}

impl TurnLimit {
    pub fn name(self) -> &'static str {
        match self {
            TurnLimit::Lift => "CL_max",
            TurnLimit::Structure => "structural limit",
            TurnLimit::Thrust => "thrust",
        }
    }
}

/// A level turn at a given speed and load factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelTurn {
    pub airspeed_m_s: f64,
    pub load_factor: f64,
    pub bank_rad: f64,
    pub radius_m: f64,
    pub turn_rate_rad_s: f64,
    /// 1-g stall speed and the stall speed in this turn V_s·√n, m/s.
    pub stall_speed_m_s: Option<f64>,
    pub stall_speed_turn_m_s: Option<f64>,
    /// The lift, drag and thrust at this turn.
    pub point: FlightPoint,
    /// T_A ≥ D: the turn can be held without losing speed or height.
    pub sustainable: bool,
    /// Specific excess power P_s = (T_A − D)·V/W, m/s (negative: the turn bleeds energy).
    pub specific_excess_power_m_s: f64,
}

/// A level turn at `airspeed_m_s` and `load_factor`. Infeasible (exit 1) if the turn needs
/// more than CL_max (below the stall speed in the turn) or exceeds the structural limit.
pub fn level_turn(
    model: &PerformanceModel,
    mass_kg: f64,
    airspeed_m_s: f64,
    load_factor: f64,
    air: &Air,
) -> Result<LevelTurn, PerfError> {
    let bank_rad = bank_for_load_factor(load_factor)?;
    if let Some(nmax) = model.load_factor_limit {
        if load_factor > nmax * (1.0 + 1e-12) {
            return Err(PerfError::Infeasible(format!(
                "a load factor of {load_factor:.3} g (bank {:.1} deg) exceeds the structural \
                 limit of {nmax} g in [limits]",
                bank_rad.to_degrees()
            )));
        }
    }
    let point = model.point(mass_kg, load_factor, airspeed_m_s, air)?;
    let vs = model.stall_speed_m_s(mass_kg, 1.0, air);
    let vs_n = vs.map(|v| v * load_factor.sqrt());
    if let Some(v) = vs_n {
        if airspeed_m_s < v * (1.0 - 1e-12) {
            return Err(PerfError::Infeasible(format!(
                "{airspeed_m_s:.2} m/s is below the stall speed in this turn, {v:.2} m/s \
                 (V_s·√n with n = {load_factor:.3}, CL {:.3} needed, CL_max {:.3})",
                point.cl,
                model.drag.cl_max().unwrap_or(f64::NAN)
            )));
        }
    }
    let w = mass_kg * G0_M_S2;
    Ok(LevelTurn {
        airspeed_m_s,
        load_factor,
        bank_rad,
        radius_m: turn_radius_m(airspeed_m_s, load_factor),
        turn_rate_rad_s: turn_rate_rad_s(airspeed_m_s, load_factor),
        stall_speed_m_s: vs,
        stall_speed_turn_m_s: vs_n,
        point,
        sustainable: point.throttle <= 1.0,
        specific_excess_power_m_s: (point.power_available_w - point.power_required_w) / w,
    })
}

/// Maximum instantaneous load factor min(q̄S·CL_max/W, n_limit) and what limits it; `None`
/// if neither CL_max nor a structural limit is known.
pub fn instantaneous_load_factor(
    model: &PerformanceModel,
    mass_kg: f64,
    airspeed_m_s: f64,
    air: &Air,
) -> Option<(f64, TurnLimit)> {
    let qs = 0.5 * air.density_kg_m3 * airspeed_m_s * airspeed_m_s * model.area_m2();
    let lift = model
        .drag
        .cl_max()
        .map(|c| (qs * c / (mass_kg * G0_M_S2), TurnLimit::Lift));
    let structure = model.load_factor_limit.map(|n| (n, TurnLimit::Structure));
    match (lift, structure) {
        (Some(l), Some(s)) => Some(if l.0 <= s.0 { l } else { s }),
        (l, s) => l.or(s),
    }
}

/// Maximum sustained load factor at one speed: T_A = D(n·W), capped by the instantaneous
/// limit; `None` when the thrust cannot hold even straight and level flight (n < 1).
pub fn sustained_load_factor(
    model: &PerformanceModel,
    mass_kg: f64,
    airspeed_m_s: f64,
    air: &Air,
) -> Result<Option<(f64, TurnLimit)>, PerfError> {
    // Where a trimmed model cannot trim, count the turn as unsustainable (finite negative
    // excess, so the bracket stays valid for Brent).
    let excess = |n: f64| -> Result<f64, PerfError> {
        Ok(match model.try_point(mass_kg, n, airspeed_m_s, air)? {
            Some(p) => p.thrust_available_n - p.drag_n,
            None => -1.0,
        })
    };
    if excess(1.0)? < 0.0 {
        return Ok(None);
    }
    let cap = instantaneous_load_factor(model, mass_kg, airspeed_m_s, air);
    if let Some((ncap, limit)) = cap {
        if ncap < 1.0 {
            return Ok(None);
        }
        if excess(ncap)? >= 0.0 {
            return Ok(Some((ncap, limit)));
        }
        return Ok(Some((
            brent_root(excess, 1.0, ncap, 1e-10)?,
            TurnLimit::Thrust,
        )));
    }
    let mut hi = 2.0;
    while excess(hi)? >= 0.0 {
        hi *= 2.0;
        if hi > 1e4 {
            return Err(PerfError::Numerical(
                "sustained load factor: thrust exceeds drag beyond n = 10000".into(),
            ));
        }
    }
    Ok(Some((
        brent_root(excess, 1.0, hi, 1e-10)?,
        TurnLimit::Thrust,
    )))
}

/// Corner speed V* = √(2·n_limit·W/(ρ·S·CL_max)): the lowest speed at which the structural
/// limit can be pulled, where the instantaneous turn rate is highest.
pub fn corner_speed_m_s(model: &PerformanceModel, mass_kg: f64, air: &Air) -> Option<f64> {
    let n = model.load_factor_limit?;
    model.stall_speed_m_s(mass_kg, n, air)
}

/// One speed of the turn envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeRow {
    pub airspeed_m_s: f64,
    /// Sustained: load factor, rate rad/s, radius m, limit (`None`: cannot hold level flight).
    pub sustained: Option<(f64, f64, f64, TurnLimit)>,
    /// Instantaneous: load factor, rate rad/s, radius m, limit.
    pub instantaneous: Option<(f64, f64, f64, TurnLimit)>,
}

fn with_rate(v: f64, nl: Option<(f64, TurnLimit)>) -> Option<(f64, f64, f64, TurnLimit)> {
    nl.map(|(n, l)| (n, turn_rate_rad_s(v, n), turn_radius_m(v, n), l))
}

/// The turn envelope at `speeds_m_s`.
pub fn turn_envelope(
    model: &PerformanceModel,
    mass_kg: f64,
    air: &Air,
    speeds_m_s: &[f64],
) -> Result<Vec<EnvelopeRow>, PerfError> {
    speeds_m_s
        .iter()
        .map(|&v| {
            Ok(EnvelopeRow {
                airspeed_m_s: v,
                sustained: with_rate(v, sustained_load_factor(model, mass_kg, v, air)?),
                instantaneous: with_rate(v, instantaneous_load_factor(model, mass_kg, v, air)),
            })
        })
        .collect()
}

/// Highest sustained turn rate over speed (stall … min(V_NE, M 0.95)); `None` if no speed
/// sustains a turn.
pub fn max_sustained_turn_rate(
    model: &PerformanceModel,
    mass_kg: f64,
    air: &Air,
) -> Result<Option<Maximum>, PerfError> {
    let (lo, hi) = model.speed_bounds(mass_kg, 1.0, air);
    maximize(
        |v| {
            Ok(match sustained_load_factor(model, mass_kg, v, air)? {
                Some((n, _)) if n > 1.0 => turn_rate_rad_s(v, n),
                Some(_) => 0.0,
                None => f64::NEG_INFINITY,
            })
        },
        lo,
        hi,
        64,
        1e-8 * hi,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::performance::{Isa, ParabolicPolar};
    use crate::model::{EngineKind, Propulsion};
    use nalgebra::Vector3;

    fn setup() -> (ParabolicPolar, Propulsion) {
        (
            ParabolicPolar::new(0.02, 0.05, 20.0, Some(1.5)).unwrap(),
            Propulsion {
                kind: EngineKind::Jet {
                    max_thrust_n: 20_000.0,
                    tsfc_kg_n_s: 2e-5,
                },
                lapse: 1.0,
                position_geom_m: Vector3::zeros(),
                thrust_angle_rad: 0.0,
                fuel_kg: 500.0,
            },
        )
    }

    /// The `setup()` aircraft in ISA with a structural load-factor limit.
    fn model<'a>(
        polar: &'a ParabolicPolar,
        p: &'a Propulsion,
        n_limit: f64,
    ) -> PerformanceModel<'a> {
        PerformanceModel {
            drag: polar,
            propulsion: p,
            atmosphere: Isa::default(),
            load_factor_limit: Some(n_limit),
            max_airspeed_m_s: None,
            max_mach: None,
        }
    }

    /// A 60° bank gives n = 2 exactly and raises the stall speed by √2 (seed document,
    /// "Turn performance"; Anderson APD eq. 5.138).
    #[test]
    fn sixty_degree_bank() {
        let n = load_factor_for_bank(60f64.to_radians()).unwrap();
        assert!((n - 2.0).abs() < 1e-14);
        let (polar, p) = setup();
        let m = model(&polar, &p, 4.0);
        let air = Isa::default().air(0.0).unwrap();
        let t = level_turn(&m, 3000.0, 100.0, n, &air).unwrap();
        let ratio = t.stall_speed_turn_m_s.unwrap() / t.stall_speed_m_s.unwrap();
        assert!((ratio - 2f64.sqrt()).abs() < 1e-14);
        // R = V²/(g√3), ω = g√3/V.
        assert!((t.radius_m - 1e4 / (G0_M_S2 * 3f64.sqrt())).abs() < 1e-9);
        assert!((t.turn_rate_rad_s * t.radius_m - 100.0).abs() < 1e-12);
        assert!((t.bank_rad - 60f64.to_radians()).abs() < 1e-14);
    }

    /// n = 1 plus round-off (n = (V/V_s)² at V = V_s) is level flight: rate 0, radius ∞;
    /// a load factor just above 1 is a real, slow turn.
    #[test]
    fn load_factor_one_plus_round_off_is_level_flight() {
        assert_eq!(turn_rate_rad_s(20.0, 1.0 + 4.0 * f64::EPSILON), 0.0);
        assert!(turn_radius_m(20.0, 1.0 - 2.0 * f64::EPSILON).is_infinite());
        assert!(turn_rate_rad_s(20.0, 1.0 + 1e-6) > 0.0);
    }

    #[test]
    fn infeasible_turns() {
        let (polar, p) = setup();
        let m = model(&polar, &p, 4.0);
        let air = Isa::default().air(0.0).unwrap();
        // Past the structural limit.
        assert!(matches!(
            level_turn(&m, 3000.0, 150.0, 5.0, &air),
            Err(PerfError::Infeasible(_))
        ));
        // V_s = √(2·3000·g/(1.225·20·1.5)) = 40.0 m/s; at n = 2 stall is 56.6 m/s.
        assert!(matches!(
            level_turn(&m, 3000.0, 50.0, 2.0, &air),
            Err(PerfError::Infeasible(_))
        ));
        assert!(level_turn(&m, 3000.0, 60.0, 2.0, &air).is_ok());
        assert!(matches!(
            load_factor_for_bank(90f64.to_radians()),
            Err(PerfError::Input(_))
        ));
    }

    /// Sustained n from T = D at n·W against the parabolic closed form
    /// n = (q̄S/W)·√((T/(q̄S) − CD0)/K) (Anderson APD eq. 5.143); the corner speed where the
    /// CL_max and structural limits meet.
    #[test]
    fn sustained_and_corner() {
        let (polar, p) = setup();
        let m = model(&polar, &p, 9.0);
        let air = Isa::default().air(0.0).unwrap();
        let (mass, v) = (3000.0, 120.0);
        let qs = 0.5 * air.density_kg_m3 * v * v * 20.0;
        // Thrust available: 20 kN·σ with σ = ρ_US1976(0)/1.225 (not exactly 1).
        let t = m.point(mass, 1.0, v, &air).unwrap().thrust_available_n;
        let exact = qs / (mass * G0_M_S2) * ((t / qs - 0.02) / 0.05_f64).sqrt();
        let (n, lim) = sustained_load_factor(&m, mass, v, &air).unwrap().unwrap();
        assert_eq!(lim, TurnLimit::Thrust);
        assert!((n - exact).abs() < 1e-9, "{n} vs {exact}");
        let vc = corner_speed_m_s(&m, mass, &air).unwrap();
        let (ni, l) = instantaneous_load_factor(&m, mass, vc, &air).unwrap();
        assert!((ni - 9.0).abs() < 1e-9, "{ni} {l:?}");
        let (ni, l) = instantaneous_load_factor(&m, mass, 0.9 * vc, &air).unwrap();
        assert!(l == TurnLimit::Lift && ni < 9.0);
        let best = max_sustained_turn_rate(&m, mass, &air).unwrap().unwrap();
        assert!(best.value > 0.0 && best.x > 0.0);
    }
}

/// One row of the turn envelope as reported (JSON `envelope`, the `-o` CSV): the sustained
/// and instantaneous load factor, rate and radius, `null` where level flight is impossible.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct TurnEnvelopeRow {
    pub airspeed_m_s: f64,
    pub sustained_load_factor: Option<f64>,
    pub sustained_turn_rate_deg_s: Option<f64>,
    pub sustained_radius_m: Option<f64>,
    /// What caps the sustained turn (`thrust`, `CL_max`, `structural limit`).
    pub sustained_limit: Option<String>,
    pub instantaneous_load_factor: Option<f64>,
    pub instantaneous_turn_rate_deg_s: Option<f64>,
    pub instantaneous_radius_m: Option<f64>,
    pub instantaneous_limit: Option<String>,
}

impl From<&EnvelopeRow> for TurnEnvelopeRow {
    fn from(r: &EnvelopeRow) -> Self {
        let part = |x: Option<(f64, f64, f64, TurnLimit)>| {
            (
                x.map(|x| x.0),
                x.map(|x| x.1.to_degrees()),
                x.map(|x| x.2).filter(|r| r.is_finite()),
                x.map(|x| x.3.name().to_string()),
            )
        };
        let (sn, sw, sr, sl) = part(r.sustained);
        let (i_n, iw, ir, il) = part(r.instantaneous);
        TurnEnvelopeRow {
            airspeed_m_s: r.airspeed_m_s,
            sustained_load_factor: sn,
            sustained_turn_rate_deg_s: sw,
            sustained_radius_m: sr,
            sustained_limit: sl,
            instantaneous_load_factor: i_n,
            instantaneous_turn_rate_deg_s: iw,
            instantaneous_radius_m: ir,
            instantaneous_limit: il,
        }
    }
}

/// The result of `flightmech turn`: the requested level turn, the corner speed and the best
/// turn rates, and the envelope against speed. Angles in degrees (`_deg`, `_deg_s`).
#[derive(Clone, Debug, serde::Serialize, schemars::JsonSchema)]
pub struct TurnReport {
    #[serde(flatten)]
    pub echo: super::Echo,
    /// ISA geopotential altitude, m.
    pub altitude_m: f64,
    /// True airspeed, m/s.
    pub airspeed_m_s: f64,
    /// n = L/W = 1/cos(bank), g.
    pub load_factor: f64,
    pub bank_deg: f64,
    pub radius_m: f64,
    pub turn_rate_deg_s: f64,
    pub time_for_360_s: f64,
    /// Stall speed in the turn, V_s·√n.
    pub stall_speed_m_s: Option<f64>,
    /// Stall speed wings level (1 g).
    pub stall_speed_1g_m_s: Option<f64>,
    pub stall_speed_ratio: Option<f64>,
    pub cl: f64,
    pub drag_n: f64,
    pub thrust_available_n: f64,
    /// Full-throttle thrust ≥ drag.
    pub sustainable: bool,
    /// (T − D)·V/W.
    pub specific_excess_power_m_s: f64,
    pub load_factor_limit: Option<f64>,
    pub corner_speed_m_s: Option<f64>,
    pub max_instantaneous_turn_rate_deg_s: Option<f64>,
    pub max_sustained_turn_rate_deg_s: Option<f64>,
    pub max_sustained_turn_rate_airspeed_m_s: Option<f64>,
    pub assumptions: Vec<String>,
    /// The envelope against true airspeed, stall speed to the top speed.
    pub envelope: Vec<TurnEnvelopeRow>,
}

/// What `flightmech turn` computes: the level turn at `airspeed_m_s` and `load_factor`, the
/// corner speed (V* = V_s·√n_max), the best instantaneous and sustained turn rates, and the
/// envelope at `points` speeds from the 1-g stall speed to the top speed.
pub fn turn_report(
    model: &PerformanceModel,
    echo: super::Echo,
    air: &Air,
    altitude_m: f64,
    airspeed_m_s: f64,
    load_factor: f64,
    points: usize,
) -> Result<TurnReport, PerfError> {
    let m = echo.mass_kg;
    let turn = level_turn(model, m, airspeed_m_s, load_factor, air)?;
    let corner = corner_speed_m_s(model, m, air);
    let best = if model.has_engine() {
        max_sustained_turn_rate(model, m, air)?
    } else {
        None
    };
    let inst_at_corner = corner
        .and_then(|vc| instantaneous_load_factor(model, m, vc, air).map(|(n, _)| (vc, n)))
        .map(|(vc, n)| turn_rate_rad_s(vc, n).to_degrees());
    let (lo, hi) = model.speed_bounds(m, 1.0, air);
    let speeds = super::solve::linspace(lo, hi, points);
    let envelope = turn_envelope(model, m, air, &speeds)?;
    Ok(TurnReport {
        echo,
        altitude_m,
        airspeed_m_s,
        load_factor,
        bank_deg: turn.bank_rad.to_degrees(),
        radius_m: turn.radius_m,
        turn_rate_deg_s: turn.turn_rate_rad_s.to_degrees(),
        time_for_360_s: 2.0 * std::f64::consts::PI / turn.turn_rate_rad_s,
        stall_speed_m_s: turn.stall_speed_turn_m_s,
        stall_speed_1g_m_s: turn.stall_speed_m_s,
        stall_speed_ratio: turn
            .stall_speed_m_s
            .zip(turn.stall_speed_turn_m_s)
            .map(|(a, b)| b / a),
        cl: turn.point.cl,
        drag_n: turn.point.drag_n,
        thrust_available_n: turn.point.thrust_available_n,
        sustainable: turn.sustainable,
        specific_excess_power_m_s: turn.specific_excess_power_m_s,
        load_factor_limit: model.load_factor_limit,
        corner_speed_m_s: corner,
        max_instantaneous_turn_rate_deg_s: inst_at_corner,
        max_sustained_turn_rate_deg_s: best.map(|b| b.value.to_degrees()),
        max_sustained_turn_rate_airspeed_m_s: best.map(|b| b.x),
        assumptions: [
            "steady, level, coordinated turn at constant altitude and airspeed; still air",
            "n = L/W = 1/cos(bank); R = V^2/(g0 sqrt(n^2-1)); omega = g0 sqrt(n^2-1)/V",
            "stall speed from CL_max, constant with speed (no Mach or Reynolds effect)",
            "sustained: full-throttle thrust = drag at lift n*W",
        ]
        .map(String::from)
        .to_vec(),
        envelope: envelope.iter().map(TurnEnvelopeRow::from).collect(),
    })
}
