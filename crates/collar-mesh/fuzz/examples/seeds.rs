//! Writes the seed corpora `corpus/{gmsh,su2,openfoam}` from the small test meshes in
//! `../tests/data` (the Gmsh files as they are; SU2 and polyMesh seeds written from them, the
//! polyMesh files joined by NUL bytes as the `openfoam` target splits them).
//!
//! ```text
//! cd crates/collar-mesh/fuzz && cargo run --release --example seeds
//! ```

use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data");
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus");
    for t in ["gmsh", "su2", "openfoam"] {
        std::fs::create_dir_all(corpus.join(t))?;
    }
    let tmp = std::env::temp_dir().join(format!("collar-mesh-fuzz-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&tmp)?;
    let mut msh: Vec<_> = std::fs::read_dir(&data)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "msh"))
        .collect();
    msh.sort();
    for p in msh {
        let bytes = std::fs::read(&p)?;
        if bytes.len() > 16 * 1024 {
            continue;
        }
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        std::fs::write(corpus.join("gmsh").join(&stem), &bytes)?;
        let mesh = collar_mesh::io::parse_gmsh(&bytes, &p)?;
        let su2 = tmp.join(format!("{stem}.su2"));
        collar_mesh::io::write_su2(&su2, &mesh)?;
        std::fs::copy(&su2, corpus.join("su2").join(&stem))?;
        let dir = tmp.join(&stem);
        collar_mesh::io::write_openfoam(&dir, &mesh)?;
        let mut joined = Vec::new();
        for (i, f) in ["points", "faces", "owner", "neighbour", "boundary"].iter().enumerate() {
            if i > 0 {
                joined.push(0);
            }
            joined.extend(std::fs::read(dir.join(f))?);
        }
        std::fs::write(corpus.join("openfoam").join(&stem), joined)?;
        println!("{stem}: {} cells", mesh.n_cells());
    }
    std::fs::remove_dir_all(&tmp)?;
    Ok(())
}
