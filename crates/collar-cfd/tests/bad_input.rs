//! Bad input is refused with an error that says what and where, before any iteration.
mod common;

use collar_cfd::mms::PlanarCells;
use collar_cfd::{BcKind, BcMap, CfdError, Discretization, EulerSolver, FreeStream, RkScheme, TimeStepping};
use collar_mesh::generate::{BoxCells, box_mesh};
use glam::DVec3;

#[test]
fn unphysical_free_stream_is_refused() {
    for (m, g) in [(-0.5, 1.4), (f64::NAN, 1.4), (f64::INFINITY, 1.4), (0.5, 1.0), (0.5, 0.9), (0.5, f64::NAN)] {
        match FreeStream::new(m, 0.0, 0.0, g) {
            Err(CfdError::Input { name, .. }) => assert!(name == "mach" || name == "gamma", "{name}"),
            other => panic!("M = {m}, γ = {g}: {other:?}"),
        }
    }
    assert!(matches!(FreeStream::new(0.5, f64::NAN, 0.0, 1.4), Err(CfdError::Input { name: "alpha", .. })));
    // A free stream edited after construction is checked again by the solver.
    let mesh = common::square(4, PlanarCells::Quads, 0.0);
    let mut fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    fs.mach = -1.0;
    let e = EulerSolver::new(mesh.clone(), fs, &common::far_field_all(&mesh), Discretization::default()).unwrap_err();
    assert!(e.to_string().contains("mach"), "{e}");
    fs.mach = 0.5;
    fs.temperature = f64::NAN;
    assert!(matches!(
        EulerSolver::new(mesh.clone(), fs, &common::far_field_all(&mesh), Discretization::default()),
        Err(CfdError::Input { name: "temperature", .. })
    ));
}

#[test]
fn missing_boundary_condition_names_the_patch() {
    let mesh = common::square(4, PlanarCells::Triangles, 0.0);
    let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    let bcs = BcMap::new()
        .with("xmin", BcKind::FarField)
        .with("xmax", BcKind::FarField)
        .with("ymin", BcKind::SlipWall)
        .with("front", BcKind::Symmetry)
        .with("back", BcKind::Symmetry);
    let e = EulerSolver::new(mesh, fs, &bcs, Discretization::default()).unwrap_err();
    assert!(matches!(&e, CfdError::MissingBoundaryCondition { patch, .. } if patch == "ymax"), "{e:?}");
    assert!(e.to_string().contains("patch `ymax` has no boundary condition"), "{e}");
}

#[test]
fn invalid_boundary_values_are_refused() {
    let mesh = common::square(4, PlanarCells::Quads, 0.0);
    let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    let bcs = common::far_field_all(&mesh).with("xmax", BcKind::SubsonicOutflow { pressure: -1.0 });
    assert!(matches!(
        EulerSolver::new(mesh, fs, &bcs, Discretization::default()),
        Err(CfdError::Input { name: "pressure", .. })
    ));
}

#[test]
fn inverted_cell_is_refused() {
    let mut mesh = box_mesh([2, 2, 2], DVec3::ZERO, DVec3::ONE, BoxCells::Hexahedra).unwrap();
    // Push the centre point past the far corner of the cell [0.5, 1]³: that cell turns inside out.
    let centre = mesh.points().iter().position(|p| (*p - DVec3::splat(0.5)).length() < 1e-12).unwrap();
    mesh.points_mut()[centre] = DVec3::splat(1.4);
    let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    let e = EulerSolver::new(mesh.clone(), fs, &common::far_field_all(&mesh), Discretization::default()).unwrap_err();
    match e {
        CfdError::InvertedCell { volume, .. } => assert!(volume <= 0.0, "{volume}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_physical_state_names_iteration_cell_and_centroid() {
    let mesh = common::square(6, PlanarCells::Quads, 0.0);
    let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    let mut s = EulerSolver::new(mesh.clone(), fs, &common::far_field_all(&mesh), Discretization::default()).unwrap();
    // A negative pressure in cell 7 is caught before the first iteration.
    let mut u = s.state().to_vec();
    u[7][4] = 0.0;
    s.set_state(u).unwrap();
    let e = s.solve(&TimeStepping::default()).unwrap_err();
    let c7 = s.cell_geometry().centroids[7];
    assert!(matches!(e, CfdError::NonPhysical { iteration: 0, cell: 7, centroid, .. } if centroid == c7), "{e:?}");
    assert!(e.to_string().contains("iteration 0 in cell 7"), "{e}");
}

/// A strong pressure pulse with a CFL far beyond stability blows up within a few iterations;
/// with automatic CFL reduction the same run converges.
#[test]
fn cfl_reduction_recovers_from_blow_up() {
    let mesh = common::square(8, PlanarCells::Quads, 0.0);
    let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    let disc = Discretization::default();
    let setup = || {
        let mut s = EulerSolver::new(mesh.clone(), fs, &common::far_field_all(&mesh), disc).unwrap();
        s.set_state_fn(|x| {
            let r2 = (x - DVec3::new(0.5, 0.5, x.z)).length_squared();
            [1.0, 0.5, 0.0, 0.0, 1.0 / 1.4 * (1.0 + 0.5 * (-r2 / 0.02).exp())]
        });
        s
    };
    let mut ts = TimeStepping::new(RkScheme::Jameson5, 40.0, 3000, 1e-6);
    match setup().solve(&ts) {
        Err(CfdError::NonPhysical { iteration, cell, .. }) => {
            eprintln!("blew up at iteration {iteration}, cell {cell}")
        }
        other => panic!("expected a blow-up, got {:?}", other.map(|c| c.iterations)),
    }
    ts.cfl_reduction = Some(0.5);
    let conv = setup().solve(&ts).unwrap();
    eprintln!("with reduction: CFL {} after {} iterations", conv.cfl, conv.iterations);
    assert!(conv.cfl < 40.0 && conv.cfl >= 40.0 * 0.5f64.powi(10));
}

#[test]
fn invalid_time_stepping_is_refused_before_iterating() {
    let mesh = common::square(4, PlanarCells::Quads, 0.0);
    let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
    let mut s = EulerSolver::new(mesh.clone(), fs, &common::far_field_all(&mesh), Discretization::default()).unwrap();
    let mut ts = TimeStepping::default();
    ts.cfl = f64::NAN;
    assert!(matches!(s.solve(&ts), Err(CfdError::Input { name: "cfl", .. })));
}
