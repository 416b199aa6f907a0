//! Standard cell shapes: vertex counts, outward faces and VTK cell types.

/// The shape of a cell. Standard shapes store their vertices in the VTK/Gmsh order
/// (the same for the linear shapes), positively oriented (see [`CellShape::faces`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellShape {
    /// 4 vertices; (1−0)×(2−0)·(3−0) > 0.
    Tetrahedron,
    /// 8 vertices: bottom quadrilateral 0-1-2-3 counter-clockwise seen from the top 4-5-6-7.
    Hexahedron,
    /// 6 vertices: bottom triangle 0-1-2 counter-clockwise seen from the top triangle 3-4-5.
    Prism,
    /// 5 vertices: base quadrilateral 0-1-2-3 counter-clockwise seen from the apex 4.
    Pyramid,
    /// A general polyhedron known only by its faces; its vertex list is the sorted set of its
    /// faces' vertices.
    Polyhedron,
}

const TET_FACES: &[&[usize]] = &[&[0, 2, 1], &[0, 1, 3], &[1, 2, 3], &[0, 3, 2]];
const HEX_FACES: &[&[usize]] =
    &[&[0, 3, 2, 1], &[4, 5, 6, 7], &[0, 1, 5, 4], &[1, 2, 6, 5], &[2, 3, 7, 6], &[3, 0, 4, 7]];
const PRISM_FACES: &[&[usize]] = &[&[0, 2, 1], &[3, 4, 5], &[0, 1, 4, 3], &[1, 2, 5, 4], &[2, 0, 3, 5]];
const PYRAMID_FACES: &[&[usize]] = &[&[0, 3, 2, 1], &[0, 1, 4], &[1, 2, 4], &[2, 3, 4], &[3, 0, 4]];

const TET_EDGES: &[[usize; 2]] = &[[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];
const HEX_EDGES: &[[usize; 2]] =
    &[[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]];
const PRISM_EDGES: &[[usize; 2]] = &[[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3], [0, 3], [1, 4], [2, 5]];
const PYRAMID_EDGES: &[[usize; 2]] = &[[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]];

impl CellShape {
    /// Number of vertices of a standard shape (`None` for a polyhedron).
    pub fn n_vertices(self) -> Option<usize> {
        match self {
            CellShape::Tetrahedron => Some(4),
            CellShape::Hexahedron => Some(8),
            CellShape::Prism => Some(6),
            CellShape::Pyramid => Some(5),
            CellShape::Polyhedron => None,
        }
    }

    /// Local faces of a standard shape, each ordered so that its right-hand normal points out
    /// of the cell (empty for a polyhedron).
    pub fn faces(self) -> &'static [&'static [usize]] {
        match self {
            CellShape::Tetrahedron => TET_FACES,
            CellShape::Hexahedron => HEX_FACES,
            CellShape::Prism => PRISM_FACES,
            CellShape::Pyramid => PYRAMID_FACES,
            CellShape::Polyhedron => &[],
        }
    }

    /// Local edges of a standard shape (empty for a polyhedron).
    pub fn edges(self) -> &'static [[usize; 2]] {
        match self {
            CellShape::Tetrahedron => TET_EDGES,
            CellShape::Hexahedron => HEX_EDGES,
            CellShape::Prism => PRISM_EDGES,
            CellShape::Pyramid => PYRAMID_EDGES,
            CellShape::Polyhedron => &[],
        }
    }

    /// The VTK cell type number (10, 12, 13, 14, 42).
    pub fn vtk_type(self) -> u8 {
        match self {
            CellShape::Tetrahedron => 10,
            CellShape::Hexahedron => 12,
            CellShape::Prism => 13,
            CellShape::Pyramid => 14,
            CellShape::Polyhedron => 42,
        }
    }

    /// The permutation of local vertices that mirrors the shape (turns a negatively oriented
    /// vertex list into a positive one).
    pub(crate) fn mirror(self) -> &'static [usize] {
        match self {
            CellShape::Tetrahedron => &[0, 2, 1, 3],
            CellShape::Hexahedron => &[4, 5, 6, 7, 0, 1, 2, 3],
            CellShape::Prism => &[3, 4, 5, 0, 1, 2],
            CellShape::Pyramid => &[0, 3, 2, 1, 4],
            CellShape::Polyhedron => &[],
        }
    }

    /// A short lowercase name ("tetrahedron", …).
    pub fn name(self) -> &'static str {
        match self {
            CellShape::Tetrahedron => "tetrahedron",
            CellShape::Hexahedron => "hexahedron",
            CellShape::Prism => "prism",
            CellShape::Pyramid => "pyramid",
            CellShape::Polyhedron => "polyhedron",
        }
    }
}
