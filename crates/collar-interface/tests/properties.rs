//! Property tests of every interpolator: rigid motion, force and moment transfer by the
//! transpose, virtual work, linear fields, degenerate (coplanar, collinear) point sets.

use collar_interface::{
    BeamSpline, Coupling, InfinitePlate, InterfaceError, Layout, MovingLeastSquares, NearestNeighbour, Operator,
    RadialBasis, Spline,
};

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

#[test]
fn plate_spline_out_of_plane_rigid_motion_and_loads() {
    for (s, a) in [tilted_plane(7, 11, 40, 4), line(12, 15, 5)] {
        let ips = InfinitePlate::default();
        let plane = ips.plane(&s).unwrap();
        let n = plane.normal;
        let op = ips.operator(&s, &a).unwrap();
        // w = n · (t + θ × x): plunge and rotations about the in-plane axes.
        let w = |x: [f64; 3]| (0..3).map(|k| n[k] * rigid(x)[k]).sum::<f64>();
        let w_a = op.apply(&s.iter().map(|x| w(*x)).collect::<Vec<_>>()).unwrap();
        let scale = a.iter().map(|x| w(*x).abs()).fold(0.0, f64::max);
        for (x, v) in a.iter().zip(&w_a) {
            assert!((v - w(*x)).abs() < 1e-12 * scale, "IPS rigid: {v} vs {}", w(*x));
        }
        // Normal forces: total force and moment (vector) exact; virtual work.
        let f_a: Vec<f64> = forces(a.len(), 9).iter().map(|f| f[0]).collect();
        let f_s = op.apply_transpose(&f_a).unwrap();
        let vec_a: Vec<[f64; 3]> = f_a.iter().map(|f| n.map(|c| c * f)).collect();
        let vec_s: Vec<[f64; 3]> = f_s.iter().map(|f| n.map(|c| c * f)).collect();
        let (ra, rs) = (resultant(&a, &vec_a), resultant(&s, &vec_s));
        let mag = ra.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for k in 0..6 {
            assert!((ra[k] - rs[k]).abs() < 1e-12 * mag, "IPS resultant {k}: {} vs {}", ra[k], rs[k]);
        }
        let dw_s: Vec<f64> = forces(s.len(), 13).iter().map(|f| f[1]).collect();
        let dw_a = op.apply(&dw_s).unwrap();
        let (ws, wa): (f64, f64) =
            (dw_s.iter().zip(&f_s).map(|(x, y)| x * y).sum(), dw_a.iter().zip(&f_a).map(|(x, y)| x * y).sum());
        assert!((ws - wa).abs() < 1e-12 * ws.abs().max(1.0));
    }
}

/// A swept, dihedral stick axis and aerodynamic points on chordwise offsets.
fn stick() -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let s: Vec<[f64; 3]> =
        (0..9).map(|i| [0.3 * i as f64, i as f64, 0.05 * i as f64 + 0.01 * (i * i) as f64]).collect();
    let mut rng = Rng(21);
    let a = (0..80).map(|_| rng.point([-1.0, -0.5, -0.3], [3.5, 8.5, 1.2])).collect();
    (s, a)
}

#[test]
fn beam_spline_rigid_motion_loads_and_virtual_work() {
    let (s, a) = stick();
    for spline in [BeamSpline::linear(), BeamSpline::cubic()] {
        let op = spline.operator(&s, &a).unwrap();
        assert_eq!(op.layout(), Layout::Rigid6);
        let u_s: Vec<[f64; 6]> = s
            .iter()
            .map(|x| {
                let u = rigid(*x);
                [u[0], u[1], u[2], THETA[0], THETA[1], THETA[2]]
            })
            .collect();
        let exact: Vec<[f64; 3]> = a.iter().map(|x| rigid(*x)).collect();
        let e = rel_err(&op.rigid6_displacements(&u_s).unwrap(), &exact);
        assert!(e < 1e-12, "beam spline rigid motion error {e:e}");
        // Grid forces and moments: Σ F and Σ (x × F + M) equal the aerodynamic resultant.
        let f_a = forces(a.len(), 17);
        let loads = op.rigid6_loads(&f_a).unwrap();
        let ra = resultant(&a, &f_a);
        let mut rs = resultant(&s, &loads.iter().map(|l| [l[0], l[1], l[2]]).collect::<Vec<_>>());
        for l in &loads {
            for k in 0..3 {
                rs[3 + k] += l[3 + k];
            }
        }
        let mag = ra.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for k in 0..6 {
            assert!((ra[k] - rs[k]).abs() < 1e-12 * mag, "beam resultant {k}: {} vs {}", ra[k], rs[k]);
        }
        let mut rng = Rng(5);
        let du: Vec<[f64; 6]> = (0..s.len()).map(|_| [0; 6].map(|_: i32| rng.next() - 0.5)).collect();
        let du_a = op.rigid6_displacements(&du).unwrap();
        let ws: f64 = du.iter().flatten().zip(loads.iter().flatten()).map(|(x, y)| x * y).sum();
        let wa: f64 = du_a.iter().flatten().zip(f_a.iter().flatten()).map(|(x, y)| x * y).sum();
        assert!((ws - wa).abs() < 1e-12 * ws.abs().max(wa.abs()), "virtual work {ws} vs {wa}");
    }
}

#[test]
fn coupling_of_two_surfaces_is_rigid_and_conservative() {
    // A wing (coplanar grids, TPS) and a fin (3-D cloud, MLS) each driven by its own grids.
    let (wing_s, wing_a) = tilted_plane(6, 8, 30, 6);
    let (fin_s, fin_a) = cloud(40, 25, 8);
    let s: Vec<[f64; 3]> = wing_s.iter().chain(&fin_s).copied().collect();
    // Interleave the aerodynamic points so that the scatter is exercised.
    let mut a = Vec::new();
    let (mut ids_w, mut ids_f) = (Vec::new(), Vec::new());
    for j in 0..wing_a.len().max(fin_a.len()) {
        if let Some(p) = wing_a.get(j) {
            ids_w.push(a.len());
            a.push(*p);
        }
        if let Some(p) = fin_a.get(j) {
            ids_f.push(a.len());
            a.push(*p);
        }
    }
    let mut c = Coupling::new();
    c.add(RadialBasis::thin_plate(), (0..wing_s.len()).collect(), ids_w.clone());
    c.add(MovingLeastSquares::nearest(10, 1.5), (wing_s.len()..s.len()).collect(), ids_f.clone());
    let global = c.assemble(&s, &a).unwrap();
    let op = global.to_operator().unwrap();
    check_scalar("coupling", &op, &s, &a, 1e-12, true);
    // The sparse product agrees with the dense operator.
    let x: Vec<f64> = s.iter().map(|p| p[0] - 2.0 * p[1]).collect();
    let (y1, y2) = (global.apply(&x).unwrap(), op.apply(&x).unwrap());
    assert!(y1.iter().zip(&y2).all(|(p, q)| (p - q).abs() < 1e-14));
    let f: Vec<f64> = a.iter().map(|p| p[2]).collect();
    let (g1, g2) = (global.apply_transpose(&f).unwrap(), op.apply_transpose(&f).unwrap());
    assert!(g1.iter().zip(&g2).all(|(p, q)| (p - q).abs() < 1e-14));
    // The wing's aerodynamic points do not see the fin's grids.
    let d = global.to_dense();
    for &j in &ids_w {
        assert!((wing_s.len()..s.len()).all(|i| d[(j, i)] == 0.0));
    }
    // A point left out, a point twice, a grid that does not exist.
    let mut c = Coupling::new();
    c.add(NearestNeighbour, vec![0, 1], vec![0]);
    assert_eq!(c.assemble(&s, &a[..2]).unwrap_err(), InterfaceError::Unassigned { index: 1 });
    c.add(NearestNeighbour, vec![2], vec![1, 0]);
    assert_eq!(c.assemble(&s, &a[..2]).unwrap_err(), InterfaceError::AssignedTwice { index: 0, first: 0, second: 1 });
    let mut c = Coupling::new();
    c.add(NearestNeighbour, vec![0, 999], vec![0]);
    let e = c.assemble(&s, &a[..1]).unwrap_err();
    assert!(e.to_string().contains("structural point index 999 is out of range"), "{e}");
}
