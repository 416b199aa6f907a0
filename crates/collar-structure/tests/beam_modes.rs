//! Euler–Bernoulli beams: cantilever and free-free frequencies against the analytic values.
//! β_nL: cantilever 1.8751, 4.6941, 7.8548; free-free 4.7300, 7.8532 (Blevins, *Formulas for
//! Natural Frequency and Mode Shape*, 1979, table 8-1).

use collar_structure::fe::{BeamSection, Element, FeModel, Grid, MassKind, Material};
use std::f64::consts::PI;

const L: f64 = 2.0;
const MAT: Material = Material { youngs_modulus: 70e9, shear_modulus: 26e9, density: 2700.0 };
const SEC: BeamSection = BeamSection {
    area: 1e-3,
    iy: 0.05 * 0.02 * 0.02 * 0.02 / 12.0,
    iz: 0.02 * 0.05 * 0.05 * 0.05 / 12.0,
    torsion: 1.0e-7,
    nonstructural_mass: 0.0,
    shear_factors: None,
};

fn beam(n: usize, clamped: bool) -> FeModel {
    // Along a skewed axis, so that the transformation to basic axes is exercised.
    let dir = [0.6, 0.8, 0.0];
    let grids = (0..=n)
        .map(|i| {
            let s = L * i as f64 / n as f64;
            Grid::new(i as u32 + 1, [dir[0] * s, dir[1] * s, dir[2] * s])
        })
        .collect();
    let elements = (0..n)
        .map(|i| Element::Beam {
            id: i as u32 + 1,
            grids: [i, i + 1],
            material: MAT,
            section: SEC,
            orientation: [-0.8, 0.6, 0.0],
            offsets: [[0.0; 3]; 2],
            mass: MassKind::Consistent,
        })
        .collect();
    let constraints = if clamped { (0..6).map(|c| (0, c)).collect() } else { vec![] };
    FeModel { grids, elements, constraints, ..Default::default() }
}

fn frequencies(m: &FeModel) -> Vec<f64> {
    let (g, _) = m.generalized().unwrap();
    g.vacuum_modes().unwrap().iter().map(|m| m.omega).collect()
}

fn bending(beta_l: f64, i: f64) -> f64 {
    beta_l * beta_l * (MAT.youngs_modulus * i / (MAT.density * SEC.area * L.powi(4))).sqrt()
}

fn closest(values: &[f64], target: f64) -> f64 {
    values.iter().copied().min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs())).unwrap()
}

#[test]
fn cantilever_frequencies_within_0p1_percent_with_20_elements() {
    let w = frequencies(&beam(20, true));
    let mut expected = Vec::new();
    for bl in [1.8751, 4.6941, 7.8548] {
        expected.push(bending(bl, SEC.iy));
        expected.push(bending(bl, SEC.iz));
    }
    for want in expected {
        let got = closest(&w, want);
        assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
    }
    // Axial and torsion (linear shape functions, consistent mass): second-order convergence,
    // within 0.3 % for the first two modes with 20 elements.
    for n in 1..=2 {
        let f = (2 * n - 1) as f64 * PI / (2.0 * L);
        for want in [f * C_AXIAL, f * c_torsion()] {
            let got = closest(&w, want);
            assert!((got / want - 1.0).abs() < 3e-3, "{got} vs {want}");
        }
    }
}

const C_AXIAL: f64 = 5091.750772173156; // √(E/ρ)

fn c_torsion() -> f64 {
    (MAT.shear_modulus * SEC.torsion / (MAT.density * (SEC.iy + SEC.iz))).sqrt()
}

#[test]
fn axial_and_torsion_frequencies_converge_at_second_order() {
    for want in [PI / (2.0 * L) * C_AXIAL, PI / (2.0 * L) * c_torsion()] {
        let err = |n: usize| {
            let w = frequencies(&beam(n, true));
            (closest(&w, want) / want - 1.0).abs()
        };
        let order = (err(8) / err(16)).log2();
        assert!((order - 2.0).abs() < 0.1, "fitted order {order} for ω = {want}");
    }
}

#[test]
fn free_free_beam_has_six_rigid_modes_and_the_analytic_elastic_ones() {
    let w = frequencies(&beam(20, false));
    let first_elastic = bending(4.7300, SEC.iy);
    assert!(w[..6].iter().all(|x| *x < 1e-4 * first_elastic), "{:?}", &w[..7]);
    for bl in [4.7300, 7.8532] {
        for i in [SEC.iy, SEC.iz] {
            let want = bending(bl, i);
            let got = closest(&w[6..], want);
            assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
        }
    }
}

/// The consistent-mass Euler–Bernoulli element converges at fourth order in the frequency.
#[test]
fn bending_frequency_error_converges_at_fourth_order() {
    let want = bending(1.875_104_068_711_961, SEC.iy);
    let err = |n: usize| (frequencies(&beam(n, true))[0] / want - 1.0).abs();
    let (e2, e4, e8) = (err(2), err(4), err(8));
    let (o1, o2) = ((e2 / e4).log2(), (e4 / e8).log2());
    eprintln!("errors {e2:e} {e4:e} {e8:e}, orders {o1:.3} {o2:.3}");
    assert!((o2 - 4.0).abs() < 0.2, "fitted order {o2}");
}

#[test]
fn bad_beams_are_rejected_with_their_id() {
    let mut m = beam(2, true);
    m.grids[1].position = m.grids[0].position;
    let e = m.assemble().unwrap_err().to_string();
    assert!(e.contains("beam 1") && e.contains("length"), "{e}");
    let mut m = beam(2, true);
    if let Element::Beam { orientation, .. } = &mut m.elements[1] {
        *orientation = [0.6, 0.8, 0.0];
    }
    assert!(m.assemble().unwrap_err().to_string().contains("beam 2"));
    let mut m = beam(2, true);
    if let Element::Beam { grids, .. } = &mut m.elements[0] {
        grids[1] = 17;
    }
    assert!(m.assemble().unwrap_err().to_string().contains("grid index 17"));
}

/// A thick simply supported Timoshenko beam (L/h = 5): the frequencies converge to the exact
/// Timoshenko values, the roots of (κGAα² − ρAω²)(EIα² + κGA − ρIω²) = (κGAα)², α = nπ/L
/// (Timoshenko 1921; Han, Benaroya & Wei, J. Sound Vib. 225(5), 1999), and lie below
/// Euler–Bernoulli's.
#[test]
fn thick_simply_supported_timoshenko_beam_converges_to_the_exact_frequencies() {
    let (h, b, l) = (0.2, 0.1, 1.0);
    let sec = BeamSection {
        area: b * h,
        iy: b * h * h * h / 12.0,
        iz: h * b * b * b / 12.0,
        torsion: 1e-5,
        nonstructural_mass: 0.0,
        shear_factors: Some((5.0 / 6.0, 5.0 / 6.0)),
    };
    let exact = |n: usize| {
        let (e, g, rho, a, i, k) = (MAT.youngs_modulus, MAT.shear_modulus, MAT.density, sec.area, sec.iy, 5.0 / 6.0);
        let al = n as f64 * PI / l;
        // Quadratic in x = ω²: (kGAα² − ρA x)(EIα² + kGA − ρI x) − (kGAα)² = 0.
        let (p, q) = (k * g * a * al * al, e * i * al * al + k * g * a);
        let (qa, qb, qc) = (rho * a * rho * i, -(p * rho * i + q * rho * a), p * q - (k * g * a * al).powi(2));
        let x = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        x.sqrt()
    };
    let model = |n: usize| {
        let grids = (0..=n).map(|i| Grid::new(i as u32 + 1, [l * i as f64 / n as f64, 0.0, 0.0])).collect();
        let elements = (0..n)
            .map(|i| Element::Beam {
                id: i as u32 + 1,
                grids: [i, i + 1],
                material: MAT,
                section: sec,
                orientation: [0.0, 1.0, 0.0],
                offsets: [[0.0; 3]; 2],
                mass: MassKind::Consistent,
            })
            .collect();
        // Pinned in the xz plane at both ends (w = 0), with axial, lateral and torsion held at one end
        // so that only the bending of interest remains free; v held everywhere.
        let mut constraints = vec![(0, 0), (0, 2), (0, 3), (n, 2)];
        constraints.extend((0..=n).flat_map(|g| [(g, 1), (g, 5)]));
        FeModel { grids, elements, constraints, ..Default::default() }
    };
    let bending_xz = |m: &FeModel, target: f64| closest(&frequencies(m), target);
    let mut prev = f64::INFINITY;
    for n_el in [5, 10, 20] {
        let err = (bending_xz(&model(n_el), exact(1)) / exact(1) - 1.0).abs();
        assert!(err < prev, "converges: {err} after {prev}");
        prev = err;
    }
    let (m20, m40) = (model(20), model(40));
    for mode in 1..=3 {
        let want = exact(mode);
        let (g20, g40) = (bending_xz(&m20, want), bending_xz(&m40, want));
        eprintln!("mode {mode}: 20 elements {g20:.3}, 40 elements {g40:.3}, exact {want:.3}");
        assert!((g40 / want - 1.0).abs() < (g20 / want - 1.0).abs(), "mode {mode} converges");
        assert!((g20 / want - 1.0).abs() < 5e-3, "mode {mode}: {g20} vs {want}");
        let euler = (mode as f64 * PI / l).powi(2) * (MAT.youngs_modulus * sec.iy / (MAT.density * sec.area)).sqrt();
        assert!(want < 0.97 * euler, "shear and rotary inertia lower the frequency of a thick beam");
    }
}
