//! Manufactured solutions and test meshes.
//!
//! For a smooth exact state W_e(x) the steady Euler equations with source s = ∇·F(W_e) hold;
//! its cell integral is, by the divergence theorem, Σ_i = Σ_{f∈∂i} ±∫_f F(W_e)·dS. Each face
//! is split into triangles about its vertex mean and integrated with Dunavant's 7-point rule
//! (exact to degree 5), so Σ_i is exact up to O(h⁶) per face — far below the O(h²) error of
//! the scheme. Planar faces (all faces of the meshes here) are integrated exactly in geometry.
//!
//! The meshes are planar [`Mesh2d`]s of the unit square (quadrilaterals or triangles, patches
//! `xmin`, `xmax`, `ymin`, `ymax`) mapped by a smooth function, for extrusion to one layer.

use crate::gas::{Cons, Gas, Prim};
use collar_mesh::{Mesh, Mesh2d};
use glam::DVec3;
use rayon::prelude::*;

/// Dunavant's degree-5 rule on a triangle: barycentric coordinates and weights (sum 1).
const TRI7: [([f64; 3], f64); 7] = {
    const A1: f64 = 0.059_715_871_789_770;
    const B1: f64 = 0.470_142_064_105_115;
    const A2: f64 = 0.797_426_985_603_897;
    const B2: f64 = 0.101_286_507_323_456;
    const W1: f64 = 0.132_394_152_788_506;
    const W2: f64 = 0.125_939_180_544_827;
    [
        ([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 0.225),
        ([A1, B1, B1], W1),
        ([B1, A1, B1], W1),
        ([B1, B1, A1], W1),
        ([A2, B2, B2], W2),
        ([B2, A2, B2], W2),
        ([B2, B2, A2], W2),
    ]
};

/// ∫_f F(W(x))·dS over face `f` of `mesh` (normal out of the owner).
pub fn face_flux_integral(gas: &Gas, mesh: &Mesh, f: usize, exact: &(dyn Fn(DVec3) -> Prim + Sync)) -> Cons {
    let pts = mesh.points();
    let face = mesh.face(f);
    let c = face.iter().map(|&v| pts[v]).sum::<DVec3>() / face.len() as f64;
    let mut out = [0.0; 5];
    for k in 0..face.len() {
        let (a, b) = (pts[face[k]], pts[face[(k + 1) % face.len()]]);
        let s = 0.5 * (a - c).cross(b - c);
        for (l, w) in TRI7 {
            let x = l[0] * c + l[1] * a + l[2] * b;
            let fl = gas.flux(&exact(x), s);
            for q in 0..5 {
                out[q] += w * fl[q];
            }
        }
    }
    out
}

/// The integrated source Σ_i = ∮_∂i F(W_e)·dS of every cell.
pub fn cell_sources(gas: &Gas, mesh: &Mesh, exact: &(dyn Fn(DVec3) -> Prim + Sync)) -> Vec<Cons> {
    let flux: Vec<Cons> =
        (0..mesh.n_faces()).into_par_iter().map(|f| face_flux_integral(gas, mesh, f, exact)).collect();
    let own = mesh.owner();
    (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| {
            let mut s = [0.0; 5];
            for &f in mesh.cell_faces(c) {
                let sign = if own[f] == c { 1.0 } else { -1.0 };
                for q in 0..5 {
                    s[q] += sign * flux[f][q];
                }
            }
            s
        })
        .collect()
}

/// A smooth subsonic manufactured state on the unit square/cube (non-dimensional, M ≈ 0.5–0.7).
/// With `three_d` false the state does not depend on z and w = 0. Every velocity component
/// that crosses a boundary of the unit square/cube keeps one sign there (u ≈ 0.5, v, w ≥ 0.05):
/// where u·n passes through 0 the far-field condition switches its upwind side, and on 4³
/// meshes that switch kept the iterations from converging.
pub fn manufactured_state(gamma: f64, three_d: bool) -> impl Fn(DVec3) -> Prim + Sync + Copy {
    use std::f64::consts::PI;
    const K: f64 = PI;
    move |x: DVec3| {
        let (sx, cx) = (K * x.x).sin_cos();
        let (sy, cy) = (K * x.y).sin_cos();
        let (sz, cz) = if three_d { (K * x.z).sin_cos() } else { (0.0, 1.0) };
        let rho = 1.0 + 0.1 * sx * cy + if three_d { 0.05 * cz * sx } else { 0.0 };
        let u = 0.5 + 0.1 * cx * sy * cz;
        let v = 0.1 + 0.1 * sx * sy;
        let w = if three_d { 0.1 + 0.05 * sz * cx } else { 0.0 };
        let p = 1.0 / gamma + 0.05 * cx * cy + if three_d { 0.02 * sz } else { 0.0 };
        [rho, u, v, w, p]
    }
}

/// Cells of a structured planar mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanarCells {
    /// Quadrilaterals.
    Quads,
    /// Two triangles per quadrilateral, diagonals alternating.
    Triangles,
}

/// An n_x × n_y planar mesh of the unit square mapped by `map`, with edge patches `xmin`,
/// `xmax`, `ymin`, `ymax` (of the unit square before mapping).
pub fn planar_mesh(nx: usize, ny: usize, cells: PlanarCells, map: impl Fn(f64, f64) -> (f64, f64)) -> Mesh2d {
    let id = |i: usize, j: usize| i + (nx + 1) * j;
    let mut m =
        Mesh2d { patch_names: ["xmin", "xmax", "ymin", "ymax"].map(String::from).to_vec(), ..Default::default() };
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = map(i as f64 / nx as f64, j as f64 / ny as f64);
            m.points.push(DVec3::new(x, y, 0.0));
        }
    }
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            match cells {
                PlanarCells::Quads => m.cells.push(vec![a, b, c, d]),
                PlanarCells::Triangles if (i + j) % 2 == 0 => {
                    m.cells.push(vec![a, b, c]);
                    m.cells.push(vec![a, c, d]);
                }
                PlanarCells::Triangles => {
                    m.cells.push(vec![a, b, d]);
                    m.cells.push(vec![b, c, d]);
                }
            }
        }
    }
    for j in 0..ny {
        m.edges.push(([id(0, j), id(0, j + 1)], 0));
        m.edges.push(([id(nx, j), id(nx, j + 1)], 1));
    }
    for i in 0..nx {
        m.edges.push(([id(i, 0), id(i + 1, 0)], 2));
        m.edges.push(([id(i, ny), id(i + 1, ny)], 3));
    }
    m
}

/// A smooth distortion of the unit square that keeps its sides: (x, y) + δ sin 2πx sin 2πy (1, −1).
pub fn smooth_distortion(delta: f64) -> impl Fn(f64, f64) -> (f64, f64) {
    use std::f64::consts::TAU;
    move |x, y| {
        let s = delta * (TAU * x).sin() * (TAU * y).sin();
        (x + s, y - s)
    }
}

/// Moves every point of `mesh` not on a boundary patch by a pseudo-random offset of at most
/// `fraction` × (its shortest edge) in each direction (deterministic for a given `seed`);
/// `planar` keeps z.
pub fn perturb_interior(mesh: &mut Mesh, fraction: f64, seed: u64, planar: bool) {
    let n = mesh.n_points();
    let mut on_boundary = vec![false; n];
    let mut h = vec![f64::INFINITY; n];
    for f in 0..mesh.n_faces() {
        let face = mesh.face(f).to_vec();
        for k in 0..face.len() {
            let (a, b) = (face[k], face[(k + 1) % face.len()]);
            let l = (mesh.points()[a] - mesh.points()[b]).length();
            h[a] = h[a].min(l);
            h[b] = h[b].min(l);
            if f >= mesh.n_internal_faces() && !planar {
                on_boundary[a] = true;
            }
        }
    }
    if planar {
        // In an extruded layer only the side (edge) patches bound the plane.
        for p in mesh.patches().iter().filter(|p| p.name != "front" && p.name != "back") {
            for f in p.faces() {
                for &v in mesh.face(f) {
                    on_boundary[v] = true;
                }
            }
        }
    }
    let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut rnd = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    // Planar meshes: the two copies of a planar point (i and i + n/2) move together.
    let half = n / 2;
    let offsets: Vec<DVec3> = (0..n).map(|_| DVec3::new(rnd(), rnd(), rnd())).collect();
    let pts = mesh.points_mut();
    for v in 0..n {
        if on_boundary[v] {
            continue;
        }
        let (o, hv) = if planar {
            let base = v % half;
            (DVec3::new(offsets[base].x, offsets[base].y, 0.0), h[base].min(h[base + half]))
        } else {
            (offsets[v], h[v])
        };
        pts[v] += fraction * hv * o;
    }
}

/// Cell averages (1/V) ∫ U(W_e) dV of the conservative exact state: each cell is split into
/// tetrahedra (face triangles about the face's vertex mean, apex at the cell centroid)
/// integrated with the symmetric 4-point rule (degree 2), so the average is accurate to O(h³).
pub fn cell_averages(gas: &Gas, mesh: &Mesh, exact: &(dyn Fn(DVec3) -> Prim + Sync)) -> Vec<Cons> {
    const A: f64 = 0.585_410_196_624_968_5;
    const B: f64 = 0.138_196_601_125_010_5;
    let geom = collar_mesh::geometry::cell_geometry(mesh);
    let pts = mesh.points();
    let own = mesh.owner();
    (0..mesh.n_cells())
        .into_par_iter()
        .map(|c| {
            let x0 = geom.centroids[c];
            let (mut sum, mut vol) = ([0.0; 5], 0.0);
            for &f in mesh.cell_faces(c) {
                let face = mesh.face(f);
                let sign = if own[f] == c { 1.0 } else { -1.0 };
                let fc = face.iter().map(|&v| pts[v]).sum::<DVec3>() / face.len() as f64;
                for k in 0..face.len() {
                    let (a, b) = (pts[face[k]], pts[face[(k + 1) % face.len()]]);
                    let v = sign * (a - fc).cross(b - fc).dot(fc - x0) / 6.0;
                    let corners = [x0, fc, a, b];
                    for q in 0..4 {
                        let x = (0..4).map(|r| if r == q { A } else { B } * corners[r]).sum::<DVec3>();
                        let u = gas.cons(&exact(x));
                        for m in 0..5 {
                            sum[m] += 0.25 * v * u[m];
                        }
                    }
                    vol += v;
                }
            }
            sum.map(|s| s / vol)
        })
        .collect()
}
