//! The typed JSON results of `flightmech modes`: the modes with their characteristics and
//! eigenvectors, the approximations, the flying-qualities checks ([`ModesReport`]), the
//! `--matrices` file ([`MatricesFile`]) and the CG-sweep summary ([`CgSweepSummary`]).

use super::approximations::Approximation;
use super::flying_qualities::{Check, Level, Spec};
use super::naming::Mode;
use super::ModalAnalysis;
use schemars::JsonSchema;
use serde::Serialize;

/// One component of an eigenvector (scaled: the largest is 1 with phase 0).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct EigenComponent {
    pub state: String,
    pub magnitude: f64,
    pub phase_deg: f64,
}

/// One mode: its eigenvalue (1/s), characteristics and shape.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ModeReport {
    pub name: String,
    pub kind: String,
    pub eigenvalue_re: f64,
    pub eigenvalue_im: f64,
    pub omega_n_rad_s: f64,
    pub zeta: Option<f64>,
    pub omega_d_rad_s: Option<f64>,
    pub period_s: Option<f64>,
    pub t_half_s: Option<f64>,
    pub t_double_s: Option<f64>,
    pub time_constant_s: Option<f64>,
    pub cycles_to_half: Option<f64>,
    pub eigenvector: Vec<EigenComponent>,
    pub notes: Vec<String>,
}

impl From<&Mode> for ModeReport {
    fn from(m: &Mode) -> Self {
        let c = &m.characteristics;
        ModeReport {
            name: m.name.clone(),
            kind: m.kind.label().into(),
            eigenvalue_re: c.eigenvalue_re,
            eigenvalue_im: c.eigenvalue_im,
            omega_n_rad_s: c.omega_n_rad_s,
            zeta: c.zeta,
            omega_d_rad_s: c.omega_d_rad_s,
            period_s: c.period_s,
            t_half_s: c.t_half_s,
            t_double_s: c.t_double_s,
            time_constant_s: c.time_constant_s,
            cycles_to_half: c.cycles_to_half,
            eigenvector: m
                .shape
                .iter()
                .zip(&m.state_names)
                .map(|(v, n)| EigenComponent {
                    state: (*n).into(),
                    magnitude: v.abs(),
                    phase_deg: v.arg().to_degrees(),
                })
                .collect(),
            notes: m.notes.clone(),
        }
    }
}

/// A classic approximation of a mode against the exact root (1/s).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ApproximationReport {
    pub mode: String,
    pub method: String,
    pub approx_re: f64,
    pub approx_im: f64,
    pub exact_re: f64,
    pub exact_im: f64,
    pub omega_n_diff_percent: f64,
    pub zeta_diff_percent: Option<f64>,
}

/// One MIL-F-8785C requirement checked.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct CheckReport {
    pub mode: String,
    pub parameter: String,
    pub unit: String,
    pub value: f64,
    /// Level 1, 2, 3, or 4 (worse than 3).
    pub level: Level,
    /// The Level 1 limits in words.
    pub level1: String,
    pub paragraph: String,
}

/// The flying-qualities verdict.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct FlyingQualities {
    pub standard: String,
    pub class: u8,
    pub category: String,
    pub n_alpha_g_per_rad: f64,
    pub worst_level: Option<Level>,
    pub checks: Vec<CheckReport>,
}

/// The result of `flightmech modes`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ModesReport {
    pub version: String,
    pub vehicle: String,
    /// The trimmed condition (`kind`, airspeed, altitude, mass, CG … as the plant echoes it).
    pub condition: serde_json::Value,
    /// `body` or `stability`.
    pub axes: String,
    pub longitudinal_states: Vec<String>,
    pub lateral_states: Vec<String>,
    pub eigenvector_scaling: String,
    pub modes: Vec<ModeReport>,
    pub approximations: Vec<ApproximationReport>,
    /// The coupled (full) model's modes, when computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub full_modes: Option<Vec<ModeReport>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flying_qualities: Option<FlyingQualities>,
}

/// The `modes` report of one analysis.
#[allow(clippy::too_many_arguments)]
pub fn modes_report(
    vehicle: &str,
    condition: serde_json::Value,
    a: &ModalAnalysis,
    axes: &str,
    approximations: &[Approximation],
    spec: Option<Spec>,
    checks: &[Check],
    n_alpha_per_rad: f64,
) -> ModesReport {
    let names = |m: &super::linearise::LinearModel| -> Vec<String> {
        m.states.iter().map(|s| s.name.to_string()).collect()
    };
    ModesReport {
        version: env!("CARGO_PKG_VERSION").into(),
        vehicle: vehicle.into(),
        condition,
        axes: axes.into(),
        longitudinal_states: names(&a.longitudinal),
        lateral_states: names(&a.lateral),
        eigenvector_scaling: "u/V, w/V, v/V (or alpha, beta, rad), p*b/2V, q*c/2V, r*b/2V, angles rad, positions*g/V^2; largest component 1 with phase 0".into(),
        modes: a.modes().map(ModeReport::from).collect(),
        approximations: approximations
            .iter()
            .map(|ap| ApproximationReport {
                mode: ap.kind.label().into(),
                method: ap.method.into(),
                approx_re: ap.approx.re,
                approx_im: ap.approx.im.abs(),
                exact_re: ap.exact.re,
                exact_im: ap.exact.im.abs(),
                omega_n_diff_percent: ap.omega_n_diff_percent,
                zeta_diff_percent: ap.zeta_diff_percent,
            })
            .collect(),
        full_modes: a
            .full_modes
            .as_ref()
            .map(|f| f.iter().map(ModeReport::from).collect()),
        flying_qualities: spec.map(|spec| FlyingQualities {
            standard: "MIL-F-8785C".into(),
            class: spec.class,
            category: spec.category.to_string(),
            n_alpha_g_per_rad: n_alpha_per_rad,
            worst_level: checks.iter().map(|c| c.level).max(),
            checks: checks
                .iter()
                .map(|c| CheckReport {
                    mode: c.mode.into(),
                    parameter: c.parameter.into(),
                    unit: c.unit.into(),
                    value: c.value,
                    level: c.level,
                    level1: c.level1.clone(),
                    paragraph: c.paragraph.into(),
                })
                .collect(),
        }),
    }
}

/// The `--matrices FILE.json` file: the full, longitudinal and lateral linear models.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct MatricesFile {
    pub version: String,
    pub full: serde_json::Value,
    pub longitudinal: serde_json::Value,
    pub lateral: serde_json::Value,
}

/// The stdout summary of a CG sweep (`modes --sweep-cg`).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct CgSweepSummary {
    pub version: String,
    pub vehicle: String,
    /// The swept quantity, `cg_x_m`.
    pub sweep: String,
    pub points: usize,
    pub trimmed: usize,
    /// The CSV file written.
    pub output: String,
    pub tracks: Vec<String>,
}
