//! Swept volumes of faces and face volume fluxes that satisfy the discrete geometric
//! conservation law (DGCL) of ALE finite-volume schemes.
//!
//! Between two configurations x⁰ and x¹ every point moves on the straight line
//! x(t) = x⁰ + t (x¹ − x⁰), t ∈ [0, 1]. A face is split into the same triangles as in
//! [`crate::geometry`] (about its vertex mean, which moves linearly too); a triangle sweeps
//!
//! ```text
//! δV = ∫₀¹ ∫_T(t) ẋ · n dA dt = ẋ_c · ∫₀¹ N(t) dt = ẋ_c · (N(0) + 4 N(½) + N(1)) / 6,
//! ```
//!
//! with ẋ_c the (constant) velocity of its centroid and N(t) = ½ (b − a) × (c − a) its area
//! vector, quadratic in t, so Simpson's rule is exact. Summed over the outward faces of a cell,
//! the swept volumes equal the change of the cell's volume (as [`crate::geometry::cell_geometry`]
//! computes it) up to round-off, for any motion: that is the DGCL of the implicit Euler scheme,
//! with face volume fluxes δV_f / Δt. For BDF2 the fluxes (3 δV_f^{n+1/2} − δV_f^{n−1/2}) / (2Δt)
//! satisfy (3V^{n+1} − 4V^n + V^{n−1}) / (2Δt) = Σ_f flux_f exactly in the same way.

use crate::geometry::vertex_mean;
use crate::mesh::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// Volume (m³) swept by the polygon `face` moving linearly from `x0` to `x1`, positive along
/// its right-hand normal.
fn swept_polygon(x0: &[DVec3], x1: &[DVec3], face: &[usize]) -> f64 {
    let n = face.len();
    let c0 = (vertex_mean(x0, face), vertex_mean(x1, face));
    let mut vol = 0.0;
    let tris = if n == 3 { 1 } else { n };
    for i in 0..tris {
        let (a, b, c) = if n == 3 {
            ((x0[face[0]], x1[face[0]]), (x0[face[1]], x1[face[1]]), (x0[face[2]], x1[face[2]]))
        } else {
            (c0, (x0[face[i]], x1[face[i]]), (x0[face[(i + 1) % n]], x1[face[(i + 1) % n]]))
        };
        let at = |t: f64, p: (DVec3, DVec3)| p.0 + (p.1 - p.0) * t;
        let area = |t: f64| 0.5 * (at(t, b) - at(t, a)).cross(at(t, c) - at(t, a));
        let velocity = ((a.1 - a.0) + (b.1 - b.0) + (c.1 - c.0)) / 3.0;
        vol += velocity.dot((area(0.0) + 4.0 * area(0.5) + area(1.0)) / 6.0);
    }
    vol
}

/// Volume (m³) swept by every face of `mesh` when its points move linearly from `x0` to `x1`
/// (m, one per point), positive along the face normal (out of the owner). `None` if the point
/// arrays do not match the mesh.
pub fn swept_volumes(mesh: &Mesh, x0: &[DVec3], x1: &[DVec3]) -> Option<Vec<f64>> {
    if x0.len() != mesh.n_points() || x1.len() != mesh.n_points() {
        return None;
    }
    Some((0..mesh.n_faces()).into_par_iter().map(|f| swept_polygon(x0, x1, mesh.face(f))).collect())
}

/// Face volume fluxes (m³/s) of the implicit Euler scheme over a step `dt` (s): δV_f / Δt.
pub fn face_fluxes_euler(swept: &[f64], dt: f64) -> Vec<f64> {
    swept.iter().map(|v| v / dt).collect()
}

/// Face volume fluxes (m³/s) of BDF2 with a constant step `dt` (s), from the swept volumes of the
/// last two steps: (3 δV^{n+1/2} − δV^{n−1/2}) / (2Δt).
pub fn face_fluxes_bdf2(swept_new: &[f64], swept_old: &[f64], dt: f64) -> Vec<f64> {
    swept_new.iter().zip(swept_old).map(|(a, b)| (3.0 * a - b) / (2.0 * dt)).collect()
}

/// Σ over the faces of each cell of the outward face values (flux or swept volume).
pub fn cell_sums(mesh: &Mesh, face_values: &[f64]) -> Vec<f64> {
    let mut sum = vec![0.0; mesh.n_cells()];
    for (f, &o) in mesh.owner().iter().enumerate() {
        sum[o] += face_values[f];
    }
    for (f, &n) in mesh.neighbour().iter().enumerate() {
        sum[n] -= face_values[f];
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{BoxCells, box_mesh};
    use crate::geometry::cell_geometry;

    /// A smooth motion with rotation, shear and a bump, scaled by `s`.
    fn motion(x: DVec3, s: f64) -> DVec3 {
        let r = crate::deform::rotation_matrix(DVec3::new(0.2, -0.1, 0.3) * s);
        r * x + s * DVec3::new(0.1 * (3.0 * x.y).sin(), 0.05 * x.x * x.z, 0.08 * (2.0 * x.x + x.y).cos())
    }

    fn moved(mesh: &Mesh, s: f64) -> Vec<DVec3> {
        mesh.points().iter().map(|&x| motion(x, s)).collect()
    }

    fn volumes_at(mesh: &Mesh, x: &[DVec3]) -> Vec<f64> {
        let mut m = mesh.clone();
        m.points_mut().copy_from_slice(x);
        cell_geometry(&m).volumes
    }

    #[test]
    fn swept_volumes_sum_to_the_volume_change() {
        for kind in [BoxCells::Tetrahedra, BoxCells::Mixed] {
            let mesh = box_mesh([4, 3, 3], DVec3::ZERO, DVec3::ONE, kind).unwrap();
            let x0 = moved(&mesh, 0.3);
            let x1 = moved(&mesh, 1.0);
            let swept = swept_volumes(&mesh, &x0, &x1).unwrap();
            let sums = cell_sums(&mesh, &swept);
            let (v0, v1) = (volumes_at(&mesh, &x0), volumes_at(&mesh, &x1));
            for c in 0..mesh.n_cells() {
                let dv = v1[c] - v0[c];
                assert!((sums[c] - dv).abs() <= 1e-12 * v0[c], "{kind:?} cell {c}: {} vs {dv}", sums[c]);
            }
            // Rigid translation of the whole box: the interior sweeps, the cells do not change.
            let x2: Vec<DVec3> = x1.iter().map(|p| *p + DVec3::new(0.3, -0.2, 0.1)).collect();
            let sums = cell_sums(&mesh, &swept_volumes(&mesh, &x1, &x2).unwrap());
            assert!(sums.iter().zip(&v1).all(|(s, v)| s.abs() <= 1e-12 * v));
        }
        let mesh = box_mesh([1, 1, 1], DVec3::ZERO, DVec3::ONE, BoxCells::Hexahedra).unwrap();
        assert!(swept_volumes(&mesh, &[], mesh.points()).is_none());
    }

    /// BDF2 with DGCL fluxes keeps a uniform field uniform: V^{n+1} u^{n+1} =
    /// (4 V^n u^n − V^{n−1} u^{n−1}) / 3 + (2Δt/3) Σ_f flux_f u.
    #[test]
    fn a_uniform_field_stays_uniform_under_bdf2() {
        let mesh = box_mesh([3, 3, 2], DVec3::ZERO, DVec3::ONE, BoxCells::Mixed).unwrap();
        let dt = 0.01;
        let u = 1.7;
        let steps: Vec<Vec<DVec3>> = (0..6).map(|k| moved(&mesh, 0.2 * k as f64)).collect();
        let vols: Vec<Vec<f64>> = steps.iter().map(|x| volumes_at(&mesh, x)).collect();
        for n in 1..5 {
            let new = swept_volumes(&mesh, &steps[n], &steps[n + 1]).unwrap();
            let old = swept_volumes(&mesh, &steps[n - 1], &steps[n]).unwrap();
            let sums = cell_sums(&mesh, &face_fluxes_bdf2(&new, &old, dt));
            for c in 0..mesh.n_cells() {
                let rhs = (4.0 * vols[n][c] * u - vols[n - 1][c] * u) / 3.0 + 2.0 * dt / 3.0 * sums[c] * u;
                let u_new = rhs / vols[n + 1][c];
                assert!((u_new - u).abs() < 1e-12, "step {n} cell {c}: {u_new}");
            }
            let euler = cell_sums(&mesh, &face_fluxes_euler(&new, dt));
            for c in 0..mesh.n_cells() {
                let u_new = (vols[n][c] * u + dt * euler[c] * u) / vols[n + 1][c];
                assert!((u_new - u).abs() < 1e-12);
            }
        }
    }
}
