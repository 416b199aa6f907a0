//! Gmsh MSH reader: format 2.2 and 4.1, ASCII and binary (little-endian, 8-byte size_t).
//!
//! Volume elements (tetrahedra, hexahedra, prisms, pyramids; higher-order ones by their corner
//! nodes) become cells; surface elements (triangles, quadrilaterals) become boundary faces,
//! grouped into patches by their physical group (named by `$PhysicalNames`, or `physical_<tag>`)
//! or, without one, by their geometric entity (`surface_<tag>`). A file without volume elements
//! is a 2-D mesh: its triangles and quadrilaterals are extruded to one layer of thickness
//! [`THICKNESS_2D`] with line elements as boundary edges (patches `curve_<tag>` without a
//! physical group) and the patches `front`/`back` ([`crate::Mesh2d::extrude`]). In MSH 4.1 an
//! entity with several physical groups is put in the first.

use super::cursor::{Cursor, TagMap, short};
use crate::error::{MeshError, MeshIoError};
use crate::mesh::{BoundaryList, CellList, CellShape, Mesh, Mesh2d};
use glam::DVec3;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Thickness (m) of the layer a 2-D mesh is extruded to.
pub const THICKNESS_2D: f64 = 1.0;

/// Reads a Gmsh MSH 2.2 or 4.1 file.
pub fn read_gmsh(path: &Path) -> Result<Mesh, MeshIoError> {
    let data = std::fs::read(path).map_err(|e| MeshIoError::io(path, e))?;
    parse_gmsh(&data, path)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Version {
    V22,
    V41,
}

/// Gmsh element type → (dimension, number of nodes, number of corner nodes).
fn element_info(t: i64) -> Option<(u8, usize, usize)> {
    Some(match t {
        1 => (1, 2, 2),
        2 => (2, 3, 3),
        3 => (2, 4, 4),
        4 => (3, 4, 4),
        5 => (3, 8, 8),
        6 => (3, 6, 6),
        7 => (3, 5, 5),
        8 => (1, 3, 2),
        9 => (2, 6, 3),
        10 => (2, 9, 4),
        11 => (3, 10, 4),
        12 => (3, 27, 8),
        13 => (3, 18, 6),
        14 => (3, 14, 5),
        15 => (0, 1, 1),
        16 => (2, 8, 4),
        17 => (3, 20, 8),
        18 => (3, 15, 6),
        19 => (3, 13, 5),
        21 => (2, 10, 3),
        26 => (1, 4, 2),
        29 => (3, 20, 4),
        _ => return None,
    })
}

/// Where a group of elements belongs: a physical group or, without one, a geometric entity.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Group {
    Physical(u8, i64),
    Entity(u8, i64),
}

struct Element {
    dim: u8,
    group: Group,
    start: usize,
    len: usize,
    tag: usize,
    at: usize,
}

#[derive(Default)]
struct Parsed {
    names: HashMap<(u8, i64), String>,
    entity_physicals: HashMap<(u8, i64), i64>,
    points: Vec<DVec3>,
    nodes: Option<TagMap>,
    elements: Vec<Element>,
    verts: Vec<usize>,
    binary: bool,
}

impl Parsed {
    fn err(&self, c: &Cursor, at: usize, msg: impl Into<String>) -> MeshIoError {
        if self.binary { c.err_byte(at, msg) } else { c.err_line(at, msg) }
    }
}

/// Parses MSH data; `path` names the file in errors.
pub fn parse_gmsh(data: &[u8], path: &Path) -> Result<Mesh, MeshIoError> {
    let mut c = Cursor::new(data, path);
    let mut p = Parsed::default();
    let mut version = None;
    while !c.at_end() {
        let (t, at) = c.word("a section header such as `$Nodes`")?;
        let Some(name) = t.strip_prefix('$') else {
            return Err(c.err_line(at, format!("expected a section header such as `$Nodes`, found `{}`", short(t))));
        };
        let name = name.to_string();
        c.line();
        match (name.as_str(), version) {
            ("MeshFormat", _) => version = Some(mesh_format(&mut c, &mut p)?),
            ("PhysicalNames", _) => physical_names(&mut c, &mut p)?,
            ("Entities", Some(Version::V41)) => entities(&mut c, &mut p)?,
            ("Nodes", Some(v)) => nodes(&mut c, &mut p, v)?,
            ("Elements", Some(v)) => {
                if p.nodes.is_none() {
                    return Err(c.err_line(at, "$Elements comes before $Nodes"));
                }
                elements(&mut c, &mut p, v)?
            }
            ("PartitionedEntities", _) => {
                return Err(MeshIoError::Unsupported {
                    path: path.to_path_buf(),
                    what: format!(
                        "partitioned mesh ($PartitionedEntities at line {}); save it unpartitioned",
                        c.line_of(at)
                    ),
                });
            }
            ("Nodes" | "Elements" | "Entities", None) => {
                return Err(c.err_line(at, format!("${name} before $MeshFormat")));
            }
            _ => {
                if !c.skip_past_line(&format!("$End{name}")) {
                    return Err(c.err_line(at, format!("section ${name} has no $End{name}")));
                }
                continue;
            }
        }
        c.expect(&format!("$End{name}"))?;
    }
    if version.is_none() {
        return Err(c.err_line(0, "no $MeshFormat section: not a Gmsh MSH file"));
    }
    if p.nodes.is_none() {
        return Err(c.err_line(data.len(), "no $Nodes section"));
    }
    build(p, data, path)
}

fn mesh_format(c: &mut Cursor, p: &mut Parsed) -> Result<Version, MeshIoError> {
    let (v, at) = c.word("the format version")?;
    let version = match v {
        "2.2" | "2.1" | "2" => Version::V22,
        "4.1" => Version::V41,
        other => {
            return Err(MeshIoError::Unsupported {
                path: c.path().to_path_buf(),
                what: format!("MSH version {} at line {} (2.2 and 4.1 are read)", short(other), c.line_of(at)),
            });
        }
    };
    let file_type = c.usize("the file type (0 ASCII, 1 binary)")?;
    let size_at = c.pos();
    let data_size = c.usize("the data size")?;
    p.binary = match file_type {
        0 => false,
        1 => true,
        k => return Err(c.err_line(size_at, format!("file type must be 0 (ASCII) or 1 (binary), found {k}"))),
    };
    if p.binary {
        if data_size != 8 {
            return Err(c.err_line(size_at, format!("binary files need data size 8 (size_t), found {data_size}")));
        }
        c.line();
        let at = here(c, p.binary);
        let one = c.bin_i32("the endianness marker")?;
        if one != 1 {
            return Err(MeshIoError::Unsupported {
                path: c.path().to_path_buf(),
                what: format!("byte order marker {one:#x} at byte {at}: only little-endian binary files are read"),
            });
        }
    }
    Ok(version)
}

fn physical_names(c: &mut Cursor, p: &mut Parsed) -> Result<(), MeshIoError> {
    let n = c.count("physical names", 6)?;
    for _ in 0..n {
        let dim = c.usize("the dimension of a physical group")?;
        let tag = c.i64("the tag of a physical group")?;
        let at = here(c, p.binary);
        let rest = c.line();
        let text = String::from_utf8_lossy(rest);
        let text = text.trim();
        let name = text.strip_prefix('"').and_then(|t| t.strip_suffix('"'));
        let Some(name) = name else {
            return Err(c.err_line(at, format!("expected a quoted physical name, found `{}`", short(text))));
        };
        if dim > 3 {
            return Err(c.err_line(at, format!("physical group dimension must be 0..3, found {dim}")));
        }
        p.names.insert((dim as u8, tag), name.to_string());
    }
    Ok(())
}

fn entities(c: &mut Cursor, p: &mut Parsed) -> Result<(), MeshIoError> {
    let mut counts = [0usize; 4];
    if p.binary {
        for (d, n) in counts.iter_mut().enumerate() {
            *n = c.bin_count(&format!("{d}-D entities"), 4)?;
        }
    } else {
        for (d, n) in counts.iter_mut().enumerate() {
            *n = c.count(&format!("{d}-D entities"), 2)?;
        }
    }
    for (dim, &n) in counts.iter().enumerate() {
        for _ in 0..n {
            let (tag, phys) = if p.binary {
                let tag = c.bin_i32("an entity tag")? as i64;
                for _ in 0..if dim == 0 { 3 } else { 6 } {
                    c.bin_f64("an entity bounding box")?;
                }
                let np = c.bin_count("physical tags", 4)?;
                let mut first = None;
                for _ in 0..np {
                    let t = c.bin_i32("a physical tag")? as i64;
                    first.get_or_insert(t);
                }
                if dim > 0 {
                    let nb = c.bin_count("bounding entities", 4)?;
                    c.bytes(4 * nb, "bounding entity tags")?;
                }
                (tag, first)
            } else {
                let tag = c.i64("an entity tag")?;
                for _ in 0..if dim == 0 { 3 } else { 6 } {
                    c.f64("an entity bounding box coordinate")?;
                }
                let np = c.count("physical tags", 2)?;
                let mut first = None;
                for _ in 0..np {
                    let t = c.i64("a physical tag")?;
                    first.get_or_insert(t);
                }
                if dim > 0 {
                    let nb = c.count("bounding entities", 2)?;
                    for _ in 0..nb {
                        c.i64("a bounding entity tag")?;
                    }
                }
                (tag, first)
            };
            if let Some(ph) = phys {
                p.entity_physicals.insert((dim as u8, tag), ph.abs());
            }
        }
    }
    if p.binary {
        c.eat_newline();
    }
    Ok(())
}

fn add_node(c: &Cursor, p: &mut Parsed, map: &mut TagMap, tag: usize, x: DVec3, at: usize) -> Result<(), MeshIoError> {
    if !map.insert(tag, p.points.len()) {
        return Err(p.err(c, at, format!("node tag {tag} defined twice")));
    }
    p.points.push(x);
    Ok(())
}

fn nodes(c: &mut Cursor, p: &mut Parsed, v: Version) -> Result<(), MeshIoError> {
    match (v, p.binary) {
        (Version::V22, false) => {
            let n = c.count("nodes", 8)?;
            let mut tags = Vec::with_capacity(n);
            let mut xs = Vec::with_capacity(n);
            for _ in 0..n {
                c.skip_ws();
                let at = here(c, p.binary);
                let tag = c.usize("a node tag")?;
                let x = DVec3::new(c.f64("x")?, c.f64("y")?, c.f64("z")?);
                tags.push((tag, at));
                xs.push(x);
            }
            let max = tags.iter().map(|t| t.0).max().unwrap_or(0);
            let mut map = TagMap::with_capacity(n, max);
            for ((tag, at), x) in tags.into_iter().zip(xs) {
                add_node(c, p, &mut map, tag, x, at)?;
            }
            p.nodes = Some(map);
        }
        (Version::V22, true) => {
            let n = c.count("nodes", 28)?;
            c.eat_newline();
            let mut tags = Vec::with_capacity(n);
            let mut xs = Vec::with_capacity(n);
            for _ in 0..n {
                let at = here(c, p.binary);
                let tag = c.bin_i32("a node tag")?;
                if tag < 0 {
                    return Err(c.err_byte(at, format!("negative node tag {tag}")));
                }
                xs.push(DVec3::new(c.bin_f64("x")?, c.bin_f64("y")?, c.bin_f64("z")?));
                tags.push((tag as usize, at));
            }
            let max = tags.iter().map(|t| t.0).max().unwrap_or(0);
            let mut map = TagMap::with_capacity(n, max);
            for ((tag, at), x) in tags.into_iter().zip(xs) {
                add_node(c, p, &mut map, tag, x, at)?;
            }
            p.nodes = Some(map);
        }
        (Version::V41, binary) => {
            let (blocks, n, max) = if binary {
                let blocks = c.bin_count("node blocks", 20)?;
                let n = c.bin_count("nodes", 32)?;
                let _min = c.bin_u64("the minimum node tag")?;
                let max = c.bin_u64("the maximum node tag")?;
                (blocks, n, max as usize)
            } else {
                let blocks = c.count("node blocks", 8)?;
                let n = c.count("nodes", 8)?;
                let _min = c.usize("the minimum node tag")?;
                let max = c.usize("the maximum node tag")?;
                (blocks, n, max)
            };
            let mut map = TagMap::with_capacity(n, max.min(usize::MAX - 1));
            p.points.reserve(n);
            for _ in 0..blocks {
                let (dim, parametric, count) = if binary {
                    let dim = c.bin_i32("an entity dimension")?;
                    let _tag = c.bin_i32("an entity tag")?;
                    let par = c.bin_i32("the parametric flag")?;
                    (dim, par, c.bin_count("nodes in the block", 32)?)
                } else {
                    let dim = c.i64("an entity dimension")? as i32;
                    let _tag = c.i64("an entity tag")?;
                    let par = c.i64("the parametric flag")? as i32;
                    (dim, par, c.count("nodes in the block", 8)?)
                };
                let extra = if parametric != 0 { dim.clamp(0, 3) as usize } else { 0 };
                let mut tags = Vec::with_capacity(count);
                for _ in 0..count {
                    let at = here(c, p.binary);
                    let t = if binary { c.bin_u64("a node tag")? as usize } else { c.usize("a node tag")? };
                    tags.push((t, at));
                }
                for (tag, at) in tags {
                    let x = if binary {
                        let x = DVec3::new(c.bin_f64("x")?, c.bin_f64("y")?, c.bin_f64("z")?);
                        for _ in 0..extra {
                            c.bin_f64("a parametric coordinate")?;
                        }
                        x
                    } else {
                        let x = DVec3::new(c.f64("x")?, c.f64("y")?, c.f64("z")?);
                        for _ in 0..extra {
                            c.f64("a parametric coordinate")?;
                        }
                        x
                    };
                    add_node(c, p, &mut map, tag, x, at)?;
                }
            }
            if p.points.len() != n {
                return Err(p.err(c, c.pos(), format!("{} nodes in the blocks, {n} announced", p.points.len())));
            }
            if binary {
                c.eat_newline();
            }
            p.nodes = Some(map);
        }
    }
    Ok(())
}

/// Records one element with node tags `tags`.
fn add_element(
    c: &Cursor,
    p: &mut Parsed,
    etype: i64,
    tag: usize,
    tags: &[usize],
    group: Group,
    at: usize,
) -> Result<(), MeshIoError> {
    let Some((dim, _, corners)) = element_info(etype) else {
        return Err(p.err(c, at, format!("element {tag}: unsupported element type {etype}")));
    };
    if dim == 0 {
        return Ok(());
    }
    let map = p.nodes.as_ref().expect("nodes are read before elements");
    let start = p.verts.len();
    for &t in &tags[..corners] {
        let Some(i) = map.get(t) else {
            p.verts.truncate(start);
            return Err(p.err(c, at, format!("element {tag} refers to node {t}, which is not defined in $Nodes")));
        };
        p.verts.push(i);
    }
    let group = match group {
        Group::Entity(_, e) => match p.entity_physicals.get(&(dim, e)) {
            Some(&ph) => Group::Physical(dim, ph),
            None => Group::Entity(dim, e),
        },
        Group::Physical(_, ph) => Group::Physical(dim, ph),
    };
    p.elements.push(Element { dim, group, start, len: corners, tag, at });
    Ok(())
}

fn elements(c: &mut Cursor, p: &mut Parsed, v: Version) -> Result<(), MeshIoError> {
    let mut tags = Vec::new();
    match (v, p.binary) {
        (Version::V22, false) => {
            let n = c.count("elements", 8)?;
            for _ in 0..n {
                c.skip_ws();
                let at = here(c, p.binary);
                let tag = c.usize("an element tag")?;
                let etype = c.i64("an element type")?;
                let Some((_, nn, _)) = element_info(etype) else {
                    return Err(c.err_line(at, format!("element {tag}: unsupported element type {etype}")));
                };
                let ntags = c.count("element tags", 2)?;
                let mut phys = 0;
                let mut entity = 0;
                for k in 0..ntags {
                    let t = c.i64("an element tag value")?;
                    match k {
                        0 => phys = t,
                        1 => entity = t,
                        _ => {}
                    }
                }
                tags.clear();
                for _ in 0..nn {
                    tags.push(c.usize("a node tag")?);
                }
                let group = if phys != 0 { Group::Physical(0, phys) } else { Group::Entity(0, entity) };
                add_element(c, p, etype, tag, &tags, group, at)?;
            }
        }
        (Version::V22, true) => {
            let n = c.count("elements", 12)?;
            c.eat_newline();
            let mut done = 0;
            while done < n {
                let at = here(c, p.binary);
                let etype = c.bin_i32("an element type")? as i64;
                let follow = c.bin_i32("the number of elements that follow")?;
                let ntags = c.bin_i32("the number of element tags")?;
                let Some((_, nn, _)) = element_info(etype) else {
                    return Err(c.err_byte(at, format!("unsupported element type {etype}")));
                };
                if follow < 0 || ntags < 0 || done + follow as usize > n {
                    return Err(c.err_byte(
                        at,
                        format!("element block header: {follow} elements with {ntags} tags (after {done} of {n})"),
                    ));
                }
                let per = 1 + ntags as usize + nn;
                c.check_count(follow as usize, "elements in the block", 4 * per, at, true)?;
                for _ in 0..follow {
                    let at = here(c, p.binary);
                    let tag = c.bin_i32("an element tag")?.max(0) as usize;
                    let mut phys = 0;
                    let mut entity = 0;
                    for k in 0..ntags {
                        let t = c.bin_i32("an element tag value")? as i64;
                        match k {
                            0 => phys = t,
                            1 => entity = t,
                            _ => {}
                        }
                    }
                    tags.clear();
                    for _ in 0..nn {
                        let t = c.bin_i32("a node tag")?;
                        tags.push(if t < 0 { usize::MAX } else { t as usize });
                    }
                    let group = if phys != 0 { Group::Physical(0, phys) } else { Group::Entity(0, entity) };
                    add_element(c, p, etype, tag, &tags, group, at)?;
                }
                done += follow as usize;
            }
            c.eat_newline();
        }
        (Version::V41, binary) => {
            let (blocks, n) = if binary {
                let blocks = c.bin_count("element blocks", 20)?;
                let n = c.bin_count("elements", 16)?;
                c.bin_u64("the minimum element tag")?;
                c.bin_u64("the maximum element tag")?;
                (blocks, n)
            } else {
                let blocks = c.count("element blocks", 8)?;
                let n = c.count("elements", 4)?;
                c.usize("the minimum element tag")?;
                c.usize("the maximum element tag")?;
                (blocks, n)
            };
            let mut total = 0usize;
            for _ in 0..blocks {
                let at = here(c, p.binary);
                let (dim, entity, etype, count) = if binary {
                    let dim = c.bin_i32("an entity dimension")? as i64;
                    let entity = c.bin_i32("an entity tag")? as i64;
                    let etype = c.bin_i32("an element type")? as i64;
                    (dim, entity, etype, c.bin_u64("the number of elements in the block")?)
                } else {
                    let dim = c.i64("an entity dimension")?;
                    let entity = c.i64("an entity tag")?;
                    let etype = c.i64("an element type")?;
                    (dim, entity, etype, c.usize("the number of elements in the block")? as u64)
                };
                let Some((edim, nn, _)) = element_info(etype) else {
                    return Err(p.err(c, at, format!("unsupported element type {etype}")));
                };
                if edim as i64 != dim {
                    return Err(p.err(c, at, format!("element type {etype} is {edim}-D but its block says {dim}-D")));
                }
                let count = usize::try_from(count).unwrap_or(usize::MAX);
                let min = if binary { 8 * (1 + nn) } else { 2 * (1 + nn) };
                c.check_count(count, "elements in the block", min, at, binary)?;
                total = total.saturating_add(count);
                for _ in 0..count {
                    let at = here(c, p.binary);
                    let tag = if binary { c.bin_u64("an element tag")? as usize } else { c.usize("an element tag")? };
                    tags.clear();
                    for _ in 0..nn {
                        tags.push(if binary { c.bin_u64("a node tag")? as usize } else { c.usize("a node tag")? });
                    }
                    add_element(c, p, etype, tag, &tags, Group::Entity(0, entity), at)?;
                }
            }
            if total != n {
                return Err(p.err(c, c.pos(), format!("{total} elements in the blocks, {n} announced")));
            }
            if binary {
                c.eat_newline();
            }
        }
    }
    Ok(())
}

/// The offset of the next item: after whitespace in text, the current byte in binary data.
fn here(c: &mut Cursor, binary: bool) -> usize {
    if !binary {
        c.skip_ws();
    }
    c.pos()
}

fn patch_name(names: &HashMap<(u8, i64), String>, g: Group) -> String {
    match g {
        Group::Physical(d, t) => names.get(&(d, t)).cloned().unwrap_or_else(|| format!("physical_{t}")),
        Group::Entity(1, t) => format!("curve_{t}"),
        Group::Entity(_, t) => format!("surface_{t}"),
    }
}

fn build(p: Parsed, data: &[u8], path: &Path) -> Result<Mesh, MeshIoError> {
    let dim = p.elements.iter().map(|e| e.dim).max().unwrap_or(0);
    if dim < 2 {
        return Err(MeshIoError::Parse {
            path: path.to_path_buf(),
            at: crate::error::Location::File,
            message: "no 2-D or 3-D elements: nothing to make cells of".into(),
        });
    }
    let mut groups: BTreeMap<Group, usize> = BTreeMap::new();
    for e in p.elements.iter().filter(|e| e.dim == dim - 1) {
        groups.entry(e.group).or_insert(0);
    }
    let mut names = Vec::with_capacity(groups.len());
    for (i, (g, idx)) in groups.iter_mut().enumerate() {
        *idx = i;
        names.push(patch_name(&p.names, *g));
    }
    let verts = |e: &Element| &p.verts[e.start..e.start + e.len];
    let located = |cells: &[&Element], err: MeshError| -> MeshIoError {
        match &err {
            MeshError::Cell { cell, reason } if *cell < cells.len() => {
                let e = cells[*cell];
                let at = if p.binary {
                    crate::error::Location::Byte(e.at)
                } else {
                    crate::error::Location::Line(
                        1 + data[..e.at.min(data.len())].iter().filter(|&&b| b == b'\n').count(),
                    )
                };
                MeshIoError::Parse { path: path.to_path_buf(), at, message: format!("element {}: {reason}", e.tag) }
            }
            _ => MeshIoError::mesh(path, err),
        }
    };
    let cells: Vec<&Element> = p.elements.iter().filter(|e| e.dim == dim).collect();
    if dim == 3 {
        let mut list = CellList::new();
        for e in &cells {
            let shape = match e.len {
                4 => CellShape::Tetrahedron,
                8 => CellShape::Hexahedron,
                6 => CellShape::Prism,
                _ => CellShape::Pyramid,
            };
            list.push(shape, verts(e));
        }
        let mut boundary = BoundaryList::new();
        for e in p.elements.iter().filter(|e| e.dim == 2) {
            boundary.push(verts(e), groups[&e.group]);
        }
        let points = p.points.clone();
        Mesh::from_cells(points, &list, &boundary, &names).map_err(|e| located(&cells, e))
    } else {
        let m2 = Mesh2d {
            points: p.points.clone(),
            cells: cells.iter().map(|e| verts(e).to_vec()).collect(),
            edges: p
                .elements
                .iter()
                .filter(|e| e.dim == 1)
                .map(|e| ([verts(e)[0], verts(e)[1]], groups[&e.group]))
                .collect(),
            patch_names: names,
        };
        m2.extrude(THICKNESS_2D).map_err(|e| located(&cells, e))
    }
}
