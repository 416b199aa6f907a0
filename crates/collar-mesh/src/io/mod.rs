//! Mesh file readers and writers.
//!
//! | format | read | write |
//! |---|---|---|
//! | Gmsh MSH 2.2 / 4.1, ASCII and binary (`.msh`) | [`read_gmsh`] | |
//! | SU2 native (`.su2`) | [`read_su2`] | [`write_su2`] |
//! | OpenFOAM polyMesh, ASCII (a `polyMesh` folder) | [`read_openfoam`], [`parse_openfoam`] | [`write_openfoam`] |
//! | VTK XML unstructured grid (`.vtu`, raw binary appended data) | | [`write_vtu`], [`write_boundary_vtu`] |
//!
//! Readers validate counts, indices and orientation, report problems with the file and the line
//! (text) or byte offset (binary data) and what was expected, and never allocate from a count
//! in a file before checking it against the bytes left. Writers replace their files atomically
//! (a temporary file renamed into place).

mod cursor;
pub mod gmsh;
pub mod openfoam;
pub mod su2;
pub mod vtu;

pub use gmsh::{parse_gmsh, read_gmsh};
pub use openfoam::{PolyMeshFiles, parse_openfoam, read_openfoam, write_openfoam};
pub use su2::{parse_su2, read_su2, write_su2};
pub use vtu::{Field, FieldValues, write_boundary_vtu, write_vtu};

use crate::error::MeshIoError;
use crate::mesh::Mesh;
use std::path::Path;

/// Reads a mesh, choosing the reader by the path: a folder is an OpenFOAM case or polyMesh,
/// `.msh` is Gmsh, `.su2` is SU2.
pub fn read_mesh(path: &Path) -> Result<Mesh, MeshIoError> {
    if path.is_dir() {
        return read_openfoam(path);
    }
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("msh") => read_gmsh(path),
        Some("su2") => read_su2(path),
        _ => Err(MeshIoError::Unsupported {
            path: path.to_path_buf(),
            what: "unknown mesh format (expected a .msh or .su2 file or a polyMesh folder)".into(),
        }),
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MeshIoError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, bytes).map_err(|e| MeshIoError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| MeshIoError::io(path, e))
}
