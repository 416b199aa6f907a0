//! Gradient-free optimisation for design and model updating: a real-coded genetic algorithm
//! (metaheuristics-nature's RGA, fitness evaluated in parallel by rayon, seeded so that a design
//! is reproducible) and the Nelder–Mead simplex (argmin) for local refinement, alone or after the
//! genetic search ([`genetic_then_local`]).
//!
//! Costs are minimised. A cost that is not finite (a design that cannot be evaluated) counts as
//! `f64::MAX`, so the search moves away from it instead of failing. The local search respects the
//! bounds by a penalty.

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use metaheuristics_nature::{Bounded, ObjFunc, Rga, Solver};
use thiserror::Error as ThisError;

/// Why an optimisation could not run.
#[derive(Debug, ThisError, Clone, PartialEq)]
#[non_exhaustive]
pub enum OptimizeError {
    /// Bad bounds or options.
    #[error("optimisation: {0}")]
    Invalid(String),
    /// The local search failed.
    #[error("optimisation: the local search failed: {0}")]
    Local(String),
}

/// Options of the genetic search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneticOptions {
    /// Population size.
    pub population: usize,
    /// Number of generations.
    pub generations: u64,
    /// Random seed (the same seed gives the same design).
    pub seed: u64,
    /// Crossover probability.
    pub crossover: f64,
    /// Mutation probability.
    pub mutation: f64,
}

impl Default for GeneticOptions {
    fn default() -> Self {
        Self { population: 60, generations: 150, seed: 1, crossover: 0.95, mutation: 0.05 }
    }
}

/// The best design found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Design variables.
    pub x: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// Best cost after every generation (genetic) or iteration (local).
    pub history: Vec<f64>,
}

fn check_bounds(bounds: &[[f64; 2]]) -> Result<(), OptimizeError> {
    if bounds.is_empty() {
        return Err(OptimizeError::Invalid("no design variables".into()));
    }
    for (i, [lo, hi]) in bounds.iter().enumerate() {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(OptimizeError::Invalid(format!(
                "design variable {i}: bounds must be finite with lower < upper, got [{lo}, {hi}]"
            )));
        }
    }
    Ok(())
}

fn sane(c: f64) -> f64 {
    if c.is_finite() { c } else { f64::MAX }
}

struct Objective<'a, F> {
    bounds: Vec<[f64; 2]>,
    cost: &'a F,
}

impl<F: Fn(&[f64]) -> f64 + Sync + Send> Bounded for Objective<'_, F> {
    fn bound(&self) -> &[[f64; 2]] {
        &self.bounds
    }
}

impl<F: Fn(&[f64]) -> f64 + Sync + Send> ObjFunc for Objective<'_, F> {
    type Ys = f64;
    fn fitness(&self, xs: &[f64]) -> f64 {
        sane((self.cost)(xs))
    }
}

/// Minimise `cost` over the box `bounds` by the real-coded genetic algorithm.
pub fn genetic<F>(cost: &F, bounds: &[[f64; 2]], options: &GeneticOptions) -> Result<Optimum, OptimizeError>
where
    F: Fn(&[f64]) -> f64 + Sync + Send,
{
    check_bounds(bounds)?;
    let o = options;
    if o.population < 4 || o.generations == 0 {
        return Err(OptimizeError::Invalid(format!(
            "need a population ≥ 4 and ≥ 1 generation, got {} and {}",
            o.population, o.generations
        )));
    }
    for (what, p) in [("crossover", o.crossover), ("mutation", o.mutation)] {
        if !(0.0..=1.0).contains(&p) {
            return Err(OptimizeError::Invalid(format!("the {what} probability must be in [0, 1], got {p}")));
        }
    }
    let mut history = Vec::with_capacity(o.generations as usize);
    let generations = o.generations;
    let solver =
        Solver::build(Rga::new().cross(o.crossover).mutate(o.mutation), Objective { bounds: bounds.to_vec(), cost })
            .seed(o.seed)
            .pop_num(o.population)
            .task(move |ctx| ctx.r#gen >= generations)
            .callback(|ctx| history.push(ctx.best.get_eval()))
            .solve();
    let (x, c) = solver.as_best();
    Ok(Optimum { x: x.to_vec(), cost: *c, history })
}

struct Local<'a, F> {
    cost: &'a F,
    bounds: Option<&'a [[f64; 2]]>,
}

impl<F: Fn(&[f64]) -> f64> CostFunction for Local<'_, F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
        if let Some(b) = self.bounds
            && p.iter().zip(b).any(|(x, [lo, hi])| x < lo || x > hi)
        {
            return Ok(f64::MAX);
        }
        Ok(sane((self.cost)(p)))
    }
}

/// Minimise `cost` from `x0` by Nelder–Mead with initial simplex steps `step` (one per
/// variable), stopping when the standard deviation of the simplex costs is below `tolerance` or
/// after `max_iterations`; `bounds`, when given, are enforced by a penalty.
pub fn nelder_mead<F>(
    cost: &F,
    x0: &[f64],
    step: &[f64],
    bounds: Option<&[[f64; 2]]>,
    tolerance: f64,
    max_iterations: u64,
) -> Result<Optimum, OptimizeError>
where
    F: Fn(&[f64]) -> f64,
{
    if x0.is_empty() || step.len() != x0.len() || x0.iter().chain(step).any(|v| !v.is_finite()) {
        return Err(OptimizeError::Invalid(format!(
            "Nelder–Mead needs a finite start and one finite step per variable, got {} and {}",
            x0.len(),
            step.len()
        )));
    }
    if let Some(b) = bounds {
        check_bounds(b)?;
        if b.len() != x0.len() {
            return Err(OptimizeError::Invalid("one bound per design variable".into()));
        }
    }
    let mut simplex = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut v = x0.to_vec();
        v[i] += step[i];
        if let Some(b) = bounds
            && v[i] > b[i][1]
        {
            v[i] = x0[i] - step[i];
        }
        simplex.push(v);
    }
    let solver =
        NelderMead::new(simplex).with_sd_tolerance(tolerance).map_err(|e| OptimizeError::Invalid(e.to_string()))?;
    let res = Executor::new(Local { cost, bounds }, solver)
        .configure(|s| s.max_iters(max_iterations))
        .run()
        .map_err(|e| OptimizeError::Local(e.to_string()))?;
    let st = res.state();
    let x = st.best_param.clone().unwrap_or_else(|| x0.to_vec());
    Ok(Optimum { cost: sane(cost(&x)), x, history: vec![st.best_cost] })
}

/// The genetic search followed by a Nelder–Mead refinement of its best design (steps of 2 % of
/// the bound widths).
pub fn genetic_then_local<F>(
    cost: &F,
    bounds: &[[f64; 2]],
    options: &GeneticOptions,
    local_iterations: u64,
) -> Result<Optimum, OptimizeError>
where
    F: Fn(&[f64]) -> f64 + Sync + Send,
{
    let g = genetic(cost, bounds, options)?;
    let step: Vec<f64> = bounds.iter().map(|[lo, hi]| 0.02 * (hi - lo)).collect();
    let l = nelder_mead(cost, &g.x, &step, Some(bounds), 1e-12, local_iterations)?;
    let mut history = g.history;
    if l.cost < g.cost {
        history.push(l.cost);
        Ok(Optimum { x: l.x, cost: l.cost, history })
    } else {
        Ok(Optimum { x: g.x, cost: g.cost, history })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rastrigin(x: &[f64]) -> f64 {
        10.0 * x.len() as f64 + x.iter().map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos()).sum::<f64>()
    }

    #[test]
    fn genetic_search_finds_the_global_minimum_of_rastrigin_reproducibly() {
        // Rastrigin in 3-D: global minimum 0 at the origin among ~10⁴ local minima in the box.
        let bounds = [[-5.12, 5.12]; 3];
        let o = GeneticOptions { population: 80, generations: 200, seed: 7, ..Default::default() };
        let a = genetic_then_local(&rastrigin, &bounds, &o, 500).unwrap();
        assert!(a.cost < 1e-8, "cost {}", a.cost);
        assert!(a.x.iter().all(|v| v.abs() < 1e-4), "{:?}", a.x);
        // The same seed gives the same design, bit for bit (parallel evaluation notwithstanding).
        let b = genetic_then_local(&rastrigin, &bounds, &o, 500).unwrap();
        assert_eq!(a.x, b.x);
        // The best cost never increases along the generations.
        assert!(a.history.windows(2).all(|w| w[1] <= w[0]));
    }

    #[test]
    fn nelder_mead_converges_on_rosenbrock_and_respects_bounds() {
        let rosen = |x: &[f64]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
        let r = nelder_mead(&rosen, &[-1.2, 1.0], &[0.1, 0.1], None, 1e-14, 2000).unwrap();
        assert!((r.x[0] - 1.0).abs() < 1e-5 && (r.x[1] - 1.0).abs() < 1e-5, "{:?}", r.x);
        // With the upper bound x₀ ≤ 0.5 the minimum moves onto the bound.
        let b = [[-2.0, 0.5], [-2.0, 2.0]];
        let r = nelder_mead(&rosen, &[-1.2, 1.0], &[0.1, 0.1], Some(&b), 1e-14, 4000).unwrap();
        assert!(r.x[0] <= 0.5 && (r.x[0] - 0.5).abs() < 1e-3 && (r.x[1] - 0.25).abs() < 2e-3, "{:?}", r.x);
    }

    #[test]
    fn bad_options_are_refused() {
        let f = |x: &[f64]| x[0];
        assert!(genetic(&f, &[[1.0, 0.0]], &GeneticOptions::default()).is_err());
        assert!(genetic(&f, &[], &GeneticOptions::default()).is_err());
        assert!(genetic(&f, &[[0.0, 1.0]], &GeneticOptions { population: 2, ..Default::default() }).is_err());
        assert!(nelder_mead(&f, &[0.0], &[], None, 1e-8, 10).is_err());
        // A cost that cannot be evaluated everywhere is avoided, not fatal.
        let g = |x: &[f64]| if x[0] < 0.0 { f64::NAN } else { (x[0] - 0.3).powi(2) };
        let r = genetic(&g, &[[-1.0, 1.0]], &GeneticOptions { generations: 60, ..Default::default() }).unwrap();
        assert!((r.x[0] - 0.3).abs() < 1e-2, "{:?}", r.x);
    }
}
