//! Mean axes on a free-free stick aircraft (fuselage, wing and tailplane beams with lumped masses).

use collar_structure::GeneralizedModel;
use collar_structure::fe::rigid::{mass_properties, rigid_body_modes};
use collar_structure::fe::{BeamSection, Element, FeModel, Grid, MassKind, Material};
use collar_structure::mean_axes::mean_axes;
use faer::Mat;

const AL: Material = Material { youngs_modulus: 70e9, shear_modulus: 27e9, density: 2800.0 };

fn section(scale: f64) -> BeamSection {
    BeamSection {
        area: 4e-3 * scale,
        iy: 2e-5 * scale,
        iz: 6e-5 * scale,
        torsion: 3e-5 * scale,
        nonstructural_mass: 20.0 * scale,
        shear_factors: None,
    }
}

/// Fuselage along x (0 … 10 m), wing along ±y at x = 4 (semispan 8 m), tailplane at x = 10
/// (semispan 2.5 m), engine masses under the wing.
fn aircraft() -> FeModel {
    let mut grids = Vec::new();
    let mut elements = Vec::new();
    let add = |grids: &mut Vec<Grid>, p: [f64; 3]| {
        grids.push(Grid::new(grids.len() as u32 + 1, p));
        grids.len() - 1
    };
    let fus: Vec<usize> = (0..=10).map(|i| add(&mut grids, [i as f64, 0.0, 0.0])).collect();
    let mut id = 0;
    let mut beam = |elements: &mut Vec<Element>, a: usize, b: usize, s: BeamSection, v: [f64; 3]| {
        id += 1;
        elements.push(Element::Beam {
            id,
            grids: [a, b],
            material: AL,
            section: s,
            orientation: v,
            offsets: [[0.0; 3]; 2],
            mass: MassKind::Consistent,
        });
    };
    for w in fus.windows(2) {
        beam(&mut elements, w[0], w[1], section(2.0), [0.0, 1.0, 0.0]);
    }
    for (root, semispan, n, sc) in [(fus[4], 8.0, 8, 1.0), (fus[10], 2.5, 3, 0.3)] {
        for side in [-1.0, 1.0] {
            let mut prev = root;
            for i in 1..=n {
                let x = grids[root].position[0] + 0.05 * i as f64; // a little sweep
                let g = add(&mut grids, [x, side * semispan * i as f64 / n as f64, 0.0]);
                beam(&mut elements, prev, g, section(sc), [1.0, 0.0, 0.0]);
                prev = g;
            }
        }
    }
    let engines = [11 + 2, 11 + 8 + 2]; // third wing grid on each side
    for (k, g) in engines.iter().enumerate() {
        elements.push(Element::Mass {
            id: 100 + k as u32,
            grid: *g,
            mass: 800.0,
            offset: [0.0; 3],
            inertia: [[50.0, 0.0, 0.0], [0.0, 80.0, 0.0], [0.0, 0.0, 80.0]],
        });
    }
    FeModel { grids, elements, ..Default::default() }
}

fn frequencies(m: &GeneralizedModel) -> Vec<f64> {
    m.vacuum_modes().unwrap().iter().map(|x| x.omega).collect()
}

#[test]
fn mean_axes_decouple_rigid_and_elastic_motion_and_keep_the_free_free_frequencies() {
    let free = aircraft();
    let (direct, _) = free.generalized().unwrap();
    let w_free = frequencies(&direct);
    // Rigid-body modes are numerically zero and span the six rigid motions.
    assert!(w_free[..6].iter().all(|w| *w < 1e-4 * w_free[6]), "{:?}", &w_free[..7]);

    // Attached axes: modes of the aircraft clamped at the wing–fuselage node, plus rigid modes.
    let reference = 4;
    let mut clamped = free.clone();
    clamped.constraints = (0..6).map(|c| (reference, c)).collect();
    let (cm, dofs) = clamped.generalized().unwrap();
    let modes = cm.vacuum_modes().unwrap();
    let n = 6 * free.grids.len();
    let phi_r = rigid_body_modes(&free, free.grids[reference].position);
    let phi = Mat::from_fn(n, n, |i, j| {
        if j < 6 {
            phi_r[(i, j)]
        } else {
            let md = &modes[j - 6];
            dofs.iter().position(|&(g, c)| 6 * g + c == i).map_or(0.0, |k| md.shape[k])
        }
    });
    let a = free.assemble().unwrap();
    let m_att = phi.transpose() * a.mass.to_dense() * &phi;
    let k_att = phi.transpose() * a.stiffness.to_dense() * &phi;
    let sym = |x: &Mat<f64>| Mat::from_fn(n, n, |i, j| 0.5 * (x[(i, j)] + x[(j, i)]));
    let attached = GeneralizedModel::new(vec![], sym(&m_att), Mat::zeros(n, n), sym(&k_att)).unwrap();
    // The attached basis couples rigid and elastic motion through the mass.
    let mrd_att = (0..6)
        .flat_map(|i| (6..n).map(move |j| (i, j)))
        .map(|(i, j)| attached.mass()[(i, j)].abs())
        .fold(0.0, f64::max);
    assert!(mrd_att > 1.0);

    let (mean, _t) = mean_axes(&attached, 6).unwrap();
    let scale = (0..n).map(|i| mean.mass()[(i, i)]).fold(0.0, f64::max);
    let mrd =
        (0..6).flat_map(|i| (6..n).map(move |j| (i, j))).map(|(i, j)| mean.mass()[(i, j)].abs()).fold(0.0, f64::max);
    assert!(mrd < 1e-10 * scale, "M̄_RD = {mrd:e}");
    // The elastic block of the mean-axes model has the free-free elastic frequencies.
    let nd = n - 6;
    let md = Mat::from_fn(nd, nd, |i, j| mean.mass()[(6 + i, 6 + j)]);
    let kd = Mat::from_fn(nd, nd, |i, j| mean.stiffness()[(6 + i, 6 + j)]);
    let elastic = GeneralizedModel::new(vec![], md, Mat::zeros(nd, nd), kd).unwrap();
    let w_mean = frequencies(&elastic);
    for i in 0..10 {
        let (a, b) = (w_mean[i], w_free[6 + i]);
        assert!((a / b - 1.0).abs() < 1e-8, "mode {}: {a} vs {b}", i + 7);
    }
    // And the rigid block is the weight generator's rigid-body mass matrix.
    let mp = mass_properties(&free, free.grids[reference].position).unwrap();
    for i in 0..6 {
        for j in 0..6 {
            assert!((mean.mass()[(i, j)] - mp.rigid_mass[(i, j)]).abs() < 1e-8 * mp.mass, "({i},{j})");
        }
    }
}

/// Inertia relief of the free-free aircraft under a wing-tip force and a fuselage moment: the
/// balanced load leaves no force at the support, the mean-axes deformation does not depend on
/// which grid supports it and carries no rigid momentum (Φ_Rᵀ M u = 0), and about the CG the
/// translational acceleration is the resultant over the mass.
#[test]
fn inertia_relief_is_independent_of_the_support() {
    let model = aircraft();
    let n = 6 * model.grids.len();
    let mut f = Mat::<f64>::zeros(n, 1);
    let tip = 11 + 7; // last grid of the first wing side
    f[(6 * tip + 2, 0)] = 5000.0;
    f[(6 * 3 + 4, 0)] = -2000.0;
    let mp = mass_properties(&model, [0.0; 3]).unwrap();
    let cg = mp.center_of_gravity;
    let a = model.solve_inertia_relief(f.as_ref(), cg, 4).unwrap();
    let b = model.solve_inertia_relief(f.as_ref(), cg, 0).unwrap();
    assert!(a.support_residual < 1e-9 && b.support_residual < 1e-9, "{} {}", a.support_residual, b.support_residual);
    let scale = a.displacements.norm_max();
    assert!(scale > 0.0);
    assert!((&a.displacements - &b.displacements).norm_max() < 1e-9 * scale);
    let g = model.assemble_global().unwrap();
    let phi = rigid_body_modes(&model, cg);
    let momentum = phi.transpose() * collar_structure::fe::assembly::multiply(&g.mass, a.displacements.as_ref());
    let m_scale = mp.mass * scale;
    assert!(momentum.norm_max() < 1e-10 * m_scale, "{:e}", momentum.norm_max() / m_scale);
    assert!((a.rigid_acceleration[(2, 0)] - 5000.0 / mp.mass).abs() < 1e-10 * 5000.0 / mp.mass);
    // A constrained model is refused.
    let mut held = model.clone();
    held.constraints.push((0, 0));
    assert!(held.solve_inertia_relief(f.as_ref(), cg, 4).unwrap_err().to_string().contains("free-free"));
}
