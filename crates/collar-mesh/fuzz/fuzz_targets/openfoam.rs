//! Arbitrary bytes → the OpenFOAM polyMesh reader. The input is split on NUL bytes into the
//! `points`, `faces`, `owner`, `neighbour` and `boundary` files (missing parts are empty, extra
//! NULs stay in `boundary`): any input must give a mesh or an error, never a panic, a hang or a
//! huge allocation.
#![no_main]

use collar_mesh::io::{PolyMeshFiles, parse_openfoam};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let mut parts = data.splitn(5, |&b| b == 0);
    let mut next = || parts.next().unwrap_or(&[]);
    let (points, faces, owner, neighbour, boundary) = (next(), next(), next(), next(), next());
    let files = PolyMeshFiles { points, faces, owner, neighbour, boundary };
    let _ = parse_openfoam(&files, Path::new("fuzz/polyMesh"));
});
