//! Reads a mesh (Gmsh .msh, SU2 .su2 or an OpenFOAM polyMesh folder), prints its size and
//! quality, and writes it as VTU with quality fields plus a boundary VTU with the patches:
//!
//! ```text
//! cargo run --release -p collar-mesh --example mesh_convert -- MESH OUT.vtu [--polyhedra]
//! ```
//!
//! `--polyhedra` writes every cell as a VTK polyhedron (to check the face streams).

use collar_mesh::Mesh;
use collar_mesh::io::{Field, read_mesh, write_boundary_vtu, write_vtu};
use collar_mesh::quality::Quality;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, output, rest @ ..] = args.as_slice() else {
        return Err("usage: mesh_convert MESH OUT.vtu [--polyhedra]".into());
    };
    let mut mesh = read_mesh(&PathBuf::from(input))?;
    if rest.iter().any(|a| a == "--polyhedra") {
        mesh = Mesh::from_faces(
            mesh.points().to_vec(),
            (0..mesh.n_faces()).map(|f| mesh.face(f).to_vec()).collect(),
            mesh.owner().to_vec(),
            mesh.neighbour().to_vec(),
            mesh.patches().to_vec(),
        )?;
    }
    let q = Quality::of(&mesh);
    let s = q.summary(mesh.n_internal_faces());
    println!(
        "points {}  faces {} ({} internal)  cells {}",
        mesh.n_points(),
        mesh.n_faces(),
        mesh.n_internal_faces(),
        mesh.n_cells()
    );
    for p in mesh.patches() {
        println!("  patch {:<16} {} faces", p.name, p.size);
    }
    println!("volume {:.12} m³", q.volumes.iter().sum::<f64>());
    println!("{s:#?}");
    let rho: Vec<f64> = q.tet.iter().map(|t| t.map_or(f64::NAN, |t| t.rho)).collect();
    write_vtu(
        &PathBuf::from(output),
        &mesh,
        &[],
        &[
            Field::scalar("volume", &q.volumes),
            Field::scalar("aspect_ratio", &q.aspect_ratio),
            Field::scalar("scaled_jacobian", &q.scaled_jacobian),
            Field::scalar("rho", &rho),
        ],
    )?;
    let boundary = PathBuf::from(output).with_extension("boundary.vtu");
    write_boundary_vtu(&boundary, &mesh, &[])?;
    println!("wrote {output} and {}", boundary.display());
    Ok(())
}
