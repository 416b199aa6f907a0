//! SU2 native mesh format (ASCII, single zone): reader and writer.
//!
//! `NDIME=`, `NELEM=` with one element per line (VTK type, vertex indices, optional running
//! index), `NPOIN=` with one point per line (coordinates, optional index), `NMARK=` with
//! `MARKER_TAG=` / `MARKER_ELEMS=` blocks of boundary elements; `%` starts a comment. Indices
//! are 0-based. A 2-D mesh (`NDIME= 2`) is extruded to one layer of thickness
//! [`super::gmsh::THICKNESS_2D`] with its markers on the side faces and the patches
//! `front`/`back`.

use crate::error::{Location, MeshError, MeshIoError};
use crate::mesh::{BoundaryList, CellList, CellShape, Mesh, Mesh2d};
use glam::DVec3;
use std::fmt::Write as _;
use std::path::Path;

/// Reads an SU2 mesh file.
pub fn read_su2(path: &Path) -> Result<Mesh, MeshIoError> {
    let data = std::fs::read(path).map_err(|e| MeshIoError::io(path, e))?;
    parse_su2(&data, path)
}

struct Lines<'a> {
    lines: Vec<(usize, &'a str)>,
    next: usize,
    path: &'a Path,
}

impl<'a> Lines<'a> {
    fn err(&self, line: usize, msg: impl Into<String>) -> MeshIoError {
        MeshIoError::Parse { path: self.path.to_path_buf(), at: Location::Line(line), message: msg.into() }
    }

    fn next(&mut self) -> Option<(usize, &'a str)> {
        let l = self.lines.get(self.next).copied();
        self.next += 1;
        l
    }

    fn remaining(&self) -> usize {
        self.lines.len().saturating_sub(self.next)
    }

    fn data_line(&mut self, what: &str, after: usize) -> Result<(usize, &'a str), MeshIoError> {
        self.next().ok_or_else(|| self.err(after, format!("unexpected end of file, expected {what}")))
    }
}

/// `KEY= value` of a line, if it has that form.
fn key_value(l: &str) -> Option<(&str, &str)> {
    let (k, v) = l.split_once('=')?;
    let k = k.trim();
    if k.is_empty() || !k.bytes().all(|b| b.is_ascii_uppercase() || b == b'_') {
        return None;
    }
    Some((k, v.trim()))
}

/// VTK type → (dimension, number of vertices).
fn su2_type(t: usize) -> Option<(usize, usize)> {
    Some(match t {
        3 => (1, 2),
        5 => (2, 3),
        9 => (2, 4),
        10 => (3, 4),
        12 => (3, 8),
        13 => (3, 6),
        14 => (3, 5),
        _ => return None,
    })
}

fn parse_usize(lines: &Lines, line: usize, s: &str, what: &str) -> Result<usize, MeshIoError> {
    s.parse::<usize>().map_err(|_| lines.err(line, format!("expected {what} (a non-negative integer), found `{s}`")))
}

/// One element line: (line, dim, vertices).
type Element = (usize, usize, Vec<usize>);

fn element(lines: &Lines, line: usize, text: &str) -> Result<Element, MeshIoError> {
    let mut tok = text.split_whitespace();
    let t = tok.next().unwrap_or("");
    let t = parse_usize(lines, line, t, "an element type")?;
    let Some((dim, n)) = su2_type(t) else {
        return Err(lines.err(line, format!("unknown element type {t} (expected 3, 5, 9, 10, 12, 13 or 14)")));
    };
    let v: Vec<&str> = tok.collect();
    if v.len() != n && v.len() != n + 1 {
        return Err(lines.err(line, format!("element type {t} needs {n} vertex indices, found {} numbers", v.len())));
    }
    let verts = v[..n].iter().map(|s| parse_usize(lines, line, s, "a vertex index")).collect::<Result<_, _>>()?;
    Ok((line, dim, verts))
}

/// Parses SU2 data; `path` names the file in errors.
pub fn parse_su2(data: &[u8], path: &Path) -> Result<Mesh, MeshIoError> {
    let text = std::str::from_utf8(data).map_err(|e| MeshIoError::Parse {
        path: path.to_path_buf(),
        at: Location::Byte(e.valid_up_to()),
        message: "not a text file (invalid UTF-8)".into(),
    })?;
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('%').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let mut l = Lines { lines, next: 0, path };
    let mut ndime = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut points: Option<Vec<DVec3>> = None;
    let mut markers: Vec<(String, Vec<Element>)> = Vec::new();
    while let Some((line, text)) = l.next() {
        let Some((key, value)) = key_value(text) else {
            return Err(l.err(line, format!("expected a `KEY= value` line such as `NELEM= 10`, found `{text}`")));
        };
        let count = |l: &Lines| -> Result<usize, MeshIoError> {
            let first = value.split_whitespace().next().unwrap_or("");
            let n = parse_usize(l, line, first, &format!("the count of {key}"))?;
            if n > l.remaining() {
                return Err(l.err(line, format!("{key}= {n} but only {} lines follow", l.remaining())));
            }
            Ok(n)
        };
        match key {
            "NDIME" => {
                let d = parse_usize(&l, line, value, "the dimension")?;
                if d != 2 && d != 3 {
                    return Err(l.err(line, format!("NDIME must be 2 or 3, found {d}")));
                }
                ndime = Some(d);
            }
            "NZONE" | "IZONE" => {
                if value.trim() != "1" {
                    return Err(MeshIoError::Unsupported {
                        path: path.to_path_buf(),
                        what: format!("multi-zone SU2 mesh ({key}= {value} at line {line})"),
                    });
                }
            }
            "NELEM" => {
                let n = count(&l)?;
                elements.reserve(n);
                for _ in 0..n {
                    let (ln, t) = l.data_line("an element", line)?;
                    elements.push(element(&l, ln, t)?);
                }
            }
            "NPOIN" => {
                let d = ndime.ok_or_else(|| l.err(line, "NPOIN before NDIME"))?;
                let n = count(&l)?;
                let mut pts = Vec::with_capacity(n);
                for _ in 0..n {
                    let (ln, t) = l.data_line("a point", line)?;
                    let v: Vec<&str> = t.split_whitespace().collect();
                    if v.len() < d {
                        return Err(l.err(ln, format!("a point needs {d} coordinates, found {} numbers", v.len())));
                    }
                    let mut x = [0.0; 3];
                    for k in 0..d {
                        x[k] = match v[k].parse::<f64>() {
                            Ok(c) if c.is_finite() => c,
                            _ => return Err(l.err(ln, format!("expected a coordinate, found `{}`", v[k]))),
                        };
                    }
                    pts.push(DVec3::from_array(x));
                }
                points = Some(pts);
            }
            "NMARK" => {
                let n = count(&l)?;
                for _ in 0..n {
                    let (ln, t) = l.data_line("MARKER_TAG=", line)?;
                    let name = match key_value(t) {
                        Some(("MARKER_TAG", name)) if !name.is_empty() => name.to_string(),
                        _ => return Err(l.err(ln, format!("expected `MARKER_TAG= name`, found `{t}`"))),
                    };
                    let (ln2, t) = l.data_line("MARKER_ELEMS=", ln)?;
                    let k = match key_value(t) {
                        Some(("MARKER_ELEMS", k)) => parse_usize(&l, ln2, k, "the number of marker elements")?,
                        _ => return Err(l.err(ln2, format!("expected `MARKER_ELEMS= count`, found `{t}`"))),
                    };
                    if k > l.remaining() {
                        return Err(l.err(ln2, format!("MARKER_ELEMS= {k} but only {} lines follow", l.remaining())));
                    }
                    let mut es = Vec::with_capacity(k);
                    for _ in 0..k {
                        let (ln3, t) = l.data_line("a marker element", ln2)?;
                        es.push(element(&l, ln3, t)?);
                    }
                    markers.push((name, es));
                }
            }
            _ => {
                return Err(MeshIoError::Unsupported {
                    path: path.to_path_buf(),
                    what: format!("SU2 keyword {key} at line {line}"),
                });
            }
        }
    }
    let d = ndime.ok_or_else(|| l.err(1, "no NDIME= line: not an SU2 mesh"))?;
    let points = points.ok_or_else(|| l.err(1, "no NPOIN= section"))?;
    let n = points.len();
    for (line, _, v) in elements.iter().chain(markers.iter().flat_map(|m| &m.1)) {
        if let Some(&bad) = v.iter().find(|&&i| i >= n) {
            return Err(l.err(*line, format!("vertex index {bad} out of range (NPOIN= {n})")));
        }
    }
    for (line, dim, _) in &elements {
        if *dim != d {
            return Err(l.err(*line, format!("a {dim}-D element in a {d}-D mesh")));
        }
    }
    for (line, dim, _) in markers.iter().flat_map(|m| &m.1) {
        if *dim != d - 1 {
            return Err(l.err(*line, format!("a {dim}-D marker element in a {d}-D mesh (expected {}-D)", d - 1)));
        }
    }
    let names: Vec<String> = markers.iter().map(|m| m.0.clone()).collect();
    let located = |e: MeshError| match &e {
        MeshError::Cell { cell, reason } if *cell < elements.len() => {
            l.err(elements[*cell].0, format!("element {cell}: {reason}"))
        }
        _ => MeshIoError::mesh(path, e),
    };
    if d == 3 {
        let mut cells = CellList::new();
        for (_, _, v) in &elements {
            let shape = match v.len() {
                4 => CellShape::Tetrahedron,
                8 => CellShape::Hexahedron,
                6 => CellShape::Prism,
                _ => CellShape::Pyramid,
            };
            cells.push(shape, v);
        }
        let mut boundary = BoundaryList::new();
        for (p, (_, es)) in markers.iter().enumerate() {
            for (_, _, v) in es {
                boundary.push(v, p);
            }
        }
        Mesh::from_cells(points, &cells, &boundary, &names).map_err(located)
    } else {
        let m2 = Mesh2d {
            points,
            cells: elements.iter().map(|e| e.2.clone()).collect(),
            edges: markers
                .iter()
                .enumerate()
                .flat_map(|(p, m)| m.1.iter().map(move |e| ([e.2[0], e.2[1]], p)))
                .collect(),
            patch_names: names,
        };
        m2.extrude(super::gmsh::THICKNESS_2D).map_err(located)
    }
}

/// Writes `mesh` as a 3-D SU2 mesh (`NDIME= 3`), one marker per patch. Coordinates are written
/// with Rust's shortest round-trip formatting, so reading the file back gives the same numbers.
/// Polyhedral cells and boundary faces with more than four vertices cannot be written.
pub fn write_su2(path: &Path, mesh: &Mesh) -> Result<(), MeshIoError> {
    let mut s = String::with_capacity(64 * (mesh.n_cells() + mesh.n_points()));
    s.push_str("% written by collar-mesh\nNDIME= 3\n");
    let _ = writeln!(s, "NELEM= {}", mesh.n_cells());
    for c in 0..mesh.n_cells() {
        let shape = mesh.cell_shape(c);
        if shape == CellShape::Polyhedron {
            return Err(MeshIoError::Unsupported {
                path: path.to_path_buf(),
                what: format!("cell {c} is a general polyhedron, which SU2 cannot hold"),
            });
        }
        let _ = write!(s, "{}", shape.vtk_type());
        for v in mesh.cell_vertices(c) {
            let _ = write!(s, " {v}");
        }
        let _ = writeln!(s, " {c}");
    }
    let _ = writeln!(s, "NPOIN= {}", mesh.n_points());
    for (i, p) in mesh.points().iter().enumerate() {
        let _ = writeln!(s, "{:?} {:?} {:?} {i}", p.x, p.y, p.z);
    }
    let _ = writeln!(s, "NMARK= {}", mesh.patches().len());
    for p in mesh.patches() {
        let _ = writeln!(s, "MARKER_TAG= {}\nMARKER_ELEMS= {}", p.name, p.size);
        for f in p.faces() {
            let face = mesh.face(f);
            let t = match face.len() {
                3 => 5,
                4 => 9,
                k => {
                    return Err(MeshIoError::Unsupported {
                        path: path.to_path_buf(),
                        what: format!("boundary face {f} has {k} vertices (SU2 takes triangles and quadrilaterals)"),
                    });
                }
            };
            let _ = write!(s, "{t}");
            for v in face {
                let _ = write!(s, " {v}");
            }
            s.push('\n');
        }
    }
    super::write_atomic(path, s.as_bytes())
}
