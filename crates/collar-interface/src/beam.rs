//! Beam spline for stick models: the aerodynamic points follow the beam reference axis (the
//! polyline through the structural grids, in order) as rigid offsets.
//!
//! An aerodynamic point p is attached to the nearest point q of the axis, on segment (i, i+1) at
//! q = x_i + s (x_{i+1} − x_i), s ∈ [0, 1] (the ends are clamped, so points beyond the tip or root
//! follow the end grid), with offset r = p − q. Its displacement is the rigid-offset motion
//!
//! ```text
//! u_p = u(s) + θ(s) × r,      θ(s) = (1 − s) θ_i + s θ_{i+1},
//! ```
//!
//! with u(s) either linear, (1 − s) u_i + s u_{i+1}, or the cubic Hermite interpolant that uses
//! the rotations as slopes, du/ds = L θ × t at the ends (t the unit tangent, L the segment
//! length: the Euler–Bernoulli kinematics of a beam along t):
//!
//! ```text
//! u(s) = h₀₀ u_i + h₁₀ L θ_i × t + h₀₁ u_{i+1} + h₁₁ L θ_{i+1} × t,
//! h₀₀ = 2s³ − 3s² + 1, h₁₀ = s³ − 2s² + s, h₀₁ = −2s³ + 3s², h₁₁ = s³ − s².
//! ```
//!
//! A rigid motion u_i = u₀ + θ₀ × x_i, θ_i = θ₀ gives u_p = u₀ + θ₀ × p exactly in both forms
//! (linear in s, slopes L θ₀ × t), so Iᵀ transfers the resultant force and moment exactly. The
//! cubic form is fourth-order accurate along the axis for smooth bending (linear: second), and
//! the rotation θ(s) second-order.
//! Operator layout [`Layout::Rigid6`].

use crate::geometry::{check_inputs, dot, norm, sub};
use crate::{InterfaceError, Layout, Operator, Spline};
use faer::Mat;

/// Interpolation of the translations along the axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AxisInterpolation {
    /// Linear between the grids.
    Linear,
    /// Cubic Hermite with the rotations giving the slopes.
    #[default]
    Cubic,
}

/// The beam spline.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct BeamSpline {
    /// Along-axis interpolation of the translations. Default cubic.
    pub interpolation: AxisInterpolation,
}

impl BeamSpline {
    /// With linear interpolation along the axis.
    pub fn linear() -> Self {
        BeamSpline { interpolation: AxisInterpolation::Linear }
    }

    /// With cubic (Hermite) interpolation along the axis.
    pub fn cubic() -> Self {
        BeamSpline { interpolation: AxisInterpolation::Cubic }
    }
}

/// Rows of the map θ ↦ θ × r.
fn cross_right(r: [f64; 3]) -> [[f64; 3]; 3] {
    [[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]]
}

impl Spline for BeamSpline {
    fn name(&self) -> &'static str {
        "beam spline"
    }

    fn operator(&self, structural: &[[f64; 3]], aerodynamic: &[[f64; 3]]) -> Result<Operator, InterfaceError> {
        let spline = self.name();
        check_inputs(spline, structural, aerodynamic, 2)?;
        let segments: Vec<([f64; 3], f64)> =
            structural.windows(2).map(|w| (sub(w[1], w[0]), norm(sub(w[1], w[0])))).collect();
        let extent = segments.iter().map(|s| s.1).fold(0.0, f64::max);
        if extent == 0.0 {
            return Err(InterfaceError::Coincident { spline, count: structural.len() });
        }
        if let Some(index) = segments.iter().position(|s| s.1 <= 1e-12 * extent) {
            return Err(InterfaceError::ZeroSegment { spline, segment: index, first: index, second: index + 1 });
        }
        let mut h = Mat::<f64>::zeros(3 * aerodynamic.len(), 6 * structural.len());
        for (j, p) in aerodynamic.iter().enumerate() {
            // The nearest point of the polyline (first segment wins ties).
            let mut best = (f64::INFINITY, 0usize, 0.0);
            for (i, (d, l)) in segments.iter().enumerate() {
                let s = (dot(sub(*p, structural[i]), *d) / (l * l)).clamp(0.0, 1.0);
                let q = [0, 1, 2].map(|k| structural[i][k] + s * d[k]);
                let dist = norm(sub(*p, q));
                if dist < best.0 {
                    best = (dist, i, s);
                }
            }
            let (_, i, s) = best;
            let (d, l) = segments[i];
            let q = [0, 1, 2].map(|k| structural[i][k] + s * d[k]);
            let r = cross_right(sub(*p, q));
            let t = cross_right(d.map(|x| x / l));
            let (cu, ct) = match self.interpolation {
                AxisInterpolation::Linear => ([1.0 - s, s], [0.0, 0.0]),
                AxisInterpolation::Cubic => {
                    let (s2, s3) = (s * s, s * s * s);
                    ([2.0 * s3 - 3.0 * s2 + 1.0, -2.0 * s3 + 3.0 * s2], [l * (s3 - 2.0 * s2 + s), l * (s3 - s2)])
                }
            };
            let cr = [1.0 - s, s];
            for (e, g) in [i, i + 1].into_iter().enumerate() {
                for a in 0..3 {
                    h[(3 * j + a, 6 * g + a)] += cu[e];
                    for b in 0..3 {
                        h[(3 * j + a, 6 * g + 3 + b)] += cr[e] * r[a][b] + ct[e] * t[a][b];
                    }
                }
            }
        }
        Operator::new(Layout::Rigid6, h)
    }
}
