//! Flutter and divergence of an aeroelastic system in generalized coordinates.
//!
//! The flutter determinant is
//!
//! ```text
//! A(s; V, ρ) q = [M s² + C s + K − q∞ H(p)] q = 0,     q∞ = ½ρV²,  p = s L_a / V
//! ```
//!
//! solved along a sweep of speed (fixed density) or density (fixed speed) by three methods:
//!
//! - [`root_tracking`]: non-linear root tracking (the thesis's eq. 2.65): Newton on
//!   `A(s) q = 0, ½ qᵀ W q = 1` for (q, s), started from the in-vacuo modes with the aerodynamics
//!   switched on by a homotopy at the first sweep point, then continued along the sweep with a
//!   secant predictor and an adaptive step, so that branches keep their identity through
//!   frequency crossings;
//! - [`pk`]: the PK method (Hassig 1971; Rodden & Johnson, MSC Nastran Aeroelastic Analysis
//!   User's Guide): for each mode and sweep point iterate on k until the eigenvalue of
//!   `M s² + (C − q∞ L_a/V · Im H(ik)/k) s + (K − q∞ Re H(ik))` has the frequency `k V / L_a`;
//! - [`state_space`]: eigenvalues of the first-order system when `H` is rational.
//!
//! Crossings of the damping `g = 2σ/|s|` through zero are located to full precision by
//! false position on σ between the bracketing sweep steps; a crossing at zero frequency is a
//! divergence of that branch. [`divergence`] solves the static problem `(K − q∞ H(0)) q = 0`
//! directly.

pub mod divergence;
pub mod pk;
pub mod root_tracking;
pub mod state_space;
mod system;

pub use divergence::{Divergence, divergence};
pub use system::AeroelasticSystem;

use collar_core::c64;
use collar_core::conventions::damping_g;
use collar_core::error::AeroError;
use collar_core::flight::FlightPoint;
use thiserror::Error;

/// The sweep along which the flutter problem is solved.
#[derive(Debug, Clone, PartialEq)]
pub enum Sweep {
    /// Speeds V in m/s (increasing) at a fixed density ρ in kg/m³.
    Velocity {
        /// Fixed density in kg/m³.
        density: f64,
        /// Increasing speeds in m/s.
        speeds: Vec<f64>,
    },
    /// Densities ρ in kg/m³ (increasing) at a fixed speed V in m/s (fixed Mach number).
    Density {
        /// Fixed speed in m/s.
        speed: f64,
        /// Increasing densities in kg/m³.
        densities: Vec<f64>,
    },
}

impl Sweep {
    /// Check the sweep: at least two values, finite, positive, strictly increasing.
    pub fn validate(&self) -> Result<(), FlutterError> {
        let (fixed, fixed_name, values, name) = match self {
            Sweep::Velocity { density, speeds } => (*density, "density", speeds, "speeds"),
            Sweep::Density { speed, densities } => (*speed, "speed", densities, "densities"),
        };
        let bad = |m: String| Err(FlutterError::InvalidSweep(m));
        if !(fixed.is_finite() && fixed > 0.0) {
            return bad(format!("the fixed {fixed_name} must be a finite number > 0, got {fixed}"));
        }
        if values.len() < 2 {
            return bad(format!("the sweep needs at least two {name}, got {}", values.len()));
        }
        for (i, &v) in values.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!("{name}[{}] = {v}: expected a finite number > 0", i + 1));
            }
            if i > 0 && v <= values[i - 1] {
                return bad(format!("{name} must be strictly increasing: entry {} ({v}) ≤ entry {}", i + 1, i));
            }
        }
        Ok(())
    }

    /// The swept parameter values (speeds or densities).
    pub fn parameters(&self) -> &[f64] {
        match self {
            Sweep::Velocity { speeds, .. } => speeds,
            Sweep::Density { densities, .. } => densities,
        }
    }

    /// The flight point at parameter value `t`.
    pub fn point(&self, t: f64) -> FlightPoint {
        match self {
            Sweep::Velocity { density, .. } => FlightPoint { speed: t, density: *density },
            Sweep::Density { speed, .. } => FlightPoint { speed: *speed, density: t },
        }
    }
}

/// Numerical options of the flutter solvers.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FlutterOptions {
    /// Relative convergence tolerance of the Newton (root tracking) and k (PK) iterations.
    pub tolerance: f64,
    /// Maximum Newton iterations of one root-tracking step.
    pub max_newton_iterations: usize,
    /// Maximum k iterations of one PK point.
    pub max_pk_iterations: usize,
    /// Locate damping crossings to full precision (otherwise linear interpolation).
    pub refine_crossings: bool,
    /// Maximum relative change of an eigenvalue accepted in one continuation step.
    pub max_relative_step: f64,
}

impl Default for FlutterOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_newton_iterations: 25,
            max_pk_iterations: 200,
            refine_crossings: true,
            max_relative_step: 0.05,
        }
    }
}

/// A flutter method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    /// Non-linear root tracking.
    RootTracking,
    /// The PK method.
    Pk,
    /// State-space eigenvalues (rational aerodynamics only).
    StateSpace,
}

impl Method {
    /// Stable snake_case key.
    pub fn key(self) -> &'static str {
        match self {
            Method::RootTracking => "root_tracking",
            Method::Pk => "pk",
            Method::StateSpace => "state_space",
        }
    }
}

/// One root of a branch at one flight point.
#[derive(Debug, Clone, PartialEq)]
pub struct RootPoint {
    /// The swept parameter's value (speed in m/s or density in kg/m³).
    pub parameter: f64,
    /// The flight point.
    pub point: FlightPoint,
    /// The eigenvalue s = σ + iω in 1/s.
    pub s: c64,
    /// The eigenvector in generalized coordinates.
    pub shape: Vec<c64>,
}

impl RootPoint {
    /// The damping g = 2σ/|s|.
    pub fn g(&self) -> f64 {
        damping_g(self.s)
    }
}

/// A branch of roots followed along the sweep, named by the in-vacuo mode it starts from.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// 1-based index of the in-vacuo mode (ordered by frequency).
    pub mode: usize,
    /// The in-vacuo root it starts from.
    pub vacuum_root: c64,
    /// The root at each sweep parameter.
    pub points: Vec<RootPoint>,
}

/// What happens at a damping crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossingKind {
    /// g crosses zero from below at non-zero frequency: flutter.
    Flutter,
    /// g crosses zero from above: the branch becomes stable again.
    Stabilizing,
    /// A real root crosses zero from below: static divergence of this branch.
    Divergence,
}

/// A located zero crossing of a branch's damping.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// 1-based in-vacuo mode index of the branch.
    pub mode: usize,
    /// What crosses.
    pub kind: CrossingKind,
    /// The root at the crossing (σ ≈ 0).
    pub root: RootPoint,
    /// Whether the crossing was refined to full precision (otherwise interpolated).
    pub refined: bool,
}

/// The result of one flutter method.
#[derive(Debug, Clone, PartialEq)]
pub struct FlutterSolution {
    /// The method.
    pub method: Method,
    /// Branches, one per in-vacuo mode with non-zero frequency.
    pub branches: Vec<Branch>,
    /// All damping crossings, ordered by sweep parameter.
    pub crossings: Vec<Crossing>,
    /// Things the user should know (extrapolated aerodynamics, roots unstable at the start …).
    pub warnings: Vec<String>,
}

impl FlutterSolution {
    /// The flutter point: the first crossing of kind [`CrossingKind::Flutter`] along the sweep.
    pub fn flutter(&self) -> Option<&Crossing> {
        self.crossings.iter().find(|c| c.kind == CrossingKind::Flutter)
    }
}

/// Why a flutter solution failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum FlutterError {
    /// The aerodynamic model failed.
    #[error(transparent)]
    Aero(#[from] AeroError),
    /// The sweep is not usable.
    #[error("invalid sweep: {0}")]
    InvalidSweep(String),
    /// Structure and aerodynamics do not fit together.
    #[error("the aerodynamic model has {aero} coordinates but the structure has {structure}")]
    SizeMismatch {
        /// Structural size.
        structure: usize,
        /// Aerodynamic size.
        aero: usize,
    },
    /// An iteration did not converge.
    #[error(
        "{method} did not converge for mode {mode} at {parameter_name} = {parameter}: {reason} \
         (after {iterations} iterations; last residuals {residuals:?})"
    )]
    NonConvergence {
        /// The method.
        method: &'static str,
        /// 1-based mode.
        mode: usize,
        /// Name of the swept parameter.
        parameter_name: &'static str,
        /// The parameter value where it failed.
        parameter: f64,
        /// Iterations done.
        iterations: usize,
        /// The last residuals (or iteration changes).
        residuals: Vec<f64>,
        /// What happened.
        reason: String,
    },
    /// The state-space method needs a rational aerodynamic model.
    #[error("the state-space method needs rational aerodynamics (quasi-steady or a rational function); {0} is not")]
    NotRational(String),
    /// The structure has no oscillatory in-vacuo mode to start from.
    #[error("the structure has no oscillatory in-vacuo mode to start a branch from")]
    NoModes,
    /// A dense linear-algebra operation failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// In-vacuo roots with their eigenvectors.
pub(crate) type VacuumRoots = Vec<(c64, Vec<c64>)>;

/// What every method starts from: a valid sweep, the oscillatory in-vacuo roots (by frequency)
/// and the frequency below which a root counts as real.
pub(crate) fn start(sys: &AeroelasticSystem, sweep: &Sweep) -> Result<(VacuumRoots, f64), FlutterError> {
    sweep.validate()?;
    let roots = sys.vacuum_roots()?;
    if roots.is_empty() {
        return Err(FlutterError::NoModes);
    }
    let zero_frequency = sys.zero_frequency(&roots);
    Ok((roots, zero_frequency))
}

/// Name of the swept parameter, for messages.
pub(crate) fn parameter_name(sweep: &Sweep) -> &'static str {
    match sweep {
        Sweep::Velocity { .. } => "speed_m_s",
        Sweep::Density { .. } => "density_kg_m3",
    }
}

/// Classify the crossing between two roots of a branch, if σ changes sign.
pub(crate) fn crossing_kind(a: c64, b: c64, zero_frequency: f64) -> Option<CrossingKind> {
    // A band of 1e-9 |s| around σ = 0 counts as neutral: a mode that the aerodynamics does not
    // touch (an in-plane mode of a plate, say) and that has no structural damping sits at σ = 0 up
    // to round-off, which must not read as a string of crossings.
    let band = NEUTRAL_BAND * a.norm().max(b.norm());
    let (ga, gb) = (a.re, b.re);
    if ga < -band && gb >= -band {
        if a.im.abs().max(b.im.abs()) <= zero_frequency {
            Some(CrossingKind::Divergence)
        } else {
            Some(CrossingKind::Flutter)
        }
    } else if ga > band && gb <= band && a.im.abs().min(b.im.abs()) > zero_frequency {
        Some(CrossingKind::Stabilizing)
    } else {
        None
    }
}

/// Relative size of the neutral band around σ = 0 in [`crossing_kind`].
const NEUTRAL_BAND: f64 = 1e-9;

/// A root with growing amplitude beyond the neutral band.
pub(crate) fn unstable(s: c64) -> bool {
    s.re > NEUTRAL_BAND * s.norm()
}

/// Find `t` in [ta, tb] with `f(t).re = 0` by the Illinois false-position method, where `f`
/// evaluates a root at `t` (given the bracketing roots), to relative tolerance `tol` in t.
pub(crate) fn locate_crossing<F>(
    ta: f64,
    ra: &RootPoint,
    tb: f64,
    rb: &RootPoint,
    tol: f64,
    mut f: F,
) -> Result<RootPoint, FlutterError>
where
    F: FnMut(f64, &RootPoint, &RootPoint, f64) -> Result<RootPoint, FlutterError>,
{
    let (mut a, mut b) = ((ta, ra.clone()), (tb, rb.clone()));
    let mut side = 0i32;
    let (mut fa, mut fb) = (a.1.s.re, b.1.s.re);
    let mut best = if fa.abs() < fb.abs() { a.1.clone() } else { b.1.clone() };
    for _ in 0..100 {
        if (b.0 - a.0).abs() <= tol * b.0.abs() {
            break;
        }
        let t = if fb != fa { (a.0 * fb - b.0 * fa) / (fb - fa) } else { 0.5 * (a.0 + b.0) };
        let t = t.clamp(a.0.min(b.0), a.0.max(b.0));
        let w = (t - a.0) / (b.0 - a.0);
        let r = f(t, &a.1, &b.1, w)?;
        let fr = r.s.re;
        best = r.clone();
        if fr == 0.0 {
            break;
        }
        if (fr < 0.0) == (fa < 0.0) {
            a = (t, r);
            fa = fr;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = (t, r);
            fb = fr;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (b.0 - a.0).abs() <= tol * b.0.abs() {
            break;
        }
    }
    Ok(best)
}

/// Linear interpolation of two roots (used for unrefined crossings and as a predictor).
pub(crate) fn interpolate(a: &RootPoint, b: &RootPoint, w: f64, sweep: &Sweep) -> RootPoint {
    let t = a.parameter + w * (b.parameter - a.parameter);
    RootPoint {
        parameter: t,
        point: sweep.point(t),
        s: a.s + (b.s - a.s) * w,
        shape: a.shape.iter().zip(&b.shape).map(|(x, y)| x + (y - x) * w).collect(),
    }
}

/// Sort crossings by sweep parameter.
pub(crate) fn sort_crossings(c: &mut [Crossing]) {
    c.sort_by(|a, b| a.root.parameter.total_cmp(&b.root.parameter).then(a.mode.cmp(&b.mode)));
}

#[cfg(test)]
mod crossing_tests {
    use super::*;

    #[test]
    fn round_off_around_zero_damping_is_not_a_crossing() {
        let w = 900.0;
        let noise = [c64::new(-3e-13, w), c64::new(2e-13, w), c64::new(-1e-12, w)];
        for pair in noise.windows(2) {
            assert_eq!(crossing_kind(pair[0], pair[1], 1e-6), None);
        }
        assert_eq!(crossing_kind(c64::new(-0.5, w), c64::new(0.2, w), 1e-6), Some(CrossingKind::Flutter));
        assert_eq!(crossing_kind(c64::new(0.5, w), c64::new(-0.2, w), 1e-6), Some(CrossingKind::Stabilizing));
        assert_eq!(crossing_kind(c64::new(-0.5, 0.0), c64::new(0.2, 0.0), 1e-6), Some(CrossingKind::Divergence));
    }
}
