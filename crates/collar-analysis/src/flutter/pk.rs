//! The PK method (Hassig 1971; Rodden & Johnson, *MSC Nastran Aeroelastic Analysis User's Guide*).
//!
//! At each sweep point and for each branch, the aerodynamic matrix is split at a trial reduced
//! frequency k into `Re H(ik)` (aerodynamic stiffness) and `Im H(ik)/k` (aerodynamic damping):
//!
//! ```text
//! [M s² + (C − q∞ (L_a/V) Im H(ik)/k) s + (K − q∞ Re H(ik))] q = 0
//! ```
//!
//! The eigenvalue of this real quadratic problem that belongs to the branch (the one nearest
//! the branch's current root) gives a new `k = |Im s| L_a / V`; the iteration stops when k
//! repeats to the relative tolerance. Each sweep point starts from the previous point's root.

use super::system::{first_order, normalize};
use super::{
    AeroelasticSystem, Branch, Crossing, FlutterError, FlutterOptions, FlutterSolution, Method, RootPoint, Sweep,
    crossing_kind, interpolate, locate_crossing, parameter_name, sort_crossings, start,
};
use collar_core::aero::K_FLOOR;
use collar_core::c64;
use collar_core::linalg::split;
use faer::Mat;
use rayon::prelude::*;

/// One PK solution at parameter `t` for the branch whose current root estimate is `guess`.
fn pk_point(
    sys: &AeroelasticSystem,
    sweep: &Sweep,
    opts: &FlutterOptions,
    mode: usize,
    t: f64,
    guess: c64,
) -> Result<RootPoint, FlutterError> {
    let fp = sweep.point(t);
    let n = sys.size();
    let la = sys.aero.reference_length();
    let q = fp.dynamic_pressure();
    let (m, c, kk) = (sys.structure.mass(), sys.structure.damping(), sys.structure.stiffness());
    let mut s = guess;
    let mut k = (s.im.abs() * la / fp.speed).max(K_FLOOR);
    let mut history = Vec::new();
    for it in 1..=opts.max_pk_iterations {
        let (hr, hi) = split(&sys.aero.gaf(k)?);
        let ce = Mat::from_fn(n, n, |i, j| c[(i, j)] - q * la / fp.speed * hi[(i, j)] / k);
        let ke = Mat::from_fn(n, n, |i, j| kk[(i, j)] - q * hr[(i, j)]);
        let a = first_order(m, &ce, &ke)?;
        let evd = a.eigen().map_err(|e| FlutterError::Numerical(format!("PK eigenvalues: {e:?}")))?;
        let (ev, u) = (evd.S(), evd.U());
        // The root nearest the branch's current estimate (upper half plane: ω ≥ 0).
        let pick = (0..2 * n)
            .filter(|&i| ev[i].im >= 0.0)
            .min_by(|&i, &j| (ev[i] - s).norm().total_cmp(&(ev[j] - s).norm()))
            .ok_or_else(|| FlutterError::Numerical("PK: no eigenvalue in the upper half plane".into()))?;
        s = ev[pick];
        let k_new = (s.im.abs() * la / fp.speed).max(K_FLOOR);
        let change = (k_new - k).abs() / k_new; // k_new ≥ K_FLOOR > 0
        history.push(change);
        k = k_new;
        if change <= opts.tolerance || (k_new == K_FLOOR && it > 1) {
            let mut shape: Vec<c64> = (0..n).map(|r| u[(r, pick)]).collect();
            normalize(&mut shape, m);
            return Ok(RootPoint { parameter: t, point: fp, s, shape });
        }
    }
    Err(FlutterError::NonConvergence {
        method: "PK",
        mode,
        parameter_name: parameter_name(sweep),
        parameter: t,
        iterations: history.len(),
        residuals: history.iter().rev().take(5).rev().copied().collect(),
        reason: "the reduced frequency iteration did not settle".into(),
    })
}

/// Flutter by the PK method at every sweep parameter; `progress` is called once per branch done.
pub fn pk(
    sys: &AeroelasticSystem,
    sweep: &Sweep,
    opts: &FlutterOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<FlutterSolution, FlutterError> {
    let (roots, zero_frequency) = start(sys, sweep)?;
    let results: Vec<Result<(Branch, Vec<Crossing>), FlutterError>> = roots
        .par_iter()
        .enumerate()
        .map(|(i, (s0, _))| {
            let mode = i + 1;
            let mut points: Vec<RootPoint> = Vec::new();
            let mut crossings = Vec::new();
            for &t in sweep.parameters() {
                // Predict from the last two points (linear in the parameter).
                let guess = match points.as_slice() {
                    [.., a, b] => b.s + (b.s - a.s) * ((t - b.parameter) / (b.parameter - a.parameter)),
                    [b] => b.s,
                    [] => *s0,
                };
                let r = pk_point(sys, sweep, opts, mode, t, guess)?;
                if let Some(prev) = points.last()
                    && let Some(kind) = crossing_kind(prev.s, r.s, zero_frequency)
                {
                    let root = if opts.refine_crossings {
                        locate_crossing(prev.parameter, prev, t, &r, 1e-12, |tm, a, b, w| {
                            pk_point(sys, sweep, opts, mode, tm, a.s + (b.s - a.s) * w)
                        })?
                    } else {
                        interpolate(prev, &r, prev.s.re / (prev.s.re - r.s.re), sweep)
                    };
                    crossings.push(Crossing { mode, kind, root, refined: opts.refine_crossings });
                }
                points.push(r);
            }
            progress();
            Ok((Branch { mode, vacuum_root: *s0, points }, crossings))
        })
        .collect();
    let mut solution = FlutterSolution { method: Method::Pk, branches: vec![], crossings: vec![], warnings: vec![] };
    for r in results {
        let (b, c) = r?;
        if super::unstable(b.points[0].s) {
            solution.warnings.push(format!("mode {} is already unstable at the start of the sweep", b.mode));
        }
        solution.branches.push(b);
        solution.crossings.extend(c);
    }
    sort_crossings(&mut solution.crossings);
    Ok(solution)
}
