//! Property tests of every interpolator: rigid motion, force and moment transfer by the
//! transpose, virtual work, linear fields, degenerate (coplanar, collinear) point sets.

use collar_interface::{InfinitePlate, MovingLeastSquares, NearestNeighbour, Operator, RadialBasis, Spline};

/// A small seeded generator (SplitMix64) for reproducible point sets.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn point(&mut self, lo: [f64; 3], hi: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|k| lo[k] + (hi[k] - lo[k]) * self.next())
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

const T: [f64; 3] = [0.3, -0.2, 0.5];
const THETA: [f64; 3] = [0.11, -0.07, 0.05];

fn rigid(x: [f64; 3]) -> [f64; 3] {
    let r = cross(THETA, x);
    [T[0] + r[0], T[1] + r[1], T[2] + r[2]]
}

fn max_abs(v: &[[f64; 3]]) -> f64 {
    v.iter().flatten().fold(0.0, |m, x| m.max(x.abs()))
}

fn rel_err(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let d: Vec<[f64; 3]> = a.iter().zip(b).map(|(x, y)| [x[0] - y[0], x[1] - y[1], x[2] - y[2]]).collect();
    max_abs(&d) / max_abs(b)
}

/// A 3-D cloud of structural points and aerodynamic points inside its hull's box.
fn cloud(n_s: usize, n_a: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut rng = Rng(seed);
    let s = (0..n_s).map(|_| rng.point([0.0, 0.0, -0.2], [2.0, 5.0, 0.3])).collect();
    let a = (0..n_a).map(|_| rng.point([0.2, 0.3, -0.1], [1.8, 4.7, 0.2])).collect();
    (s, a)
}

/// A planar wing: structural grid on an inclined plane, aerodynamic points on the same plane.
fn tilted_plane(nx: usize, ny: usize, n_a: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let e1 = [0.9, 0.1, 0.1f64];
    let e2 = [0.05, 1.0, 0.2f64];
    let on = |u: f64, v: f64| [0, 1, 2].map(|k| 0.5 + u * e1[k] + v * e2[k]);
    let mut s = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            s.push(on(2.0 * i as f64 / (nx - 1) as f64, 5.0 * j as f64 / (ny - 1) as f64));
        }
    }
    let mut rng = Rng(seed);
    let a = (0..n_a)
        .map(|_| {
            let (u, v) = (0.1 + 1.8 * rng.next(), 0.1 + 4.8 * rng.next());
            on(u, v)
        })
        .collect();
    (s, a)
}

/// Collinear structural points and aerodynamic points on the same line.
fn line(n_s: usize, n_a: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let d = [0.2, 1.0, 0.1f64];
    let s = (0..n_s).map(|i| [0, 1, 2].map(|k| 1.0 + 4.0 * i as f64 / (n_s - 1) as f64 * d[k])).collect();
    let mut rng = Rng(seed);
    let a = (0..n_a)
        .map(|_| {
            let t = 0.1 + 3.8 * rng.next();
            [0, 1, 2].map(|k| 1.0 + t * d[k])
        })
        .collect::<Vec<_>>();
    (s, a)
}

/// Σ F and Σ M (about the origin) of point forces.
fn resultant(x: &[[f64; 3]], f: &[[f64; 3]]) -> [f64; 6] {
    let mut r = [0.0; 6];
    for (p, q) in x.iter().zip(f) {
        let m = cross(*p, *q);
        for k in 0..3 {
            r[k] += q[k];
            r[3 + k] += m[k];
        }
    }
    r
}

fn forces(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = Rng(seed);
    (0..n).map(|_| rng.point([-1.0; 3], [1.0; 3])).collect()
}

/// Rigid motion, linear fields, Σ F, Σ M and virtual work of a scalar-layout operator.
fn check_scalar(name: &str, op: &Operator, s: &[[f64; 3]], a: &[[f64; 3]], tol: f64, rotations: bool) {
    // Rigid translation (and rotation).
    let motion = |x: [f64; 3]| if rotations { rigid(x) } else { T };
    let u_s: Vec<[f64; 3]> = s.iter().map(|x| motion(*x)).collect();
    let exact: Vec<[f64; 3]> = a.iter().map(|x| motion(*x)).collect();
    let e = rel_err(&op.displacements(&u_s).unwrap(), &exact);
    assert!(e < tol, "{name}: rigid motion error {e:e}");
    // A general linear field, component-wise (a rigid rotation is a special one).
    if rotations {
        let lin = |x: [f64; 3]| [0.1 + 2.0 * x[0] - x[1] + 0.5 * x[2], -0.3 * x[0] + 0.7 * x[1], 1.0 + x[2] - x[1]];
        let lin_s: Vec<[f64; 3]> = s.iter().map(|x| lin(*x)).collect();
        let lin_a: Vec<[f64; 3]> = a.iter().map(|x| lin(*x)).collect();
        let e = rel_err(&op.displacements(&lin_s).unwrap(), &lin_a);
        assert!(e < tol, "{name}: linear field error {e:e}");
    }
    // Force transfer by the transpose.
    let f_a = forces(a.len(), 7);
    let f_s = op.forces(&f_a).unwrap();
    let (ra, rs) = (resultant(a, &f_a), resultant(s, &f_s));
    let scale = ra.iter().fold(0.0f64, |m, x| m.max(x.abs())) + max_abs(&f_a);
    for k in 0..if rotations { 6 } else { 3 } {
        assert!((ra[k] - rs[k]).abs() < tol * scale, "{name}: resultant {k}: {} vs {}", ra[k], rs[k]);
    }
    // Virtual work for an arbitrary virtual displacement.
    let du_s = forces(s.len(), 11);
    let du_a = op.displacements(&du_s).unwrap();
    let w =
        |u: &[[f64; 3]], f: &[[f64; 3]]| u.iter().flatten().zip(f.iter().flatten()).map(|(x, y)| x * y).sum::<f64>();
    let (ws, wa) = (w(&du_s, &f_s), w(&du_a, &f_a));
    let mag: f64 = du_a.iter().flatten().zip(f_a.iter().flatten()).map(|(x, y)| (x * y).abs()).sum();
    assert!((ws - wa).abs() < 1e-12 * mag, "{name}: virtual work {ws} vs {wa}");
}

fn scalar_splines() -> Vec<(Box<dyn Spline>, f64)> {
    vec![
        (Box::new(RadialBasis::thin_plate()), 1e-12),
        (Box::new(RadialBasis::thin_plate().with_smoothing(1e-3)), 1e-12),
        (Box::new(RadialBasis::wendland_c2(3.0)), 1e-12),
        (Box::new(MovingLeastSquares::nearest(12, 1.5)), 1e-12),
        (Box::new(MovingLeastSquares::radius(1.8)), 1e-12),
    ]
}

#[test]
fn rigid_motion_and_loads_in_3d() {
    let (s, a) = cloud(120, 60, 1);
    for (spline, tol) in scalar_splines() {
        let op = spline.operator(&s, &a).unwrap();
        check_scalar(spline.name(), &op, &s, &a, tol, true);
    }
    let op = NearestNeighbour.operator(&s, &a).unwrap();
    check_scalar("nearest", &op, &s, &a, 1e-15, false);
}

#[test]
fn coplanar_structural_points() {
    let (s, a) = tilted_plane(8, 12, 50, 2);
    for (spline, tol) in scalar_splines() {
        let op = spline.operator(&s, &a).unwrap();
        check_scalar(spline.name(), &op, &s, &a, tol, true);
    }
}

#[test]
fn collinear_structural_points() {
    let (s, a) = line(15, 20, 3);
    for (spline, tol) in scalar_splines() {
        let op = spline.operator(&s, &a).unwrap();
        check_scalar(spline.name(), &op, &s, &a, tol, true);
    }
    let op = InfinitePlate::default().operator(&s, &a).unwrap();
    // Along a line the plate spline is a 1-D cubic spline: w linear along the line is exact.
    let w_s: Vec<f64> = s.iter().map(|x| 0.2 + x[1]).collect();
    let w_a = op.apply(&w_s).unwrap();
    for (x, w) in a.iter().zip(&w_a) {
        assert!((w - 0.2 - x[1]).abs() < 1e-12, "{w} vs {}", 0.2 + x[1]);
    }
}
