//! Doublet-lattice AICs (build + LU) for 10 reduced frequencies × 3 Mach numbers at 3200 boxes
//! (40 × 80 on the rectangular wing of `dlm_timing.rs`), the steady VLM part built once per Mach.
//!
//! `cargo bench -p collar-aero --bench dlm_sweep [-- NCxNS]`

use collar_aero::Symmetry;
use collar_aero::lattice::dlm::{AicLu, KernelApproximation, aic_with_steady, steady_symmetric};
use collar_aero::{Division, Lattice, Surface};
use std::time::Instant;

fn main() {
    let (nc, ns) = std::env::args()
        .skip(1)
        .find_map(|a| a.split_once('x').and_then(|(c, s)| Some((c.parse().ok()?, s.parse().ok()?))))
        .unwrap_or((40, 80));
    let lattice = Lattice::new(vec![Surface {
        name: "rect".into(),
        root_leading_edge: [0.0, -1.0, 0.0],
        root_chord: 1.0,
        tip_leading_edge: [0.0, 1.0, 0.0],
        tip_chord: 1.0,
        chordwise: Division::Uniform(nc),
        spanwise: Division::Uniform(ns),
    }])
    .unwrap();
    let machs = [0.0, 0.5, 0.8];
    let ks: Vec<f64> = (1..=10).map(|i| 0.1 * i as f64).collect();
    let t = Instant::now();
    for &m in &machs {
        let d0 = steady_symmetric(&lattice, m, Symmetry::None).unwrap();
        for &k in &ks {
            let d = aic_with_steady(&lattice, &d0, m, k, 0.5, KernelApproximation::Quartic, Symmetry::None).unwrap();
            std::hint::black_box(AicLu::new(d).unwrap());
        }
    }
    let s = t.elapsed().as_secs_f64();
    let n = lattice.len();
    let evals = 5.0 * (n * n) as f64 * (machs.len() * ks.len()) as f64;
    println!(
        "{{\"tool\": \"collar\", \"case\": \"10 k x 3 Mach\", \"boxes\": {n}, \"seconds\": {s:.3}, \"kernel_evaluations_per_second\": {:.4e}}}",
        evals / s
    );
}
