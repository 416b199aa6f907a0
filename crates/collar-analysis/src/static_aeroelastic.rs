//! Static aeroelasticity of a restrained (wind-tunnel) model in generalized coordinates:
//!
//! ```text
//! (K − q∞ Q₀) u = q∞ Q_α α
//! ```
//!
//! with K the structural stiffness, Q₀ the steady aerodynamic stiffness (the GAF at k = 0, per unit
//! dynamic pressure) and Q_α the generalized forces of a unit rigid incidence. Solved directly
//! (one LU) and by the classical iteration with relaxation ω ∈ (0, 1],
//! `u ← (1 − ω) u + ω K⁻¹ q∞ (Q₀ u + Q_α α)`, which converges while q∞ is below the divergence
//! dynamic pressure q_D, the smallest positive real q with det(K − q Q₀) = 0 (for ω = 1 exactly
//! then: its spectral radius is q∞/q_D). Non-convergence is an error carrying the residual history.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};
use thiserror::Error;

/// Why a static aeroelastic solution failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StaticError {
    /// Sizes or values are inconsistent.
    #[error("static aeroelastic problem: {0}")]
    Invalid(String),
    /// The stiffness (with the aerodynamic part) is singular at this dynamic pressure.
    #[error("K − q∞ Q₀ is singular at q∞ = {0} Pa (at or beyond divergence?)")]
    Singular(f64),
    /// The iteration did not converge.
    #[error(
        "the iteration did not converge in {iterations} iterations at q∞ = {dynamic_pressure} Pa (relative residuals: first {first:e}, last {last:e}); divergence, or too large a relaxation factor"
    )]
    NotConverged {
        /// Dynamic pressure, Pa.
        dynamic_pressure: f64,
        /// Iterations done.
        iterations: usize,
        /// First relative residual.
        first: f64,
        /// Last relative residual.
        last: f64,
        /// Residual history.
        history: Vec<f64>,
    },
}

/// A static aeroelastic problem.
#[derive(Debug, Clone)]
pub struct StaticProblem {
    stiffness: Mat<f64>,
    aero_stiffness: Mat<f64>,
    aero_alpha: Mat<f64>,
}

/// An iterative solution.
#[derive(Debug, Clone)]
pub struct Iterated {
    /// The deformation.
    pub displacements: Mat<f64>,
    /// Relative residual ‖(K − qQ₀)u − qQ_α α‖ / ‖q Q_α α‖ after each iteration.
    pub history: Vec<f64>,
}

impl StaticProblem {
    /// K (n × n), Q₀ (n × n, per Pa) and Q_α (n × 1, per Pa and rad).
    pub fn new(stiffness: Mat<f64>, aero_stiffness: Mat<f64>, aero_alpha: Mat<f64>) -> Result<Self, StaticError> {
        let n = stiffness.nrows();
        if stiffness.ncols() != n || aero_stiffness.shape() != (n, n) || aero_alpha.shape() != (n, 1) {
            return Err(StaticError::Invalid(format!(
                "K is {}×{}, Q₀ {}×{}, Q_α {}×{}: expected n×n, n×n and n×1",
                stiffness.nrows(),
                stiffness.ncols(),
                aero_stiffness.nrows(),
                aero_stiffness.ncols(),
                aero_alpha.nrows(),
                aero_alpha.ncols()
            )));
        }
        let finite = |a: &Mat<f64>| (0..a.ncols()).all(|j| a.col(j).iter().all(|v| v.is_finite()));
        if !(finite(&stiffness) && finite(&aero_stiffness) && finite(&aero_alpha)) {
            return Err(StaticError::Invalid("a matrix has a non-finite entry".into()));
        }
        Ok(StaticProblem { stiffness, aero_stiffness, aero_alpha })
    }

    fn check(q: f64) -> Result<(), StaticError> {
        if q.is_finite() && q >= 0.0 {
            Ok(())
        } else {
            Err(StaticError::Invalid(format!("dynamic pressure {q} must be finite and ≥ 0")))
        }
    }

    /// The direct solution at dynamic pressure `q` (Pa) and incidence `alpha` (rad).
    pub fn solve_direct(&self, q: f64, alpha: f64) -> Result<Mat<f64>, StaticError> {
        Self::check(q)?;
        let a = &self.stiffness - &self.aero_stiffness * q;
        let rhs = &self.aero_alpha * (q * alpha);
        let u = a.partial_piv_lu().solve(&rhs);
        if u.col(0).iter().any(|v| !v.is_finite()) {
            return Err(StaticError::Singular(q));
        }
        Ok(u)
    }

    /// The iterative solution with relaxation `omega` ∈ (0, 1], to relative residual `tolerance`.
    pub fn solve_iterative(
        &self,
        q: f64,
        alpha: f64,
        omega: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<Iterated, StaticError> {
        Self::check(q)?;
        if !(omega > 0.0 && omega <= 1.0) {
            return Err(StaticError::Invalid(format!("relaxation factor {omega} must be in (0, 1]")));
        }
        let lu = self.stiffness.partial_piv_lu();
        let rhs = &self.aero_alpha * (q * alpha);
        let scale = rhs.norm_l2().max(f64::MIN_POSITIVE);
        let mut u = Mat::<f64>::zeros(self.stiffness.nrows(), 1);
        let mut history = Vec::new();
        for _ in 0..max_iterations {
            let target = lu.solve(&(&self.aero_stiffness * &u * q + &rhs));
            u = &u * (1.0 - omega) + target * omega;
            let r = (&self.stiffness * &u - &self.aero_stiffness * &u * q - &rhs).norm_l2() / scale;
            history.push(r);
            if !r.is_finite() || r > 1e12 {
                break;
            }
            if r <= tolerance {
                return Ok(Iterated { displacements: u, history });
            }
        }
        Err(StaticError::NotConverged {
            dynamic_pressure: q,
            iterations: history.len(),
            first: history.first().copied().unwrap_or(f64::NAN),
            last: history.last().copied().unwrap_or(f64::NAN),
            history,
        })
    }

    /// The divergence dynamic pressure (Pa): the smallest positive real q with det(K − q Q₀) = 0,
    /// from the eigenvalues μ of K⁻¹ Q₀ (q = 1/μ for real μ > 0); `None` if there is none.
    pub fn divergence(&self) -> Option<f64> {
        let m = self.stiffness.partial_piv_lu().solve(&self.aero_stiffness);
        let ev = m.eigenvalues().ok()?;
        let mu_max =
            ev.iter().filter(|z| z.re > 0.0 && z.im.abs() <= 1e-9 * z.norm()).map(|z| z.re).fold(0.0f64, f64::max);
        (mu_max > 0.0).then(|| 1.0 / mu_max)
    }

    /// Generalized aerodynamic forces q∞ (Q₀ u + Q_α α) of a solution.
    pub fn aero_forces(&self, q: f64, alpha: f64, u: MatRef<'_, f64>) -> Mat<f64> {
        (&self.aero_stiffness * u + &self.aero_alpha * alpha) * q
    }
}
