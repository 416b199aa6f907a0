//! Pseudo-time marching to steady state: local time steps by CFL and explicit multistage
//! Runge–Kutta.
//!
//! Δt_i = CFL · V_i / Σ_f (|ū·S_f| + c̄ |S_f|), with ū, c̄ from the mean of the two cells (the
//! cell itself on boundary faces).
//!
//! - [`RkScheme::Jameson5`]: Jameson's hybrid five-stage scheme (Jameson, Schmidt & Turkel
//!   1981; Jameson 1985): U⁽ᵏ⁾ = U⁽⁰⁾ − α_k Δt/V (Q(U⁽ᵏ⁻¹⁾) + D_k), α = (1/4, 1/6, 3/8, 1/2, 1),
//!   with the dissipative part evaluated at stages 1, 3, 5 only and blended,
//!   D_k = β_k D(U⁽ᵏ⁻¹⁾) + (1 − β_k) D_{k−1}, β = (1, 0, 0.56, 0, 0.44);
//! - [`RkScheme::Rk4`]: the classical four-stage Runge–Kutta scheme.
//!
//! Convergence is measured by the L2 norm of the density residual per unit volume,
//! ‖R_ρ/V‖₂ = √(Σ_i (R_ρ,i/V_i)² / N), of the state at the start of each iteration.

use super::EulerSolver;
use crate::error::CfdError;
use crate::gas::{Cons, is_physical};
use rayon::prelude::*;

/// The multistage scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RkScheme {
    /// Jameson's hybrid five-stage scheme.
    #[default]
    Jameson5,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
}

/// Controls of the steady-state iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TimeStepping {
    /// The multistage scheme.
    pub scheme: RkScheme,
    /// CFL number of the local time steps.
    pub cfl: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Converged when the density residual has dropped by this factor from the first iteration.
    pub tolerance: f64,
    /// Converged also when the density residual is below this absolute value.
    pub absolute_tolerance: f64,
    /// On a non-physical state: restart the iteration with the CFL times this factor (in 0..1);
    /// `None` returns the error at once.
    pub cfl_reduction: Option<f64>,
    /// The most CFL reductions in one run.
    pub max_reductions: usize,
}

impl Default for TimeStepping {
    /// Jameson5, CFL 2.5, 10 000 iterations, drop 1e-8, absolute 1e-14, no CFL reduction.
    fn default() -> Self {
        TimeStepping {
            scheme: RkScheme::Jameson5,
            cfl: 2.5,
            max_iterations: 10_000,
            tolerance: 1e-8,
            absolute_tolerance: 1e-14,
            cfl_reduction: None,
            max_reductions: 10,
        }
    }
}

impl TimeStepping {
    /// Default controls with the given scheme, CFL, iteration limit and tolerance.
    pub fn new(scheme: RkScheme, cfl: f64, max_iterations: usize, tolerance: f64) -> Self {
        TimeStepping { scheme, cfl, max_iterations, tolerance, ..TimeStepping::default() }
    }

    fn validate(&self) -> Result<(), CfdError> {
        if !(self.cfl.is_finite() && self.cfl > 0.0) {
            return Err(CfdError::Input { name: "cfl", value: self.cfl, reason: "must be finite and > 0" });
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(CfdError::Input { name: "tolerance", value: self.tolerance, reason: "must be in (0, 1)" });
        }
        if !(self.absolute_tolerance >= 0.0) {
            return Err(CfdError::Input {
                name: "absolute_tolerance",
                value: self.absolute_tolerance,
                reason: "must be ≥ 0",
            });
        }
        if let Some(r) = self.cfl_reduction
            && !(r > 0.0 && r < 1.0)
        {
            return Err(CfdError::Input { name: "cfl_reduction", value: r, reason: "must be in (0, 1)" });
        }
        Ok(())
    }
}

/// The outcome of a converged run.
#[derive(Debug, Clone, PartialEq)]
pub struct Convergence {
    /// Iterations done.
    pub iterations: usize,
    /// ‖R_ρ/V‖₂ at the start of each iteration (and of the final state, last).
    pub history: Vec<f64>,
    /// The CFL number in use at the end (lower than requested after reductions).
    pub cfl: f64,
}

impl Convergence {
    /// Final over first density residual.
    pub fn drop(&self) -> f64 {
        self.history.last().copied().unwrap_or(0.0) / self.history.first().copied().unwrap_or(1.0)
    }
}

const JAMESON_ALPHA: [f64; 5] = [0.25, 1.0 / 6.0, 0.375, 0.5, 1.0];
const JAMESON_BETA: [f64; 5] = [1.0, 0.0, 0.56, 0.0, 0.44];

impl EulerSolver {
    /// ‖R_ρ/V‖₂ of the current state.
    pub fn density_residual(&mut self) -> f64 {
        let u = self.u.clone();
        let r = self.residual(&u);
        self.norm(&r)
    }

    fn norm(&self, r: &[Cons]) -> f64 {
        let v = &self.setup.cells.volumes;
        let s: f64 = r.iter().zip(v).map(|(r, v)| (r[0] / v).powi(2)).sum();
        (s / r.len() as f64).sqrt()
    }

    /// Local time steps Δt_i / V_i for the CFL number `cfl`.
    fn time_steps(&mut self, cfl: f64) -> Vec<f64> {
        let s = &self.setup;
        let mesh = &s.mesh;
        let (own, nei) = (mesh.owner(), mesh.neighbour());
        let ni = mesh.n_internal_faces();
        let gas = s.gas;
        let prim: Vec<_> = self.u.par_iter().map(|c| gas.prim(c)).collect();
        (0..mesh.n_cells())
            .into_par_iter()
            .map(|c| {
                let mut lam = 0.0;
                for &f in mesh.cell_faces(c) {
                    let sv = s.faces.area_vectors[f];
                    let w = if f < ni {
                        let k = if own[f] == c { nei[f] } else { own[f] };
                        std::array::from_fn(|q| 0.5 * (prim[c][q] + prim[k][q]))
                    } else {
                        prim[c]
                    };
                    let un = (w[1] * sv.x + w[2] * sv.y + w[3] * sv.z).abs();
                    lam += un + gas.sound_speed(&w) * sv.length();
                }
                cfl / lam
            })
            .collect()
    }

    /// First cell (lowest index) whose state is not physical.
    fn check_state(&self, u: &[Cons], iteration: usize) -> Result<(), CfdError> {
        let gas = self.setup.gas;
        match (0..u.len()).into_par_iter().find_first(|&c| !is_physical(&gas.prim(&u[c]))) {
            None => Ok(()),
            Some(c) => {
                let w = gas.prim(&u[c]);
                Err(CfdError::NonPhysical {
                    iteration,
                    cell: c,
                    centroid: self.setup.cells.centroids[c],
                    density: w[0],
                    pressure: w[4],
                })
            }
        }
    }

    /// One multistage iteration from the current state with time steps `dt` (Δt/V); returns
    /// the residual of the initial state. The state is updated only if every stage is physical.
    fn step(&mut self, dt: &[f64], scheme: RkScheme, iteration: usize) -> Result<Vec<Cons>, CfdError> {
        let n = self.u.len();
        let u0 = self.u.clone();
        let mut q = vec![[0.0; 5]; n];
        let mut dnew = vec![[0.0; 5]; n];
        let mut d = vec![[0.0; 5]; n];
        let mut cur = u0.clone();
        let mut r0 = Vec::new();
        match scheme {
            RkScheme::Jameson5 => {
                for k in 0..5 {
                    let beta = JAMESON_BETA[k];
                    if beta > 0.0 {
                        self.setup.evaluate(&mut self.ws, &cur, &mut q, Some(&mut dnew));
                        if k == 0 {
                            d.clone_from(&dnew);
                        } else {
                            d.par_iter_mut()
                                .zip(&dnew)
                                .for_each(|(a, b)| *a = std::array::from_fn(|m| beta * b[m] + (1.0 - beta) * a[m]));
                        }
                    } else {
                        self.setup.evaluate(&mut self.ws, &cur, &mut q, None);
                    }
                    if k == 0 {
                        r0 = q.iter().zip(&d).map(|(a, b)| std::array::from_fn(|m| a[m] + b[m])).collect();
                    }
                    let a = JAMESON_ALPHA[k];
                    cur.par_iter_mut()
                        .enumerate()
                        .for_each(|(c, x)| *x = std::array::from_fn(|m| u0[c][m] - a * dt[c] * (q[c][m] + d[c][m])));
                    self.check_state(&cur, iteration)?;
                }
            }
            RkScheme::Rk4 => {
                let mut acc = vec![[0.0; 5]; n];
                for (k, (a, w)) in [(0.5, 1.0), (0.5, 2.0), (1.0, 2.0), (0.0, 1.0)].into_iter().enumerate() {
                    let r = self.residual(&cur);
                    if k == 0 {
                        r0 = r.clone();
                    }
                    acc.par_iter_mut().zip(&r).for_each(|(s, r)| *s = std::array::from_fn(|m| s[m] + w * r[m]));
                    if k < 3 {
                        cur.par_iter_mut()
                            .enumerate()
                            .for_each(|(c, x)| *x = std::array::from_fn(|m| u0[c][m] - a * dt[c] * r[c][m]));
                    } else {
                        cur.par_iter_mut()
                            .enumerate()
                            .for_each(|(c, x)| *x = std::array::from_fn(|m| u0[c][m] - dt[c] / 6.0 * acc[c][m]));
                    }
                    self.check_state(&cur, iteration)?;
                }
            }
        }
        self.u = cur;
        Ok(r0)
    }

    /// Marches to steady state. Returns the convergence history when the density residual
    /// dropped by `tolerance` (or below `absolute_tolerance`); otherwise
    /// [`CfdError::NotConverged`] with the history, or [`CfdError::NonPhysical`] naming the
    /// iteration, cell and centroid (after the allowed CFL reductions). Invalid controls and an
    /// unphysical initial state are errors before the first iteration.
    pub fn solve(&mut self, ts: &TimeStepping) -> Result<Convergence, CfdError> {
        ts.validate()?;
        self.check_state(&self.u.clone(), 0)?;
        let mut cfl = ts.cfl;
        let mut reductions = 0;
        let mut history = Vec::with_capacity(ts.max_iterations.min(100_000) + 1);
        let mut it = 0;
        while it < ts.max_iterations {
            let dt = self.time_steps(cfl);
            match self.step(&dt, ts.scheme, it) {
                Ok(r0) => {
                    let res = self.norm(&r0);
                    if !res.is_finite() {
                        return Err(self.check_state(&self.u.clone(), it).err().unwrap_or(CfdError::NonPhysical {
                            iteration: it,
                            cell: 0,
                            centroid: self.setup.cells.centroids[0],
                            density: f64::NAN,
                            pressure: f64::NAN,
                        }));
                    }
                    history.push(res);
                    if res <= ts.absolute_tolerance || res <= ts.tolerance * history[0] {
                        return Ok(Convergence { iterations: it, history, cfl });
                    }
                    it += 1;
                }
                Err(e) => match ts.cfl_reduction {
                    Some(f) if reductions < ts.max_reductions => {
                        reductions += 1;
                        cfl *= f;
                    }
                    _ => return Err(e),
                },
            }
        }
        let res = self.density_residual();
        history.push(res);
        let drop = res / history[0];
        if res <= ts.absolute_tolerance || drop <= ts.tolerance {
            return Ok(Convergence { iterations: it, history, cfl });
        }
        Err(CfdError::NotConverged { iterations: it, drop, tolerance: ts.tolerance, history })
    }
}
