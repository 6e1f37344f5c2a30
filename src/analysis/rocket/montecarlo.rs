//! Monte Carlo dispersion of rocket flights, reproducible and shardable.
//!
//! Run `i` of a study with seed `S` draws its parameters from a ChaCha8 stream whose 256-bit
//! key is expanded from `S` by SplitMix64 (Steele, Lea & Flood 2014) and whose stream number
//! is `i`; each dispersed parameter reads its own block of 1024 words of that stream (word
//! position 1024·j for parameter j), so a run's draws depend only on (S, i, parameter) —
//! not on the thread that runs it, the order of the runs, which other parameters are
//! dispersed, or how the study is split into shards.
//!
//! Shard K of N runs the contiguous block of run indices [⌊(K−1)·R/N⌋, ⌊K·R/N⌋): the shards'
//! CSVs concatenated in shard order are the single-machine CSV, row for row.

use super::flight::{fly, FlightError, RocketModel, RunParams, Settings};
use crate::model::{Dispersion, Distribution};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution as _, Normal, StandardNormal};
use rayon::prelude::*;
use std::ops::Range;

/// Words of the ChaCha stream reserved for each parameter.
const WORDS_PER_PARAMETER: u128 = 1024;

/// SplitMix64 step (Steele, Lea & Flood, OOPSLA 2014; Vigna's reference constants).
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random stream of run `run` of the study seeded with `seed`.
pub fn run_rng(seed: u64, run: u64) -> ChaCha8Rng {
    let mut s = seed;
    let mut key = [0u8; 32];
    for chunk in key.chunks_exact_mut(8) {
        chunk.copy_from_slice(&splitmix64(&mut s).to_le_bytes());
    }
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(run);
    rng
}

/// Check a distribution (a negative standard deviation, an empty range…).
pub fn check_distribution(name: &str, d: &Distribution) -> Result<(), String> {
    match *d {
        Distribution::Normal { mean, sd } => {
            if !(mean.is_finite() && sd.is_finite() && sd >= 0.0) {
                return Err(format!(
                    "dispersion `{name}`: a normal distribution needs a finite mean and sd ≥ 0 (mean {mean}, sd {sd})"
                ));
            }
        }
        Distribution::Uniform { min, max } => {
            if !(min.is_finite() && max.is_finite() && min <= max) {
                return Err(format!(
                    "dispersion `{name}`: a uniform distribution needs min ≤ max (min {min}, max {max})"
                ));
            }
        }
    }
    Ok(())
}

/// Check every distribution of a `[dispersion]` section.
pub fn check_dispersion(d: &Dispersion) -> Result<(), String> {
    for (name, dist) in parameters(d) {
        if let Some(dist) = dist {
            check_distribution(name, dist)?;
        }
    }
    Ok(())
}

/// The dispersible parameters in stream order: parameter j reads word 1024·j of the run's
/// stream, so new parameters are appended (the draws of the others do not change).
fn parameters(d: &Dispersion) -> [(&'static str, Option<&Distribution>); 9] {
    [
        ("thrust_scale", d.thrust_scale.as_ref()),
        ("cd_scale", d.cd_scale.as_ref()),
        ("dry_mass", d.dry_mass_kg.as_ref()),
        ("elevation", d.elevation_rad.as_ref()),
        ("heading", d.heading_rad.as_ref()),
        ("wind_speed", d.wind_speed_m_s.as_ref()),
        ("wind_direction", d.wind_from_rad.as_ref()),
        ("wind_scale", d.wind_scale.as_ref()),
        (
            "wind_direction_offset",
            d.wind_direction_offset_rad.as_ref(),
        ),
    ]
}

fn draw(rng: &mut ChaCha8Rng, j: usize, d: &Distribution) -> f64 {
    rng.set_word_pos(WORDS_PER_PARAMETER * j as u128);
    match *d {
        Distribution::Normal { mean, sd } => {
            if sd == 0.0 {
                mean
            } else {
                match Normal::new(mean, sd) {
                    Ok(n) => n.sample(rng),
                    Err(_) => {
                        let z: f64 = StandardNormal.sample(rng);
                        mean + sd * z
                    }
                }
            }
        }
        Distribution::Uniform { min, max } => {
            if max > min {
                min + (max - min) * rng.random::<f64>()
            } else {
                min
            }
        }
    }
}

/// The parameters of run `run`: the nominal values, with each dispersed one drawn.
pub fn sample(nominal: &RunParams, d: &Dispersion, seed: u64, run: u64) -> RunParams {
    let mut rng = run_rng(seed, run);
    let mut p = *nominal;
    let params = parameters(d);
    let slots: [&mut f64; 9] = [
        &mut p.thrust_scale,
        &mut p.cd_scale,
        &mut p.dry_mass_kg,
        &mut p.elevation_rad,
        &mut p.heading_rad,
        &mut p.wind_speed_m_s,
        &mut p.wind_from_rad,
        &mut p.wind_scale,
        &mut p.wind_direction_offset_rad,
    ];
    for (j, (slot, (_, dist))) in slots.into_iter().zip(params).enumerate() {
        if let Some(dist) = dist {
            *slot = draw(&mut rng, j, dist);
        }
    }
    p
}

/// The headline numbers of one run (what `runs.csv` keeps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSummary {
    pub apogee_m: f64,
    pub apogee_time_s: f64,
    pub max_q_pa: f64,
    pub max_speed_m_s: f64,
    pub max_mach: f64,
    pub rail_exit_speed_m_s: f64,
    pub impact_east_m: f64,
    pub impact_north_m: f64,
    pub impact_range_m: f64,
    pub impact_time_s: f64,
    /// Landing speed (under the parachutes, if any), m/s.
    pub impact_speed_m_s: f64,
    /// Smallest static margin of the ascent, calibres (with a geometry).
    pub min_static_margin_cal: Option<f64>,
    /// Largest angle of attack of the ascent, rad (6-DOF).
    pub max_aoa_rad: Option<f64>,
}

/// One run of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    pub run: u64,
    pub seed: u64,
    /// Runs in the whole study (so that a merge can tell a missing shard).
    pub runs_total: u64,
    pub params: RunParams,
    /// The summary, or why the run failed.
    pub result: Result<RunSummary, String>,
}

/// Run index range of shard `k` (1-based) of `n` for a study of `runs` runs.
pub fn shard_range(runs: u64, k: u64, n: u64) -> Range<u64> {
    let lo = ((k - 1) as u128 * runs as u128 / n as u128) as u64;
    let hi = (k as u128 * runs as u128 / n as u128) as u64;
    lo..hi
}

/// Fly one run of a study of `runs_total` runs.
pub fn run_one(
    model: &RocketModel,
    settings: &Settings,
    d: &Dispersion,
    seed: u64,
    run: u64,
    runs_total: u64,
) -> RunRecord {
    let params = sample(&model.nominal, d, seed, run);
    let result = match fly(model, &params, settings, None) {
        Ok(f) => match (f.apogee, f.impact) {
            (Some(a), Some(i)) => Ok(RunSummary {
                apogee_m: a.altitude_m,
                apogee_time_s: a.t_s,
                max_q_pa: f.max_q.q_pa,
                max_speed_m_s: f.max_speed.speed_m_s,
                max_mach: f.max_mach.mach,
                rail_exit_speed_m_s: f.rail_exit.map_or(0.0, |r| r.speed_m_s),
                impact_east_m: i.east_m,
                impact_north_m: i.north_m,
                impact_range_m: i.downrange_m,
                impact_time_s: i.t_s,
                impact_speed_m_s: i.speed_m_s,
                min_static_margin_cal: f.stability.map(|s| s.minimum.margin_cal),
                max_aoa_rad: f.max_aoa.map(|a| a.alpha_rad),
            }),
            _ => Err("no apogee or no ground impact within the flight time".to_string()),
        },
        Err(FlightError::Infeasible(m) | FlightError::Numerical(m) | FlightError::Input(m)) => {
            Err(m)
        }
    };
    RunRecord {
        run,
        seed,
        runs_total,
        params,
        result,
    }
}

/// Fly the runs `range` of a study of `runs_total` runs in parallel on the current rayon
/// pool; `progress` is called once per finished run (from any thread). The records come
/// back in run order.
pub fn run_many(
    model: &RocketModel,
    settings: &Settings,
    d: &Dispersion,
    seed: u64,
    range: Range<u64>,
    runs_total: u64,
    progress: &(dyn Fn() + Sync),
) -> Vec<RunRecord> {
    let mut out = Vec::with_capacity((range.end - range.start) as usize);
    let collect = &mut |r: &RunRecord| -> Result<(), std::convert::Infallible> {
        out.push(r.clone());
        Ok(())
    };
    let Ok(_) = run_study(
        model, settings, d, seed, range, runs_total, progress, collect,
    );
    out
}

/// Runs flown in parallel before their records are handed on (in run order): the memory a
/// study holds besides its statistics, and the granularity of the streamed `runs.csv`.
pub const STUDY_CHUNK: u64 = 2048;

/// Fly the runs `range` of a study of `runs_total` runs in chunks of [`STUDY_CHUNK`], each
/// in parallel; hand every record to `on_record` in run order as its chunk finishes (the
/// caller streams them to `runs.csv`) and keep only what the statistics need. Stops at the
/// first error of `on_record`.
#[allow(clippy::too_many_arguments)]
pub fn run_study<E>(
    model: &RocketModel,
    settings: &Settings,
    d: &Dispersion,
    seed: u64,
    range: Range<u64>,
    runs_total: u64,
    progress: &(dyn Fn() + Sync),
    on_record: &mut dyn FnMut(&RunRecord) -> Result<(), E>,
) -> Result<Study, E> {
    let mut study = Study::default();
    let mut start = range.start;
    while start < range.end {
        let end = (start + STUDY_CHUNK).min(range.end);
        let chunk: Vec<RunRecord> = (start..end)
            .into_par_iter()
            .map(|i| {
                let r = run_one(model, settings, d, seed, i, runs_total);
                progress();
                r
            })
            .collect();
        for r in &chunk {
            on_record(r)?;
            study.push(r);
        }
        start = end;
    }
    Ok(study)
}

/// What the statistics of a study keep of each run: the successful runs' summaries (in run
/// order) and the failures' count and first messages.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Study {
    pub runs: usize,
    pub ok: Vec<(u64, RunSummary)>,
    pub failed: usize,
    /// The first few failures: (run, message).
    pub failures: Vec<(u64, String)>,
}

/// Failure messages a study keeps.
const KEPT_FAILURES: usize = 20;

impl Study {
    pub fn push(&mut self, r: &RunRecord) {
        self.runs += 1;
        match &r.result {
            Ok(s) => self.ok.push((r.run, *s)),
            Err(m) => {
                self.failed += 1;
                if self.failures.len() < KEPT_FAILURES {
                    self.failures.push((r.run, m.clone()));
                }
            }
        }
    }

    pub fn from_records(records: &[RunRecord]) -> Study {
        let mut s = Study::default();
        for r in records {
            s.push(r);
        }
        s
    }
}

/// Mean, standard deviation and order statistics of one quantity.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub sd: f64,
    pub min: f64,
    pub p05: f64,
    pub p50: f64,
    pub p95: f64,
    pub max: f64,
}

impl Summary {
    /// The summary of the quantity times k > 0 (a change of unit).
    pub fn scaled(&self, k: f64) -> Summary {
        Summary {
            n: self.n,
            mean: self.mean * k,
            sd: self.sd * k,
            min: self.min * k,
            p05: self.p05 * k,
            p50: self.p50 * k,
            p95: self.p95 * k,
            max: self.max * k,
        }
    }
}

/// Percentile p ∈ [0, 1] of sorted data, linear between order statistics (Hyndman & Fan
/// 1996, definition 7 — the default of R and NumPy).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Summary of a sample (in the order given; sums run in that order).
pub fn summarize(values: &[f64]) -> Summary {
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    Summary {
        n,
        mean,
        sd: var.sqrt(),
        min: s.first().copied().unwrap_or(f64::NAN),
        p05: percentile(&s, 0.05),
        p50: percentile(&s, 0.50),
        p95: percentile(&s, 0.95),
        max: s.last().copied().unwrap_or(f64::NAN),
    }
}

/// The landing dispersion ellipse from the 2×2 covariance of (east, north).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    pub mean_east_m: f64,
    pub mean_north_m: f64,
    /// [[var_e, cov_en], [cov_en, var_n]], m².
    pub covariance_m2: [[f64; 2]; 2],
    /// 1σ semi-axes √λ₁ ≥ √λ₂, m.
    pub semi_major_m: f64,
    pub semi_minor_m: f64,
    /// Azimuth of the major axis, clockwise from north, in [0, π), rad.
    pub major_axis_azimuth_rad: f64,
}

/// k such that the k·σ ellipse of a bivariate normal holds the fraction p: k = √(−2 ln(1−p))
/// (the χ² law with 2 degrees of freedom).
pub fn ellipse_scale(p: f64) -> f64 {
    (-2.0 * (1.0 - p).ln()).sqrt()
}

/// Fraction of a bivariate normal inside its k·σ ellipse: P = 1 − exp(−k²/2), the χ²
/// distribution function with 2 degrees of freedom at k² (NIST/SEMATECH e-Handbook of
/// Statistical Methods §1.3.6.6.6; the inverse of [`ellipse_scale`]): 39.35 % at 1σ,
/// 86.47 % at 2σ, 98.89 % at 3σ.
pub fn ellipse_probability(k: f64) -> f64 {
    1.0 - (-0.5 * k * k).exp()
}

impl Ellipse {
    /// Angle of the major axis from east, counter-clockwise towards north (a plot's angle
    /// from +x when x is east and y north): π/2 − azimuth, rad.
    pub fn major_axis_from_east_rad(&self) -> f64 {
        std::f64::consts::FRAC_PI_2 - self.major_axis_azimuth_rad
    }

    /// Fraction of the points (east, north) inside the k·σ ellipse: Mahalanobis distance
    /// (u/a)² + (v/b)² ≤ k², u and v the offsets from the mean along the major and minor axes
    /// (a, b the 1σ semi-axes). What the ellipse actually holds, whatever the scatter's
    /// shape — [`ellipse_probability`] is the fraction only for a normal scatter. A zero
    /// semi-axis holds the points on its line. `None` without points.
    pub fn fraction_within(&self, east: &[f64], north: &[f64], k: f64) -> Option<f64> {
        if east.is_empty() {
            return None;
        }
        let th = self.major_axis_from_east_rad();
        let (c, s) = (th.cos(), th.sin());
        let (a, b) = (self.semi_major_m, self.semi_minor_m);
        let scale = a.max(b).max(1e-300);
        let term = |x: f64, r: f64| {
            if r > 1e-12 * scale {
                (x / r).powi(2)
            } else if x.abs() <= 1e-9 * scale {
                0.0
            } else {
                f64::INFINITY
            }
        };
        let inside = east
            .iter()
            .zip(north)
            .filter(|&(&e, &n)| {
                let (de, dn) = (e - self.mean_east_m, n - self.mean_north_m);
                let (u, v) = (de * c + dn * s, -de * s + dn * c);
                term(u, a) + term(v, b) <= k * k
            })
            .count();
        Some(inside as f64 / east.len() as f64)
    }
}

/// Landing ellipse of points (east, north): eigen-decomposition of the sample covariance,
/// λ = (a + c)/2 ± √(((a − c)/2)² + b²), major axis at ½ atan2(2b, a − c) from east.
pub fn landing_ellipse(east: &[f64], north: &[f64]) -> Ellipse {
    let n = east.len();
    let me = east.iter().sum::<f64>() / n as f64;
    let mn = north.iter().sum::<f64>() / n as f64;
    let d = if n > 1 { (n - 1) as f64 } else { 1.0 };
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for (e, nn) in east.iter().zip(north) {
        let (de, dn) = (e - me, nn - mn);
        a += de * de;
        b += de * dn;
        c += dn * dn;
    }
    a /= d;
    b /= d;
    c /= d;
    let mid = 0.5 * (a + c);
    let rad = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let l1 = mid + rad;
    let l2 = (mid - rad).max(0.0);
    let theta_from_east = 0.5 * (2.0 * b).atan2(a - c);
    let az = (std::f64::consts::FRAC_PI_2 - theta_from_east).rem_euclid(std::f64::consts::PI);
    Ellipse {
        mean_east_m: me,
        mean_north_m: mn,
        covariance_m2: [[a, b], [b, c]],
        semi_major_m: l1.sqrt(),
        semi_minor_m: l2.sqrt(),
        major_axis_azimuth_rad: az,
    }
}

/// Statistics of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct Statistics {
    pub runs: usize,
    pub failed: usize,
    pub apogee_m: Summary,
    pub apogee_time_s: Summary,
    pub max_q_pa: Summary,
    pub max_mach: Summary,
    pub impact_range_m: Summary,
    /// Landing speed (under the parachutes, if any).
    pub impact_speed_m_s: Summary,
    /// Minimum static margin of each run's ascent (the runs with a geometry).
    pub min_static_margin_cal: Option<Summary>,
    /// Maximum angle of attack of each run's ascent, rad (6-DOF runs).
    pub max_aoa_rad: Option<Summary>,
    /// The landing ellipse (under parachutes when the rocket has them).
    pub landing: Ellipse,
}

/// Statistics of the successful runs, taken in run-index order (so any split of the study
/// gives the same numbers to the last bit). None when no run succeeded (an empty study, or
/// every run failed).
pub fn study_statistics(st: &Study) -> Option<Statistics> {
    let mut ok = st.ok.clone();
    if ok.is_empty() {
        return None;
    }
    ok.sort_by_key(|(i, _)| *i);
    let col = |f: fn(&RunSummary) -> f64| ok.iter().map(|(_, s)| f(s)).collect::<Vec<f64>>();
    let opt = |f: fn(&RunSummary) -> Option<f64>| {
        let v: Vec<f64> = ok.iter().filter_map(|(_, s)| f(s)).collect();
        (!v.is_empty()).then(|| summarize(&v))
    };
    let east = col(|s| s.impact_east_m);
    let north = col(|s| s.impact_north_m);
    Some(Statistics {
        runs: st.runs,
        failed: st.failed,
        apogee_m: summarize(&col(|s| s.apogee_m)),
        apogee_time_s: summarize(&col(|s| s.apogee_time_s)),
        max_q_pa: summarize(&col(|s| s.max_q_pa)),
        max_mach: summarize(&col(|s| s.max_mach)),
        impact_range_m: summarize(&col(|s| s.impact_range_m)),
        impact_speed_m_s: summarize(&col(|s| s.impact_speed_m_s)),
        min_static_margin_cal: opt(|s| s.min_static_margin_cal),
        max_aoa_rad: opt(|s| s.max_aoa_rad),
        landing: landing_ellipse(&east, &north),
    })
}

/// [`study_statistics`] of records.
pub fn statistics(records: &[RunRecord]) -> Option<Statistics> {
    study_statistics(&Study::from_records(records))
}

/// Header of `runs.csv`.
pub const RUNS_CSV_HEADER: [&str; 26] = [
    "run",
    "seed",
    "runs_total",
    "thrust_scale",
    "cd_scale",
    "dry_mass_kg",
    "elevation_deg",
    "heading_deg",
    "wind_speed_m_s",
    "wind_from_deg",
    "wind_scale",
    "wind_direction_offset_deg",
    "apogee_m",
    "apogee_time_s",
    "max_q_pa",
    "max_speed_m_s",
    "max_mach",
    "rail_exit_speed_m_s",
    "impact_east_m",
    "impact_north_m",
    "impact_range_m",
    "impact_time_s",
    "impact_speed_m_s",
    "min_static_margin_cal",
    "max_aoa_deg",
    "status",
];

/// Columns of the parameters and of the results in [`RUNS_CSV_HEADER`].
const PARAM_COLS: std::ops::Range<usize> = 3..12;
const RESULT_COLS: std::ops::Range<usize> = 12..25;

/// The CSV fields of a record (shortest round-trip decimal form of each f64). A merge writes
/// back the fields it read, so `merge -o` gives back the very same bytes.
pub fn record_fields(r: &RunRecord) -> Vec<String> {
    let p = &r.params;
    let mut f = vec![
        r.run.to_string(),
        r.seed.to_string(),
        r.runs_total.to_string(),
        format!("{:?}", p.thrust_scale),
        format!("{:?}", p.cd_scale),
        format!("{:?}", p.dry_mass_kg),
        format!("{:?}", p.elevation_rad.to_degrees()),
        format!("{:?}", p.heading_rad.to_degrees()),
        format!("{:?}", p.wind_speed_m_s),
        format!("{:?}", p.wind_from_rad.to_degrees()),
        format!("{:?}", p.wind_scale),
        format!("{:?}", p.wind_direction_offset_rad.to_degrees()),
    ];
    match &r.result {
        Ok(s) => {
            for v in [
                s.apogee_m,
                s.apogee_time_s,
                s.max_q_pa,
                s.max_speed_m_s,
                s.max_mach,
                s.rail_exit_speed_m_s,
                s.impact_east_m,
                s.impact_north_m,
                s.impact_range_m,
                s.impact_time_s,
                s.impact_speed_m_s,
            ] {
                f.push(format!("{v:?}"));
            }
            f.push(
                s.min_static_margin_cal
                    .map_or(String::new(), |v| format!("{v:?}")),
            );
            f.push(
                s.max_aoa_rad
                    .map_or(String::new(), |v| format!("{:?}", v.to_degrees())),
            );
            f.push("ok".into());
        }
        Err(m) => {
            f.extend(std::iter::repeat_n(String::new(), RESULT_COLS.len()));
            f.push(format!("failed: {m}"));
        }
    }
    f
}

/// Read a record back from its CSV fields (the inverse of [`record_fields`]). An `ok` row
/// must hold finite numbers; a column not of the header's width, a non-number, a NaN or an
/// infinity is an error naming the column.
pub fn parse_record(fields: &[&str]) -> Result<RunRecord, String> {
    if fields.len() != RUNS_CSV_HEADER.len() {
        return Err(format!(
            "expected {} columns, found {}",
            RUNS_CSV_HEADER.len(),
            fields.len()
        ));
    }
    let num = |k: usize| -> Result<f64, String> {
        match fields[k].trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(x) => Err(format!(
                "column `{}`: {x} is not a finite number",
                RUNS_CSV_HEADER[k]
            )),
            Err(_) => Err(format!(
                "column `{}`: `{}` is not a number",
                RUNS_CSV_HEADER[k], fields[k]
            )),
        }
    };
    let opt = |k: usize| -> Result<Option<f64>, String> {
        if fields[k].trim().is_empty() {
            Ok(None)
        } else {
            num(k).map(Some)
        }
    };
    let int = |k: usize| -> Result<u64, String> {
        fields[k].trim().parse::<u64>().map_err(|_| {
            format!(
                "column `{}`: `{}` is not a whole number",
                RUNS_CSV_HEADER[k], fields[k]
            )
        })
    };
    let c = PARAM_COLS.start;
    let params = RunParams {
        thrust_scale: num(c)?,
        cd_scale: num(c + 1)?,
        dry_mass_kg: num(c + 2)?,
        elevation_rad: num(c + 3)?.to_radians(),
        heading_rad: num(c + 4)?.to_radians(),
        wind_speed_m_s: num(c + 5)?,
        wind_from_rad: num(c + 6)?.to_radians(),
        wind_scale: num(c + 7)?,
        wind_direction_offset_rad: num(c + 8)?.to_radians(),
    };
    let status = fields[RUNS_CSV_HEADER.len() - 1].trim();
    let r = RESULT_COLS.start;
    let result = if status == "ok" {
        Ok(RunSummary {
            apogee_m: num(r)?,
            apogee_time_s: num(r + 1)?,
            max_q_pa: num(r + 2)?,
            max_speed_m_s: num(r + 3)?,
            max_mach: num(r + 4)?,
            rail_exit_speed_m_s: num(r + 5)?,
            impact_east_m: num(r + 6)?,
            impact_north_m: num(r + 7)?,
            impact_range_m: num(r + 8)?,
            impact_time_s: num(r + 9)?,
            impact_speed_m_s: num(r + 10)?,
            min_static_margin_cal: opt(r + 11)?,
            max_aoa_rad: opt(r + 12)?.map(f64::to_radians),
        })
    } else if let Some(m) = status.strip_prefix("failed: ") {
        Err(m.to_string())
    } else {
        return Err(format!(
            "column `status`: `{status}` is neither `ok` nor `failed: …`"
        ));
    };
    let run = int(0)?;
    let runs_total = int(2)?;
    if run >= runs_total {
        return Err(format!(
            "run {run} is not below the study's {runs_total} runs (column `runs_total`)"
        ));
    }
    Ok(RunRecord {
        run,
        seed: int(1)?,
        runs_total,
        params,
        result,
    })
}

/// How the rows of several `runs.csv` files fit together.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Coverage {
    /// Runs of the whole study (from the `runs_total` column).
    pub runs_total: u64,
    /// Runs present.
    pub runs: u64,
    /// The missing run ranges [start, end) (a shard not given), at most a few listed.
    pub missing: Vec<Range<u64>>,
    /// Number of missing runs.
    pub missing_count: u64,
}

/// A runs.csv file's name and, per row, (run, seed, runs_total).
pub type FileRuns = (String, Vec<(u64, u64, u64)>);

/// Check the run indices of the files (each: its name and its records' run indices, in
/// file order): one study (one `runs_total`, one seed), no run in two places (overlapping
/// shards are refused, naming both files), and which runs of 0..runs_total are missing.
pub fn check_coverage(files: &[FileRuns]) -> Result<Coverage, String> {
    // (run, seed, runs_total) per row.
    let mut all: Vec<(u64, usize)> = Vec::new();
    let mut totals = std::collections::BTreeSet::new();
    let mut seeds = std::collections::BTreeSet::new();
    for (k, (_, rows)) in files.iter().enumerate() {
        for &(run, seed, total) in rows {
            all.push((run, k));
            totals.insert(total);
            seeds.insert(seed);
        }
    }
    if totals.len() > 1 {
        return Err(format!(
            "the files come from studies of different sizes ({totals:?} runs): merge the shards of one study"
        ));
    }
    if seeds.len() > 1 {
        return Err(format!(
            "the files come from studies with different seeds ({seeds:?}): merge the shards of one study"
        ));
    }
    all.sort_unstable();
    for w in all.windows(2) {
        if w[0].0 == w[1].0 {
            let (a, b) = (&files[w[0].1].0, &files[w[1].1].0);
            return Err(if a == b {
                format!("run {} appears twice in {a}", w[0].0)
            } else {
                format!(
                    "run {} is in both {a} and {b}: the shards overlap (the same shard given twice, or shards of different --shard counts)",
                    w[0].0
                )
            });
        }
    }
    let runs_total = totals.into_iter().next().unwrap_or(0);
    let mut missing = Vec::new();
    let mut missing_count = 0;
    let mut next = 0u64;
    for &(run, _) in all.iter().chain(std::iter::once(&(runs_total, 0))) {
        if run > next {
            missing_count += run - next;
            if missing.len() < 8 {
                missing.push(next..run);
            }
        }
        next = run + 1;
    }
    Ok(Coverage {
        runs_total,
        runs: all.len() as u64,
        missing,
        missing_count,
    })
}

#[cfg(test)]
mod tests {

    #[test]
    fn ellipse_fraction_counts_the_points_inside() {
        // A (2, 1) ellipse with its major axis east: four points just inside its 2σ
        // ellipse on the axes, one outside; none inside 1σ.
        let e = Ellipse {
            mean_east_m: 0.0,
            mean_north_m: 0.0,
            covariance_m2: [[4.0, 0.0], [0.0, 1.0]],
            semi_major_m: 2.0,
            semi_minor_m: 1.0,
            major_axis_azimuth_rad: std::f64::consts::FRAC_PI_2,
        };
        let east = [3.9, -3.9, 0.0, 0.0, 5.0];
        let north = [0.0, 0.0, 1.9, -1.9, 3.0];
        assert_eq!(e.fraction_within(&east, &north, 2.0), Some(0.8));
        assert_eq!(e.fraction_within(&east, &north, 1.0), Some(0.0));
        assert_eq!(e.fraction_within(&[], &[], 1.0), None);
        // A normal scatter (Box–Muller on a regular 60 × 60 grid of uniforms, 3600 points)
        // holds 1 − exp(−k²/2) of its points: 39.3 % at 1σ, 86.5 % at 2σ, within 2 %.
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for i in 0..60 {
            for j in 0..60 {
                let (u1, u2) = ((i as f64 + 0.5) / 60.0, (j as f64 + 0.5) / 60.0);
                let r = (-2.0 * u1.ln()).sqrt();
                let t = 2.0 * std::f64::consts::PI * u2;
                xs.push(3.0 + 2.0 * r * t.cos());
                ys.push(-1.0 + r * t.sin());
            }
        }
        let c = landing_ellipse(&xs, &ys);
        for k in [1.0, 2.0] {
            let f = c.fraction_within(&xs, &ys, k).unwrap();
            assert!((f - ellipse_probability(k)).abs() < 0.02, "{k}: {f}");
        }
    }

    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // Vigna's splitmix64.c with seed 1234567: first outputs.
        let mut s = 1234567u64;
        assert_eq!(splitmix64(&mut s), 6457827717110365317);
        assert_eq!(splitmix64(&mut s), 3203168211198807973);
    }

    #[test]
    fn draws_depend_only_on_seed_run_and_parameter() {
        let nominal = RunParams {
            thrust_scale: 1.0,
            cd_scale: 1.0,
            dry_mass_kg: 10.0,
            elevation_rad: 1.5,
            heading_rad: 0.0,
            wind_speed_m_s: 0.0,
            wind_from_rad: 0.0,
            wind_scale: 1.0,
            wind_direction_offset_rad: 0.0,
        };
        let only_thrust = Dispersion {
            thrust_scale: Some(Distribution::Normal {
                mean: 1.0,
                sd: 0.05,
            }),
            ..Dispersion::default()
        };
        let both = Dispersion {
            wind_speed_m_s: Some(Distribution::Uniform { min: 0.0, max: 5.0 }),
            ..only_thrust.clone()
        };
        let a = sample(&nominal, &only_thrust, 42, 7);
        let b = sample(&nominal, &both, 42, 7);
        assert_eq!(a.thrust_scale, b.thrust_scale);
        assert_ne!(a.thrust_scale, 1.0);
        assert!((0.0..5.0).contains(&b.wind_speed_m_s));
        assert_eq!(a, sample(&nominal, &only_thrust, 42, 7));
        assert_ne!(a, sample(&nominal, &only_thrust, 42, 8));
        assert_ne!(a, sample(&nominal, &only_thrust, 43, 7));
    }

    #[test]
    fn normal_draws_have_the_declared_moments() {
        let nominal = RunParams {
            thrust_scale: 1.0,
            cd_scale: 1.0,
            dry_mass_kg: 10.0,
            elevation_rad: 1.5,
            heading_rad: 0.0,
            wind_speed_m_s: 0.0,
            wind_from_rad: 0.0,
            wind_scale: 1.0,
            wind_direction_offset_rad: 0.0,
        };
        let d = Dispersion {
            cd_scale: Some(Distribution::Normal { mean: 1.0, sd: 0.1 }),
            ..Dispersion::default()
        };
        let v: Vec<f64> = (0..20_000)
            .map(|i| sample(&nominal, &d, 1, i).cd_scale)
            .collect();
        let s = summarize(&v);
        // Standard errors: sd/√n = 7e-4 for the mean, sd/√(2n) = 5e-4 for the sd; 5σ bounds.
        assert!((s.mean - 1.0).abs() < 3.5e-3, "{}", s.mean);
        assert!((s.sd - 0.1).abs() < 2.5e-3, "{}", s.sd);
    }

    #[test]
    fn shards_partition_the_runs() {
        for runs in [0u64, 1, 7, 100, 1001] {
            for n in 1..6u64 {
                let mut next = 0;
                for k in 1..=n {
                    let r = shard_range(runs, k, n);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, runs);
            }
        }
    }

    #[test]
    fn percentiles_follow_definition_7() {
        let s = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&s, 0.0), 1.0);
        assert_eq!(percentile(&s, 0.5), 3.0);
        assert!((percentile(&s, 0.05) - 1.2).abs() < 1e-12);
        assert!((percentile(&s, 0.95) - 4.8).abs() < 1e-12);
        let sm = summarize(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(sm.mean, 5.0);
        assert!((sm.sd - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn ellipse_of_a_rotated_cloud() {
        // Points on a ±(3, 1)σ cross rotated so the major axis points 30° east of north.
        let az = 30f64.to_radians();
        let (u_e, u_n) = (az.sin(), az.cos()); // major axis direction (east, north)
        let (w_e, w_n) = (u_n, -u_e); // minor axis
        let mut e = vec![];
        let mut n = vec![];
        for (a, b) in [(3.0, 0.0), (-3.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            e.push(100.0 + a * u_e + b * w_e);
            n.push(-50.0 + a * u_n + b * w_n);
        }
        let el = landing_ellipse(&e, &n);
        // Sample variance (n − 1 = 3): 18/3 = 6 along the major axis, 2/3 along the minor.
        assert!((el.semi_major_m - 6f64.sqrt()).abs() < 1e-12);
        assert!((el.semi_minor_m - (2.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!((el.major_axis_azimuth_rad - az).abs() < 1e-12);
        assert!((el.mean_east_m - 100.0).abs() < 1e-12);
        assert!((ellipse_scale(0.95) - 2.447_746_830_680_816).abs() < 1e-12);
        // 30° east of north is 60° from east.
        assert!((el.major_axis_from_east_rad() - 60f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn ellipse_probability_is_the_chi2_2dof_law() {
        // χ²(2) CDF at k²: 1 − e^(−1/2), 1 − e^(−2), 1 − e^(−9/2) (closed form, NIST/SEMATECH
        // e-Handbook §1.3.6.6.6), to 16 digits.
        for (k, p) in [
            (1.0, 0.393_469_340_287_366_6),
            (2.0, 0.864_664_716_763_387_3),
            (3.0, 0.988_891_003_461_757_7),
        ] {
            assert!((ellipse_probability(k) - p).abs() < 1e-15, "{k}");
        }
        for p in [0.5, 0.9, 0.95, 0.99] {
            assert!((ellipse_probability(ellipse_scale(p)) - p).abs() < 1e-14);
        }
    }

    #[test]
    fn ellipse_of_a_known_covariance() {
        // C = [[5, 2], [2, 2]]: eigenvalues 6 and 1, major axis along (2, 1)/√5, i.e.
        // atan(1/2) = 26.565° from east, azimuth 63.435°. Four points (±√(3/2)·√6·u,
        // ±√(3/2)·w) have this sample covariance (n − 1 = 3).
        let (u, w) = (
            (2.0 / 5f64.sqrt(), 1.0 / 5f64.sqrt()),
            (-1.0 / 5f64.sqrt(), 2.0 / 5f64.sqrt()),
        );
        let a = (1.5f64 * 6.0).sqrt();
        let b = 1.5f64.sqrt();
        let e = [a * u.0, -a * u.0, b * w.0, -b * w.0];
        let n = [a * u.1, -a * u.1, b * w.1, -b * w.1];
        let el = landing_ellipse(&e, &n);
        let c = el.covariance_m2;
        assert!((c[0][0] - 5.0).abs() < 1e-12 && (c[0][1] - 2.0).abs() < 1e-12);
        assert!((c[1][1] - 2.0).abs() < 1e-12);
        assert!((el.semi_major_m - 6f64.sqrt()).abs() < 1e-12);
        assert!((el.semi_minor_m - 1.0).abs() < 1e-12);
        assert!((el.major_axis_from_east_rad() - 0.5f64.atan()).abs() < 1e-12);
    }

    #[test]
    fn csv_round_trip_is_exact() {
        let r = RunRecord {
            run: 12,
            seed: 99,
            runs_total: 100,
            params: RunParams {
                thrust_scale: 1.0123456789012345,
                cd_scale: 0.97,
                dry_mass_kg: 18.2,
                elevation_rad: 1.553_343,
                heading_rad: 0.785,
                wind_speed_m_s: 2.5,
                wind_from_rad: 4.1,
                wind_scale: 1.1,
                wind_direction_offset_rad: 0.1,
            },
            result: Ok(RunSummary {
                apogee_m: 461.2345678901234,
                apogee_time_s: 10.6,
                max_q_pa: 4340.1,
                max_speed_m_s: 86.3,
                max_mach: 0.254,
                rail_exit_speed_m_s: 16.1,
                impact_east_m: -12.5,
                impact_north_m: 33.25,
                impact_range_m: 35.5,
                impact_time_s: 20.0,
                impact_speed_m_s: 5.4,
                min_static_margin_cal: Some(2.19),
                max_aoa_rad: None,
            }),
        };
        let f = record_fields(&r);
        let refs: Vec<&str> = f.iter().map(|s| s.as_str()).collect();
        let back = parse_record(&refs).unwrap();
        assert_eq!(back.result, r.result);
        assert_eq!(back.run, 12);
        let failed = RunRecord {
            result: Err("the rocket does not leave the rail".into()),
            ..r
        };
        let f = record_fields(&failed);
        let refs: Vec<&str> = f.iter().map(|s| s.as_str()).collect();
        assert_eq!(parse_record(&refs).unwrap().result, failed.result);
    }
}

#[cfg(test)]
mod flight_tests {
    use super::*;
    use crate::analysis::rocket::flight::tests::bella_lui;

    fn dispersion() -> Dispersion {
        Dispersion {
            thrust_scale: Some(Distribution::Normal {
                mean: 1.0,
                sd: 0.03,
            }),
            cd_scale: Some(Distribution::Normal {
                mean: 1.0,
                sd: 0.05,
            }),
            dry_mass_kg: Some(Distribution::Normal {
                mean: 18.227,
                sd: 0.1,
            }),
            elevation_rad: Some(Distribution::Normal {
                mean: 89f64.to_radians(),
                sd: 0.5f64.to_radians(),
            }),
            heading_rad: Some(Distribution::Uniform {
                min: 40f64.to_radians(),
                max: 50f64.to_radians(),
            }),
            wind_speed_m_s: Some(Distribution::Uniform { min: 0.0, max: 4.0 }),
            wind_from_rad: Some(Distribution::Uniform {
                min: 0.0,
                max: std::f64::consts::TAU,
            }),
            wind_scale: None,
            wind_direction_offset_rad: None,
        }
    }

    #[test]
    fn same_seed_same_statistics_for_any_thread_count_and_sharding() {
        let model = RocketModel::new(&bella_lui()).unwrap();
        let s = Settings::default();
        let d = dispersion();
        let pool = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| run_many(&model, &s, &d, 7, 0..40, 40, &|| {}));
        let two = pool(2).install(|| run_many(&model, &s, &d, 7, 0..40, 40, &|| {}));
        assert_eq!(one, two);
        let mut shards = Vec::new();
        for k in 1..=3 {
            shards.extend(run_many(
                &model,
                &s,
                &d,
                7,
                shard_range(40, k, 3),
                40,
                &|| {},
            ));
        }
        assert_eq!(shards, one);
        let st = statistics(&one).unwrap();
        assert_eq!(Some(st.clone()), statistics(&two));
        assert_eq!(st.failed, 0);
        // The nominal apogee (461.5 m) sits inside the dispersed distribution.
        assert!(st.apogee_m.min < 461.5 && st.apogee_m.max > 461.5);
        assert!(st.apogee_m.sd > 1.0);
    }
}
