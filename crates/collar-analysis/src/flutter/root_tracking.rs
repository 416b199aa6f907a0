//! Non-linear root tracking (the thesis's eq. 2.65).
//!
//! For each in-vacuo mode, the unknowns `(q, s)` solve
//!
//! ```text
//! A(s; V, ρ) q = 0,      ½ qᵀ W q = 1      (W = M)
//! ```
//!
//! by Newton's method on the real and imaginary parts (so that non-analytic aerodynamics, e.g.
//! the PK approximation of tabulated GAF, are handled; ∂A/∂σ and ∂A/∂ω by central differences).
//! The normalization fixes amplitude and phase of `q`, which makes the solution isolated and
//! smooth along the sweep. A branch starts from its in-vacuo root; the aerodynamics is switched
//! on at the first sweep point by continuation in a scale factor λ ∈ [0, 1]; then the branch is
//! continued along the sweep with a secant predictor and an adaptive step, which shrinks when
//! Newton struggles, the eigenvalue moves more than `max_relative_step`, or the eigenvector
//! changes (MAC < 0.9) — so branches keep their identity through frequency crossings.

use super::system::{mac, normalize};
use super::{
    AeroelasticSystem, Branch, Crossing, FlutterError, FlutterOptions, FlutterSolution, Method, RootPoint, Sweep,
    crossing_kind, interpolate, locate_crossing, parameter_name, sort_crossings, start,
};
use collar_core::c64;
use collar_core::flight::FlightPoint;
use collar_core::linalg::{RMat, max_abs};
use faer::Mat;
use faer::linalg::solvers::Solve;
use rayon::prelude::*;

#[derive(Clone, Debug)]
struct State {
    q: Vec<c64>,
    s: c64,
}

struct Tracker<'a> {
    sys: AeroelasticSystem<'a>,
    sweep: &'a Sweep,
    opts: &'a FlutterOptions,
    mode: usize,
    norms: (f64, f64, f64),
}

/// Outcome of a Newton solve: the converged state and its iteration count, or the residual history.
/// Upper bound on the continuation steps of one stage of one branch.
const MAX_STEPS: usize = 200_000;

type NewtonResult = Result<Result<(State, usize), Vec<f64>>, FlutterError>;

impl Tracker<'_> {
    fn apply(&self, s: c64, fp: FlightPoint, lambda: f64, q: &[c64]) -> Result<Vec<c64>, FlutterError> {
        let a = self.sys.matrix(s, fp, lambda)?;
        let n = q.len();
        Ok((0..n).map(|i| (0..n).map(|j| a[(i, j)] * q[j]).sum()).collect())
    }

    fn newton(&self, fp: FlightPoint, lambda: f64, guess: &State) -> NewtonResult {
        let n = self.sys.size();
        let w = self.sys.structure.mass();
        let (mut q, mut s) = (guess.q.clone(), guess.s);
        let mut history = Vec::new();
        for it in 1..=self.opts.max_newton_iterations {
            let a = self.sys.matrix(s, fp, lambda)?;
            let r1: Vec<c64> = (0..n).map(|i| (0..n).map(|j| a[(i, j)] * q[j]).sum()).collect();
            let wq: Vec<c64> = (0..n).map(|i| (0..n).map(|j| q[j] * w[(i, j)]).sum()).collect();
            let r2: c64 = q.iter().zip(&wq).map(|(x, y)| x * y).sum::<c64>() * 0.5 - 1.0;
            let (kn, cn, mn) = self.norms;
            let sn = s.norm();
            let scale = kn + cn * sn + mn * sn * sn;
            let qn = q.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
            let res = r1.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt() / (scale * qn) + r2.norm();
            if !res.is_finite() {
                history.push(res);
                return Ok(Err(history));
            }
            history.push(res);
            // Residual at round-off: converged even where the Jacobian is nearly singular
            // (two roots meeting), where the Newton steps stop shrinking.
            if res <= 1e-14 {
                return Ok(Ok((State { q, s }, it)));
            }
            let h = 1e-7 * sn.max(1e-3 * (kn / mn).sqrt());
            let dsig = {
                let p = self.apply(s + h, fp, lambda, &q)?;
                let m = self.apply(s - h, fp, lambda, &q)?;
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect::<Vec<_>>()
            };
            let dome = {
                let p = self.apply(s + c64::new(0.0, h), fp, lambda, &q)?;
                let m = self.apply(s - c64::new(0.0, h), fp, lambda, &q)?;
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect::<Vec<_>>()
            };
            // Real Jacobian in the unknowns [Re q, Im q, σ, ω].
            let dim = 2 * n + 2;
            let mut jac = Mat::<f64>::zeros(dim, dim);
            let mut rhs = Mat::<f64>::zeros(dim, 1);
            for i in 0..n {
                for j in 0..n {
                    let (ar, ai) = (a[(i, j)].re, a[(i, j)].im);
                    jac[(i, j)] = ar;
                    jac[(i, n + j)] = -ai;
                    jac[(n + i, j)] = ai;
                    jac[(n + i, n + j)] = ar;
                }
                jac[(i, 2 * n)] = dsig[i].re;
                jac[(n + i, 2 * n)] = dsig[i].im;
                jac[(i, 2 * n + 1)] = dome[i].re;
                jac[(n + i, 2 * n + 1)] = dome[i].im;
                rhs[(i, 0)] = -r1[i].re;
                rhs[(n + i, 0)] = -r1[i].im;
            }
            for j in 0..n {
                jac[(2 * n, j)] = wq[j].re;
                jac[(2 * n, n + j)] = -wq[j].im;
                jac[(2 * n + 1, j)] = wq[j].im;
                jac[(2 * n + 1, n + j)] = wq[j].re;
            }
            rhs[(2 * n, 0)] = -r2.re;
            rhs[(2 * n + 1, 0)] = -r2.im;
            let dx = jac.partial_piv_lu().solve(&rhs);
            if (0..dim).any(|i| !dx[(i, 0)].is_finite()) {
                return Ok(Err(history));
            }
            for i in 0..n {
                q[i] += c64::new(dx[(i, 0)], dx[(n + i, 0)]);
            }
            let ds = c64::new(dx[(2 * n, 0)], dx[(2 * n + 1, 0)]);
            s += ds;
            let dq = (0..n).map(|i| dx[(i, 0)].powi(2) + dx[(n + i, 0)].powi(2)).sum::<f64>().sqrt();
            let tol = self.opts.tolerance;
            if ds.norm() <= tol * s.norm().max(1e-12) && dq <= tol * qn.max(1e-300) {
                return Ok(Ok((State { q, s }, it)));
            }
        }
        Ok(Err(history))
    }

    /// Continue from `start` at μ0 through the increasing `targets`; `at(μ)` gives the flight
    /// point and aerodynamic scale; `accept(μ, state, is_target)` sees every accepted step.
    fn continuation(
        &self,
        mu0: f64,
        start: State,
        targets: &[f64],
        at: impl Fn(f64) -> (FlightPoint, f64),
        mut accept: impl FnMut(f64, &State, bool) -> Result<(), FlutterError>,
    ) -> Result<(), FlutterError> {
        let end = *targets.last().expect("targets are not empty");
        let range = end - mu0;
        let (h_max, h_min) = (range / 20.0, range * 1e-7);
        let mut h = range / 50.0;
        let (mut mu, mut cur) = (mu0, start);
        let mut prev: Option<(f64, State)> = None;
        let mut next_target = 0;
        let mut steps = 0_usize;
        while next_target < targets.len() {
            steps += 1;
            if steps > MAX_STEPS {
                return Err(FlutterError::NonConvergence {
                    method: "root tracking",
                    mode: self.mode,
                    parameter_name: parameter_name(self.sweep),
                    parameter: mu,
                    iterations: steps,
                    residuals: vec![],
                    reason: format!("more than {MAX_STEPS} continuation steps"),
                });
            }
            let target = targets[next_target];
            let mu_next = (mu + h).min(target);
            let step = mu_next - mu;
            let guess = match &prev {
                Some((mp, sp)) => {
                    let f = step / (mu - mp);
                    State {
                        q: cur.q.iter().zip(&sp.q).map(|(a, b)| a + (a - b) * f).collect(),
                        s: cur.s + (cur.s - sp.s) * f,
                    }
                }
                None => cur.clone(),
            };
            let (fp, lambda) = at(mu_next);
            let outcome = self.newton(fp, lambda, &guess)?;
            let ok = match &outcome {
                Ok((st, it)) => {
                    let moved = (st.s - cur.s).norm() <= self.opts.max_relative_step * cur.s.norm().max(st.s.norm());
                    let same = mac(&st.q, &cur.q) >= 0.9;
                    moved && same && *it <= self.opts.max_newton_iterations.min(12)
                }
                Err(_) => false,
            };
            let at_min = step <= h_min * (1.0 + 1e-9);
            let mut outcome = outcome;
            let mut mu_next = mu_next;
            if at_min && outcome.is_err() {
                // Newton is stuck at the smallest step, typically on a double root where two
                // branches meet (the Jacobian is singular there): leap over it.
                for leap in [1e1, 1e2, 1e3, 1e4] {
                    let m = (mu + h_min * leap).min(target);
                    let (fp, lambda) = at(m);
                    if let Ok(found) = self.newton(fp, lambda, &cur)? {
                        outcome = Ok(found);
                        mu_next = m;
                        break;
                    }
                    if m == target {
                        break;
                    }
                }
            }
            if ok || at_min {
                let Ok((st, it)) = outcome else {
                    let Err(history) = outcome else { unreachable!() };
                    return Err(FlutterError::NonConvergence {
                        method: "root tracking",
                        mode: self.mode,
                        parameter_name: if lambda < 1.0 { "aerodynamic scale λ" } else { parameter_name(self.sweep) },
                        parameter: mu_next,
                        iterations: history.len(),
                        residuals: history.iter().rev().take(5).rev().copied().collect(),
                        reason: format!("Newton failed at the smallest continuation step ({step:e})"),
                    });
                };
                let hit = mu_next == target;
                if hit {
                    next_target += 1;
                }
                accept(mu_next, &st, hit)?;
                prev = Some((mu, cur));
                mu = mu_next;
                cur = st;
                if !ok {
                    // Accepted at the smallest step (e.g. where two roots meet on the real axis):
                    // step out of the difficulty quickly.
                    h = (h * 4.0).min(h_max);
                } else if it <= 4 {
                    h = (h * 1.5).min(h_max);
                }
            } else {
                h = (step * 0.5).max(h_min);
            }
        }
        Ok(())
    }

    fn root(&self, t: f64, st: &State) -> RootPoint {
        RootPoint { parameter: t, point: self.sweep.point(t), s: st.s, shape: st.q.clone() }
    }

    fn branch(
        &self,
        start: (c64, Vec<c64>),
        zero_frequency: f64,
    ) -> Result<(Branch, Vec<Crossing>, Vec<String>), FlutterError> {
        let params = self.sweep.parameters();
        let t0 = params[0];
        let mut q = start.1.clone();
        normalize(&mut q, self.sys.structure.mass());
        let vac = State { q, s: start.0 };
        // Stage 1: switch the aerodynamics on at the first sweep point.
        let fp0 = self.sweep.point(t0);
        let mut at_t0 = None;
        self.continuation(
            0.0,
            vac,
            &[1.0],
            |l| (fp0, l),
            |_, st, hit| {
                if hit {
                    at_t0 = Some(st.clone());
                }
                Ok(())
            },
        )?;
        let first = at_t0.expect("continuation reaches its last target");
        let mut warnings = Vec::new();
        if super::unstable(first.s) {
            warnings.push(format!(
                "mode {} is already unstable at the start of the sweep ({} = {t0})",
                self.mode,
                parameter_name(self.sweep)
            ));
        }
        // Stage 2: along the sweep.
        let mut points = vec![self.root(t0, &first)];
        let mut crossings = Vec::new();
        let mut last = (t0, first.clone());
        let along = self.continuation(
            t0,
            first,
            &params[1..],
            |t| (self.sweep.point(t), 1.0),
            |t, st, hit| {
                let (ta, sa) = &last;
                if let Some(kind) = crossing_kind(sa.s, st.s, zero_frequency) {
                    let (ra, rb) = (self.root(*ta, sa), self.root(t, st));
                    let root = if self.opts.refine_crossings {
                        locate_crossing(*ta, &ra, t, &rb, 1e-12, |tm, a, b, w| {
                            let guess = interpolate(a, b, w, self.sweep);
                            let mut g = State { q: guess.shape, s: guess.s };
                            normalize(&mut g.q, self.sys.structure.mass());
                            match self.newton(self.sweep.point(tm), 1.0, &g)? {
                                Ok((st, _)) => Ok(self.root(tm, &st)),
                                Err(h) => Err(FlutterError::NonConvergence {
                                    method: "root tracking",
                                    mode: self.mode,
                                    parameter_name: parameter_name(self.sweep),
                                    parameter: tm,
                                    iterations: h.len(),
                                    residuals: h,
                                    reason: "Newton failed while locating a damping crossing".into(),
                                }),
                            }
                        })?
                    } else {
                        let w = sa.s.re / (sa.s.re - st.s.re);
                        interpolate(&ra, &rb, w, self.sweep)
                    };
                    crossings.push(Crossing { mode: self.mode, kind, root, refined: self.opts.refine_crossings });
                }
                if hit {
                    points.push(self.root(t, st));
                }
                last = (t, st.clone());
                Ok(())
            },
        );
        match along {
            Ok(()) => {}
            // A branch that cannot be continued (typically one reaching the real axis, where the
            // PK approximation of tabulated or Theodorsen aerodynamics is not smooth) ends there;
            // what was found up to that point stands.
            Err(FlutterError::NonConvergence { parameter, residuals, .. }) => {
                let last = residuals.last().copied().unwrap_or(f64::NAN);
                warnings.push(format!(
                    "the branch of mode {} ends at {} = {parameter:.6}: Newton did not converge there (residual {last:.1e}); \
                     typically the root reaches the real axis, where the PK approximation of non-rational \
                     aerodynamics is not smooth (the PK method follows such roots further)",
                    self.mode,
                    parameter_name(self.sweep)
                ));
            }
            Err(e) => return Err(e),
        }
        Ok((Branch { mode: self.mode, vacuum_root: start.0, points }, crossings, warnings))
    }
}

/// Flutter by non-linear root tracking along `sweep`; `progress` is called once per branch done.
pub fn root_tracking(
    sys: &AeroelasticSystem,
    sweep: &Sweep,
    opts: &FlutterOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<FlutterSolution, FlutterError> {
    let (roots, zero_frequency) = start(sys, sweep)?;
    let norm = |a: &RMat| max_abs(a);
    let st = sys.structure;
    let norms = (norm(st.stiffness()), norm(st.damping()), norm(st.mass()));
    let results: Vec<_> = roots
        .par_iter()
        .enumerate()
        .map(|(i, r)| {
            let tracker = Tracker { sys: *sys, sweep, opts, mode: i + 1, norms };
            let out = tracker.branch(r.clone(), zero_frequency);
            progress();
            out
        })
        .collect();
    let mut solution =
        FlutterSolution { method: Method::RootTracking, branches: vec![], crossings: vec![], warnings: vec![] };
    for r in results {
        let (b, c, w) = r?;
        solution.branches.push(b);
        solution.crossings.extend(c);
        solution.warnings.extend(w);
    }
    sort_crossings(&mut solution.crossings);
    Ok(solution)
}
