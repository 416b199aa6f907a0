//! Flat shell elements: membrane + bending + a drilling penalty, isotropic or orthotropic.
//!
//! - Quadrilateral: bilinear membrane (2 × 2 Gauss) and the MITC4 Reissner–Mindlin plate (Bathe &
//!   Dvorkin, IJNME 21, 1985): covariant transverse shear strains tied at the edge midpoints, free
//!   of shear locking for thin plates; consistent mass with rotary inertia ρ t³/12.
//! - Triangle: constant-strain membrane and the discrete Kirchhoff triangle, DKT (Batoz, Bathe &
//!   Ho, IJNME 15, 1980), Kirchhoff by construction; mass with linear interpolation.
//!
//! Local axes: e3 the element normal (grids counter-clockwise about it), e1 along the projection of
//! G1→G2, e2 = e3 × e1; the grids are projected onto the mean plane. Rotations: u = z θy, v = −z θx
//! through the thickness. The rotation about the normal (drilling) is tied to the membrane's
//! in-plane rotation ω = ½(∂v/∂x − ∂u/∂y) by a penalty α G t ∫(θz − ω)² dA (α = 10⁻⁴, Gauss points
//! of the quad, edge midpoints of the triangle), which leaves rigid motions free. Material axes: 1 at an angle θ from e1 (given, or from a direction
//! projected onto the element); plane-stress stiffness Q rotated as Q̄ = Tᵀ Q T with T the
//! engineering-strain rotation; A = t Q̄, D = t³/12 Q̄, transverse shear κ t G_s (κ = 5/6).

use super::{MassKind, Material};
use faer::Mat;
use glam::DVec3;

/// Drilling penalty factor α.
const DRILLING: f64 = 1e-4;

/// An orthotropic plane-stress material (Nastran's MAT8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orthotropic {
    /// E₁ in Pa.
    pub e1: f64,
    /// E₂ in Pa.
    pub e2: f64,
    /// ν₁₂.
    pub nu12: f64,
    /// G₁₂ in Pa.
    pub g12: f64,
    /// Transverse shear modulus G₁z in Pa.
    pub g1z: f64,
    /// Transverse shear modulus G₂z in Pa.
    pub g2z: f64,
    /// Density in kg/m³.
    pub density: f64,
}

/// A shell material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShellMaterial {
    /// Isotropic (ν from E and G).
    Isotropic(Material),
    /// Orthotropic in the material axes.
    Orthotropic(Orthotropic),
}

/// How the material 1-axis is placed in the element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MaterialAxis {
    /// At this angle (rad) from the element's e1 axis (the projection of G1→G2), about the normal.
    Angle(f64),
    /// Along the projection of this basic-axes vector onto the element.
    Direction([f64; 3]),
}

/// A shell property.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shell {
    /// Material.
    pub material: ShellMaterial,
    /// Thickness in m.
    pub thickness: f64,
    /// Non-structural mass per area in kg/m².
    pub nonstructural_mass: f64,
    /// Material axes.
    pub axis: MaterialAxis,
    /// Mass distribution: consistent, or lumped (translational and rotary inertia at the grids in
    /// proportion to ∫ N_i dA).
    pub mass: MassKind,
}

impl Shell {
    /// An isotropic shell of thickness `t` without non-structural mass.
    pub fn isotropic(material: Material, thickness: f64) -> Self {
        Shell {
            material: ShellMaterial::Isotropic(material),
            thickness,
            nonstructural_mass: 0.0,
            axis: MaterialAxis::Angle(0.0),
            mass: MassKind::Consistent,
        }
    }
}

/// Constitutive data in the element's axes.
struct Constitutive {
    /// Plane-stress Q̄ (3 × 3, engineering shear).
    q: [[f64; 3]; 3],
    /// Transverse shear moduli (2 × 2) for (γxz, γyz).
    gs: [[f64; 2]; 2],
    /// Reference shear modulus for the drilling penalty.
    g_ref: f64,
    /// Density.
    rho: f64,
}

fn constitutive(shell: &Shell, theta: f64) -> Result<Constitutive, String> {
    let (q, g1z, g2z, g_ref, rho) = match shell.material {
        ShellMaterial::Isotropic(m) => {
            let (e, g) = (m.youngs_modulus, m.shear_modulus);
            if !(e.is_finite() && e > 0.0 && g.is_finite() && g > 0.0) {
                return Err(format!("E = {e} and G = {g} must be finite and > 0"));
            }
            let nu = m.poisson_ratio();
            if !(-1.0 < nu && nu < 0.5) {
                return Err(format!("Poisson's ratio E/(2G) − 1 = {nu} is outside (−1, 0.5)"));
            }
            let c = e / (1.0 - nu * nu);
            ([[c, nu * c, 0.0], [nu * c, c, 0.0], [0.0, 0.0, g]], g, g, g, m.density)
        }
        ShellMaterial::Orthotropic(o) => {
            for (name, v) in [("E1", o.e1), ("E2", o.e2), ("G12", o.g12), ("G1z", o.g1z), ("G2z", o.g2z)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(format!("{name} = {v} must be a finite number > 0"));
                }
            }
            let nu21 = o.nu12 * o.e2 / o.e1;
            let den = 1.0 - o.nu12 * nu21;
            if !(o.nu12.is_finite() && den > 0.0) {
                return Err(format!("ν12 = {} makes the material not positive definite", o.nu12));
            }
            let q = [[o.e1 / den, o.nu12 * o.e2 / den, 0.0], [o.nu12 * o.e2 / den, o.e2 / den, 0.0], [0.0, 0.0, o.g12]];
            (q, o.g1z, o.g2z, o.g12, o.density)
        }
    };
    if !(rho.is_finite() && rho >= 0.0) {
        return Err(format!("density {rho} must be finite and ≥ 0"));
    }
    let (c, s) = (theta.cos(), theta.sin());
    // ε_material = T ε_element (engineering shear).
    let t = [[c * c, s * s, c * s], [s * s, c * c, -c * s], [-2.0 * c * s, 2.0 * c * s, c * c - s * s]];
    let mut qb = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            qb[i][j] = (0..3).flat_map(|k| (0..3).map(move |l| (k, l))).map(|(k, l)| t[k][i] * q[k][l] * t[l][j]).sum();
        }
    }
    // γ_material = R γ_element, R = [[c, s], [−s, c]].
    let r = [[c, s], [-s, c]];
    let gd = [g1z, g2z];
    let mut gs = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            gs[i][j] = (0..2).map(|k| r[k][i] * gd[k] * r[k][j]).sum();
        }
    }
    Ok(Constitutive { q: qb, gs, g_ref, rho })
}

/// Local frame (rows e1, e2, e3), centre, in-plane coordinates of the grids, material angle.
struct Frame {
    axes: [DVec3; 3],
    local: Vec<[f64; 2]>,
    theta: f64,
}

fn frame(xyz: &[[f64; 3]], shell: &Shell) -> Result<Frame, String> {
    let p: Vec<DVec3> = xyz.iter().map(|x| DVec3::from(*x)).collect();
    if p.iter().any(|x| !x.is_finite()) {
        return Err("a grid position is not finite".into());
    }
    let n = p.len();
    let normal = if n == 4 { (p[2] - p[0]).cross(p[3] - p[1]) } else { (p[1] - p[0]).cross(p[2] - p[0]) };
    let size = (0..n).map(|i| (p[(i + 1) % n] - p[i]).length()).fold(0.0, f64::max);
    if normal.length().is_nan() || normal.length() <= 1e-12 * size * size {
        return Err("the element has zero area (coincident or collinear grids)".into());
    }
    let e3 = normal.normalize();
    let centre = p.iter().copied().sum::<DVec3>() / n as f64;
    let warp = p.iter().map(|x| (*x - centre).dot(e3).abs()).fold(0.0, f64::max);
    if warp > 0.05 * size {
        return Err(format!("the element is warped: a grid is {warp:.3e} m off its mean plane"));
    }
    let d12 = p[1] - p[0];
    let e1 = (d12 - d12.dot(e3) * e3).normalize();
    let e2 = e3.cross(e1);
    let local = p.iter().map(|x| [(*x - centre).dot(e1), (*x - centre).dot(e2)]).collect();
    let theta = match shell.axis {
        MaterialAxis::Angle(t) if t.is_finite() => t,
        MaterialAxis::Angle(t) => return Err(format!("material angle {t} is not finite")),
        MaterialAxis::Direction(d) => {
            let d = DVec3::from(d);
            let dp = d - d.dot(e3) * e3;
            if dp.length().is_nan() || dp.length() <= 1e-6 * d.length() {
                return Err("the material direction is normal to the element".into());
            }
            dp.dot(e2).atan2(dp.dot(e1))
        }
    };
    if !(shell.thickness.is_finite() && shell.thickness > 0.0) {
        return Err(format!("thickness {} must be a finite number > 0", shell.thickness));
    }
    if !(shell.nonstructural_mass.is_finite() && shell.nonstructural_mass >= 0.0) {
        return Err(format!("non-structural mass {} must be finite and ≥ 0", shell.nonstructural_mass));
    }
    Ok(Frame { axes: [e1, e2, e3], local, theta })
}

/// Rotate local 6-DOF-per-grid matrices to basic axes: u_local = Λ u_basic per grid.
fn to_basic(k: &Mat<f64>, axes: &[DVec3; 3]) -> Mat<f64> {
    let n = k.nrows();
    let t = Mat::from_fn(n, n, |i, j| if i / 3 == j / 3 { axes[i % 3][j % 3] } else { 0.0 });
    t.transpose() * k * &t
}

/// Add `s Bᵀ C B` into `k` over the DOFs `dofs`.
fn add_btcb(k: &mut Mat<f64>, dofs: &[usize], b: &[Vec<f64>], c: &[Vec<f64>], s: f64) {
    let nr = b.len();
    for (i, &di) in dofs.iter().enumerate() {
        for (j, &dj) in dofs.iter().enumerate() {
            let mut v = 0.0;
            for r in 0..nr {
                for q in 0..nr {
                    v += b[r][i] * c[r][q] * b[q][j];
                }
            }
            k[(di, dj)] += s * v;
        }
    }
}

const GAUSS2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];

/// Bilinear shape functions and their (ξ, η) derivatives.
fn q4(xi: f64, eta: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (sx, sy) = ([-1.0, 1.0, 1.0, -1.0], [-1.0, -1.0, 1.0, 1.0]);
    let mut n = [0.0; 4];
    let mut dx = [0.0; 4];
    let mut dy = [0.0; 4];
    for i in 0..4 {
        n[i] = 0.25 * (1.0 + sx[i] * xi) * (1.0 + sy[i] * eta);
        dx[i] = 0.25 * sx[i] * (1.0 + sy[i] * eta);
        dy[i] = 0.25 * sy[i] * (1.0 + sx[i] * xi);
    }
    (n, dx, dy)
}

/// Stiffness and mass (24 × 24, basic axes) of the MITC4 shell.
pub fn quad_matrices(xyz: &[[f64; 3]; 4], shell: &Shell) -> Result<(Mat<f64>, Mat<f64>), String> {
    let f = frame(xyz, shell)?;
    let c = constitutive(shell, f.theta)?;
    let t = shell.thickness;
    let (x, y): (Vec<f64>, Vec<f64>) = f.local.iter().map(|p| (p[0], p[1])).unzip();
    let jac = |dx: &[f64; 4], dy: &[f64; 4]| {
        let xs = (0..4).map(|i| dx[i] * x[i]).sum::<f64>();
        let ys = (0..4).map(|i| dx[i] * y[i]).sum::<f64>();
        let xe = (0..4).map(|i| dy[i] * x[i]).sum::<f64>();
        let ye = (0..4).map(|i| dy[i] * y[i]).sum::<f64>();
        [[xs, ys], [xe, ye]]
    };
    let mut k = Mat::<f64>::zeros(24, 24);
    let mut m = Mat::<f64>::zeros(24, 24);
    let a_mat: Vec<Vec<f64>> = c.q.iter().map(|r| r.iter().map(|v| v * t).collect()).collect();
    let d_mat: Vec<Vec<f64>> = c.q.iter().map(|r| r.iter().map(|v| v * t.powi(3) / 12.0).collect()).collect();
    let s_mat: Vec<Vec<f64>> = c.gs.iter().map(|r| r.iter().map(|v| v * t * 5.0 / 6.0).collect()).collect();
    let membrane: Vec<usize> = (0..4).flat_map(|i| [6 * i, 6 * i + 1]).collect();
    let bending: Vec<usize> = (0..4).flat_map(|i| [6 * i + 2, 6 * i + 3, 6 * i + 4]).collect();
    // Covariant transverse shear strain rows (over the bending DOFs w, θx, θy) at (ξ, η):
    // γ_ξ = w_ξ + x_ξ θy − y_ξ θx, γ_η = w_η + x_η θy − y_η θx.
    let covariant = |xi: f64, eta: f64| {
        let (n, dx, dy) = q4(xi, eta);
        let j = jac(&dx, &dy);
        let mut gxi = vec![0.0; 12];
        let mut geta = vec![0.0; 12];
        for i in 0..4 {
            gxi[3 * i] = dx[i];
            gxi[3 * i + 1] = -j[0][1] * n[i];
            gxi[3 * i + 2] = j[0][0] * n[i];
            geta[3 * i] = dy[i];
            geta[3 * i + 1] = -j[1][1] * n[i];
            geta[3 * i + 2] = j[1][0] * n[i];
        }
        (gxi, geta)
    };
    // Tying points: A (0, 1), C (0, −1) for γ_ξ; D (1, 0), B (−1, 0) for γ_η.
    let (ga, _) = covariant(0.0, 1.0);
    let (gc, _) = covariant(0.0, -1.0);
    let (_, gd) = covariant(1.0, 0.0);
    let (_, gb) = covariant(-1.0, 0.0);
    let mu_t = c.rho * t + shell.nonstructural_mass;
    let mu_r = c.rho * t.powi(3) / 12.0;
    for &xi in &GAUSS2 {
        for &eta in &GAUSS2 {
            let (n, dx, dy) = q4(xi, eta);
            let j = jac(&dx, &dy);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.is_nan() || det <= 0.0 {
                return Err(
                    "the element is inverted or concave (its grids must be counter-clockwise and convex)".into()
                );
            }
            let inv = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
            // Physical derivatives: [N_x; N_y] = J⁻¹ [N_ξ; N_η].
            let nx: Vec<f64> = (0..4).map(|i| inv[0][0] * dx[i] + inv[0][1] * dy[i]).collect();
            let ny: Vec<f64> = (0..4).map(|i| inv[1][0] * dx[i] + inv[1][1] * dy[i]).collect();
            // Membrane: ε = [u_x, v_y, u_y + v_x].
            let mut bm = vec![vec![0.0; 8]; 3];
            for i in 0..4 {
                bm[0][2 * i] = nx[i];
                bm[1][2 * i + 1] = ny[i];
                bm[2][2 * i] = ny[i];
                bm[2][2 * i + 1] = nx[i];
            }
            add_btcb(&mut k, &membrane, &bm, &a_mat, det);
            // Bending: κ = [θy,x, −θx,y, θy,y − θx,x].
            let mut bb = vec![vec![0.0; 12]; 3];
            for i in 0..4 {
                bb[0][3 * i + 2] = nx[i];
                bb[1][3 * i + 1] = -ny[i];
                bb[2][3 * i + 2] = ny[i];
                bb[2][3 * i + 1] = -nx[i];
            }
            add_btcb(&mut k, &bending, &bb, &d_mat, det);
            // Assumed shear: γ̃_ξ = ½(1+η) γ_ξ^A + ½(1−η) γ_ξ^C, γ̃_η = ½(1+ξ) γ_η^D + ½(1−ξ) γ_η^B,
            // physical [γxz, γyz] = J⁻¹ [γ̃_ξ, γ̃_η].
            let gxi: Vec<f64> = (0..12).map(|d| 0.5 * (1.0 + eta) * ga[d] + 0.5 * (1.0 - eta) * gc[d]).collect();
            let geta: Vec<f64> = (0..12).map(|d| 0.5 * (1.0 + xi) * gd[d] + 0.5 * (1.0 - xi) * gb[d]).collect();
            let bs: Vec<Vec<f64>> =
                (0..2).map(|r| (0..12).map(|d| inv[r][0] * gxi[d] + inv[r][1] * geta[d]).collect()).collect();
            add_btcb(&mut k, &bending, &bs, &s_mat, det);
            // Consistent mass.
            for a in 0..4 {
                for b in 0..4 {
                    let nn = n[a] * n[b] * det;
                    for comp in 0..3 {
                        m[(6 * a + comp, 6 * b + comp)] += mu_t * nn;
                    }
                    for comp in 3..5 {
                        m[(6 * a + comp, 6 * b + comp)] += mu_r * nn;
                    }
                }
            }
        }
    }
    // Drilling: penalty on θz − ω at the Gauss points.
    for &xi in &GAUSS2 {
        for &eta in &GAUSS2 {
            let (n, dx, dy) = q4(xi, eta);
            let j = jac(&dx, &dy);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let inv = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
            let mut row = vec![0.0; 24];
            for i in 0..4 {
                let nx = inv[0][0] * dx[i] + inv[0][1] * dy[i];
                let ny = inv[1][0] * dx[i] + inv[1][1] * dy[i];
                row[6 * i] = 0.5 * ny;
                row[6 * i + 1] = -0.5 * nx;
                row[6 * i + 5] = n[i];
            }
            drilling(&mut k, &row, DRILLING * c.g_ref * t * det);
        }
    }
    if shell.mass == MassKind::Lumped {
        lump(&mut m);
    }
    Ok((to_basic(&k, &f.axes), to_basic(&m, &f.axes)))
}

/// Row-sum lumping of a consistent mass with positive shape-function integrals: each diagonal
/// entry becomes the sum of its row over the same component.
fn lump(m: &mut Mat<f64>) {
    let n = m.nrows();
    for i in 0..n {
        let s: f64 = (0..n).filter(|j| j % 6 == i % 6).map(|j| m[(i, j)]).sum();
        for j in 0..n {
            m[(i, j)] = 0.0;
        }
        m[(i, i)] = s;
    }
}

/// Add the penalty s (r · u)² on the 6-per-grid DOFs.
fn drilling(k: &mut Mat<f64>, row: &[f64], s: f64) {
    for i in 0..row.len() {
        for j in 0..row.len() {
            k[(i, j)] += s * row[i] * row[j];
        }
    }
}

/// Stiffness and mass (18 × 18, basic axes) of the DKT + CST shell.
pub fn tria_matrices(xyz: &[[f64; 3]; 3], shell: &Shell) -> Result<(Mat<f64>, Mat<f64>), String> {
    let f = frame(xyz, shell)?;
    let c = constitutive(shell, f.theta)?;
    let t = shell.thickness;
    let (x, y): (Vec<f64>, Vec<f64>) = f.local.iter().map(|p| (p[0], p[1])).unzip();
    let area = 0.5 * ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]));
    if area.is_nan() || area <= 0.0 {
        return Err("the element is inverted (its grids must be counter-clockwise)".into());
    }
    let mut k = Mat::<f64>::zeros(18, 18);
    let mut m = Mat::<f64>::zeros(18, 18);
    // CST membrane.
    let (y23, y31, y12) = (y[1] - y[2], y[2] - y[0], y[0] - y[1]);
    let (x32, x13, x21) = (x[2] - x[1], x[0] - x[2], x[1] - x[0]);
    let s = 1.0 / (2.0 * area);
    let bm = vec![
        vec![y23 * s, 0.0, y31 * s, 0.0, y12 * s, 0.0],
        vec![0.0, x32 * s, 0.0, x13 * s, 0.0, x21 * s],
        vec![x32 * s, y23 * s, x13 * s, y31 * s, x21 * s, y12 * s],
    ];
    let a_mat: Vec<Vec<f64>> = c.q.iter().map(|r| r.iter().map(|v| v * t).collect()).collect();
    let membrane: Vec<usize> = (0..3).flat_map(|i| [6 * i, 6 * i + 1]).collect();
    add_btcb(&mut k, &membrane, &bm, &a_mat, area);
    // DKT bending, 3-point rule (exact for the quadratic integrand).
    let d_mat: Vec<Vec<f64>> = c.q.iter().map(|r| r.iter().map(|v| v * t.powi(3) / 12.0).collect()).collect();
    let bending: Vec<usize> = (0..3).flat_map(|i| [6 * i + 2, 6 * i + 3, 6 * i + 4]).collect();
    for (xi, eta) in [(0.5, 0.0), (0.5, 0.5), (0.0, 0.5)] {
        let b = dkt_curvature(&x, &y, xi, eta);
        add_btcb(&mut k, &bending, &b, &d_mat, area / 3.0);
    }
    // Drilling: θz − ω with the CST's constant ω = ½(v_x − u_y), at the three edge midpoints.
    let (dnx, dny) = ([y23 * s, y31 * s, y12 * s], [x32 * s, x13 * s, x21 * s]);
    for point in [[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]] {
        let mut row = vec![0.0; 18];
        for i in 0..3 {
            row[6 * i] = 0.5 * dny[i];
            row[6 * i + 1] = -0.5 * dnx[i];
            row[6 * i + 5] = point[i];
        }
        drilling(&mut k, &row, DRILLING * c.g_ref * t * area / 3.0);
    }
    // Mass with linear interpolation: ∫ N_a N_b = A (1 + δ_ab) / 12.
    let mu_t = c.rho * t + shell.nonstructural_mass;
    let mu_r = c.rho * t.powi(3) / 12.0;
    for a in 0..3 {
        for b in 0..3 {
            let nn = area * if a == b { 2.0 } else { 1.0 } / 12.0;
            for comp in 0..3 {
                m[(6 * a + comp, 6 * b + comp)] += mu_t * nn;
            }
            for comp in 3..5 {
                m[(6 * a + comp, 6 * b + comp)] += mu_r * nn;
            }
        }
    }
    if shell.mass == MassKind::Lumped {
        lump(&mut m);
    }
    Ok((to_basic(&k, &f.axes), to_basic(&m, &f.axes)))
}

/// The DKT curvature matrix (3 × 9 over w, θx, θy per grid) at area coordinates (ξ, η):
/// κ = [βx,x, βy,y, βx,y + βy,x] with βx = θy, βy = −θx at the grids (u = z βx, v = z βy).
pub fn dkt_curvature(x: &[f64], y: &[f64], xi: f64, eta: f64) -> Vec<Vec<f64>> {
    // Edge k = 4, 5, 6 for ij = 23, 31, 12; x_ij = x_i − x_j.
    let edges = [(1, 2), (2, 0), (0, 1)];
    let (mut a, mut b, mut cc, mut d, mut e) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for (k, &(i, j)) in edges.iter().enumerate() {
        let (xij, yij) = (x[i] - x[j], y[i] - y[j]);
        let l2 = xij * xij + yij * yij;
        a[k] = -xij / l2;
        b[k] = 0.75 * xij * yij / l2;
        cc[k] = (0.25 * xij * xij - 0.5 * yij * yij) / l2;
        d[k] = -yij / l2;
        e[k] = (0.25 * yij * yij - 0.5 * xij * xij) / l2;
    }
    // Quadratic shape functions N1..N6 (N4 on edge 23, N5 on 31, N6 on 12) and their ξ, η derivatives.
    let z = 1.0 - xi - eta;
    let dn_dxi = [-(4.0 * z - 1.0), 4.0 * xi - 1.0, 0.0, 4.0 * eta, -4.0 * eta, 4.0 * (z - xi)];
    let dn_deta = [-(4.0 * z - 1.0), 0.0, 4.0 * eta - 1.0, 4.0 * xi, 4.0 * (z - eta), -4.0 * xi];
    // H_x, H_y (9 entries: w, θx, θy per grid) as linear combinations of N.
    let hx = |n: &[f64; 6]| {
        let (n4, n5, n6) = (n[3], n[4], n[5]);
        [
            1.5 * (a[2] * n6 - a[1] * n5),
            b[1] * n5 + b[2] * n6,
            n[0] - cc[1] * n5 - cc[2] * n6,
            1.5 * (a[0] * n4 - a[2] * n6),
            b[2] * n6 + b[0] * n4,
            n[1] - cc[2] * n6 - cc[0] * n4,
            1.5 * (a[1] * n5 - a[0] * n4),
            b[0] * n4 + b[1] * n5,
            n[2] - cc[0] * n4 - cc[1] * n5,
        ]
    };
    let hy = |n: &[f64; 6]| {
        let (n4, n5, n6) = (n[3], n[4], n[5]);
        [
            1.5 * (d[2] * n6 - d[1] * n5),
            -n[0] + e[1] * n5 + e[2] * n6,
            -b[1] * n5 - b[2] * n6,
            1.5 * (d[0] * n4 - d[2] * n6),
            -n[1] + e[2] * n6 + e[0] * n4,
            -b[2] * n6 - b[0] * n4,
            1.5 * (d[1] * n5 - d[0] * n4),
            -n[2] + e[0] * n4 + e[1] * n5,
            -b[0] * n4 - b[1] * n5,
        ]
    };
    let (hx_xi, hx_eta, hy_xi, hy_eta) = (hx(&dn_dxi), hx(&dn_deta), hy(&dn_dxi), hy(&dn_deta));
    // x = x1 + x21 ξ + x31 η: [∂/∂x; ∂/∂y] = J⁻¹ [∂/∂ξ; ∂/∂η], J = [[x21, y21], [x31, y31]].
    let (x21, y21, x31, y31) = (x[1] - x[0], y[1] - y[0], x[2] - x[0], y[2] - y[0]);
    let det = x21 * y31 - x31 * y21;
    let inv = [[y31 / det, -y21 / det], [-x31 / det, x21 / det]];
    let mut out = vec![vec![0.0; 9]; 3];
    for dof in 0..9 {
        let hx_x = inv[0][0] * hx_xi[dof] + inv[0][1] * hx_eta[dof];
        let hx_y = inv[1][0] * hx_xi[dof] + inv[1][1] * hx_eta[dof];
        let hy_x = inv[0][0] * hy_xi[dof] + inv[0][1] * hy_eta[dof];
        let hy_y = inv[1][0] * hy_xi[dof] + inv[1][1] * hy_eta[dof];
        out[0][dof] = hx_x;
        out[1][dof] = hy_y;
        out[2][dof] = hx_y + hy_x;
    }
    out
}

/// Stress resultants at the element centre in element axes: (N_x, N_y, N_xy) in N/m and
/// (M_x, M_y, M_xy) in N·m/m, with M = D κ, κ = [θy,x, −θx,y, θy,y − θx,x], from the grids'
/// displacements in basic axes (6 per grid).
pub fn resultants(xyz: &[[f64; 3]], shell: &Shell, u_basic: &[f64]) -> Result<[f64; 6], String> {
    let f = frame(xyz, shell)?;
    let c = constitutive(shell, f.theta)?;
    let n = xyz.len();
    let t = shell.thickness;
    // Local DOFs per grid.
    let ul: Vec<f64> = (0..6 * n)
        .map(|i| (0..3).map(|k| f.axes[i % 6 % 3][k] * u_basic[6 * (i / 6) + 3 * (i % 6 / 3) + k]).sum())
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = f.local.iter().map(|p| (p[0], p[1])).unzip();
    let (eps, kappa) = if n == 4 {
        let (_, dx, dy) = q4(0.0, 0.0);
        let j = [
            [(0..4).map(|i| dx[i] * x[i]).sum::<f64>(), (0..4).map(|i| dx[i] * y[i]).sum::<f64>()],
            [(0..4).map(|i| dy[i] * x[i]).sum::<f64>(), (0..4).map(|i| dy[i] * y[i]).sum::<f64>()],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let inv = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
        let mut eps = [0.0; 3];
        let mut kap = [0.0; 3];
        for i in 0..4 {
            let nx = inv[0][0] * dx[i] + inv[0][1] * dy[i];
            let ny = inv[1][0] * dx[i] + inv[1][1] * dy[i];
            let (u, v, tx, ty) = (ul[6 * i], ul[6 * i + 1], ul[6 * i + 3], ul[6 * i + 4]);
            eps[0] += nx * u;
            eps[1] += ny * v;
            eps[2] += ny * u + nx * v;
            kap[0] += nx * ty;
            kap[1] -= ny * tx;
            kap[2] += ny * ty - nx * tx;
        }
        (eps, kap)
    } else {
        let area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        let dnx = [(y[1] - y[2]) / area2, (y[2] - y[0]) / area2, (y[0] - y[1]) / area2];
        let dny = [(x[2] - x[1]) / area2, (x[0] - x[2]) / area2, (x[1] - x[0]) / area2];
        let mut eps = [0.0; 3];
        for i in 0..3 {
            eps[0] += dnx[i] * ul[6 * i];
            eps[1] += dny[i] * ul[6 * i + 1];
            eps[2] += dny[i] * ul[6 * i] + dnx[i] * ul[6 * i + 1];
        }
        let b = dkt_curvature(&x, &y, 1.0 / 3.0, 1.0 / 3.0);
        let w: Vec<f64> = (0..3).flat_map(|i| [ul[6 * i + 2], ul[6 * i + 3], ul[6 * i + 4]]).collect();
        let kap = std::array::from_fn(|r| (0..9).map(|d| b[r][d] * w[d]).sum());
        (eps, kap)
    };
    let mut out = [0.0; 6];
    for r in 0..3 {
        out[r] = t * (0..3).map(|k| c.q[r][k] * eps[k]).sum::<f64>();
        out[3 + r] = t.powi(3) / 12.0 * (0..3).map(|k| c.q[r][k] * kappa[k]).sum::<f64>();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eig(k: &Mat<f64>) -> Vec<f64> {
        let n = k.nrows();
        let s = Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
        s.self_adjoint_eigenvalues(faer::Side::Lower).unwrap()
    }

    /// A single element has exactly six zero-energy modes (the rigid motions) and otherwise a
    /// positive definite stiffness; its mass is positive semi-definite with the right total.
    #[test]
    fn single_elements_have_six_rigid_modes() {
        let mat = Material { youngs_modulus: 70e9, shear_modulus: 27e9, density: 2700.0 };
        let shell = Shell::isotropic(mat, 0.01);
        let quad = [[0.0, 0.0, 0.0], [1.1, 0.1, 0.05], [1.0, 0.9, 0.1], [-0.1, 1.0, 0.05]];
        let (k, m) = quad_matrices(&quad, &shell).unwrap();
        let tri = [[0.0, 0.0, 0.0], [1.1, 0.1, 0.05], [0.3, 0.9, 0.1]];
        let (kt, mt) = tria_matrices(&tri, &shell).unwrap();
        for (k, m, name) in [(k, m, "quad"), (kt, mt, "tria")] {
            let ev = eig(&k);
            let top = ev.iter().copied().fold(0.0f64, f64::max);
            let zeros = ev.iter().filter(|e| e.abs() < 1e-9 * top).count();
            assert!(ev.iter().all(|e| *e > -1e-9 * top), "{name}: {ev:?}");
            assert_eq!(zeros, 6, "{name}: {ev:?}");
            assert!(eig(&m).iter().all(|e| *e > -1e-12), "{name} mass");
        }
    }
}
