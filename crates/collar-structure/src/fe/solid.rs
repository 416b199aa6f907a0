//! The 8-node hexahedral solid (trilinear, full 2 × 2 × 2 Gauss integration, consistent mass),
//! isotropic; the same formulation as CalculiX's and Abaqus's C3D8. Grids 1–4 go around one face,
//! 5–8 around the opposite face in the same sense, so that 1-2-3-4 is counter-clockwise seen from
//! 5-6-7-8 … in the isoparametric sense: the Jacobian must be positive at every Gauss point.
//! Only translations carry stiffness and mass (the rotations of grids joined only to solids are
//! constrained automatically).

use super::Material;
use faer::Mat;

const G: f64 = 0.577_350_269_189_625_8;
const CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Stiffness and mass (48 × 48 over 6 DOFs per grid, basic axes) of the hexahedron.
pub fn hexa_matrices(xyz: &[[f64; 3]; 8], mat: &Material) -> Result<(Mat<f64>, Mat<f64>), String> {
    if xyz.iter().flatten().any(|v| !v.is_finite()) {
        return Err("a grid position is not finite".into());
    }
    let (e, g, rho) = (mat.youngs_modulus, mat.shear_modulus, mat.density);
    if !(e.is_finite() && e > 0.0 && g.is_finite() && g > 0.0) {
        return Err(format!("E = {e} and G = {g} must be finite and > 0"));
    }
    let nu = mat.poisson_ratio();
    if !(-1.0 < nu && nu < 0.5) {
        return Err(format!("Poisson's ratio E/(2G) − 1 = {nu} is outside (−1, 0.5)"));
    }
    if !(rho.is_finite() && rho >= 0.0) {
        return Err(format!("density {rho} must be finite and ≥ 0"));
    }
    let lam = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let d = |i: usize, j: usize| -> f64 {
        match (i < 3, j < 3) {
            (true, true) => lam + if i == j { 2.0 * g } else { 0.0 },
            (false, false) if i == j => g,
            _ => 0.0,
        }
    };
    let mut k = Mat::<f64>::zeros(48, 48);
    let mut m = Mat::<f64>::zeros(48, 48);
    for &a in &[-G, G] {
        for &b in &[-G, G] {
            for &c in &[-G, G] {
                let mut n = [0.0; 8];
                let mut dn = [[0.0; 3]; 8];
                for (i, s) in CORNERS.iter().enumerate() {
                    let (fa, fb, fc) = (1.0 + s[0] * a, 1.0 + s[1] * b, 1.0 + s[2] * c);
                    n[i] = 0.125 * fa * fb * fc;
                    dn[i] = [0.125 * s[0] * fb * fc, 0.125 * s[1] * fa * fc, 0.125 * s[2] * fa * fb];
                }
                // J[r][c] = ∂x_c/∂ξ_r.
                let mut j = [[0.0; 3]; 3];
                for i in 0..8 {
                    for r in 0..3 {
                        for col in 0..3 {
                            j[r][col] += dn[i][r] * xyz[i][col];
                        }
                    }
                }
                let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
                    - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
                    + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
                if det.is_nan() || det <= 0.0 {
                    return Err("the element is inverted or badly distorted (non-positive Jacobian)".into());
                }
                let inv = [
                    [
                        (j[1][1] * j[2][2] - j[1][2] * j[2][1]) / det,
                        (j[0][2] * j[2][1] - j[0][1] * j[2][2]) / det,
                        (j[0][1] * j[1][2] - j[0][2] * j[1][1]) / det,
                    ],
                    [
                        (j[1][2] * j[2][0] - j[1][0] * j[2][2]) / det,
                        (j[0][0] * j[2][2] - j[0][2] * j[2][0]) / det,
                        (j[0][2] * j[1][0] - j[0][0] * j[1][2]) / det,
                    ],
                    [
                        (j[1][0] * j[2][1] - j[1][1] * j[2][0]) / det,
                        (j[0][1] * j[2][0] - j[0][0] * j[2][1]) / det,
                        (j[0][0] * j[1][1] - j[0][1] * j[1][0]) / det,
                    ],
                ];
                // Physical derivatives ∂N/∂x_c = Σ_r J⁻¹[c][r] ∂N/∂ξ_r.
                let dx: Vec<[f64; 3]> =
                    dn.iter().map(|d| std::array::from_fn(|col| (0..3).map(|r| inv[col][r] * d[r]).sum())).collect();
                // B (6 × 24): ε = [εxx, εyy, εzz, γxy, γyz, γzx].
                let mut bm = [[0.0; 24]; 6];
                for (i, d) in dx.iter().enumerate() {
                    bm[0][3 * i] = d[0];
                    bm[1][3 * i + 1] = d[1];
                    bm[2][3 * i + 2] = d[2];
                    bm[3][3 * i] = d[1];
                    bm[3][3 * i + 1] = d[0];
                    bm[4][3 * i + 1] = d[2];
                    bm[4][3 * i + 2] = d[1];
                    bm[5][3 * i] = d[2];
                    bm[5][3 * i + 2] = d[0];
                }
                let mut db = [[0.0; 24]; 6];
                for (r, row) in db.iter_mut().enumerate() {
                    for (col, v) in row.iter_mut().enumerate() {
                        *v = (0..6).map(|q| d(r, q) * bm[q][col]).sum();
                    }
                }
                for p in 0..24 {
                    for q in 0..24 {
                        let v: f64 = (0..6).map(|r| bm[r][p] * db[r][q]).sum();
                        k[(6 * (p / 3) + p % 3, 6 * (q / 3) + q % 3)] += v * det;
                    }
                }
                for p in 0..8 {
                    for q in 0..8 {
                        let v = rho * n[p] * n[q] * det;
                        for comp in 0..3 {
                            m[(6 * p + comp, 6 * q + comp)] += v;
                        }
                    }
                }
            }
        }
    }
    Ok((k, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube: six rigid-body modes among the translational DOFs, the right mass, and a
    /// uniaxial stretch giving σ = E ε with free lateral contraction (patch test).
    #[test]
    fn cube_is_exact_for_uniform_strain() {
        let mat = Material { youngs_modulus: 200e9, shear_modulus: 200e9 / 2.6, density: 7800.0 };
        let (a, b, c) = (0.3, 0.5, 0.7);
        let xyz: [[f64; 3]; 8] = std::array::from_fn(|i| {
            let s = CORNERS[i];
            [0.5 * a * (1.0 + s[0]), 0.5 * b * (1.0 + s[1]), 0.5 * c * (1.0 + s[2])]
        });
        let (k, m) = hexa_matrices(&xyz, &mat).unwrap();
        let tr: Vec<usize> = (0..8).flat_map(|i| (0..3).map(move |c| 6 * i + c)).collect();
        let kt = Mat::from_fn(24, 24, |i, j| k[(tr[i], tr[j])]);
        let ev = kt.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let top = ev.iter().copied().fold(0.0, f64::max);
        assert_eq!(ev.iter().filter(|e| e.abs() < 1e-10 * top).count(), 6, "{ev:?}");
        let total: f64 = (0..8).flat_map(|p| (0..8).map(move |q| (p, q))).map(|(p, q)| m[(6 * p, 6 * q)]).sum();
        assert!((total - 7800.0 * a * b * c).abs() < 1e-9 * total);
        // u = ε x, v = −ν ε y, w = −ν ε z: the nodal forces are σ on the x faces only.
        let (eps, nu) = (1e-4, mat.poisson_ratio());
        let mut u = Mat::<f64>::zeros(48, 1);
        for (i, p) in xyz.iter().enumerate() {
            u[(6 * i, 0)] = eps * p[0];
            u[(6 * i + 1, 0)] = -nu * eps * p[1];
            u[(6 * i + 2, 0)] = -nu * eps * p[2];
        }
        let f = &k * &u;
        let force_x: f64 = (0..8).filter(|&i| xyz[i][0] > 0.0).map(|i| f[(6 * i, 0)]).sum();
        assert!((force_x - mat.youngs_modulus * eps * b * c).abs() < 1e-9 * force_x);
        for i in 0..8 {
            assert!(f[(6 * i + 1, 0)].abs() < 1e-6 * force_x && f[(6 * i + 2, 0)].abs() < 1e-6 * force_x);
        }
    }
}
