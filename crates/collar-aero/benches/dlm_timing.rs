//! Timing of the doublet-lattice AIC (build + LU factorization) on rectangular wings, printed as
//! JSON lines for `bench/dlm_vs_panelaero.sh`, which runs the peer on the same grids.
//!
//! `cargo bench -p collar-aero --bench dlm_timing -- [NC×NS …]`

use collar_aero::lattice::dlm::{AicLu, KernelApproximation, aic};
use collar_aero::{Division, Lattice, Surface};
use std::time::Instant;

fn wing(nc: usize, ns: usize) -> Lattice {
    Lattice::new(vec![Surface {
        name: "rect".into(),
        root_leading_edge: [0.0, -1.0, 0.0],
        root_chord: 1.0,
        tip_leading_edge: [0.0, 1.0, 0.0],
        tip_chord: 1.0,
        chordwise: Division::Uniform(nc),
        spanwise: Division::Uniform(ns),
    }])
    .unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a.contains('x')).collect();
    let grids: Vec<(usize, usize)> = if args.is_empty() {
        vec![(10, 40), (20, 80), (40, 80)]
    } else {
        args.iter()
            .map(|a| {
                let (c, s) = a.split_once('x').expect("grids as NCxNS");
                (c.parse().expect("NC"), s.parse().expect("NS"))
            })
            .collect()
    };
    let repeats: usize = std::env::var("COLLAR_BENCH_REPEATS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    for (nc, ns) in grids {
        let mut best = f64::INFINITY;
        for _ in 0..repeats {
            let t = Instant::now();
            let l = wing(nc, ns);
            let d = aic(&l, 0.5, 0.5, 0.5, KernelApproximation::Quartic).unwrap();
            let lu = AicLu::new(d).unwrap();
            std::hint::black_box(&lu);
            best = best.min(t.elapsed().as_secs_f64());
        }
        let n = nc * ns;
        // Quartic kernel: five kernel evaluations per box pair.
        let kernels = 5.0 * (n * n) as f64;
        println!(
            "{{\"tool\": \"collar\", \"boxes\": {n}, \"nc\": {nc}, \"ns\": {ns}, \"seconds\": {best:.6}, \"kernel_evaluations_per_second\": {:.4e}, \"threads\": {}}}",
            kernels / best,
            rayon::current_num_threads()
        );
    }
}
