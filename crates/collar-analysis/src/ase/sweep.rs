//! Root loci and V–g of the closed loop over a speed sweep at fixed density.
//!
//! All closed-loop eigenvalues are followed from speed to speed by nearest-root association
//! with a linear predictor; where the association is ambiguous (a root moves more than half the
//! distance to its nearest neighbour) the step is halved, up to eight times. The structural
//! branches are the roots that start (at the first speed) nearest the in-vacuo roots of the
//! structure. A crossing of Re s from negative to positive is located by bisection on the
//! tracked root; the lowest one is the flutter speed.

use super::{AseError, AseModel, Controller};
use collar_core::c64;
use collar_core::conventions::damping_g;
use collar_core::flight::FlightPoint;
use faer::Mat;

/// The closed-loop roots along a speed sweep.
#[derive(Debug, Clone)]
pub struct AseSweep {
    /// Fixed density in kg/m³.
    pub density: f64,
    /// Speeds in m/s (the sweep points).
    pub speeds: Vec<f64>,
    /// Every tracked root at every speed: `roots[branch][speed]`.
    pub roots: Vec<Vec<c64>>,
    /// Indices into `roots` of the structural branches (one per generalized coordinate, in the
    /// order of the in-vacuo frequencies).
    pub structural: Vec<usize>,
    /// Instability onsets (Re s from < 0 to > 0), by increasing speed.
    pub crossings: Vec<AseCrossing>,
    /// Whether some root (other than neutral ones) is already unstable at the first speed.
    pub unstable_at_start: Vec<usize>,
}

/// An instability onset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AseCrossing {
    /// Index into [`AseSweep::roots`].
    pub branch: usize,
    /// Structural branch number (0-based) if the root is structural.
    pub structural: Option<usize>,
    /// Speed in m/s.
    pub speed: f64,
    /// Frequency in Hz (0: divergence-like real root).
    pub frequency_hz: f64,
    /// Dynamic pressure in Pa.
    pub dynamic_pressure: f64,
}

impl AseSweep {
    /// The lowest instability onset.
    pub fn flutter(&self) -> Option<&AseCrossing> {
        self.crossings.first()
    }

    /// Damping g = 2σ/|s| of a branch at every speed.
    pub fn damping(&self, branch: usize) -> Vec<f64> {
        self.roots[branch].iter().map(|s| damping_g(*s)).collect()
    }
}

/// Roots slower than this (rad/s) are neutral: integrators and rigid-body modes that the
/// feedback leaves at the origin (a time constant of about 12 days).
pub const NEUTRAL_ROOT: f64 = 1e-6;

/// Whether a root is unstable (outside a relative band of 1e-9 and not neutral).
pub fn unstable(s: c64) -> bool {
    s.norm() > NEUTRAL_ROOT && s.re > 1e-9 * s.norm()
}

/// Assign `new` roots to `predicted` ones; returns (assignment, ambiguous).
fn associate(predicted: &[c64], new: &[c64]) -> (Vec<usize>, bool) {
    let n = predicted.len();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * n);
    for (i, p) in predicted.iter().enumerate() {
        for (j, s) in new.iter().enumerate() {
            pairs.push(((p - s).norm(), i, j));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut to = vec![usize::MAX; n];
    let mut used = vec![false; n];
    let mut left = n;
    for (_, i, j) in pairs {
        if to[i] == usize::MAX && !used[j] {
            to[i] = j;
            used[j] = true;
            left -= 1;
            if left == 0 {
                break;
            }
        }
    }
    // Ambiguous when a root moved further than half the gap to its nearest predicted neighbour;
    // motions below 1e-6 of the spectral radius (roots clustered at the origin: integrators,
    // rigid-body modes) do not count.
    let radius = predicted.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let ambiguous = (0..n).any(|i| {
        let d = (predicted[i] - new[to[i]]).norm();
        if d <= 1e-6 * radius {
            return false;
        }
        let gap =
            (0..n).filter(|&k| k != i).map(|k| (predicted[i] - predicted[k]).norm()).fold(f64::INFINITY, f64::min);
        d > 0.5 * gap
    });
    (to, ambiguous)
}

/// The tracked roots at the sweep points: `(roots[branch][speed], structural branch indices)`.
pub fn track(
    model: &AseModel,
    controller: &Controller,
    density: f64,
    speeds: &[f64],
) -> Result<(Vec<Vec<c64>>, Vec<usize>), AseError> {
    model.check_controller(controller)?;
    if speeds.is_empty()
        || speeds.windows(2).any(|w| w[1] <= w[0] || w[1].is_nan())
        || speeds[0].is_nan()
        || speeds[0] <= 0.0
    {
        return Err(AseError::Invalid("the speed sweep must be positive and strictly increasing".into()));
    }
    let roots_at = |v: f64| sorted_roots(model, controller, density, v);
    let first = roots_at(speeds[0])?;
    let nr = first.len();
    let mut tracks: Vec<Vec<c64>> = first.iter().map(|s| vec![*s]).collect();
    // Tracked state between sweep points: (speed, roots, previous roots for the predictor).
    let mut cur_v = speeds[0];
    let mut cur = first.clone();
    let mut prev: Option<(f64, Vec<c64>)> = None;
    for &target in &speeds[1..] {
        while cur_v < target {
            let mut h = target - cur_v;
            let mut depth = 0;
            let (v_new, assigned) = loop {
                let v = cur_v + h;
                let new = roots_at(v)?;
                if new.len() != nr {
                    return Err(AseError::Numerical("the number of closed-loop roots changed along the sweep".into()));
                }
                let predicted: Vec<c64> = match &prev {
                    Some((pv, pr)) if cur_v > *pv => {
                        let f = h / (cur_v - pv);
                        cur.iter().zip(pr).map(|(c, p)| c + (c - p) * f).collect()
                    }
                    _ => cur.clone(),
                };
                let (to, ambiguous) = associate(&predicted, &new);
                if !ambiguous || depth >= 8 {
                    break (v, to.iter().map(|&j| new[j]).collect::<Vec<c64>>());
                }
                h *= 0.5;
                depth += 1;
            };
            prev = Some((cur_v, std::mem::replace(&mut cur, assigned)));
            cur_v = v_new;
        }
        for (t, s) in tracks.iter_mut().zip(&cur) {
            t.push(*s);
        }
    }
    // Structural branches: nearest (at the first speed) to the in-vacuo roots.
    let st = model.structure();
    let n = st.size();
    let (m, c, k) = (st.mass(), st.damping(), st.stiffness());
    let mi = {
        use faer::linalg::solvers::Solve;
        m.partial_piv_lu().solve(Mat::<f64>::identity(n, n))
    };
    let mk = &mi * k;
    let mc = &mi * c;
    let a0 = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    });
    let mut vac = a0.eigenvalues().map_err(|e| AseError::Numerical(format!("in-vacuo roots: {e:?}")))?;
    vac.sort_by(|a, b| b.im.total_cmp(&a.im));
    vac.truncate(n);
    vac.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let mut structural = Vec::with_capacity(n);
    for s in &vac {
        let best = (0..nr)
            .filter(|i| !structural.contains(i))
            .min_by(|&a, &b| (tracks[a][0] - s).norm().total_cmp(&(tracks[b][0] - s).norm()));
        if let Some(b) = best {
            structural.push(b);
        }
    }
    Ok((tracks, structural))
}

fn sorted_roots(model: &AseModel, controller: &Controller, density: f64, v: f64) -> Result<Vec<c64>, AseError> {
    let mut r = model.eigenvalues(FlightPoint { speed: v, density }, controller)?;
    r.sort_by(|a, b| b.im.total_cmp(&a.im).then(a.re.total_cmp(&b.re)));
    Ok(r)
}

/// The closed-loop roots of `model` with `controller` over increasing `speeds` at `density`,
/// with the instability onsets located.
pub fn sweep(model: &AseModel, controller: &Controller, density: f64, speeds: &[f64]) -> Result<AseSweep, AseError> {
    let (tracks, structural) = track(model, controller, density, speeds)?;
    let nr = tracks.len();
    let roots_at = |v: f64| sorted_roots(model, controller, density, v);
    // Crossings, located by bisection on the tracked root.
    let mut crossings = Vec::new();
    let unstable_at_start: Vec<usize> = (0..nr).filter(|&b| unstable(tracks[b][0]) && tracks[b][0].im >= 0.0).collect();
    for (b, track) in tracks.iter().enumerate() {
        for i in 1..speeds.len() {
            let (sa, sb) = (track[i - 1], track[i]);
            if sb.im < 0.0 || unstable(sa) || !unstable(sb) {
                continue;
            }
            let (mut va, mut vb, mut ra, mut rb) = (speeds[i - 1], speeds[i], sa, sb);
            for _ in 0..60 {
                let vm = 0.5 * (va + vb);
                let guess = ra + (rb - ra) * 0.5;
                let roots = roots_at(vm)?;
                let rm =
                    *roots.iter().min_by(|x, y| (*x - guess).norm().total_cmp(&(*y - guess).norm())).unwrap_or(&guess);
                if unstable(rm) {
                    (vb, rb) = (vm, rm);
                } else {
                    (va, ra) = (vm, rm);
                }
                if vb - va < 1e-10 * vb {
                    break;
                }
            }
            let v = 0.5 * (va + vb);
            let s = ra + (rb - ra) * 0.5;
            crossings.push(AseCrossing {
                branch: b,
                structural: structural.iter().position(|&x| x == b),
                speed: v,
                frequency_hz: s.im.abs() / (2.0 * std::f64::consts::PI),
                dynamic_pressure: 0.5 * density * v * v,
            });
        }
    }
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(AseSweep { density, speeds: speeds.to_vec(), roots: tracks, structural, crossings, unstable_at_start })
}
