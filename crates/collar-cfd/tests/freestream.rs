//! Free-stream preservation: a uniform flow is an exact discrete steady state on irregular
//! meshes for every flux, order, gradient and limiter; the residual is deterministic.
mod common;

use collar_cfd::flux::{AusmUp, Jst, Roe};
use collar_cfd::mms::PlanarCells;
use collar_cfd::{Discretization, EulerSolver, FluxScheme, FreeStream, GradientMethod, Limiter, Order};
use collar_mesh::Mesh;
use collar_mesh::generate::BoxCells;

fn max_residual(mesh: &Mesh, disc: Discretization) -> f64 {
    let fs = FreeStream::new(0.7, 0.05, 0.0, 1.4).unwrap();
    let fs = if mesh.patch_index("front").is_some() { fs } else { FreeStream::new(0.7, 0.05, 0.1, 1.4).unwrap() };
    let mut s = EulerSolver::new(mesh.clone(), fs, &common::far_field_all(mesh), disc).unwrap();
    let u = s.state().to_vec();
    let r = s.residual(&u);
    // Residual per unit volume, so the bound does not depend on the cell size.
    let v = &s.cell_geometry().volumes;
    r.iter().zip(v).map(|(r, v)| r.iter().map(|x| (x / v).abs()).fold(0.0, f64::max)).fold(0.0, f64::max)
}

fn discretizations() -> Vec<Discretization> {
    let mut out = Vec::new();
    for flux in
        [FluxScheme::Roe(Roe::default()), FluxScheme::AusmUp(AusmUp::with_mach(0.7)), FluxScheme::Jst(Jst::default())]
    {
        for order in [Order::First, Order::Second] {
            for gradient in [GradientMethod::LeastSquares, GradientMethod::GreenGauss] {
                for limiter in [Limiter::None, Limiter::BarthJespersen, Limiter::Venkatakrishnan { k: 1.0 }] {
                    out.push(Discretization::new(flux, order, gradient, limiter));
                }
            }
        }
    }
    out
}

#[test]
fn free_stream_preserved_on_irregular_2d_and_3d_meshes() {
    let meshes = [
        ("triangles", common::random_square(10, PlanarCells::Triangles, 0.3, 11)),
        ("quads", common::random_square(10, PlanarCells::Quads, 0.3, 12)),
        ("tets", common::random_cube(4, BoxCells::Tetrahedra, 0.2, 13)),
        ("mixed", common::random_cube(4, BoxCells::Mixed, 0.2, 14)),
    ];
    let mut worst = 0.0f64;
    for (name, m) in &meshes {
        for d in discretizations() {
            let r = max_residual(m, d);
            assert!(r < 1e-12, "{name} {d:?}: {r:e}");
            worst = worst.max(r);
        }
    }
    eprintln!("free stream: worst |R|/V = {worst:e}");
}

#[test]
fn residual_is_bitwise_independent_of_thread_count() {
    let m = common::random_cube(4, BoxCells::Tetrahedra, 0.2, 5);
    let fs = FreeStream::new(0.5, 0.1, 0.0, 1.4).unwrap();
    let exact = collar_cfd::mms::manufactured_state(1.4, true);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut s = EulerSolver::new(m.clone(), fs, &common::far_field_all(&m), Discretization::default()).unwrap();
            s.set_state_fn(exact);
            let u = s.state().to_vec();
            s.residual(&u)
        })
    };
    assert_eq!(run(1), run(3));
}
