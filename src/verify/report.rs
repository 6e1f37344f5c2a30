//! The typed result of `flightmech verify --format json`: every case's reference, tolerance
//! and worst sample, and the tally.

use super::CaseResult;
use super::Tolerance;
use schemars::JsonSchema;
use serde::Serialize;

/// One verification case.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct VerifyCase {
    pub id: String,
    pub group: String,
    pub quantity: String,
    /// Unit of the reference and of ours.
    pub unit: String,
    /// The published source of the reference.
    pub source: String,
    /// `absolute` or `relative`.
    pub tolerance_kind: String,
    pub tolerance: f64,
    /// Why that tolerance.
    pub reason: String,
    pub samples: usize,
    pub worst_label: Option<String>,
    /// The worst sample's reference value (`null` if the computation failed).
    pub reference: Option<f64>,
    pub ours: Option<f64>,
    /// Largest error, in the tolerance's measure.
    pub error: Option<f64>,
    pub pass: bool,
    pub failure: Option<String>,
}

/// What `verify` was asked.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct VerifyInputs {
    /// The reference file.
    pub references: String,
    /// The case pattern, if one was given.
    pub case: Option<String>,
}

/// The result of `flightmech verify`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct VerifyReport {
    pub version: String,
    pub inputs: VerifyInputs,
    pub passed: usize,
    pub total: usize,
    pub cases: Vec<VerifyCase>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The report of `results`, run against `references` for the case pattern `case`.
pub fn verify_report(
    results: &[CaseResult],
    references: String,
    case: Option<String>,
) -> VerifyReport {
    let cases = results
        .iter()
        .map(|r| {
            let (kind, bound) = match r.reference.tolerance {
                Tolerance::Absolute(b) => ("absolute", b),
                Tolerance::Relative(b) => ("relative", b),
            };
            VerifyCase {
                id: r.id.into(),
                group: r.group.into(),
                quantity: r.quantity.into(),
                unit: r.unit.into(),
                source: r.reference.source.clone(),
                tolerance_kind: kind.into(),
                tolerance: bound,
                reason: r.reference.reason.clone(),
                samples: r.samples,
                worst_label: r.worst.as_ref().map(|w| w.label.clone()),
                reference: r.worst.as_ref().and_then(|w| finite(w.reference)),
                ours: r.worst.as_ref().and_then(|w| finite(w.ours)),
                error: finite(r.error),
                pass: r.pass,
                failure: r.failure.clone(),
            }
        })
        .collect();
    VerifyReport {
        version: env!("CARGO_PKG_VERSION").into(),
        inputs: VerifyInputs { references, case },
        passed: results.iter().filter(|r| r.pass).count(),
        total: results.len(),
        cases,
    }
}
