//! Validation of the turbulence generator (src/physics/turbulence.rs) against the spectra of
//! MIL-F-8785C §3.7.2: a long Dryden record has the specified variance and correlation
//! length of each component, within the sampling error of its length; von Kármán records
//! have their filters' variances; and the `orient --six-dof` turbulence and gust flags.
//!
//! Sampling error (Gaussian, stationary, zero mean known; Box & Jenkins, *Time Series
//! Analysis*, §2.1.6, Bartlett's formula), with ρ_m the autocorrelation at lag m samples and
//! N the number of samples:
//!   var(ŝ²)/σ⁴ = (2/N) Σ_m ρ_m²,
//!   var(r_k)   = (1/N) Σ_m (ρ_m² + ρ_{m+k}ρ_{m−k} − 4ρ_kρ_mρ_{m−k} + 2ρ_m²ρ_k²).
//! The Dryden record has N = 1,000,000 samples every T/5 (T = L/V, the samples are exact at
//! any step): 200,000 correlation times, for which the standard errors are 0.32 % of σ²
//! (u; 0.25 % for v and w) and 0.47 % (u; 0.43 %) of the scale length L estimated from r at lag T
//! (σ_L/L = e·σ_r, since dρ/dT = e⁻¹/T there). The tests allow 4 standard errors (an
//! arbitrary seed fails with probability 6e-5; the seeds here are fixed, so the tests are
//! deterministic) and check that the record is long enough for these numbers.

use assert_cmd::Command;
use flightmech::physics::turbulence::{
    filter_standard_deviations, mil_f_8785c_params, Severity, TurbulenceAxes, TurbulenceField,
    TurbulenceForm, TurbulenceSpec,
};

const N: usize = 1_000_000;
/// Samples per correlation time T = L/V.
const PER_T: f64 = 5.0;

fn spec(form: TurbulenceForm, seed: u64) -> TurbulenceSpec {
    // Medium altitude (10,000 ft), moderate: L = 1750 ft (Dryden), σ from Figure 7.
    let params = mil_f_8785c_params(form, Severity::Moderate, 3048.0);
    TurbulenceSpec {
        form,
        params,
        airspeed_m_s: 120.0,
        span_m: 12.0,
        axes: TurbulenceAxes::Body,
        seed,
    }
}

/// A record of n samples every t_corr/PER_T: [u, v, w, p, q, r].
fn record(sp: &TurbulenceSpec, t_corr_s: f64, n: usize) -> Vec<[f64; 6]> {
    let dt = t_corr_s / PER_T;
    let f = TurbulenceField::generate_with_step(sp, (n - 2) as f64 * dt, dt).unwrap();
    assert_eq!(f.samples().len(), n);
    f.samples().to_vec()
}

fn variance(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
}

/// Sample autocorrelation at lag k (zero mean known).
fn autocorrelation(x: &[f64], k: usize, var: f64) -> f64 {
    let n = x.len();
    x[..n - k]
        .iter()
        .zip(&x[k..])
        .map(|(a, b)| a * b)
        .sum::<f64>()
        / n as f64
        / var
}

/// Standard errors of ŝ²/σ² and of r_k (Bartlett) for the autocorrelation `rho` (lag in
/// samples), summed over |m| ≤ M where ρ has decayed below 1e-12.
fn standard_errors(rho: impl Fn(f64) -> f64, k: usize, n: usize) -> (f64, f64) {
    let r = |m: i64| rho(m.unsigned_abs() as f64);
    let mmax = (60.0 * PER_T) as i64;
    let (mut s_var, mut s_r) = (0.0, 0.0);
    let rk = r(k as i64);
    for m in -mmax..=mmax {
        let (rm, rmk) = (r(m), r(m - k as i64));
        s_var += rm * rm;
        s_r += rm * rm + r(m + k as i64) * rmk - 4.0 * rk * rm * rmk + 2.0 * rm * rm * rk * rk;
    }
    let n = n as f64;
    ((2.0 * s_var / n).sqrt(), (s_r / n).sqrt())
}

#[test]
fn dryden_records_have_the_specified_variance_and_correlation_length() {
    let sp = spec(TurbulenceForm::Dryden, 11);
    let v = sp.airspeed_m_s;
    // Above 2000 ft Lu = Lv = Lw (1750 ft): one record serves the three components.
    assert_eq!(sp.params.scale_m.x, sp.params.scale_m.z);
    let t_corr = sp.params.scale_m.x / v;
    let rec = record(&sp, t_corr, N);
    for (k, name) in [(0usize, "u"), (1, "v"), (2, "w")] {
        let sigma = sp.params.sigma_m_s[k];
        let x: Vec<f64> = rec.iter().map(|s| s[k]).collect();
        // Theoretical autocorrelation against lag in samples (τ = m·T/10): MIL-F-8785C's
        // Dryden spectra give ρu = e^(−τ/T), ρv = ρw = (1 − τ/2T) e^(−τ/T).
        let rho = |m: f64| {
            let s = m / PER_T;
            if k == 0 {
                (-s).exp()
            } else {
                (1.0 - 0.5 * s) * (-s).exp()
            }
        };
        let lag = PER_T as usize; // τ = T
        let (se_var, se_r) = standard_errors(rho, lag, N);
        assert!(
            se_var < 0.0035 && se_r < 0.0018,
            "{name}: record too short ({se_var}, {se_r})"
        );
        // Variance.
        let var = variance(&x);
        let rel = var / (sigma * sigma) - 1.0;
        eprintln!("{name}: σ² ratio − 1 = {rel:+.4} (standard error {se_var:.4})");
        assert!(rel.abs() < 4.0 * se_var, "{name}: variance off by {rel}");
        // Correlation length from r at τ = T: ρ(T; L) with L̂ solved for.
        let r = autocorrelation(&x, lag, var);
        let l_hat = if k == 0 {
            -v * t_corr / r.ln()
        } else {
            // ρ(τ; T') = (1 − τ/2T') e^(−τ/T') is increasing in T': bisect.
            let f = |tp: f64| (1.0 - 0.5 * t_corr / tp) * (-t_corr / tp).exp() - r;
            let (mut lo, mut hi) = (0.3 * t_corr, 3.0 * t_corr);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(mid) > 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            v * 0.5 * (lo + hi)
        };
        // dρ/dT at τ = T: e⁻¹/T (u, and v, w alike), so σ_L/L = e·σ_r.
        let se_l = std::f64::consts::E * se_r;
        let rel_l = l_hat / sp.params.scale_m[k] - 1.0;
        eprintln!("{name}: L ratio − 1 = {rel_l:+.4} (standard error {se_l:.4})");
        assert!(
            rel_l.abs() < 4.0 * se_l,
            "{name}: scale length off by {rel_l}"
        );
        // And the shape at other lags (T/5, T/2.5, 2T) within their own sampling errors.
        for m in [1usize, 2, 10] {
            let (_, se) = standard_errors(rho, m, N);
            let d = autocorrelation(&x, m, var) - rho(m as f64);
            assert!(
                d.abs() < 4.0 * se,
                "{name}: r at lag {m} off by {d} (se {se})"
            );
        }
    }
}

#[test]
fn dryden_roll_gust_has_the_specified_variance() {
    // Φp = σw²/(V Lw) · 0.8 (πLw/4b)^(1/3) / (1 + (4bω/πV)²): σp² = that · (π/2)(πV/4b);
    // first-order, ρp = e^(−τ/τp), τp = 4b/(πV). Sample every τp/10.
    let sp = spec(TurbulenceForm::Dryden, 12);
    let (v, b, lw, sw) = (
        sp.airspeed_m_s,
        sp.span_m,
        sp.params.scale_m.z,
        sp.params.sigma_m_s.z,
    );
    let pi = std::f64::consts::PI;
    let sigma_p2 =
        sw * sw / (v * lw) * 0.8 * (pi * lw / (4.0 * b)).cbrt() * 0.5 * pi * (pi * v / (4.0 * b));
    let tau_p = 4.0 * b / (pi * v);
    let n = 200_000;
    let rec = record(&sp, tau_p, n);
    let x: Vec<f64> = rec.iter().map(|s| s[3]).collect();
    let (se_var, _) = standard_errors(|m| (-m / PER_T).exp(), 1, n);
    let rel = variance(&x) / sigma_p2 - 1.0;
    assert!(
        rel.abs() < 4.0 * se_var,
        "p: variance off by {rel} (se {se_var})"
    );
}

#[test]
fn von_karman_records_have_their_filters_variances() {
    // The von Kármán filters are rational approximations (σ·0.98); the record must carry
    // exactly their variance (the discretisation is exact). Their correlation is longer
    // than Dryden's: bound the sampling error with ρ(τ) ≤ e^(−τ/(2T)).
    let sp = spec(TurbulenceForm::VonKarman, 13);
    let sd = filter_standard_deviations(&sp);
    let n = 200_000;
    let t_corr = sp.params.scale_m.x / sp.airspeed_m_s;
    let rec = record(&sp, t_corr, n);
    for k in 0..3 {
        let x: Vec<f64> = rec.iter().map(|s| s[k]).collect();
        let (se_var, _) = standard_errors(|m| (-m / (2.0 * PER_T)).exp(), 1, n);
        let rel = variance(&x) / (sd[k] * sd[k]) - 1.0;
        assert!(
            rel.abs() < 4.0 * se_var,
            "component {k}: variance off by {rel} (se {se_var})"
        );
        // and the filters are within 2.5 % of the specified σ
        assert!((sd[k] / sp.params.sigma_m_s[k] - 1.0).abs() < 0.025);
    }
}

// ---------------------------------------------------------------------------------------
// Through the binary.

fn bin() -> Command {
    Command::cargo_bin("flightmech").unwrap()
}

fn run(args: &[&str]) -> (i32, String, String) {
    let o = bin().args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

fn b747() -> String {
    format!("{}/aircraft/b747.toml", env!("CARGO_MANIFEST_DIR"))
}

fn csv_column(path: &std::path::Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn turbulence_flags_are_seeded_and_reproducible() {
    let dir = tempfile::tempdir().unwrap();
    let go = |seed: &str, file: &str| {
        let p = dir.path().join(file);
        let b = b747();
        let (code, _, err) = run(&[
            "orient",
            &b,
            "--six-dof",
            "--duration",
            "10 s",
            "--dt",
            "0.5 s",
            "--turbulence",
            "moderate",
            "--seed",
            seed,
            "-o",
            p.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        csv_column(&p, "alpha_deg")
    };
    let a = go("5", "a.csv");
    let b = go("5", "b.csv");
    let c = go("6", "c.csv");
    assert_eq!(a, b, "the same seed gives the same flight");
    assert_ne!(a, c, "another seed gives another flight");
    // Moderate turbulence at 40,000 ft (σ ≈ 1.3 m/s on 236 m/s) moves α by ~0.1–1 deg.
    let spread =
        a.iter().cloned().fold(f64::MIN, f64::max) - a.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 0.01 && spread < 5.0, "alpha spread {spread} deg");
}

#[test]
fn a_vertical_gust_raises_alpha_by_its_angle() {
    // A 5 m/s upward gust (w = −5 m/s: the air moves up, body z is down) entered at 1 s over
    // 20 m raises α by about atan(5/236) = 1.2 deg before the aircraft responds.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("g.csv");
    let (code, _, err) = run(&[
        "orient",
        &b747(),
        "--six-dof",
        "--duration",
        "1.5 s",
        "--dt",
        "0.05 s",
        "--gust",
        "w,-5 m/s,20 m,1 s",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let t = csv_column(&p, "t_s");
    let alpha = csv_column(&p, "alpha_deg");
    let before = alpha[t.iter().position(|&x| x >= 0.95).unwrap()];
    let after = alpha[t.iter().position(|&x| x >= 1.15).unwrap()];
    let jump = after - before;
    assert!(
        (jump - (5.0f64 / 235.9).atan().to_degrees()).abs() < 0.15,
        "α jump {jump} deg"
    );
}

#[test]
fn turbulence_and_gust_flags_refuse_bad_input() {
    let b = b747();
    for (args, needle) in [
        (
            vec!["orient", &b, "--six-dof", "--gust", "x,5 m/s,20 m,1 s"],
            "axis",
        ),
        (
            vec!["orient", &b, "--six-dof", "--gust", "w,5 m/s,20 m"],
            "AXIS,AMPLITUDE,LENGTH,START",
        ),
        (
            vec!["orient", &b, "--six-dof", "--gust", "w,5 m/s,0 m,1 s"],
            "length",
        ),
        (
            vec!["orient", &b, "--six-dof", "--gust", "w,5 m,20 m,1 s"],
            "--gust",
        ),
        (
            vec!["orient", &b, "--six-dof", "--seed", "3"],
            "--turbulence",
        ),
        (
            vec!["orient", &b, "--six-dof", "--turbulence-model", "vonkarman"],
            "--turbulence",
        ),
        (vec!["orient", &b, "--turbulence", "light"], "--six-dof"),
        (
            vec!["orient", &b, "--six-dof", "--turbulence", "wild"],
            "wild",
        ),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
