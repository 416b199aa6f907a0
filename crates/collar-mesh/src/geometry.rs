//! Face and cell geometry of polyhedral meshes, and the wall distance.
//!
//! A face with vertices p₀…p_{n−1} is split into triangles (c₀, p_i, p_{i+1}) about its vertex
//! mean c₀ (OpenFOAM's decomposition). Its area vector is S = Σ a_i with
//! a_i = ½ (p_i − c₀) × (p_{i+1} − c₀), its centre the mean of the triangle centroids weighted
//! by a_i · Ŝ. A cell is split into tetrahedra (x_c, c₀, p_i, p_{i+1}) from the mean x_c of its
//! faces' c₀; its volume V = Σ a_i · (c₀ − x_c) / 3 and centroid Σ V_t x_t / V are exact for the
//! polyhedron bounded by the triangulated faces (exact for planar faces), whatever x_c.

use crate::mesh::Mesh;
use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::num::NonZero;

/// Mean of the vertices of a polygon.
pub(crate) fn vertex_mean(points: &[DVec3], face: &[usize]) -> DVec3 {
    face.iter().map(|&v| points[v]).sum::<DVec3>() / face.len() as f64
}

/// Area vector (m², right-hand normal) and centre (m) of a polygon.
pub fn polygon_area_centre(points: &[DVec3], face: &[usize]) -> (DVec3, DVec3) {
    let n = face.len();
    if n == 3 {
        let [a, b, c] = [points[face[0]], points[face[1]], points[face[2]]];
        return (0.5 * (b - a).cross(c - a), (a + b + c) / 3.0);
    }
    let c0 = vertex_mean(points, face);
    let mut s = DVec3::ZERO;
    for i in 0..n {
        let (p, q) = (points[face[i]], points[face[(i + 1) % n]]);
        s += 0.5 * (p - c0).cross(q - c0);
    }
    let len = s.length();
    if !(len > 0.0) {
        return (s, c0);
    }
    let unit = s / len;
    let mut w_sum = 0.0;
    let mut centre = DVec3::ZERO;
    for i in 0..n {
        let (p, q) = (points[face[i]], points[face[(i + 1) % n]]);
        let w = (0.5 * (p - c0).cross(q - c0)).dot(unit);
        w_sum += w;
        centre += w * (c0 + p + q) / 3.0;
    }
    if w_sum.abs() > 0.0 { (s, centre / w_sum) } else { (s, c0) }
}

/// Signed volume (m³) and volume-weighted centroid sum (m⁴) of the tetrahedra from `apex` to
/// the triangulated polygon `face` (positive when the face's normal points away from `apex`).
fn cone(points: &[DVec3], face: &[usize], apex: DVec3) -> (f64, DVec3) {
    let n = face.len();
    let c0 = if n == 3 { points[face[0]] } else { vertex_mean(points, face) };
    let mut vol = 0.0;
    let mut moment = DVec3::ZERO;
    let tris = if n == 3 { 1 } else { n };
    for i in 0..tris {
        let (p, q) =
            if n == 3 { (points[face[1]], points[face[2]]) } else { (points[face[i]], points[face[(i + 1) % n]]) };
        let v = (p - c0).cross(q - c0).dot(c0 - apex) / 6.0;
        vol += v;
        moment += v * (apex + c0 + p + q) / 4.0;
    }
    (vol, moment)
}

/// Signed volume (m³) of a closed polyhedron given by outward face loops.
pub fn signed_volume<F, I>(points: &[DVec3], faces: F) -> f64
where
    F: Iterator<Item = I> + Clone,
    I: Iterator<Item = usize>,
{
    let faces: Vec<Vec<usize>> = faces.map(|f| f.collect()).collect();
    let mut apex = DVec3::ZERO;
    for f in &faces {
        apex += vertex_mean(points, f);
    }
    apex /= faces.len().max(1) as f64;
    faces.iter().map(|f| cone(points, f, apex).0).sum()
}

/// Area vectors and centres of all faces of a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceGeometry {
    /// Area vector S_f of every face in m² (normal out of the owner, length = area).
    pub area_vectors: Vec<DVec3>,
    /// Centre of every face in m.
    pub centres: Vec<DVec3>,
}

/// Volumes and centroids of all cells of a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct CellGeometry {
    /// Cell volumes in m³ (negative for inverted cells).
    pub volumes: Vec<f64>,
    /// Cell centroids in m.
    pub centroids: Vec<DVec3>,
}

/// Area vectors and centres of all faces (in parallel).
pub fn face_geometry(mesh: &Mesh) -> FaceGeometry {
    let pts = mesh.points();
    let (area_vectors, centres) =
        (0..mesh.n_faces()).into_par_iter().map(|f| polygon_area_centre(pts, mesh.face(f))).unzip();
    FaceGeometry { area_vectors, centres }
}

/// Volumes and centroids of all cells (in parallel).
pub fn cell_geometry(mesh: &Mesh) -> CellGeometry {
    let pts = mesh.points();
    let (volumes, centroids) = (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| {
            let faces = mesh.cell_faces(c);
            let apex = faces.iter().map(|&f| vertex_mean(pts, mesh.face(f))).sum::<DVec3>() / faces.len() as f64;
            let mut vol = 0.0;
            let mut moment = DVec3::ZERO;
            for &f in faces {
                let (v, m) = cone(pts, mesh.face(f), apex);
                let sign = if mesh.owner()[f] == c { 1.0 } else { -1.0 };
                vol += sign * v;
                moment += sign * m;
            }
            let centroid = if vol != 0.0 { moment / vol } else { apex };
            (vol, centroid)
        })
        .unzip();
    CellGeometry { volumes, centroids }
}

/// Closest point to `p` on the triangle (a, b, c) (Ericson, *Real-Time Collision Detection*, §5.1.5).
fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    if !denom.is_finite() {
        // Degenerate triangle: fall back to the nearest vertex.
        return [a, b, c]
            .into_iter()
            .min_by(|x, y| (p - *x).length_squared().total_cmp(&(p - *y).length_squared()))
            .unwrap_or(a);
    }
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Distance (m) from `p` to the triangulated polygon `face`.
fn distance_to_face(points: &[DVec3], face: &[usize], p: DVec3) -> f64 {
    let n = face.len();
    if n == 3 {
        return (p - closest_on_triangle(p, points[face[0]], points[face[1]], points[face[2]])).length();
    }
    let c0 = vertex_mean(points, face);
    (0..n)
        .map(|i| (p - closest_on_triangle(p, c0, points[face[i]], points[face[(i + 1) % n]])).length())
        .fold(f64::INFINITY, f64::min)
}

/// Number of wall faces, nearest by centre, whose exact distance is evaluated.
pub const WALL_DISTANCE_CANDIDATES: usize = 8;

/// Distance (m) from each of `targets` to the nearest face of the given patches.
///
/// The faces' centres go into a k-d tree (kiddo); for each target the
/// [`WALL_DISTANCE_CANDIDATES`] faces with the nearest centres are taken and the exact distance
/// to their triangulated surfaces is returned. This is exact when the nearest face is among
/// those candidates, which holds unless wall faces are very stretched compared with the
/// distance (then it is an upper bound, still within a face diameter of the truth). With no
/// wall face at all every distance is +∞.
pub fn wall_distance(mesh: &Mesh, patches: &[usize], targets: &[DVec3]) -> Vec<f64> {
    let faces: Vec<usize> = patches.iter().flat_map(|&p| mesh.patches()[p].faces()).collect();
    if faces.is_empty() {
        return vec![f64::INFINITY; targets.len()];
    }
    let pts = mesh.points();
    let centres: Vec<[f64; 3]> = faces.iter().map(|&f| polygon_area_centre(pts, mesh.face(f)).1.to_array()).collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&centres) else {
        // Only on more than u32::MAX faces; fall back to brute force.
        return targets
            .par_iter()
            .map(|&p| faces.iter().map(|&f| distance_to_face(pts, mesh.face(f), p)).fold(f64::INFINITY, f64::min))
            .collect();
    };
    let k = NonZero::new(WALL_DISTANCE_CANDIDATES.min(faces.len())).unwrap_or(NonZero::<usize>::MIN);
    targets
        .par_iter()
        .map(|p| {
            let near = tree.query(&p.to_array()).nearest_n::<SquaredEuclidean<f64>>(k).execute();
            near.iter()
                .map(|r| distance_to_face(pts, mesh.face(faces[r.item as usize]), *p))
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// Distance (m) from every cell centroid to the nearest face of the given patches.
pub fn cell_wall_distance(mesh: &Mesh, patches: &[usize]) -> Vec<f64> {
    wall_distance(mesh, patches, &cell_geometry(mesh).centroids)
}
