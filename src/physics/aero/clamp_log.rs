//! The record of polar clamping (docs/polars.md: "never silent").
//!
//! Every evaluation of the surfaces model that holds a polar at the edge of its table (α
//! outside the polar's range, or a Reynolds number outside the polars') under
//! [`OutOfRange::Clamp`](crate::model::polar::OutOfRange) is recorded here, from whichever
//! thread evaluates it. The core never prints: the command reads the record with [`take`]
//! when it has its answer and reports it on stderr (and in its JSON warnings where it has
//! them). A solver that explores states it does not report (trim's iterations) discards the
//! record of its exploration with [`take`] and reports its own solution.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

static ALPHA_EVALUATIONS: AtomicU64 = AtomicU64::new(0);
static RE_EVALUATIONS: AtomicU64 = AtomicU64::new(0);
static WORST: Mutex<Option<Worst>> = Mutex::new(None);

/// The strip α farthest outside its polar's range.
#[derive(Clone, Debug, PartialEq)]
struct Worst {
    surface: String,
    alpha_rad: f64,
    range_rad: (f64, f64),
}

/// What was clamped since the last [`take`].
#[derive(Clone, Debug, PartialEq)]
pub struct ClampSummary {
    /// Evaluations with at least one strip's α outside its polar (held at the edge).
    pub alpha_evaluations: u64,
    /// Evaluations with a strip's Reynolds number outside the polars' range (edge polar).
    pub reynolds_evaluations: u64,
    /// The surface, α and polar range of the worst α excursion (lattice models, which do not
    /// say which strip, leave it out).
    pub worst: Option<(String, f64, (f64, f64))>,
}

impl ClampSummary {
    /// The warnings a command prints, one per kind of clamping.
    pub fn messages(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.alpha_evaluations > 0 {
            let worst = match &self.worst {
                Some((s, a, (lo, hi))) => format!(
                    " (worst: `{s}` at α = {:.1}°, its polar covers {:.1}° … {:.1}°)",
                    a.to_degrees(),
                    lo.to_degrees(),
                    hi.to_degrees()
                ),
                None => String::new(),
            };
            out.push(format!(
                "a strip's angle of attack was outside its polar in {} evaluation{} and the polar was held at its edge{worst}; results there rest on the edge values (extend the polar, docs/polars.md)",
                self.alpha_evaluations,
                if self.alpha_evaluations == 1 { "" } else { "s" }
            ));
        }
        if self.reynolds_evaluations > 0 {
            out.push(format!(
                "a strip's Reynolds number was outside its polars' range in {} evaluation{}: the edge polar was used (`flightmech check` gives each surface's Reynolds numbers at the file's condition against its polars')",
                self.reynolds_evaluations,
                if self.reynolds_evaluations == 1 { "" } else { "s" }
            ));
        }
        out
    }
}

thread_local! {
    /// Nesting depth of [`unrecorded`] on this thread.
    static QUIET: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// Run `f` without recording its clamping on this thread (a solver's exploration).
pub fn unrecorded<T>(f: impl FnOnce() -> T) -> T {
    struct Guard;
    impl Drop for Guard {
        fn drop(&mut self) {
            QUIET.with(|q| q.set(q.get() - 1));
        }
    }
    QUIET.with(|q| q.set(q.get() + 1));
    let _g = Guard;
    f()
}

fn quiet() -> bool {
    QUIET.with(|q| q.get() > 0)
}

/// Record one evaluation that clamped: `alpha` the worst strip outside its polar (surface,
/// α, range), if any; `reynolds` whether a Reynolds number was outside the polars.
pub fn record(alpha: Option<(&str, f64, (f64, f64))>, reynolds: bool) {
    if quiet() {
        return;
    }
    if reynolds {
        RE_EVALUATIONS.fetch_add(1, Ordering::Relaxed);
    }
    let Some((surface, alpha_rad, range_rad)) = alpha else {
        return;
    };
    ALPHA_EVALUATIONS.fetch_add(1, Ordering::Relaxed);
    let out = excursion(alpha_rad, range_rad);
    let mut w = WORST.lock().unwrap_or_else(|p| p.into_inner());
    if w.as_ref()
        .is_none_or(|w| out > excursion(w.alpha_rad, w.range_rad))
    {
        *w = Some(Worst {
            surface: surface.to_string(),
            alpha_rad,
            range_rad,
        });
    }
}

/// Record an α clamp without a strip to name (the lattice).
pub fn record_unnamed(alpha: bool, reynolds: bool) {
    if quiet() {
        return;
    }
    if alpha {
        ALPHA_EVALUATIONS.fetch_add(1, Ordering::Relaxed);
    }
    if reynolds {
        RE_EVALUATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

/// How far α lies outside the range, rad (NaN counts as nothing).
fn excursion(alpha: f64, (lo, hi): (f64, f64)) -> f64 {
    let d = (lo - alpha).max(alpha - hi);
    if d.is_nan() {
        0.0
    } else {
        d
    }
}

/// The record since the last call (None if nothing was clamped), and reset it.
pub fn take() -> Option<ClampSummary> {
    let alpha_evaluations = ALPHA_EVALUATIONS.swap(0, Ordering::Relaxed);
    let reynolds_evaluations = RE_EVALUATIONS.swap(0, Ordering::Relaxed);
    let worst = WORST
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .take()
        .map(|w| (w.surface, w.alpha_rad, w.range_rad));
    (alpha_evaluations > 0 || reynolds_evaluations > 0).then_some(ClampSummary {
        alpha_evaluations,
        reynolds_evaluations,
        worst,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_worst_excursion() {
        let s = ClampSummary {
            alpha_evaluations: 3,
            reynolds_evaluations: 1,
            worst: Some(("fin".into(), 1.0, (-0.3, 0.3))),
        };
        let m = s.messages();
        assert_eq!(m.len(), 2);
        assert!(
            m[0].contains("3 evaluations") && m[0].contains("`fin` at α = 57.3°"),
            "{}",
            m[0]
        );
        assert!(m[0].contains("-17.2° … 17.2°"), "{}", m[0]);
        assert!(m[1].contains("1 evaluation:"), "{}", m[1]);
        assert!(excursion(0.5, (-0.3, 0.3)) > excursion(0.4, (-0.3, 0.3)));
        assert_eq!(excursion(f64::NAN, (-0.3, 0.3)), 0.0);
    }
}
