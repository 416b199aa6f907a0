//! Infinite-plate spline (Harder & Desmarais, "Interpolation using surface splines", J. Aircraft
//! 9(2), 1972, pp. 189–191).
//!
//! The structural points are projected on their best-fit plane (centroid and the two leading
//! principal axes; the normal is the direction of least spread). The out-of-plane deflection w
//! is the deflection of an infinite flat plate loaded by point forces F_i at the projected points:
//!
//! ```text
//! w(ξ, η) = a₀ + a₁ ξ + a₂ η + Σ_i F_i r_i² ln r_i²,   r_i² = (ξ − ξ_i)² + (η − η_i)²,
//! Σ F_i = 0,  Σ ξ_i F_i = 0,  Σ η_i F_i = 0        (force and moment equilibrium of the plate)
//! ```
//!
//! the standard linear augmentation, which is the 2-D thin-plate spline. Its operator acts on the
//! scalar w (the displacement component along [`InfinitePlate::plane`]'s normal): a plunge and
//! rotations about the two in-plane axes, w = a₀ + a₁ ξ + a₂ η, are reproduced exactly, and so
//! are the normal force and the moments about the in-plane axes. Collinear structural points
//! (a one-line spline) drop the transverse term a₂ η automatically. Aerodynamic points are
//! projected on the same plane. The smoothing λ (dimensionless, on the kernel of ξ/L with L the
//! extent of the points) plays the part of Harder & Desmarais's attachable springs.

use crate::geometry::{DEGENERACY_TOLERANCE, Frame, check_inputs, dot, sub};
use crate::rbf::{RadialBasis, augmented_operator, check_smoothing, thin_plate};
use crate::{InterfaceError, Layout, Operator, Spline};

/// The infinite-plate spline.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct InfinitePlate {
    /// Smoothing λ ≥ 0 (dimensionless); 0 interpolates. Default 0.
    pub smoothing: f64,
    /// Relative singular-value tolerance for the plane fit and the dropped polynomial directions.
    pub degeneracy_tolerance: f64,
}

impl Default for InfinitePlate {
    fn default() -> Self {
        InfinitePlate { smoothing: 0.0, degeneracy_tolerance: DEGENERACY_TOLERANCE }
    }
}

/// A best-fit plane: a point on it and the unit in-plane axes and normal (right-handed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Centroid of the structural points (m).
    pub origin: [f64; 3],
    /// First in-plane axis (the direction of largest spread).
    pub xi: [f64; 3],
    /// Second in-plane axis.
    pub eta: [f64; 3],
    /// Unit normal ξ × η; w is the displacement along it.
    pub normal: [f64; 3],
}

impl InfinitePlate {
    /// The spline with smoothing λ.
    pub fn with_smoothing(self, smoothing: f64) -> Self {
        InfinitePlate { smoothing, ..self }
    }

    /// The best-fit plane of the structural points on which the spline is built.
    pub fn plane(&self, structural: &[[f64; 3]]) -> Result<Plane, InterfaceError> {
        check_inputs(self.name(), structural, &[], 1)?;
        let frame = Frame::new(structural, None, self.degeneracy_tolerance);
        if frame.rank == 0 {
            return Err(InterfaceError::Coincident { spline: self.name(), count: structural.len() });
        }
        let [xi, eta, _] = frame.axes;
        Ok(Plane { origin: frame.centre, xi, eta, normal: crate::geometry::cross(xi, eta) })
    }
}

impl Spline for InfinitePlate {
    fn name(&self) -> &'static str {
        "infinite-plate spline"
    }

    fn operator(&self, structural: &[[f64; 3]], aerodynamic: &[[f64; 3]]) -> Result<Operator, InterfaceError> {
        let spline = self.name();
        check_smoothing(spline, self.smoothing, self.degeneracy_tolerance)?;
        check_inputs(spline, structural, aerodynamic, 2)?;
        let plane = self.plane(structural)?;
        let project = |p: &[f64; 3]| {
            let d = sub(*p, plane.origin);
            [dot(d, plane.xi), dot(d, plane.eta), 0.0]
        };
        let s: Vec<[f64; 3]> = structural.iter().map(project).collect();
        let a: Vec<[f64; 3]> = aerodynamic.iter().map(project).collect();
        let l = Frame::new(&s, None, self.degeneracy_tolerance).scale;
        let params = RadialBasis::thin_plate().with_smoothing(self.smoothing);
        let params = RadialBasis { degeneracy_tolerance: self.degeneracy_tolerance, ..params };
        let matrix = augmented_operator(spline, &s, &a, &|r| thin_plate(r / l), &params)?;
        Operator::new(Layout::Scalar, matrix)
    }
}
