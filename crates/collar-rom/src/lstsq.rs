//! Linear least squares with linear equality constraints, by elimination in the constraints' null
//! space: `min ‖A x − b‖` subject to `C x = d` (several right-hand sides at once).
//!
//! With the SVD `C = U Σ Vᵀ` of rank r, `x = x_p + V₂ z` where `x_p = V₁ Σ₁⁻¹ U₁ᵀ d` is the
//! minimum-norm solution of the constraints and `V₂` spans their null space; `z` solves the
//! unconstrained problem `(A V₂) z ≈ b − A x_p` by QR. The constraints hold to round-off whatever
//! the conditioning of `A` (unlike the normal equations of a Lagrange-multiplier system).

use collar_core::linalg::RMat;
use faer::Mat;
use faer::linalg::solvers::SolveLstsq;

/// `min ‖A x − b‖` column by column subject to `C x = d`; `None` when the constraints are
/// inconsistent (rank-deficient `C` whose range misses `d`) or leave no freedom to fit.
pub(crate) fn constrained_lstsq(a: &RMat, b: &RMat, c: &RMat, d: &RMat) -> Option<RMat> {
    let nc = a.ncols();
    if c.nrows() == 0 {
        return Some(a.qr().solve_lstsq(b));
    }
    let svd = c.svd().ok()?;
    let (u, s, v) = (svd.U(), svd.S(), svd.V());
    let smax = (0..c.nrows().min(nc)).map(|i| s[i]).fold(0.0, f64::max);
    let rank = (0..c.nrows().min(nc)).filter(|&i| s[i] > smax * 1e-13 * nc as f64).count();
    // x_p = V₁ Σ₁⁻¹ U₁ᵀ d.
    let utd = Mat::from_fn(rank, d.ncols(), |i, j| (0..c.nrows()).map(|r| u[(r, i)] * d[(r, j)]).sum::<f64>() / s[i]);
    let xp = Mat::from_fn(nc, d.ncols(), |i, j| (0..rank).map(|l| v[(i, l)] * utd[(l, j)]).sum::<f64>());
    let residual = c * &xp - d;
    let scale = d.norm_max().max(1.0);
    if residual.norm_max() > 1e-9 * scale {
        return None;
    }
    let free = nc - rank;
    if free == 0 {
        return Some(xp);
    }
    let v2 = Mat::from_fn(nc, free, |i, j| v[(i, rank + j)]);
    let av2 = a * &v2;
    let z = av2.qr().solve_lstsq(b - a * &xp);
    Some(xp + &v2 * z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line fitted to points with its value pinned at one abscissa: the constraint holds to
    /// round-off and the slope is the constrained optimum.
    #[test]
    fn a_pinned_line_fit() {
        let xs = [0.0, 1.0, 2.0, 3.0];
        let ys = [1.0, 2.9, 5.2, 6.8];
        let a = Mat::from_fn(4, 2, |i, j| if j == 0 { 1.0 } else { xs[i] });
        let b = Mat::from_fn(4, 1, |i, _| ys[i]);
        let c = Mat::from_fn(1, 2, |_, j| if j == 0 { 1.0 } else { 0.0 });
        let d = Mat::from_fn(1, 1, |_, _| 1.0);
        let x = constrained_lstsq(&a, &b, &c, &d).unwrap();
        assert!((x[(0, 0)] - 1.0).abs() < 1e-14);
        // Slope: Σ x (y − 1) / Σ x².
        let slope = (1.9 + 2.0 * 4.2 + 3.0 * 5.8) / 14.0;
        assert!((x[(1, 0)] - slope).abs() < 1e-13, "{}", x[(1, 0)]);
        let inconsistent = Mat::from_fn(2, 2, |_, j| if j == 0 { 1.0 } else { 0.0 });
        let d2 = Mat::from_fn(2, 1, |i, _| i as f64);
        assert!(constrained_lstsq(&a, &b, &inconsistent, &d2).is_none());
    }
}
