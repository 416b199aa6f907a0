//! # collar-rom
//!
//! Reduced-order aerodynamic models built from tabulated generalized aerodynamic forces.
//!
//! - [`rfa`]: rational function approximation in Roger's form, which turns a GAF table H(ik)
//!   into a [`collar_core::aero::RationalGaf`] — exact in the Laplace variable, so state-space
//!   flutter and time simulation apply.
//! - [`minimum_state`]: Karpel's minimum-state approximation H ≈ A0 + A1 p + A2 p² + D (pI − R)⁻¹ E p
//!   by alternating least squares: fewer aerodynamic states than Roger's form for the same accuracy.
//! - [`state_space`]: the state-space aerodynamic model x' = A x + B [q; q'; q''] of a rational GAF,
//!   stepped exactly in time (a [`collar_core::aero::TimeDomainAero`]) and evaluated exactly in frequency.
//! - [`identification`]: H(k) of any time-domain aerodynamic model from blended-step responses by FFT
//!   (deficiency formulation) or from harmonic responses, with the amplitude rule and the linearity check.
#![warn(missing_docs)]

pub mod identification;
mod lstsq;
pub mod minimum_state;
pub mod rfa;
pub mod state_space;
