//! Roger's rational function approximation (Roger 1977) of tabulated GAF:
//!
//! ```text
//! H(p) ≈ A0 + A1 p + A2 p² + Σ_j A_{j} p / (p + β_j),     p = ik on the table
//! ```
//!
//! With the lag roots β_j > 0 given, every matrix entry is a linear least-squares problem in its
//! 3 + n_lag real coefficients: on the imaginary axis the real part is
//! `A0 − k² A2 + Σ A_j k² / (k² + β_j²)` and the imaginary part `k A1 + Σ A_j k β_j / (k² + β_j²)`.
//! All entries share the same design matrix, factored once (QR). By default the fit is exact at
//! k = 0 (A0 = Re H(0), the steady aerodynamic stiffness that decides divergence and trim), which
//! needs k = 0 in the table. Optionally it is exact at one more reduced frequency k_c as well
//! (`exact_at_k`, e.g. near the flutter frequency): two linear constraints per entry (Re and Im at
//! k_c), imposed by eliminating them in their null space, so they hold to round-off. The residual
//! is reported per entry and overall ([`FitReport`]).

use collar_aero::GafTable;
use collar_core::aero::RationalGaf;
use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use thiserror::Error;

/// Options of the fit.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RogerOptions {
    /// Lag roots β_j > 0 (reduced-frequency units); empty: [`default_lags`] with four roots.
    pub lags: Vec<f64>,
    /// Make the fit exact at k = 0 (the table must contain k = 0).
    pub exact_at_zero: bool,
    /// Make the fit exact at this reduced frequency k_c > 0 too (within the tabulated range; the
    /// tabulated value there, or the table's natural cubic spline between tabulated points).
    pub exact_at_k: Option<f64>,
}

impl RogerOptions {
    /// Options with the given lag roots (exact at k = 0).
    pub fn with_lags(lags: Vec<f64>) -> Self {
        Self { lags, exact_at_zero: true, exact_at_k: None }
    }
}

impl Default for RogerOptions {
    fn default() -> Self {
        Self { lags: Vec::new(), exact_at_zero: true, exact_at_k: None }
    }
}

/// Roots that coincide (relative 1e-9) make the lag terms linearly dependent: an error naming them.
pub(crate) fn check_distinct(roots: &[f64], what: &str) -> Result<(), RfaError> {
    let mut sorted = roots.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.windows(2).find(|w| (w[1] - w[0]).abs() <= 1e-9 * w[0].abs().max(w[1].abs())) {
        Some(w) => Err(RfaError::Invalid(format!("{what} must be distinct: {} appears twice", w[0]))),
        None => Ok(()),
    }
}

/// The tabulated GAF at k_c for an exact-at-k constraint: the table's matrix where k_c is
/// tabulated, the natural cubic spline of the table between points; outside the range an error.
pub(crate) fn value_at(table: &GafTable, k_c: f64) -> Result<collar_core::linalg::CMat, RfaError> {
    use collar_core::aero::FrequencyDomainAero;
    let ks = &table.reduced_frequencies;
    let (lo, hi) = ks.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &k| (a.min(k), b.max(k)));
    if !(k_c.is_finite() && k_c > 0.0 && k_c >= lo && k_c <= hi) {
        return Err(RfaError::Invalid(format!(
            "exact_at_k = {k_c} must be > 0 and within the tabulated range [{lo}, {hi}] (k = 0 is exact_at_zero)"
        )));
    }
    if let Some(t) = ks.iter().position(|&k| (k - k_c).abs() <= 1e-12 * k_c) {
        return Ok(table.matrices[t].clone());
    }
    collar_aero::TabulatedAero::new(table.clone(), collar_aero::Interpolation::CubicSpline)
        .gaf(k_c)
        .map_err(|e| RfaError::Invalid(format!("exact_at_k = {k_c}: {e}")))
}

/// The lag roots spread over the tabulated range: β_j = 1.7 k_max (j / (n + 1))², j = 1 … n
/// (Tiffany & Adams, NASA TP-2776, 1988).
pub fn default_lags(k_max: f64, n: usize) -> Vec<f64> {
    (1..=n).map(|j| 1.7 * k_max * (j as f64 / (n as f64 + 1.0)).powi(2)).collect()
}

/// Lag roots that minimize the largest per-entry fitting error (each entry relative to its own
/// magnitude, so that small coupling terms count as much as large ones), found by Nelder–Mead on
/// log β starting from `start` (e.g. [`default_lags`]); returns the best fit. Deterministic.
pub fn roger_optimized(
    table: &GafTable,
    start: &[f64],
    exact_at_zero: bool,
    max_iterations: u64,
) -> Result<(RationalGaf, FitReport), RfaError> {
    roger_optimized_with(table, start, &RogerOptions { exact_at_zero, ..Default::default() }, max_iterations)
}

/// [`roger_optimized`] with the constraints of `options` (its `lags` are ignored: the roots start
/// at `start`).
pub fn roger_optimized_with(
    table: &GafTable,
    start: &[f64],
    options: &RogerOptions,
    max_iterations: u64,
) -> Result<(RationalGaf, FitReport), RfaError> {
    use argmin::core::{CostFunction, Error, Executor};
    use argmin::solver::neldermead::NelderMead;
    struct Cost<'a> {
        table: &'a GafTable,
        options: &'a RogerOptions,
    }
    impl CostFunction for Cost<'_> {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
            let lags: Vec<f64> = p.iter().map(|x| x.exp()).collect();
            // Nearly coincident roots give large, cancelling lag matrices (a fit that is good at the
            // table's frequencies and poor between them): keep neighbours 20 % apart.
            let mut sorted = p.clone();
            sorted.sort_by(f64::total_cmp);
            let crowding: f64 = sorted.windows(2).map(|w| (1.2f64.ln() - (w[1] - w[0])).max(0.0)).sum();
            // Coincident roots make the least-squares problem singular: penalize, do not fail.
            let err = roger(self.table, &RogerOptions { lags, ..self.options.clone() })
                .map_or(1e3, |(_, r)| r.worst_entry_error());
            Ok(err * (1.0 + 100.0 * crowding))
        }
    }
    if start.is_empty() || start.iter().any(|b| !(b.is_finite() && *b > 0.0)) {
        return Err(RfaError::Invalid("the starting lag roots must be finite and > 0".into()));
    }
    check_distinct(start, "the starting lag roots")?;
    if let Some(k_c) = options.exact_at_k {
        value_at(table, k_c)?;
    }
    let x0: Vec<f64> = start.iter().map(|b| b.ln()).collect();
    let mut simplex = vec![x0.clone()];
    for i in 0..x0.len() {
        let mut v = x0.clone();
        v[i] += 0.3;
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-8).map_err(|e| RfaError::Invalid(e.to_string()))?;
    let res = Executor::new(Cost { table, options }, solver)
        .configure(|s| s.max_iters(max_iterations))
        .run()
        .map_err(|e| RfaError::Invalid(format!("lag optimization failed: {e}")))?;
    let best = res.state().best_param.clone().unwrap_or(x0);
    let mut lags: Vec<f64> = best.iter().map(|x| x.exp()).collect();
    lags.sort_by(f64::total_cmp);
    roger(table, &RogerOptions { lags, ..options.clone() })
}

/// How well the fit reproduces the table.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// The lag roots used.
    pub lags: Vec<f64>,
    /// Per entry (i, j): max over k of |H_fit − H| divided by max over k of |H_ij| (0 for a zero entry).
    pub entry_error: Mat<f64>,
    /// Overall: max over entries and k of |H_fit − H| divided by max over entries and k of |H|.
    pub overall_error: f64,
}

impl FitReport {
    /// The largest per-entry relative error.
    pub fn worst_entry_error(&self) -> f64 {
        let e = &self.entry_error;
        (0..e.ncols()).flat_map(|j| (0..e.nrows()).map(move |i| (i, j))).map(|(i, j)| e[(i, j)]).fold(0.0, f64::max)
    }
}

/// Why a fit failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum RfaError {
    /// Bad options or table.
    #[error("rational function approximation: {0}")]
    Invalid(String),
}

/// Fit Roger's form to a GAF table.
pub fn roger(table: &GafTable, options: &RogerOptions) -> Result<(RationalGaf, FitReport), RfaError> {
    let ks = &table.reduced_frequencies;
    let k_max = ks.iter().copied().fold(0.0, f64::max);
    let lags = if options.lags.is_empty() { default_lags(k_max.max(1e-3), 4) } else { options.lags.clone() };
    let exact_at = match options.exact_at_k {
        Some(k_c) => Some((k_c, value_at(table, k_c)?)),
        None => None,
    };
    let fit = roger_matrices_constrained(ks, &table.matrices, &lags, options.exact_at_zero, true, exact_at.as_ref())?;
    let gaf = RationalGaf { a0: fit.a0, a1: fit.a1, a2: fit.a2, lags: fit.lags };
    let report = fit_report(table, lags, |p| gaf.eval(p))?;
    Ok((gaf, report))
}

/// Roger's form of a rectangular matrix function (rows × columns), e.g. the gust column of a GAF
/// table or the aerodynamic loads at monitoring stations per mode:
/// `A0 + A1 p + A2 p² + Σ_j A_j p / (p + β_j)`.
#[derive(Debug, Clone, PartialEq)]
pub struct RogerMatrix {
    /// A0.
    pub a0: Mat<f64>,
    /// A1 (zero for a lag-only fit).
    pub a1: Mat<f64>,
    /// A2 (zero for a lag-only fit).
    pub a2: Mat<f64>,
    /// (β_j, A_j).
    pub lags: Vec<(f64, Mat<f64>)>,
}

impl RogerMatrix {
    /// The fitted function at p.
    pub fn eval(&self, p: faer::c64) -> collar_core::linalg::CMat {
        Mat::from_fn(self.a0.nrows(), self.a0.ncols(), |i, j| {
            let mut h = faer::c64::new(self.a0[(i, j)], 0.0) + p * self.a1[(i, j)] + p * p * self.a2[(i, j)];
            for (b, a) in &self.lags {
                h += p / (p + *b) * a[(i, j)];
            }
            h
        })
    }

    /// Per entry: max over `ks` of |fit − table| / max over `ks` of |table| (0 for a zero entry).
    pub fn entry_error(&self, ks: &[f64], matrices: &[collar_core::linalg::CMat]) -> Mat<f64> {
        let fits: Vec<_> = ks.iter().map(|&k| self.eval(faer::c64::new(0.0, k))).collect();
        Mat::from_fn(self.a0.nrows(), self.a0.ncols(), |i, j| {
            let e = fits.iter().zip(matrices).map(|(f, h)| (f[(i, j)] - h[(i, j)]).norm()).fold(0.0, f64::max);
            let s = matrices.iter().map(|h| h[(i, j)].norm()).fold(0.0, f64::max);
            if s > 0.0 { e / s } else { 0.0 }
        })
    }
}

/// Fit Roger's form with the lag roots `lags` to tabulated rectangular matrices `matrices[t]` at
/// reduced frequencies `ks[t]`, entry by entry (one QR of the shared design matrix). With
/// `exact_at_zero` A0 = Re H(0) (k = 0 must be tabulated). `quadratic = false` leaves out A1 and
/// A2: a lag-only fit `A0 + Σ A_j p/(p + β_j)`, the form of Küssner's indicial gust function
/// (ψ(s) = 1 − Σ c_j e^{−β_j s}), which needs no derivative of the input.
pub fn roger_matrices(
    ks: &[f64],
    matrices: &[collar_core::linalg::CMat],
    lags: &[f64],
    exact_at_zero: bool,
    quadratic: bool,
) -> Result<RogerMatrix, RfaError> {
    roger_matrices_constrained(ks, matrices, lags, exact_at_zero, quadratic, None)
}

/// [`roger_matrices`], optionally exact at one more reduced frequency: `exact_at = (k_c, H(k_c))`
/// (two linear constraints per entry, eliminated in their null space).
pub fn roger_matrices_constrained(
    ks: &[f64],
    matrices: &[collar_core::linalg::CMat],
    lags: &[f64],
    exact_at_zero: bool,
    quadratic: bool,
    exact_at: Option<&(f64, collar_core::linalg::CMat)>,
) -> Result<RogerMatrix, RfaError> {
    if let Some(b) = lags.iter().find(|b| !(b.is_finite() && **b > 0.0)) {
        return Err(RfaError::Invalid(format!("lag root β = {b} must be a finite number > 0")));
    }
    check_distinct(lags, "the lag roots β")?;
    if matrices.len() != ks.len() || matrices.is_empty() {
        return Err(RfaError::Invalid(format!("{} matrices for {} reduced frequencies", matrices.len(), ks.len())));
    }
    let (nr, nc) = (matrices[0].nrows(), matrices[0].ncols());
    if matrices.iter().any(|m| m.shape() != (nr, nc)) {
        return Err(RfaError::Invalid("the tabulated matrices differ in shape".into()));
    }
    let nl = lags.len();
    let unknowns = 3 + nl;
    let zero = ks.iter().position(|&k| k == 0.0);
    if exact_at_zero && zero.is_none() {
        return Err(RfaError::Invalid("an exact fit at k = 0 needs k = 0 in the table".into()));
    }
    let fixed_a0 = exact_at_zero;
    let cols: Vec<usize> =
        (0..unknowns).filter(|&c| !(fixed_a0 && c == 0) && (quadratic || !(c == 1 || c == 2))).collect();
    let rows = 2 * ks.len();
    if rows < cols.len() {
        return Err(RfaError::Invalid(format!(
            "{} tabulated frequencies give {rows} equations for {} unknowns per entry: add frequencies or drop lags",
            ks.len(),
            cols.len()
        )));
    }
    // Design matrix row r: real part at k (even r) or imaginary part (odd r); columns A0, A1, A2, lags.
    let basis = |r: usize, c: usize| -> f64 {
        let k = ks[r / 2];
        let re = r.is_multiple_of(2);
        match c {
            0 => f64::from(u8::from(re)),
            1 => {
                if re {
                    0.0
                } else {
                    k
                }
            }
            2 => {
                if re {
                    -k * k
                } else {
                    0.0
                }
            }
            l => {
                let b = lags[l - 3];
                let d = k * k + b * b;
                if re { k * k / d } else { k * b / d }
            }
        }
    };
    let design = Mat::from_fn(rows, cols.len(), |r, c| basis(r, cols[c]));
    let value = |r: usize, i: usize, j: usize| {
        let h = matrices[r / 2][(i, j)];
        if r.is_multiple_of(2) { h.re } else { h.im }
    };
    let a0 = Mat::from_fn(nr, nc, |i, j| match zero {
        Some(z) if fixed_a0 => matrices[z][(i, j)].re,
        _ => 0.0,
    });
    let rhs = Mat::from_fn(rows, nr * nc, |r, e| {
        let (i, j) = (e / nc, e % nc);
        value(r, i, j) - if fixed_a0 { a0[(i, j)] * basis(r, 0) } else { 0.0 }
    });
    let x = match exact_at {
        None => design.qr().solve_lstsq(&rhs),
        Some((k_c, h)) => {
            let k_c = *k_c;
            // The design rows at k_c: Re (row 0) and Im (row 1), evaluated like the table's rows.
            let at = |part: usize, c: usize| -> f64 {
                let (re, im) = basis_at(k_c, lags, c);
                if part == 0 { re } else { im }
            };
            let c = Mat::from_fn(2, cols.len(), |r, c| at(r, cols[c]));
            let d = Mat::from_fn(2, nr * nc, |r, e| {
                let (i, j) = (e / nc, e % nc);
                let v = if r == 0 { h[(i, j)].re } else { h[(i, j)].im };
                v - if fixed_a0 { a0[(i, j)] * at(r, 0) } else { 0.0 }
            });
            crate::lstsq::constrained_lstsq(&design, &rhs, &c, &d).ok_or_else(|| {
                RfaError::Invalid(format!(
                    "the fit cannot be made exact at k = {k_c}: the constraints are inconsistent"
                ))
            })?
        }
    };
    let coeff = |e: usize, c: usize| -> f64 {
        match cols.iter().position(|&cc| cc == c) {
            Some(p) => x[(p, e)],
            None if c == 0 => a0[(e / nc, e % nc)],
            None => 0.0,
        }
    };
    let mat = |c: usize| Mat::from_fn(nr, nc, |i, j| coeff(i * nc + j, c));
    let fit =
        RogerMatrix { a0: mat(0), a1: mat(1), a2: mat(2), lags: (0..nl).map(|l| (lags[l], mat(3 + l))).collect() };
    if [&fit.a0, &fit.a1, &fit.a2]
        .into_iter()
        .chain(fit.lags.iter().map(|l| &l.1))
        .any(|m| (0..nr).any(|i| (0..nc).any(|j| !m[(i, j)].is_finite())))
    {
        return Err(RfaError::Invalid("the fit is not finite (lag roots too close together?)".into()));
    }
    Ok(fit)
}

/// (Re, Im) of basis function c (A0, A1, A2, lags…) of Roger's form at p = ik.
fn basis_at(k: f64, lags: &[f64], c: usize) -> (f64, f64) {
    match c {
        0 => (1.0, 0.0),
        1 => (0.0, k),
        2 => (-k * k, 0.0),
        l => {
            let b = lags[l - 3];
            let d = k * k + b * b;
            (k * k / d, k * b / d)
        }
    }
}

/// The fit report of an approximation `eval(p)` against the table (per entry and overall).
pub(crate) fn fit_report(
    table: &GafTable,
    lags: Vec<f64>,
    eval: impl Fn(faer::c64) -> collar_core::linalg::CMat,
) -> Result<FitReport, RfaError> {
    let n = table.coordinates.len();
    let fits: Vec<_> = table.reduced_frequencies.iter().map(|&k| eval(faer::c64::new(0.0, k))).collect();
    let mut entry_error = Mat::<f64>::zeros(n, n);
    let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
    for i in 0..n {
        for j in 0..n {
            let (mut e, mut s) = (0.0_f64, 0.0_f64);
            for (t, f) in fits.iter().enumerate() {
                let h = table.matrices[t][(i, j)];
                e = e.max((f[(i, j)] - h).norm());
                s = s.max(h.norm());
            }
            entry_error[(i, j)] = if s > 0.0 { e / s } else { 0.0 };
            worst = worst.max(e);
            scale = scale.max(s);
        }
    }
    if (0..n).any(|i| (0..n).any(|j| !entry_error[(i, j)].is_finite())) {
        return Err(RfaError::Invalid("the fit is not finite (lag roots too close together?)".into()));
    }
    let overall_error = if scale > 0.0 { worst / scale } else { 0.0 };
    Ok(FitReport { lags, entry_error, overall_error })
}

#[cfg(test)]
mod tests {
    use super::*;
    use collar_aero::Theodorsen;
    use collar_core::aero::FrequencyDomainAero;
    use faer::c64;

    /// A table that is itself a Roger function with the same lags is reproduced exactly.
    #[test]
    fn a_rational_table_is_fitted_exactly() {
        let lags = vec![0.2, 0.7];
        let exact = RationalGaf {
            a0: Mat::from_fn(2, 2, |i, j| 1.0 + i as f64 - 0.5 * j as f64),
            a1: Mat::from_fn(2, 2, |i, j| 0.3 * (i + j) as f64 - 0.1),
            a2: Mat::from_fn(2, 2, |i, j| if i == j { -0.2 } else { 0.05 }),
            lags: vec![
                (0.2, Mat::from_fn(2, 2, |i, j| 0.1 * (i as f64 - j as f64))),
                (0.7, Mat::from_fn(2, 2, |_, _| 0.4)),
            ],
        };
        let ks: Vec<f64> = (0..12).map(|i| 0.1 * i as f64).collect();
        let table = GafTable {
            description: String::new(),
            mach: 0.0,
            reference_length: 1.0,
            coordinates: vec!["a".into(), "b".into()],
            reduced_frequencies: ks.clone(),
            matrices: ks.iter().map(|&k| exact.eval(c64::new(0.0, k))).collect(),
        };
        let (fit, report) = roger(&table, &RogerOptions { lags, ..Default::default() }).unwrap();
        assert!(report.overall_error < 1e-12, "{}", report.overall_error);
        let p = c64::new(-0.3, 0.8);
        let d = &fit.eval(p) - &exact.eval(p);
        assert!(collar_core::linalg::max_abs_c(&d) < 1e-10, "the same function off the axis too");
    }

    /// Theodorsen's section GAF is fitted within 2 % with four lags over k ∈ [0, 1.5], better with six
    /// (its log singularity at k = 0 limits any rational fit there).
    #[test]
    fn theodorsen_is_fitted_closely_with_four_lags() {
        let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
        let ks: Vec<f64> = (0..=30).map(|i| 0.05 * i as f64).collect();
        let table = GafTable::from_model(&t, 0.0, vec!["h".into(), "alpha".into()], &ks).unwrap();
        let (fit, report) = roger(&table, &RogerOptions::default()).unwrap();
        assert!(report.overall_error < 0.02, "{}", report.overall_error);
        let six = RogerOptions { lags: default_lags(1.5, 6), ..Default::default() };
        let (_, report6) = roger(&table, &six).unwrap();
        assert!(report6.overall_error < report.overall_error, "{} vs {}", report6.overall_error, report.overall_error);
        // Exact at k = 0.
        let d = &fit.eval(c64::new(0.0, 0.0)) - &t.gaf(0.0).unwrap();
        assert!(collar_core::linalg::max_abs_c(&d) < 1e-12);
        assert!(roger(&table, &RogerOptions { lags: vec![-1.0], ..Default::default() }).is_err());
    }

    /// Optimized lag roots: Theodorsen with four lags within 1 % over k ∈ [0, 1.5] (issue 8's
    /// acceptance), better than the default spread.
    #[test]
    fn optimized_lags_fit_theodorsen_within_one_percent_with_four_lags() {
        let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
        let ks: Vec<f64> = (0..=30).map(|i| 0.05 * i as f64).collect();
        let table = GafTable::from_model(&t, 0.0, vec!["h".into(), "alpha".into()], &ks).unwrap();
        let start = default_lags(1.5, 4);
        let (_, default) = roger(&table, &RogerOptions::with_lags(start.clone())).unwrap();
        let (_, best) = roger_optimized(&table, &start, true, 400).unwrap();
        eprintln!(
            "default lags {:?}: {:.3e}; optimized {:?}: {:.3e}",
            default.lags, default.overall_error, best.lags, best.overall_error
        );
        assert!(best.overall_error < 0.01, "{}", best.overall_error);
        assert!(best.overall_error < default.overall_error);
    }

    /// Exact at k = 0 and at a chosen k_c (tabulated or between tabulated points) to 1e-10 of the
    /// table's largest entry; the price is a somewhat larger error elsewhere. Bad k_c and
    /// duplicated roots are clear errors.
    #[test]
    fn roger_exact_at_a_chosen_reduced_frequency() {
        let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
        let ks: Vec<f64> = (0..=30).map(|i| 0.05 * i as f64).collect();
        let table = GafTable::from_model(&t, 0.0, vec!["h".into(), "alpha".into()], &ks).unwrap();
        let scale = table.matrices.iter().map(collar_core::linalg::max_abs_c).fold(0.0, f64::max);
        let (_, free) = roger(&table, &RogerOptions::default()).unwrap();
        for k_c in [ks[6], 0.37] {
            let options = RogerOptions { exact_at_k: Some(k_c), ..Default::default() };
            let (fit, report) = roger(&table, &options).unwrap();
            let target = value_at(&table, k_c).unwrap();
            let e_c = collar_core::linalg::max_abs_c(&(&fit.eval(c64::new(0.0, k_c)) - &target)) / scale;
            let e_0 = collar_core::linalg::max_abs_c(&(&fit.eval(c64::new(0.0, 0.0)) - &table.matrices[0])) / scale;
            eprintln!(
                "k_c = {k_c}: error at k_c {e_c:.1e}, at 0 {e_0:.1e}; overall {:.3e} (free {:.3e})",
                report.overall_error, free.overall_error
            );
            assert!(e_c < 1e-10 && e_0 < 1e-10, "{e_c} {e_0}");
            assert!(report.overall_error < 0.03, "{}", report.overall_error);
        }
        // Optimised lags keep the constraint.
        let options = RogerOptions { exact_at_k: Some(0.3), ..Default::default() };
        let (fit, _) = roger_optimized_with(&table, &default_lags(1.5, 4), &options, 100).unwrap();
        let e_c = collar_core::linalg::max_abs_c(&(&fit.eval(c64::new(0.0, 0.3)) - &t.gaf(0.3).unwrap())) / scale;
        assert!(e_c < 1e-10, "{e_c}");
        for bad in [2.0, -0.1, 0.0] {
            let e = roger(&table, &RogerOptions { exact_at_k: Some(bad), ..Default::default() }).unwrap_err();
            assert!(e.to_string().contains("exact_at_k"), "{e}");
        }
        let e = roger(&table, &RogerOptions::with_lags(vec![0.2, 0.5, 0.2])).unwrap_err();
        assert!(e.to_string().contains("distinct"), "{e}");
    }

    /// A lag-only fit (Küssner's form, 1 − 0.5 p/(p + 0.13) − 0.5 p/(p + 1) as a transfer of the
    /// indicial function) of a rectangular 2 × 1 table is exact with the same roots, and has no
    /// A1, A2 terms.
    #[test]
    fn a_lag_only_column_is_fitted_exactly() {
        let f = |k: f64| {
            let p = c64::new(0.0, k);
            c64::new(1.0, 0.0) - 0.5 * p / (p + 0.13) - 0.5 * p / (p + 1.0)
        };
        let ks: Vec<f64> = (0..15).map(|i| 0.1 * i as f64).collect();
        let table: Vec<_> = ks.iter().map(|&k| Mat::from_fn(2, 1, |i, _| f(k) * (1.0 + i as f64))).collect();
        let fit = roger_matrices(&ks, &table, &[0.13, 1.0], true, false).unwrap();
        assert!(fit.a1.norm_max() == 0.0 && fit.a2.norm_max() == 0.0);
        assert!((fit.lags[0].1[(0, 0)] + 0.5).abs() < 1e-10 && (fit.lags[1].1[(1, 0)] + 1.0).abs() < 1e-10);
        assert!(fit.entry_error(&ks, &table).norm_max() < 1e-10);
        assert!(roger_matrices(&ks, &table[..3], &[0.13], true, false).is_err(), "one matrix per k");
    }
}
