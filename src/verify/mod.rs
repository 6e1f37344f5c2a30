//! The built-in verification suite (`flightmech verify`): each [`Case`] computes one
//! quantity with the project's own code and compares it with a published reference.
//!
//! A case is defined once and used twice: by the command, and by the validation tests
//! (`tests/integration/verify.rs`). The computations live in [`cases`]; the reference
//! numbers, their sources and tolerances in one data file, `src/verify/references.toml`
//! (compiled in as [`REFERENCES_TOML`]; `--references FILE` reads another copy). Every
//! vehicle and data file a case needs is compiled into the binary too, so the suite runs
//! anywhere after `cargo install`. The core never prints.
//!
//! Pass criterion of a case with n samples (sᵢ our value, rᵢ the reference):
//! max over i of |sᵢ − rᵢ| ≤ t (absolute tolerance) or |sᵢ − rᵢ| / |rᵢ| ≤ t (relative).

pub mod cases;
pub mod references;
pub mod report;
pub mod round_earth;
pub mod vlm;

pub use references::{parse_references, CaseReference, References};

/// The reference data file compiled into the binary.
pub const REFERENCES_TOML: &str = include_str!("references.toml");

/// The name under which the compiled-in reference file is reported in errors.
pub const REFERENCES_NAME: &str = "src/verify/references.toml";

/// How far our value may be from the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// |ours − reference| ≤ t, in the case's unit.
    Absolute(f64),
    /// |ours − reference| / |reference| ≤ t.
    Relative(f64),
}

impl Tolerance {
    /// The error of `ours` against `reference` in this tolerance's measure.
    pub fn error(&self, ours: f64, reference: f64) -> f64 {
        match self {
            Tolerance::Absolute(_) => (ours - reference).abs(),
            Tolerance::Relative(_) => (ours - reference).abs() / reference.abs(),
        }
    }
    /// The bound t.
    pub fn bound(&self) -> f64 {
        match self {
            Tolerance::Absolute(t) | Tolerance::Relative(t) => *t,
        }
    }
    pub fn is_relative(&self) -> bool {
        matches!(self, Tolerance::Relative(_))
    }
}

/// What a case's table in `references.toml` holds besides source, tolerance and reason.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// `value = x`.
    Value,
    /// `values = [x, …]`, one per label.
    Values(&'static [&'static str]),
    /// `rows = [[s, x], …]`: the sample input s (in `input_unit`) and the reference x.
    Rows {
        input: &'static str,
        input_unit: &'static str,
    },
    /// No value key: the reference is a data file compiled into the binary (described here).
    Data(&'static str),
}

/// One compared sample: where it is, the reference and our value.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// "t = 12.3 s, q", "Z = 11000 m", "" for a single value.
    pub label: String,
    pub reference: f64,
    pub ours: f64,
}

/// A verification case: what is compared, and the computation that produces our value.
#[derive(Clone, Copy)]
pub struct Case {
    /// Dotted id, e.g. `nesc02.rates`; also its table in `references.toml`.
    pub id: &'static str,
    /// Heading the case is listed under.
    pub group: &'static str,
    /// What is compared.
    pub quantity: &'static str,
    /// Unit of the reference, our value and an absolute tolerance ("1" for none).
    pub unit: &'static str,
    pub shape: Shape,
    /// Our samples against the reference (computations shared between cases are cached in
    /// the [`cases::Context`]).
    pub compute: fn(&cases::Context, &CaseReference) -> Result<Vec<Sample>, String>,
}

/// The outcome of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    pub id: &'static str,
    pub group: &'static str,
    pub quantity: &'static str,
    pub unit: &'static str,
    pub reference: CaseReference,
    /// Number of samples compared.
    pub samples: usize,
    /// The sample with the largest error (`None` if the computation failed).
    pub worst: Option<Sample>,
    /// Largest error over the samples, in the tolerance's measure (NaN if it failed).
    pub error: f64,
    /// Largest minus smallest error over the samples (0 for one sample): when this is at
    /// noise level the error is uniform and the worst sample is an accident of rounding.
    pub error_spread: f64,
    pub pass: bool,
    /// Why the computation failed, if it did.
    pub failure: Option<String>,
}

/// Run one case against its reference.
pub fn run_case(case: &Case, reference: &CaseReference, ctx: &cases::Context) -> CaseResult {
    let base = CaseResult {
        id: case.id,
        group: case.group,
        quantity: case.quantity,
        unit: case.unit,
        reference: reference.clone(),
        samples: 0,
        worst: None,
        error: f64::NAN,
        error_spread: f64::NAN,
        pass: false,
        failure: None,
    };
    let samples = match (case.compute)(ctx, reference) {
        Ok(s) if s.is_empty() => {
            return CaseResult {
                failure: Some("the computation produced no sample".into()),
                ..base
            }
        }
        Ok(s) => s,
        Err(e) => {
            return CaseResult {
                failure: Some(e),
                ..base
            }
        }
    };
    let tol = reference.tolerance;
    let mut worst = 0usize;
    let mut error = f64::NEG_INFINITY;
    let mut least = f64::INFINITY;
    for (i, s) in samples.iter().enumerate() {
        let e = tol.error(s.ours, s.reference);
        least = least.min(e);
        // A NaN error is the worst possible: it fails the case.
        if e.is_nan() || e > error {
            worst = i;
            error = e;
            if e.is_nan() {
                break;
            }
        }
    }
    CaseResult {
        samples: samples.len(),
        pass: error.is_finite() && error <= tol.bound(),
        error: if error.is_finite() { error } else { f64::NAN },
        error_spread: error - least,
        worst: Some(samples[worst].clone()),
        failure: if error.is_finite() {
            None
        } else {
            Some("a non-finite value".into())
        },
        ..base
    }
}

/// Does `id` match `pattern`: a glob with `*`, else a substring of the id.
pub fn matches(id: &str, pattern: &str) -> bool {
    if !pattern.contains('*') {
        return id.contains(pattern);
    }
    let parts: Vec<&str> = pattern.split('*').collect();
    let mut rest = id;
    for (i, p) in parts.iter().enumerate() {
        if i == 0 {
            match rest.strip_prefix(p) {
                Some(r) => rest = r,
                None => return false,
            }
        } else if i == parts.len() - 1 {
            return p.is_empty() || rest.ends_with(p);
        } else {
            match rest.find(p) {
                Some(k) => rest = &rest[k + p.len()..],
                None => return false,
            }
        }
    }
    rest.is_empty()
}

/// Every case of the suite, in report order: the cases of [`cases::CASES`] with the
/// round-Earth NESC group and the Coriolis case ([`round_earth`]) after NESC case 2.
pub fn all_cases() -> &'static [Case] {
    static ALL: std::sync::LazyLock<Vec<Case>> = std::sync::LazyLock::new(|| {
        let base = cases::CASES;
        let after = base
            .iter()
            .rposition(|c| c.id.starts_with("nesc02."))
            .map_or(0, |i| i + 1);
        let mut v = Vec::with_capacity(base.len() + 87);
        v.extend_from_slice(&base[..after]);
        v.extend_from_slice(&round_earth::NESC_CASE_LIST);
        v.extend_from_slice(&round_earth::F16_CASE_LIST);
        v.extend_from_slice(&round_earth::CORIOLIS_CASES);
        v.extend_from_slice(&base[after..]);
        v.extend_from_slice(&vlm::VLM_CASES);
        v
    });
    &ALL
}

/// Run the cases whose id matches `pattern` (all if `None`), in order. `progress` is called
/// before each case with (index, count, id).
pub fn run(
    refs: &References,
    pattern: Option<&str>,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Vec<CaseResult> {
    let ctx = cases::Context::default();
    let selected: Vec<&Case> = all_cases()
        .iter()
        .filter(|c| pattern.is_none_or(|p| matches(c.id, p)))
        .collect();
    let n = selected.len();
    selected
        .iter()
        .enumerate()
        .map(|(i, c)| {
            progress(i, n, c.id);
            run_case(
                c,
                refs.get(c.id).expect("references cover every case"),
                &ctx,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_and_substring() {
        assert!(matches("nesc02.rates", "nesc"));
        assert!(matches("nesc02.rates", "rates"));
        assert!(matches("nesc02.rates", "nesc02.*"));
        assert!(matches("b747.phugoid.re", "b747.*.re"));
        assert!(!matches("b747.phugoid.im", "b747.*.re"));
        assert!(matches("us1976.density", "*"));
        assert!(!matches("us1976.density", "nesc*"));
        assert!(matches("anderson.cl", "*cl"));
    }

    #[test]
    fn tolerance_measures() {
        assert_eq!(Tolerance::Absolute(1.0).error(3.0, 1.0), 2.0);
        assert_eq!(Tolerance::Relative(1.0).error(3.0, 2.0), 0.5);
    }

    #[test]
    fn embedded_references_cover_every_case() {
        let refs = parse_references(REFERENCES_TOML, REFERENCES_NAME).unwrap();
        for c in all_cases() {
            assert!(refs.get(c.id).is_some(), "{}", c.id);
        }
    }
}
