//! Shell elements: frequencies of simply-supported and cantilever plates against exact and
//! published values, orthotropy, thin-plate behaviour (no shear locking), the DKT patch test, and
//! the sparse Lanczos path against the dense one (free-free plate with repeated eigenvalues).

use collar_structure::fe::eigen::{ModeOptions, lowest_modes};
use collar_structure::fe::plate::{MaterialAxis, dkt_curvature};
use collar_structure::fe::{Element, FeModel, Grid, MassKind, Material, Orthotropic, Shell, ShellMaterial};
use std::f64::consts::PI;

const AL: Material = Material { youngs_modulus: 70e9, shear_modulus: 70e9 / 2.6, density: 2700.0 };

#[derive(Clone, Copy, PartialEq)]
enum Support {
    Simple,
    Cantilever,
    Free,
}

/// An a × b plate in the xy plane, nx × ny quads (or each split into two triangles).
fn plate(nx: usize, ny: usize, a: f64, b: f64, shell: Shell, triangles: bool, support: Support) -> FeModel {
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut grids = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            grids.push(Grid::new(id(i, j) as u32 + 1, [a * i as f64 / nx as f64, b * j as f64 / ny as f64, 0.0]));
        }
    }
    let mut elements = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            let eid = elements.len() as u32 + 1;
            if triangles {
                elements.push(Element::Tria { id: eid, grids: [q[0], q[1], q[2]], shell });
                elements.push(Element::Tria { id: eid + 1, grids: [q[0], q[2], q[3]], shell });
            } else {
                elements.push(Element::Quad { id: eid, grids: q, shell });
            }
        }
    }
    let mut constraints = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let g = id(i, j);
            match support {
                Support::Simple => {
                    let (xe, ye) = (i == 0 || i == nx, j == 0 || j == ny);
                    if xe || ye {
                        constraints.extend([(g, 0), (g, 1), (g, 2)]);
                    }
                    if xe {
                        constraints.push((g, 3));
                    }
                    if ye {
                        constraints.push((g, 4));
                    }
                }
                Support::Cantilever if i == 0 => constraints.extend((0..6).map(|c| (g, c))),
                _ => {}
            }
        }
    }
    FeModel { grids, elements, constraints, ..Default::default() }
}

fn frequencies(model: &FeModel, count: usize) -> Vec<f64> {
    let a = model.assemble().unwrap();
    lowest_modes(&a.stiffness, &a.mass, &ModeOptions::new(count))
        .unwrap()
        .eigenvalues
        .iter()
        .map(|l| l.sqrt())
        .collect()
}

/// Exact ω_mn of a simply-supported plate with bending stiffnesses D11, D22, D12 + 2 D66.
fn ss_exact(a: f64, b: f64, d11: f64, d22: f64, d3: f64, rho_t: f64, count: usize) -> Vec<f64> {
    let mut w: Vec<f64> = (1..8)
        .flat_map(|m| (1..8).map(move |n| (m as f64 / a, n as f64 / b)))
        .map(|(p, q)| PI * PI * ((d11 * p.powi(4) + 2.0 * d3 * p * p * q * q + d22 * q.powi(4)) / rho_t).sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    w.truncate(count);
    w
}

fn isotropic_d(t: f64) -> f64 {
    let nu = AL.poisson_ratio();
    AL.youngs_modulus * t.powi(3) / (12.0 * (1.0 - nu * nu))
}

fn ss_errors(n: usize, t: f64, triangles: bool, mass: MassKind) -> Vec<f64> {
    let (a, b) = (1.0, 0.8);
    let d = isotropic_d(t);
    let exact = ss_exact(a, b, d, d, d, AL.density * t, 8);
    let shell = Shell { mass, ..Shell::isotropic(AL, t) };
    let got = frequencies(&plate(n, n, a, b, shell, triangles, Support::Simple), 8);
    got.iter().zip(&exact).map(|(g, e)| g / e - 1.0).collect()
}

/// Simply-supported 1 m × 0.8 m plate on a 16 × 16 mesh against the exact Kirchhoff frequencies
/// ω_mn = π² ((m/a)² + (n/b)²) √(D/(ρt)), for a/t = 100 and a/t = 1000 (no shear locking):
/// - MITC4 quads with lumped mass (Nastran's default for CQUAD4): modes 1–3 within 0.5 %,
///   modes 1–8 within 2 %;
/// - with consistent mass the fundamental within 0.5 % and the error falling at second order
///   under refinement (fitted from 8 × 8 to 32 × 32);
/// - DKT triangles (two per cell): the fundamental within 0.5 % with either mass, lumped modes 1–8
///   within 1.5 %.
#[test]
fn simply_supported_plate_frequencies() {
    for t in [0.01, 0.001] {
        let lumped = ss_errors(16, t, false, MassKind::Lumped);
        assert!(lumped[..3].iter().all(|e| e.abs() < 0.005), "t = {t}: {lumped:?}");
        assert!(lumped.iter().all(|e| e.abs() < 0.02), "t = {t}: {lumped:?}");
        let consistent = ss_errors(16, t, false, MassKind::Consistent);
        assert!(consistent[0].abs() < 0.005, "t = {t}: {consistent:?}");
        let tri = ss_errors(16, t, true, MassKind::Lumped);
        assert!(tri[0].abs() < 0.005 && tri.iter().all(|e| e.abs() < 0.015), "t = {t}: {tri:?}");
        let tri = ss_errors(16, t, true, MassKind::Consistent);
        assert!(tri[0].abs() < 0.005, "t = {t}: {tri:?}");
    }
    let (e8, e32) =
        (ss_errors(8, 0.001, false, MassKind::Consistent)[0], ss_errors(32, 0.001, false, MassKind::Consistent)[0]);
    let order = (e8 / e32).log2() / 2.0;
    assert!(order > 1.9, "fitted order {order} ({e8:e} → {e32:e})");
}

/// Cantilever square plate (clamped along one edge, ν = 0.3): ω a² √(ρt/D) = 3.4917, 8.5246,
/// 21.429, 27.331, 31.111 (Leissa, *Vibration of Plates*, NASA SP-160, 1969, table 4.50, from
/// Barton's and Young's solutions), within 1 % on a 16 × 16 mesh.
#[test]
fn cantilever_square_plate_matches_leissa() {
    let (a, t) = (1.0, 0.005);
    let leissa = [3.4917, 8.5246, 21.429, 27.331, 31.111];
    let scale = (isotropic_d(t) / (AL.density * t)).sqrt() / (a * a);
    for triangles in [false, true] {
        let got = frequencies(&plate(16, 16, a, a, Shell::isotropic(AL, t), triangles, Support::Cantilever), 5);
        for (i, (g, l)) in got.iter().zip(leissa).enumerate() {
            let err = g / (l * scale) - 1.0;
            assert!(
                err.abs() < 0.01,
                "triangles {triangles}, mode {}: {:.4} vs {l} ({:.3} %)",
                i + 1,
                g / scale,
                100.0 * err
            );
        }
    }
}

/// Specially orthotropic simply-supported plate (E₁/E₂ = 14, 16 × 16 lumped-mass quads) against
/// its exact solution ω² = π⁴ [D11 (m/a)⁴ + 2 (D12 + 2 D66) (m/a)² (n/b)² + D22 (n/b)⁴] / (ρ t):
/// modes 1–3 within 0.5 %, 1–6 within 2 %; and the same material turned by 90° equals the
/// material with its axes swapped.
#[test]
fn orthotropic_plate_and_material_axes() {
    let (a, b, t) = (1.0, 0.7, 0.002);
    let o = Orthotropic { e1: 140e9, e2: 10e9, nu12: 0.3, g12: 5e9, g1z: 5e9, g2z: 3e9, density: 1600.0 };
    let shell = Shell {
        material: ShellMaterial::Orthotropic(o),
        thickness: t,
        nonstructural_mass: 0.0,
        axis: MaterialAxis::Direction([1.0, 0.0, 0.0]),
        mass: MassKind::Lumped,
    };
    let nu21 = o.nu12 * o.e2 / o.e1;
    let den = 1.0 - o.nu12 * nu21;
    let c = t.powi(3) / 12.0;
    let (d11, d22, d12, d66) = (c * o.e1 / den, c * o.e2 / den, c * o.nu12 * o.e2 / den, c * o.g12);
    let exact = ss_exact(a, b, d11, d22, d12 + 2.0 * d66, o.density * t, 6);
    let got = frequencies(&plate(16, 16, a, b, shell, false, Support::Simple), 6);
    for (i, (g, e)) in got.iter().zip(&exact).enumerate() {
        let err = g / e - 1.0;
        assert!(err.abs() < if i < 3 { 0.005 } else { 0.02 }, "mode {}: {g} vs {e} ({:.3} %)", i + 1, 100.0 * err);
    }
    let turned = Shell { axis: MaterialAxis::Angle(PI / 2.0), ..shell };
    let swapped = Shell {
        material: ShellMaterial::Orthotropic(Orthotropic {
            e1: o.e2,
            e2: o.e1,
            nu12: nu21,
            g1z: o.g2z,
            g2z: o.g1z,
            ..o
        }),
        axis: MaterialAxis::Angle(0.0),
        ..shell
    };
    let (x, y) = (
        frequencies(&plate(8, 8, a, b, turned, false, Support::Simple), 4),
        frequencies(&plate(8, 8, a, b, swapped, false, Support::Simple), 4),
    );
    for (p, q) in x.iter().zip(&y) {
        assert!((p / q - 1.0).abs() < 1e-10, "{p} vs {q}");
    }
}

/// DKT patch test: nodal values of a quadratic w give its exact constant curvature everywhere in
/// the element: κ = [−w,xx, −w,yy, −2 w,xy].
#[test]
fn dkt_reproduces_constant_curvature() {
    let (x, y) = ([0.1, 1.3, 0.4], [-0.2, 0.3, 1.1]);
    let (wxx, wyy, wxy) = (0.7, -1.3, 0.45);
    let w = |x: f64, y: f64| 0.5 * wxx * x * x + 0.5 * wyy * y * y + wxy * x * y;
    let (wx, wy) = (|x: f64, y: f64| wxx * x + wxy * y, |x: f64, y: f64| wyy * y + wxy * x);
    let u: Vec<f64> = (0..3).flat_map(|i| [w(x[i], y[i]), wy(x[i], y[i]), -wx(x[i], y[i])]).collect();
    for (xi, eta) in [(0.2, 0.3), (0.6, 0.1), (0.1, 0.8), (1.0 / 3.0, 1.0 / 3.0)] {
        let b = dkt_curvature(&x, &y, xi, eta);
        let k: Vec<f64> = (0..3).map(|r| (0..9).map(|d| b[r][d] * u[d]).sum()).collect();
        let want = [-wxx, -wyy, -2.0 * wxy];
        for (g, e) in k.iter().zip(want) {
            assert!((g - e).abs() < 1e-12, "{k:?} vs {want:?}");
        }
    }
}

/// The sparse block-Lanczos path equals the dense path: a free-free square plate (six rigid-body
/// modes, pairs of equal frequencies by symmetry) and a simply-supported one.
#[test]
fn sparse_lanczos_equals_dense() {
    for (support, count) in [(Support::Free, 16), (Support::Simple, 10)] {
        let model = plate(16, 16, 1.0, 1.0, Shell::isotropic(AL, 0.01), false, support);
        let a = model.assemble().unwrap();
        assert!(a.dofs.len() > 1200);
        let mut sparse_opts = ModeOptions::new(count);
        sparse_opts.dense_limit = 0;
        let mut dense_opts = ModeOptions::new(count);
        dense_opts.dense_limit = usize::MAX;
        let s = lowest_modes(&a.stiffness, &a.mass, &sparse_opts).unwrap();
        let d = lowest_modes(&a.stiffness, &a.mass, &dense_opts).unwrap();
        let first_elastic = if support == Support::Free { d.eigenvalues[6] } else { d.eigenvalues[0] };
        for (i, (x, y)) in s.eigenvalues.iter().zip(&d.eigenvalues).enumerate() {
            assert!((x - y).abs() < 1e-9 * first_elastic.max(y.abs()), "mode {}: {x} vs {y}", i + 1);
        }
        if support == Support::Free {
            assert!(d.eigenvalues[..6].iter().all(|l| l.abs() < 1e-8 * first_elastic), "{:?}", &d.eigenvalues[..7]);
            // A repeated pair among the elastic modes.
            assert!(d.eigenvalues[6..].windows(2).any(|w| (w[1] / w[0] - 1.0).abs() < 1e-8));
        }
        assert!(s.residuals.iter().all(|r| *r < 1e-8), "{:?}", s.residuals);
    }
}

/// Shell stress resultants: a strip under an end traction F carries N_x = F/b, N_y = N_xy = 0 and
/// no moments in every element (membrane patch test; compared in each element's axes), for quads
/// and triangles; the reaction at the held edge is −F.
#[test]
fn shell_resultants_of_a_strip_in_tension() {
    let (l, b, f_total) = (1.0, 0.2, 1000.0);
    for triangles in [false, true] {
        let mut model = plate(8, 2, l, b, Shell::isotropic(AL, 0.01), triangles, Support::Free);
        let id = |i: usize, j: usize| j * 9 + i;
        for j in 0..=2 {
            for i in 0..=8 {
                model.constraints.extend([(id(i, j), 2), (id(i, j), 3), (id(i, j), 4)]);
            }
            model.constraints.push((id(0, j), 0));
        }
        model.constraints.push((id(0, 0), 1));
        let mut f = faer::Mat::<f64>::zeros(6 * model.grids.len(), 1);
        for (j, share) in [0.25, 0.5, 0.25].iter().enumerate() {
            f[(6 * id(8, j), 0)] = share * f_total;
        }
        let sol = model.solve_static(f.as_ref()).unwrap();
        let r = model.shell_resultants(sol.displacements.as_ref()).unwrap();
        assert_eq!(r.len(), if triangles { 32 } else { 16 });
        for ((eid, n), e) in r.iter().zip(&model.elements) {
            // Resultants are in element axes, e1 along G1→G2: N_x' = N c², N_y' = N s², N_xy' = −N s c.
            let g = match e {
                Element::Quad { grids, .. } => [grids[0], grids[1]],
                Element::Tria { grids, .. } => [grids[0], grids[1]],
                _ => unreachable!(),
            };
            let (p, q) = (model.grids[g[0]].position, model.grids[g[1]].position);
            let theta = (q[1] - p[1]).atan2(q[0] - p[0]);
            let (c, s, nx) = (theta.cos(), theta.sin(), f_total / b);
            let want = [nx * c * c, nx * s * s, -nx * s * c, 0.0, 0.0, 0.0];
            for (got, w) in n.iter().zip(want) {
                assert!((got - w).abs() < 1e-8 * f_total / b, "element {eid}: {n:?}");
            }
        }
        let reaction: f64 = (0..=2).map(|j| sol.constraint_forces[(6 * id(0, j), 0)]).sum();
        assert!((reaction + f_total).abs() < 1e-8 * f_total);
        // The end moves by F L / (E b t).
        let u_end = sol.displacements[(6 * id(8, 1), 0)];
        assert!((u_end / (f_total * l / (AL.youngs_modulus * b * 0.01)) - 1.0).abs() < 1e-8, "{u_end}");
    }
}

/// Pure bending of a strip by an end moment M about y: every element carries a bending
/// moment of magnitude M/b along the strip and none across it (the invariants |M_x + M_y| = M/b and
/// M_x M_y − M_xy² = 0 in each element's axes), for quads and triangles.
#[test]
fn shell_resultants_of_a_strip_in_bending() {
    let (b, m_total) = (0.2, 50.0);
    for triangles in [false, true] {
        // Held at x = 0 in u and the slope θy, w at the two corners only (θx and the middle w free,
        // so the anticlastic curvature is free).
        let mut model = plate(8, 2, 1.0, b, Shell::isotropic(AL, 0.01), triangles, Support::Free);
        let id = |i: usize, j: usize| j * 9 + i;
        for j in 0..=2 {
            model.constraints.extend([(id(0, j), 0), (id(0, j), 4)]);
        }
        model.constraints.extend([(id(0, 0), 1), (id(0, 0), 2), (id(0, 2), 2)]);
        let mut f = faer::Mat::<f64>::zeros(6 * model.grids.len(), 1);
        for (j, share) in [0.25, 0.5, 0.25].iter().enumerate() {
            f[(6 * id(8, j) + 4, 0)] = share * m_total;
        }
        let sol = model.solve_static(f.as_ref()).unwrap();
        let r = model.shell_resultants(sol.displacements.as_ref()).unwrap();
        let want = m_total / b;
        for (eid, n) in &r {
            let (mx, my, mxy) = (n[3], n[4], n[5]);
            assert!(((mx + my).abs() / want - 1.0).abs() < 1e-6, "triangles {triangles}, element {eid}: {n:?}");
            assert!((mx * my - mxy * mxy).abs() < 1e-6 * want * want, "element {eid}: {n:?}");
            assert!(n[..3].iter().all(|v| v.abs() < 1e-6 * want), "element {eid}: {n:?}");
        }
    }
}
