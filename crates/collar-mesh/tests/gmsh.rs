//! Gmsh reader on meshes written by Gmsh 4.15 (`data/make_gmsh_meshes.py`), and on corrupted
//! copies of them.

use collar_mesh::geometry::{cell_geometry, face_geometry};
use collar_mesh::io::{parse_gmsh, read_gmsh};
use collar_mesh::{CellShape, Location, Mesh, MeshIoError};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn patch_area(m: &Mesh, name: &str) -> f64 {
    let fg = face_geometry(m);
    let p = m.patch_index(name).unwrap_or_else(|| panic!("no patch {name}"));
    m.patches()[p].faces().map(|f| fg.area_vectors[f].length()).sum()
}

fn volume(m: &Mesh) -> f64 {
    cell_geometry(m).volumes.iter().sum()
}

#[test]
fn the_four_encodings_of_the_tetrahedral_cube_agree() {
    let meshes: Vec<Mesh> =
        ["cube_tet_22_ascii.msh", "cube_tet_22_bin.msh", "cube_tet_41_ascii.msh", "cube_tet_41_bin.msh"]
            .iter()
            .map(|f| read_gmsh(&data(f)).unwrap_or_else(|e| panic!("{e}")))
            .collect();
    let m = &meshes[0];
    m.check().unwrap();
    assert!((0..m.n_cells()).all(|c| m.cell_shape(c) == CellShape::Tetrahedron));
    assert!((volume(m) - 1.0).abs() < 1e-14);
    let names: Vec<&str> = m.patches().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["inlet", "outlet", "walls"]);
    assert!((patch_area(m, "inlet") - 1.0).abs() < 1e-14);
    assert!((patch_area(m, "outlet") - 1.0).abs() < 1e-14);
    assert!((patch_area(m, "walls") - 4.0).abs() < 1e-14);
    for other in &meshes[1..] {
        assert_eq!(other, m);
    }
}

#[test]
fn mixed_layer_and_2d_square() {
    for f in ["layer_mixed_41_ascii.msh", "layer_mixed_41_bin.msh"] {
        let m = read_gmsh(&data(f)).unwrap();
        m.check().unwrap();
        let count = |s| (0..m.n_cells()).filter(|&c| m.cell_shape(c) == s).count();
        assert!(count(CellShape::Hexahedron) > 0 && count(CellShape::Prism) > 0, "{f}");
        assert_eq!(count(CellShape::Hexahedron) + count(CellShape::Prism), m.n_cells());
        assert!((volume(&m) - 1.0).abs() < 1e-14);
        assert!((patch_area(&m, "bottom") - 2.0).abs() < 1e-14);
        assert!((patch_area(&m, "top") - 2.0).abs() < 1e-14);
        assert!((patch_area(&m, "sides") - 3.0).abs() < 1e-14);
    }
    let a = read_gmsh(&data("square_2d_22.msh")).unwrap();
    let b = read_gmsh(&data("square_2d_41.msh")).unwrap();
    assert_eq!(a, b);
    a.check().unwrap();
    assert!((volume(&a) - 2.0).abs() < 1e-14, "unit thickness");
    for (name, area) in [("left", 1.0), ("right", 1.0), ("sides", 4.0), ("front", 2.0), ("back", 2.0)] {
        assert!((patch_area(&a, name) - area).abs() < 1e-14, "{name}");
    }
}

fn text(name: &str) -> String {
    std::fs::read_to_string(data(name)).unwrap()
}

fn parse_err(bytes: &[u8]) -> MeshIoError {
    parse_gmsh(bytes, Path::new("corrupt.msh")).unwrap_err()
}

#[test]
fn corrupted_headers_and_indices_are_located() {
    let good = text("cube_tet_41_ascii.msh");
    // A node count far beyond the file size.
    let lines: Vec<&str> = good.lines().collect();
    let nodes_line = lines.iter().position(|l| *l == "$Nodes").unwrap() + 1;
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let fields: Vec<&str> = lines[nodes_line].split(' ').collect();
    bad[nodes_line] = format!("{} 999999999999 {} {}", fields[0], fields[2], fields[3]);
    let e = parse_err(bad.join("\n").as_bytes());
    let msg = e.to_string();
    assert!(matches!(e, MeshIoError::Parse { at: Location::Line(l), .. } if l == nodes_line + 1), "{msg}");
    assert!(msg.contains("999999999999 nodes announced"), "{msg}");
    // An element referring to a node that does not exist.
    let el = lines.iter().position(|l| *l == "$Elements").unwrap() + 3;
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let mut f: Vec<String> = bad[el].split_whitespace().map(String::from).collect();
    f[1] = "4242".into();
    bad[el] = f.join(" ");
    let msg = parse_err(bad.join("\n").as_bytes()).to_string();
    assert!(msg.starts_with(&format!("corrupt.msh:line {}:", el + 1)), "{msg}");
    assert!(msg.contains("refers to node 4242"), "{msg}");
    // Unknown version, missing sections, garbage.
    let msg = parse_err(good.replacen("4.1 0 8", "3.0 0 8", 1).as_bytes()).to_string();
    assert!(msg.contains("unsupported: MSH version 3.0"), "{msg}");
    assert!(parse_err(b"hello").to_string().contains("expected a section header"));
    assert!(parse_err(b"").to_string().contains("no $MeshFormat"));
    let msg = parse_err(good.replacen("$EndNodes", "$EndNodez", 1).as_bytes()).to_string();
    assert!(msg.contains("expected `$EndNodes`, found `$EndNodez`"), "{msg}");
}

#[test]
fn truncated_and_corrupted_binary_data_are_located() {
    let good = std::fs::read(data("cube_tet_41_bin.msh")).unwrap();
    let cut = &good[..good.len() / 2];
    let e = parse_err(cut);
    assert!(matches!(e, MeshIoError::Parse { at: Location::Byte(_), .. }), "{e}");
    // Node-count field of the binary $Nodes header: 8 bytes after the block count.
    let at = good.windows(7).position(|w| w == b"$Nodes\n").unwrap() + 7 + 8;
    let mut bad = good.clone();
    bad[at..at + 8].copy_from_slice(&u64::MAX.to_le_bytes());
    let msg = parse_err(&bad).to_string();
    assert!(msg.contains(&format!("byte {at}")) && msg.contains("announced"), "{msg}");
}

/// Random byte corruption must give errors, never a panic or a runaway allocation.
#[test]
fn random_corruption_never_panics() {
    let files = ["cube_tet_22_ascii.msh", "cube_tet_22_bin.msh", "cube_tet_41_ascii.msh", "cube_tet_41_bin.msh"];
    let mut s: u64 = 12345;
    let mut next = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 33) as usize
    };
    for f in files {
        let good = std::fs::read(data(f)).unwrap();
        for _ in 0..150 {
            let mut bad = good.clone();
            for _ in 0..1 + next() % 4 {
                let i = next() % bad.len();
                bad[i] = match next() % 4 {
                    0 => b'9',
                    1 => b' ',
                    2 => 0xff,
                    _ => (next() % 256) as u8,
                };
            }
            if next() % 5 == 0 {
                bad.truncate(next() % bad.len());
            }
            let _ = parse_gmsh(&bad, Path::new(f));
        }
    }
}
