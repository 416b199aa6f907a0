//! Rods (axial and torsional stiffness only, Nastran's CROD). Scalar springs and dampers are
//! assembled directly from their coefficient (see [`super::Element::Spring`]).
//!
//! In basic axes with e the unit axis from A to B: K = (E A / L) [[e eᵀ, −e eᵀ], [−e eᵀ, e eᵀ]]
//! on the translations and (G J / L) likewise on the rotations. The mass μ = ρ A + m_ns per length is
//! translational in all three directions: consistent (μL/6)[[2I, I], [I, 2I]] or lumped (μL/2) I at
//! each end; like Nastran's CROD the rod carries no rotary inertia.

use super::{MassKind, Material};
use faer::Mat;
use glam::DVec3;

/// Stiffness and mass (12 × 12, basic axes) of a rod from `a` to `b`.
pub fn rod_matrices(
    a: [f64; 3],
    b: [f64; 3],
    mat: &Material,
    area: f64,
    torsion: f64,
    nonstructural_mass: f64,
    mass: MassKind,
) -> Result<(Mat<f64>, Mat<f64>), String> {
    let d = DVec3::from(b) - DVec3::from(a);
    let l = d.length();
    if !(l.is_finite() && l > 0.0) {
        return Err(format!("zero or non-finite length ({l})"));
    }
    if !(area.is_finite() && area > 0.0) {
        return Err(format!("area A = {area} must be a finite number > 0"));
    }
    if !(torsion.is_finite() && torsion >= 0.0) {
        return Err(format!("torsion constant J = {torsion} must be finite and ≥ 0"));
    }
    if !(mat.youngs_modulus.is_finite() && mat.youngs_modulus > 0.0) {
        return Err(format!("E = {} must be a finite number > 0", mat.youngs_modulus));
    }
    if torsion > 0.0 && !(mat.shear_modulus.is_finite() && mat.shear_modulus > 0.0) {
        return Err(format!("G = {} must be a finite number > 0 for a rod with torsion", mat.shear_modulus));
    }
    if !(mat.density.is_finite() && mat.density >= 0.0 && nonstructural_mass.is_finite() && nonstructural_mass >= 0.0) {
        return Err("density and non-structural mass must be finite and ≥ 0".into());
    }
    let e = (d / l).to_array();
    let (ka, kt) = (mat.youngs_modulus * area / l, if torsion > 0.0 { mat.shear_modulus * torsion / l } else { 0.0 });
    let k = Mat::from_fn(12, 12, |i, j| {
        let (ci, cj) = (i % 6, j % 6);
        if (ci < 3) != (cj < 3) {
            return 0.0;
        }
        let sign = if i / 6 == j / 6 { 1.0 } else { -1.0 };
        let s = if ci < 3 { ka } else { kt };
        sign * s * e[ci % 3] * e[cj % 3]
    });
    let mu = (mat.density * area + nonstructural_mass) * l;
    let m = Mat::from_fn(12, 12, |i, j| {
        let (ci, cj) = (i % 6, j % 6);
        if ci >= 3 || ci != cj {
            return 0.0;
        }
        match (mass, i / 6 == j / 6) {
            (MassKind::Consistent, true) => mu / 3.0,
            (MassKind::Consistent, false) => mu / 6.0,
            (MassKind::Lumped, true) => mu / 2.0,
            (MassKind::Lumped, false) => 0.0,
        }
    });
    Ok((k, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An inclined rod: the axial stiffness EA/L along its axis, nothing across it; mass μL in
    /// every direction for both distributions.
    #[test]
    fn rod_matrices_are_axial_and_conserve_mass() {
        let mat = Material { youngs_modulus: 2e11, shear_modulus: 8e10, density: 7800.0 };
        let (a, b) = ([0.0, 0.0, 0.0], [3.0, 4.0, 0.0]);
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let (k, m) = rod_matrices(a, b, &mat, 1e-4, 2e-8, 0.5, kind).unwrap();
            // Stretch along the axis by δ: f = EA/L δ.
            let e = [0.6, 0.8, 0.0];
            let mut u = Mat::<f64>::zeros(12, 1);
            for c in 0..3 {
                u[(6 + c, 0)] = 1e-3 * e[c];
            }
            let f = &k * &u;
            let want = 2e11 * 1e-4 / 5.0 * 1e-3;
            for c in 0..3 {
                assert!((f[(6 + c, 0)] - want * e[c]).abs() < 1e-9 * want);
            }
            // A transverse motion is free.
            let mut t = Mat::<f64>::zeros(12, 1);
            t[(6, 0)] = -0.8;
            t[(7, 0)] = 0.6;
            assert!((&k * &t).norm_max() < 1e-6);
            // Torsion G J / L.
            let mut r = Mat::<f64>::zeros(12, 1);
            for c in 0..3 {
                r[(9 + c, 0)] = e[c];
            }
            let mt = &k * &r;
            assert!((mt[(9, 0)] - 8e10 * 2e-8 / 5.0 * 0.6).abs() < 1e-9);
            // Rigid translation: total mass (7800·1e-4 + 0.5)·5 in each direction.
            let mut rigid = Mat::<f64>::zeros(12, 1);
            rigid[(2, 0)] = 1.0;
            rigid[(8, 0)] = 1.0;
            let total = (rigid.transpose() * &m * &rigid)[(0, 0)];
            assert!((total - (0.78 + 0.5) * 5.0).abs() < 1e-12);
        }
    }
}
