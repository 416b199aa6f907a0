//! Rigid links as multi-point constraints, eliminated exactly by the reduction (`assembly.rs`).
//!
//! - [`RigidLink::Body`] (Nastran's RBE2): the chosen components of each dependent grid follow the
//!   rigid motion of the independent grid: u_d = u_i + θ_i × (x_d − x_i), θ_d = θ_i.
//! - [`RigidLink::Interpolation`] (Nastran's RBE3): the chosen components of the reference grid
//!   are the weighted least-squares rigid motion of the independent grids' chosen components:
//!   u_ref = (Sᵀ W S)⁻¹ Sᵀ W u_ind, a row of S per independent DOF (its rigid motion from the
//!   reference's six), weights w_j on translations and w_j L_c² on rotations with L_c the mean
//!   distance of the independent grids from the reference (as MSC Nastran). It adds no stiffness:
//!   forces on the reference are spread to the independent grids by the transpose, rigid motions
//!   are reproduced exactly.
//!
//! Components are in each grid's displacement frame.

use super::{Components, FeModel};
use crate::StructureError;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use glam::DVec3;

/// Constraint equations: (dependent global DOF, [(global DOF, coefficient)]).
pub type Equations = Vec<(usize, Vec<(usize, f64)>)>;

/// A rigid link.
#[derive(Debug, Clone, PartialEq)]
pub enum RigidLink {
    /// A rigid body: dependent grids' components follow the independent grid.
    Body {
        /// User id.
        id: u32,
        /// Independent grid index.
        independent: usize,
        /// Dependent grid indices.
        dependent: Vec<usize>,
        /// Dependent components.
        components: Components,
    },
    /// An interpolation element: the reference grid's components are the weighted rigid fit of
    /// the independent grids.
    Interpolation {
        /// User id.
        id: u32,
        /// Reference (dependent) grid index.
        reference: usize,
        /// Dependent components of the reference grid.
        components: Components,
        /// (grid index, weight, components) of the independent grids.
        independent: Vec<(usize, f64, Components)>,
    },
}

/// 6 × 6 map from the motion of a point to that of a point at `r` from it (basic axes):
/// u = u₀ − [r]× θ₀, θ = θ₀.
fn rigid_map(r: DVec3) -> [[f64; 6]; 6] {
    let mut g = [[0.0; 6]; 6];
    for (i, row) in g.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let skew = [[0.0, r.z, -r.y], [-r.z, 0.0, r.x], [r.y, -r.x, 0.0]];
    for i in 0..3 {
        g[i][3..6].copy_from_slice(&skew[i]);
    }
    g
}

/// The frame rotation of a grid as a 3 × 3 (rows: frame axes in basic).
fn frame(model: &FeModel, g: usize) -> [[f64; 3]; 3] {
    model.grids[g].frame.unwrap_or([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
}

/// Row `c` (0–5) of diag(Λ, Λ) · A for a 6-column A.
fn rotate_row(l: &[[f64; 3]; 3], a: &[[f64; 6]; 6], c: usize) -> [f64; 6] {
    let base = 3 * (c / 3);
    let mut out = [0.0; 6];
    for (k, o) in out.iter_mut().enumerate() {
        *o = (0..3).map(|m| l[c % 3][m] * a[base + m][k]).sum();
    }
    out
}

/// A' = A · diag(Λᵀ, Λᵀ): columns from basic to the frame.
fn to_frame_columns(a: [[f64; 6]; 6], l: &[[f64; 3]; 3]) -> [[f64; 6]; 6] {
    let mut out = [[0.0; 6]; 6];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, o) in row.iter_mut().enumerate() {
            let base = 3 * (j / 3);
            *o = (0..3).map(|m| a[i][base + m] * l[j % 3][m]).sum();
        }
    }
    out
}

impl RigidLink {
    /// The user id.
    pub fn id(&self) -> u32 {
        match self {
            RigidLink::Body { id, .. } | RigidLink::Interpolation { id, .. } => *id,
        }
    }

    /// The constraint equations: (dependent global DOF, [(global DOF, coefficient)]).
    pub fn equations(&self, model: &FeModel) -> Result<Equations, StructureError> {
        let bad = |message: String| StructureError::Link { id: self.id(), message };
        let n = model.grids.len();
        let check = |g: usize| {
            if g < n { Ok(()) } else { Err(bad(format!("references grid index {g}, but the model has {n} grids"))) }
        };
        let pos = |g: usize| DVec3::from(model.grids[g].position);
        match self {
            RigidLink::Body { independent, dependent, components, .. } => {
                check(*independent)?;
                if dependent.is_empty() {
                    return Err(bad("has no dependent grids".into()));
                }
                let mut out = Vec::new();
                for &d in dependent {
                    check(d)?;
                    if d == *independent {
                        return Err(bad(format!("grid {} is both independent and dependent", model.grids[d].id)));
                    }
                    let g = to_frame_columns(rigid_map(pos(d) - pos(*independent)), &frame(model, *independent));
                    for c in components.iter() {
                        let row = rotate_row(&frame(model, d), &g, c);
                        let coefs = (0..6).filter(|&k| row[k] != 0.0).map(|k| (6 * independent + k, row[k])).collect();
                        out.push((6 * d + c, coefs));
                    }
                }
                Ok(out)
            }
            RigidLink::Interpolation { reference, components, independent, .. } => {
                check(*reference)?;
                if independent.is_empty() {
                    return Err(bad("has no independent grids".into()));
                }
                let r0 = pos(*reference);
                for &(g, w, _) in independent {
                    check(g)?;
                    if g == *reference {
                        return Err(bad(format!("grid {} is both reference and independent", model.grids[g].id)));
                    }
                    if !(w.is_finite() && w > 0.0) {
                        return Err(bad(format!("weight {w} of grid {} must be finite and > 0", model.grids[g].id)));
                    }
                }
                let lc =
                    independent.iter().map(|(g, ..)| (pos(*g) - r0).length()).sum::<f64>() / independent.len() as f64;
                // Rows of S (independent DOF ← reference motion in basic), with weights.
                let mut rows: Vec<(usize, f64, [f64; 6])> = Vec::new();
                for &(g, w, comps) in independent {
                    let map = rigid_map(pos(g) - r0);
                    for c in comps.iter() {
                        let wc = if c < 3 { w } else { w * lc * lc };
                        rows.push((6 * g + c, wc, rotate_row(&frame(model, g), &map, c)));
                    }
                }
                let mut a = Mat::<f64>::zeros(6, 6);
                for (_, w, s) in &rows {
                    for i in 0..6 {
                        for j in 0..6 {
                            a[(i, j)] += w * s[i] * s[j];
                        }
                    }
                }
                // Scale to unit diagonal before judging singularity.
                let d: Vec<f64> = (0..6).map(|i| a[(i, i)].sqrt()).collect();
                let singular = d.iter().any(|&x| x.is_nan() || x <= 0.0)
                    || Mat::from_fn(6, 6, |i, j| a[(i, j)] / (d[i] * d[j]))
                        .self_adjoint_eigenvalues(Side::Lower)
                        .map_or(true, |ev| ev.iter().copied().fold(f64::INFINITY, f64::min) < 1e-10);
                if singular {
                    return Err(bad("its independent grids do not determine a rigid motion of the reference \
                         (coincident or collinear points with too few components)"
                        .into()));
                }
                let llt = a.llt(Side::Lower).map_err(|e| bad(format!("singular fit: {e:?}")))?;
                // G = (Sᵀ W S)⁻¹ Sᵀ W: 6 × (number of independent DOFs), reference in basic axes.
                let stw = Mat::from_fn(6, rows.len(), |i, j| rows[j].1 * rows[j].2[i]);
                let g = llt.solve(&stw);
                let l = frame(model, *reference);
                let mut out = Vec::new();
                for c in components.iter() {
                    let base = 3 * (c / 3);
                    let coefs = (0..rows.len())
                        .map(|j| (rows[j].0, (0..3).map(|m| l[c % 3][m] * g[(base + m, j)]).sum::<f64>()))
                        .filter(|(_, v)| *v != 0.0)
                        .collect();
                    out.push((6 * reference + c, coefs));
                }
                Ok(out)
            }
        }
    }
}
