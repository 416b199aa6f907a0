//! Renumbering for memory locality: reverse Cuthill–McKee on the cell adjacency graph.
//!
//! Cuthill & McKee (1969), with George & Liu's pseudo-peripheral start (*Computer Solution of
//! Large Sparse Positive Definite Systems*, 1981, §4.3): a breadth-first traversal that visits
//! unvisited neighbours in increasing degree, started from a vertex of maximal eccentricity in
//! each connected component, then reversed. It keeps neighbouring cells close in memory; the
//! effect is measured by [`Mesh::bandwidth`] (largest |owner − neighbour|).

use crate::mesh::{CellShape, Mesh, Patch};
use std::collections::VecDeque;

/// Cell adjacency (CSR) through internal faces.
fn adjacency(mesh: &Mesh) -> (Vec<usize>, Vec<usize>) {
    let n = mesh.n_cells();
    let mut offsets = vec![0usize; n + 1];
    for (&o, &nb) in mesh.owner().iter().zip(mesh.neighbour()) {
        offsets[o + 1] += 1;
        offsets[nb + 1] += 1;
    }
    for c in 0..n {
        offsets[c + 1] += offsets[c];
    }
    let mut fill = offsets.clone();
    let mut adj = vec![0; offsets[n]];
    for (&o, &nb) in mesh.owner().iter().zip(mesh.neighbour()) {
        adj[fill[o]] = nb;
        fill[o] += 1;
        adj[fill[nb]] = o;
        fill[nb] += 1;
    }
    (offsets, adj)
}

/// Breadth-first levels from `start` within unvisited cells; returns (eccentricity, last level).
fn bfs_levels(offsets: &[usize], adj: &[usize], start: usize, mark: &mut [usize], stamp: usize) -> (usize, Vec<usize>) {
    let mut level = vec![start];
    mark[start] = stamp;
    let mut depth = 0;
    loop {
        let mut next = Vec::new();
        for &c in &level {
            for &nb in &adj[offsets[c]..offsets[c + 1]] {
                if mark[nb] != stamp {
                    mark[nb] = stamp;
                    next.push(nb);
                }
            }
        }
        if next.is_empty() {
            return (depth, level);
        }
        depth += 1;
        level = next;
    }
}

/// The reverse Cuthill–McKee order: `order[new] = old` cell index.
pub fn rcm_order(mesh: &Mesh) -> Vec<usize> {
    let n = mesh.n_cells();
    let (offsets, adj) = adjacency(mesh);
    let degree = |c: usize| offsets[c + 1] - offsets[c];
    let mut visited = vec![false; n];
    let mut mark = vec![usize::MAX; n];
    let mut stamp = 0;
    let mut order = Vec::with_capacity(n);
    let mut by_degree: Vec<usize> = (0..n).collect();
    by_degree.sort_by_key(|&c| degree(c));
    for &seed in &by_degree {
        if visited[seed] {
            continue;
        }
        // Pseudo-peripheral start: repeat BFS from a minimum-degree cell of the last level
        // while the eccentricity grows.
        let mut start = seed;
        stamp += 1;
        let (mut ecc, mut last) = bfs_levels(&offsets, &adj, start, &mut mark, stamp);
        for _ in 0..8 {
            let Some(&cand) = last.iter().min_by_key(|&&c| degree(c)) else { break };
            stamp += 1;
            let (e, l) = bfs_levels(&offsets, &adj, cand, &mut mark, stamp);
            if e <= ecc {
                break;
            }
            (start, ecc, last) = (cand, e, l);
        }
        let first = order.len();
        let mut queue = VecDeque::from([start]);
        visited[start] = true;
        while let Some(c) = queue.pop_front() {
            order.push(c);
            let mut nbs: Vec<usize> =
                adj[offsets[c]..offsets[c + 1]].iter().copied().filter(|&x| !visited[x]).collect();
            nbs.sort_by_key(|&x| (degree(x), x));
            for x in nbs {
                if !visited[x] {
                    visited[x] = true;
                    queue.push_back(x);
                }
            }
        }
        order[first..].reverse();
    }
    order
}

/// The mesh with its cells in the order `order` (`order[new] = old`, a permutation of the
/// cells; `None` if it is not). Points are renumbered by first use in the new cell order, internal
/// faces sorted by (owner, neighbour) with owner < neighbour (flipping faces where needed),
/// boundary faces by owner within each patch. Geometry is unchanged.
pub fn renumber_cells(mesh: &Mesh, order: &[usize]) -> Option<Mesh> {
    let n = mesh.n_cells();
    if order.len() != n {
        return None;
    }
    let mut new_cell = vec![usize::MAX; n];
    for (new, &old) in order.iter().enumerate() {
        if old >= n || new_cell[old] != usize::MAX {
            return None;
        }
        new_cell[old] = new;
    }
    let mut new_point = vec![usize::MAX; mesh.n_points()];
    let mut points = Vec::with_capacity(mesh.n_points());
    for &old in order {
        for &v in mesh.cell_vertices(old) {
            if new_point[v] == usize::MAX {
                new_point[v] = points.len();
                points.push(mesh.points()[v]);
            }
        }
    }
    for (v, np) in new_point.iter_mut().enumerate() {
        if *np == usize::MAX {
            *np = points.len();
            points.push(mesh.points()[v]);
        }
    }
    let n_int = mesh.n_internal_faces();
    // (owner, neighbour or MAX, old face, flip)
    let mut internal: Vec<(usize, usize, usize, bool)> = (0..n_int)
        .map(|f| {
            let (o, nb) = (new_cell[mesh.owner()[f]], new_cell[mesh.neighbour()[f]]);
            if o < nb { (o, nb, f, false) } else { (nb, o, f, true) }
        })
        .collect();
    internal.sort_unstable();
    let mut face_offsets = vec![0];
    let mut face_vertices = Vec::with_capacity(mesh.n_faces() * 4);
    let mut owner = Vec::with_capacity(mesh.n_faces());
    let mut neighbour = Vec::with_capacity(n_int);
    let push_face = |f: usize, flip: bool, face_vertices: &mut Vec<usize>| {
        let start = face_vertices.len();
        face_vertices.extend(mesh.face(f).iter().map(|&v| new_point[v]));
        if flip {
            face_vertices[start..].reverse();
        }
    };
    for &(o, nb, f, flip) in &internal {
        push_face(f, flip, &mut face_vertices);
        face_offsets.push(face_vertices.len());
        owner.push(o);
        neighbour.push(nb);
    }
    let mut patches = Vec::with_capacity(mesh.patches().len());
    for p in mesh.patches() {
        let start = owner.len();
        let mut faces: Vec<usize> = p.faces().collect();
        faces.sort_by_key(|&f| new_cell[mesh.owner()[f]]);
        for f in faces {
            push_face(f, false, &mut face_vertices);
            face_offsets.push(face_vertices.len());
            owner.push(new_cell[mesh.owner()[f]]);
        }
        patches.push(Patch { name: p.name.clone(), start, size: p.size });
    }
    let mut shapes = Vec::with_capacity(n);
    let mut cell_offsets = vec![0];
    let mut cell_vertices = Vec::with_capacity(mesh.n_cells() * 8);
    for &old in order {
        let shape = mesh.cell_shape(old);
        let start = cell_vertices.len();
        cell_vertices.extend(mesh.cell_vertices(old).iter().map(|&v| new_point[v]));
        if shape == CellShape::Polyhedron {
            cell_vertices[start..].sort_unstable();
        }
        cell_offsets.push(cell_vertices.len());
        shapes.push(shape);
    }
    Some(Mesh::from_parts(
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

/// The mesh renumbered by reverse Cuthill–McKee ([`rcm_order`]).
pub fn renumber_rcm(mesh: &Mesh) -> Mesh {
    let order = rcm_order(mesh);
    renumber_cells(mesh, &order).expect("the RCM order is a permutation")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{BoxCells, box_mesh};
    use crate::geometry::{cell_geometry, face_geometry};
    use glam::DVec3;

    /// A deterministic shuffle (Fisher–Yates with a 64-bit LCG).
    fn shuffled(n: usize, seed: u64) -> Vec<usize> {
        let mut v: Vec<usize> = (0..n).collect();
        let mut s = seed;
        for i in (1..n).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            v.swap(i, ((s >> 33) as usize) % (i + 1));
        }
        v
    }

    #[test]
    fn rcm_restores_a_small_bandwidth_and_keeps_the_geometry() {
        let m = box_mesh([12, 10, 8], DVec3::ZERO, DVec3::ONE, BoxCells::Mixed).unwrap();
        let scrambled = renumber_cells(&m, &shuffled(m.n_cells(), 7)).unwrap();
        scrambled.check().unwrap();
        let rcm = renumber_rcm(&scrambled);
        rcm.check().unwrap();
        let (b0, b1, b2) = (m.bandwidth(), scrambled.bandwidth(), rcm.bandwidth());
        assert!(b1 > m.n_cells() / 2, "scrambled bandwidth {b1}");
        // A level structure of the 12×10×8 block graph has ≲ two planes of cells per level.
        assert!(b2 < b1 / 5 && b2 <= 2 * b0, "natural {b0}, scrambled {b1}, RCM {b2}");
        let total = |m: &Mesh| cell_geometry(m).volumes.iter().sum::<f64>();
        assert!((total(&rcm) - 1.0).abs() < 1e-13);
        let mut v0 = cell_geometry(&m).volumes;
        let mut v2 = cell_geometry(&rcm).volumes;
        v0.sort_by(f64::total_cmp);
        v2.sort_by(f64::total_cmp);
        assert!(v0.iter().zip(&v2).all(|(a, b)| (a - b).abs() < 1e-15));
        let fg = face_geometry(&rcm);
        for p in rcm.patches() {
            let area: f64 = p.faces().map(|f| fg.area_vectors[f].length()).sum();
            assert!((area - 1.0).abs() < 1e-13, "{}: {area}", p.name);
        }
        for f in 0..rcm.n_internal_faces() {
            assert!(rcm.owner()[f] < rcm.neighbour()[f]);
        }
        assert!(renumber_cells(&m, &[0, 0, 1]).is_none());
    }
}
