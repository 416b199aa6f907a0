//! Radial basis functions in 3-D with linear polynomial augmentation.
//!
//! The interpolant of a scalar field f given at the structural points x_i is
//! s(x) = Σ_i α_i φ(‖x − x_i‖) + β₀ + Σ_k β_k ξ_k(x), with the side conditions Σ_i α_i p(x_i) = 0
//! for every polynomial p of the basis, i.e. the saddle-point system
//!
//! ```text
//! [ Φ + λ 1   P ] [ α ]   [ f ]
//! [ Pᵀ        0 ] [ β ] = [ 0 ] ,   Φ_ij = φ(‖x_i − x_j‖),  P_ik = p_k(x_i)
//! ```
//!
//! (Beckert & Wendland, AIAA J. 39(4), 2001; Wendland, *Scattered Data Approximation*, 2005,
//! ch. 8). The operator row of an aerodynamic point x is [φ(‖x − x_i‖), p(x)] times the first n_s
//! columns of the inverse. Because the linear functions are in the space and the side conditions
//! remove them from the RBF part, every linear field (so each component of a rigid motion
//! t + θ × x) is reproduced exactly, with or without smoothing.
//!
//! The polynomial basis is 1 and the coordinates ξ_k along the principal axes of the structural
//! points whose spread exceeds [`DEGENERACY_TOLERANCE`](crate::DEGENERACY_TOLERANCE) of the
//! largest: for coplanar points the normal direction is dropped, for collinear points both
//! transverse ones, so the system is never singular. A field that varies linearly across a
//! dropped direction is then not known to the points, and aerodynamic points off their plane
//! (line) see only its in-plane part.
//!
//! Kernels:
//! - thin-plate spline φ(r) = r² log r (conditionally positive definite of order 2 in every
//!   dimension: the linear augmentation makes the system non-singular for distinct points).
//!   Evaluated on r / L with L the structural points' extent; the change of scale adds
//!   −r² log L, which the side conditions turn into a constant, so the interpolant does not
//!   depend on L.
//! - Wendland C2 φ(r) = (1 − r/R)⁴₊ (4 r/R + 1), positive definite in 3-D, support radius R.
//!
//! Smoothing λ ≥ 0 (dimensionless, relative to φ(0) = 1 for Wendland and to the scaled
//! thin-plate kernel) turns interpolation into regularised approximation (the spline no longer
//! passes through the data; rigid and linear fields stay exact).

use crate::geometry::{DEGENERACY_TOLERANCE, Frame, check_inputs, find_duplicate, kd_tree, norm, sub};
use crate::{InterfaceError, Layout, Operator, Spline};
use faer::Mat;
use faer::linalg::solvers::Solve;
use kiddo::SquaredEuclidean;

/// The radial function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RbfKernel {
    /// Thin-plate spline φ(r) = r² log r, global support.
    ThinPlate,
    /// Wendland's C2 function φ(r) = (1 − r/R)⁴₊ (4 r/R + 1) with support radius R (m).
    WendlandC2 {
        /// Support radius R in m.
        radius: f64,
    },
}

/// A radial-basis-function spline with linear augmentation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RadialBasis {
    /// The radial function.
    pub kernel: RbfKernel,
    /// Smoothing λ ≥ 0 added to the diagonal of Φ (dimensionless); 0 interpolates. Default 0.
    pub smoothing: f64,
    /// Relative singular-value tolerance below which a polynomial direction is dropped.
    pub degeneracy_tolerance: f64,
}

impl Default for RadialBasis {
    fn default() -> Self {
        RadialBasis { kernel: RbfKernel::ThinPlate, smoothing: 0.0, degeneracy_tolerance: DEGENERACY_TOLERANCE }
    }
}

impl RadialBasis {
    /// Thin-plate spline, interpolating.
    pub fn thin_plate() -> Self {
        RadialBasis::default()
    }

    /// Wendland C2 with support radius `radius` (m), interpolating.
    pub fn wendland_c2(radius: f64) -> Self {
        RadialBasis { kernel: RbfKernel::WendlandC2 { radius }, ..RadialBasis::default() }
    }

    /// The same spline with smoothing λ.
    pub fn with_smoothing(self, smoothing: f64) -> Self {
        RadialBasis { smoothing, ..self }
    }
}

/// Wendland's C2 function of q = r / R: (1 − q)⁴ (4q + 1) for q < 1, else 0.
pub fn wendland_c2(q: f64) -> f64 {
    if q >= 1.0 {
        0.0
    } else {
        let a = 1.0 - q;
        a * a * a * a * (4.0 * q + 1.0)
    }
}

/// r² log r, continuous at 0.
pub fn thin_plate(r: f64) -> f64 {
    if r <= 0.0 { 0.0 } else { r * r * r.ln() }
}

impl Spline for RadialBasis {
    fn name(&self) -> &'static str {
        match self.kernel {
            RbfKernel::ThinPlate => "thin-plate RBF",
            RbfKernel::WendlandC2 { .. } => "Wendland C2 RBF",
        }
    }

    fn operator(&self, structural: &[[f64; 3]], aerodynamic: &[[f64; 3]]) -> Result<Operator, InterfaceError> {
        let spline = self.name();
        check_smoothing(spline, self.smoothing, self.degeneracy_tolerance)?;
        check_inputs(spline, structural, aerodynamic, 2)?;
        let matrix = match self.kernel {
            RbfKernel::ThinPlate => {
                let frame = Frame::new(structural, None, self.degeneracy_tolerance);
                let l = frame.scale;
                augmented_operator(spline, structural, aerodynamic, &|r| thin_plate(r / l), self)?
            }
            RbfKernel::WendlandC2 { radius } => {
                if !(radius.is_finite() && radius > 0.0) {
                    return Err(InterfaceError::Parameter {
                        spline,
                        name: "radius",
                        value: radius,
                        expected: "a finite support radius > 0 m",
                    });
                }
                let tree = kd_tree(spline, structural)?;
                for (index, p) in aerodynamic.iter().enumerate() {
                    let d = tree.query(p).nearest_one::<SquaredEuclidean<f64>>().execute().distance.sqrt();
                    if d >= radius {
                        return Err(InterfaceError::OutsideSupport { spline, index, distance: d, radius });
                    }
                }
                augmented_operator(spline, structural, aerodynamic, &|r| wendland_c2(r / radius), self)?
            }
        };
        Operator::new(Layout::Scalar, matrix)
    }
}

pub(crate) fn check_smoothing(spline: &'static str, smoothing: f64, tol: f64) -> Result<(), InterfaceError> {
    if !(smoothing.is_finite() && smoothing >= 0.0) {
        return Err(InterfaceError::Parameter {
            spline,
            name: "smoothing",
            value: smoothing,
            expected: "a finite λ ≥ 0",
        });
    }
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        return Err(InterfaceError::Parameter {
            spline,
            name: "degeneracy_tolerance",
            value: tol,
            expected: "a relative tolerance in (0, 1)",
        });
    }
    Ok(())
}

/// The n_a × n_s operator of an RBF `phi` (of the distance in m) with linear augmentation along
/// the non-degenerate principal directions of the structural points.
pub(crate) fn augmented_operator(
    spline: &'static str,
    structural: &[[f64; 3]],
    aerodynamic: &[[f64; 3]],
    phi: &dyn Fn(f64) -> f64,
    params: &RadialBasis,
) -> Result<Mat<f64>, InterfaceError> {
    let n = structural.len();
    let frame = Frame::new(structural, None, params.degeneracy_tolerance);
    if frame.rank == 0 {
        return Err(InterfaceError::Coincident { spline, count: n });
    }
    if params.smoothing == 0.0
        && let Some((first, second)) = find_duplicate(spline, structural, 1e-12 * frame.scale)?
    {
        return Err(InterfaceError::Duplicate { spline, first, second });
    }
    let m = 1 + frame.rank;
    let size = n + m;
    let basis = |p: [f64; 3]| {
        let mut b = [1.0, 0.0, 0.0, 0.0];
        frame.local(p, &mut b[1..]);
        b
    };
    let mut a = Mat::<f64>::zeros(size, size);
    for i in 0..n {
        for j in 0..n {
            a[(i, j)] = phi(norm(sub(structural[i], structural[j])));
        }
        a[(i, i)] += params.smoothing;
        let b = basis(structural[i]);
        for k in 0..m {
            a[(i, n + k)] = b[k];
            a[(n + k, i)] = b[k];
        }
    }
    // Right-hand sides: Bᵀ, one column per aerodynamic point (A is symmetric, so
    // H = B A⁻¹ E gives Hᵀ = Eᵀ A⁻¹ Bᵀ).
    let na = aerodynamic.len();
    let mut rhs = Mat::<f64>::zeros(size, na);
    for (j, p) in aerodynamic.iter().enumerate() {
        for i in 0..n {
            rhs[(i, j)] = phi(norm(sub(*p, structural[i])));
        }
        let b = basis(*p);
        for k in 0..m {
            rhs[(n + k, j)] = b[k];
        }
    }
    let lu = a.full_piv_lu();
    let mut y = lu.solve(&rhs);
    // One step of iterative refinement: the saddle-point system is mildly ill-conditioned for
    // dense point sets, and rigid motion is to be reproduced to round-off.
    let residual = &rhs - &a * &y;
    y += lu.solve(&residual);
    let mut h = Mat::<f64>::zeros(na, n);
    for j in 0..na {
        for i in 0..n {
            let v = y[(i, j)];
            if !v.is_finite() {
                return Err(InterfaceError::Singular {
                    spline,
                    detail: format!("non-finite weight of structural point {i} at aerodynamic point {j}"),
                });
            }
            h[(j, i)] = v;
        }
    }
    Ok(h)
}
