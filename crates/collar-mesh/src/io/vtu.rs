//! VTK XML unstructured grid (.vtu) writer: raw binary appended data (little-endian, UInt64
//! headers), which ParaView and VTK ≥ 6 read.
//!
//! The volume file holds the cells (standard shapes as VTK tetra/hexahedron/wedge/pyramid,
//! general polyhedra as VTK_POLYHEDRON with their face streams) and any point and cell fields.
//! The boundary file ([`write_boundary_vtu`]) holds the boundary faces as polygons with the
//! cell field `patch` (the patch index) and, as field data, one one-value Int32 array per patch
//! named `patch:<name>` holding its index, so that the patch names survive.

use crate::error::MeshIoError;
use crate::mesh::{CellShape, Mesh};
use glam::DVec3;
use std::fmt::Write as _;
use std::path::Path;

/// Values of a field, one per point or cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldValues<'a> {
    /// One number each.
    Scalar(&'a [f64]),
    /// Three components each.
    Vector(&'a [DVec3]),
}

impl FieldValues<'_> {
    fn len(&self) -> usize {
        match self {
            FieldValues::Scalar(v) => v.len(),
            FieldValues::Vector(v) => v.len(),
        }
    }
}

/// A named field written with a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field<'a> {
    /// Array name shown by ParaView.
    pub name: &'a str,
    /// The values.
    pub values: FieldValues<'a>,
}

impl<'a> Field<'a> {
    /// A scalar field.
    pub fn scalar(name: &'a str, values: &'a [f64]) -> Self {
        Field { name, values: FieldValues::Scalar(values) }
    }

    /// A vector field.
    pub fn vector(name: &'a str, values: &'a [DVec3]) -> Self {
        Field { name, values: FieldValues::Vector(values) }
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

/// XML header entries and the appended binary blocks being assembled.
struct Appended {
    data: Vec<u8>,
}

impl Appended {
    fn array(&mut self, xml: &mut String, vtk_type: &str, name: &str, components: usize, bytes: &[u8]) {
        let _ = writeln!(
            xml,
            "        <DataArray type=\"{vtk_type}\" Name=\"{}\" NumberOfComponents=\"{components}\" format=\"appended\" offset=\"{}\"/>",
            escape(name),
            self.data.len()
        );
        self.data.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        self.data.extend_from_slice(bytes);
    }

    fn f64s(&mut self, xml: &mut String, name: &str, components: usize, v: impl Iterator<Item = f64>) {
        let b: Vec<u8> = v.flat_map(f64::to_le_bytes).collect();
        self.array(xml, "Float64", name, components, &b);
    }

    fn i64s(&mut self, xml: &mut String, name: &str, v: impl Iterator<Item = i64>) {
        let b: Vec<u8> = v.flat_map(i64::to_le_bytes).collect();
        self.array(xml, "Int64", name, 1, &b);
    }

    fn field(&mut self, xml: &mut String, f: &Field) {
        match f.values {
            FieldValues::Scalar(v) => self.f64s(xml, f.name, 1, v.iter().copied()),
            FieldValues::Vector(v) => self.f64s(xml, f.name, 3, v.iter().flat_map(|x| x.to_array())),
        }
    }
}

fn check_fields(path: &Path, fields: &[Field], n: usize, what: &str) -> Result<(), MeshIoError> {
    for f in fields {
        if f.values.len() != n {
            return Err(MeshIoError::Unsupported {
                path: path.to_path_buf(),
                what: format!("{what} field `{}` has {} values for {n} {what}s", f.name, f.values.len()),
            });
        }
    }
    Ok(())
}

/// The grid pieces shared by both files: header up to the points, arrays, closing.
fn assemble(
    n_points: usize,
    n_cells: usize,
    field_data: &str,
    point_fields: &[Field],
    cell_fields: &[Field],
    body: impl FnOnce(&mut String, &mut Appended),
    points: &[DVec3],
) -> Vec<u8> {
    let mut xml = String::new();
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n",
    );
    xml.push_str(field_data);
    let _ = writeln!(xml, "    <Piece NumberOfPoints=\"{n_points}\" NumberOfCells=\"{n_cells}\">");
    let mut app = Appended { data: Vec::new() };
    xml.push_str("      <PointData>\n");
    for f in point_fields {
        app.field(&mut xml, f);
    }
    xml.push_str("      </PointData>\n      <CellData>\n");
    for f in cell_fields {
        app.field(&mut xml, f);
    }
    xml.push_str("      </CellData>\n      <Points>\n");
    app.f64s(&mut xml, "Points", 3, points.iter().flat_map(|p| p.to_array()));
    xml.push_str("      </Points>\n      <Cells>\n");
    body(&mut xml, &mut app);
    xml.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _");
    let mut out = xml.into_bytes();
    out.extend_from_slice(&app.data);
    out.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    out
}

/// The .vtu bytes of the volume mesh with point fields (one value per point) and cell fields
/// (one value per cell).
pub fn vtu_bytes(mesh: &Mesh, point_fields: &[Field], cell_fields: &[Field]) -> Vec<u8> {
    let n = mesh.n_cells();
    let body = |xml: &mut String, app: &mut Appended| {
        app.i64s(xml, "connectivity", (0..n).flat_map(|c| mesh.cell_vertices(c).iter().map(|&v| v as i64)));
        let mut end = 0i64;
        app.i64s(
            xml,
            "offsets",
            (0..n).map(|c| {
                end += mesh.cell_vertices(c).len() as i64;
                end
            }),
        );
        let types: Vec<u8> = (0..n).map(|c| mesh.cell_shape(c).vtk_type()).collect();
        app.array(xml, "UInt8", "types", 1, &types);
        if (0..n).any(|c| mesh.cell_shape(c) == CellShape::Polyhedron) {
            let mut faces = Vec::new();
            let mut offsets = Vec::with_capacity(n);
            for c in 0..n {
                if mesh.cell_shape(c) != CellShape::Polyhedron {
                    offsets.push(-1i64);
                    continue;
                }
                let cf = mesh.cell_faces(c);
                faces.push(cf.len() as i64);
                for &f in cf {
                    let face = mesh.face(f);
                    faces.push(face.len() as i64);
                    if mesh.owner()[f] == c {
                        faces.extend(face.iter().map(|&v| v as i64));
                    } else {
                        faces.extend(face.iter().rev().map(|&v| v as i64));
                    }
                }
                offsets.push(faces.len() as i64);
            }
            app.i64s(xml, "faces", faces.into_iter());
            app.i64s(xml, "faceoffsets", offsets.into_iter());
        }
    };
    assemble(mesh.n_points(), n, "", point_fields, cell_fields, body, mesh.points())
}

/// Writes the volume mesh as .vtu (see [`vtu_bytes`]).
pub fn write_vtu(path: &Path, mesh: &Mesh, point_fields: &[Field], cell_fields: &[Field]) -> Result<(), MeshIoError> {
    check_fields(path, point_fields, mesh.n_points(), "point")?;
    check_fields(path, cell_fields, mesh.n_cells(), "cell")?;
    super::write_atomic(path, &vtu_bytes(mesh, point_fields, cell_fields))
}

/// The .vtu bytes of the boundary: every boundary face as a polygon (in face order), with the
/// cell field `patch` and the given face fields (one value per boundary face).
pub fn boundary_vtu_bytes(mesh: &Mesh, face_fields: &[Field]) -> Vec<u8> {
    let first = mesh.n_internal_faces();
    let faces = first..mesh.n_faces();
    let n = faces.len();
    let mut field_data = String::from("    <FieldData>\n");
    for (i, p) in mesh.patches().iter().enumerate() {
        let _ = writeln!(
            field_data,
            "      <DataArray type=\"Int32\" Name=\"patch:{}\" NumberOfTuples=\"1\" format=\"ascii\">{i}</DataArray>",
            escape(&p.name)
        );
    }
    field_data.push_str("    </FieldData>\n");
    let patch_ids: Vec<f64> =
        mesh.patches().iter().enumerate().flat_map(|(i, p)| std::iter::repeat_n(i as f64, p.size)).collect();
    let mut cell_fields = vec![Field::scalar("patch", &patch_ids)];
    cell_fields.extend_from_slice(face_fields);
    let body = |xml: &mut String, app: &mut Appended| {
        app.i64s(xml, "connectivity", faces.clone().flat_map(|f| mesh.face(f).iter().map(|&v| v as i64)));
        let mut end = 0i64;
        app.i64s(
            xml,
            "offsets",
            faces.clone().map(|f| {
                end += mesh.face(f).len() as i64;
                end
            }),
        );
        let types: Vec<u8> = faces
            .clone()
            .map(|f| match mesh.face(f).len() {
                3 => 5,
                4 => 9,
                _ => 7,
            })
            .collect();
        app.array(xml, "UInt8", "types", 1, &types);
    };
    assemble(mesh.n_points(), n, &field_data, &[], &cell_fields, body, mesh.points())
}

/// Writes the boundary faces as .vtu (see [`boundary_vtu_bytes`]).
pub fn write_boundary_vtu(path: &Path, mesh: &Mesh, face_fields: &[Field]) -> Result<(), MeshIoError> {
    check_fields(path, face_fields, mesh.n_faces() - mesh.n_internal_faces(), "boundary face")?;
    super::write_atomic(path, &boundary_vtu_bytes(mesh, face_fields))
}
