//! Minimum-state rational function approximation (Karpel, J. Aircraft 19(3), 1982):
//!
//! ```text
//! H(p) ≈ A0 + A1 p + A2 p² + D (pI − R)⁻¹ E p,     R = diag(r_1 … r_m),  r_l < 0 given,
//! ```
//!
//! with `D` (n×m) and `E` (m×n): `m` aerodynamic states in all, against `n·m` for Roger's form with
//! `m` lags. On the imaginary axis `(ikI − R)⁻¹ ik = diag(w_l(k))`, `w_l = ik/(ik − r_l)`, and the
//! lag term of entry (i, j) is `Σ_l D_il w_l(k) E_lj`: bilinear in (D, E). The fit alternates two
//! linear least-squares problems (Karpel's iteration): with D fixed, every column j of (A1, A2, E) is
//! linear; with E fixed, every row i of (A1, A2, D). Each half-step solves its problem exactly, so the
//! weighted residual never increases; the iteration stops when it changes by less than `tolerance`
//! relative. Each entry is weighted by `1/max_k |H_ij|`, so the fit minimises relative errors as the
//! [`FitReport`] measures them. After each step the columns of D are scaled to unit length (the
//! factorisation is defined up to `D S, S⁻¹ E`). By default the fit is exact at k = 0
//! (`A0 = Re H(0)`), as for Roger's fit, and optionally at one more k_c (`exact_at_k`): each
//! half-step is then a least-squares problem with 2 linear constraints per line entry (Re and Im
//! at k_c), solved in the constraints' null space, and the previous iterate stays feasible, so the
//! residual still never increases. [`minimum_state_optimized`] moves the poles (Nelder–Mead on
//! log(−r), neighbours kept 20 % apart) to minimise the largest per-entry error.
//! [`MinimumStateGaf::state_space`] gives the model
//! `x' = R x + E q'`, `Q/q∞ = D x + A0 q + A1 q' + A2 q''`.

use crate::rfa::{FitReport, RfaError, fit_report};
use crate::state_space::{StateSpaceAero, StateSpaceError};
use collar_aero::GafTable;
use collar_core::linalg::{CMat, RMat};
use faer::linalg::solvers::SolveLstsq;
use faer::{Mat, c64};

/// Options of the minimum-state fit.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MinimumStateOptions {
    /// The diagonal of R: lag roots r_l < 0 (reduced-frequency units), one per aerodynamic state.
    pub poles: Vec<f64>,
    /// Make the fit exact at k = 0 (the table must contain k = 0).
    pub exact_at_zero: bool,
    /// Most alternating iterations.
    pub max_iterations: usize,
    /// Stop when the weighted residual changes by less than this, relative.
    pub tolerance: f64,
    /// Make the fit exact at this reduced frequency k_c > 0 too (as [`crate::rfa::RogerOptions::exact_at_k`]).
    pub exact_at_k: Option<f64>,
}

impl MinimumStateOptions {
    /// Options with the given poles (exact at k = 0, at most 500 iterations, tolerance 1e-10).
    pub fn with_poles(poles: Vec<f64>) -> Self {
        Self { poles, exact_at_zero: true, max_iterations: 500, tolerance: 1e-10, exact_at_k: None }
    }
}

/// Poles spread over the table for a minimum-state fit with m states: the negatives of
/// [`crate::rfa::default_lags`].
pub fn default_poles(k_max: f64, m: usize) -> Vec<f64> {
    crate::rfa::default_lags(k_max, m).iter().map(|b| -b).collect()
}

/// A minimum-state rational GAF.
#[derive(Debug, Clone)]
pub struct MinimumStateGaf {
    /// Stiffness-like term A0.
    pub a0: RMat,
    /// Damping-like term A1.
    pub a1: RMat,
    /// Inertia-like term A2.
    pub a2: RMat,
    /// The diagonal of R (all < 0).
    pub poles: Vec<f64>,
    /// D (n×m).
    pub d: RMat,
    /// E (m×n).
    pub e: RMat,
}

impl MinimumStateGaf {
    /// Number of generalized coordinates.
    pub fn size(&self) -> usize {
        self.a0.nrows()
    }

    /// Evaluate H(p) exactly.
    pub fn eval(&self, p: c64) -> CMat {
        let n = self.size();
        Mat::from_fn(n, n, |i, j| {
            let lag: c64 =
                self.poles.iter().enumerate().map(|(l, &r)| p / (p - r) * (self.d[(i, l)] * self.e[(l, j)])).sum();
            c64::from(self.a0[(i, j)]) + p * self.a1[(i, j)] + p * p * self.a2[(i, j)] + lag
        })
    }

    /// The same function in Roger's form: `D (pI − R)⁻¹ E p = Σ_l d_l e_lᵀ p/(p − r_l)`, lag root
    /// β_l = −r_l with the rank-one matrix `d_l e_lᵀ` (for solvers that take a [`RationalGaf`];
    /// its realization has n states per pole where [`Self::state_space`] has one).
    pub fn to_rational(&self) -> collar_core::aero::RationalGaf {
        let n = self.size();
        collar_core::aero::RationalGaf {
            a0: self.a0.clone(),
            a1: self.a1.clone(),
            a2: self.a2.clone(),
            lags: (0..self.poles.len())
                .map(|l| (-self.poles[l], Mat::from_fn(n, n, |i, j| self.d[(i, l)] * self.e[(l, j)])))
                .collect(),
        }
    }

    /// The state-space aerodynamic model: A = R, B = [0 E 0], C = D, D0..D2 = A0..A2.
    pub fn state_space(&self, reference_length: f64) -> Result<StateSpaceAero, StateSpaceError> {
        let (n, m) = (self.size(), self.poles.len());
        let a = Mat::from_fn(m, m, |i, j| if i == j { self.poles[i] } else { 0.0 });
        let b = Mat::from_fn(m, 3 * n, |l, j| if (n..2 * n).contains(&j) { self.e[(l, j - n)] } else { 0.0 });
        StateSpaceAero::new(a, b, self.d.clone(), [self.a0.clone(), self.a1.clone(), self.a2.clone()], reference_length)
    }
}

/// The result of a minimum-state fit: the GAF, its report and the iterations used.
#[derive(Debug, Clone)]
pub struct MinimumStateFit {
    /// The fitted GAF.
    pub gaf: MinimumStateGaf,
    /// Fitting errors (the `lags` field holds the poles r_l).
    pub report: FitReport,
    /// Alternating iterations performed.
    pub iterations: usize,
}

/// One half-step: for a fixed "other" index (column j when D is fixed, row i when E is fixed) solve
/// the weighted least-squares problem for (A0?, A1, A2) along that line and the m lag coefficients.
/// `target(t, o)` is H at frequency t on line entry o, `coupling(l, o)` the fixed factor, `weight(o)`
/// the entry weight; returns (a0, a1, a2) per line entry and the m coefficients.
#[allow(clippy::type_complexity)]
#[allow(clippy::too_many_arguments)]
fn solve_line(
    ks: &[f64],
    n: usize,
    poles: &[f64],
    a0_fixed: Option<&dyn Fn(usize) -> f64>,
    target: &dyn Fn(usize, usize) -> c64,
    coupling: &dyn Fn(usize, usize) -> f64,
    weight: &dyn Fn(usize) -> f64,
    constraint: Option<(f64, &dyn Fn(usize) -> c64)>,
) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
    let m = poles.len();
    let poly = if a0_fixed.is_some() { 2 } else { 3 };
    let cols = poly * n + m;
    let rows = 2 * ks.len() * n;
    let mut a = Mat::<f64>::zeros(rows, cols);
    let mut rhs = Mat::<f64>::zeros(rows, 1);
    for (t, &k) in ks.iter().enumerate() {
        let ik = c64::new(0.0, k);
        let w: Vec<c64> = poles.iter().map(|&r| ik / (ik - r)).collect();
        for o in 0..n {
            let wt = weight(o);
            let mut h = target(t, o);
            if let Some(f) = a0_fixed {
                h -= f(o);
            }
            for part in 0..2 {
                let r = 2 * (t * n + o) + part;
                let re = part == 0;
                let pick = |z: c64| if re { z.re } else { z.im };
                let mut c = 0;
                if a0_fixed.is_none() {
                    a[(r, o)] = wt * f64::from(u8::from(re));
                    c = n;
                }
                a[(r, c + o)] = wt * pick(ik);
                a[(r, c + n + o)] = wt * pick(ik * ik);
                for l in 0..m {
                    a[(r, poly * n + l)] = wt * pick(w[l] * coupling(l, o));
                }
                rhs[(r, 0)] = wt * pick(h);
            }
        }
    }
    let x = match constraint {
        None => a.qr().solve_lstsq(&rhs),
        Some((k_c, value)) => {
            // Rows 2o (Re) and 2o + 1 (Im): the fit at k_c equals the table on line entry o.
            let ik = c64::new(0.0, k_c);
            let w: Vec<c64> = poles.iter().map(|&r| ik / (ik - r)).collect();
            let mut c = Mat::<f64>::zeros(2 * n, cols);
            let mut d = Mat::<f64>::zeros(2 * n, 1);
            for o in 0..n {
                let mut h = value(o);
                if let Some(f) = a0_fixed {
                    h -= f(o);
                }
                for part in 0..2 {
                    let r = 2 * o + part;
                    let pick = |z: c64| if part == 0 { z.re } else { z.im };
                    let mut col = 0;
                    if a0_fixed.is_none() {
                        c[(r, o)] = pick(c64::new(1.0, 0.0));
                        col = n;
                    }
                    c[(r, col + o)] = pick(ik);
                    c[(r, col + n + o)] = pick(ik * ik);
                    for l in 0..m {
                        c[(r, poly * n + l)] = pick(w[l] * coupling(l, o));
                    }
                    d[(r, 0)] = pick(h);
                }
            }
            crate::lstsq::constrained_lstsq(&a, &rhs, &c, &d)?
        }
    };
    let off = if a0_fixed.is_none() { n } else { 0 };
    let a0 = if a0_fixed.is_none() { (0..n).map(|o| x[(o, 0)]).collect() } else { Vec::new() };
    let a1 = (0..n).map(|o| x[(off + o, 0)]).collect();
    let a2 = (0..n).map(|o| x[(off + n + o, 0)]).collect();
    let lag = (0..m).map(|l| x[(poly * n + l, 0)]).collect();
    Some((a0, a1, a2, lag))
}

/// Fit the minimum-state form to a GAF table (see the module documentation).
pub fn minimum_state(table: &GafTable, options: &MinimumStateOptions) -> Result<MinimumStateFit, RfaError> {
    let bad = |s: String| Err(RfaError::Invalid(s));
    let poles = &options.poles;
    if poles.is_empty() {
        return bad("the minimum-state fit needs at least one pole".into());
    }
    if let Some(r) = poles.iter().find(|r| !(r.is_finite() && **r < 0.0)) {
        return bad(format!("pole r = {r} of R must be a finite number < 0 (a stable aerodynamic lag)"));
    }
    crate::rfa::check_distinct(poles, "the poles r of R")?;
    let ks = &table.reduced_frequencies;
    let n = table.coordinates.len();
    if table.matrices.len() != ks.len() || table.matrices.iter().any(|h| h.nrows() != n || h.ncols() != n) {
        return bad(format!(
            "the table must hold one {n}×{n} matrix per reduced frequency ({} frequencies, {} matrices)",
            ks.len(),
            table.matrices.len()
        ));
    }
    let m = poles.len();
    let zero = ks.iter().position(|&k| k == 0.0);
    if options.exact_at_zero && zero.is_none() {
        return bad("an exact fit at k = 0 needs k = 0 in the table".into());
    }
    let unknowns = if options.exact_at_zero { 2 * n + m } else { 3 * n + m };
    if 2 * ks.len() * n < unknowns {
        return bad(format!("{} frequencies are too few for {m} poles: add frequencies or drop poles", ks.len()));
    }
    let h_c = match options.exact_at_k {
        Some(k_c) => Some((k_c, crate::rfa::value_at(table, k_c)?)),
        None => None,
    };
    let infeasible = || {
        RfaError::Invalid(format!(
            "the minimum-state fit cannot be made exact at k = {}: the constraints are inconsistent",
            options.exact_at_k.unwrap_or(0.0)
        ))
    };
    let a0_exact = Mat::from_fn(n, n, |i, j| zero.map_or(0.0, |z| table.matrices[z][(i, j)].re));
    let weight = Mat::from_fn(n, n, |i, j| {
        let s = table.matrices.iter().map(|h| h[(i, j)].norm()).fold(0.0, f64::max);
        if s > 0.0 { 1.0 / s } else { 0.0 }
    });
    let (mut a0, mut a1, mut a2) = (a0_exact.clone(), Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n));
    let mut d = Mat::<f64>::from_fn(n, m, |_, _| 1.0);
    let mut e = Mat::<f64>::zeros(m, n);
    let residual = |a0: &RMat, a1: &RMat, a2: &RMat, d: &RMat, e: &RMat| -> f64 {
        let g = MinimumStateGaf {
            a0: a0.clone(),
            a1: a1.clone(),
            a2: a2.clone(),
            poles: poles.clone(),
            d: d.clone(),
            e: e.clone(),
        };
        let mut r = 0.0;
        for (t, &k) in ks.iter().enumerate() {
            let f = g.eval(c64::new(0.0, k));
            for i in 0..n {
                for j in 0..n {
                    r += (weight[(i, j)] * (f[(i, j)] - table.matrices[t][(i, j)]).norm()).powi(2);
                }
            }
        }
        r
    };
    let mut last = f64::INFINITY;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        iterations += 1;
        // D fixed: column j of (A0?, A1, A2) and E.
        for j in 0..n {
            let fixed = |i: usize| a0_exact[(i, j)];
            let at_c = |i: usize| h_c.as_ref().map_or(c64::new(0.0, 0.0), |(_, h)| h[(i, j)]);
            let (c0, c1, c2, ej) = solve_line(
                ks,
                n,
                poles,
                options.exact_at_zero.then_some(&fixed as &dyn Fn(usize) -> f64),
                &|t, i| table.matrices[t][(i, j)],
                &|l, i| d[(i, l)],
                &|i| weight[(i, j)],
                h_c.as_ref().map(|(k_c, _)| (*k_c, &at_c as &dyn Fn(usize) -> c64)),
            )
            .ok_or_else(infeasible)?;
            for i in 0..n {
                if !options.exact_at_zero {
                    a0[(i, j)] = c0[i];
                }
                a1[(i, j)] = c1[i];
                a2[(i, j)] = c2[i];
            }
            for l in 0..m {
                e[(l, j)] = ej[l];
            }
        }
        // E fixed: row i of (A0?, A1, A2) and D.
        for i in 0..n {
            let fixed = |j: usize| a0_exact[(i, j)];
            let at_c = |j: usize| h_c.as_ref().map_or(c64::new(0.0, 0.0), |(_, h)| h[(i, j)]);
            let (c0, c1, c2, di) = solve_line(
                ks,
                n,
                poles,
                options.exact_at_zero.then_some(&fixed as &dyn Fn(usize) -> f64),
                &|t, j| table.matrices[t][(i, j)],
                &|l, j| e[(l, j)],
                &|j| weight[(i, j)],
                h_c.as_ref().map(|(k_c, _)| (*k_c, &at_c as &dyn Fn(usize) -> c64)),
            )
            .ok_or_else(infeasible)?;
            for j in 0..n {
                if !options.exact_at_zero {
                    a0[(i, j)] = c0[j];
                }
                a1[(i, j)] = c1[j];
                a2[(i, j)] = c2[j];
            }
            for l in 0..m {
                d[(i, l)] = di[l];
            }
        }
        // Normalise the columns of D (D S, S⁻¹ E).
        for l in 0..m {
            let s = (0..n).map(|i| d[(i, l)].powi(2)).sum::<f64>().sqrt();
            if s > 0.0 {
                (0..n).for_each(|i| d[(i, l)] /= s);
                (0..n).for_each(|j| e[(l, j)] *= s);
            }
        }
        let r = residual(&a0, &a1, &a2, &d, &e);
        if !r.is_finite() {
            return bad("the alternating least-squares iteration diverged (poles too close together?)".into());
        }
        if (last - r).abs() <= options.tolerance * r.max(f64::MIN_POSITIVE) {
            break;
        }
        last = r;
    }
    let gaf = MinimumStateGaf { a0, a1, a2, poles: poles.clone(), d, e };
    let report = fit_report(table, poles.clone(), |p| gaf.eval(p))?;
    Ok(MinimumStateFit { gaf, report, iterations })
}

/// Poles that minimise the largest per-entry error of the minimum-state fit, found by Nelder–Mead
/// on log(−r) from `start` (e.g. [`default_poles`]); the poles stay negative by construction and
/// neighbours closer than 20 % are penalised (as in [`crate::rfa::roger_optimized`]). Each trial
/// fit runs at most 100 alternating iterations (tolerance 1e-8); the best poles are refitted with
/// `options`. Deterministic.
pub fn minimum_state_optimized(
    table: &GafTable,
    start: &[f64],
    options: &MinimumStateOptions,
    max_iterations: u64,
) -> Result<MinimumStateFit, RfaError> {
    use argmin::core::{CostFunction, Error, Executor};
    use argmin::solver::neldermead::NelderMead;
    struct Cost<'a> {
        table: &'a GafTable,
        options: MinimumStateOptions,
    }
    impl CostFunction for Cost<'_> {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
            let poles: Vec<f64> = p.iter().map(|x| -x.exp()).collect();
            let mut sorted = p.clone();
            sorted.sort_by(f64::total_cmp);
            let crowding: f64 = sorted.windows(2).map(|w| (1.2f64.ln() - (w[1] - w[0])).max(0.0)).sum();
            let err = minimum_state(self.table, &MinimumStateOptions { poles, ..self.options.clone() })
                .map_or(1e3, |f| f.report.worst_entry_error());
            Ok(err * (1.0 + 100.0 * crowding))
        }
    }
    if start.is_empty() || start.iter().any(|r| !(r.is_finite() && *r < 0.0)) {
        return Err(RfaError::Invalid("the starting poles must be finite and < 0".into()));
    }
    crate::rfa::check_distinct(start, "the starting poles")?;
    // Fail early on bad options (the optimiser would only see penalties).
    minimum_state(table, &MinimumStateOptions { poles: start.to_vec(), max_iterations: 1, ..options.clone() })?;
    let x0: Vec<f64> = start.iter().map(|r| (-r).ln()).collect();
    let mut simplex = vec![x0.clone()];
    for i in 0..x0.len() {
        let mut v = x0.clone();
        v[i] += 0.3;
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-8).map_err(|e| RfaError::Invalid(e.to_string()))?;
    let trial =
        MinimumStateOptions { max_iterations: options.max_iterations.min(100), tolerance: 1e-8, ..options.clone() };
    let res = Executor::new(Cost { table, options: trial }, solver)
        .configure(|s| s.max_iters(max_iterations))
        .run()
        .map_err(|e| RfaError::Invalid(format!("pole optimization failed: {e}")))?;
    let best = res.state().best_param.clone().unwrap_or(x0);
    let mut poles: Vec<f64> = best.iter().map(|x| -x.exp()).collect();
    poles.sort_by(|a, b| b.total_cmp(a));
    minimum_state(table, &MinimumStateOptions { poles, ..options.clone() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rfa::default_lags;
    use collar_aero::Theodorsen;
    use collar_core::aero::FrequencyDomainAero;

    fn theodorsen_table() -> GafTable {
        let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
        let ks: Vec<f64> = (0..=30).map(|i| 0.05 * i as f64).collect();
        GafTable::from_model(&t, 0.0, vec!["h".into(), "alpha".into()], &ks).unwrap()
    }

    /// A table that is itself of minimum-state form is reproduced.
    #[test]
    fn a_minimum_state_table_is_fitted_exactly() {
        let exact = MinimumStateGaf {
            a0: Mat::from_fn(2, 2, |i, j| 1.0 + i as f64 - 0.5 * j as f64),
            a1: Mat::from_fn(2, 2, |i, j| 0.3 * (i + j) as f64 - 0.1),
            a2: Mat::from_fn(2, 2, |i, j| if i == j { -0.2 } else { 0.05 }),
            poles: vec![-0.2, -0.7],
            d: Mat::from_fn(2, 2, |i, l| [[0.6, -0.8], [0.8, 0.6]][i][l]),
            e: Mat::from_fn(2, 2, |l, j| [[0.3, 0.1], [-0.2, 0.5]][l][j]),
        };
        let ks: Vec<f64> = (0..16).map(|i| 0.1 * i as f64).collect();
        let table = GafTable {
            description: String::new(),
            mach: 0.0,
            reference_length: 1.0,
            coordinates: vec!["a".into(), "b".into()],
            reduced_frequencies: ks.clone(),
            matrices: ks.iter().map(|&k| exact.eval(c64::new(0.0, k))).collect(),
        };
        let fit = minimum_state(&table, &MinimumStateOptions::with_poles(vec![-0.2, -0.7])).unwrap();
        assert!(fit.report.overall_error < 1e-6, "{} after {}", fit.report.overall_error, fit.iterations);
    }

    /// Theodorsen's section within 1 % with four aerodynamic states (lag roots from Roger's optimised
    /// fit): Roger's form needs eight states (n·m) for the same error, and with four states (two lags,
    /// optimised too) it is worse. The state-space model reproduces the fit.
    #[test]
    fn theodorsen_within_one_percent_with_fewer_states_than_roger() {
        let table = theodorsen_table();
        let (_, roger4) = crate::rfa::roger_optimized(&table, &default_lags(1.5, 4), true, 400).unwrap();
        let (_, roger2) = crate::rfa::roger_optimized(&table, &default_lags(1.5, 2), true, 400).unwrap();
        let poles: Vec<f64> = roger4.lags.iter().map(|b| -b).collect();
        let fit = minimum_state(&table, &MinimumStateOptions::with_poles(poles)).unwrap();
        let ss = fit.gaf.state_space(0.5).unwrap();
        eprintln!(
            "minimum state: {} states, {:.3e} ({} iterations); Roger: 8 states {:.3e}, 4 states {:.3e}",
            ss.states(),
            fit.report.overall_error,
            fit.iterations,
            roger4.overall_error,
            roger2.overall_error
        );
        assert!(fit.report.overall_error <= roger4.overall_error * (1.0 + 1e-6));
        assert!(fit.report.overall_error < roger2.overall_error);
        assert_eq!(ss.states(), 4);
        assert!(fit.report.overall_error < 0.01, "{}", fit.report.overall_error);
        // Exact at k = 0, and the state-space model reproduces the fitted GAF at the table points.
        let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
        let d0 = &fit.gaf.eval(c64::new(0.0, 0.0)) - &t.gaf(0.0).unwrap();
        assert!(collar_core::linalg::max_abs_c(&d0) < 1e-12);
        for &k in &table.reduced_frequencies {
            let d = &ss.gaf(k).unwrap() - &fit.gaf.eval(c64::new(0.0, k));
            assert!(collar_core::linalg::max_abs_c(&d) < 1e-12);
        }
    }

    #[test]
    fn bad_input_is_rejected_with_a_clear_error() {
        let table = theodorsen_table();
        let e = minimum_state(&table, &MinimumStateOptions::with_poles(vec![-0.1, 0.3])).unwrap_err();
        assert!(e.to_string().contains("must be a finite number < 0"), "{e}");
        assert!(minimum_state(&table, &MinimumStateOptions::with_poles(vec![])).is_err());
        let mut wrong = table.clone();
        wrong.coordinates.push("extra".into());
        let e = minimum_state(&wrong, &MinimumStateOptions::with_poles(vec![-0.1])).unwrap_err();
        assert!(e.to_string().contains("3×3"), "{e}");
        let mut no_zero = table;
        no_zero.reduced_frequencies[0] = 0.01;
        assert!(minimum_state(&no_zero, &MinimumStateOptions::with_poles(vec![-0.1])).is_err());
    }

    /// Exact at k = 0 and at k_c to 1e-10 (of the table's largest entry), optimised poles keep
    /// the constraint; duplicated poles and a k_c outside the table are errors.
    #[test]
    fn minimum_state_exact_at_a_chosen_reduced_frequency() {
        let table = theodorsen_table();
        let scale = table.matrices.iter().map(collar_core::linalg::max_abs_c).fold(0.0, f64::max);
        let poles = default_poles(1.5, 4);
        for k_c in [table.reduced_frequencies[6], 0.37] {
            let options =
                MinimumStateOptions { exact_at_k: Some(k_c), ..MinimumStateOptions::with_poles(poles.clone()) };
            let fit = minimum_state(&table, &options).unwrap();
            let target = crate::rfa::value_at(&table, k_c).unwrap();
            let e_c = collar_core::linalg::max_abs_c(&(&fit.gaf.eval(c64::new(0.0, k_c)) - &target)) / scale;
            let e_0 = collar_core::linalg::max_abs_c(&(&fit.gaf.eval(c64::new(0.0, 0.0)) - &table.matrices[0])) / scale;
            eprintln!("k_c = {k_c}: at k_c {e_c:.1e}, at 0 {e_0:.1e}, overall {:.3e}", fit.report.overall_error);
            assert!(e_c < 1e-10 && e_0 < 1e-10, "{e_c} {e_0}");
            assert!(fit.report.overall_error < 0.03, "{}", fit.report.overall_error);
        }
        let options = MinimumStateOptions { exact_at_k: Some(0.3), ..MinimumStateOptions::with_poles(poles.clone()) };
        let fit = minimum_state_optimized(&table, &poles, &options, 60).unwrap();
        let target = crate::rfa::value_at(&table, 0.3).unwrap();
        let e_c = collar_core::linalg::max_abs_c(&(&fit.gaf.eval(c64::new(0.0, 0.3)) - &target)) / scale;
        assert!(e_c < 1e-10, "{e_c}");
        assert!(fit.gaf.poles.iter().all(|&r| r < 0.0));
        let e = minimum_state(&table, &MinimumStateOptions::with_poles(vec![-0.3, -0.1, -0.3])).unwrap_err();
        assert!(e.to_string().contains("distinct"), "{e}");
        let options = MinimumStateOptions { exact_at_k: Some(3.0), ..MinimumStateOptions::with_poles(poles) };
        assert!(minimum_state(&table, &options).unwrap_err().to_string().contains("exact_at_k"));
    }

    /// Optimised poles beat the default spread, and the Roger form of the fit is the same function.
    #[test]
    fn optimized_poles_improve_the_fit_and_the_roger_form_is_the_same_function() {
        let table = theodorsen_table();
        let start = default_poles(1.5, 3);
        let plain = minimum_state(&table, &MinimumStateOptions::with_poles(start.clone())).unwrap();
        let best = minimum_state_optimized(&table, &start, &MinimumStateOptions::with_poles(vec![]), 150).unwrap();
        eprintln!(
            "3 states: default {:.3e}, optimized {:.3e} {:?}",
            plain.report.overall_error, best.report.overall_error, best.gaf.poles
        );
        assert!(best.report.worst_entry_error() < plain.report.worst_entry_error());
        let r = best.gaf.to_rational();
        for p in [c64::new(0.0, 0.4), c64::new(-0.2, 1.1)] {
            assert!(collar_core::linalg::max_abs_c(&(&r.eval(p) - &best.gaf.eval(p))) < 1e-12);
        }
    }
}
