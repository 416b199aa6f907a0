//! Moving least squares with a linear basis and a compactly supported weight.
//!
//! At an aerodynamic point x the field is the value at x of the linear function
//! a + bᵀ(y − c) that best fits the structural values in the weighted least-squares sense,
//! min Σ_i w_i (a + bᵀ(x_i − c) − f_i)², with weights w_i = φ(‖x − x_i‖ / R) of Wendland's C2
//! function φ(q) = (1 − q)⁴₊ (4q + 1) (Lancaster & Šalkauskas, Math. Comp. 37, 1981; the
//! interface of the thesis). Taking c the weighted centroid of the neighbours and the principal
//! axes v_k of their weighted covariance C = Σ w_i (x_i − c)(x_i − c)ᵀ / Σ w_i (eigenvalues μ_k),
//! the normal equations are diagonal and the operator row is explicit:
//!
//! ```text
//! I_xi = w_i / Σ_j w_j · (1 + Σ_k [v_kᵀ(x − c)] [v_kᵀ(x_i − c)] / μ_k)
//! ```
//!
//! the sum running over the axes whose spread is not degenerate (coplanar or collinear
//! neighbourhoods drop the others, a single neighbour gives its value). Linear fields, so the
//! components of rigid motion, are reproduced exactly wherever the neighbourhood spans them.
//!
//! Neighbours within the support radius R come from a k-d tree (kiddo). [`MlsSupport::Nearest`]
//! takes, per aerodynamic point, the k nearest structural points and R = `factor` × the distance
//! of the k-th (so that its weight is not zero).

use crate::geometry::{DEGENERACY_TOLERANCE, Frame, check_inputs, kd_tree, norm, sub};
use crate::rbf::wendland_c2;
use crate::{InterfaceError, Layout, Operator, Spline};
use faer::Mat;
use kiddo::SquaredEuclidean;
use std::num::NonZero;

/// How the support of the weight function is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MlsSupport {
    /// One support radius R (m) for every aerodynamic point.
    Radius(f64),
    /// The `k` nearest structural points, R = `factor` × the distance to the k-th (factor > 1).
    Nearest {
        /// Number of neighbours (≥ 1; 4 or more for a 3-D linear fit).
        k: usize,
        /// Radius factor > 1.
        factor: f64,
    },
}

/// The moving-least-squares spline.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct MovingLeastSquares {
    /// The support of the weight.
    pub support: MlsSupport,
    /// Relative tolerance below which a direction of a neighbourhood counts as degenerate.
    pub degeneracy_tolerance: f64,
}

impl MovingLeastSquares {
    /// With support radius `radius` (m).
    pub fn radius(radius: f64) -> Self {
        MovingLeastSquares { support: MlsSupport::Radius(radius), degeneracy_tolerance: DEGENERACY_TOLERANCE }
    }

    /// With the `k` nearest neighbours and R = `factor` × distance of the k-th.
    pub fn nearest(k: usize, factor: f64) -> Self {
        MovingLeastSquares { support: MlsSupport::Nearest { k, factor }, degeneracy_tolerance: DEGENERACY_TOLERANCE }
    }
}

impl Default for MovingLeastSquares {
    fn default() -> Self {
        MovingLeastSquares::nearest(10, 1.5)
    }
}

impl Spline for MovingLeastSquares {
    fn name(&self) -> &'static str {
        "moving least squares"
    }

    fn operator(&self, structural: &[[f64; 3]], aerodynamic: &[[f64; 3]]) -> Result<Operator, InterfaceError> {
        let spline = self.name();
        let bad = |name, value, expected| InterfaceError::Parameter { spline, name, value, expected };
        match self.support {
            MlsSupport::Radius(r) if !(r.is_finite() && r > 0.0) => {
                return Err(bad("radius", r, "a finite support radius > 0 m"));
            }
            MlsSupport::Nearest { k: 0, .. } => return Err(bad("k", 0.0, "at least 1 neighbour")),
            MlsSupport::Nearest { factor, .. } if !(factor.is_finite() && factor > 1.0) => {
                return Err(bad("factor", factor, "a finite radius factor > 1"));
            }
            _ => {}
        }
        let needed = match self.support {
            MlsSupport::Radius(_) => 1,
            MlsSupport::Nearest { k, .. } => k,
        };
        check_inputs(spline, structural, aerodynamic, needed)?;
        let whole = Frame::new(structural, None, self.degeneracy_tolerance);
        if whole.rank == 0 && structural.len() > 1 {
            return Err(InterfaceError::Coincident { spline, count: structural.len() });
        }
        let tree = kd_tree(spline, structural)?;
        let all = NonZero::new(structural.len()).unwrap_or(NonZero::<usize>::MIN);
        let mut h = Mat::<f64>::zeros(aerodynamic.len(), structural.len());
        for (j, x) in aerodynamic.iter().enumerate() {
            let (radius, found) = match self.support {
                MlsSupport::Radius(r) => {
                    let found = tree.query(x).nearest_n::<SquaredEuclidean<f64>>(all).within(r * r).execute();
                    (r, found)
                }
                MlsSupport::Nearest { k, factor } => {
                    let kk = NonZero::new(k).unwrap_or(NonZero::<usize>::MIN);
                    let found = tree.query(x).nearest_n::<SquaredEuclidean<f64>>(kk).execute();
                    let dk = found.last().map_or(0.0, |n| n.distance.sqrt());
                    (factor * dk, found)
                }
            };
            let ids: Vec<usize> = found.iter().map(|n| n.item as usize).collect();
            if radius <= 1e-14 * whole.scale.max(f64::MIN_POSITIVE) {
                // The aerodynamic point sits on structural points: take the first.
                if let Some(&i) = ids.first() {
                    h[(j, i)] = 1.0;
                }
                continue;
            }
            let weights: Vec<f64> = ids.iter().map(|&i| wendland_c2(norm(sub(*x, structural[i])) / radius)).collect();
            let keep: Vec<usize> = (0..ids.len()).filter(|&m| weights[m] > 0.0).collect();
            if keep.is_empty() {
                let distance = tree.query(x).nearest_one::<SquaredEuclidean<f64>>().execute().distance.sqrt();
                return Err(InterfaceError::OutsideSupport { spline, index: j, distance, radius });
            }
            let pts: Vec<[f64; 3]> = keep.iter().map(|&m| structural[ids[m]]).collect();
            let w: Vec<f64> = keep.iter().map(|&m| weights[m]).collect();
            let total: f64 = w.iter().sum();
            let frame = Frame::new(&pts, Some(&w), self.degeneracy_tolerance);
            let mut xl = [0.0; 3];
            frame.local(*x, &mut xl);
            for (m, p) in pts.iter().enumerate() {
                let mut pl = [0.0; 3];
                frame.local(*p, &mut pl);
                let mut lin = 1.0;
                for k in 0..frame.rank {
                    lin += xl[k] * pl[k] * frame.scale * frame.scale / frame.spread[k];
                }
                h[(j, ids[keep[m]])] += w[m] / total * lin;
            }
        }
        Operator::new(Layout::Scalar, h)
    }
}
