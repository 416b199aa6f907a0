//! Cell gradients from cell values and boundary-face values.
//!
//! - Least squares (unweighted): ∇φ_i minimises Σ_k (φ_k − φ_i − ∇φ_i·d_ik)² over the face
//!   neighbours k (cell centroids across internal faces, face centres on boundary faces). The
//!   3×3 normal matrix Σ d dᵀ is inverted once per cell. Exact for linear fields on any mesh.
//! - Green–Gauss: ∇φ_i = (1/V_i) Σ_f φ_f S_f with φ_f = w φ_i + (1 − w) φ_j, w = d_jf/(d_if + d_jf)
//!   (distances from the centroids to the face centre) and the boundary-face value on the
//!   boundary. Exact for linear fields when each face centre lies on the line between the two
//!   centroids at the interpolation point (uniform parallelepipeds); first order in general.
//!
//! Boundary values are indexed by boundary face (face − number of internal faces).

use collar_mesh::Mesh;
use collar_mesh::geometry::{CellGeometry, FaceGeometry};
use glam::{DMat3, DVec3};
use rayon::prelude::*;

/// How cell gradients are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GradientMethod {
    /// Unweighted least squares over the face neighbours.
    #[default]
    LeastSquares,
    /// Green–Gauss with distance-weighted face interpolation.
    GreenGauss,
}

/// Precomputed gradient operator of a mesh.
#[derive(Debug, Clone)]
pub struct GradientOperator {
    method: GradientMethod,
    lsq_inverse: Vec<DMat3>,
    gg_weight: Vec<f64>,
    centroids: Vec<DVec3>,
    face_centres: Vec<DVec3>,
    area_vectors: Vec<DVec3>,
    volumes: Vec<f64>,
}

impl GradientOperator {
    /// Builds the operator; a cell whose least-squares matrix is singular gets a zero gradient.
    pub fn new(mesh: &Mesh, faces: &FaceGeometry, cells: &CellGeometry, method: GradientMethod) -> Self {
        let ni = mesh.n_internal_faces();
        let (own, nei) = (mesh.owner(), mesh.neighbour());
        let lsq_inverse = (0..mesh.n_cells())
            .into_par_iter()
            .map(|c| {
                let mut m = DMat3::ZERO;
                for &f in mesh.cell_faces(c) {
                    let d = neighbour_point(f, c, ni, own, nei, cells, faces) - cells.centroids[c];
                    m += outer(d, d);
                }
                let det = m.determinant();
                let scale = m.x_axis.x + m.y_axis.y + m.z_axis.z;
                if det.abs() > 1e-12 * scale.powi(3) { m.inverse() } else { DMat3::ZERO }
            })
            .collect();
        let gg_weight = (0..ni)
            .map(|f| {
                let di = (faces.centres[f] - cells.centroids[own[f]]).length();
                let dj = (faces.centres[f] - cells.centroids[nei[f]]).length();
                dj / (di + dj)
            })
            .collect();
        GradientOperator {
            method,
            lsq_inverse,
            gg_weight,
            centroids: cells.centroids.clone(),
            face_centres: faces.centres.clone(),
            area_vectors: faces.area_vectors.clone(),
            volumes: cells.volumes.clone(),
        }
    }

    /// The method.
    pub fn method(&self) -> GradientMethod {
        self.method
    }

    /// Gradients of `N` cell fields with boundary-face values `boundary`, into `out`.
    pub fn compute<const N: usize>(
        &self,
        mesh: &Mesh,
        cell: &[[f64; N]],
        boundary: &[[f64; N]],
        out: &mut [[DVec3; N]],
    ) {
        let ni = mesh.n_internal_faces();
        let (own, nei) = (mesh.owner(), mesh.neighbour());
        out.par_iter_mut().enumerate().for_each(|(c, g)| {
            *g = [DVec3::ZERO; N];
            match self.method {
                GradientMethod::LeastSquares => {
                    let mut rhs = [DVec3::ZERO; N];
                    for &f in mesh.cell_faces(c) {
                        let (x, v) = if f < ni {
                            let k = if own[f] == c { nei[f] } else { own[f] };
                            (self.centroids[k], &cell[k])
                        } else {
                            (self.face_centres[f], &boundary[f - ni])
                        };
                        let d = x - self.centroids[c];
                        for q in 0..N {
                            rhs[q] += (v[q] - cell[c][q]) * d;
                        }
                    }
                    for q in 0..N {
                        g[q] = self.lsq_inverse[c] * rhs[q];
                    }
                }
                GradientMethod::GreenGauss => {
                    for &f in mesh.cell_faces(c) {
                        let (sign, vf) = if f < ni {
                            let w = self.gg_weight[f];
                            let (a, b) = (&cell[own[f]], &cell[nei[f]]);
                            let vf: [f64; N] = std::array::from_fn(|q| w * a[q] + (1.0 - w) * b[q]);
                            (if own[f] == c { 1.0 } else { -1.0 }, vf)
                        } else {
                            (1.0, boundary[f - ni])
                        };
                        for q in 0..N {
                            g[q] += (sign * vf[q]) * self.area_vectors[f];
                        }
                    }
                    for gq in g.iter_mut() {
                        *gq /= self.volumes[c];
                    }
                }
            }
        });
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

fn neighbour_point(
    f: usize,
    c: usize,
    ni: usize,
    own: &[usize],
    nei: &[usize],
    cells: &CellGeometry,
    faces: &FaceGeometry,
) -> DVec3 {
    if f < ni { cells.centroids[if own[f] == c { nei[f] } else { own[f] }] } else { faces.centres[f] }
}
