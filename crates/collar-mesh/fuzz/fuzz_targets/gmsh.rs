//! Arbitrary bytes → the Gmsh reader (MSH 2.2 and 4.1, ASCII and binary, auto-detected from
//! `$MeshFormat`): any input must give a mesh or an error, never a panic, a hang or a huge
//! allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let _ = collar_mesh::io::parse_gmsh(data, Path::new("fuzz.msh"));
});
