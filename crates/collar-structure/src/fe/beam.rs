//! The 3-D beam: two nodes, six DOFs each, stiffness and consistent mass in local axes, rotated to
//! the basic axes. Euler–Bernoulli (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968,
//! §5.6 and §11.3) or, with shear factors, Timoshenko with the interdependent interpolation of
//! Friedman & Kosmatka (Computers & Structures 47(3), 1993): Φ = 12 E I / (κ G A L²), stiffness
//! and translational plus rotary consistent mass in closed form, reducing to Euler–Bernoulli at
//! Φ = 0.
//!
//! Local axes: x from grid A to grid B; the orientation vector v lies in the local xy plane:
//! z = x × v / |x × v|, y = z × x. Bending in the local xy plane uses I_z (DOFs v, θz), in the
//! local xz plane I_y (DOFs w, θy, with θy = −dw/dx); torsion G J; the mass includes the
//! non-structural mass per length and the polar inertia ρ (I_y + I_z) for torsion.
//!
//! End offsets w_A, w_B (Nastran's WA, WB) join each grid rigidly to the beam's end:
//! u_end = u_grid + θ_grid × w, θ_end = θ_grid; the beam axis runs between the offset ends.
//! Lumped mass puts half the translational mass and half the torsional inertia at each end.

use super::{BeamSection, MassKind, Material};
use faer::Mat;
use glam::DVec3;

/// Add `s · block` on the rows and columns `dofs`.
fn put<const N: usize>(a: &mut Mat<f64>, dofs: [usize; N], block: [[f64; N]; N], s: f64) {
    for (i, &di) in dofs.iter().enumerate() {
        for (j, &dj) in dofs.iter().enumerate() {
            a[(di, dj)] += s * block[i][j];
        }
    }
}

/// Local stiffness and consistent mass (12 × 12, DOFs (u, v, w, θx, θy, θz) at A then B).
pub fn local_matrices(length: f64, mat: &Material, sec: &BeamSection) -> (Mat<f64>, Mat<f64>) {
    let (l, l2) = (length, length * length);
    let (e, g, rho) = (mat.youngs_modulus, mat.shear_modulus, mat.density);
    let mut k = Mat::<f64>::zeros(12, 12);
    let mut m = Mat::<f64>::zeros(12, 12);
    let bar = [[1.0, -1.0], [-1.0, 1.0]];
    put(&mut k, [0, 6], bar, e * sec.area / l);
    put(&mut k, [3, 9], bar, g * sec.torsion / l);
    // Bending in xy (v, θz: s = +1, shear along y, I_z) and in xz (w, θy: s = −1 as θy = −w',
    // shear along z, I_y).
    let (ky, kz) = sec.shear_factors.unwrap_or((f64::INFINITY, f64::INFINITY));
    let mu = rho * sec.area + sec.nonstructural_mass;
    let link = [[2.0, 1.0], [1.0, 2.0]];
    put(&mut m, [0, 6], link, mu * l / 6.0);
    put(&mut m, [3, 9], link, rho * (sec.iy + sec.iz) * l / 6.0);
    for (dofs, i, kappa, s) in [([1, 5, 7, 11], sec.iz, ky, 1.0), ([2, 4, 8, 10], sec.iy, kz, -1.0)] {
        let phi = 12.0 * e * i / (kappa * g * sec.area * l2); // 0 for Euler–Bernoulli (κ = ∞)
        let kb = [
            [12.0, s * 6.0 * l, -12.0, s * 6.0 * l],
            [s * 6.0 * l, (4.0 + phi) * l2, -s * 6.0 * l, (2.0 - phi) * l2],
            [-12.0, -s * 6.0 * l, 12.0, -s * 6.0 * l],
            [s * 6.0 * l, (2.0 - phi) * l2, -s * 6.0 * l, (4.0 + phi) * l2],
        ];
        put(&mut k, dofs, kb, e * i / ((1.0 + phi) * l2 * l));
        let p2 = phi * phi;
        let (m11, m12, m13) = (
            13.0 / 35.0 + 0.7 * phi + p2 / 3.0,
            11.0 / 210.0 + 11.0 * phi / 120.0 + p2 / 24.0,
            9.0 / 70.0 + 0.3 * phi + p2 / 6.0,
        );
        let (m14, m22, m24) = (
            13.0 / 420.0 + 3.0 * phi / 40.0 + p2 / 24.0,
            1.0 / 105.0 + phi / 60.0 + p2 / 120.0,
            1.0 / 140.0 + phi / 60.0 + p2 / 120.0,
        );
        let mt = [
            [m11, s * m12 * l, m13, -s * m14 * l],
            [s * m12 * l, m22 * l2, s * m14 * l, -m24 * l2],
            [m13, s * m14 * l, m11, -s * m12 * l],
            [-s * m14 * l, -m24 * l2, -s * m12 * l, m22 * l2],
        ];
        put(&mut m, dofs, mt, mu * l / ((1.0 + phi) * (1.0 + phi)));
        if sec.shear_factors.is_some() {
            // Rotary inertia ρ I of the section.
            let (r12, r22, r24) =
                (0.1 - 0.5 * phi, 2.0 / 15.0 + phi / 6.0 + p2 / 3.0, -1.0 / 30.0 - phi / 6.0 + p2 / 6.0);
            let mr = [
                [1.2, s * r12 * l, -1.2, s * r12 * l],
                [s * r12 * l, r22 * l2, -s * r12 * l, r24 * l2],
                [-1.2, -s * r12 * l, 1.2, -s * r12 * l],
                [s * r12 * l, r24 * l2, -s * r12 * l, r22 * l2],
            ];
            put(&mut m, dofs, mr, rho * i / ((1.0 + phi) * (1.0 + phi) * l));
        }
    }
    (k, m)
}

/// Lumped local mass: half the translational mass and half the torsional inertia at each end.
pub fn lumped_local_mass(length: f64, mat: &Material, sec: &BeamSection) -> Mat<f64> {
    let half = 0.5 * (mat.density * sec.area + sec.nonstructural_mass) * length;
    let torsion = 0.5 * mat.density * (sec.iy + sec.iz) * length;
    Mat::from_fn(12, 12, |i, j| match (i == j, i % 6) {
        (true, 0..=2) => half,
        (true, 3) => torsion,
        _ => 0.0,
    })
}

/// The 12 × 12 map from grid DOFs to beam-end DOFs for end offsets w_A, w_B (basic axes):
/// u_end = u_grid − [w]× θ_grid.
pub fn offset_transform(offsets: [[f64; 3]; 2]) -> Mat<f64> {
    let mut s = Mat::<f64>::identity(12, 12);
    for (end, w) in offsets.iter().enumerate() {
        let o = 6 * end;
        // −[w]× = [[0, w_z, −w_y], [−w_z, 0, w_x], [w_y, −w_x, 0]]
        let skew = [[0.0, w[2], -w[1]], [-w[2], 0.0, w[0]], [w[1], -w[0], 0.0]];
        for i in 0..3 {
            for j in 0..3 {
                s[(o + i, o + 3 + j)] = skew[i][j];
            }
        }
    }
    s
}

/// Local stiffness, local mass and the grid-to-local map.
type LocalMatrices = (Mat<f64>, Mat<f64>, Mat<f64>);

/// Local stiffness, local mass and the 12 × 12 map T from the grids' basic-axes DOFs to the beam's
/// local end DOFs (offsets included).
fn local_and_transform(
    a: [f64; 3],
    b: [f64; 3],
    orientation: [f64; 3],
    offsets: [[f64; 3]; 2],
    mat: &Material,
    sec: &BeamSection,
    mass: MassKind,
) -> Result<LocalMatrices, String> {
    if offsets.iter().flatten().any(|w| !w.is_finite()) {
        return Err(format!("offsets {offsets:?} are not finite"));
    }
    let (a, b) = (DVec3::from(a) + DVec3::from(offsets[0]), DVec3::from(b) + DVec3::from(offsets[1]));
    let v = DVec3::from(orientation);
    let d = b - a;
    let l = d.length();
    if !(l.is_finite() && l > 0.0) {
        return Err(format!("zero or non-finite length ({l})"));
    }
    let x = d / l;
    let z = x.cross(v);
    let zl = z.length();
    if zl.is_nan() || zl <= 1e-9 * v.length().max(f64::MIN_POSITIVE) {
        return Err("the orientation vector is parallel to the beam (or zero)".into());
    }
    let z = z.normalize();
    let y = z.cross(x);
    let positive = [
        ("E", mat.youngs_modulus),
        ("G", mat.shear_modulus),
        ("A", sec.area),
        ("I_y", sec.iy),
        ("I_z", sec.iz),
        ("J", sec.torsion),
    ];
    if let Some((name, v)) = positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        return Err(format!("{name} = {v} must be a finite number > 0"));
    }
    if let Some((a, b)) = sec.shear_factors
        && !(a.is_finite() && a > 0.0 && b.is_finite() && b > 0.0)
    {
        return Err(format!("shear factors must be finite and > 0, got ({a}, {b})"));
    }
    if !(mat.density.is_finite()
        && mat.density >= 0.0
        && sec.nonstructural_mass.is_finite()
        && sec.nonstructural_mass >= 0.0)
    {
        return Err("density and non-structural mass must be finite and ≥ 0".into());
    }
    let (kl, mut ml) = local_matrices(l, mat, sec);
    if mass == MassKind::Lumped {
        ml = lumped_local_mass(l, mat, sec);
    }
    // T = diag(λ, λ, λ, λ) with the rows of λ the local axes: local = λ · basic.
    let lam = [x, y, z];
    let t = Mat::from_fn(12, 12, |i, j| if i / 3 == j / 3 { lam[i % 3][j % 3] } else { 0.0 });
    let t = if offsets.iter().flatten().any(|w| *w != 0.0) { t * offset_transform(offsets) } else { t };
    Ok((kl, ml, t))
}

/// Local stiffness and the map from the grids' basic-axes DOFs to the local end DOFs.
pub fn local_stiffness_and_transform(
    a: [f64; 3],
    b: [f64; 3],
    orientation: [f64; 3],
    offsets: [[f64; 3]; 2],
    mat: &Material,
    sec: &BeamSection,
) -> Result<(Mat<f64>, Mat<f64>), String> {
    let (k, _, t) = local_and_transform(a, b, orientation, offsets, mat, sec, MassKind::Consistent)?;
    Ok((k, t))
}

/// Stiffness and mass in the basic axes for a beam from grid `a` to grid `b` with end offsets.
pub fn global_matrices(
    a: [f64; 3],
    b: [f64; 3],
    orientation: [f64; 3],
    offsets: [[f64; 3]; 2],
    mat: &Material,
    sec: &BeamSection,
    mass: MassKind,
) -> Result<(Mat<f64>, Mat<f64>), String> {
    let (kl, ml, t) = local_and_transform(a, b, orientation, offsets, mat, sec, mass)?;
    let tt = t.transpose();
    Ok((tt * &kl * &t, tt * &ml * &t))
}
