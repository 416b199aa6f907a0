//! Read → write → read round trips through SU2, OpenFOAM polyMesh and VTU, and the readers'
//! error reports on corrupted SU2 and polyMesh files.

use collar_mesh::generate::{BoxCells, box_mesh};
use collar_mesh::geometry::{cell_geometry, face_geometry};
use collar_mesh::io::vtu::{boundary_vtu_bytes, vtu_bytes};
use collar_mesh::io::{
    Field, PolyMeshFiles, parse_openfoam, parse_su2, read_gmsh, read_mesh, read_openfoam, write_openfoam, write_su2,
    write_vtu,
};
use collar_mesh::{CellShape, Location, Mesh, MeshIoError};
use glam::DVec3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// Same points, patches and per-cell volumes and centroids (for meshes whose cell shapes differ
/// in representation, e.g. standard cells read back as polyhedra).
fn assert_same_geometry(a: &Mesh, b: &Mesh) {
    assert_eq!(a.points(), b.points());
    assert_eq!(a.patches(), b.patches());
    assert_eq!((a.n_faces(), a.n_internal_faces(), a.n_cells()), (b.n_faces(), b.n_internal_faces(), b.n_cells()));
    let (ga, gb) = (cell_geometry(a), cell_geometry(b));
    for c in 0..a.n_cells() {
        assert!((ga.volumes[c] - gb.volumes[c]).abs() <= 1e-15 * ga.volumes[c].abs().max(1.0));
        assert!((ga.centroids[c] - gb.centroids[c]).length() < 1e-14);
    }
    assert_eq!(face_geometry(a), face_geometry(b));
}

#[test]
fn su2_round_trip_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    for mesh in [
        read_gmsh(&data("layer_mixed_41_ascii.msh")).unwrap(),
        read_gmsh(&data("cube_tet_41_bin.msh")).unwrap(),
        box_mesh([3, 2, 2], DVec3::ZERO, DVec3::new(0.1, 0.2, 0.3), BoxCells::Mixed).unwrap(),
    ] {
        let path = dir.path().join("m.su2");
        write_su2(&path, &mesh).unwrap();
        let back = read_mesh(&path).unwrap();
        assert_eq!(back, mesh);
    }
}

#[test]
fn openfoam_round_trip_keeps_the_geometry_and_is_idempotent() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = box_mesh([3, 2, 2], DVec3::ZERO, DVec3::new(1.0, 0.7, 0.3), BoxCells::Mixed).unwrap();
    let a = dir.path().join("a/constant/polyMesh");
    write_openfoam(&a, &mesh).unwrap();
    let back = read_mesh(&dir.path().join("a")).unwrap();
    assert!((0..back.n_cells()).all(|c| back.cell_shape(c) == CellShape::Polyhedron));
    assert_same_geometry(&mesh, &back);
    let b = dir.path().join("b");
    write_openfoam(&b, &back).unwrap();
    assert_eq!(read_openfoam(&b).unwrap(), back);
    for f in ["points", "faces", "owner", "neighbour", "boundary"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f}");
    }
}

/// A minimal reader of the raw appended arrays of our .vtu output: name → bytes.
fn vtu_arrays(bytes: &[u8]) -> HashMap<String, Vec<u8>> {
    let split = bytes.windows(4).position(|w| w == b"   _").unwrap() + 4;
    let xml = std::str::from_utf8(&bytes[..split]).unwrap();
    let app = &bytes[split..];
    let mut out = HashMap::new();
    for tag in xml.split("<DataArray").skip(1) {
        let attr = |k: &str| tag.split(&format!("{k}=\"")).nth(1).map(|r| r.split('"').next().unwrap().to_string());
        if let (Some(name), Some(off)) = (attr("Name"), attr("offset")) {
            let off: usize = off.parse().unwrap();
            let n = u64::from_le_bytes(app[off..off + 8].try_into().unwrap()) as usize;
            out.insert(name, app[off + 8..off + 8 + n].to_vec());
        }
    }
    out
}

fn as_f64(b: &[u8]) -> Vec<f64> {
    b.chunks(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
}

fn as_i64(b: &[u8]) -> Vec<i64> {
    b.chunks(8).map(|c| i64::from_le_bytes(c.try_into().unwrap())).collect()
}

#[test]
fn vtu_arrays_hold_the_mesh_and_fields() {
    let mesh = read_gmsh(&data("layer_mixed_41_bin.msh")).unwrap();
    let vol = cell_geometry(&mesh).volumes;
    let disp: Vec<DVec3> = mesh.points().iter().map(|p| *p * 2.0).collect();
    let bytes = vtu_bytes(&mesh, &[Field::vector("displacement", &disp)], &[Field::scalar("volume", &vol)]);
    let a = vtu_arrays(&bytes);
    let pts = as_f64(&a["Points"]);
    assert_eq!(pts.len(), 3 * mesh.n_points());
    assert_eq!(pts[3..6], mesh.points()[1].to_array());
    assert_eq!(as_f64(&a["volume"]), vol);
    assert_eq!(as_f64(&a["displacement"])[3..6], disp[1].to_array());
    let conn = as_i64(&a["connectivity"]);
    let offsets = as_i64(&a["offsets"]);
    let c = mesh.n_cells() - 1;
    let start = offsets[c - 1] as usize;
    let last: Vec<usize> = conn[start..offsets[c] as usize].iter().map(|&v| v as usize).collect();
    assert_eq!(last, mesh.cell_vertices(c));
    let types = &a["types"];
    assert!(types.iter().all(|&t| t == 12 || t == 13) && !a.contains_key("faces"));
    // Polyhedra: face streams with outward faces.
    let poly = Mesh::from_faces(
        mesh.points().to_vec(),
        (0..mesh.n_faces()).map(|f| mesh.face(f).to_vec()).collect(),
        mesh.owner().to_vec(),
        mesh.neighbour().to_vec(),
        mesh.patches().to_vec(),
    )
    .unwrap();
    let a = vtu_arrays(&vtu_bytes(&poly, &[], &[]));
    assert!(a["types"].iter().all(|&t| t == 42));
    let faces = as_i64(&a["faces"]);
    let fo = as_i64(&a["faceoffsets"]);
    assert_eq!(fo.len(), poly.n_cells());
    assert_eq!(faces[0] as usize, poly.cell_faces(0).len());
    assert_eq!(*fo.last().unwrap() as usize, faces.len());
    // Boundary file: patch ids and names.
    let b = boundary_vtu_bytes(&mesh, &[]);
    let xml = String::from_utf8_lossy(&b[..200.min(b.len()) + 600]);
    assert!(xml.contains("Name=\"patch:bottom\"") && xml.contains("Name=\"patch:sides\""), "{xml}");
    let ids = as_f64(&vtu_arrays(&b)["patch"]);
    assert_eq!(ids.len(), mesh.n_faces() - mesh.n_internal_faces());
    let dir = tempfile::tempdir().unwrap();
    let e = write_vtu(&dir.path().join("x.vtu"), &mesh, &[], &[Field::scalar("short", &vol[1..])]).unwrap_err();
    assert!(e.to_string().contains("cell field `short`"), "{e}");
}

const SQUARE_2D: &str = "% a unit square: two triangles
NDIME= 2
NELEM= 2
5 0 1 2 0
5 0 2 3 1
NPOIN= 4
0 0 0
1 0 1
1 1 2
0 1 3
NMARK= 2
MARKER_TAG= wall
MARKER_ELEMS= 1
3 0 1
MARKER_TAG= far
MARKER_ELEMS= 3
3 1 2
3 2 3
3 3 0
";

fn su2_err(text: &str) -> MeshIoError {
    parse_su2(text.as_bytes(), Path::new("bad.su2")).unwrap_err()
}

#[test]
fn su2_2d_and_su2_errors() {
    let m = parse_su2(SQUARE_2D.as_bytes(), Path::new("square.su2")).unwrap();
    m.check().unwrap();
    assert_eq!(m.n_cells(), 2);
    let names: Vec<&str> = m.patches().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["wall", "far", "back", "front"]);
    assert!((cell_geometry(&m).volumes.iter().sum::<f64>() - 1.0).abs() < 1e-15);

    let e = su2_err(&SQUARE_2D.replace("5 0 2 3 1", "5 0 2 7 1"));
    assert!(matches!(e, MeshIoError::Parse { at: Location::Line(5), .. }), "{e}");
    assert!(e.to_string().contains("vertex index 7 out of range (NPOIN= 4)"), "{e}");
    let e = su2_err(&SQUARE_2D.replace("NELEM= 2", "NELEM= 2000000000"));
    assert!(e.to_string().starts_with("bad.su2:line 3: NELEM= 2000000000 but only"), "{e}");
    let e = su2_err(&SQUARE_2D.replace("5 0 1 2 0", "7 0 1 2 0"));
    assert!(e.to_string().contains("line 4: unknown element type 7"), "{e}");
    let e = su2_err(&SQUARE_2D.replace("1 1 2", "1 x 2"));
    assert!(e.to_string().contains("line 9: expected a coordinate, found `x`"), "{e}");
    let e = su2_err(&SQUARE_2D.replace("MARKER_ELEMS= 3", "MARKER_ELEMS= 30"));
    assert!(e.to_string().contains("MARKER_ELEMS= 30 but only"), "{e}");
    let e = su2_err(&SQUARE_2D.replace("3 0 1\n", "3 0 1 2 4\n"));
    assert!(e.to_string().contains("line 14: element type 3 needs 2 vertex indices"), "{e}");
    assert!(su2_err("NPOIN= 1\n0 0 0\n").to_string().contains("NPOIN before NDIME"));
}

/// Writes a polyMesh of a small box and returns its folder.
fn foam_dir(dir: &Path) -> PathBuf {
    let mesh = box_mesh([2, 2, 1], DVec3::ZERO, DVec3::ONE, BoxCells::Hexahedra).unwrap();
    let d = dir.join("polyMesh");
    write_openfoam(&d, &mesh).unwrap();
    d
}

fn edit(path: &Path, from: &str, to: &str) {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(s.contains(from), "{from}");
    std::fs::write(path, s.replacen(from, to, 1)).unwrap();
}

#[test]
fn openfoam_parses_in_memory_files_like_the_folder_reader() {
    let tmp = tempfile::tempdir().unwrap();
    let d = foam_dir(tmp.path());
    let read = |f: &str| std::fs::read(d.join(f)).unwrap();
    let (points, faces, owner, neighbour, boundary) =
        (read("points"), read("faces"), read("owner"), read("neighbour"), read("boundary"));
    let files =
        PolyMeshFiles { points: &points, faces: &faces, owner: &owner, neighbour: &neighbour, boundary: &boundary };
    assert_eq!(parse_openfoam(&files, Path::new("mem")).unwrap(), read_openfoam(&d).unwrap());
    let e = parse_openfoam(&PolyMeshFiles { owner: b"3 (0 1", ..files }, Path::new("mem")).unwrap_err().to_string();
    assert!(e.contains("owner:line 1"), "{e}");
}

#[test]
fn openfoam_errors_name_file_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let d = foam_dir(tmp.path());
    // OpenFOAM's own syntax variants: comments, uncounted and uniform lists.
    edit(&d.join("owner"), "// written by collar-mesh", "/* a\nblock comment */ // and a line comment");
    let m = read_openfoam(&d).unwrap();
    assert_eq!(m.n_cells(), 4);

    // faceCompactList (offsets, then vertices) and an uncounted neighbour list.
    let reference = read_openfoam(&d).unwrap();
    let faces: Vec<Vec<usize>> = (0..reference.n_faces()).map(|f| reference.face(f).to_vec()).collect();
    let mut offsets = vec![0];
    for f in &faces {
        offsets.push(offsets.last().unwrap() + f.len());
    }
    let list =
        |v: &[usize]| format!("{}\n({})\n", v.len(), v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" "));
    let compact = format!(
        "FoamFile {{ version 2.0; format ascii; class faceCompactList; object faces; }}\n{}{}",
        list(&offsets),
        list(&faces.concat())
    );
    std::fs::write(d.join("faces"), compact).unwrap();
    let nb: Vec<String> = reference.neighbour().iter().map(|x| x.to_string()).collect();
    std::fs::write(d.join("neighbour"), format!("FoamFile {{ class labelList; }}\n(\n{}\n)\n", nb.join("\n"))).unwrap();
    assert_eq!(read_openfoam(&d).unwrap(), reference);

    let d = foam_dir(&tmp.path().join("1"));
    edit(&d.join("points"), "18\n(", "18000000000\n(");
    let e = read_openfoam(&d).unwrap_err().to_string();
    assert!(e.contains("points:line 11: a list of 18000000000 points announced"), "{e}");

    let d = foam_dir(&tmp.path().join("2"));
    edit(&d.join("faces"), "4(0 3 4 1)", "4(0 3 4 99)");
    let e = read_openfoam(&d).unwrap_err().to_string();
    assert!(e.contains("invalid mesh") && e.contains("point index 99 is out of range"), "{e}");

    let d = foam_dir(&tmp.path().join("3"));
    edit(&d.join("faces"), "4(0 3 4 1)", "4(0 3 4 x)");
    let line = 1 + std::fs::read_to_string(d.join("faces")).unwrap().lines().position(|l| l == "4(0 3 4 x)").unwrap();
    let e = read_openfoam(&d).unwrap_err();
    assert!(
        matches!(&e, MeshIoError::Parse { at: Location::Line(l), path, .. } if *l == line && path.ends_with("faces")),
        "{e}"
    );

    let d = foam_dir(&tmp.path().join("4"));
    edit(&d.join("boundary"), "startFace       8;", "startFace       9;");
    let e = read_openfoam(&d).unwrap_err().to_string();
    assert!(e.contains("starts at face 9"), "{e}");

    let d = foam_dir(&tmp.path().join("5"));
    edit(&d.join("faces"), "4(0 3 4 1)", "4(1 4 3 0)");
    let e = read_openfoam(&d).unwrap_err().to_string();
    assert!(e.contains("not closed or its faces are not oriented consistently"), "{e}");

    let d = foam_dir(&tmp.path().join("6"));
    edit(&d.join("owner"), "format      ascii;", "format      binary;");
    assert!(read_openfoam(&d).unwrap_err().to_string().contains("unsupported: `format binary`"));
    let d = foam_dir(&tmp.path().join("7"));
    std::fs::remove_file(d.join("neighbour")).unwrap();
    let e = read_openfoam(&d).unwrap_err();
    assert!(matches!(&e, MeshIoError::Io { path, .. } if path.ends_with("neighbour")), "{e}");
}

fn lcg(seed: u64) -> impl FnMut() -> usize {
    let mut s = seed;
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 33) as usize
    }
}

fn corrupt(good: &[u8], next: &mut impl FnMut() -> usize) -> Vec<u8> {
    let mut bad = good.to_vec();
    for _ in 0..1 + next() % 4 {
        let i = next() % bad.len();
        bad[i] = b"9 (){};-x\n\xff0"[next() % 12];
    }
    if next().is_multiple_of(6) {
        bad.truncate(next() % bad.len());
    }
    bad
}

/// Random corruption of SU2 and polyMesh files gives errors, never a panic or a runaway
/// allocation.
#[test]
fn random_corruption_of_su2_and_polymesh_never_panics() {
    let tmp = tempfile::tempdir().unwrap();
    let mesh = box_mesh([2, 2, 1], DVec3::ZERO, DVec3::ONE, BoxCells::Mixed).unwrap();
    let su2 = tmp.path().join("m.su2");
    write_su2(&su2, &mesh).unwrap();
    let good = std::fs::read(&su2).unwrap();
    let mut next = lcg(99);
    for _ in 0..300 {
        let _ = parse_su2(&corrupt(&good, &mut next), Path::new("m.su2"));
    }
    let d = foam_dir(&tmp.path().join("foam"));
    let files = ["points", "faces", "owner", "neighbour", "boundary"];
    let originals: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(d.join(f)).unwrap()).collect();
    let mut ok = 0;
    for k in 0..200 {
        let i = k % files.len();
        std::fs::write(d.join(files[i]), corrupt(&originals[i], &mut next)).unwrap();
        ok += usize::from(read_openfoam(&d).is_ok());
        std::fs::write(d.join(files[i]), &originals[i]).unwrap();
    }
    assert!(ok < 200);
    // A uniform list cannot claim more entries than there are faces.
    edit(&d.join("owner"), "20\n(", "20000000000000{0} //");
    let e = read_openfoam(&d).unwrap_err().to_string();
    assert!(e.contains("a uniform list of 20000000000000 labels where at most 20 can be"), "{e}");
}
