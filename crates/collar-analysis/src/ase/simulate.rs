//! Time simulation of the aeroservoelastic loop with non-linear elements.
//!
//! The continuous part (structure, aerodynamic lags, actuators, sensor filters, an analog
//! controller) is integrated by diffsol's adaptive methods: the explicit Tsitouras 5(4) pair for
//! non-stiff systems, or the L-stable TR-BDF2 for stiff ones (fast actuators and filters next to slow structural modes). A digital controller is
//! updated at its sample instants `kT` from the sensor outputs; its command is applied `τ` later
//! and held (zero-order hold). The integrator is stopped exactly at every such discontinuity.
//!
//! Non-linear elements:
//!
//! - **actuator position limit** |δ| ≤ δ_max: the command is saturated, and the surface stops at
//!   the limit (δ̇ = δ̈ = 0 while the servo pushes outward; the servo's internal rate then decays
//!   by its own damping);
//! - **actuator rate limit** |δ̇| ≤ δ̇_max: the surface rate is clamped and the servo's rate state
//!   does not grow beyond it;
//! - **freeplay** of a generalized coordinate (a dead zone in its restoring force).
//!
//! The second-order servo is written in its physical states (δ, δ̇):
//! `δ̈ = ω² (sat(c) − δ) − 2ζω δ̇`.

use super::{AseError, AseModel, Controller, Lti, Measured, Plant};
use collar_core::flight::FlightPoint;
use collar_core::linalg::RMat;
use diffsol::{NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverConfig, OdeSolverMethod, OdeSolverStopReason, Vector};
use std::cell::RefCell;

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Explicit Tsitouras 5(4) with adaptive steps (non-stiff).
    #[default]
    Explicit,
    /// L-stable TR-BDF2 (second order, adaptive steps, Jacobian–vector products by finite
    /// differences) for stiff systems.
    Implicit,
}

/// Options of a time simulation.
#[derive(Debug, Clone)]
pub struct SimulationOptions {
    /// Final time in s.
    pub duration: f64,
    /// Output interval in s.
    pub output_step: f64,
    /// Relative tolerance of the adaptive step control.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// Initial generalized coordinates q(0) (default zero).
    pub initial_q: Vec<f64>,
    /// Initial generalized velocities q̇(0) (default zero).
    pub initial_q_dot: Vec<f64>,
    /// Stop with an error when |q| exceeds this bound (divergence), in the units of q.
    pub divergence_bound: f64,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            duration: 1.0,
            output_step: 1e-3,
            rtol: 1e-7,
            atol: 1e-10,
            integrator: Integrator::Explicit,
            initial_q: Vec::new(),
            initial_q_dot: Vec::new(),
            divergence_bound: f64::INFINITY,
        }
    }
}

/// Time histories of a simulation (rows = output times).
#[derive(Debug, Clone, Default)]
pub struct Simulation {
    /// Times in s.
    pub time: Vec<f64>,
    /// Generalized coordinates.
    pub q: Vec<Vec<f64>>,
    /// Generalized velocities.
    pub q_dot: Vec<Vec<f64>>,
    /// Surface deflections δ in rad (as the aircraft sees them, limits applied).
    pub delta: Vec<Vec<f64>>,
    /// Surface rates δ̇ in rad/s.
    pub delta_dot: Vec<Vec<f64>>,
    /// Actuator commands in rad.
    pub command: Vec<Vec<f64>>,
    /// Sensor outputs (after the filter).
    pub sensors: Vec<Vec<f64>>,
    /// Structural energy ½ q̇ᵀ M q̇ + ½ qᵀ K q in J.
    pub energy: Vec<f64>,
    /// Whether the run stopped early at the divergence bound.
    pub diverged: bool,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// The continuous right-hand side and its outputs.
struct System<'a> {
    model: &'a AseModel,
    plant: Plant,
    law: Option<(&'a Lti, bool)>, // (law, analog)
    /// An analog law with a non-zero feedthrough D_c (decided once, not per evaluation).
    law_feedthrough: bool,
    n_plant: usize,
    ac: Vec<Option<(f64, f64)>>, // second-order (ω, ζ) where limits apply
    m: RMat,
    k: RMat,
}

/// Everything derived at one state.
struct Eval {
    delta: Vec<f64>,
    delta_dot: Vec<f64>,
    command: Vec<f64>,
    y: Vec<f64>,
}

impl System<'_> {
    fn nc(&self) -> usize {
        self.plant.layout.controls
    }

    /// Effective actuator outputs and the derivatives of the actuator states.
    fn actuators(&self, x: &[f64], c: &[f64], dx: Option<&mut [f64]>) -> [Vec<f64>; 3] {
        let lay = &self.plant.layout;
        let nc = lay.controls;
        let mut out = [vec![0.0; nc], vec![0.0; nc], vec![0.0; nc]];
        let mut dxs: Vec<(usize, f64)> = Vec::new();
        let mut off = lay.actuator_start;
        for (i, act) in self.model.actuators.iter().enumerate() {
            let s = act.states();
            if let Some((w, z)) = self.ac[i] {
                // Controllable canonical states w1 = δ/ω², w2 = δ̇/ω².
                let w2 = w * w;
                let (d, dd) = (w2 * x[off], w2 * x[off + 1]);
                let pmax = act.position_limit.unwrap_or(f64::INFINITY);
                let rmax = act.rate_limit.unwrap_or(f64::INFINITY);
                let cs = c[i].clamp(-pmax, pmax);
                let de = d.clamp(-pmax, pmax);
                let dr = dd.clamp(-rmax, rmax);
                let at_stop = d.abs() >= pmax && dr * d.signum() > 0.0;
                let rate_eff = if at_stop { 0.0 } else { dr };
                let acc = w2 * (cs - de) - 2.0 * z * w * dd;
                let rate_limited = dd.abs() >= rmax && acc * dd.signum() > 0.0;
                let acc_eff = if at_stop || dd.abs() >= rmax { 0.0 } else { acc };
                out[0][i] = de;
                out[1][i] = rate_eff;
                out[2][i] = acc_eff;
                dxs.push((off, rate_eff / w2));
                dxs.push((off + 1, if rate_limited { 0.0 } else { acc / w2 }));
            } else {
                for (d, o) in out.iter_mut().enumerate() {
                    let mut v = act.d_out[d] * c[i];
                    for j in 0..s {
                        v += act.c_out[(d, j)] * x[off + j];
                    }
                    o[i] = v;
                }
                for r in 0..s {
                    let mut v = act.lti.b[(r, 0)] * c[i];
                    for j in 0..s {
                        v += act.lti.a[(r, j)] * x[off + j];
                    }
                    dxs.push((off + r, v));
                }
            }
            off += s;
        }
        if let Some(dx) = dx {
            for (i, v) in dxs {
                dx[i] = v;
            }
        }
        out
    }

    /// The right-hand side (into `dx` when given) and the outputs at a state; `held` is the
    /// command of a digital controller.
    fn eval(&self, x: &[f64], held: &[f64], mut dx: Option<&mut [f64]>) -> Eval {
        let lay = self.plant.layout;
        let (n, nc) = (lay.n, lay.controls);
        let nu = n + nc;
        let nx = 2 * n + lay.lags * nu;
        // The command: held (digital), C_c x_c (+ D_c y, computed after y when D_c ≠ 0).
        let law_d_nonzero = self.law_feedthrough;
        let mut c = vec![0.0; nc];
        match self.law {
            Some((l, true)) => {
                for (i, ci) in c.iter_mut().enumerate() {
                    *ci = (0..l.states()).map(|j| l.c[(i, j)] * x[self.n_plant + j]).sum();
                }
            }
            Some((_, false)) => c.copy_from_slice(held),
            None => {}
        }
        let mut pass = 0;
        loop {
            let [delta, delta_dot, delta_ddot] = self.actuators(x, &c, None);
            // q̈.
            let mut qdd = vec![0.0; n];
            for (i, v) in qdd.iter_mut().enumerate() {
                let mut acc = 0.0;
                for (j, xj) in x.iter().enumerate().take(nx) {
                    acc += self.plant.g_x[(i, j)] * xj;
                }
                for (d, vals) in [&delta, &delta_dot, &delta_ddot].iter().enumerate() {
                    for (jc, val) in vals.iter().enumerate() {
                        acc += self.plant.g_delta[(i, d * nc + jc)] * val;
                    }
                }
                *v = acc;
            }
            for f in &self.model.freeplay {
                let q = x[f.coordinate];
                let dz = if q > f.gap {
                    q - f.gap
                } else if q < -f.gap {
                    q + f.gap
                } else {
                    0.0
                };
                let force = f.stiffness * (q - dz);
                for (i, v) in qdd.iter_mut().enumerate() {
                    *v += self.plant.m_inv[(i, f.coordinate)] * force;
                }
            }
            // Sensors.
            let raw: Vec<f64> = self
                .model
                .sensors
                .iter()
                .map(|s| {
                    s.row
                        .iter()
                        .enumerate()
                        .map(|(i, p)| {
                            p * match s.measured {
                                Measured::Displacement => x[i],
                                Measured::Velocity => x[n + i],
                                Measured::Acceleration => qdd[i],
                            }
                        })
                        .sum()
                })
                .collect();
            let y: Vec<f64> = match &self.model.filter {
                None => raw.clone(),
                Some(f) => (0..f.outputs())
                    .map(|i| {
                        (0..f.states()).map(|j| f.c[(i, j)] * x[lay.filter_start + j]).sum::<f64>()
                            + (0..f.inputs()).map(|j| f.d[(i, j)] * raw[j]).sum::<f64>()
                    })
                    .collect(),
            };
            if law_d_nonzero && pass == 0 {
                // y does not depend on c here (checked at set-up): add D_c y and redo.
                let (l, _) = self.law.expect("law");
                for (i, ci) in c.iter_mut().enumerate() {
                    *ci += (0..y.len()).map(|j| l.d[(i, j)] * y[j]).sum::<f64>();
                }
                pass = 1;
                continue;
            }
            if let Some(dx) = dx.as_deref_mut() {
                dx[..n].copy_from_slice(&x[n..2 * n]);
                dx[n..2 * n].copy_from_slice(&qdd);
                for (l, rate) in self.plant.lag_rates.iter().enumerate() {
                    for i in 0..nu {
                        let row = 2 * n + l * nu + i;
                        let u_dot = if i < n { x[n + i] } else { delta_dot[i - n] };
                        dx[row] = u_dot - rate * x[row];
                    }
                }
                self.actuators(x, &c, Some(dx));
                if let Some(f) = &self.model.filter {
                    for i in 0..f.states() {
                        dx[lay.filter_start + i] =
                            (0..f.states()).map(|j| f.a[(i, j)] * x[lay.filter_start + j]).sum::<f64>()
                                + (0..f.inputs()).map(|j| f.b[(i, j)] * raw[j]).sum::<f64>();
                    }
                }
                if let Some((l, true)) = self.law {
                    for i in 0..l.states() {
                        dx[self.n_plant + i] = (0..l.states()).map(|j| l.a[(i, j)] * x[self.n_plant + j]).sum::<f64>()
                            + (0..y.len()).map(|j| l.b[(i, j)] * y[j]).sum::<f64>();
                    }
                }
            }
            return Eval { delta, delta_dot, command: c, y };
        }
    }

    fn energy(&self, x: &[f64]) -> f64 {
        let n = self.plant.layout.n;
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                e += 0.5 * (x[n + i] * self.m[(i, j)] * x[n + j] + x[i] * self.k[(i, j)] * x[j]);
            }
        }
        e
    }
}

fn max_abs(m: &RMat) -> f64 {
    collar_core::linalg::max_abs(m)
}

/// Simulate the loop at a flight point from the initial conditions in `options`.
pub fn simulate(
    model: &AseModel,
    fp: FlightPoint,
    controller: &Controller,
    options: &SimulationOptions,
) -> Result<Simulation, AseError> {
    model.check_controller(controller)?;
    let plant = model.plant(fp)?;
    let lay = plant.layout;
    let n = lay.n;
    let o = options;
    if !(o.duration.is_finite() && o.duration > 0.0 && o.output_step.is_finite() && o.output_step > 0.0) {
        return Err(AseError::Invalid(format!(
            "simulation: duration and output step must be > 0 s, got {} and {}",
            o.duration, o.output_step
        )));
    }
    if !(o.rtol > 0.0 && o.atol > 0.0) {
        return Err(AseError::Invalid("simulation: tolerances must be > 0".into()));
    }
    for (what, v) in [("initial q", &o.initial_q), ("initial q̇", &o.initial_q_dot)] {
        if !(v.is_empty() || v.len() == n) || v.iter().any(|x| !x.is_finite()) {
            return Err(AseError::Invalid(format!("simulation: {what} must have {n} finite entries, got {}", v.len())));
        }
    }
    let (law, digital) = match controller {
        Controller::Open => (None, None),
        Controller::Analog(l) => (Some((l, true)), None),
        Controller::Digital { law, period, delay } => (Some((law, false)), Some((law, *period, *delay))),
    };
    if let Some((l, true)) = law
        && max_abs(&l.d) > 0.0
        && max_abs(&plant.d) > 0.0
    {
        return Err(AseError::Invalid(
            "simulation: algebraic loop — the sensors feel the command directly (unfiltered accelerometers) and the \
             analog law has a feedthrough D; add a strictly proper sensor filter or remove D"
                .into(),
        ));
    }
    let n_plant = lay.total;
    let n_law = match law {
        Some((l, true)) => l.states(),
        _ => 0,
    };
    let dim = n_plant + n_law;
    let ac = model
        .actuators
        .iter()
        .map(|a| if a.position_limit.is_some() || a.rate_limit.is_some() { a.second_order } else { None })
        .collect();
    let sys = System {
        model,
        plant,
        law,
        law_feedthrough: law.is_some_and(|(l, analog)| analog && max_abs(&l.d) > 0.0),
        n_plant,
        ac,
        m: model.structure.mass().clone(),
        k: model.structure.stiffness().clone(),
    };
    let nc = sys.nc();
    let mut x0 = vec![0.0; dim];
    x0[..o.initial_q.len()].copy_from_slice(&o.initial_q);
    x0[n..n + o.initial_q_dot.len()].copy_from_slice(&o.initial_q_dot);

    // Held commands of a digital controller.
    let held = RefCell::new(vec![0.0; nc]);
    let evals = RefCell::new(0usize);

    let rhs = |x: &[f64], _p: &[f64], _t: f64, dx: &mut [f64]| {
        *evals.borrow_mut() += 1;
        sys.eval(x, &held.borrow(), Some(dx));
    };
    let x_init = x0.clone();
    let jac = |x: &[f64], _p: &[f64], _t: f64, v: &[f64], jv: &mut [f64]| {
        // Jacobian–vector product by a forward difference of the (piecewise smooth) right-hand side.
        let norm_x = x.iter().map(|a| a * a).sum::<f64>().sqrt();
        let norm_v = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm_v == 0.0 {
            jv.iter_mut().for_each(|a| *a = 0.0);
            return;
        }
        let eps = 1e-7 * (1.0 + norm_x) / norm_v;
        let xp: Vec<f64> = x.iter().zip(v).map(|(a, b)| a + eps * b).collect();
        let mut f0 = vec![0.0; x.len()];
        let h = held.borrow();
        sys.eval(x, &h, Some(&mut f0));
        sys.eval(&xp, &h, Some(jv));
        for (a, b) in jv.iter_mut().zip(&f0) {
            *a = (*a - b) / eps;
        }
    };
    let problem = OdeBuilder::<NalgebraMat<f64>>::new()
        .rtol(o.rtol)
        .atol([o.atol])
        .h0(o.output_step.min(1e-4))
        .rhs_implicit(rhs, jac)
        .init(move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&x_init), dim)
        .build()
        .map_err(|e| AseError::Simulation(format!("set-up failed: {e}")))?;
    let ctx = Run { sys: &sys, held: &held, digital, options: o, dim };
    let mut out = match o.integrator {
        Integrator::Explicit => {
            ctx.run(problem.tsit45().map_err(|e| AseError::Simulation(format!("Tsit45 start failed: {e}")))?)?
        }
        Integrator::Implicit => ctx.run(
            problem
                .tr_bdf2::<NalgebraLU<f64>>()
                .map_err(|e| AseError::Simulation(format!("TR-BDF2 start failed: {e}")))?,
        )?,
    };
    out.evaluations = *evals.borrow();
    Ok(out)
}

/// The event loop around an integrator.
struct Run<'a, 'b> {
    sys: &'a System<'b>,
    held: &'a RefCell<Vec<f64>>,
    digital: Option<(&'b Lti, f64, f64)>,
    options: &'a SimulationOptions,
    dim: usize,
}

impl Run<'_, '_> {
    fn record(&self, out: &mut Simulation, t: f64, x: &[f64]) {
        let n = self.sys.plant.layout.n;
        let e = self.sys.eval(x, &self.held.borrow(), None);
        out.time.push(t);
        out.q.push(x[..n].to_vec());
        out.q_dot.push(x[n..2 * n].to_vec());
        out.delta.push(e.delta);
        out.delta_dot.push(e.delta_dot);
        out.command.push(e.command);
        out.sensors.push(e.y);
        out.energy.push(self.sys.energy(x));
    }

    fn run<'p, Eqn, S>(&self, mut solver: S) -> Result<Simulation, AseError>
    where
        Eqn: diffsol::OdeEquations<T = f64, V = diffsol::NalgebraVec<f64>> + 'p,
        S: OdeSolverMethod<'p, Eqn>,
    {
        let o = self.options;
        let n = self.sys.plant.layout.n;
        let mut out = Simulation::default();
        // Every stop (outputs, samples) ends a step: the budget is the run's, not diffsol's default.
        *solver.config_mut().as_base_mut().maximum_number_timesteps = usize::MAX;
        let x0 = solver.state().y.clone_as_vec();
        self.record(&mut out, 0.0, &x0);
        let n_out = (o.duration / o.output_step).round() as usize;
        let mut k_out = 1usize;
        let mut k_sample = 0usize;
        let mut xc: Vec<f64> = self.digital.map(|(l, _, _)| vec![0.0; l.states()]).unwrap_or_default();
        let mut pending: Option<(f64, Vec<f64>)> = None;
        let tol = 1e-12 * o.duration;
        let out_time = |k: usize| if k >= n_out { o.duration } else { k as f64 * o.output_step };
        loop {
            // Digital events due now (at t): apply the pending command, then sample.
            let t = solver.state().t;
            let mut changed = false;
            if let Some((ta, c)) = &pending
                && (*ta - t).abs() <= tol
            {
                self.held.borrow_mut().copy_from_slice(c);
                pending = None;
                changed = true;
            }
            if let Some((law, period, delay)) = self.digital
                && ((k_sample as f64) * period - t).abs() <= tol
            {
                let x = solver.state().y.clone_as_vec();
                let y = self.sys.eval(&x, &self.held.borrow(), None).y;
                let nc = law.outputs();
                let c: Vec<f64> = (0..nc)
                    .map(|i| {
                        (0..law.states()).map(|j| law.c[(i, j)] * xc[j]).sum::<f64>()
                            + (0..y.len()).map(|j| law.d[(i, j)] * y[j]).sum::<f64>()
                    })
                    .collect();
                xc = (0..law.states())
                    .map(|i| {
                        (0..law.states()).map(|j| law.a[(i, j)] * xc[j]).sum::<f64>()
                            + (0..y.len()).map(|j| law.b[(i, j)] * y[j]).sum::<f64>()
                    })
                    .collect();
                if delay == 0.0 {
                    self.held.borrow_mut().copy_from_slice(&c);
                    changed = true;
                } else {
                    pending = Some((t + delay, c));
                }
                k_sample += 1;
            }
            if changed {
                // The right-hand side jumped: give the integrator its new derivative.
                let x = solver.state().y.clone_as_vec();
                let mut dx = vec![0.0; self.dim];
                self.sys.eval(&x, &self.held.borrow(), Some(&mut dx));
                let st = solver.state_mut();
                for (i, v) in dx.iter().enumerate() {
                    st.dy.set_index(i, *v);
                }
            }
            if k_out > n_out {
                break;
            }
            // Next stop: output, sample or application time.
            let mut next = out_time(k_out);
            if let Some((_, period, _)) = self.digital {
                next = next.min(k_sample as f64 * period);
            }
            if let Some((ta, _)) = &pending {
                next = next.min(*ta);
            }
            solver.set_stop_time(next).map_err(|e| AseError::Simulation(format!("at t = {t} s: {e}")))?;
            loop {
                match solver.step() {
                    Ok(OdeSolverStopReason::TstopReached) => break,
                    Ok(_) => {
                        let st = solver.state();
                        let bad = (0..self.dim).any(|i| !st.y.get_index(i).is_finite());
                        if bad {
                            return Err(AseError::Simulation(format!("the state became non-finite at t = {} s", st.t)));
                        }
                    }
                    Err(e) => {
                        return Err(AseError::Simulation(format!(
                            "the integrator failed at t = {} s: {e}",
                            solver.state().t
                        )));
                    }
                }
            }
            let x = solver.state().y.clone_as_vec();
            if (out_time(k_out) - next).abs() <= tol {
                self.record(&mut out, next, &x);
                k_out += 1;
            }
            if x[..n].iter().any(|v| !v.is_finite() || v.abs() > o.divergence_bound) {
                out.diverged = true;
                break;
            }
        }
        Ok(out)
    }
}
