//! 2-D meshes as one layer of 3-D cells.

use super::{BoundaryList, CellList, CellShape, Mesh};
use crate::error::MeshError;
use glam::DVec3;

/// A planar mesh in the xy plane: triangles and quadrilaterals with named boundary edges.
/// Finite-volume solvers treat it as one layer of prisms and hexahedra ([`Mesh2d::extrude`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh2d {
    /// Point coordinates in m; z is ignored.
    pub points: Vec<DVec3>,
    /// Cells: three (triangle) or four (quadrilateral) point indices each, any orientation.
    pub cells: Vec<Vec<usize>>,
    /// Boundary edges with the index of their patch in `patch_names`.
    pub edges: Vec<([usize; 2], usize)>,
    /// Names of the edge patches.
    pub patch_names: Vec<String>,
}

/// Patch name of the extruded layer's face in the plane z = 0.
pub const BACK_PATCH: &str = "back";
/// Patch name of the extruded layer's face in the plane z = thickness.
pub const FRONT_PATCH: &str = "front";

impl Mesh2d {
    /// One layer of cells between z = 0 and z = `thickness` (m): triangles become prisms,
    /// quadrilaterals hexahedra, edges quadrilateral faces of their patch, and the two planes
    /// the patches [`BACK_PATCH`] and [`FRONT_PATCH`] (OpenFOAM's "empty" patches). Point `i` of
    /// the planar mesh becomes points `i` (z = 0) and `i + n` (z = thickness).
    pub fn extrude(&self, thickness: f64) -> Result<Mesh, MeshError> {
        if !(thickness.is_finite() && thickness > 0.0) {
            return Err(MeshError::Topology(format!("extrusion thickness must be > 0 m, got {thickness}")));
        }
        for name in [BACK_PATCH, FRONT_PATCH] {
            if self.patch_names.iter().any(|p| p == name) {
                return Err(MeshError::Patch { patch: name.into(), reason: "reserved for the 2-D planes".into() });
            }
        }
        let n = self.points.len();
        let mut points = Vec::with_capacity(2 * n);
        points.extend(self.points.iter().map(|p| DVec3::new(p.x, p.y, 0.0)));
        points.extend(self.points.iter().map(|p| DVec3::new(p.x, p.y, thickness)));
        let mut names = self.patch_names.clone();
        let back = names.len();
        names.push(BACK_PATCH.into());
        names.push(FRONT_PATCH.into());
        let mut cells = CellList::new();
        let mut boundary = BoundaryList::new();
        for (c, cell) in self.cells.iter().enumerate() {
            if let Some(&v) = cell.iter().find(|&&v| v >= n) {
                return Err(MeshError::PointIndex { context: format!("2-D cell {c}"), index: v, n_points: n });
            }
            let top: Vec<usize> = cell.iter().map(|&v| v + n).collect();
            let all: Vec<usize> = cell.iter().chain(&top).copied().collect();
            match cell.len() {
                3 => cells.push(CellShape::Prism, &all),
                4 => cells.push(CellShape::Hexahedron, &all),
                k => {
                    return Err(MeshError::Cell {
                        cell: c,
                        reason: format!("2-D cells need 3 or 4 vertices, got {k}"),
                    });
                }
            }
            boundary.push(cell, back);
            boundary.push(&top, back + 1);
        }
        for (e, &([a, b], p)) in self.edges.iter().enumerate() {
            if a >= n || b >= n {
                return Err(MeshError::PointIndex { context: format!("2-D edge {e}"), index: a.max(b), n_points: n });
            }
            boundary.push(&[a, b, b + n, a + n], p);
        }
        Mesh::from_cells(points, &cells, &boundary, &names)
    }
}
