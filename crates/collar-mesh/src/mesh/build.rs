//! Construction from cell-vertex lists: faces derived, matched and oriented out of their owner.

use super::{CellShape, Mesh, Patch};
use crate::error::MeshError;
use crate::geometry::signed_volume;
use glam::DVec3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Cells given by shape and vertex list (VTK/Gmsh order), stored compactly.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellList {
    shapes: Vec<CellShape>,
    offsets: Vec<usize>,
    vertices: Vec<usize>,
}

impl CellList {
    /// An empty list.
    pub fn new() -> Self {
        CellList { shapes: Vec::new(), offsets: vec![0], vertices: Vec::new() }
    }

    /// Appends a cell. The vertex count is checked by [`Mesh::from_cells`].
    pub fn push(&mut self, shape: CellShape, vertices: &[usize]) {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.shapes.push(shape);
        self.vertices.extend_from_slice(vertices);
        self.offsets.push(self.vertices.len());
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// Whether there are no cells.
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// Shape and vertices of cell `i`.
    pub fn get(&self, i: usize) -> (CellShape, &[usize]) {
        (self.shapes[i], &self.vertices[self.offsets[i]..self.offsets[i + 1]])
    }
}

/// Boundary faces (triangles or quadrilaterals) with the index of the patch they belong to.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BoundaryList {
    offsets: Vec<usize>,
    vertices: Vec<usize>,
    patch: Vec<usize>,
}

impl BoundaryList {
    /// An empty list.
    pub fn new() -> Self {
        BoundaryList { offsets: vec![0], vertices: Vec::new(), patch: Vec::new() }
    }

    /// Appends a boundary face (any orientation) belonging to patch `patch`.
    pub fn push(&mut self, vertices: &[usize], patch: usize) {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.vertices.extend_from_slice(vertices);
        self.offsets.push(self.vertices.len());
        self.patch.push(patch);
    }

    /// Number of faces.
    pub fn len(&self) -> usize {
        self.patch.len()
    }

    /// Whether there are no faces.
    pub fn is_empty(&self) -> bool {
        self.patch.is_empty()
    }

    /// Vertices and patch of face `i`.
    pub fn get(&self, i: usize) -> (&[usize], usize) {
        (&self.vertices[self.offsets[i]..self.offsets[i + 1]], self.patch[i])
    }
}

/// Name of the patch that collects boundary faces no boundary element claimed.
pub const DEFAULT_PATCH: &str = "defaultFaces";

type FaceKey = [usize; 4];

/// The multiply-rotate hash of rustc's FxHasher: several times faster than SipHash on the face
/// keys (vertex indices, not attacker-controlled in a way that matters for a mesh build).
#[derive(Default)]
struct FxHasher(u64);

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(w));
        }
    }

    fn write_u64(&mut self, w: u64) {
        self.0 = (self.0.rotate_left(5) ^ w).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_usize(&mut self, w: usize) {
        self.write_u64(w as u64);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

type FaceIndex = HashMap<FaceKey, usize, BuildHasherDefault<FxHasher>>;

fn face_key(v: &[usize]) -> Option<FaceKey> {
    if v.len() < 3 || v.len() > 4 {
        return None;
    }
    let mut k = [usize::MAX; 4];
    k[..v.len()].copy_from_slice(v);
    k.sort_unstable();
    Some(k)
}

/// Whether loop `b` runs through the same vertices as loop `a` in the opposite direction.
fn is_reversed(a: &[usize], b: &[usize]) -> bool {
    let n = a.len();
    match a.iter().position(|&v| v == b[0]) {
        Some(k) => a[(k + n - 1) % n] == b[1],
        None => false,
    }
}

struct FaceRec {
    vertices: [usize; 4],
    len: usize,
    owner: usize,
    neighbour: Option<usize>,
}

impl Mesh {
    /// Builds a mesh from standard cells ([`CellShape::Polyhedron`] is not accepted here: use
    /// [`Mesh::from_faces`]) and boundary faces with patch names.
    ///
    /// Faces are derived from the cells and matched by their vertex sets; a face seen by two
    /// cells must be traversed in opposite directions by them. A cell whose vertex list is
    /// negatively oriented (mirrored, as some generators write them) is re-ordered to positive
    /// orientation first. Boundary faces are assigned to the patch of the matching entry of
    /// `boundary`; faces of the boundary without an entry go to an extra patch
    /// [`DEFAULT_PATCH`]. Entries of `boundary` that match an internal face are ignored
    /// (Gmsh meshes often tag interior surfaces); entries that match no face are an error.
    pub fn from_cells(
        points: Vec<DVec3>,
        cells: &CellList,
        boundary: &BoundaryList,
        patch_names: &[String],
    ) -> Result<Mesh, MeshError> {
        let n_points = points.len();
        let n_cells = cells.len();
        let mut shapes = Vec::with_capacity(n_cells);
        let mut cell_offsets = Vec::with_capacity(n_cells + 1);
        cell_offsets.push(0);
        let mut cell_vertices = Vec::with_capacity(cells.vertices.len());
        let mut faces: Vec<FaceRec> = Vec::new();
        let mut index: FaceIndex = FaceIndex::with_capacity_and_hasher(cells.vertices.len() / 2, Default::default());
        for c in 0..n_cells {
            let (shape, verts) = cells.get(c);
            let Some(nv) = shape.n_vertices() else {
                return Err(MeshError::Cell { cell: c, reason: "polyhedra need a face description".into() });
            };
            if verts.len() != nv {
                return Err(MeshError::Cell {
                    cell: c,
                    reason: format!("a {} needs {nv} vertices, got {}", shape.name(), verts.len()),
                });
            }
            for (k, &v) in verts.iter().enumerate() {
                if v >= n_points {
                    return Err(MeshError::PointIndex { context: format!("cell {c}"), index: v, n_points });
                }
                if verts[..k].contains(&v) {
                    return Err(MeshError::Cell { cell: c, reason: format!("vertex {v} appears twice") });
                }
            }
            let mut v = [0usize; 8];
            v[..nv].copy_from_slice(verts);
            let vol = signed_volume(&points, shape.faces().iter().map(|lf| lf.iter().map(|&i| v[i])));
            if vol < 0.0 {
                let m = shape.mirror();
                let orig = v;
                for i in 0..nv {
                    v[i] = orig[m[i]];
                }
            }
            shapes.push(shape);
            cell_vertices.extend_from_slice(&v[..nv]);
            cell_offsets.push(cell_vertices.len());
            for lf in shape.faces() {
                let mut fv = [usize::MAX; 4];
                for (i, &l) in lf.iter().enumerate() {
                    fv[i] = v[l];
                }
                let len = lf.len();
                let key = face_key(&fv[..len]).expect("standard faces have 3 or 4 vertices");
                match index.entry(key) {
                    std::collections::hash_map::Entry::Vacant(slot) => {
                        slot.insert(faces.len());
                        faces.push(FaceRec { vertices: fv, len, owner: c, neighbour: None });
                    }
                    std::collections::hash_map::Entry::Occupied(slot) => {
                        let f = *slot.get();
                        let rec = &mut faces[f];
                        if let Some(other) = rec.neighbour {
                            return Err(MeshError::Face {
                                face: f,
                                reason: format!(
                                    "vertices {:?} are shared by more than two cells ({}, {other}, {c})",
                                    &fv[..len],
                                    rec.owner
                                ),
                            });
                        }
                        if !is_reversed(&rec.vertices[..rec.len], &fv[..len]) {
                            return Err(MeshError::Cell {
                                cell: c,
                                reason: format!(
                                    "face {:?} is traversed in the same direction as by cell {}: the cells \
                                     overlap or one of them is inverted",
                                    &fv[..len],
                                    rec.owner
                                ),
                            });
                        }
                        rec.neighbour = Some(c);
                    }
                }
            }
        }
        // Boundary assignment.
        let n_patches = patch_names.len();
        let mut face_patch: Vec<usize> = vec![usize::MAX; faces.len()];
        for i in 0..boundary.len() {
            let (verts, p) = boundary.get(i);
            if p >= n_patches {
                return Err(MeshError::Topology(format!(
                    "boundary face {i} refers to patch {p} but only {n_patches} patches are named"
                )));
            }
            let key = face_key(verts).ok_or_else(|| {
                MeshError::Topology(format!("boundary face {i} has {} vertices (3 or 4 expected)", verts.len()))
            })?;
            let Some(&f) = index.get(&key) else {
                return Err(MeshError::Topology(format!(
                    "boundary face {i} (vertices {verts:?}, patch `{}`) is not a face of any cell",
                    patch_names[p]
                )));
            };
            if faces[f].neighbour.is_some() {
                continue;
            }
            if face_patch[f] != usize::MAX && face_patch[f] != p {
                return Err(MeshError::Topology(format!(
                    "boundary face {i} (vertices {verts:?}) is in both patches `{}` and `{}`",
                    patch_names[face_patch[f]], patch_names[p]
                )));
            }
            face_patch[f] = p;
        }
        let mut names: Vec<String> = patch_names.to_vec();
        let unassigned = faces.iter().zip(&face_patch).any(|(r, &p)| r.neighbour.is_none() && p == usize::MAX);
        if unassigned {
            if names.iter().any(|n| n == DEFAULT_PATCH) {
                return Err(MeshError::Patch {
                    patch: DEFAULT_PATCH.into(),
                    reason: "reserved for unassigned boundary faces".into(),
                });
            }
            names.push(DEFAULT_PATCH.into());
            for (r, p) in faces.iter().zip(face_patch.iter_mut()) {
                if r.neighbour.is_none() && *p == usize::MAX {
                    *p = n_patches;
                }
            }
        }
        // Ordering: internal faces by (owner, neighbour), then boundary faces by patch.
        let mut internal: Vec<usize> = (0..faces.len()).filter(|&f| faces[f].neighbour.is_some()).collect();
        internal.sort_by_key(|&f| (faces[f].owner, faces[f].neighbour));
        let mut bnd: Vec<usize> = (0..faces.len()).filter(|&f| faces[f].neighbour.is_none()).collect();
        bnd.sort_by_key(|&f| face_patch[f]);
        let mut patches = Vec::with_capacity(names.len());
        let mut start = internal.len();
        for (p, name) in names.into_iter().enumerate() {
            let size = bnd.iter().filter(|&&f| face_patch[f] == p).count();
            patches.push(Patch { name, start, size });
            start += size;
        }
        let n_faces = faces.len();
        let mut face_offsets = Vec::with_capacity(n_faces + 1);
        face_offsets.push(0);
        let mut face_vertices = Vec::with_capacity(n_faces * 4);
        let mut owner = Vec::with_capacity(n_faces);
        let mut neighbour = Vec::with_capacity(internal.len());
        for &f in internal.iter().chain(&bnd) {
            let r = &faces[f];
            face_vertices.extend_from_slice(&r.vertices[..r.len]);
            face_offsets.push(face_vertices.len());
            owner.push(r.owner);
            if let Some(n) = r.neighbour {
                neighbour.push(n);
            }
        }
        Ok(Mesh::from_parts(
            points,
            face_offsets,
            face_vertices,
            owner,
            neighbour,
            patches,
            shapes,
            cell_offsets,
            cell_vertices,
        ))
    }
}
