//! Weighted least squares identification of the rigid + linear motion of the walls.
//!
//! For wall nodes x_j with displacements Δx_j and weights w_j, find s and T minimising
//! Σ_j w_j |Δx_j − s − T x_j|². With the weighted centroid x̄ = Σ w_j x_j / Σ w_j and
//! r_j = x_j − x̄ the problem decouples into
//!
//! ```text
//! s̄ = Σ w_j Δx_j / Σ w_j,     T = (Σ w_j Δx_j r_jᵀ) M⁻¹,   M = Σ w_j r_j r_jᵀ,   s = s̄ − T x̄,
//! ```
//!
//! so the operator is two sets of per-node coefficients, h_j = w_j / Σ w and g_j = w_j M⁻¹ r_j,
//! computed once; each fit costs O(N_wall). A rigid motion Δx = (R − I)(x − x₀) + t is
//! reproduced exactly (T = R − I). The rotation is recovered a posteriori from F = I + T by the
//! polar decomposition F = R U, and its rotation vector ψ = φ k̂ by inverting the
//! Euler–Rodrigues formula R = I + sin φ K + (1 − cos φ) K².

use super::DeformError;
use glam::{DMat3, DVec3};

/// The precomputed least-squares operator of a set of wall nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct WlsOperator {
    centre: DVec3,
    h: Vec<f64>,
    g: Vec<DVec3>,
}

/// Relative size of the smallest eigenvalue-like measure det(M)/(tr M / 3)³ below which the wall
/// nodes count as coplanar or collinear.
const DEGENERACY: f64 = 1e-12;

impl WlsOperator {
    /// The operator for nodes at `positions` (m) with weights `weights` (m², e.g. lumped face
    /// areas). Fails unless weights are finite and non-negative with a positive sum and the
    /// weighted nodes span three dimensions (a linear map needs non-coplanar nodes).
    pub fn new(positions: &[DVec3], weights: &[f64]) -> Result<Self, DeformError> {
        if positions.len() != weights.len() {
            return Err(DeformError::Input(format!(
                "{} wall positions but {} weights",
                positions.len(),
                weights.len()
            )));
        }
        if let Some((j, w)) = weights.iter().enumerate().find(|(_, w)| !(w.is_finite() && **w >= 0.0)) {
            return Err(DeformError::Input(format!("weight {j} is {w} (must be finite and ≥ 0)")));
        }
        let total: f64 = weights.iter().sum();
        if !(total > 0.0) {
            return Err(DeformError::Input("the wall weights sum to zero (no wall nodes?)".into()));
        }
        let centre = positions.iter().zip(weights).map(|(x, w)| *x * *w).sum::<DVec3>() / total;
        let mut m = DMat3::ZERO;
        for (x, w) in positions.iter().zip(weights) {
            let r = *x - centre;
            m += DMat3::from_cols(r * r.x, r * r.y, r * r.z) * *w;
        }
        let tr = (m.x_axis.x + m.y_axis.y + m.z_axis.z) / 3.0;
        let det = m.determinant();
        if !(tr > 0.0) || !(det / (tr * tr * tr) > DEGENERACY) {
            return Err(DeformError::Degenerate(format!(
                "the {} wall nodes are (nearly) coplanar or collinear: det(M)/(tr M/3)³ = {:.3e}; a linear map \
                 cannot be identified",
                positions.len(),
                if tr > 0.0 { det / (tr * tr * tr) } else { 0.0 }
            )));
        }
        let m_inv = m.inverse();
        let h = weights.iter().map(|w| w / total).collect();
        let g = positions.iter().zip(weights).map(|(x, w)| m_inv * (*x - centre) * *w).collect();
        Ok(WlsOperator { centre, h, g })
    }

    /// Number of wall nodes.
    pub fn len(&self) -> usize {
        self.h.len()
    }

    /// Whether there are no wall nodes.
    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }

    /// The weighted centroid x̄ of the wall nodes (m).
    pub fn centre(&self) -> DVec3 {
        self.centre
    }

    /// The least-squares motion for the wall displacements `dx` (m, one per wall node).
    pub fn fit(&self, dx: &[DVec3]) -> Result<LinearMotion, DeformError> {
        if dx.len() != self.h.len() {
            return Err(DeformError::Input(format!("{} wall displacements for {} wall nodes", dx.len(), self.h.len())));
        }
        let mut s_bar = DVec3::ZERO;
        let mut t = DMat3::ZERO;
        for ((d, h), g) in dx.iter().zip(&self.h).zip(&self.g) {
            s_bar += *d * *h;
            // T += d gᵀ (column k of d gᵀ is d g_k).
            t += DMat3::from_cols(*d * g.x, *d * g.y, *d * g.z);
        }
        if !(s_bar.is_finite() && t.is_finite()) {
            return Err(DeformError::Input("wall displacements are not finite".into()));
        }
        Ok(LinearMotion { translation: s_bar - t * self.centre, linear: t, centre: self.centre })
    }
}

/// A motion Δx = s + T x identified from the walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMotion {
    /// Translation s in m (the displacement of the origin).
    pub translation: DVec3,
    /// Linear map T (dimensionless): Δx = s + T x.
    pub linear: DMat3,
    /// The weighted centroid x̄ of the wall nodes it was fitted to (m).
    pub centre: DVec3,
}

impl LinearMotion {
    /// Displacement (m) of a point at `x` (m).
    pub fn displacement(&self, x: DVec3) -> DVec3 {
        self.translation + self.linear * x
    }

    /// The rotation R of the polar decomposition I + T = R U (`None` if I + T is singular or
    /// reflects, i.e. det(I + T) ≤ 0).
    pub fn rotation(&self) -> Option<DMat3> {
        polar_rotation(DMat3::IDENTITY + self.linear)
    }

    /// The rotation vector ψ = φ k̂ (rad) of [`LinearMotion::rotation`].
    pub fn rotation_vector(&self) -> Option<DVec3> {
        self.rotation().map(rotation_vector)
    }

    /// The rigid part: the rotation R about the wall centroid x̄ together with the centroid's
    /// displacement, Δx = s + T x̄ + (R − I)(x − x̄).
    pub fn rigid_displacement(&self, x: DVec3) -> Option<DVec3> {
        let r = self.rotation()?;
        Some(self.displacement(self.centre) + (r - DMat3::IDENTITY) * (x - self.centre))
    }
}

/// Rotation factor of the polar decomposition of `f` (Higham's scaled Newton iteration
/// X ← (ζX + X⁻ᵀ/ζ)/2, ζ = |det X|^{-1/3}); `None` if det f ≤ 0.
pub fn polar_rotation(f: DMat3) -> Option<DMat3> {
    if !(f.determinant() > 0.0) {
        return None;
    }
    let mut x = f;
    for _ in 0..50 {
        let det = x.determinant();
        if !(det > 0.0) {
            return None;
        }
        let zeta = det.powf(-1.0 / 3.0);
        let next = (x * zeta + x.inverse().transpose() / zeta) * 0.5;
        let diff = (next - x).to_cols_array().iter().map(|v| v.abs()).fold(0.0, f64::max);
        x = next;
        if diff < 1e-15 {
            break;
        }
    }
    // Two unscaled steps polish to round-off.
    for _ in 0..2 {
        x = (x + x.inverse().transpose()) * 0.5;
    }
    Some(x)
}

/// Rotation matrix from a rotation vector ψ = φ k̂ (rad) by the Euler–Rodrigues formula
/// R = I + sin φ K + (1 − cos φ) K², K the cross-product matrix of k̂.
pub fn rotation_matrix(psi: DVec3) -> DMat3 {
    let phi = psi.length();
    if phi == 0.0 {
        return DMat3::IDENTITY;
    }
    let k = psi / phi;
    let kx = DMat3::from_cols(DVec3::new(0.0, k.z, -k.y), DVec3::new(-k.z, 0.0, k.x), DVec3::new(k.y, -k.x, 0.0));
    DMat3::IDENTITY + kx * phi.sin() + kx * kx * (1.0 - phi.cos())
}

/// Rotation vector ψ = φ k̂ (rad, 0 ≤ φ ≤ π) of a rotation matrix: φ from the trace and the skew
/// part (R − Rᵀ)/2 = sin φ K, the axis from the symmetric part near φ = π.
pub fn rotation_vector(r: DMat3) -> DVec3 {
    let w = 0.5 * DVec3::new(r.y_axis.z - r.z_axis.y, r.z_axis.x - r.x_axis.z, r.x_axis.y - r.y_axis.x);
    let cos = 0.5 * (r.x_axis.x + r.y_axis.y + r.z_axis.z - 1.0);
    let sin = w.length();
    let phi = sin.atan2(cos);
    if sin > 1e-6 {
        return w * (phi / sin);
    }
    if cos > 0.0 {
        // Small angle: ψ ≈ w (exact to O(φ³)).
        return w;
    }
    // φ ≈ π: R + I = 2 k kᵀ (plus O(sin)); the axis from its largest column.
    let s = r + DMat3::IDENTITY;
    let cols = [s.x_axis, s.y_axis, s.z_axis];
    let best =
        cols.iter().copied().max_by(|a, b| a.length_squared().total_cmp(&b.length_squared())).unwrap_or(DVec3::X);
    let mut k = best.normalize_or_zero();
    if k.dot(w) < 0.0 {
        k = -k;
    }
    k * phi
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud() -> (Vec<DVec3>, Vec<f64>) {
        let mut x = Vec::new();
        let mut w = Vec::new();
        for i in 0..5 {
            for j in 0..4 {
                for k in 0..3 {
                    x.push(DVec3::new(i as f64 * 0.7 - 1.0, j as f64 * 0.4 + 2.0, k as f64 * 0.9 - 0.3));
                    w.push(1.0 + 0.1 * ((i * 7 + j * 3 + k) % 5) as f64);
                }
            }
        }
        (x, w)
    }

    #[test]
    fn an_affine_motion_is_identified_exactly() {
        let (x, w) = cloud();
        let op = WlsOperator::new(&x, &w).unwrap();
        let t = DMat3::from_cols_array(&[0.01, -0.02, 0.03, 0.005, 0.02, -0.01, 0.0, 0.015, -0.025]);
        let s = DVec3::new(0.1, -0.2, 0.3);
        let dx: Vec<DVec3> = x.iter().map(|&p| s + t * p).collect();
        let m = op.fit(&dx).unwrap();
        assert!((m.translation - s).length() < 1e-14);
        assert!((m.linear - t).to_cols_array().iter().all(|v| v.abs() < 1e-14));
    }

    #[test]
    fn a_large_rotation_is_recovered_by_polar_decomposition_and_rodrigues() {
        let (x, w) = cloud();
        let op = WlsOperator::new(&x, &w).unwrap();
        let psi = DVec3::new(1.0, -2.0, 0.5).normalize() * 170f64.to_radians();
        let r = rotation_matrix(psi);
        let x0 = DVec3::new(0.3, 0.1, -0.2);
        let t = DVec3::new(2.0, -1.0, 0.5);
        let dx: Vec<DVec3> = x.iter().map(|&p| (r - DMat3::IDENTITY) * (p - x0) + t).collect();
        let m = op.fit(&dx).unwrap();
        let rr = m.rotation().unwrap();
        assert!((rr - r).to_cols_array().iter().all(|v| v.abs() < 1e-14));
        assert!((m.rotation_vector().unwrap() - psi).length() < 1e-13);
        for (p, d) in x.iter().zip(&dx) {
            assert!((m.rigid_displacement(*p).unwrap() - *d).length() < 1e-13);
        }
        // Rotation vectors round-trip, including small angles and angles near π.
        for psi in [DVec3::new(1e-9, 0.0, 2e-9), DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.3, -0.4, 0.5)] {
            assert!((rotation_vector(rotation_matrix(psi)) - psi).length() < 1e-12, "{psi}");
        }
        // A stretched rotation: the polar factor is the rotation.
        let u = DMat3::from_cols(DVec3::new(1.2, 0.1, 0.0), DVec3::new(0.1, 0.9, 0.05), DVec3::new(0.0, 0.05, 1.1));
        assert!((polar_rotation(r * u).unwrap() - r).to_cols_array().iter().all(|v| v.abs() < 1e-14));
        assert!(polar_rotation(-DMat3::IDENTITY).is_none());
    }

    #[test]
    fn coplanar_walls_and_bad_input_are_errors() {
        let x: Vec<DVec3> = (0..10).map(|i| DVec3::new(i as f64, (i * i) as f64, 0.0)).collect();
        let e = WlsOperator::new(&x, &[1.0; 10]).unwrap_err();
        assert!(matches!(e, DeformError::Degenerate(_)), "{e}");
        let (x, mut w) = cloud();
        w[3] = f64::NAN;
        assert!(WlsOperator::new(&x, &w).unwrap_err().to_string().contains("weight 3"));
        let (x, w) = cloud();
        let op = WlsOperator::new(&x, &w).unwrap();
        assert!(op.fit(&[DVec3::ZERO; 3]).is_err());
    }
}
