//! Arbitrary bytes → the SU2 native reader: any input must give a mesh or an error, never a
//! panic, a hang or a huge allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let _ = collar_mesh::io::parse_su2(data, Path::new("fuzz.su2"));
});
