//! Design of a proportional–integral flutter suppressor by optimisation (the thesis's §5.2).
//!
//! The law `c = (D_P + D_I/s) y` feeds the sensor outputs y (for the thesis's BACT study the
//! generalized coordinates themselves) back to the actuator commands. Its gains minimise
//!
//! ```text
//! J = Σ_b w_b · mean_i (g_b^cl(V_i) − g_b^target(V_i))²  +  λ Σ_k (x_k / s_k)²  +  P
//! ```
//!
//! — the closed-loop V–g diagram of the structural branches b matched to a target diagram over
//! the whole design speed range, the gains x_k (scaled by s_k) penalised, and a penalty
//! `P = 10³ Σ max(0, g)²` on every closed-loop root (structural or not: actuator, integrator and
//! aerodynamic-lag roots included) that is unstable at a speed up to the required flutter-free
//! speed. A target is usually the open-loop diagram for the branches that should not change and
//! the open-loop diagram stretched along the speed axis (`g(V / f)`, flutter moved from V_F to
//! f·V_F) for the flutter branch ([`stretched_target`]). The search is the seeded genetic
//! algorithm of [`crate::optimize`] followed by Nelder–Mead, so a design is reproducible from its
//! seed.

use super::sweep::{track, unstable};
use super::{AseError, AseModel, Controller, Lti};
use crate::optimize::{GeneticOptions, Optimum, genetic_then_local};
use collar_core::conventions::damping_g;
use faer::Mat;

/// What the PI design must achieve.
#[derive(Debug, Clone)]
pub struct PiDesignProblem {
    /// Fixed density in kg/m³.
    pub density: f64,
    /// Design speeds in m/s (increasing).
    pub speeds: Vec<f64>,
    /// Target damping g for each structural branch at each design speed.
    pub target: Vec<Vec<f64>>,
    /// Weight of each structural branch.
    pub weights: Vec<f64>,
    /// Gain-size penalty λ.
    pub gain_penalty: f64,
    /// Scale s_k of each gain in the penalty (D_P entries row-major, then D_I entries).
    pub gain_scale: Vec<f64>,
    /// Bounds of each gain (same order).
    pub bounds: Vec<[f64; 2]>,
    /// Every closed-loop root must be stable up to this speed (m/s).
    pub required_speed: f64,
}

/// A designed PI law and its cost.
#[derive(Debug, Clone)]
pub struct PiDesign {
    /// Proportional gains D_P (commands × sensors).
    pub proportional: Mat<f64>,
    /// Integral gains D_I (commands × sensors).
    pub integral: Mat<f64>,
    /// The optimisation record.
    pub optimum: Optimum,
}

impl PiDesign {
    /// The analog law.
    pub fn law(&self) -> Result<Lti, AseError> {
        Lti::proportional_integral(&self.proportional, &self.integral)
    }
}

/// The target `g(V / factor)` of a branch from its open-loop damping `g_open` on `speeds`
/// (linear interpolation; below the first speed the first value).
pub fn stretched_target(speeds: &[f64], g_open: &[f64], factor: f64) -> Vec<f64> {
    speeds
        .iter()
        .map(|&v| {
            let x = v / factor;
            match speeds.iter().position(|&s| s >= x) {
                Some(0) | None if x <= speeds[0] => g_open[0],
                None => g_open[g_open.len() - 1],
                Some(i) => {
                    let f = (x - speeds[i - 1]) / (speeds[i] - speeds[i - 1]);
                    g_open[i - 1] + f * (g_open[i] - g_open[i - 1])
                }
            }
        })
        .collect()
}

fn gains(x: &[f64], nc: usize, ny: usize) -> (Mat<f64>, Mat<f64>) {
    let dp = Mat::from_fn(nc, ny, |i, j| x[i * ny + j]);
    let di = Mat::from_fn(nc, ny, |i, j| x[nc * ny + i * ny + j]);
    (dp, di)
}

/// The cost J of a gain vector (`f64::INFINITY` where the closed loop cannot be evaluated).
pub fn pi_cost(model: &AseModel, problem: &PiDesignProblem, x: &[f64]) -> f64 {
    let (nc, ny) = (model.controls(), model.sensors().len());
    let (dp, di) = gains(x, nc, ny);
    let Ok(law) = Lti::proportional_integral(&dp, &di) else {
        return f64::INFINITY;
    };
    let Ok((roots, structural)) = track(model, &Controller::Analog(law), problem.density, &problem.speeds) else {
        return f64::INFINITY;
    };
    let ns = problem.speeds.len() as f64;
    let mut j = 0.0;
    for (b, &br) in structural.iter().enumerate() {
        let w = problem.weights.get(b).copied().unwrap_or(0.0);
        if w == 0.0 {
            continue;
        }
        let e: f64 = roots[br].iter().zip(&problem.target[b]).map(|(s, t)| (damping_g(*s) - t).powi(2)).sum();
        j += w * e / ns;
    }
    j += problem.gain_penalty * x.iter().zip(&problem.gain_scale).map(|(v, s)| (v / s).powi(2)).sum::<f64>();
    for branch in &roots {
        for (s, v) in branch.iter().zip(&problem.speeds) {
            if *v <= problem.required_speed && unstable(*s) {
                j += 1e3 * damping_g(*s).max(0.0).powi(2);
            }
        }
    }
    j
}

/// Design the PI law by the seeded genetic algorithm and a Nelder–Mead refinement.
pub fn design_pi(model: &AseModel, problem: &PiDesignProblem, options: &GeneticOptions) -> Result<PiDesign, AseError> {
    let (nc, ny) = (model.controls(), model.sensors().len());
    let nvar = 2 * nc * ny;
    let n = model.structure().size();
    if problem.bounds.len() != nvar || problem.gain_scale.len() != nvar {
        return Err(AseError::Invalid(format!(
            "PI design: {nc} commands × {ny} sensors give {nvar} gains (D_P then D_I, row-major); got {} bounds and {} scales",
            problem.bounds.len(),
            problem.gain_scale.len()
        )));
    }
    if problem.gain_scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(AseError::Invalid("PI design: gain scales must be > 0".into()));
    }
    if problem.target.len() != n
        || problem.target.iter().any(|t| t.len() != problem.speeds.len())
        || problem.weights.len() != n
    {
        return Err(AseError::Invalid(format!(
            "PI design: need a target damping per structural branch ({n}) at each of the {} speeds, and {n} weights",
            problem.speeds.len()
        )));
    }
    let cost = |x: &[f64]| pi_cost(model, problem, x);
    let optimum =
        genetic_then_local(&cost, &problem.bounds, options, 400).map_err(|e| AseError::Invalid(e.to_string()))?;
    if !optimum.cost.is_finite() || optimum.cost >= f64::MAX {
        return Err(AseError::Numerical(
            "PI design: no gain in the bounds gives a closed loop that can be evaluated".into(),
        ));
    }
    let (proportional, integral) = gains(&optimum.x, nc, ny);
    Ok(PiDesign { proportional, integral, optimum })
}
