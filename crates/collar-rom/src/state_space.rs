//! State-space aerodynamic models in reduced time `τ = t V / L_a`:
//!
//! ```text
//! x' = A x + B [q; q'; q''],      Q/q∞ = C x + D0 q + D1 q' + D2 q''
//! ```
//!
//! so that `H(p) = C (pI − A)⁻¹ B [I; pI; p²I] + D0 + p D1 + p² D2`. A Roger fit
//! ([`StateSpaceAero::from_rational`]) gives `A = diag(−β_j I)`, `B = [0 I 0]` per lag block and
//! `C = [A_lag,1 … A_lag,m]`; a minimum-state fit gives `A = R`, `B = [0 E 0]`, `C = D`.
//!
//! **Time stepping** ([`TimeDomainAero::respond`]) is exact for inputs that are linear between
//! samples (first-order hold). faer has no matrix exponential, so the step uses the eigen-decomposition
//! `A = V Λ V⁻¹`: in modal coordinates `z = V⁻¹ x` every equation is scalar,
//! `z_{n+1} = e^{λh} z_n + h φ₁(λh) g_n + h φ₂(λh) (g_{n+1} − g_n)`, `g = V⁻¹ B u`,
//! `φ₁(x) = (eˣ − 1)/x`, `φ₂(x) = (eˣ − 1 − x)/x²` (series near 0). The realizations of rational
//! approximations have a diagonal `A` with distinct lag roots, for which this is exact and perfectly
//! conditioned; a defective or badly conditioned eigenvector basis (condition number > 1e8) and an
//! unstable `A` (an eigenvalue with Re λ ≥ 0) are rejected with an error.

use collar_core::aero::{FrequencyDomainAero, PrescribedMotion, RationalGaf, TimeDomainAero};
use collar_core::error::AeroError;
use collar_core::linalg::{CMat, RMat};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use thiserror::Error;

/// Why a state-space model is rejected.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StateSpaceError {
    /// Matrix sizes do not match.
    #[error("state-space aerodynamic model: {0}")]
    Size(String),
    /// The aerodynamic state matrix has an eigenvalue with Re λ ≥ 0.
    #[error("state-space aerodynamic model is unstable: eigenvalue λ = {re} + {im}i of A has Re λ ≥ 0")]
    Unstable {
        /// Real part of the offending eigenvalue.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// The eigenvector basis of A is defective or badly conditioned.
    #[error("state-space aerodynamic model: A is not (well) diagonalizable, eigenvector condition number {0:.3e}")]
    NotDiagonalizable(f64),
}

/// A state-space aerodynamic model (see the module documentation).
#[derive(Debug, Clone)]
pub struct StateSpaceAero {
    a: RMat,
    b: RMat,
    c: RMat,
    d: [RMat; 3],
    reference_length: f64,
    // Eigen-decomposition of A: eigenvalues, V, V⁻¹.
    lambda: Vec<c64>,
    v: CMat,
    v_inv: CMat,
}

impl StateSpaceAero {
    /// A validated, stable model: `a` (s×s), `b` (s×3n), `c` (n×s), `d` = [D0, D1, D2] (n×n each).
    pub fn new(a: RMat, b: RMat, c: RMat, d: [RMat; 3], reference_length: f64) -> Result<Self, StateSpaceError> {
        let n = d[0].nrows();
        let s = a.nrows();
        if d.iter().any(|m| m.nrows() != n || m.ncols() != n) {
            return Err(StateSpaceError::Size("D0, D1, D2 must be square of the same size".into()));
        }
        if a.ncols() != s || b.nrows() != s || b.ncols() != 3 * n || c.nrows() != n || c.ncols() != s {
            return Err(StateSpaceError::Size(format!(
                "with {s} states and {n} coordinates A must be {s}×{s}, B {s}×{}, C {n}×{s}; got A {}×{}, B {}×{}, C {}×{}",
                3 * n,
                a.nrows(),
                a.ncols(),
                b.nrows(),
                b.ncols(),
                c.nrows(),
                c.ncols()
            )));
        }
        if !(reference_length.is_finite() && reference_length > 0.0) {
            return Err(StateSpaceError::Size(format!("reference length must be > 0, got {reference_length}")));
        }
        let (lambda, v, v_inv) = if s == 0 {
            (Vec::new(), Mat::zeros(0, 0), Mat::zeros(0, 0))
        } else {
            let evd = a.eigen().map_err(|e| StateSpaceError::Size(format!("eigenvalues of A failed: {e:?}")))?;
            let lambda: Vec<c64> = (0..s).map(|i| evd.S()[i]).collect();
            if let Some(l) = lambda.iter().find(|l| l.re.is_nan() || l.re >= 0.0) {
                return Err(StateSpaceError::Unstable { re: l.re, im: l.im });
            }
            let v = evd.U().to_owned();
            let sv = v.singular_values().map_err(|e| StateSpaceError::Size(format!("SVD failed: {e:?}")))?;
            let cond = sv.first().copied().unwrap_or(0.0) / sv.last().copied().unwrap_or(0.0);
            if cond.is_nan() || cond >= 1e8 {
                return Err(StateSpaceError::NotDiagonalizable(cond));
            }
            let v_inv = v.partial_piv_lu().solve(Mat::<c64>::identity(s, s));
            (lambda, v, v_inv)
        };
        Ok(Self { a, b, c, d, reference_length, lambda, v, v_inv })
    }

    /// The realization of a rational GAF in Roger's form (n states per lag).
    pub fn from_rational(gaf: &RationalGaf, reference_length: f64) -> Result<Self, StateSpaceError> {
        let n = gaf.size();
        let m = gaf.lags.len();
        let s = n * m;
        let a = Mat::from_fn(s, s, |i, j| if i == j { -gaf.lags[i / n].0 } else { 0.0 });
        let b = Mat::from_fn(s, 3 * n, |i, j| if j == n + i % n { 1.0 } else { 0.0 });
        let c = Mat::from_fn(n, s, |i, j| gaf.lags[j / n].1[(i, j % n)]);
        Self::new(a, b, c, [gaf.a0.clone(), gaf.a1.clone(), gaf.a2.clone()], reference_length)
    }

    /// Number of aerodynamic states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// The eigenvalues of A (all with Re λ < 0).
    pub fn poles(&self) -> &[c64] {
        &self.lambda
    }

    /// `H(p)` exactly.
    pub fn eval(&self, p: c64) -> CMat {
        let n = self.d[0].nrows();
        let s = self.states();
        let mut h =
            Mat::from_fn(n, n, |i, j| c64::from(self.d[0][(i, j)]) + p * self.d[1][(i, j)] + p * p * self.d[2][(i, j)]);
        if s > 0 {
            // (pI − A)⁻¹ B [I; p; p²] through the modal form: V diag(1/(p − λ)) V⁻¹ B u.
            let bu = Mat::from_fn(s, n, |r, j| {
                c64::from(self.b[(r, j)]) + p * self.b[(r, n + j)] + p * p * self.b[(r, 2 * n + j)]
            });
            let mut z = &self.v_inv * &bu;
            for r in 0..s {
                let f = c64::new(1.0, 0.0) / (p - self.lambda[r]);
                for j in 0..n {
                    z[(r, j)] *= f;
                }
            }
            let x = &self.v * &z;
            for i in 0..n {
                for j in 0..n {
                    h[(i, j)] += (0..s).map(|r| x[(r, j)] * self.c[(i, r)]).sum::<c64>();
                }
            }
        }
        h
    }
}

/// φ₁(x) = (eˣ − 1)/x and φ₂(x) = (eˣ − 1 − x)/x², by their series for small |x|.
fn phi12(x: c64) -> (c64, c64) {
    if x.norm() < 0.1 {
        // Σ xᵏ/(k+1)! and Σ xᵏ/(k+2)!, 12 terms: error < 0.1¹²/12!.
        let (mut p1, mut p2, mut term) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0), c64::new(1.0, 0.0));
        for k in 0..12 {
            let kf = k as f64;
            p1 += term / (kf + 1.0);
            p2 += term / ((kf + 1.0) * (kf + 2.0));
            term *= x / (kf + 1.0);
        }
        (p1, p2)
    } else {
        let e = x.exp();
        ((e - 1.0) / x, (e - 1.0 - x) / (x * x))
    }
}

impl TimeDomainAero for StateSpaceAero {
    fn name(&self) -> String {
        format!("state-space aerodynamics ({} states)", self.states())
    }
    fn size(&self) -> usize {
        self.d[0].nrows()
    }
    fn reference_length(&self) -> f64 {
        self.reference_length
    }
    fn respond(&self, m: &PrescribedMotion) -> Result<RMat, AeroError> {
        let n = self.d[0].nrows();
        let bad = |reason: String| AeroError::Numerical { model: TimeDomainAero::name(self), reason };
        if [&m.q, &m.q_dot, &m.q_ddot].iter().any(|x| x.nrows() != n || x.ncols() != m.samples()) {
            return Err(bad(format!("the motion must have {n} rows and equal sample counts")));
        }
        if !(m.dtau.is_finite() && m.dtau > 0.0) {
            return Err(bad(format!("the sample spacing must be > 0, got {}", m.dtau)));
        }
        let s = self.states();
        let h = m.dtau;
        // Modal input g = V⁻¹ B u at every sample.
        let vb = &self.v_inv * Mat::from_fn(s, 3 * n, |i, j| c64::from(self.b[(i, j)]));
        let u = |t: usize, j: usize| match j / n {
            0 => m.q[(j % n, t)],
            1 => m.q_dot[(j % n, t)],
            _ => m.q_ddot[(j % n, t)],
        };
        let g = |t: usize, r: usize| (0..3 * n).map(|j| vb[(r, j)] * u(t, j)).sum::<c64>();
        let coef: Vec<(c64, c64, c64)> = self
            .lambda
            .iter()
            .map(|&l| {
                let (p1, p2) = phi12(l * h);
                ((l * h).exp(), p1 * h, p2 * h)
            })
            .collect();
        let cv = Mat::from_fn(n, s, |i, r| (0..s).map(|k| self.v[(k, r)] * self.c[(i, k)]).sum::<c64>());
        let mut z = vec![c64::new(0.0, 0.0); s];
        let mut g_prev: Vec<c64> = (0..s).map(|r| g(0, r)).collect();
        let mut out = Mat::<f64>::zeros(n, m.samples());
        for t in 0..m.samples() {
            if t > 0 {
                for r in 0..s {
                    let gn = g(t, r);
                    let (e, p1, p2) = coef[r];
                    z[r] = e * z[r] + p1 * g_prev[r] + p2 * (gn - g_prev[r]);
                    g_prev[r] = gn;
                }
            }
            for i in 0..n {
                let cx: c64 = (0..s).map(|r| cv[(i, r)] * z[r]).sum();
                let d: f64 = (0..n)
                    .map(|j| {
                        self.d[0][(i, j)] * m.q[(j, t)]
                            + self.d[1][(i, j)] * m.q_dot[(j, t)]
                            + self.d[2][(i, j)] * m.q_ddot[(j, t)]
                    })
                    .sum();
                out[(i, t)] = cx.re + d;
            }
        }
        Ok(out)
    }
}

impl FrequencyDomainAero for StateSpaceAero {
    fn name(&self) -> String {
        TimeDomainAero::name(self)
    }
    fn size(&self) -> usize {
        self.d[0].nrows()
    }
    fn reference_length(&self) -> f64 {
        self.reference_length
    }
    fn gaf(&self, k: f64) -> Result<CMat, AeroError> {
        Ok(self.eval(c64::new(0.0, k)))
    }
    fn gaf_laplace(&self, p: c64) -> Result<CMat, AeroError> {
        Ok(self.eval(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> RationalGaf {
        RationalGaf {
            a0: Mat::from_fn(2, 2, |i, j| 1.0 + i as f64 - 0.5 * j as f64),
            a1: Mat::from_fn(2, 2, |i, j| 0.3 * (i + j) as f64 - 0.1),
            a2: Mat::from_fn(2, 2, |i, j| if i == j { -0.2 } else { 0.05 }),
            lags: vec![
                (0.2, Mat::from_fn(2, 2, |i, j| 0.1 * (i as f64 - j as f64) + 0.2)),
                (0.7, Mat::from_fn(2, 2, |_, _| 0.4)),
            ],
        }
    }

    #[test]
    fn realization_of_a_rational_gaf_has_the_same_transfer_function() {
        let g = sample();
        let ss = StateSpaceAero::from_rational(&g, 1.0).unwrap();
        assert_eq!(ss.states(), 4);
        for p in [c64::new(0.0, 0.0), c64::new(0.0, 0.7), c64::new(-0.1, 1.3)] {
            let d = &ss.eval(p) - &g.eval(p);
            assert!(collar_core::linalg::max_abs_c(&d) < 1e-13);
        }
    }

    /// A first-order lag driven by a ramp: the first-order hold is exact.
    #[test]
    fn first_order_hold_is_exact_for_a_ramp() {
        // x' = −β x + q', Q = x;  q = τ  ⇒  x = (1 − e^{−βτ})/β.
        let beta = 0.3;
        let g = RationalGaf {
            a0: Mat::zeros(1, 1),
            a1: Mat::zeros(1, 1),
            a2: Mat::zeros(1, 1),
            lags: vec![(beta, Mat::from_fn(1, 1, |_, _| 1.0))],
        };
        let ss = StateSpaceAero::from_rational(&g, 1.0).unwrap();
        let (nt, h) = (50, 0.37);
        let m = PrescribedMotion {
            dtau: h,
            q: Mat::from_fn(1, nt, |_, t| t as f64 * h),
            q_dot: Mat::from_fn(1, nt, |_, _| 1.0),
            q_ddot: Mat::zeros(1, nt),
        };
        // q' jumps from 0 to 1 at τ = 0⁺ and then stays: the hold sees 1 from the first sample on.
        let r = ss.respond(&m).unwrap();
        for t in 0..nt {
            let tau = t as f64 * h;
            assert!((r[(0, t)] - (1.0 - (-beta * tau).exp()) / beta).abs() < 1e-13);
        }
    }

    #[test]
    fn unstable_and_mis_sized_models_are_rejected() {
        let mut g = sample();
        g.lags[0].0 = -0.2;
        let e = StateSpaceAero::from_rational(&g, 1.0).unwrap_err();
        assert!(matches!(e, StateSpaceError::Unstable { .. }), "{e}");
        assert!(e.to_string().contains("unstable"));
        let e = StateSpaceAero::new(
            Mat::zeros(2, 2),
            Mat::zeros(2, 6),
            Mat::zeros(2, 3),
            [Mat::zeros(2, 2), Mat::zeros(2, 2), Mat::zeros(2, 2)],
            1.0,
        );
        assert!(matches!(e, Err(StateSpaceError::Size(_))));
    }
}
