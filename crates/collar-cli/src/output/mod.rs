//! Results: `summary.json`, `vg.csv`, `vg.svg`; every file written atomically (temp + rename).

pub mod ase;
pub mod modes_svg;
pub mod plot;
pub mod rfa;
pub mod summary;
pub mod vg;

use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Spanwise load of lifting pressures on a lattice: per strip (surface index, centre y and z of
/// its load points in m, and c·c_l = Σ Δc_p A / strip width in m).
pub fn spanload(lattice: &collar_aero::Lattice, cp: &[f64]) -> Vec<(usize, f64, f64, f64)> {
    let nstrips = lattice.boxes.iter().map(|b| b.strip + 1).max().unwrap_or(0);
    let mut acc = vec![(0usize, 0.0, 0.0, 0.0, 0.0, 0usize); nstrips];
    for (b, c) in lattice.boxes.iter().zip(cp) {
        let e = b.corners[3] - b.corners[0];
        let a = &mut acc[b.strip];
        a.0 = b.surface;
        a.1 += b.load_point.y;
        a.2 += b.load_point.z;
        a.3 += c * b.area;
        a.4 = (e.y * e.y + e.z * e.z).sqrt();
        a.5 += 1;
    }
    acc.iter().filter(|a| a.5 > 0 && a.4 > 0.0).map(|a| (a.0, a.1 / a.5 as f64, a.2 / a.5 as f64, a.3 / a.4)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
