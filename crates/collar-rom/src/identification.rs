//! Transfer-function identification from time histories (thesis §2.2.4; `DESIGN.md`, "Transfer
//! functions from time histories").
//!
//! One generalized coordinate `j` at a time is driven by a **blended step** in reduced time
//! `τ = tV/L_a`,
//!
//! ```text
//! q_j(τ) = A/2 (1 − cos k_q τ)  for 0 ≤ τ < τ_q,   A after;   k_q = k_max/2,  τ_q = 2π/k_max,
//! ```
//!
//! whose spectrum covers `[0, k_max]` (the first zero of its rate pulse is at 1.5 k_max), and the GAF
//! history `Q(τ)` (column j of `H` times the input) is recorded until it has settled.
//!
//! **Deficiency formulation.** The step does not decay, so neither `q` nor `Q` has a Fourier
//! transform. With the final steady values `A` and `Q∞` (the last sample of a settled record) the
//! deficiencies `d(τ) = q(τ) − A` and `D(τ) = Q(τ) − Q∞` do decay, and since the Laplace transforms are
//! `q(p) = A/p + L[d]` and `Q(p) = Q∞/p + L[D]`,
//!
//! ```text
//! H_·j(ik) = Q(p)/q(p) = (Q∞ + ik F[D](k)) / (A + ik F[d](k)),     F[f](k) = ∫₀^∞ f(τ) e^{−ikτ} dτ,
//! ```
//!
//! with the input's own deficiency in the denominator, exact at k = 0 (`H(0) = Q∞/A`). The transforms
//! are the trapezoidal rule on the samples, evaluated for all frequencies at once by one real FFT
//! (`realfft`) of the zero-padded record: `F[f](k_m) ≈ Δτ (FFT(f)_m − f₀/2)` (the end term is zero
//! because `D` and `d` vanish at the last sample by construction). The sample spacing and the FFT
//! length are chosen so that the FFT bins fall exactly on the table `k_m = m k_max / M` and `τ_q` is a
//! sample; there `q''` jumps and the sample carries the mean of its two limits, which keeps the
//! trapezoidal rule second order (at τ = 0 the record starts, so it carries the right limit).
//!
//! **Amplitude**: from a maximum surface speed ([`amplitude_from_surface_speed`]). **Linearity**: every
//! column is run again with 2A; for a linear model `Q_A(τ)/Q_2A(τ) = ½` at every sample; the mean and
//! variance of this ratio over the samples where `|Q_2A|` is not small are reported (as the thesis does).
//! The 2n runs are independent and go in parallel (rayon).
//!
//! [`identify_harmonic`] is the alternative by **harmonic excitation**: one sinusoid per
//! coordinate and reduced frequency, the steady-state Fourier coefficients of force over motion.

use collar_aero::GafTable;
use collar_core::aero::{PrescribedMotion, TimeDomainAero};
use collar_core::error::AeroError;
use faer::{Mat, c64};
use rayon::prelude::*;
use realfft::RealFftPlanner;
use std::f64::consts::PI;
use thiserror::Error;

/// Options of the identification.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct IdentificationOptions {
    /// Highest reduced frequency of interest k_max (> 0).
    pub k_max: f64,
    /// Number of table intervals M: the table is `k_m = m k_max / M`, m = 0 … M.
    pub intervals: usize,
    /// Record length in reduced time (the response must have settled by then).
    pub tau_end: f64,
    /// Samples over the blend time τ_q (sets Δτ = τ_q / steps).
    pub steps_per_blend: usize,
    /// Step amplitude per coordinate (see [`amplitude_from_surface_speed`]).
    pub amplitudes: Vec<f64>,
    /// Settled: over the last 10 % of the record |Q − Q_end| ≤ this × max |Q| (per column).
    pub settle_tolerance: f64,
}

impl IdentificationOptions {
    /// Options with the given k_max, table intervals, record length and amplitudes; 200 steps per blend,
    /// settle tolerance 1e-6.
    pub fn new(k_max: f64, intervals: usize, tau_end: f64, amplitudes: Vec<f64>) -> Self {
        Self { k_max, intervals, tau_end, steps_per_blend: 200, amplitudes, settle_tolerance: 1e-6 }
    }
}

/// The amplitude rule: the blended step's largest rate is `A k_q / 2` (per unit reduced time), so a
/// coordinate whose largest surface normal displacement per unit q is `s` (m) moves the surface with
/// `w/V = s q'/L_a`; `w/V ≤ ε` gives `A = 2 ε L_a / (s k_q)`, `k_q = k_max/2`. The thesis uses
/// ε = tan 1°, small enough to stay linear in a CFD model.
pub fn amplitude_from_surface_speed(
    max_surface_displacement: f64,
    reference_length: f64,
    k_max: f64,
    epsilon: f64,
) -> f64 {
    2.0 * epsilon * reference_length / (max_surface_displacement * 0.5 * k_max)
}

/// The linearity check of one column: the ratio `Q_A / Q_2A` over the samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearityCheck {
    /// Mean of the ratio (½ for a linear model).
    pub mean: f64,
    /// Variance of the ratio (0 for a linear model).
    pub variance: f64,
}

/// The result of an identification.
#[derive(Debug, Clone)]
pub struct Identification {
    /// H(ik) at `k_m = m k_max / M`.
    pub table: GafTable,
    /// The linearity check per excited coordinate.
    pub linearity: Vec<LinearityCheck>,
    /// Sample spacing Δτ used.
    pub dtau: f64,
}

/// Why an identification failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum IdentificationError {
    /// Bad options.
    #[error("transfer-function identification: {0}")]
    Invalid(String),
    /// The model failed.
    #[error("transfer-function identification: {0}")]
    Model(#[from] AeroError),
    /// The response has not settled to a steady value (an unstable model, or a record too short).
    #[error(
        "transfer-function identification: the response to a step in coordinate {coordinate} has not settled \
         (variation {variation:.3e} of its peak over the last 10 % of the record); the model is unstable or \
         tau_end is too short"
    )]
    NotSettled {
        /// The excited coordinate.
        coordinate: usize,
        /// max |Q − Q_end| over the last 10 % divided by max |Q|.
        variation: f64,
    },
}

/// The blended step of amplitude `amp` on coordinate `j` of `n`, sampled with `dtau`, `samples` long.
fn blended_step(
    n: usize,
    j: usize,
    amp: f64,
    k_max: f64,
    dtau: f64,
    blend_steps: usize,
    samples: usize,
) -> PrescribedMotion {
    let kq = 0.5 * k_max;
    let (mut q, mut qd, mut qdd) = (Mat::zeros(n, samples), Mat::zeros(n, samples), Mat::zeros(n, samples));
    for t in 0..samples {
        let tau = t as f64 * dtau;
        let (a, b, c) = match t.cmp(&blend_steps) {
            std::cmp::Ordering::Less => (
                0.5 * amp * (1.0 - (kq * tau).cos()),
                0.5 * amp * kq * (kq * tau).sin(),
                0.5 * amp * kq * kq * (kq * tau).cos(),
            ),
            // τ_q: q'' jumps from −A k_q²/2 to 0; the sample carries the mean.
            std::cmp::Ordering::Equal => (amp, 0.0, -0.25 * amp * kq * kq),
            std::cmp::Ordering::Greater => (amp, 0.0, 0.0),
        };
        q[(j, t)] = a;
        qd[(j, t)] = b;
        qdd[(j, t)] = c;
    }
    PrescribedMotion { dtau, q, q_dot: qd, q_ddot: qdd }
}

/// One name and one finite, non-zero amplitude per coordinate.
fn check_names_and_amplitudes(n: usize, coordinates: &[String], amplitudes: &[f64]) -> Result<(), IdentificationError> {
    if coordinates.len() != n {
        return Err(IdentificationError::Invalid(format!(
            "{} coordinate names for a model of size {n}",
            coordinates.len()
        )));
    }
    if amplitudes.len() != n || amplitudes.iter().any(|a| !(a.is_finite() && *a != 0.0)) {
        return Err(IdentificationError::Invalid(format!(
            "one finite, non-zero amplitude per coordinate is needed ({n}), got {amplitudes:?}"
        )));
    }
    Ok(())
}

/// Identify `H(ik)` of a time-domain model (see the module documentation).
pub fn identify(
    model: &dyn TimeDomainAero,
    coordinates: Vec<String>,
    options: &IdentificationOptions,
) -> Result<Identification, IdentificationError> {
    let n = model.size();
    let o = options;
    let bad = |s: String| Err(IdentificationError::Invalid(s));
    check_names_and_amplitudes(n, &coordinates, &o.amplitudes)?;
    if !(o.k_max.is_finite() && o.k_max > 0.0) || o.intervals == 0 || o.steps_per_blend < 4 {
        return bad("k_max must be > 0, intervals ≥ 1 and steps_per_blend ≥ 4".into());
    }
    let tau_q = 2.0 * PI / o.k_max;
    let dtau = tau_q / o.steps_per_blend as f64;
    if !(o.tau_end.is_finite() && o.tau_end >= 2.0 * tau_q) {
        return bad(format!("tau_end must be at least two blend times (2 τ_q = {})", 2.0 * tau_q));
    }
    let samples = (o.tau_end / dtau).ceil() as usize + 1;
    // Bin spacing 2π/(N Δτ) = k_max/(M·mult): N = steps · M · mult ≥ samples.
    let base = o.steps_per_blend * o.intervals;
    let mult = samples.div_ceil(base);
    let nfft = base * mult;
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(nfft);
    let transform = |f: &[f64]| -> Vec<c64> {
        let mut input = fft.make_input_vec();
        input[..f.len()].copy_from_slice(f);
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out).expect("buffer lengths come from the plan");
        (0..=o.intervals).map(|m| (out[m * mult] - 0.5 * f[0]) * dtau).collect()
    };
    // 2n independent runs: (coordinate, amplitude factor).
    let runs: Vec<(usize, f64)> = (0..n).flat_map(|j| [(j, 1.0), (j, 2.0)]).collect();
    let responses: Vec<_> = runs
        .par_iter()
        .map(|&(j, f)| {
            let motion = blended_step(n, j, f * o.amplitudes[j], o.k_max, dtau, o.steps_per_blend, samples);
            model.respond(&motion).map(|r| (motion, r))
        })
        .collect::<Result<_, _>>()?;
    let ks: Vec<f64> = (0..=o.intervals).map(|m| m as f64 * o.k_max / o.intervals as f64).collect();
    let mut matrices = vec![Mat::<c64>::zeros(n, n); ks.len()];
    let mut linearity = Vec::with_capacity(n);
    for j in 0..n {
        let (motion, qa) = &responses[2 * j];
        let (_, q2a) = &responses[2 * j + 1];
        if qa.nrows() != n || qa.ncols() != samples {
            return bad(format!("the model returned {}×{} forces for {n}×{samples}", qa.nrows(), qa.ncols()));
        }
        // Settled?
        let peak =
            (0..n).flat_map(|i| (0..samples).map(move |t| (i, t))).map(|(i, t)| qa[(i, t)].abs()).fold(0.0, f64::max);
        let tail = samples - samples / 10;
        let mut variation = 0.0_f64;
        for i in 0..n {
            for t in tail..samples {
                variation = variation.max((qa[(i, t)] - qa[(i, samples - 1)]).abs());
            }
        }
        let rel = if peak > 0.0 { variation / peak } else { 0.0 };
        if rel.is_nan() || rel > o.settle_tolerance {
            return Err(IdentificationError::NotSettled { coordinate: j, variation: rel });
        }
        let amp = o.amplitudes[j];
        let dq: Vec<f64> = (0..samples).map(|t| motion.q[(j, t)] - amp).collect();
        let fq = transform(&dq);
        for i in 0..n {
            let q_inf = qa[(i, samples - 1)];
            let d: Vec<f64> = (0..samples).map(|t| qa[(i, t)] - q_inf).collect();
            let fd = transform(&d);
            for (m, &k) in ks.iter().enumerate() {
                let ik = c64::new(0.0, k);
                matrices[m][(i, j)] = (q_inf + ik * fd[m]) / (amp + ik * fq[m]);
            }
        }
        // Linearity: Q_A / Q_2A where |Q_2A| is above 1e-3 of its row's peak.
        let mut ratios = Vec::new();
        for i in 0..n {
            let row_peak = (0..samples).map(|t| q2a[(i, t)].abs()).fold(0.0, f64::max);
            ratios.extend(
                (0..samples)
                    .filter(|&t| q2a[(i, t)].abs() > 1e-3 * row_peak && row_peak > 0.0)
                    .map(|t| qa[(i, t)] / q2a[(i, t)]),
            );
        }
        let count = ratios.len().max(1) as f64;
        let mean = ratios.iter().sum::<f64>() / count;
        let variance = ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / count;
        linearity.push(LinearityCheck { mean, variance });
    }
    let table = GafTable {
        description: format!("identified from blended-step responses of {}", model.name()),
        mach: 0.0,
        reference_length: model.reference_length(),
        coordinates,
        reduced_frequencies: ks,
        matrices,
    };
    Ok(Identification { table, linearity, dtau })
}

/// Options of the harmonic identification ([`identify_harmonic`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct HarmonicOptions {
    /// The reduced frequencies of the table (k = 0 allowed: a held displacement).
    pub reduced_frequencies: Vec<f64>,
    /// Amplitude per coordinate.
    pub amplitudes: Vec<f64>,
    /// Reduced time left for the transient before the averaging starts (the slowest lag must
    /// have decayed by then).
    pub settle_tau: f64,
    /// Whole cycles averaged in the steady state (≥ 1).
    pub cycles: usize,
    /// Samples per cycle (≥ 16).
    pub steps_per_cycle: usize,
}

impl HarmonicOptions {
    /// Options with the given table, amplitudes and settling time; 2 averaged cycles, 256
    /// samples per cycle.
    pub fn new(reduced_frequencies: Vec<f64>, amplitudes: Vec<f64>, settle_tau: f64) -> Self {
        Self { reduced_frequencies, amplitudes, settle_tau, cycles: 2, steps_per_cycle: 256 }
    }
}

/// Identify `H(ik)` by **harmonic excitation**: one coordinate at a time and one reduced
/// frequency at a time, `q_j(τ) = A sin kτ` (at k = 0 a held displacement A), run until the
/// transient has decayed (`settle_tau`) and then over whole cycles, whose first Fourier
/// coefficients give `H_ij(ik) = Q̂_i / q̂_j` (`f̂ = (2/T) ∫ f e^{−ikτ} dτ` over the averaged
/// cycles — the trapezoidal rule on a periodic record is exact for its harmonics). Every run is
/// repeated with 2A for the linearity check (ratio ½); all runs are independent and go in parallel.
/// The cost grows with the number of frequencies, but each run sees only one frequency: the
/// method of choice for a non-linear model probed at the amplitude of interest.
pub fn identify_harmonic(
    model: &dyn TimeDomainAero,
    coordinates: Vec<String>,
    options: &HarmonicOptions,
) -> Result<Identification, IdentificationError> {
    let n = model.size();
    let o = options;
    let bad = |s: String| Err(IdentificationError::Invalid(s));
    check_names_and_amplitudes(n, &coordinates, &o.amplitudes)?;
    if o.reduced_frequencies.is_empty() || o.reduced_frequencies.iter().any(|k| !(k.is_finite() && *k >= 0.0)) {
        return bad("harmonic identification needs reduced frequencies k ≥ 0".into());
    }
    if !(o.settle_tau.is_finite() && o.settle_tau >= 0.0) || o.cycles == 0 || o.steps_per_cycle < 16 {
        return bad("settle_tau must be ≥ 0, cycles ≥ 1 and steps_per_cycle ≥ 16".into());
    }
    let kmax = o.reduced_frequencies.iter().copied().fold(0.0, f64::max);
    // One sample spacing for all runs: steps_per_cycle at the highest frequency.
    let dtau_min = if kmax > 0.0 { 2.0 * PI / kmax / o.steps_per_cycle as f64 } else { o.settle_tau.max(1.0) / 256.0 };
    let runs: Vec<(usize, usize, f64)> =
        (0..o.reduced_frequencies.len()).flat_map(|m| (0..n).flat_map(move |j| [(m, j, 1.0), (m, j, 2.0)])).collect();
    let results: Vec<(Vec<c64>, c64, Vec<f64>)> = runs
        .par_iter()
        .map(|&(m, j, f)| {
            let k = o.reduced_frequencies[m];
            let amp = f * o.amplitudes[j];
            // Whole cycles: the settling part rounded up to cycles, then the averaged ones.
            let (dtau, settle_samples, avg_samples) = if k > 0.0 {
                let period = 2.0 * PI / k;
                let per = ((period / dtau_min).ceil() as usize).max(o.steps_per_cycle);
                let dtau = period / per as f64;
                (dtau, (o.settle_tau / period).ceil() as usize * per, o.cycles * per)
            } else {
                let dtau = dtau_min;
                (dtau, (o.settle_tau / dtau).ceil() as usize, 2)
            };
            let samples = settle_samples + avg_samples + 1;
            let mut q = Mat::<f64>::zeros(n, samples);
            let mut qd = Mat::<f64>::zeros(n, samples);
            let mut qdd = Mat::<f64>::zeros(n, samples);
            for t in 0..samples {
                let tau = t as f64 * dtau;
                if k > 0.0 {
                    q[(j, t)] = amp * (k * tau).sin();
                    qd[(j, t)] = amp * k * (k * tau).cos();
                    qdd[(j, t)] = -amp * k * k * (k * tau).sin();
                } else {
                    q[(j, t)] = amp;
                }
            }
            let motion = PrescribedMotion { dtau, q, q_dot: qd, q_ddot: qdd };
            let r = model.respond(&motion)?;
            if r.nrows() != n || r.ncols() != samples {
                return Err(IdentificationError::Invalid(format!(
                    "the model returned {}×{} forces for {n}×{samples}",
                    r.nrows(),
                    r.ncols()
                )));
            }
            // Fourier coefficients over the averaged cycles (periodic trapezoid = plain sum).
            let coef = |f: &dyn Fn(usize) -> f64| -> c64 {
                if k == 0.0 {
                    return c64::new(f(samples - 1), 0.0);
                }
                let mut acc = c64::new(0.0, 0.0);
                for t in settle_samples..settle_samples + avg_samples {
                    acc += c64::cis(-k * t as f64 * dtau) * f(t);
                }
                acc * (2.0 / avg_samples as f64)
            };
            let qhat = coef(&|t| motion.q[(j, t)]);
            let qs: Vec<c64> = (0..n).map(|i| coef(&|t| r[(i, t)])).collect();
            // The steady part of the record, for the linearity check.
            let steady: Vec<f64> =
                (0..n).flat_map(|i| (settle_samples..samples).map(move |t| (i, t))).map(|(i, t)| r[(i, t)]).collect();
            Ok((qs, qhat, steady))
        })
        .collect::<Result<_, IdentificationError>>()?;
    let nk = o.reduced_frequencies.len();
    let mut matrices = vec![Mat::<c64>::zeros(n, n); nk];
    let mut linearity = Vec::with_capacity(n);
    for j in 0..n {
        let mut ratios = Vec::new();
        for (m, matrix) in matrices.iter_mut().enumerate() {
            let idx = 2 * (m * n + j);
            let (qs, qhat, ra) = &results[idx];
            let (_, _, r2) = &results[idx + 1];
            for i in 0..n {
                matrix[(i, j)] = qs[i] / *qhat;
            }
            let peak = r2.iter().map(|b| b.abs()).fold(0.0, f64::max);
            ratios.extend(ra.iter().zip(r2).filter(|(_, b)| b.abs() > 1e-3 * peak && peak > 0.0).map(|(a, b)| a / b));
        }
        let count = ratios.len().max(1) as f64;
        let mean = ratios.iter().sum::<f64>() / count;
        let variance = ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / count;
        linearity.push(LinearityCheck { mean, variance });
    }
    let table = GafTable {
        description: format!("identified from harmonic responses of {}", model.name()),
        mach: 0.0,
        reference_length: model.reference_length(),
        coordinates,
        reduced_frequencies: o.reduced_frequencies.clone(),
        matrices,
    };
    Ok(Identification { table, linearity, dtau: dtau_min })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state_space::StateSpaceAero;
    use collar_aero::Theodorsen;
    use collar_core::aero::RationalGaf;
    use collar_core::linalg::RMat;

    /// R. T. Jones' two-lag approximation of the Wagner function, φ(s) = 1 − 0.165 e^{−0.0455 s} −
    /// 0.335 e^{−0.3 s} (s in semichords), i.e. C(p) = 1 − 0.165 p/(p + 0.0455) − 0.335 p/(p + 0.3),
    /// put into Theodorsen's pitch–plunge section (semichord = L_a): an exact rational GAF with two lags.
    fn jones_section() -> (Theodorsen, RationalGaf) {
        let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
        // section_matrix(p, c) = S0(p) + c (K1 + K2 p), S0 quadratic in p: recover the coefficients.
        let s = |p: f64, c: f64| collar_core::linalg::split(&t.section_matrix(c64::new(p, 0.0), c64::new(c, 0.0))).0;
        let comb = |f: &dyn Fn(usize, usize) -> f64| Mat::from_fn(2, 2, f);
        let (s0m, s00, s0p) = (s(-1.0, 0.0), s(0.0, 0.0), s(1.0, 0.0));
        let (s1m, s10, s1p) = (s(-1.0, 1.0), s(0.0, 1.0), s(1.0, 1.0));
        let k1 = comb(&|i, j| s10[(i, j)] - s00[(i, j)]);
        let k2 = comb(&|i, j| 0.5 * ((s1p[(i, j)] - s0p[(i, j)]) - (s1m[(i, j)] - s0m[(i, j)])));
        let c1 = comb(&|i, j| 0.5 * (s0p[(i, j)] - s0m[(i, j)]));
        let c2 = comb(&|i, j| 0.5 * (s0p[(i, j)] + s0m[(i, j)]) - s00[(i, j)]);
        let jones = [(0.165, 0.0455), (0.335, 0.3)];
        let sum_a: f64 = jones.iter().map(|(a, _)| a).sum();
        let gaf = RationalGaf {
            a0: comb(&|i, j| s00[(i, j)] + k1[(i, j)]),
            a1: comb(&|i, j| c1[(i, j)] + (1.0 - sum_a) * k2[(i, j)]),
            a2: c2,
            lags: jones.iter().map(|&(a, b)| (b, comb(&|i, j| -a * (k1[(i, j)] - b * k2[(i, j)])))).collect(),
        };
        (t, gaf)
    }

    fn jones_c(k: f64) -> c64 {
        let p = c64::new(0.0, k);
        c64::new(1.0, 0.0) - 0.165 * p / (p + 0.0455) - 0.335 * p / (p + 0.3)
    }

    #[test]
    fn jones_fixture_is_theodorsen_with_jones_lift_deficiency() {
        let (t, gaf) = jones_section();
        for k in [0.0, 0.1, 0.8, 2.0] {
            let d = &gaf.eval(c64::new(0.0, k)) - &t.section_matrix(c64::new(0.0, k), jones_c(k));
            assert!(collar_core::linalg::max_abs_c(&d) < 1e-12);
        }
    }

    /// Issue 8's acceptance: the Wagner/Jones pitch–plunge section through the pipeline returns its
    /// exact H(k) within 1e-3 relative over k ∈ [0, k_max], and the linearity check reports ½.
    #[test]
    fn blended_step_identification_recovers_the_jones_section_exactly() {
        let (t, gaf) = jones_section();
        let model = StateSpaceAero::from_rational(&gaf, t.semichord).unwrap();
        let k_max = 1.5;
        let amps = vec![
            amplitude_from_surface_speed(1.0, t.semichord, k_max, 1f64.to_radians().tan()),
            amplitude_from_surface_speed(t.semichord * 1.2, t.semichord, k_max, 1f64.to_radians().tan()),
        ];
        let opts = IdentificationOptions::new(k_max, 30, 500.0, amps);
        let id = identify(&model, vec!["h".into(), "alpha".into()], &opts).unwrap();
        let mut worst = 0.0_f64;
        for (m, &k) in id.table.reduced_frequencies.iter().enumerate() {
            let exact = gaf.eval(c64::new(0.0, k));
            let scale = collar_core::linalg::max_abs_c(&exact);
            let d = &id.table.matrices[m] - &exact;
            worst = worst.max(collar_core::linalg::max_abs_c(&d) / scale);
            for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                let e = exact[(i, j)];
                if e.norm() > 1e-3 * scale {
                    assert!((id.table.matrices[m][(i, j)] - e).norm() < 1e-3 * e.norm(), "k = {k}, ({i},{j})");
                }
            }
        }
        eprintln!("worst relative error {worst:.3e}, dtau {}", id.dtau);
        assert!(worst < 1e-3);
        for l in &id.linearity {
            assert!((l.mean - 0.5).abs() < 1e-12 && l.variance < 1e-20, "{l:?}");
        }
    }

    /// Harmonic excitation recovers the same exact H(k) of the Jones section (1e-3), and the
    /// linearity check reports ½.
    #[test]
    fn harmonic_identification_recovers_the_jones_section() {
        let (t, gaf) = jones_section();
        let model = StateSpaceAero::from_rational(&gaf, t.semichord).unwrap();
        let ks = vec![0.0, 0.05, 0.2, 0.5, 1.0, 1.5];
        let opts = HarmonicOptions::new(ks.clone(), vec![0.01, 0.01], 250.0);
        let id = identify_harmonic(&model, vec!["h".into(), "alpha".into()], &opts).unwrap();
        let mut worst = 0.0_f64;
        for (m, &k) in ks.iter().enumerate() {
            let exact = gaf.eval(c64::new(0.0, k));
            let scale = collar_core::linalg::max_abs_c(&exact);
            worst = worst.max(collar_core::linalg::max_abs_c(&(&id.table.matrices[m] - &exact)) / scale);
        }
        eprintln!("harmonic: worst relative error {worst:.3e}");
        assert!(worst < 1e-3, "{worst}");
        for l in &id.linearity {
            assert!((l.mean - 0.5).abs() < 1e-12 && l.variance < 1e-20, "{l:?}");
        }
        let e = identify_harmonic(&model, vec!["h".into()], &opts).unwrap_err();
        assert!(e.to_string().contains("coordinate names"), "{e}");
        let mut bad = opts.clone();
        bad.reduced_frequencies = vec![-0.1];
        assert!(identify_harmonic(&model, vec!["h".into(), "alpha".into()], &bad).is_err());
    }

    /// A model whose force grows without bound is rejected.
    struct Growing;
    impl TimeDomainAero for Growing {
        fn name(&self) -> String {
            "growing".into()
        }
        fn size(&self) -> usize {
            1
        }
        fn reference_length(&self) -> f64 {
            1.0
        }
        fn respond(&self, m: &PrescribedMotion) -> Result<RMat, AeroError> {
            Ok(Mat::from_fn(1, m.samples(), |_, t| m.q[(0, t)] * (0.05 * t as f64 * m.dtau).exp()))
        }
    }

    #[test]
    fn an_unstable_model_is_rejected() {
        let opts = IdentificationOptions::new(1.0, 10, 100.0, vec![0.01]);
        let e = identify(&Growing, vec!["q".into()], &opts).unwrap_err();
        assert!(matches!(e, IdentificationError::NotSettled { coordinate: 0, .. }), "{e}");
        assert!(e.to_string().contains("unstable"));
        // An unstable state-space model cannot even be built.
        let (_, mut gaf) = jones_section();
        gaf.lags[1].0 = -0.3;
        assert!(StateSpaceAero::from_rational(&gaf, 0.5).is_err());
        // Bad options.
        let opts = IdentificationOptions::new(1.0, 10, 100.0, vec![0.0]);
        assert!(matches!(identify(&Growing, vec!["q".into()], &opts), Err(IdentificationError::Invalid(_))));
    }
}
