//! Point-set geometry shared by the splines: validation, the principal frame of a point cloud (which
//! linear directions a point set spans), k-d trees.

use crate::{InterfaceError, PointSet};
use kiddo::{ImmutableKdTree, SquaredEuclidean};

/// Default relative tolerance on the singular values of the centred coordinates below which a
/// direction counts as degenerate (σ_k ≤ tol · σ_max): a point set thinner than 10⁻⁶ of its extent
/// is treated as planar (or collinear).
pub const DEGENERACY_TOLERANCE: f64 = 1e-6;

/// Checks that every coordinate of `points` is finite.
pub(crate) fn check_finite(spline: &'static str, set: PointSet, points: &[[f64; 3]]) -> Result<(), InterfaceError> {
    match points.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        Some(index) => Err(InterfaceError::NonFinite { spline, set, index }),
        None => Ok(()),
    }
}

/// Checks both point sets, that there are at least `needed` structural points and that they do
/// not all coincide.
pub(crate) fn check_inputs(
    spline: &'static str,
    structural: &[[f64; 3]],
    aerodynamic: &[[f64; 3]],
    needed: usize,
) -> Result<(), InterfaceError> {
    if structural.len() < needed {
        return Err(InterfaceError::TooFewPoints { spline, needed, got: structural.len() });
    }
    check_finite(spline, PointSet::Structural, structural)?;
    check_finite(spline, PointSet::Aerodynamic, aerodynamic)?;
    if structural.len() > 1 && structural.iter().all(|p| *p == structural[0]) {
        return Err(InterfaceError::Coincident { spline, count: structural.len() });
    }
    Ok(())
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Eigenvalues (descending) and unit eigenvectors of a symmetric 3×3 matrix by cyclic Jacobi
/// rotations (converges to round-off in a few sweeps).
pub(crate) fn sym3_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]; // columns are eigenvectors
    for _sweep in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= f64::EPSILON * 1e-3 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let values = order.map(|i| a[i][i]);
    let vectors = order.map(|i| [v[0][i], v[1][i], v[2][i]]);
    (values, vectors)
}

/// The principal frame of a (weighted) point cloud: centroid, extent, and the directions along
/// which the points spread (the non-degenerate principal axes).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Frame {
    /// Weighted centroid (m).
    pub centre: [f64; 3],
    /// Length scale: the largest distance of a point from the centroid (m).
    pub scale: f64,
    /// Unit principal axes, by decreasing spread.
    pub axes: [[f64; 3]; 3],
    /// Weighted mean squared coordinate along each axis (m²), decreasing.
    pub spread: [f64; 3],
    /// How many leading axes are kept (non-degenerate): 0 (all points coincide) to 3.
    pub rank: usize,
}

impl Frame {
    /// The frame of `points` with weights `weights` (all 1 when `None`); directions with
    /// √spread ≤ `tol` · √spread_max are degenerate.
    pub fn new(points: &[[f64; 3]], weights: Option<&[f64]>, tol: f64) -> Frame {
        let w = |i: usize| weights.map_or(1.0, |w| w[i]);
        let total: f64 = (0..points.len()).map(w).sum();
        let mut centre = [0.0; 3];
        for (i, p) in points.iter().enumerate() {
            for k in 0..3 {
                centre[k] += w(i) * p[k];
            }
        }
        centre = centre.map(|c| c / total);
        let mut cov = [[0.0; 3]; 3];
        let mut scale: f64 = 0.0;
        for (i, p) in points.iter().enumerate() {
            let d = sub(*p, centre);
            scale = scale.max(norm(d));
            for r in 0..3 {
                for c in 0..3 {
                    cov[r][c] += w(i) * d[r] * d[c];
                }
            }
        }
        let cov = cov.map(|row| row.map(|x| x / total));
        let (spread, axes) = sym3_eigen(cov);
        let spread = spread.map(|s| s.max(0.0));
        let rank = if scale <= 0.0 || spread[0] <= 0.0 {
            0
        } else {
            spread.iter().take_while(|&&s| s.sqrt() > tol * spread[0].sqrt()).count()
        };
        Frame { centre, scale, axes, spread, rank }
    }

    /// Coordinates of `p` along the kept axes, divided by `scale` (dimensionless).
    pub fn local(&self, p: [f64; 3], out: &mut [f64]) {
        let d = sub(p, self.centre);
        for (k, o) in out.iter_mut().enumerate().take(self.rank) {
            *o = dot(d, self.axes[k]) / self.scale;
        }
    }
}

/// A k-d tree over `points` (item = index into `points`).
pub(crate) fn kd_tree(spline: &'static str, points: &[[f64; 3]]) -> Result<ImmutableKdTree<f64, 3>, InterfaceError> {
    ImmutableKdTree::<f64, 3>::new_from_slice(points)
        .map_err(|e| InterfaceError::Singular { spline, detail: format!("k-d tree of the structural points: {e:?}") })
}

/// The first pair of structural points closer than `tol` (m), if any.
pub(crate) fn find_duplicate(
    spline: &'static str,
    points: &[[f64; 3]],
    tol: f64,
) -> Result<Option<(usize, usize)>, InterfaceError> {
    if points.len() < 2 {
        return Ok(None);
    }
    let tree = kd_tree(spline, points)?;
    let two = std::num::NonZero::<usize>::MIN.saturating_add(1);
    for (i, p) in points.iter().enumerate() {
        let near = tree.query(p).nearest_n::<SquaredEuclidean<f64>>(two).execute();
        for n in near {
            let j = n.item as usize;
            if j != i && n.distance <= tol * tol {
                return Ok(Some((i.min(j), i.max(j))));
            }
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_eigen_of_a_known_matrix() {
        // Eigenvalues of [[2,1,0],[1,2,0],[0,0,5]] are 5, 3, 1.
        let (l, v) = sym3_eigen([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]]);
        assert!((l[0] - 5.0).abs() < 1e-14 && (l[1] - 3.0).abs() < 1e-14 && (l[2] - 1.0).abs() < 1e-14);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((v[1][0].abs() - s).abs() < 1e-14 && (v[1][1].abs() - s).abs() < 1e-14);
        assert!((v[0][2].abs() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn frame_rank_of_tilted_plane_and_line() {
        let n = [1.0, 2.0, 2.0].map(|x: f64| x / 3.0);
        let a = [2.0, -1.0, 0.0].map(|x: f64| x / 5f64.sqrt());
        let b = cross(n, a);
        let plane: Vec<[f64; 3]> = (0..20)
            .map(|i| {
                let (s, t) = ((i % 5) as f64 * 0.3, (i / 5) as f64 * 0.7);
                [0, 1, 2].map(|k| 1.0 + s * a[k] + t * b[k])
            })
            .collect();
        assert_eq!(Frame::new(&plane, None, DEGENERACY_TOLERANCE).rank, 2);
        let line: Vec<[f64; 3]> = (0..7).map(|i| [0, 1, 2].map(|k| 3.0 + i as f64 * n[k])).collect();
        assert_eq!(Frame::new(&line, None, DEGENERACY_TOLERANCE).rank, 1);
        assert_eq!(Frame::new(&[[1.0, 2.0, 3.0]; 4], None, DEGENERACY_TOLERANCE).rank, 0);
    }
}
