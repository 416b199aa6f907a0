//! Convergence order under refinement on smooth fields, fitted by least squares on log-log data.

use collar_interface::{BeamSpline, InfinitePlate, MovingLeastSquares, RadialBasis, Spline};

/// Least-squares slope of log(error) against log(h).
fn fitted_order(h: &[f64], e: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Aerodynamic points: a fixed 9 × 9 lattice offset from the structural grids, inside the interior.
fn probes(surface: &dyn Fn(f64, f64) -> [f64; 3]) -> Vec<[f64; 3]> {
    let mut a = Vec::new();
    for i in 0..9 {
        for j in 0..9 {
            a.push(surface(0.2 + 0.6 * (i as f64 + 0.37) / 9.0, 0.2 + 0.6 * (j as f64 + 0.61) / 9.0));
        }
    }
    a
}

/// Max error at the probes of a scalar field f(u, v) given on an n × n grid of the surface.
fn surface_errors(spline: &dyn Spline, surface: &dyn Fn(f64, f64) -> [f64; 3], ns: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let f = |u: f64, v: f64| (2.0 * u).sin() * (1.5 * v).cos() + 0.5 * u * v;
    let a_uv: Vec<(f64, f64)> = probes(&|u, v| [u, v, 0.0]).iter().map(|p| (p[0], p[1])).collect();
    let a: Vec<[f64; 3]> = a_uv.iter().map(|&(u, v)| surface(u, v)).collect();
    let mut hs = Vec::new();
    let mut es = Vec::new();
    for &n in ns {
        let h = 1.0 / (n - 1) as f64;
        let mut s = Vec::new();
        let mut fs = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (i as f64 * h, j as f64 * h);
                s.push(surface(u, v));
                fs.push(f(u, v));
            }
        }
        let fa = spline.operator(&s, &a).unwrap().apply(&fs).unwrap();
        let e = a_uv.iter().zip(&fa).map(|(&(u, v), g)| (g - f(u, v)).abs()).fold(0.0, f64::max);
        hs.push(h);
        es.push(e);
    }
    (hs, es)
}

const FLAT: fn(f64, f64) -> [f64; 3] = |u, v| [u, v, 0.0];
const CURVED: fn(f64, f64) -> [f64; 3] = |u, v| [u, v, 0.3 * (u * u - v * v)];
const GRIDS: [usize; 4] = [5, 9, 17, 33];

#[test]
fn mls_linear_is_second_order() {
    // A linear basis with a support that shrinks with h: error O(h²) (Lancaster & Šalkauskas).
    for surface in [FLAT, CURVED] {
        let (h, e) = surface_errors(&MovingLeastSquares::nearest(12, 1.5), &surface, &GRIDS);
        let p = fitted_order(&h, &e);
        assert!((p - 2.0).abs() < 0.1, "MLS order {p} ({e:?})");
    }
}

#[test]
fn plate_and_thin_plate_splines_converge_fast_in_the_interior() {
    // The thin-plate spline on a grid has approximation order 4 in the plane (Buhmann, Constr.
    // Approx. 6, 1990, for r² log r in 2-D); near the edges the natural end conditions limit it,
    // so the error is measured on the interior probes. On these grids the fitted order is
    // 4.8 (IPS, flat) and 4.9 (TPS on a curved surface): asserted ≥ 4 − 5 %.
    let (h, e) = surface_errors(&InfinitePlate::default(), &FLAT, &GRIDS);
    let p = fitted_order(&h, &e);
    assert!(p > 3.8, "IPS order {p} ({e:?})");
    assert!(e[3] < 2e-7, "IPS error {e:?}");
    let (h, e) = surface_errors(&RadialBasis::thin_plate(), &CURVED, &GRIDS);
    let p = fitted_order(&h, &e);
    assert!(p > 3.8, "TPS order {p} ({e:?})");
    assert!(e[3] < 2e-7, "TPS error {e:?}");
}

/// Max error of the bending deflection w = sin(2y) (θx = dw/dy) at points on the beam axis.
fn beam_errors(spline: BeamSpline, ns: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let a: Vec<[f64; 3]> = (0..57).map(|j| [0.0, 3.0 * (j as f64 + 0.31) / 57.0, 0.0]).collect();
    let mut hs = Vec::new();
    let mut es = Vec::new();
    for &n in ns {
        let h = 3.0 / n as f64;
        let s: Vec<[f64; 3]> = (0..=n).map(|i| [0.0, i as f64 * h, 0.0]).collect();
        let u: Vec<[f64; 6]> =
            s.iter().map(|x| [0.0, 0.0, (2.0 * x[1]).sin(), 2.0 * (2.0 * x[1]).cos(), 0.0, 0.0]).collect();
        let ua = spline.operator(&s, &a).unwrap().rigid6_displacements(&u).unwrap();
        let e = a.iter().zip(&ua).map(|(x, u)| (u[2] - (2.0 * x[1]).sin()).abs()).fold(0.0, f64::max);
        hs.push(h);
        es.push(e);
    }
    (hs, es)
}

#[test]
fn beam_spline_orders_along_the_axis() {
    let ns = [4, 8, 16, 32];
    let (h, e) = beam_errors(BeamSpline::linear(), &ns);
    let p = fitted_order(&h, &e);
    assert!((p - 2.0).abs() < 0.1, "linear beam spline order {p} ({e:?})");
    let (h, e) = beam_errors(BeamSpline::cubic(), &ns);
    let p = fitted_order(&h, &e);
    assert!((p - 4.0).abs() < 0.2, "cubic beam spline order {p} ({e:?})");
}
