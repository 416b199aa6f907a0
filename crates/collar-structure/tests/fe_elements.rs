//! Element-level and model-level checks of the finite-element solver: offsets and rigid links,
//! concentrated masses, rods, springs and dampers, grid frames, statics with reactions, and the
//! errors for bad models.

use collar_structure::StructureError;
use collar_structure::fe::eigen::{ModeOptions, lowest_modes};
use collar_structure::fe::{
    BeamSection, Components, Element, FeModel, Grid, MassKind, Material, RigidLink, rigid::rigid_body_modes,
};
use faer::Mat;
use std::f64::consts::PI;

const AL: Material = Material { youngs_modulus: 70e9, shear_modulus: 26e9, density: 2700.0 };
const SEC: BeamSection =
    BeamSection { area: 1e-3, iy: 2e-7, iz: 5e-7, torsion: 3e-7, nonstructural_mass: 0.4, shear_factors: None };

fn beam(id: u32, a: usize, b: usize, offsets: [[f64; 3]; 2]) -> Element {
    Element::Beam {
        id,
        grids: [a, b],
        material: AL,
        section: SEC,
        orientation: [0.3, 1.0, 0.2],
        offsets,
        mass: MassKind::Consistent,
    }
}

fn max_rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let scale = a.norm_max().max(b.norm_max());
    (a - b).norm_max() / scale
}

/// A beam with end offsets equals the same beam between offset grids joined to the original grids
/// by rigid bodies: identical reduced stiffness and mass.
#[test]
fn beam_offsets_equal_rigid_links_to_offset_grids() {
    let (pa, pb) = ([0.0, 0.0, 0.0], [1.5, 0.4, 0.1]);
    let (wa, wb) = ([0.05, -0.1, 0.2], [-0.03, 0.12, 0.15]);
    let offset = FeModel {
        grids: vec![Grid::new(1, pa), Grid::new(2, pb)],
        elements: vec![beam(1, 0, 1, [wa, wb])],
        ..Default::default()
    };
    let add = |p: [f64; 3], w: [f64; 3]| [p[0] + w[0], p[1] + w[1], p[2] + w[2]];
    let linked = FeModel {
        grids: vec![Grid::new(1, pa), Grid::new(2, pb), Grid::new(3, add(pa, wa)), Grid::new(4, add(pb, wb))],
        elements: vec![beam(1, 2, 3, [[0.0; 3]; 2])],
        links: vec![
            RigidLink::Body { id: 1, independent: 0, dependent: vec![2], components: Components::ALL },
            RigidLink::Body { id: 2, independent: 1, dependent: vec![3], components: Components::ALL },
        ],
        ..Default::default()
    };
    let (a, b) = (offset.assemble().unwrap(), linked.assemble().unwrap());
    assert_eq!(a.dofs, b.dofs);
    assert!(max_rel_diff(&a.stiffness.to_dense(), &b.stiffness.to_dense()) < 1e-12);
    assert!(max_rel_diff(&a.mass.to_dense(), &b.mass.to_dense()) < 1e-12);
}

/// A rigid body carrying a mass at a grid off the independent grid gives the same mass matrix as
/// the concentrated mass with that offset (CONM2-style), inertia tensor included.
#[test]
fn rigid_link_with_offset_mass_equals_offset_concentrated_mass() {
    let x = [0.3, -0.2, 0.5];
    let inertia = [[2.0, 0.1, -0.2], [0.1, 3.0, 0.3], [-0.2, 0.3, 4.0]];
    let springs = |n: usize| -> Vec<Element> {
        (0..6)
            .map(|c| Element::Spring { id: 10 + c as u32, a: (0, c), b: None, stiffness: 1e6 * (n + c + 1) as f64 })
            .collect()
    };
    let mut direct = FeModel { grids: vec![Grid::new(1, [1.0, 2.0, 3.0])], elements: springs(1), ..Default::default() };
    direct.elements.push(Element::Mass { id: 1, grid: 0, mass: 12.0, offset: x, inertia });
    let mut linked = FeModel {
        grids: vec![Grid::new(1, [1.0, 2.0, 3.0]), Grid::new(2, [1.3, 1.8, 3.5])],
        elements: springs(1),
        links: vec![RigidLink::Body { id: 5, independent: 0, dependent: vec![1], components: Components::ALL }],
        ..Default::default()
    };
    linked.elements.push(Element::Mass { id: 1, grid: 1, mass: 12.0, offset: [0.0; 3], inertia });
    let (a, b) = (direct.assemble().unwrap(), linked.assemble().unwrap());
    assert_eq!(a.dofs, b.dofs);
    let (ma, mb) = (a.mass.to_dense(), b.mass.to_dense());
    assert!(max_rel_diff(&ma, &mb) < 1e-14, "{ma:?} vs {mb:?}");
    // The parallel-axis term: I_xx at the grid = I_xx + m (y² + z²).
    assert!((ma[(3, 3)] - (2.0 + 12.0 * (0.04 + 0.25))).abs() < 1e-12);
    assert!((ma[(3, 4)] - (0.1 - 12.0 * 0.3 * -0.2)).abs() < 1e-12);
}

/// The interpolation element reproduces rigid motions exactly, spreads a reference load without
/// changing its resultant, and rejects collinear independent grids.
#[test]
fn interpolation_element_is_exact_for_rigid_motion_and_conserves_loads() {
    let pts = [[0.0, 0.0, 0.0], [1.0, 0.1, 0.0], [0.9, 1.2, 0.1], [-0.1, 0.8, -0.05]];
    let mut grids: Vec<Grid> = pts.iter().enumerate().map(|(i, p)| Grid::new(i as u32 + 1, *p)).collect();
    grids.push(Grid::new(9, [0.4, 0.5, 0.3]));
    let weights = [1.0, 2.0, 0.5, 1.5];
    let link = RigidLink::Interpolation {
        id: 7,
        reference: 4,
        components: Components::ALL,
        independent: (0..4).map(|g| (g, weights[g], Components::TRANSLATIONS)).collect(),
    };
    let springs: Vec<Element> = (0..4)
        .flat_map(|g| (0..6).map(move |c| (g, c)))
        .map(|(g, c)| Element::Spring { id: (10 * g + c) as u32, a: (g, c), b: None, stiffness: 1e5 })
        .collect();
    let model = FeModel { grids, elements: springs, links: vec![link.clone()], ..Default::default() };
    let red = model.reduction(&[]).unwrap();
    // A rigid motion of the independent grids moves the reference rigidly.
    let rigid = rigid_body_modes(&model, [0.2, -0.3, 0.1]);
    let free: Vec<usize> = red.free_dofs().to_vec();
    let uf = Mat::from_fn(free.len(), 6, |i, j| rigid[(free[i], j)]);
    let ug = red.expand(uf.as_ref());
    let err = (&ug - &rigid).norm_max() / rigid.norm_max();
    assert!(err < 1e-13, "rigid motion error {err:e}");
    // A load at the reference goes to the independent grids with the same force and moment.
    let mut f = Mat::<f64>::zeros(30, 1);
    let load = [10.0, -4.0, 7.0, 1.5, -2.0, 0.7];
    for c in 0..6 {
        f[(24 + c, 0)] = load[c];
    }
    let ff = red.restrict(f.as_ref());
    let back = Mat::from_fn(30, 1, |i, _| free.iter().position(|&d| d == i).map_or(0.0, |k| ff[(k, 0)]));
    // Resultant about the origin of both load sets: Φ_Rᵀ f.
    let rigid0 = rigid_body_modes(&model, [0.0; 3]);
    let (r_ref, r_spread) = (rigid0.transpose() * &f, rigid0.transpose() * &back);
    assert!((&r_ref - &r_spread).norm_max() < 1e-12 * r_ref.norm_max());
    // Collinear independent grids with translations only cannot fix the rotation about their line.
    let line = FeModel {
        grids: vec![
            Grid::new(1, [0.0, 0.0, 0.0]),
            Grid::new(2, [1.0, 0.0, 0.0]),
            Grid::new(3, [2.0, 0.0, 0.0]),
            Grid::new(4, [1.0, 0.5, 0.0]),
        ],
        links: vec![RigidLink::Interpolation {
            id: 3,
            reference: 3,
            components: Components::ALL,
            independent: (0..3).map(|g| (g, 1.0, Components::TRANSLATIONS)).collect(),
        }],
        ..Default::default()
    };
    let e = line.reduction(&[]).unwrap_err().to_string();
    assert!(e.contains("rigid link 3") && e.contains("collinear"), "{e}");
}

/// A rod holding a tip mass, its tip held across the rod by constraints in a grid frame aligned
/// with it: ω² = (E A / L) / m. The rotations have neither stiffness nor mass and are constrained
/// automatically.
#[test]
fn rod_with_tip_mass_in_a_rotated_frame() {
    let mut mat = AL;
    mat.density = 0.0;
    let (l, area, m) = (2.0, 1e-4, 50.0);
    let mut tip = Grid::new(2, [l * 0.6, 0.0, l * 0.8]);
    tip.frame = Some([[0.6, 0.0, 0.8], [0.0, 1.0, 0.0], [-0.8, 0.0, 0.6]]);
    let model = FeModel {
        grids: vec![Grid::new(1, [0.0; 3]), tip],
        elements: vec![
            Element::Rod {
                id: 1,
                grids: [0, 1],
                material: mat,
                area,
                torsion: 0.0,
                nonstructural_mass: 0.0,
                mass: MassKind::Lumped,
            },
            Element::Mass { id: 2, grid: 1, mass: m, offset: [0.0; 3], inertia: [[0.0; 3]; 3] },
        ],
        constraints: vec![(0, 0), (0, 1), (0, 2), (1, 1), (1, 2)],
        ..Default::default()
    };
    let a = model.assemble().unwrap();
    assert_eq!(a.dofs, vec![(1, 0)]);
    assert_eq!(a.auto_constrained.len(), 6, "{:?}", a.auto_constrained);
    let modes = lowest_modes(&a.stiffness, &a.mass, &ModeOptions::new(1)).unwrap();
    let exact = mat.youngs_modulus * area / l / m;
    assert!((modes.eigenvalues[0] / exact - 1.0).abs() < 1e-12, "{} vs {exact}", modes.eigenvalues[0]);
}

/// Two masses on springs in series (grounded k₁, k₂ between): the analytic 2-DOF frequencies;
/// a damper between them lands in the damping matrix.
#[test]
fn scalar_springs_and_dampers() {
    let (k1, k2, m1, m2, c) = (4000.0, 1500.0, 2.0, 3.0, 12.0);
    let mass = |id, grid, m| Element::Mass { id, grid, mass: m, offset: [0.0; 3], inertia: [[0.0; 3]; 3] };
    let model = FeModel {
        grids: vec![Grid::new(1, [0.0; 3]), Grid::new(2, [1.0, 0.0, 0.0])],
        elements: vec![
            Element::Spring { id: 1, a: (0, 2), b: None, stiffness: k1 },
            Element::Spring { id: 2, a: (0, 2), b: Some((1, 2)), stiffness: k2 },
            Element::Damper { id: 3, a: (0, 2), b: Some((1, 2)), damping: c },
            mass(4, 0, m1),
            mass(5, 1, m2),
        ],
        constraints: (0..2).flat_map(|g| [0, 1, 3, 4, 5].map(|c| (g, c))).collect(),
        ..Default::default()
    };
    let a = model.assemble().unwrap();
    assert_eq!(a.dofs, vec![(0, 2), (1, 2)]);
    let modes = lowest_modes(&a.stiffness, &a.mass, &ModeOptions::new(2)).unwrap();
    // det([[k1 + k2 − m1 λ, −k2], [−k2, k2 − m2 λ]]) = 0.
    let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let exact = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)];
    for (got, want) in modes.eigenvalues.iter().zip(exact) {
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
    }
    let cd = a.damping.to_dense();
    assert_eq!((cd[(0, 0)], cd[(0, 1)], cd[(1, 1)]), (c, -c, c));
}

fn cantilever(n: usize, frames: bool) -> FeModel {
    let l = 2.0;
    let grids = (0..=n)
        .map(|i| {
            let mut g = Grid::new(i as u32 + 1, [l * i as f64 / n as f64, 0.0, 0.0]);
            if frames {
                // A different rotation at every grid (about a skew axis).
                let (a, b) = (0.3 + 0.2 * i as f64, 0.7 - 0.1 * i as f64);
                let (ca, sa, cb, sb) = (a.cos(), a.sin(), b.cos(), b.sin());
                g.frame = Some([[ca * cb, sa, -ca * sb], [-sa * cb, ca, sa * sb], [sb, 0.0, cb]]);
            }
            g
        })
        .collect();
    let elements = (0..n).map(|i| beam(i as u32 + 1, i, i + 1, [[0.0; 3]; 2])).collect();
    FeModel { grids, elements, constraints: (0..6).map(|c| (0, c)).collect(), ..Default::default() }
}

/// Displacement frames change the coordinates, not the physics: the same frequencies, and the
/// rigid-body modes expressed in the frames are still strain-free.
#[test]
fn grid_frames_leave_frequencies_unchanged() {
    let (a, b) = (cantilever(8, false).assemble().unwrap(), cantilever(8, true).assemble().unwrap());
    let ma = lowest_modes(&a.stiffness, &a.mass, &ModeOptions::new(8)).unwrap();
    let mb = lowest_modes(&b.stiffness, &b.mass, &ModeOptions::new(8)).unwrap();
    for (x, y) in ma.eigenvalues.iter().zip(&mb.eigenvalues) {
        assert!((x / y - 1.0).abs() < 1e-10, "{x} vs {y}");
    }
    let mut free = cantilever(8, true);
    free.constraints.clear();
    let g = free.assemble_global().unwrap();
    let phi = rigid_body_modes(&free, [0.3, 0.1, -0.2]);
    let kphi = collar_structure::fe::assembly::multiply(&g.stiffness, phi.as_ref());
    let k_scale = g.stiffness.to_dense().norm_max();
    assert!(kphi.norm_max() < 1e-9 * k_scale, "{:e}", kphi.norm_max() / k_scale);
}

/// Cantilever under a tip load: deflection P L³/(3 E I) (exact at the nodes for cubic beams),
/// reactions −P and P L at the root, and the beam end forces carry the bending moment P (L − x).
#[test]
fn cantilever_statics_reactions_and_end_forces() {
    let n = 4;
    let model = cantilever(n, false);
    let p = 1000.0;
    let mut f = Mat::<f64>::zeros(6 * (n + 1), 1);
    f[(6 * n + 2, 0)] = p; // force along z at the tip
    let sol = model.solve_static(f.as_ref()).unwrap();
    let l: f64 = 2.0;
    // The section's local axes: the orientation (0.3, 1, 0.2) has a z part, so bending in basic z
    // mixes I_y and I_z: compare with the compliance of the rotated section.
    // Local y = (0, 1, 0.2)/√1.04 and local z = (0, −0.2, 1)/√1.04 for a beam along x: the basic
    // z direction has components 0.2/√1.04 along local y (bending with I_z) and 1/√1.04 along
    // local z (bending with I_y).
    let (cy, cz) = (0.2 / 1.04f64.sqrt(), 1.0 / 1.04f64.sqrt());
    let flex = l.powi(3) / (3.0 * AL.youngs_modulus) * (cy * cy / SEC.iz + cz * cz / SEC.iy);
    let w_tip = sol.displacements[(6 * n + 2, 0)];
    assert!((w_tip / (p * flex) - 1.0).abs() < 1e-10, "{w_tip} vs {}", p * flex);
    let r = &sol.constraint_forces;
    assert!((r[(2, 0)] + p).abs() < 1e-8 * p, "root shear reaction {}", r[(2, 0)]);
    assert!((r[(4, 0)] - p * l).abs() < 1e-8 * p * l, "root moment reaction {}", r[(4, 0)]);
    // Away from constraints the residual vanishes.
    assert!(r.col(0).iter().skip(6).all(|v| v.abs() < 1e-6 * p));
    // End forces: the moment at A of element i about the local axes has magnitude P (L − x_A).
    let forces = model.beam_end_forces(sol.displacements.as_ref()).unwrap();
    for (i, (_, fe)) in forces.iter().enumerate() {
        let xa = l * i as f64 / n as f64;
        let m = (fe[4] * fe[4] + fe[5] * fe[5]).sqrt();
        assert!((m / (p * (l - xa)) - 1.0).abs() < 1e-8, "element {}: {m}", i + 1);
        let v = (fe[1] * fe[1] + fe[2] * fe[2]).sqrt();
        assert!((v / p - 1.0).abs() < 1e-8);
    }
}

/// Bad models are rejected with the entity named.
#[test]
fn bad_models_name_the_entity() {
    // A four-bar linkage of rods (no diagonal) pinned at two corners is a mechanism.
    let mut mat = AL;
    mat.density = 100.0;
    let rod = |id, a, b| Element::Rod {
        id,
        grids: [a, b],
        material: mat,
        area: 1e-4,
        torsion: 0.0,
        nonstructural_mass: 0.0,
        mass: MassKind::Lumped,
    };
    let pts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
    let mut model = FeModel {
        grids: pts.iter().enumerate().map(|(i, p)| Grid::new(i as u32 + 1, *p)).collect(),
        elements: vec![rod(1, 0, 1), rod(2, 1, 2), rod(3, 2, 3), rod(4, 3, 0)],
        constraints: [0, 1].iter().flat_map(|&g| (0..3).map(move |c| (g, c))).collect(),
        ..Default::default()
    };
    model.constraints.extend([(2, 2), (3, 2)]);
    let f = Mat::<f64>::zeros(24, 1);
    let e = model.solve_static(f.as_ref()).unwrap_err();
    assert!(matches!(e, StructureError::Mechanism(_)), "{e}");
    assert!(e.to_string().contains("grid 3") || e.to_string().contains("grid 4"), "{e}");
    // With a diagonal it is a truss.
    model.elements.push(rod(5, 0, 2));
    assert!(model.solve_static(f.as_ref()).is_ok());
    // Mass without stiffness.
    let mut m2 = model.clone();
    m2.elements.push(Element::Mass {
        id: 9,
        grid: 2,
        mass: 1.0,
        offset: [0.0; 3],
        inertia: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    });
    let e = m2.assemble().unwrap_err().to_string();
    assert!(e.contains("grid 3") && e.contains("mass but no stiffness"), "{e}");
    // A zero-length beam, a missing grid, an element id in the message.
    let zero = FeModel {
        grids: vec![Grid::new(1, [0.0; 3]), Grid::new(2, [0.0; 3])],
        elements: vec![beam(42, 0, 1, [[0.0; 3]; 2])],
        ..Default::default()
    };
    let e = zero.assemble().unwrap_err().to_string();
    assert!(e.contains("beam 42") && e.contains("zero"), "{e}");
    let missing = FeModel {
        grids: vec![Grid::new(1, [0.0; 3])],
        elements: vec![beam(7, 0, 3, [[0.0; 3]; 2])],
        ..Default::default()
    };
    let e = missing.assemble().unwrap_err().to_string();
    assert!(e.contains("beam 7") && e.contains("grid index 3"), "{e}");
    // A link that names a missing grid; a DOF dependent twice.
    let mut linked = cantilever(2, false);
    linked.links.push(RigidLink::Body { id: 11, independent: 0, dependent: vec![9], components: Components::ALL });
    let e = linked.assemble().unwrap_err().to_string();
    assert!(e.contains("rigid link 11") && e.contains("grid index 9"), "{e}");
    let mut twice = cantilever(2, false);
    twice.grids.push(Grid::new(99, [0.0, 1.0, 0.0]));
    twice.links.push(RigidLink::Body { id: 1, independent: 1, dependent: vec![3], components: Components::ALL });
    twice.links.push(RigidLink::Body { id: 2, independent: 2, dependent: vec![3], components: Components(0b1) });
    let e = twice.assemble().unwrap_err().to_string();
    assert!(e.contains("rigid link 2") && e.contains("already dependent"), "{e}");
    assert!(Components::parse("1237").is_err() && Components::parse("123456").unwrap() == Components::ALL);
    let _ = PI;
}
