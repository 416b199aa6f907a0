//! The frequency-domain aerodynamics interface.
//!
//! A frequency-domain aerodynamic model gives the generalized aerodynamic force (GAF) matrix
//! `H(ik)` at a real reduced frequency `k ≥ 0`, such that the generalized aerodynamic forces
//! for harmonic motion `q e^{iωt}` are `Q_a = q∞ H(ik) q` with `k = ω L_a / V`.
//!
//! Flutter solvers need `H(p)` at a complex reduced frequency `p = g + ik`. A model that knows
//! its analytic continuation (a rational function, quasi-steady derivatives) overrides
//! [`FrequencyDomainAero::gaf_laplace`]; every other model gets the **PK approximation**
//! `H(p) ≈ Re H(ik) + p · Im H(ik) / k` with `k = |Im p|` (Hassig 1971), which is exact on the
//! imaginary axis and therefore at every flutter point.
//!
//! A **time-domain** model ([`TimeDomainAero`]) is stepped with a prescribed generalized-coordinate
//! history instead and returns the generalized forces; a CFD solver on a deforming mesh is one,
//! a state-space realization of a rational GAF another. Both use reduced time `τ = t V / L_a`, so
//! `d/dτ` corresponds to `p` and the forces `Q/q∞` to `H(p) q`.

use crate::error::AeroError;
use crate::linalg::{CMat, RMat, split, to_complex};
use faer::{Mat, c64};

/// Smallest reduced frequency used in the PK approximation's `Im H(ik)/k` (its k → 0 limit).
pub const K_FLOOR: f64 = 1e-6;

/// A frequency-domain aerodynamic model in generalized coordinates.
pub trait FrequencyDomainAero: Send + Sync {
    /// A short name for messages.
    fn name(&self) -> String;
    /// Number of generalized coordinates (rows and columns of `H`).
    fn size(&self) -> usize;
    /// Aerodynamic reference length L_a in m (half the reference chord).
    fn reference_length(&self) -> f64;
    /// The GAF matrix `H(ik)` at a real reduced frequency `k ≥ 0`.
    fn gaf(&self, k: f64) -> Result<CMat, AeroError>;
    /// `H(p)` at a complex reduced frequency; by default the PK approximation.
    fn gaf_laplace(&self, p: c64) -> Result<CMat, AeroError> {
        pk_approximation(self, p)
    }
    /// The exact rational form of `H(p)`, when the model has one (enables state-space analysis).
    fn rational(&self) -> Option<RationalGaf> {
        None
    }
}

/// A prescribed motion in generalized coordinates, sampled at reduced times `τ_n = n Δτ`,
/// `n = 0 … N−1`, starting from rest (q = 0 before τ = 0). Derivatives are with respect to τ.
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedMotion {
    /// Sample spacing Δτ in reduced time (> 0).
    pub dtau: f64,
    /// q(τ_n): coordinates × samples.
    pub q: RMat,
    /// dq/dτ at the samples.
    pub q_dot: RMat,
    /// d²q/dτ² at the samples.
    pub q_ddot: RMat,
}

impl PrescribedMotion {
    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.q.ncols()
    }
}

/// A time-domain aerodynamic model in generalized coordinates.
///
/// The model is driven by a prescribed motion from rest and returns `Q(τ_n)/q∞` at every sample
/// (coordinates × samples). `respond` takes `&self`: every call is an independent run, so runs for
/// different excitations can go in parallel.
pub trait TimeDomainAero: Send + Sync {
    /// A short name for messages.
    fn name(&self) -> String;
    /// Number of generalized coordinates.
    fn size(&self) -> usize;
    /// Aerodynamic reference length L_a in m (half the reference chord).
    fn reference_length(&self) -> f64;
    /// The generalized forces `Q(τ_n)/q∞` for a prescribed motion started from rest.
    fn respond(&self, motion: &PrescribedMotion) -> Result<RMat, AeroError>;
}

/// The PK approximation `H(p) ≈ Re H(ik) + p · Im H(ik)/k`, `k = max(|Im p|, K_FLOOR)`.
pub fn pk_approximation<A: FrequencyDomainAero + ?Sized>(aero: &A, p: c64) -> Result<CMat, AeroError> {
    let k = p.im.abs().max(K_FLOOR);
    let (re, im) = split(&aero.gaf(k)?);
    Ok(Mat::from_fn(re.nrows(), re.ncols(), |i, j| c64::new(re[(i, j)], 0.0) + p * (im[(i, j)] / k)))
}

/// A rational GAF in Roger's form:
///
/// ```text
/// H(p) = A0 + A1 p + A2 p² + Σ_j  A_{lag,j} · p / (p + β_j),     β_j > 0
/// ```
///
/// Quasi-steady aerodynamics is the special case without lag terms.
#[derive(Debug, Clone)]
pub struct RationalGaf {
    /// Stiffness-like term A0.
    pub a0: RMat,
    /// Damping-like term A1.
    pub a1: RMat,
    /// Inertia-like term A2.
    pub a2: RMat,
    /// Lag terms (β_j, A_{lag,j}), β_j > 0 in units of reduced frequency.
    pub lags: Vec<(f64, RMat)>,
}

impl RationalGaf {
    /// Number of generalized coordinates.
    pub fn size(&self) -> usize {
        self.a0.nrows()
    }

    /// Evaluate H(p) exactly.
    pub fn eval(&self, p: c64) -> CMat {
        let n = self.size();
        let mut h = to_complex(&self.a0);
        for j in 0..n {
            for i in 0..n {
                h[(i, j)] += p * self.a1[(i, j)] + p * p * self.a2[(i, j)];
            }
        }
        for (beta, a) in &self.lags {
            let f = p / (p + *beta);
            for j in 0..n {
                for i in 0..n {
                    h[(i, j)] += f * a[(i, j)];
                }
            }
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Rational(RationalGaf);
    impl FrequencyDomainAero for Rational {
        fn name(&self) -> String {
            "test".into()
        }
        fn size(&self) -> usize {
            self.0.size()
        }
        fn reference_length(&self) -> f64 {
            1.0
        }
        fn gaf(&self, k: f64) -> Result<CMat, AeroError> {
            Ok(self.0.eval(c64::new(0.0, k)))
        }
    }

    #[test]
    fn pk_approximation_is_exact_on_the_imaginary_axis_and_for_linear_terms() {
        let g = RationalGaf {
            a0: Mat::from_fn(2, 2, |i, j| (i + 2 * j) as f64 + 0.5),
            a1: Mat::from_fn(2, 2, |i, j| (i as f64) - (j as f64) * 0.3),
            a2: Mat::zeros(2, 2),
            lags: vec![(0.2, Mat::from_fn(2, 2, |i, j| 0.1 * (i * j) as f64 + 0.05))],
        };
        let m = Rational(g.clone());
        let p = c64::new(0.0, 0.37);
        let d = &pk_approximation(&m, p).unwrap() - &g.eval(p);
        assert!(crate::linalg::max_abs_c(&d) < 1e-14);
        // Without lags and A2 the PK approximation is exact everywhere.
        let g2 = RationalGaf { lags: vec![], ..g };
        let m2 = Rational(g2.clone());
        let p = c64::new(-0.05, 0.37);
        let d = &pk_approximation(&m2, p).unwrap() - &g2.eval(p);
        assert!(crate::linalg::max_abs_c(&d) < 1e-14);
    }
}
