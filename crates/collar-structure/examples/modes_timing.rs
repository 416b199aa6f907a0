//! Phase timings of a modal analysis: `cargo run --release -p collar-structure --example modes_timing -- MODEL.json N`.
use collar_structure::fe::eigen::{ModeOptions, lowest_modes};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20);
    let t = Instant::now();
    let f = collar_structure::fe::file::read(std::path::Path::new(&args[1])).unwrap();
    println!("read      {:8.3} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let g = f.model.assemble_global().unwrap();
    println!("global    {:8.3} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let a = f.model.assemble().unwrap();
    println!("assemble  {:8.3} s ({} free DOFs)", t.elapsed().as_secs_f64(), a.dofs.len());
    let t = Instant::now();
    let m = lowest_modes(&a.stiffness, &a.mass, &ModeOptions::new(n)).unwrap();
    println!("modes     {:8.3} s ({} solves)", t.elapsed().as_secs_f64(), m.solves);
    drop(g);
}
