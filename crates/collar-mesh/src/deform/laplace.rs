//! Baseline: Laplacian smoothing of the boundary displacement into the volume.
//!
//! Each free node i satisfies Σ_j γ_ij (Δx_i − Δx_j) = 0 over the mesh edges (i, j), with the
//! wall nodes' displacements prescribed and the fixed-patch nodes held at zero (every other
//! boundary node is free, a natural Neumann condition; points of no cell stay put). The diffusivity γ is uniform or grows
//! towards the walls as γ = d^(−q), d the wall distance of the edge midpoint (OpenFOAM's
//! `inverseDistance` diffusivity), which stiffens the mesh near the body. The symmetric positive
//! definite system of the free nodes is solved per component by conjugate gradients with a
//! Jacobi preconditioner. The hierarchical method ([`super::HierarchicalDeformer`]) is measured
//! against this.

use super::krylov::{Csr, pcg};
use super::{DeformError, lumped_wall_weights};
use crate::geometry::wall_distance;
use crate::mesh::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// Edge diffusivity of the Laplacian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Diffusivity {
    /// γ = 1.
    Uniform,
    /// γ = d^(−q) with d the distance (m) of the edge midpoint to the walls.
    InverseDistance {
        /// The exponent q (> 0).
        exponent: f64,
    },
}

/// Parameters of the Laplacian baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LaplaceParams {
    /// Edge diffusivity. Default uniform.
    pub diffusivity: Diffusivity,
    /// Relative residual ‖r‖/‖b‖ at which CG stops. Default 10⁻¹⁰.
    pub tolerance: f64,
    /// Most CG iterations per component. Default 10 000.
    pub max_iterations: usize,
}

impl Default for LaplaceParams {
    fn default() -> Self {
        LaplaceParams { diffusivity: Diffusivity::Uniform, tolerance: 1e-10, max_iterations: 10_000 }
    }
}

impl LaplaceParams {
    /// Parameters with the given diffusivity and the default solver settings.
    pub fn new(diffusivity: Diffusivity) -> Self {
        LaplaceParams { diffusivity, ..Self::default() }
    }
}

/// The assembled Laplacian of a mesh's free nodes.
#[derive(Debug, Clone)]
pub struct LaplaceDeformer {
    params: LaplaceParams,
    wall_nodes: Vec<usize>,
    /// Per mesh point: index among the free nodes, or `usize::MAX` for a Dirichlet node.
    free_index: Vec<usize>,
    free: Vec<usize>,
    /// The Laplacian of the free nodes: Σ_j γ_ij on the diagonal, −γ_ij off it.
    matrix: Csr,
    /// Couplings γ_ij of free node i to wall node j (mesh point index).
    wall: Csr,
}

/// The result of a Laplacian deformation.
#[derive(Debug, Clone, PartialEq)]
pub struct LaplaceResult {
    /// Displacement of every mesh point in m.
    pub displacements: Vec<DVec3>,
    /// CG iterations of the three components.
    pub iterations: [usize; 3],
}

impl LaplaceDeformer {
    /// Assembles the Laplacian for `mesh` with wall patches `walls` and fixed patches `fixed`.
    pub fn new(mesh: &Mesh, walls: &[usize], fixed: &[usize], params: LaplaceParams) -> Result<Self, DeformError> {
        let n_patches = mesh.patches().len();
        if let Some(&p) = walls.iter().chain(fixed).find(|&&p| p >= n_patches) {
            return Err(DeformError::Input(format!("patch index {p} out of range ({n_patches} patches)")));
        }
        if let Diffusivity::InverseDistance { exponent } = params.diffusivity
            && !(exponent > 0.0 && exponent.is_finite())
        {
            return Err(DeformError::Input(format!("diffusivity exponent must be > 0, got {exponent}")));
        }
        let (wall_nodes, _) = lumped_wall_weights(mesh, walls);
        if wall_nodes.is_empty() {
            return Err(DeformError::Input("the wall patches have no faces".into()));
        }
        let n = mesh.n_points();
        const WALL: usize = usize::MAX;
        const FIXED: usize = usize::MAX - 1;
        let mut kind = vec![0usize; n];
        for v in mesh.patch_points(fixed) {
            kind[v] = FIXED;
        }
        for &v in &wall_nodes {
            kind[v] = WALL;
        }
        // Unique edges from the face loops.
        let mut edges: Vec<(usize, usize)> = Vec::with_capacity(mesh.n_faces() * 4);
        for f in 0..mesh.n_faces() {
            let face = mesh.face(f);
            for i in 0..face.len() {
                let (a, b) = (face[i], face[(i + 1) % face.len()]);
                edges.push((a.min(b), a.max(b)));
            }
        }
        edges.par_sort_unstable();
        edges.dedup();
        // Points on no edge belong to no cell: they are left where they are.
        let mut used = vec![false; n];
        for &(a, b) in &edges {
            used[a] = true;
            used[b] = true;
        }
        let mut free_index = vec![usize::MAX; n];
        let mut free = Vec::new();
        for v in 0..n {
            if kind[v] == 0 && used[v] {
                free_index[v] = free.len();
                free.push(v);
            }
        }
        let pts = mesh.points();
        let gamma: Vec<f64> = match params.diffusivity {
            Diffusivity::Uniform => vec![1.0; edges.len()],
            Diffusivity::InverseDistance { exponent } => {
                let mid: Vec<DVec3> = edges.iter().map(|&(a, b)| 0.5 * (pts[a] + pts[b])).collect();
                let floor = 1e-12 * mid.iter().fold(0.0f64, |m, x| m.max(x.abs().max_element())).max(1.0);
                wall_distance(mesh, walls, &mid).iter().map(|d| d.max(floor).powf(-exponent)).collect()
            }
        };
        let nf = free.len();
        let mut t = Vec::with_capacity(4 * edges.len());
        let mut tw = Vec::new();
        for (&(a, b), &g) in edges.iter().zip(&gamma) {
            for (i, j) in [(a, b), (b, a)] {
                let fi = free_index[i];
                if fi == usize::MAX {
                    continue;
                }
                t.push((fi, fi, g));
                match kind[j] {
                    0 if free_index[j] != usize::MAX => t.push((fi, free_index[j], -g)),
                    WALL => tw.push((fi, j, g)),
                    _ => {}
                }
            }
        }
        let matrix = Csr::from_triplets(nf, t);
        let wall = Csr::from_triplets(nf, tw);
        Ok(LaplaceDeformer { params, wall_nodes, free_index, free, matrix, wall })
    }

    /// The wall nodes (sorted) whose displacements [`Self::deform`] takes.
    pub fn wall_nodes(&self) -> &[usize] {
        &self.wall_nodes
    }

    /// Displacements (m) of all points for the wall-node displacements `wall_dx` (in the order
    /// of [`Self::wall_nodes`]).
    pub fn deform(&self, wall_dx: &[DVec3]) -> Result<LaplaceResult, DeformError> {
        if wall_dx.len() != self.wall_nodes.len() {
            return Err(DeformError::Input(format!(
                "{} wall displacements for {} wall nodes",
                wall_dx.len(),
                self.wall_nodes.len()
            )));
        }
        let n_points = self.free_index.len();
        let mut displacements = vec![DVec3::ZERO; n_points];
        for (&v, &d) in self.wall_nodes.iter().zip(wall_dx) {
            displacements[v] = d;
        }
        let mut iterations = [0; 3];
        for (k, it) in iterations.iter_mut().enumerate() {
            let w = &self.wall;
            let b: Vec<f64> = (0..self.free.len())
                .map(|i| (w.row_ptr[i]..w.row_ptr[i + 1]).map(|e| w.vals[e] * displacements[w.cols[e]][k]).sum())
                .collect();
            let mut u = vec![0.0; b.len()];
            let what = format!("Laplacian CG, component {k}");
            *it = pcg(&self.matrix, &b, &mut u, self.params.tolerance, self.params.max_iterations, &what)?;
            for (i, &v) in self.free.iter().enumerate() {
                displacements[v][k] = u[i];
            }
        }
        Ok(LaplaceResult { displacements, iterations })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{BOX_PATCHES, BoxCells, box_mesh_with_cavity};
    use glam::DMat3;

    fn cavity() -> Mesh {
        box_mesh_with_cavity([6, 6, 6], DVec3::splat(-1.0), DVec3::ONE, BoxCells::Hexahedra, Some([2..4, 2..4, 2..4]))
            .unwrap()
    }

    /// On a structured hexahedral mesh the uniform graph Laplacian is exact for linear fields, so
    /// an affine motion of all boundaries is reproduced inside.
    #[test]
    fn uniform_laplacian_reproduces_an_affine_motion() {
        let mesh = cavity();
        let all: Vec<usize> = (0..mesh.patches().len()).collect();
        let lap = LaplaceDeformer::new(&mesh, &all, &[], LaplaceParams::default()).unwrap();
        let t =
            DMat3::from_cols(DVec3::new(0.1, 0.02, 0.0), DVec3::new(-0.05, 0.0, 0.03), DVec3::new(0.0, 0.01, -0.08));
        let s = DVec3::new(0.01, 0.2, -0.1);
        let dx: Vec<DVec3> = lap.wall_nodes().iter().map(|&v| s + t * mesh.points()[v]).collect();
        let out = lap.deform(&dx).unwrap();
        assert!(out.iterations.iter().all(|&i| i > 0 && i < 200), "{:?}", out.iterations);
        let mut used: Vec<usize> = (0..mesh.n_cells()).flat_map(|c| mesh.cell_vertices(c).to_vec()).collect();
        used.sort_unstable();
        used.dedup();
        assert_eq!(used.len(), mesh.n_points() - 1, "the point inside the cavity is in no cell");
        for v in used {
            let x = mesh.points()[v];
            assert!((out.displacements[v] - (s + t * x)).length() < 1e-9);
        }
    }

    #[test]
    fn fixed_far_field_and_distance_diffusivity() {
        let mesh = cavity();
        let wall = mesh.patch_index("cavity").unwrap();
        let far: Vec<usize> = BOX_PATCHES.iter().map(|p| mesh.patch_index(p).unwrap()).collect();
        for diffusivity in [Diffusivity::Uniform, Diffusivity::InverseDistance { exponent: 2.0 }] {
            let lap = LaplaceDeformer::new(&mesh, &[wall], &far, LaplaceParams::new(diffusivity)).unwrap();
            let dx = vec![DVec3::new(0.0, 0.0, 0.1); lap.wall_nodes().len()];
            let out = lap.deform(&dx).unwrap();
            // Far field fixed, the wall moved, the rest in between (maximum principle).
            for (v, d) in out.displacements.iter().enumerate() {
                assert!(d.x.abs() < 1e-12 && d.y.abs() < 1e-12 && d.z >= -1e-12 && d.z <= 0.1 + 1e-12, "{v}: {d}");
            }
            for v in mesh.patch_points(&far) {
                assert_eq!(out.displacements[v], DVec3::ZERO);
            }
        }
        let params = LaplaceParams { max_iterations: 2, ..LaplaceParams::default() };
        let lap = LaplaceDeformer::new(&mesh, &[wall], &far, params).unwrap();
        let e = lap.deform(&vec![DVec3::ONE; lap.wall_nodes().len()]).unwrap_err();
        assert!(matches!(e, DeformError::NotConverged { iterations: 2, .. }), "{e}");
    }
}
