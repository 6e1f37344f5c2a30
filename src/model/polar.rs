//! Aerodynamic polars as data: one table of coefficients against α, and a set of them at
//! several Reynolds numbers. Parsing lives in `input::polar`; interpolation lives here.

use std::path::PathBuf;

/// What kind of file a polar came from (detected from the content, never the extension).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PolarKind {
    /// XFLR5 2-D foil polar (TXT or CSV).
    Xflr5Foil,
    /// XFLR5 3-D plane or wing polar (LLT, VLM, panel).
    Xflr5Plane,
    /// XFOIL PACC polar save file (or an XFOIL-style file from a wrapper).
    Xfoil,
    /// airfoiltools.com CSV.
    AirfoiltoolsCsv,
}

impl PolarKind {
    /// True for 3-D (whole wing/plane) coefficients, used as given; false for 2-D sections.
    pub fn is_3d(self) -> bool {
        matches!(self, PolarKind::Xflr5Plane)
    }
}

/// One polar: coefficients at increasing, distinct α.
#[derive(Clone, Debug, PartialEq)]
pub struct Polar {
    pub file: PathBuf,
    pub kind: PolarKind,
    /// Foil or plane name from the header.
    pub name: String,
    /// Producing program and version line, e.g. "xflr5 v6.61".
    pub program: Option<String>,
    /// Reynolds number of the header (for T2/T3 the per-row value is derived from CL).
    pub reynolds: Option<f64>,
    pub mach: Option<f64>,
    pub ncrit: Option<f64>,
    /// Polar type: 1 fixed Re, 2 Re·√CL fixed, 3 Re·CL fixed, 4 fixed α, 7 stability.
    pub polar_type: Option<u8>,
    /// Freestream speed of a T1 plane polar header, m/s.
    pub freestream_m_s: Option<f64>,
    /// Angle of attack, rad, strictly increasing.
    pub alpha_rad: Vec<f64>,
    pub cl: Vec<f64>,
    pub cd: Vec<f64>,
    /// Pitching moment (quarter chord for foils, about the reference point for planes).
    pub cm: Vec<f64>,
    /// Plane polars only: side force, rolling and yawing moment (same length as alpha).
    pub cy: Option<Vec<f64>>,
    pub croll: Option<Vec<f64>>,
    pub cn: Option<Vec<f64>>,
    /// Reader remarks: duplicates removed, rows re-sorted, QInf mismatch, spreadsheet
    /// damage, … Each says what was done.
    pub warnings: Vec<String>,
}

/// What to do when α (or Re) is outside the table. Never silent: `Clamp` returns the edge
/// value and flags it in the sample so the caller can warn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutOfRange {
    Error,
    Clamp,
}

/// Interpolated coefficients at one α (and Re).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PolarSample {
    pub cl: f64,
    pub cd: f64,
    pub cm: f64,
    /// dCL/dα at this point, per rad (C¹ interpolation).
    pub dcl_dalpha: f64,
    /// True when α or Re was outside the table and clamped.
    pub clamped: bool,
}

/// One or more polars of the same section at different Reynolds numbers, sorted by Re.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarSet {
    pub polars: Vec<Polar>,
}

/// Why `PolarSet::sample` refused a point (only with `OutOfRange::Error`, or when no
/// Reynolds number was given to a set of several polars).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PolarRangeError {
    #[error(
        "angle of attack {:.3}° is outside the range {:.3}° … {:.3}° of polar {}; extend the polar (run XFOIL further) or allow clamping",
        .alpha_rad.to_degrees(), .min_rad.to_degrees(), .max_rad.to_degrees(), .file.display()
    )]
    Alpha {
        alpha_rad: f64,
        min_rad: f64,
        max_rad: f64,
        file: PathBuf,
    },
    #[error(
        "Reynolds number {reynolds:.4e} is outside the range {min:.4e} … {max:.4e} of the polars (first: {}); add a polar at that Reynolds number or allow clamping",
        .file.display()
    )]
    Reynolds {
        reynolds: f64,
        min: f64,
        max: f64,
        file: PathBuf,
    },
    #[error("a Reynolds number is needed to interpolate between the {count} polars of {}", .file.display())]
    ReynoldsMissing { count: usize, file: PathBuf },
    #[error("angle of attack or Reynolds number is not a finite number (polar {})", .file.display())]
    NotFinite { file: PathBuf },
}

/// Least-squares straight line CL = a·α + b over the linear range of a polar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearFit {
    /// a, per rad.
    pub slope_per_rad: f64,
    /// b (CL at α = 0).
    pub intercept: f64,
    /// The α range of the points used, rad.
    pub alpha_min_rad: f64,
    pub alpha_max_rad: f64,
    /// Number of data points in the fit.
    pub points: usize,
}

/// A point counts as linear while |CL − (a·α + b)| ≤ this (see `Polar::linear_fit`).
pub const LINEAR_RANGE_TOLERANCE_CL: f64 = 0.02;

/// Fritsch–Carlson (1980) monotone slope of the piecewise cubic Hermite interpolant at node
/// `k`, in the form of Moler, *Numerical Computing with MATLAB* §3.4 (`pchiptx`): zero at a
/// local extremum (δ_{k−1}·δ_k ≤ 0), else the weighted harmonic mean
/// d_k = (w₁+w₂)/(w₁/δ_{k−1} + w₂/δ_k), w₁ = 2h_k + h_{k−1}, w₂ = h_k + 2h_{k−1};
/// at the ends the shape-preserving three-point formula. It depends only on the
/// neighbouring intervals, so no table of slopes needs to be stored.
pub(crate) fn pchip_slope(x: &[f64], y: &[f64], k: usize) -> f64 {
    let n = x.len();
    let delta = |i: usize| (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
    if n == 2 {
        return delta(0);
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if d.signum() != d0.signum() || d0 == 0.0 {
            0.0
        } else if d0.signum() != d1.signum() && d.abs() > (3.0 * d0).abs() {
            3.0 * d0
        } else {
            d
        }
    };
    if k == 0 {
        return end(x[1] - x[0], x[2] - x[1], delta(0), delta(1));
    }
    if k == n - 1 {
        return end(
            x[n - 1] - x[n - 2],
            x[n - 2] - x[n - 3],
            delta(n - 2),
            delta(n - 3),
        );
    }
    let (d0, d1) = (delta(k - 1), delta(k));
    if d0 * d1 <= 0.0 {
        return 0.0;
    }
    let (h0, h1) = (x[k] - x[k - 1], x[k + 1] - x[k]);
    let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
    (w1 + w2) / (w1 / d0 + w2 / d1)
}

/// Value and derivative of the cubic Hermite interpolant of (x, y) on interval `k`
/// (x_k ≤ t ≤ x_{k+1}), with the PCHIP slopes at its two ends.
/// The cubic Hermite value at s = (t − x_k)/h ∈ [0, 1] of an interval of length h with end
/// values y0, y1 and end slopes d0, d1: basis h00 = 2s³−3s²+1, h10 = s³−2s²+s,
/// h01 = −2s³+3s², h11 = s³−s².
#[inline]
pub(crate) fn hermite(y0: f64, y1: f64, d0: f64, d1: f64, h: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1
}

fn pchip_eval(x: &[f64], y: &[f64], k: usize, t: f64) -> (f64, f64) {
    let h = x[k + 1] - x[k];
    let s = (t - x[k]) / h;
    let (d0, d1) = (pchip_slope(x, y, k), pchip_slope(x, y, k + 1));
    let (y0, y1) = (y[k], y[k + 1]);
    let s2 = s * s;
    let v = hermite(y0, y1, d0, d1, h, s);
    let dv = (6.0 * s2 - 6.0 * s) * (y0 - y1) / h
        + (3.0 * s2 - 4.0 * s + 1.0) * d0
        + (3.0 * s2 - 2.0 * s) * d1;
    (v, dv)
}

/// Interval index k with x_k ≤ t ≤ x_{k+1} (t already inside [x_0, x_{n−1}]).
fn interval(x: &[f64], t: f64) -> usize {
    let i = x.partition_point(|&xi| xi <= t);
    i.clamp(1, x.len() - 1) - 1
}

/// Coefficients of one polar at one α inside its range: (CL, dCL/dα, CD, Cm).
#[derive(Clone, Copy, Debug)]
struct Point {
    cl: f64,
    dcl: f64,
    cd: f64,
    cm: f64,
}

impl Polar {
    /// α range of the table, rad.
    pub fn alpha_range_rad(&self) -> (f64, f64) {
        (self.alpha_rad[0], self.alpha_rad[self.alpha_rad.len() - 1])
    }

    /// PCHIP value of CL, CD, Cm and dCL/dα at `alpha_rad` (clamped to the table).
    fn eval(&self, alpha_rad: f64) -> Point {
        let x = &self.alpha_rad;
        let t = alpha_rad.clamp(x[0], x[x.len() - 1]);
        let k = interval(x, t);
        let (cl, dcl) = pchip_eval(x, &self.cl, k, t);
        let (cd, _) = pchip_eval(x, &self.cd, k, t);
        let (cm, _) = pchip_eval(x, &self.cm, k, t);
        Point { cl, dcl, cd, cm }
    }

    /// PCHIP interpolation of CL, CD, Cm at α (rad) in this one polar.
    pub fn sample(
        &self,
        alpha_rad: f64,
        policy: OutOfRange,
    ) -> Result<PolarSample, PolarRangeError> {
        PolarSet::sample_polars(std::slice::from_ref(self), alpha_rad, None, policy)
    }

    /// Maximum CL of the data and the α where it occurs. PCHIP does not overshoot the data
    /// (its slope is zero at a local extremum), so this is also the interpolant's maximum.
    pub fn cl_max(&self) -> (f64, f64) {
        let mut best = (f64::NEG_INFINITY, f64::NAN);
        for (&a, &c) in self.alpha_rad.iter().zip(&self.cl) {
            if c > best.0 {
                best = (c, a);
            }
        }
        best
    }

    /// Zero-lift angle of attack, rad: the root of the PCHIP CL(α) in the data interval
    /// with a sign change nearest to α = 0 (found by bisection; CL is monotone there), or,
    /// if CL never changes sign, the root of the linear fit `linear_fit`.
    pub fn zero_lift_alpha_rad(&self) -> f64 {
        match self.zero_lift_bracket() {
            Some(k) => {
                let x = &self.alpha_rad;
                let (mut lo, mut hi) = (x[k], x[k + 1]);
                let f_lo = self.cl[k];
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    let (f, _) = pchip_eval(x, &self.cl, k, mid);
                    if (f <= 0.0) == (f_lo <= 0.0) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            }
            None => {
                let fit = self.linear_fit();
                -fit.intercept / fit.slope_per_rad
            }
        }
    }

    /// Interval k (x_k, x_{k+1}) where CL changes sign, nearest to α = 0.
    fn zero_lift_bracket(&self) -> Option<usize> {
        let x = &self.alpha_rad;
        (0..x.len() - 1)
            .filter(|&k| {
                let (a, b) = (self.cl[k], self.cl[k + 1]);
                (a <= 0.0 && b > 0.0) || (a >= 0.0 && b < 0.0)
            })
            .min_by(|&i, &j| {
                let di = (0.5 * (x[i] + x[i + 1])).abs();
                let dj = (0.5 * (x[j] + x[j + 1])).abs();
                di.total_cmp(&dj)
            })
    }

    /// Lift slope by least squares over the **linear range**, chosen as follows: start with
    /// the five data points nearest the zero-lift angle (the point of smallest |CL| if CL
    /// never changes sign), fit CL = a·α + b, then grow the window one point at a time on
    /// either side while the next point lies within `LINEAR_RANGE_TOLERANCE_CL` (0.02) of the
    /// current line, refitting after each addition. The window stops at the first point
    /// that departs (stall, or the laminar-bucket kinks at low Re).
    pub fn linear_fit(&self) -> LinearFit {
        let x = &self.alpha_rad;
        let y = &self.cl;
        let n = x.len();
        let r = match self.zero_lift_bracket() {
            Some(k) => {
                if y[k].abs() <= y[k + 1].abs() {
                    k
                } else {
                    k + 1
                }
            }
            None => (0..n)
                .min_by(|&i, &j| y[i].abs().total_cmp(&y[j].abs()))
                .unwrap_or(0),
        };
        let mut lo = r.saturating_sub(2);
        let mut hi = (lo + 4).min(n - 1);
        lo = hi.saturating_sub(4);
        // Running sums of the least-squares normal equations: each growth step adds one point
        // in O(1), so the whole fit is O(n) (a refit from scratch per step was O(n²)).
        let mut sums = [0.0f64; 5]; // m, Σx, Σy, Σx², Σxy
        let add = |sums: &mut [f64; 5], i: usize| {
            sums[0] += 1.0;
            sums[1] += x[i];
            sums[2] += y[i];
            sums[3] += x[i] * x[i];
            sums[4] += x[i] * y[i];
        };
        for i in lo..=hi {
            add(&mut sums, i);
        }
        let line = |s: &[f64; 5]| -> (f64, f64) {
            let [m, sx, sy, sxx, sxy] = *s;
            let a = (m * sxy - sx * sy) / (m * sxx - sx * sx);
            (a, (sy - a * sx) / m)
        };
        let (mut a, mut b) = line(&sums);
        loop {
            let mut grew = false;
            if lo > 0 && (y[lo - 1] - (a * x[lo - 1] + b)).abs() <= LINEAR_RANGE_TOLERANCE_CL {
                lo -= 1;
                grew = true;
                add(&mut sums, lo);
                (a, b) = line(&sums);
            }
            if hi + 1 < n && (y[hi + 1] - (a * x[hi + 1] + b)).abs() <= LINEAR_RANGE_TOLERANCE_CL {
                hi += 1;
                grew = true;
                add(&mut sums, hi);
                (a, b) = line(&sums);
            }
            if !grew {
                break;
            }
        }
        // The reported line: one pass over the final window in index order, so the slope is
        // the same to the last bit as a direct fit of that window.
        let mut direct = [0.0f64; 5];
        for i in lo..=hi {
            add(&mut direct, i);
        }
        let (a, b) = line(&direct);
        LinearFit {
            slope_per_rad: a,
            intercept: b,
            alpha_min_rad: x[lo],
            alpha_max_rad: x[hi],
            points: hi - lo + 1,
        }
    }

    /// Minimum CD of the data.
    pub fn cd_min(&self) -> f64 {
        self.cd.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Structural check used by `PolarSet::new` (the reader guarantees it; hand-built
    /// polars may not).
    fn validate(&self) -> Result<(), String> {
        let n = self.alpha_rad.len();
        let name = self.file.display();
        if n < 2 {
            return Err(format!(
                "polar {name} has {n} point(s); at least 2 are needed"
            ));
        }
        if self.cl.len() != n || self.cd.len() != n || self.cm.len() != n {
            return Err(format!(
                "polar {name}: CL, CD and Cm must have one value per α"
            ));
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&self.alpha_rad) && finite(&self.cl) && finite(&self.cd) && finite(&self.cm)) {
            return Err(format!("polar {name} contains a value that is not finite"));
        }
        if self.alpha_rad.windows(2).any(|w| w[1] <= w[0]) {
            return Err(format!("polar {name}: α must be strictly increasing"));
        }
        Ok(())
    }
}

impl PolarSet {
    /// Build a set from one or more polars of the same section. Several polars must all
    /// carry a Reynolds number, all distinct; they are sorted by it. 2-D and 3-D polars
    /// cannot be mixed, and the α ranges must overlap.
    pub fn new(mut polars: Vec<Polar>) -> Result<PolarSet, String> {
        if polars.is_empty() {
            return Err("a polar set needs at least one polar".into());
        }
        for p in &polars {
            p.validate()?;
        }
        if polars.len() > 1 {
            if let Some(p) = polars
                .iter()
                .find(|p| p.reynolds.is_none_or(|r| !r.is_finite() || r <= 0.0))
            {
                return Err(format!(
                    "polar {} has no Reynolds number, so it cannot be interpolated in Reynolds number with the others; give it alone or use polars whose header states Re",
                    p.file.display()
                ));
            }
            polars.sort_by(|a, b| {
                a.reynolds
                    .unwrap_or(0.0)
                    .total_cmp(&b.reynolds.unwrap_or(0.0))
            });
            for w in polars.windows(2) {
                let (r0, r1) = (w[0].reynolds.unwrap_or(0.0), w[1].reynolds.unwrap_or(0.0));
                if (r1 - r0).abs() <= 1e-9 * r1 {
                    return Err(format!(
                        "polars {} and {} have the same Reynolds number {r0:.4e}; give each Reynolds number once",
                        w[0].file.display(),
                        w[1].file.display()
                    ));
                }
            }
            if polars
                .iter()
                .any(|p| p.kind.is_3d() != polars[0].kind.is_3d())
            {
                return Err(
                    "a polar set cannot mix 2-D section polars and 3-D plane polars".into(),
                );
            }
            let set = PolarSet { polars };
            let (lo, hi) = set.alpha_range_rad();
            if lo >= hi {
                return Err("the α ranges of the polars do not overlap".into());
            }
            return Ok(set);
        }
        Ok(PolarSet { polars })
    }

    /// Kind of the (first) polar.
    pub fn kind(&self) -> PolarKind {
        self.polars[0].kind
    }

    /// True for 3-D plane polars (coefficients used as given).
    pub fn is_3d(&self) -> bool {
        self.kind().is_3d()
    }

    /// The α range common to all polars, rad.
    pub fn alpha_range_rad(&self) -> (f64, f64) {
        self.polars
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), p| {
                let (a, b) = p.alpha_range_rad();
                (lo.max(a), hi.min(b))
            })
    }

    /// Reynolds range of the set (None if a polar has no Reynolds number).
    pub fn reynolds_range(&self) -> Option<(f64, f64)> {
        let first = self.polars.first()?.reynolds?;
        let last = self.polars.last()?.reynolds?;
        if self.polars.iter().any(|p| p.reynolds.is_none()) {
            return None;
        }
        Some((first, last))
    }

    /// Coefficients at α (rad) and Reynolds number: PCHIP in α within each polar, then
    /// linear in Re between the two polars that bracket it. A single polar does not depend
    /// on Re (`reynolds` is ignored). Outside the α range common to all polars, or the Re
    /// range, `OutOfRange::Error` returns an error and `OutOfRange::Clamp` uses the edge
    /// value and sets `clamped` (with dCL/dα = 0 when α was clamped: the clamped function is
    /// constant there).
    pub fn sample(
        &self,
        alpha_rad: f64,
        reynolds: Option<f64>,
        policy: OutOfRange,
    ) -> Result<PolarSample, PolarRangeError> {
        Self::sample_polars(&self.polars, alpha_rad, reynolds, policy)
    }

    fn sample_polars(
        polars: &[Polar],
        alpha_rad: f64,
        reynolds: Option<f64>,
        policy: OutOfRange,
    ) -> Result<PolarSample, PolarRangeError> {
        let file = || polars[0].file.clone();
        if !alpha_rad.is_finite() || reynolds.is_some_and(|r| !r.is_finite()) {
            return Err(PolarRangeError::NotFinite { file: file() });
        }
        let (lo, hi) = polars
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), p| {
                let (a, b) = p.alpha_range_rad();
                (lo.max(a), hi.min(b))
            });
        let mut clamped = false;
        let mut alpha = alpha_rad;
        if alpha < lo || alpha > hi {
            if policy == OutOfRange::Error {
                // Name the polar that limits the range.
                let limiting = polars
                    .iter()
                    .find(|p| {
                        let (a, b) = p.alpha_range_rad();
                        alpha_rad < a || alpha_rad > b
                    })
                    .unwrap_or(&polars[0]);
                return Err(PolarRangeError::Alpha {
                    alpha_rad,
                    min_rad: lo,
                    max_rad: hi,
                    file: limiting.file.clone(),
                });
            }
            alpha = alpha.clamp(lo, hi);
            clamped = true;
        }
        let alpha_clamped = clamped;
        let p = if polars.len() == 1 {
            polars[0].eval(alpha)
        } else {
            let Some(re) = reynolds else {
                return Err(PolarRangeError::ReynoldsMissing {
                    count: polars.len(),
                    file: file(),
                });
            };
            let re_of = |p: &Polar| p.reynolds.unwrap_or(f64::NAN);
            let (re_lo, re_hi) = (re_of(&polars[0]), re_of(&polars[polars.len() - 1]));
            let mut re_c = re;
            if re < re_lo || re > re_hi {
                if policy == OutOfRange::Error {
                    return Err(PolarRangeError::Reynolds {
                        reynolds: re,
                        min: re_lo,
                        max: re_hi,
                        file: file(),
                    });
                }
                re_c = re.clamp(re_lo, re_hi);
                clamped = true;
            }
            let j = polars
                .partition_point(|p| re_of(p) <= re_c)
                .clamp(1, polars.len() - 1)
                - 1;
            let (a, b) = (polars[j].eval(alpha), polars[j + 1].eval(alpha));
            // Linear in Re: w = (Re − Re_j)/(Re_{j+1} − Re_j).
            let w = (re_c - re_of(&polars[j])) / (re_of(&polars[j + 1]) - re_of(&polars[j]));
            let mix = |u: f64, v: f64| u + w * (v - u);
            Point {
                cl: mix(a.cl, b.cl),
                dcl: mix(a.dcl, b.dcl),
                cd: mix(a.cd, b.cd),
                cm: mix(a.cm, b.cm),
            }
        };
        Ok(PolarSample {
            cl: p.cl,
            cd: p.cd,
            cm: p.cm,
            dcl_dalpha: if alpha_clamped { 0.0 } else { p.dcl },
            clamped,
        })
    }

    /// CL_max of the set: the smallest CL_max of its polars (the conservative one, usually
    /// the lowest Reynolds number).
    pub fn cl_max(&self) -> f64 {
        self.limiting_cl_max().0
    }

    /// α at CL_max of the polar that sets `cl_max`, rad.
    pub fn alpha_cl_max_rad(&self) -> f64 {
        self.limiting_cl_max().1
    }

    fn limiting_cl_max(&self) -> (f64, f64) {
        self.polars
            .iter()
            .map(Polar::cl_max)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((f64::NAN, f64::NAN))
    }

    /// Lift slope per rad: mean over the polars of the least-squares slope over each
    /// polar's linear range (`Polar::linear_fit`).
    pub fn lift_slope_per_rad(&self) -> f64 {
        self.polars
            .iter()
            .map(|p| p.linear_fit().slope_per_rad)
            .sum::<f64>()
            / self.polars.len() as f64
    }

    /// Zero-lift α, rad: mean over the polars of `Polar::zero_lift_alpha_rad`.
    pub fn zero_lift_alpha_rad(&self) -> f64 {
        self.polars
            .iter()
            .map(Polar::zero_lift_alpha_rad)
            .sum::<f64>()
            / self.polars.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polar(alpha_deg: &[f64], cl: &[f64], re: Option<f64>) -> Polar {
        Polar {
            file: PathBuf::from(format!("test_re{re:?}.txt")),
            kind: PolarKind::Xfoil,
            name: "test".into(),
            program: None,
            reynolds: re,
            mach: None,
            ncrit: None,
            polar_type: Some(1),
            freestream_m_s: None,
            alpha_rad: alpha_deg.iter().map(|a| a.to_radians()).collect(),
            cl: cl.to_vec(),
            cd: cl.iter().map(|c| 0.006 + 0.01 * c * c).collect(),
            cm: cl.iter().map(|c| -0.05 - 0.01 * c).collect(),
            cy: None,
            croll: None,
            cn: None,
            warnings: vec![],
        }
    }

    /// A small stall-shaped, non-uniformly spaced table.
    fn stall() -> Polar {
        polar(
            &[-6.0, -4.0, -3.0, 0.0, 2.0, 5.0, 8.0, 10.0, 12.0, 13.0, 15.0],
            &[
                -0.45, -0.23, -0.12, 0.21, 0.43, 0.76, 1.07, 1.25, 1.36, 1.38, 1.22,
            ],
            None,
        )
    }

    #[test]
    fn pchip_reproduces_data_points_exactly() {
        let p = stall();
        for (i, &a) in p.alpha_rad.iter().enumerate() {
            let s = p.sample(a, OutOfRange::Error).unwrap();
            assert!((s.cl - p.cl[i]).abs() < 1e-14, "{i}");
            assert!((s.cd - p.cd[i]).abs() < 1e-14 && (s.cm - p.cm[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn pchip_is_exact_on_linear_data() {
        let a: Vec<f64> = vec![-5.0, -4.0, -1.5, 0.0, 3.0, 3.5, 9.0];
        let cl: Vec<f64> = a.iter().map(|x| 0.2 + 0.11 * x).collect();
        let p = polar(&a, &cl, None);
        for k in 0..=100 {
            let x = -5.0 + 14.0 * k as f64 / 100.0;
            let s = p.sample(x.to_radians(), OutOfRange::Error).unwrap();
            assert!((s.cl - (0.2 + 0.11 * x)).abs() < 1e-12, "{x}");
            assert!(
                (s.dcl_dalpha - 0.11f64.to_degrees()).abs() < 1e-9,
                "slope at {x}"
            );
        }
    }

    #[test]
    fn pchip_is_monotone_on_monotone_data_and_does_not_overshoot() {
        // Steep then flat data: a natural cubic spline overshoots here; PCHIP must not.
        let p = polar(
            &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            &[0.0, 0.05, 0.1, 1.0, 1.01, 1.02],
            None,
        );
        let mut prev = f64::NEG_INFINITY;
        for k in 0..=1000 {
            let x = 5.0 * k as f64 / 1000.0;
            let s = p.sample(x.to_radians(), OutOfRange::Error).unwrap();
            assert!(s.cl >= prev - 1e-15, "not monotone at {x}");
            assert!(s.dcl_dalpha >= -1e-12);
            prev = s.cl;
        }
        // The maximum of the interpolant is the data maximum (slope zero at an extremum).
        let st = stall();
        let (cl_max, _) = st.cl_max();
        for k in 0..=2000 {
            let x = -6.0 + 21.0 * k as f64 / 2000.0;
            let s = st.sample(x.to_radians(), OutOfRange::Error).unwrap();
            assert!(s.cl <= cl_max + 1e-12, "overshoot at {x}: {}", s.cl);
        }
    }

    #[test]
    fn pchip_derivative_is_continuous_and_matches_finite_differences() {
        let p = stall();
        // Continuity across every interior node.
        for &a in &p.alpha_rad[1..p.alpha_rad.len() - 1] {
            let e = 1e-9;
            let l = p.sample(a - e, OutOfRange::Error).unwrap().dcl_dalpha;
            let r = p.sample(a + e, OutOfRange::Error).unwrap().dcl_dalpha;
            assert!(
                (l - r).abs() < 1e-5 * (1.0 + l.abs()),
                "jump at {a}: {l} vs {r}"
            );
        }
        // The analytic derivative equals a central difference inside the intervals.
        for k in 1..200 {
            let a = (-6.0 + 21.0 * k as f64 / 200.0).to_radians();
            let h = 1e-7;
            let d = (p.sample(a + h, OutOfRange::Error).unwrap().cl
                - p.sample(a - h, OutOfRange::Error).unwrap().cl)
                / (2.0 * h);
            let s = p.sample(a, OutOfRange::Error).unwrap().dcl_dalpha;
            assert!((d - s).abs() < 1e-5 * (1.0 + s.abs()), "at {a}: {d} vs {s}");
        }
    }

    #[test]
    fn reynolds_interpolation_is_linear_between_polars() {
        let a = [-4.0, 0.0, 4.0, 8.0, 12.0];
        let p1 = polar(&a, &[-0.2, 0.2, 0.6, 1.0, 1.2], Some(1.0e6));
        let p2 = polar(&a, &[-0.2, 0.22, 0.64, 1.06, 1.3], Some(3.0e6));
        let set = PolarSet::new(vec![p2, p1]).unwrap();
        assert_eq!(set.reynolds_range(), Some((1.0e6, 3.0e6)));
        let x = 6.3f64.to_radians();
        let s1 = set.sample(x, Some(1.0e6), OutOfRange::Error).unwrap();
        let s2 = set.sample(x, Some(3.0e6), OutOfRange::Error).unwrap();
        let m = set.sample(x, Some(2.0e6), OutOfRange::Error).unwrap();
        assert!((m.cl - 0.5 * (s1.cl + s2.cl)).abs() < 1e-14);
        assert!((m.dcl_dalpha - 0.5 * (s1.dcl_dalpha + s2.dcl_dalpha)).abs() < 1e-12);
        let q = set.sample(x, Some(1.5e6), OutOfRange::Error).unwrap();
        assert!((q.cd - (0.75 * s1.cd + 0.25 * s2.cd)).abs() < 1e-14);
        assert!(!m.clamped);
    }

    #[test]
    fn out_of_range_error_or_clamp_never_silent() {
        let p = stall();
        let set = PolarSet::new(vec![p.clone()]).unwrap();
        let e = set
            .sample(20f64.to_radians(), None, OutOfRange::Error)
            .unwrap_err();
        assert!(matches!(e, PolarRangeError::Alpha { .. }));
        assert!(e.to_string().contains("20.000°"), "{e}");
        let c = set
            .sample(20f64.to_radians(), None, OutOfRange::Clamp)
            .unwrap();
        assert!(c.clamped);
        assert_eq!(c.cl, 1.22);
        assert_eq!(c.dcl_dalpha, 0.0);
        let c = set
            .sample((-30f64).to_radians(), None, OutOfRange::Clamp)
            .unwrap();
        assert!(c.clamped && c.cl == -0.45);
        assert!(set.sample(f64::NAN, None, OutOfRange::Clamp).is_err());
        // Re outside: error or clamp to the edge polar.
        let a = [-4.0, 0.0, 4.0];
        let lo = polar(&a, &[-0.2, 0.2, 0.6], Some(1.0e6));
        let hi = polar(&a, &[-0.25, 0.2, 0.65], Some(2.0e6));
        let set = PolarSet::new(vec![lo, hi]).unwrap();
        assert!(matches!(
            set.sample(0.0, Some(5.0e6), OutOfRange::Error),
            Err(PolarRangeError::Reynolds { .. })
        ));
        let c = set
            .sample(4f64.to_radians(), Some(5.0e6), OutOfRange::Clamp)
            .unwrap();
        assert!(c.clamped && (c.cl - 0.65).abs() < 1e-14);
        assert!(matches!(
            set.sample(0.0, None, OutOfRange::Clamp),
            Err(PolarRangeError::ReynoldsMissing { .. })
        ));
    }

    #[test]
    fn set_construction_checks() {
        let a = [-4.0, 0.0, 4.0];
        assert!(PolarSet::new(vec![]).is_err());
        let no_re = polar(&a, &[-0.2, 0.2, 0.6], None);
        let re1 = polar(&a, &[-0.2, 0.2, 0.6], Some(1.0e6));
        assert!(PolarSet::new(vec![no_re.clone(), re1.clone()]).is_err());
        assert!(PolarSet::new(vec![re1.clone(), re1.clone()]).is_err());
        let mut bad = re1.clone();
        bad.alpha_rad.swap(0, 1);
        assert!(PolarSet::new(vec![bad]).is_err());
        let mut plane = re1.clone();
        plane.kind = PolarKind::Xflr5Plane;
        plane.reynolds = Some(2.0e6);
        assert!(PolarSet::new(vec![re1, plane]).is_err());
        let one = PolarSet::new(vec![no_re]).unwrap();
        assert_eq!(one.reynolds_range(), None);
    }

    #[test]
    fn summary_statistics() {
        // Linear part CL = 0.11/deg·(α + 2°) from −8° to 8°, then stall.
        let a: Vec<f64> = (-8..=16).map(f64::from).collect();
        let cl: Vec<f64> = a
            .iter()
            .map(|&x| {
                let lin = 0.11 * (x + 2.0);
                if x <= 8.0 {
                    lin
                } else {
                    lin - 0.03 * (x - 8.0).powi(2)
                }
            })
            .collect();
        let p = polar(&a, &cl, None);
        let fit = p.linear_fit();
        assert!((fit.slope_per_rad - 0.11f64.to_degrees()).abs() < 1e-9);
        assert!((fit.alpha_min_rad.to_degrees() + 8.0).abs() < 1e-9);
        // 9° deviates from the line by 0.03 (> the 0.02 tolerance): the range ends at 8°.
        assert!(
            (fit.alpha_max_rad.to_degrees() - 8.0).abs() < 1e-9,
            "{}",
            fit.alpha_max_rad.to_degrees()
        );
        assert_eq!(fit.points, 17);
        assert!((p.zero_lift_alpha_rad().to_degrees() + 2.0).abs() < 1e-9);
        let (m, am) = p.cl_max();
        let set = PolarSet::new(vec![p]).unwrap();
        assert_eq!(set.cl_max(), m);
        assert_eq!(set.alpha_cl_max_rad(), am);
        // CL = 0.11(α+2) − 0.03(α−8)² peaks at α = 8 + 0.11/0.06 ≈ 9.83°: data max at 10°.
        assert!((am.to_degrees() - 10.0).abs() < 1e-9, "{}", am.to_degrees());
        // No sign change: α₀ from the linear fit.
        let q = polar(
            &[2.0, 3.0, 4.0, 5.0, 6.0],
            &[0.44, 0.55, 0.66, 0.77, 0.88],
            None,
        );
        assert!((q.zero_lift_alpha_rad().to_degrees() + 2.0).abs() < 1e-9);
    }
}
