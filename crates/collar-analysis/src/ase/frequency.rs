//! Frequency responses and loop-at-a-time stability margins.
//!
//! The plant response from the commands to the sensors is `G(iω) = C (iωI − A)⁻¹ B + D`. The
//! controller is a positive-feedback law `c = K y`, so the loop broken at command i (all other
//! loops closed) returns `T_ii + T_ir (I − T_rr)⁻¹ T_ri` with `T = K G`; the loop transfer
//! function is its negative, `L_i = −(…)`, and the closed loop is stable when the Nyquist plot of
//! L_i encircles −1 as many times counter-clockwise as the open loop has unstable poles. Gain
//! margins are read where L_i crosses the negative real axis (GM = −20 log₁₀|L_i| dB), phase
//! margins where |L_i| = 1 (PM = 180° + ∠L_i). For a digital law the loop is the exact
//! sampled-data one, `K(z) G_d(z)` at z = e^{iωT} with `G_d` the ZOH discretization with the
//! computational delay, for ω below the Nyquist frequency π/T.

use super::{AseError, AseModel, Controller, Lti, Plant, zoh};
use collar_core::c64;
use collar_core::flight::FlightPoint;
use collar_core::linalg::CMat;
use faer::Mat;
use faer::linalg::solvers::Solve;

impl Plant {
    /// The plant as an LTI block from the commands to the sensors.
    pub fn lti(&self) -> Lti {
        Lti { a: self.a.clone(), b: self.b.clone(), c: self.c.clone(), d: self.d.clone() }
    }
}

/// `C (sI − A)⁻¹ B + D` of a plant at a complex s (for many points, use [`Plant::lti`] once).
pub fn plant_response(plant: &Plant, s: c64) -> CMat {
    plant.lti().response(s)
}

/// A gain or phase margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margin {
    /// Frequency in rad/s where it is read.
    pub omega: f64,
    /// Gain margin in dB, or phase margin in degrees.
    pub value: f64,
}

/// Margins of one loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMargins {
    /// The command (actuator) at which the loop is broken.
    pub input: usize,
    /// Frequencies (rad/s) of the response.
    pub omegas: Vec<f64>,
    /// L_i(iω).
    pub response: Vec<c64>,
    /// Every gain margin (phase crossover).
    pub gain_margins: Vec<Margin>,
    /// Every phase margin (gain crossover).
    pub phase_margins: Vec<Margin>,
}

fn inv(a: &CMat) -> CMat {
    a.partial_piv_lu().solve(Mat::<c64>::identity(a.nrows(), a.nrows()))
}

/// Loop transfer functions and margins at every actuator input, on a frequency grid (rad/s).
pub fn loop_margins(
    model: &AseModel,
    fp: FlightPoint,
    controller: &Controller,
    omegas: &[f64],
) -> Result<Vec<LoopMargins>, AseError> {
    model.check_controller(controller)?;
    let plant = model.plant(fp)?;
    let nc = model.controls();
    let (law, discrete) = match controller {
        Controller::Open => return Err(AseError::Invalid("margins need a controller".into())),
        Controller::Analog(l) => (l, None),
        Controller::Digital { law, period, delay } => {
            let (phi_a, g_a) = zoh(&plant.a, &plant.b, *delay);
            let (phi_b, g_b) = zoh(&plant.a, &plant.b, period - delay);
            (law, Some((*period, *delay, &phi_b * &phi_a, &phi_b * &g_a, g_b)))
        }
    };
    if omegas.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(AseError::Invalid("frequencies must be > 0 rad/s".into()));
    }
    let mut out: Vec<LoopMargins> = (0..nc)
        .map(|i| LoopMargins {
            input: i,
            omegas: Vec::new(),
            response: Vec::new(),
            gain_margins: Vec::new(),
            phase_margins: Vec::new(),
        })
        .collect();
    let plant_lti = plant.lti();
    for &w in omegas {
        let t = match &discrete {
            None => {
                let s = c64::new(0.0, w);
                &law.response(s) * &plant_lti.response(s)
            }
            Some((period, delay, phi, g1, g0)) => {
                if w * period >= std::f64::consts::PI {
                    continue;
                }
                let z = c64::cis(w * period);
                let np = phi.nrows();
                let zi = Mat::from_fn(np, np, |i, j| {
                    c64::new(-phi[(i, j)], 0.0) + if i == j { z } else { c64::new(0.0, 0.0) }
                });
                let rhs = Mat::from_fn(np, nc, |i, j| c64::new(g0[(i, j)], 0.0) + c64::new(g1[(i, j)], 0.0) / z);
                let x = zi.partial_piv_lu().solve(&rhs);
                let dz = if *delay > 0.0 { c64::new(1.0, 0.0) / z } else { c64::new(1.0, 0.0) };
                let ny = plant.c.nrows();
                let g = Mat::from_fn(ny, nc, |i, j| {
                    let mut acc = c64::new(plant.d[(i, j)], 0.0) * dz;
                    for k in 0..np {
                        acc += x[(k, j)] * plant.c[(i, k)];
                    }
                    acc
                });
                &law.response(z) * &g
            }
        };
        for (i, lm) in out.iter_mut().enumerate() {
            let rest: Vec<usize> = (0..nc).filter(|&k| k != i).collect();
            let mut l = t[(i, i)];
            if !rest.is_empty() {
                let nr = rest.len();
                let trr = Mat::from_fn(nr, nr, |a, b| {
                    f64::from(u8::from(a == b)) * c64::new(1.0, 0.0) - t[(rest[a], rest[b])]
                });
                let w_inv = inv(&trr);
                for (a, &ra) in rest.iter().enumerate() {
                    for (b, &rb) in rest.iter().enumerate() {
                        l += t[(i, ra)] * w_inv[(a, b)] * t[(rb, i)];
                    }
                }
            }
            lm.omegas.push(w);
            lm.response.push(-l);
        }
    }
    for lm in &mut out {
        for k in 1..lm.omegas.len() {
            let (a, b) = (lm.response[k - 1], lm.response[k]);
            let (wa, wb) = (lm.omegas[k - 1], lm.omegas[k]);
            // Phase crossover: Im L changes sign on the negative real half axis.
            if a.im.signum() != b.im.signum() && a.im != 0.0 {
                let f = a.im / (a.im - b.im);
                let l = a + (b - a) * f;
                if l.re < 0.0 {
                    lm.gain_margins.push(Margin { omega: wa + (wb - wa) * f, value: -20.0 * l.norm().log10() });
                }
            }
            // Gain crossover.
            let (ma, mb) = (a.norm() - 1.0, b.norm() - 1.0);
            if ma.signum() != mb.signum() && ma != 0.0 {
                let f = ma / (ma - mb);
                let l = a + (b - a) * f;
                let mut pm = l.arg().to_degrees() + 180.0;
                if pm > 180.0 {
                    pm -= 360.0;
                }
                lm.phase_margins.push(Margin { omega: wa + (wb - wa) * f, value: pm });
            }
        }
    }
    Ok(out)
}
