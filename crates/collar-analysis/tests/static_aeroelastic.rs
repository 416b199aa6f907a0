//! Static aeroelasticity of a straight uniform cantilever wing (FE beams, strip theory at k = 0)
//! against the closed form: divergence q_D = π² GJ / (4 L² c a₀ e) and the lift ratio
//! L_elastic / L_rigid = tan(λL)/(λL), λ² = q c a₀ e / GJ (Bisplinghoff, Ashley & Halfman,
//! *Aeroelasticity*, 1955, §8-2), with e the distance from the aerodynamic centre (quarter chord)
//! to the elastic axis; the direct and the relaxed iterative solutions agree to 1e-8; the iteration
//! stops converging above q_D.

use collar_aero::strip::{Strip, StripTheory};
use collar_analysis::static_aeroelastic::{StaticError, StaticProblem};
use collar_core::aero::FrequencyDomainAero;
use collar_structure::fe::{BeamSection, Element, FeModel, Grid, MassKind, Material};
use faer::Mat;
use std::f64::consts::PI;

const L: f64 = 6.0;
const CHORD: f64 = 1.2;
const A_EA: f64 = 0.1; // elastic axis 0.1 semichords aft of mid-chord: e = b (½ + a) = 0.36 m
const MAT: Material = Material { youngs_modulus: 70e9, shear_modulus: 27e9, density: 2700.0 };
const SEC: BeamSection =
    BeamSection { area: 0.01, iy: 2e-5, iz: 4e-4, torsion: 1.5e-5, nonstructural_mass: 0.0, shear_factors: None };

/// K, Q₀, Q_α and the lift row over the free DOFs of an n-element wing.
fn problem(n: usize) -> (StaticProblem, Mat<f64>, Mat<f64>) {
    let grids = (0..=n).map(|i| Grid::new(i as u32 + 1, [0.0, L * i as f64 / n as f64, 0.0])).collect();
    let elements = (0..n)
        .map(|i| Element::Beam {
            id: i as u32 + 1,
            grids: [i, i + 1],
            material: MAT,
            section: SEC,
            orientation: [1.0, 0.0, 0.0],
            offsets: [[0.0; 3]; 2],
            mass: MassKind::Consistent,
        })
        .collect();
    let model = FeModel { grids, elements, constraints: (0..6).map(|c| (0, c)).collect(), ..Default::default() };
    let a = model.assemble().unwrap();
    let k = a.stiffness.to_dense();
    let nf = a.dofs.len();
    let index = |g: usize, c: usize| a.dofs.iter().position(|&d| d == (g, c));
    // Coordinates: the free DOFs, then a rigid incidence α and a rigid heave w (for the lift).
    let strips: Vec<Strip> = (0..n)
        .map(|_| Strip { width: L / n as f64, semichord: CHORD / 2.0, elastic_axis: A_EA, lift_slope_factor: 1.0 })
        .collect();
    let (mut plunge, mut pitch) = (Mat::<f64>::zeros(n, nf + 2), Mat::<f64>::zeros(n, nf + 2));
    for s in 0..n {
        for g in [s, s + 1] {
            // h is positive down (h = −w); nose-up pitch is a rotation about +y (x aft, z up).
            if let Some(j) = index(g, 2) {
                plunge[(s, j)] = -0.5;
            }
            if let Some(j) = index(g, 4) {
                pitch[(s, j)] = 0.5;
            }
        }
        pitch[(s, nf)] = 1.0;
        plunge[(s, nf + 1)] = -1.0;
    }
    let aero = StripTheory::new(strips, plunge, pitch, CHORD / 2.0, 0.0).unwrap();
    let h = aero.gaf(0.0).unwrap();
    let q0 = Mat::from_fn(nf, nf, |i, j| h[(i, j)].re);
    let qa = Mat::from_fn(nf, 1, |i, _| h[(i, nf)].re);
    let lift = Mat::from_fn(1, nf + 1, |_, j| h[(nf + 1, j)].re);
    (StaticProblem::new(k, q0, qa).unwrap(), lift, Mat::identity(1, 1))
}

fn closed_form_divergence() -> f64 {
    let e = CHORD / 2.0 * (0.5 + A_EA);
    PI * PI * MAT.shear_modulus * SEC.torsion / (4.0 * L * L * CHORD * 2.0 * PI * e)
}

#[test]
fn uniform_wing_divergence_and_lift_match_the_closed_form() {
    let qd_exact = closed_form_divergence();
    let mut prev = f64::INFINITY;
    for n in [5, 10, 20] {
        let (p, _, _) = problem(n);
        let qd = p.divergence().unwrap();
        let err = (qd / qd_exact - 1.0).abs();
        assert!(err < prev, "converges: {err} after {prev}");
        prev = err;
        if n == 20 {
            assert!(err < 2e-3, "q_D = {qd} vs {qd_exact} ({err:e})");
        }
    }
    // Lift ratio at half the divergence pressure.
    let (p, lift, _) = problem(20);
    let (q, alpha) = (0.5 * qd_exact, 0.02);
    let u = p.solve_direct(q, alpha).unwrap();
    let nf = u.nrows();
    let state = Mat::from_fn(nf + 1, 1, |i, _| if i < nf { u[(i, 0)] } else { alpha });
    let lift_elastic = (&lift * &state)[(0, 0)] * q;
    let lift_rigid = lift[(0, nf)] * alpha * q;
    let e = CHORD / 2.0 * (0.5 + A_EA);
    let lam = (q * CHORD * 2.0 * PI * e / (MAT.shear_modulus * SEC.torsion)).sqrt();
    let exact = (lam * L).tan() / (lam * L);
    let ratio = lift_elastic / lift_rigid;
    assert!((ratio / exact - 1.0).abs() < 5e-3, "L_e/L_r = {ratio} vs {exact}");
    // The rigid lift is 2π q c L α (strip theory).
    assert!((lift_rigid / (2.0 * PI * q * CHORD * L * alpha) - 1.0).abs() < 1e-9);
}

#[test]
fn direct_and_iterative_solutions_agree_and_the_iteration_fails_beyond_divergence() {
    let (p, _, _) = problem(12);
    let qd = p.divergence().unwrap();
    for (fraction, omega) in [(0.3, 1.0), (0.8, 0.7)] {
        let q = fraction * qd;
        let direct = p.solve_direct(q, 0.01).unwrap();
        let it = p.solve_iterative(q, 0.01, omega, 1e-10, 2000).map_err(|e| e.to_string()).unwrap();
        let diff = (&direct - &it.displacements).norm_l2() / direct.norm_l2();
        assert!(diff < 1e-8, "q = {fraction} q_D: {diff:e}");
        assert!(it.history.windows(2).all(|w| w[1] <= w[0] * 1.0001), "monotone residuals");
    }
    match p.solve_iterative(1.05 * qd, 0.01, 1.0, 1e-12, 500) {
        Err(StaticError::NotConverged { history, .. }) => {
            assert!(history.last().unwrap() > history.first().unwrap(), "the residual grows beyond divergence");
        }
        other => panic!("expected non-convergence above divergence, got {other:?}"),
    }
    assert!(matches!(p.solve_iterative(0.5 * qd, 0.01, 1.5, 1e-12, 10), Err(StaticError::Invalid(_))));
    assert!(matches!(p.solve_direct(f64::NAN, 0.01), Err(StaticError::Invalid(_))));
}
