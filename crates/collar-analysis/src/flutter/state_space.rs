//! Flutter from the eigenvalues of the first-order (state-space) system, for rational
//! aerodynamics `H(p) = A0 + A1 p + A2 p² + Σ_j A_j p/(p + β_j)`.
//!
//! With `M̃ = M − q∞ (L_a/V)² A2`, `C̃ = C − q∞ (L_a/V) A1`, `K̃ = K − q∞ A0` and one lag state
//! vector `x_j = p/(p + β_j) q` per pole (`ẋ_j = q̇ − β_j (V/L_a) x_j`), the state
//! `X = [q, q̇, x_1 … x_m]` obeys `Ẋ = 𝒜 X` with
//!
//! ```text
//! q̈ = M̃⁻¹ (−K̃ q − C̃ q̇ + q∞ Σ_j A_j x_j)
//! ```
//!
//! Branches are followed from the in-vacuo roots by nearest-eigenvalue association with a linear
//! predictor, on a grid refined four times between sweep points (and at the start, by switching
//! the aerodynamics on in eight steps).

use super::system::normalize;
use super::{
    AeroelasticSystem, Branch, Crossing, FlutterError, FlutterOptions, FlutterSolution, Method, RootPoint, Sweep,
    crossing_kind, interpolate, locate_crossing, sort_crossings, start,
};
use collar_core::aero::RationalGaf;
use collar_core::c64;
use collar_core::flight::FlightPoint;
use collar_core::linalg::RMat;
use faer::Mat;
use faer::linalg::solvers::Solve;

/// Eigenvalues and q-part eigenvectors of the state matrix at a flight point (aero scaled by λ).
fn spectrum(
    sys: &AeroelasticSystem,
    gaf: &RationalGaf,
    fp: FlightPoint,
    lambda: f64,
) -> Result<Vec<(c64, Vec<c64>)>, FlutterError> {
    let a = state_matrix(sys, gaf, fp, lambda)?;
    let n = sys.size();
    let evd = a.eigen().map_err(|e| FlutterError::Numerical(format!("state-space eigenvalues: {e:?}")))?;
    let (s, u) = (evd.S(), evd.U());
    Ok((0..a.nrows()).map(|i| (s[i], (0..n).map(|r| u[(r, i)]).collect())).collect())
}

/// The state matrix 𝒜 of the aeroelastic system at a flight point.
pub fn state_matrix(
    sys: &AeroelasticSystem,
    gaf: &RationalGaf,
    fp: FlightPoint,
    lambda: f64,
) -> Result<RMat, FlutterError> {
    let n = sys.size();
    let nl = gaf.lags.len();
    let (m, c, k) = (sys.structure.mass(), sys.structure.damping(), sys.structure.stiffness());
    let q = lambda * fp.dynamic_pressure();
    let r = sys.aero.reference_length() / fp.speed;
    let mt = Mat::from_fn(n, n, |i, j| m[(i, j)] - q * r * r * gaf.a2[(i, j)]);
    let ct = Mat::from_fn(n, n, |i, j| c[(i, j)] - q * r * gaf.a1[(i, j)]);
    let kt = Mat::from_fn(n, n, |i, j| k[(i, j)] - q * gaf.a0[(i, j)]);
    // Right-hand side blocks [−K̃, −C̃, q∞ A_1 … q∞ A_m] solved with M̃.
    let dim = n * (2 + nl);
    let rhs = Mat::from_fn(n, dim, |i, j| match j / n {
        0 => -kt[(i, j)],
        1 => -ct[(i, j - n)],
        b => q * gaf.lags[b - 2].1[(i, j % n)],
    });
    let x = mt.partial_piv_lu().solve(&rhs);
    if (0..dim).any(|j| (0..n).any(|i| !x[(i, j)].is_finite())) {
        return Err(FlutterError::Numerical("the aerodynamically modified mass matrix M̃ is singular".into()));
    }
    Ok(Mat::from_fn(dim, dim, |i, j| {
        let (bi, bj) = (i / n, j / n);
        let (ii, jj) = (i % n, j % n);
        match bi {
            0 => f64::from(u8::from(bj == 1 && ii == jj)),
            1 => x[(ii, j)],
            l => {
                let beta = gaf.lags[l - 2].0;
                if bj == 1 && ii == jj {
                    1.0
                } else if bj == l && ii == jj {
                    -beta / r
                } else {
                    0.0
                }
            }
        }
    }))
}

fn nearest(spec: &[(c64, Vec<c64>)], target: c64) -> (c64, Vec<c64>) {
    spec.iter()
        .filter(|(s, _)| s.im >= 0.0)
        .min_by(|a, b| (a.0 - target).norm().total_cmp(&(b.0 - target).norm()))
        .cloned()
        .unwrap_or_else(|| spec[0].clone())
}

/// Flutter from the state-space eigenvalues; `progress` is called once per sweep point.
pub fn state_space(
    sys: &AeroelasticSystem,
    sweep: &Sweep,
    opts: &FlutterOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<FlutterSolution, FlutterError> {
    let gaf = sys.aero.rational().ok_or_else(|| FlutterError::NotRational(sys.aero.name()))?;
    let (roots, zero_frequency) = start(sys, sweep)?;
    let params = sweep.parameters();
    let fp0 = sweep.point(params[0]);
    // Switch the aerodynamics on at the first point, following each root.
    let mut current: Vec<c64> = roots.iter().map(|r| r.0).collect();
    for step in 1..=8 {
        let spec = spectrum(sys, &gaf, fp0, step as f64 / 8.0)?;
        for c in &mut current {
            *c = nearest(&spec, *c).0;
        }
    }
    let root_at = |t: f64, guess: c64| -> Result<RootPoint, FlutterError> {
        let fp = sweep.point(t);
        let (s, mut shape) = nearest(&spectrum(sys, &gaf, fp, 1.0)?, guess);
        normalize(&mut shape, sys.structure.mass());
        Ok(RootPoint { parameter: t, point: fp, s, shape })
    };
    let mut branches: Vec<Branch> =
        roots.iter().enumerate().map(|(i, r)| Branch { mode: i + 1, vacuum_root: r.0, points: vec![] }).collect();
    let mut last: Vec<RootPoint> = current.iter().map(|&s| root_at(params[0], s)).collect::<Result<_, _>>()?;
    let mut prev_slope: Vec<c64> = vec![c64::new(0.0, 0.0); roots.len()];
    let mut crossings = Vec::new();
    for (b, r) in branches.iter_mut().zip(&last) {
        b.points.push(r.clone());
    }
    progress();
    const SUB: usize = 4;
    for w in params.windows(2) {
        for sub in 1..=SUB {
            let t = w[0] + (w[1] - w[0]) * sub as f64 / SUB as f64;
            for (j, b) in branches.iter_mut().enumerate() {
                let a = &last[j];
                let guess = a.s + prev_slope[j] * (t - a.parameter);
                let r = root_at(t, guess)?;
                if let Some(kind) = crossing_kind(a.s, r.s, zero_frequency) {
                    let root = if opts.refine_crossings {
                        locate_crossing(a.parameter, a, t, &r, 1e-12, |tm, x, y, w| root_at(tm, x.s + (y.s - x.s) * w))?
                    } else {
                        interpolate(a, &r, a.s.re / (a.s.re - r.s.re), sweep)
                    };
                    crossings.push(Crossing { mode: b.mode, kind, root, refined: opts.refine_crossings });
                }
                prev_slope[j] = (r.s - a.s) / (t - a.parameter);
                if sub == SUB {
                    b.points.push(r.clone());
                }
                last[j] = r;
            }
        }
        progress();
    }
    sort_crossings(&mut crossings);
    let mut warnings = Vec::new();
    for b in &branches {
        if super::unstable(b.points[0].s) {
            warnings.push(format!("mode {} is already unstable at the start of the sweep", b.mode));
        }
    }
    Ok(FlutterSolution { method: Method::StateSpace, branches, crossings, warnings })
}
