//! Baseline: pseudo-linear elasticity with a stiffness inversely proportional to cell volume.
//!
//! The mesh is a linear elastic body with Young's modulus E = 1/V (V the volume of each
//! linear tetrahedron; small cells are stiff and deform little) and Poisson's ratio ν; the wall
//! nodes' displacements are prescribed, fixed-patch nodes held at zero, all other nodes free.
//! Each cell is split into linear tetrahedra on its own vertices (hexahedron 6, prism 3,
//! pyramid 2; polyhedra are refused), with the element stiffness
//! K_ab,ij = V (λ ∂_i N_a ∂_j N_b + μ ∂_j N_a ∂_i N_b + μ δ_ij ∇N_a · ∇N_b). The 3N × 3N system
//! of the free nodes is solved by Jacobi-preconditioned conjugate gradients. Rigid translations
//! and infinitesimal rotations are strain-free, so the method reproduces them exactly.

use super::krylov::{Csr, pcg};
use super::{DeformError, lumped_wall_weights};
use crate::mesh::{CellShape, Mesh};
use glam::{DMat3, DVec3};

/// Parameters of the pseudo-elastic baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ElasticParams {
    /// Poisson's ratio ν in [0, 0.5). Default 0.3.
    pub poisson: f64,
    /// Relative residual at which CG stops. Default 10⁻¹⁰.
    pub tolerance: f64,
    /// Most CG iterations. Default 20 000.
    pub max_iterations: usize,
}

impl Default for ElasticParams {
    fn default() -> Self {
        ElasticParams { poisson: 0.3, tolerance: 1e-10, max_iterations: 20_000 }
    }
}

/// Tetrahedra (local vertex indices) that split each standard shape.
fn split(shape: CellShape) -> &'static [[usize; 4]] {
    match shape {
        CellShape::Tetrahedron => &[[0, 1, 2, 3]],
        // Kuhn's six tetrahedra along the diagonal 0–6 (VTK order).
        CellShape::Hexahedron => &[[0, 1, 2, 6], [0, 2, 3, 6], [0, 3, 7, 6], [0, 7, 4, 6], [0, 4, 5, 6], [0, 5, 1, 6]],
        CellShape::Prism => &[[0, 1, 2, 3], [1, 2, 3, 4], [2, 3, 4, 5]],
        CellShape::Pyramid => &[[0, 1, 2, 4], [0, 2, 3, 4]],
        CellShape::Polyhedron => &[],
    }
}

/// The pseudo-elastic operator of a mesh.
#[derive(Debug, Clone)]
pub struct ElasticDeformer {
    params: ElasticParams,
    wall_nodes: Vec<usize>,
    /// Free DOF index per mesh DOF (3 per point), `usize::MAX` for prescribed ones.
    free_dof: Vec<usize>,
    matrix: Csr,
    /// Coupling of free DOFs to wall DOFs (column = mesh DOF).
    wall: Csr,
}

impl ElasticDeformer {
    /// Assembles the stiffness for `mesh` with wall patches `walls` and fixed patches `fixed`.
    pub fn new(mesh: &Mesh, walls: &[usize], fixed: &[usize], params: ElasticParams) -> Result<Self, DeformError> {
        let n_patches = mesh.patches().len();
        if let Some(&p) = walls.iter().chain(fixed).find(|&&p| p >= n_patches) {
            return Err(DeformError::Input(format!("patch index {p} out of range ({n_patches} patches)")));
        }
        let nu = params.poisson;
        if !(0.0..0.5).contains(&nu) {
            return Err(DeformError::Input(format!("Poisson's ratio must be in [0, 0.5), got {nu}")));
        }
        let (wall_nodes, _) = lumped_wall_weights(mesh, walls);
        if wall_nodes.is_empty() {
            return Err(DeformError::Input("the wall patches have no faces".into()));
        }
        let n = mesh.n_points();
        // 0 free, 1 wall, 2 fixed or in no cell.
        let mut kind = vec![2u8; n];
        for c in 0..mesh.n_cells() {
            if mesh.cell_shape(c) == CellShape::Polyhedron {
                return Err(DeformError::Input(format!(
                    "cell {c} is a polyhedron: the elastic baseline needs standard cells"
                )));
            }
            for &v in mesh.cell_vertices(c) {
                kind[v] = 0;
            }
        }
        for v in mesh.patch_points(fixed) {
            kind[v] = 2;
        }
        for &v in &wall_nodes {
            kind[v] = 1;
        }
        let mut free_dof = vec![usize::MAX; 3 * n];
        let mut nf = 0;
        for v in 0..n {
            if kind[v] == 0 {
                for k in 0..3 {
                    free_dof[3 * v + k] = nf;
                    nf += 1;
                }
            }
        }
        let p = mesh.points();
        let mut t = Vec::new();
        let mut tw = Vec::new();
        for c in 0..mesh.n_cells() {
            let cv = mesh.cell_vertices(c);
            for tet in split(mesh.cell_shape(c)) {
                let v: [usize; 4] = tet.map(|l| cv[l]);
                let j = DMat3::from_cols(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]], p[v[3]] - p[v[0]]);
                let vol = j.determinant().abs() / 6.0;
                if !(vol > 0.0) {
                    return Err(DeformError::Degenerate(format!("cell {c} has a flat sub-tetrahedron {v:?}")));
                }
                // ∇N_1..3 are the rows of J⁻¹; ∇N_0 = −Σ.
                let inv = j.inverse().transpose();
                let g = [-(inv.x_axis + inv.y_axis + inv.z_axis), inv.x_axis, inv.y_axis, inv.z_axis];
                let e = 1.0 / vol;
                let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
                let mu = e / (2.0 * (1.0 + nu));
                for a in 0..4 {
                    for b in 0..4 {
                        let ga = g[a];
                        let gb = g[b];
                        let dot = ga.dot(gb);
                        for i in 0..3 {
                            let row = free_dof[3 * v[a] + i];
                            if row == usize::MAX {
                                continue;
                            }
                            for jj in 0..3 {
                                let mut k = lambda * ga[i] * gb[jj] + mu * ga[jj] * gb[i];
                                if i == jj {
                                    k += mu * dot;
                                }
                                let k = vol * k;
                                let col = free_dof[3 * v[b] + jj];
                                if col != usize::MAX {
                                    t.push((row, col, k));
                                } else if kind[v[b]] == 1 {
                                    tw.push((row, 3 * v[b] + jj, k));
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(ElasticDeformer {
            params,
            wall_nodes,
            free_dof,
            matrix: Csr::from_triplets(nf, t),
            wall: Csr::from_triplets(nf, tw),
        })
    }

    /// The wall nodes (sorted) whose displacements [`Self::deform`] takes.
    pub fn wall_nodes(&self) -> &[usize] {
        &self.wall_nodes
    }

    /// Displacements (m) of all points for the wall-node displacements `wall_dx`, and the CG
    /// iterations.
    pub fn deform(&self, wall_dx: &[DVec3]) -> Result<(Vec<DVec3>, usize), DeformError> {
        if wall_dx.len() != self.wall_nodes.len() {
            return Err(DeformError::Input(format!(
                "{} wall displacements for {} wall nodes",
                wall_dx.len(),
                self.wall_nodes.len()
            )));
        }
        let n = self.free_dof.len() / 3;
        let mut u_all = vec![0.0; 3 * n];
        for (&v, d) in self.wall_nodes.iter().zip(wall_dx) {
            u_all[3 * v..3 * v + 3].copy_from_slice(&d.to_array());
        }
        let w = &self.wall;
        let b: Vec<f64> = (0..w.n())
            .map(|r| -(w.row_ptr[r]..w.row_ptr[r + 1]).map(|k| w.vals[k] * u_all[w.cols[k]]).sum::<f64>())
            .collect();
        let mut u = vec![0.0; b.len()];
        let it = pcg(&self.matrix, &b, &mut u, self.params.tolerance, self.params.max_iterations, "pseudo-elastic CG")?;
        for (dof, &f) in self.free_dof.iter().enumerate() {
            if f != usize::MAX {
                u_all[dof] = u[f];
            }
        }
        Ok(((0..n).map(|v| DVec3::new(u_all[3 * v], u_all[3 * v + 1], u_all[3 * v + 2])).collect(), it))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{BOX_PATCHES, BoxCells, box_mesh_with_cavity};
    use crate::geometry::cell_geometry;

    #[test]
    fn sub_tetrahedra_fill_the_cells() {
        for kind in [BoxCells::Hexahedra, BoxCells::Mixed] {
            let mesh = crate::generate::box_mesh([2, 2, 2], DVec3::ZERO, DVec3::new(1.0, 2.0, 0.5), kind).unwrap();
            let vols = cell_geometry(&mesh).volumes;
            let p = mesh.points();
            for (c, vol) in vols.iter().enumerate() {
                let cv = mesh.cell_vertices(c);
                let sum: f64 = split(mesh.cell_shape(c))
                    .iter()
                    .map(|t| {
                        let v = t.map(|l| p[cv[l]]);
                        DMat3::from_cols(v[1] - v[0], v[2] - v[0], v[3] - v[0]).determinant().abs() / 6.0
                    })
                    .sum();
                assert!((sum - vol).abs() < 1e-15, "{kind:?} cell {c}");
            }
        }
    }

    /// A translation plus an infinitesimal rotation of the wall, with the outer boundary free,
    /// moves the whole mesh the same way (zero strain).
    #[test]
    fn strain_free_motions_are_reproduced() {
        let mesh =
            box_mesh_with_cavity([6, 6, 6], DVec3::splat(-1.0), DVec3::ONE, BoxCells::Mixed, Some([2..4, 2..4, 2..4]))
                .unwrap();
        let wall = mesh.patch_index("cavity").unwrap();
        let el = ElasticDeformer::new(&mesh, &[wall], &[], ElasticParams::default()).unwrap();
        let omega = DVec3::new(0.01, -0.02, 0.015);
        let t = DVec3::new(0.1, 0.0, -0.05);
        let motion = |x: DVec3| t + omega.cross(x);
        let dx: Vec<DVec3> = el.wall_nodes().iter().map(|&v| motion(mesh.points()[v])).collect();
        let (d, it) = el.deform(&dx).unwrap();
        assert!(it > 0);
        for c in 0..mesh.n_cells() {
            for &v in mesh.cell_vertices(c) {
                assert!((d[v] - motion(mesh.points()[v])).length() < 1e-9, "{v}");
            }
        }
        // With the far field fixed the solution lies between: displacement decays outwards.
        let far: Vec<usize> = BOX_PATCHES.iter().map(|p| mesh.patch_index(p).unwrap()).collect();
        let el = ElasticDeformer::new(&mesh, &[wall], &far, ElasticParams::default()).unwrap();
        let (d, _) = el.deform(&vec![DVec3::new(0.0, 0.0, 0.1); el.wall_nodes().len()]).unwrap();
        for v in mesh.patch_points(&far) {
            assert_eq!(d[v], DVec3::ZERO);
        }
        let mid = mesh.points().iter().position(|x| (*x - DVec3::new(0.0, 0.0, 2.0 / 3.0)).length() < 1e-12).unwrap();
        assert!(d[mid].z > 0.0 && d[mid].z < 0.1, "{}", d[mid]);
        assert!(
            ElasticDeformer::new(&mesh, &[wall], &[], ElasticParams { poisson: 0.5, ..Default::default() }).is_err()
        );
    }
}
