//! Mesh quality: non-orthogonality, skewness, aspect ratio, scaled Jacobian, tetrahedral shape
//! measures, inverted cells and faces, histograms.
//!
//! Definitions (C_P, C_N the owner and neighbour centroids, c_f the face centre, S_f its area
//! vector; for a boundary face d is taken from C_P to c_f):
//!
//! - **non-orthogonality** of a face: the angle (rad) between d = C_N − C_P and S_f
//!   (OpenFOAM `checkMesh`);
//! - **skewness** of an internal face: |c_f − x_i| / |d|, x_i the point where the line C_P C_N
//!   crosses the face plane; of a boundary face: the distance of c_f from the foot of the
//!   perpendicular from C_P, over that perpendicular's length (OpenFOAM's face skewness);
//! - **aspect ratio** of a cell: longest over shortest edge (1 for a cube, a regular tetrahedron);
//! - **scaled Jacobian** of a standard cell: the minimum over its corners of
//!   (e₁ × e₂) · e₃ / (|e₁||e₂||e₃|) for the three edges e at the corner taken right-handed
//!   (base corners only for a pyramid), multiplied by √2 for tetrahedra and pyramids and by 2/√3
//!   for prisms so that the regular shapes give 1 (the normalisation of Sandia's Verdict library,
//!   Stimpson et al., *The Verdict Geometric Quality Library*, SAND2007-1751); negative for an
//!   inverted corner; undefined (NaN) for polyhedra;
//! - **tetrahedral measures** (Liu & Joe, *Relationship between tetrahedron shape measures*, BIT 34,
//!   1994; Parthasarathy, Graichen & Hathaway, Finite Elem. Anal. Des. 15, 1994), all 1 for the
//!   regular tetrahedron, 0 for a flat one, negative when inverted:
//!   - ρ = 3 r_in / R_circ, the radius ratio (r_in = 3V/A, A the total face area;
//!     R_circ from the products of opposite edge lengths),
//!   - η = 12 (3V)^{2/3} / Σ l_ij², the mean ratio,
//!   - γ = 6√2 V / l_rms³ with l_rms² = Σ l_ij² / 6, the volume–edge ratio (the inverse of
//!     Verdict's "aspect γ").
//!
//!   The thesis the design follows states its measures ρ, γ, η in its eq. 3.18, which is not in
//!   the project's design notes; these standard definitions stand in for it.

use crate::geometry::{CellGeometry, FaceGeometry, cell_geometry, face_geometry, vertex_mean};
use crate::mesh::{CellShape, Mesh};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::SQRT_2;

/// Non-orthogonality (rad) of every face.
pub fn non_orthogonality(mesh: &Mesh, faces: &FaceGeometry, cells: &CellGeometry) -> Vec<f64> {
    (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let cp = cells.centroids[mesh.owner()[f]];
            let d = if f < mesh.n_internal_faces() {
                cells.centroids[mesh.neighbour()[f]] - cp
            } else {
                faces.centres[f] - cp
            };
            let s = faces.area_vectors[f];
            // atan2 rather than acos: well conditioned near 0 (acos(1 − ε) ≈ √(2ε)).
            if d.length() * s.length() > 0.0 { d.cross(s).length().atan2(d.dot(s)) } else { 0.0 }
        })
        .collect()
}

/// Skewness (dimensionless) of every face.
pub fn skewness(mesh: &Mesh, faces: &FaceGeometry, cells: &CellGeometry) -> Vec<f64> {
    (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let cp = cells.centroids[mesh.owner()[f]];
            let cf = faces.centres[f];
            let s = faces.area_vectors[f];
            if f < mesh.n_internal_faces() {
                let d = cells.centroids[mesh.neighbour()[f]] - cp;
                let ds = d.dot(s);
                if ds.abs() == 0.0 || d.length() == 0.0 {
                    return f64::INFINITY;
                }
                let xi = cp + d * ((cf - cp).dot(s) / ds);
                (cf - xi).length() / d.length()
            } else {
                let n = s.normalize_or_zero();
                let cpf = cf - cp;
                let perp = n * n.dot(cpf);
                let len = perp.length();
                if len > 0.0 { (cpf - perp).length() / len } else { f64::INFINITY }
            }
        })
        .collect()
}

/// Distinct edges of cell `c` as vertex pairs.
fn cell_edges(mesh: &Mesh, c: usize) -> Vec<[usize; 2]> {
    let shape = mesh.cell_shape(c);
    let v = mesh.cell_vertices(c);
    if shape != CellShape::Polyhedron {
        return shape.edges().iter().map(|&[a, b]| [v[a], v[b]]).collect();
    }
    let mut edges = Vec::new();
    for &f in mesh.cell_faces(c) {
        let face = mesh.face(f);
        for i in 0..face.len() {
            let (a, b) = (face[i], face[(i + 1) % face.len()]);
            edges.push([a.min(b), a.max(b)]);
        }
    }
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// Aspect ratio (longest over shortest edge) of every cell; +∞ if an edge has zero length.
pub fn aspect_ratio(mesh: &Mesh) -> Vec<f64> {
    let p = mesh.points();
    (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| {
            let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
            for [a, b] in cell_edges(mesh, c) {
                let l = (p[a] - p[b]).length();
                lo = lo.min(l);
                hi = hi.max(l);
            }
            if lo > 0.0 { hi / lo } else { f64::INFINITY }
        })
        .collect()
}

/// Corners of the standard shapes: (corner, e₁ end, e₂ end, e₃ end), right-handed for a
/// positively oriented cell.
fn corners(shape: CellShape) -> &'static [[usize; 4]] {
    match shape {
        CellShape::Tetrahedron => &[[0, 1, 2, 3], [1, 2, 0, 3], [2, 0, 1, 3], [3, 0, 2, 1]],
        CellShape::Hexahedron => &[
            [0, 1, 3, 4],
            [1, 2, 0, 5],
            [2, 3, 1, 6],
            [3, 0, 2, 7],
            [4, 7, 5, 0],
            [5, 4, 6, 1],
            [6, 5, 7, 2],
            [7, 6, 4, 3],
        ],
        CellShape::Prism => &[[0, 1, 2, 3], [1, 2, 0, 4], [2, 0, 1, 5], [3, 5, 4, 0], [4, 3, 5, 1], [5, 4, 3, 2]],
        CellShape::Pyramid => &[[0, 1, 3, 4], [1, 2, 0, 4], [2, 3, 1, 4], [3, 0, 2, 4]],
        CellShape::Polyhedron => &[],
    }
}

/// Scaled Jacobian of a standard cell from its vertex coordinates (VTK order); NaN for
/// polyhedra.
pub fn scaled_jacobian_of(shape: CellShape, x: &[DVec3]) -> f64 {
    let scale = match shape {
        CellShape::Tetrahedron | CellShape::Pyramid => SQRT_2,
        CellShape::Prism => 2.0 / 3f64.sqrt(),
        CellShape::Hexahedron => 1.0,
        CellShape::Polyhedron => return f64::NAN,
    };
    let mut min = f64::INFINITY;
    for &[c, a, b, d] in corners(shape) {
        let (e1, e2, e3) = (x[a] - x[c], x[b] - x[c], x[d] - x[c]);
        let l = e1.length() * e2.length() * e3.length();
        let j = if l > 0.0 { e1.cross(e2).dot(e3) / l } else { 0.0 };
        min = min.min(j);
    }
    min * scale
}

/// Scaled Jacobian of every cell (NaN for polyhedra).
pub fn scaled_jacobian(mesh: &Mesh) -> Vec<f64> {
    let p = mesh.points();
    (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| {
            let x: Vec<DVec3> = mesh.cell_vertices(c).iter().map(|&v| p[v]).collect();
            scaled_jacobian_of(mesh.cell_shape(c), &x)
        })
        .collect()
}

/// The tetrahedral shape measures of one tetrahedron (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetMeasures {
    /// Radius ratio ρ = 3 r_in / R_circ.
    pub rho: f64,
    /// Volume–edge ratio γ = 6√2 V / l_rms³.
    pub gamma: f64,
    /// Mean ratio η = 12 (3V)^{2/3} / Σ l².
    pub eta: f64,
}

/// ρ, γ, η of the tetrahedron (a, b, c, d); negative when (b−a)×(c−a)·(d−a) < 0, zero when flat.
pub fn tet_measures(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> TetMeasures {
    let v = (b - a).cross(c - a).dot(d - a) / 6.0;
    let edges = [b - a, c - a, d - a, c - b, d - b, d - c];
    let sum_l2: f64 = edges.iter().map(|e| e.length_squared()).sum();
    if !(sum_l2 > 0.0) {
        return TetMeasures { rho: 0.0, gamma: 0.0, eta: 0.0 };
    }
    let area = 0.5
        * ((b - a).cross(c - a).length()
            + (b - a).cross(d - a).length()
            + (c - a).cross(d - a).length()
            + (c - b).cross(d - b).length());
    // Products of opposite edges: ab·cd, ac·bd, ad·bc.
    let p1 = (b - a).length() * (d - c).length();
    let p2 = (c - a).length() * (d - b).length();
    let p3 = (d - a).length() * (c - b).length();
    let q = ((p1 + p2 + p3) * (-p1 + p2 + p3) * (p1 - p2 + p3) * (p1 + p2 - p3)).max(0.0);
    // ρ = 3 r/R with r = 3V/A and R = √q / (24 V).
    let rho = if area > 0.0 && q > 0.0 { 216.0 * v * v.abs() / (area * q.sqrt()) } else { 0.0 };
    let l_rms = (sum_l2 / 6.0).sqrt();
    let gamma = 6.0 * SQRT_2 * v / (l_rms * l_rms * l_rms);
    let eta = v.signum() * 12.0 * (3.0 * v.abs()).powf(2.0 / 3.0) / sum_l2;
    TetMeasures { rho, gamma, eta: if v == 0.0 { 0.0 } else { eta } }
}

/// ρ, γ, η of every tetrahedral cell (`None` for other shapes).
pub fn cell_tet_measures(mesh: &Mesh) -> Vec<Option<TetMeasures>> {
    let p = mesh.points();
    (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| match mesh.cell_shape(c) {
            CellShape::Tetrahedron => {
                let v = mesh.cell_vertices(c);
                Some(tet_measures(p[v[0]], p[v[1]], p[v[2]], p[v[3]]))
            }
            _ => None,
        })
        .collect()
}

/// Cells whose volume is not positive.
pub fn inverted_cells(cells: &CellGeometry) -> Vec<usize> {
    cells.volumes.iter().enumerate().filter(|(_, v)| !(**v > 0.0)).map(|(c, _)| c).collect()
}

/// (cell, face) pairs where a triangle of the face, seen from the cell's centre (the mean of its
/// faces' vertex means), faces inwards: the tetrahedron it spans with the centre has
/// non-positive volume. A valid star-shaped cell has none; a folded face or a tangled cell shows
/// up here even when the cell's total volume stays positive.
pub fn inverted_faces(mesh: &Mesh) -> Vec<(usize, usize)> {
    let p = mesh.points();
    let per_cell: Vec<Vec<(usize, usize)>> = (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| {
            let faces = mesh.cell_faces(c);
            let apex = faces.iter().map(|&f| vertex_mean(p, mesh.face(f))).sum::<DVec3>() / faces.len() as f64;
            let mut bad = Vec::new();
            for &f in faces {
                let face = mesh.face(f);
                let sign = if mesh.owner()[f] == c { 1.0 } else { -1.0 };
                let n = face.len();
                let c0 = vertex_mean(p, face);
                let tris: Vec<(DVec3, DVec3, DVec3)> = if n == 3 {
                    vec![(p[face[0]], p[face[1]], p[face[2]])]
                } else {
                    (0..n).map(|i| (c0, p[face[i]], p[face[(i + 1) % n]])).collect()
                };
                if tris.iter().any(|&(a, b, q)| sign * (b - a).cross(q - a).dot(a - apex) <= 0.0) {
                    bad.push((c, f));
                }
            }
            bad
        })
        .collect();
    per_cell.into_iter().flatten().collect()
}

/// Counts of values in equal bins over [lo, hi].
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Lower end of the first bin.
    pub lo: f64,
    /// Upper end of the last bin.
    pub hi: f64,
    /// Number of values in each bin (the last bin includes `hi`).
    pub counts: Vec<usize>,
    /// Values below `lo`.
    pub below: usize,
    /// Values above `hi`.
    pub above: usize,
    /// Values that are NaN (not counted elsewhere).
    pub nan: usize,
}

impl Histogram {
    /// Histogram of `values` with `bins` equal bins over [lo, hi] (`None` unless bins ≥ 1 and
    /// lo < hi, both finite).
    pub fn new(values: &[f64], lo: f64, hi: f64, bins: usize) -> Option<Histogram> {
        if bins == 0 || !(lo < hi) || !lo.is_finite() || !hi.is_finite() {
            return None;
        }
        let mut h = Histogram { lo, hi, counts: vec![0; bins], below: 0, above: 0, nan: 0 };
        let width = (hi - lo) / bins as f64;
        for &v in values {
            if v.is_nan() {
                h.nan += 1;
            } else if v < lo {
                h.below += 1;
            } else if v > hi {
                h.above += 1;
            } else {
                h.counts[(((v - lo) / width) as usize).min(bins - 1)] += 1;
            }
        }
        Some(h)
    }

    /// The bin edges (bins + 1 values).
    pub fn edges(&self) -> Vec<f64> {
        let n = self.counts.len();
        (0..=n).map(|i| self.lo + (self.hi - self.lo) * i as f64 / n as f64).collect()
    }
}

/// Per-face and per-cell quality of a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Quality {
    /// Non-orthogonality of every face in rad.
    pub non_orthogonality: Vec<f64>,
    /// Skewness of every face.
    pub skewness: Vec<f64>,
    /// Aspect ratio of every cell.
    pub aspect_ratio: Vec<f64>,
    /// Scaled Jacobian of every cell (NaN for polyhedra).
    pub scaled_jacobian: Vec<f64>,
    /// ρ, γ, η of every tetrahedron (`None` for other cells).
    pub tet: Vec<Option<TetMeasures>>,
    /// Cell volumes in m³.
    pub volumes: Vec<f64>,
    /// Cells with non-positive volume.
    pub inverted_cells: Vec<usize>,
    /// (cell, face) pairs with an inward-facing face triangle.
    pub inverted_faces: Vec<(usize, usize)>,
}

/// Headline numbers of a [`Quality`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualitySummary {
    /// Largest non-orthogonality in rad.
    pub max_non_orthogonality: f64,
    /// Mean non-orthogonality of the internal faces in rad.
    pub mean_non_orthogonality: f64,
    /// Largest face skewness.
    pub max_skewness: f64,
    /// Largest cell aspect ratio.
    pub max_aspect_ratio: f64,
    /// Smallest scaled Jacobian of the standard cells (NaN if there are none).
    pub min_scaled_jacobian: f64,
    /// Smallest ρ, γ, η over the tetrahedra (NaN if there are none).
    pub min_tet: TetMeasures,
    /// Smallest and largest cell volume in m³.
    pub volume_range: (f64, f64),
    /// Number of cells with non-positive volume.
    pub n_inverted_cells: usize,
    /// Number of inward-facing (cell, face) pairs.
    pub n_inverted_faces: usize,
}

fn fmin(v: impl Iterator<Item = f64>) -> f64 {
    v.filter(|x| !x.is_nan()).fold(f64::NAN, |a, b| if a.is_nan() { b } else { a.min(b) })
}

fn fmax(v: impl Iterator<Item = f64>) -> f64 {
    v.filter(|x| !x.is_nan()).fold(f64::NAN, |a, b| if a.is_nan() { b } else { a.max(b) })
}

impl Quality {
    /// All metrics of `mesh`.
    pub fn of(mesh: &Mesh) -> Quality {
        let faces = face_geometry(mesh);
        let cells = cell_geometry(mesh);
        Quality {
            non_orthogonality: non_orthogonality(mesh, &faces, &cells),
            skewness: skewness(mesh, &faces, &cells),
            aspect_ratio: aspect_ratio(mesh),
            scaled_jacobian: scaled_jacobian(mesh),
            tet: cell_tet_measures(mesh),
            inverted_cells: inverted_cells(&cells),
            inverted_faces: inverted_faces(mesh),
            volumes: cells.volumes,
        }
    }

    /// The headline numbers. `n_internal` is the mesh's number of internal faces (the mean
    /// non-orthogonality is taken over those).
    pub fn summary(&self, n_internal: usize) -> QualitySummary {
        let internal = &self.non_orthogonality[..n_internal.min(self.non_orthogonality.len())];
        QualitySummary {
            max_non_orthogonality: fmax(self.non_orthogonality.iter().copied()),
            mean_non_orthogonality: if internal.is_empty() {
                f64::NAN
            } else {
                internal.iter().sum::<f64>() / internal.len() as f64
            },
            max_skewness: fmax(self.skewness.iter().copied()),
            max_aspect_ratio: fmax(self.aspect_ratio.iter().copied()),
            min_scaled_jacobian: fmin(self.scaled_jacobian.iter().copied()),
            min_tet: TetMeasures {
                rho: fmin(self.tet.iter().flatten().map(|t| t.rho)),
                gamma: fmin(self.tet.iter().flatten().map(|t| t.gamma)),
                eta: fmin(self.tet.iter().flatten().map(|t| t.eta)),
            },
            volume_range: (fmin(self.volumes.iter().copied()), fmax(self.volumes.iter().copied())),
            n_inverted_cells: self.inverted_cells.len(),
            n_inverted_faces: self.inverted_faces.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{BoxCells, box_mesh};
    use crate::mesh::{BoundaryList, CellList};

    fn regular_tet() -> [DVec3; 4] {
        [
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(-1.0, -1.0, 1.0),
        ]
    }

    #[test]
    fn tet_measures_of_regular_flat_and_corner_tetrahedra() {
        let [a, b, c, d] = regular_tet();
        // (b−a)×(c−a)·(d−a) must be positive: reorder if not.
        let (b, c) = if (b - a).cross(c - a).dot(d - a) > 0.0 { (b, c) } else { (c, b) };
        let t = tet_measures(a, b, c, d);
        for v in [t.rho, t.gamma, t.eta] {
            assert!((v - 1.0).abs() < 1e-14, "{t:?}");
        }
        assert!((scaled_jacobian_of(CellShape::Tetrahedron, &[a, b, c, d]) - 1.0).abs() < 1e-14);
        let inv = tet_measures(a, c, b, d);
        assert!((inv.rho + 1.0).abs() < 1e-14 && (inv.gamma + 1.0).abs() < 1e-14 && (inv.eta + 1.0).abs() < 1e-14);
        // Flat: the fourth point in the plane of the first three.
        let flat = tet_measures(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(0.3, 0.3, 0.0));
        assert_eq!((flat.rho, flat.gamma, flat.eta), (0.0, 0.0, 0.0));
        assert_eq!(tet_measures(DVec3::ONE, DVec3::ONE, DVec3::ONE, DVec3::ONE).rho, 0.0);
        // The corner tetrahedron (0, x, y, z): V = 1/6, A = 3/2 + √3/2, three edges 1 and three √2.
        // r = 3V/A = 1/(3 + √3), R = √3/2 ⇒ ρ = √3 − 1; η = 12 (1/2)^{2/3} / 9; γ = √2 / (3/2)^{3/2}.
        let t = tet_measures(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
        assert!((t.rho - (3f64.sqrt() - 1.0)).abs() < 1e-15, "{}", t.rho);
        assert!((t.eta - 12.0 * 0.5f64.powf(2.0 / 3.0) / 9.0).abs() < 1e-15);
        assert!((t.gamma - SQRT_2 / 1.5f64.powf(1.5)).abs() < 1e-15);
        // Its scaled Jacobian: corner 1 has edges 1, √2, √2 and 6V = 1 ⇒ √2 · 1/2.
        let sj = scaled_jacobian_of(CellShape::Tetrahedron, &[DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z]);
        assert!((sj - SQRT_2 / 2.0).abs() < 1e-15);
    }

    #[test]
    fn box_cells_have_unit_jacobian_and_edge_aspect_ratio() {
        let m = box_mesh([2, 1, 1], DVec3::ZERO, DVec3::new(1.0, 3.0, 0.25), BoxCells::Hexahedra).unwrap();
        let q = Quality::of(&m);
        for c in 0..m.n_cells() {
            assert!((q.scaled_jacobian[c] - 1.0).abs() < 1e-15);
            assert!((q.aspect_ratio[c] - 12.0).abs() < 1e-13, "3 m over 0.25 m");
        }
        let s = q.summary(m.n_internal_faces());
        assert!(s.max_non_orthogonality < 1e-15 && s.max_skewness < 1e-15);
        assert_eq!((s.n_inverted_cells, s.n_inverted_faces), (0, 0));
        assert!(s.min_tet.rho.is_nan(), "no tetrahedra");
        // The regular prism and pyramid (all edges 1) have scaled Jacobian 1.
        let h = 3f64.sqrt() / 2.0;
        let tri = [DVec3::ZERO, DVec3::X, DVec3::new(0.5, h, 0.0)];
        let prism: Vec<DVec3> = tri.iter().copied().chain(tri.iter().map(|p| *p + DVec3::Z)).collect();
        assert!((scaled_jacobian_of(CellShape::Prism, &prism) - 1.0).abs() < 1e-15);
        let pyr = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y, DVec3::new(0.5, 0.5, SQRT_2 / 2.0)];
        assert!((scaled_jacobian_of(CellShape::Pyramid, &pyr) - 1.0).abs() < 1e-15);
        assert!(scaled_jacobian_of(CellShape::Polyhedron, &pyr).is_nan());
    }

    /// Two hexahedra side by side in x: [0, 1]³ and a parallelepiped from x = 1 to 3 whose far
    /// face is shifted by δ in y.
    fn skewed_pair(delta: f64) -> Mesh {
        let mut pts = Vec::new();
        for x in [0.0, 1.0, 3.0] {
            let dy = if x == 3.0 { delta } else { 0.0 };
            for (y, z) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                pts.push(DVec3::new(x, y + dy, z));
            }
        }
        // Point (plane p, corner k) = 4p + k; VTK hex with bottom z = 0.
        let hex = |p: usize| [4 * p, 4 * p + 4, 4 * p + 5, 4 * p + 1, 4 * p + 3, 4 * p + 7, 4 * p + 6, 4 * p + 2];
        let mut cells = CellList::new();
        cells.push(CellShape::Hexahedron, &hex(0));
        cells.push(CellShape::Hexahedron, &hex(1));
        Mesh::from_cells(pts, &cells, &BoundaryList::new(), &[]).unwrap()
    }

    #[test]
    fn skewness_and_non_orthogonality_of_a_sheared_pair() {
        let delta = 0.6;
        let m = skewed_pair(delta);
        assert_eq!(m.n_internal_faces(), 1);
        let q = Quality::of(&m);
        // C_P = (0.5, 0.5, 0.5), C_N = (2, 0.5 + δ/2, 0.5); the line crosses x = 1 at
        // y = 0.5 + δ/6, the face centre is at y = 0.5.
        let d = (1.5f64 * 1.5 + delta * delta / 4.0).sqrt();
        assert!((q.skewness[0] - delta / 6.0 / d).abs() < 1e-15, "{}", q.skewness[0]);
        assert!((q.non_orthogonality[0] - (delta / 3.0).atan()).abs() < 1e-15);
        assert!(q.inverted_cells.is_empty());
        // A sheared cell has scaled Jacobian cos of the shear angle at its worst corner.
        let shear = (delta / 2.0).atan();
        assert!((q.scaled_jacobian[1] - shear.cos()).abs() < 1e-15, "{}", q.scaled_jacobian[1]);
    }

    #[test]
    fn inverted_cells_and_faces_are_found() {
        let mut m = box_mesh([3, 3, 3], DVec3::ZERO, DVec3::ONE, BoxCells::Tetrahedra).unwrap();
        let clean = Quality::of(&m);
        assert!(clean.inverted_cells.is_empty() && clean.inverted_faces.is_empty());
        // Push an interior point through the opposite side of its neighbourhood.
        let v = m.points().iter().position(|p| (*p - DVec3::splat(1.0 / 3.0)).length() < 1e-12).unwrap();
        m.points_mut()[v] = DVec3::splat(0.9);
        let q = Quality::of(&m);
        assert!(!q.inverted_cells.is_empty());
        assert!(q.inverted_faces.len() >= q.inverted_cells.len());
        assert!(q.summary(m.n_internal_faces()).min_tet.eta < 0.0);
        assert!(m.check().is_err());
    }

    #[test]
    fn histogram_counts() {
        let h = Histogram::new(&[0.0, 0.1, 0.5, 0.99, 1.0, -1.0, 2.0, f64::NAN], 0.0, 1.0, 4).unwrap();
        assert_eq!(h.counts, vec![2, 0, 1, 2]);
        assert_eq!((h.below, h.above, h.nan), (1, 1, 1));
        assert_eq!(h.edges(), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert!(Histogram::new(&[], 1.0, 1.0, 4).is_none());
    }
}
