//! Generalized aerodynamic forces of mode shapes on a doublet lattice.
//!
//! A mode moves each box along its normal by `h` (m per unit generalized coordinate). The
//! normalwash it produces at the collocation points, for harmonic motion at reduced frequency k,
//! is (p = ik, L_a the reference length)
//!
//! ```text
//! w/V = −(∂h/∂x + (p / L_a) h)          (at the collocation point)
//! ```
//!
//! (a nose-up pitch θ about x_ref: h = −(x − x_ref) θ, w/V = θ (1 + i (k/L_a)(x − x_ref))). The
//! lifting pressure is `Δc_p = −D⁻¹ w/V`, the box force `q∞ Δc_p A n`, and the generalized force
//! on mode i the work of those forces on its displacement at the load points:
//!
//! ```text
//! H(ik) = Φ_lᵀ S (−D⁻¹) W(ik),      Q_a = q∞ H q          (S = diag(A))
//! ```
//!
//! Gust columns take the normalwash of a vertical gust `w_g e^{iω(t − (x − x₀)/V)}` per unit
//! `w_g/V`: `w/V = n_z e^{−ik (x − x₀)/L_a}`.

use super::dlm::{AicLu, KernelApproximation, aic_symmetric, aic_with_steady, steady_symmetric};
use super::{Lattice, LatticeError, Symmetries};
use crate::GafTable;
use faer::{Mat, c64};
use glam::DVec3;

/// Mode shapes sampled on the boxes: one column per generalized coordinate.
#[derive(Debug, Clone)]
pub struct BoxModes {
    /// Names of the generalized coordinates.
    pub names: Vec<String>,
    /// Normal displacement at the load points (boxes × modes), m per unit coordinate.
    pub load: Mat<f64>,
    /// Normal displacement at the collocation points (boxes × modes).
    pub collocation: Mat<f64>,
    /// Streamwise slope ∂h/∂x at the collocation points (boxes × modes), rad per unit coordinate.
    pub slope: Mat<f64>,
}

/// A rigid control surface: a set of boxes rotating about a hinge line.
#[derive(Debug, Clone)]
pub struct ControlSurface {
    /// Name (used as the coordinate's name).
    pub name: String,
    /// Indices of its boxes in the lattice (0-based).
    pub boxes: Vec<usize>,
    /// A point of the hinge line, m.
    pub hinge_point: [f64; 3],
    /// Direction of the hinge line; a positive deflection rotates the surface by the right-hand
    /// rule about it (hinge along +y: trailing edge down).
    pub hinge_axis: [f64; 3],
}

/// Streamwise step of the slope's central difference, relative to the box chord.
const SLOPE_STEP: f64 = 1e-6;

impl BoxModes {
    /// The points at which mode shapes are sampled, four per box: the load point, the
    /// collocation point, and the collocation point ± a small streamwise step (for the slope).
    pub fn sample_points(lattice: &Lattice) -> Vec<[f64; 3]> {
        lattice
            .boxes
            .iter()
            .flat_map(|b| {
                let dx = DVec3::X * (SLOPE_STEP * b.chord);
                [b.load_point, b.collocation, b.collocation + dx, b.collocation - dx].map(|p| p.to_array())
            })
            .collect()
    }

    /// For each of [`BoxModes::sample_points`], the point it samples the mode about: the
    /// collocation point for the two slope samples, the point itself otherwise. A spline that
    /// forms slopes from rotations rather than from displacement differences evaluates its
    /// rotations there.
    pub fn sample_anchors(lattice: &Lattice) -> Vec<[f64; 3]> {
        lattice
            .boxes
            .iter()
            .flat_map(|b| [b.load_point, b.collocation, b.collocation, b.collocation].map(|p| p.to_array()))
            .collect()
    }

    /// Modes from displacement vectors (m, basic axes) at [`BoxModes::sample_points`], one list
    /// per coordinate: normal displacements at the load and collocation points, and the slope by
    /// central differences.
    pub fn from_samples(
        lattice: &Lattice,
        names: Vec<String>,
        samples: &[Vec<[f64; 3]>],
    ) -> Result<Self, LatticeError> {
        let (n, m) = (lattice.len(), names.len());
        if samples.len() != m || samples.iter().any(|s| s.len() != 4 * n) {
            return Err(LatticeError::Surface {
                surface: "modes".into(),
                message: format!("expected {m} coordinates × {} sample points", 4 * n),
            });
        }
        let h = |j: usize, i: usize| DVec3::from(samples[j][i]).dot(lattice.boxes[i / 4].normal);
        let load = Mat::from_fn(n, m, |b, j| h(j, 4 * b));
        let collocation = Mat::from_fn(n, m, |b, j| h(j, 4 * b + 1));
        let slope = Mat::from_fn(n, m, |b, j| {
            (h(j, 4 * b + 2) - h(j, 4 * b + 3)) / (2.0 * SLOPE_STEP * lattice.boxes[b].chord)
        });
        Ok(Self { names, load, collocation, slope })
    }

    /// Modes from a function giving the displacement vector (m) of a point for each coordinate;
    /// the slope is taken by central differences over 1e-6 of the box chord.
    pub fn from_displacement_field(
        lattice: &Lattice,
        names: Vec<String>,
        field: impl Fn(usize, DVec3) -> DVec3,
    ) -> Self {
        let points = Self::sample_points(lattice);
        let samples: Vec<Vec<[f64; 3]>> =
            (0..names.len()).map(|j| points.iter().map(|p| field(j, DVec3::from(*p)).to_array()).collect()).collect();
        Self::from_samples(lattice, names, &samples).expect("one sample list per coordinate")
    }

    /// Rigid heave (z, m) and pitch (rad, nose up about `pivot`) of the whole lattice.
    pub fn heave_pitch(lattice: &Lattice, pivot: [f64; 3]) -> Self {
        let pivot = DVec3::from(pivot);
        Self::from_displacement_field(lattice, vec!["heave".into(), "pitch".into()], |j, p| match j {
            0 => DVec3::Z,
            _ => DVec3::Y.cross(p - pivot), // nose up is a positive rotation about +y
        })
    }

    /// Unit-deflection modes of control surfaces (zero on boxes outside each surface).
    pub fn controls(lattice: &Lattice, controls: &[ControlSurface]) -> Result<Self, LatticeError> {
        for c in controls {
            if let Some(&b) = c.boxes.iter().find(|&&b| b >= lattice.len()) {
                return Err(LatticeError::Surface {
                    surface: c.name.clone(),
                    message: format!(
                        "control surface box {b} does not exist (the lattice has {} boxes)",
                        lattice.len()
                    ),
                });
            }
            let a = DVec3::from(c.hinge_axis);
            if !(a.length() > 0.0 && a.is_finite()) {
                return Err(LatticeError::Surface {
                    surface: c.name.clone(),
                    message: "the hinge axis must be a finite, non-zero vector".into(),
                });
            }
        }
        let names = controls.iter().map(|c| c.name.clone()).collect();
        let field = |j: usize, p: DVec3| {
            let c = &controls[j];
            DVec3::from(c.hinge_axis).normalize().cross(p - DVec3::from(c.hinge_point))
        };
        let mut m = Self::from_displacement_field(lattice, names, field);
        for (j, c) in controls.iter().enumerate() {
            for b in 0..lattice.len() {
                if !c.boxes.contains(&b) {
                    m.load[(b, j)] = 0.0;
                    m.collocation[(b, j)] = 0.0;
                    m.slope[(b, j)] = 0.0;
                }
            }
        }
        Ok(m)
    }

    /// Normalwash `w/V` of every mode at reduced frequency k (boxes × modes).
    pub fn normalwash(&self, k: f64, reference_length: f64) -> Mat<c64> {
        let p = c64::new(0.0, k / reference_length);
        Mat::from_fn(self.slope.nrows(), self.slope.ncols(), |b, j| {
            -(p * self.collocation[(b, j)] + self.slope[(b, j)])
        })
    }
}

/// Options of a GAF computation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct GafOptions {
    /// Reference length L_a in m (half the reference chord).
    pub reference_length: f64,
    /// Kernel approximation.
    pub approximation: KernelApproximation,
    /// Flow symmetries about the xz and xy planes.
    pub symmetry: Symmetries,
}

impl GafOptions {
    /// Options for reference length `reference_length` (quartic kernel, no symmetry).
    pub fn new(reference_length: f64) -> Self {
        Self { reference_length, approximation: KernelApproximation::Quartic, symmetry: Symmetries::default() }
    }
}

/// `H(ik) = Φ_lᵀ S (−D⁻¹) W(ik)` at one Mach number for each reduced frequency, as a GAF table
/// (control surfaces enter as extra modes, [`BoxModes::controls`]).
pub fn generalized_forces(
    lattice: &Lattice,
    modes: &BoxModes,
    mach: f64,
    reduced_frequencies: &[f64],
    options: GafOptions,
) -> Result<GafTable, LatticeError> {
    let n = lattice.len();
    if modes.load.nrows() != n || modes.collocation.nrows() != n || modes.slope.nrows() != n {
        return Err(LatticeError::Surface {
            surface: "modes".into(),
            message: format!("the mode shapes have {} rows but the lattice has {n} boxes", modes.load.nrows()),
        });
    }
    let m = modes.names.len();
    let mut matrices = Vec::with_capacity(reduced_frequencies.len());
    // The steady part depends on the Mach number only: once for all k.
    let steady = steady_symmetric(lattice, mach, options.symmetry)?;
    for &k in reduced_frequencies {
        let d = aic_with_steady(
            lattice,
            &steady,
            mach,
            k,
            options.reference_length,
            options.approximation,
            options.symmetry,
        )?;
        let w = modes.normalwash(k, options.reference_length);
        let cp = AicLu::new(d)?.solve(w.as_ref());
        let h = Mat::from_fn(m, m, |i, j| {
            -(0..n).map(|b| cp[(b, j)] * (modes.load[(b, i)] * lattice.boxes[b].area)).sum::<c64>()
        });
        if (0..m).any(|j| (0..m).any(|i| !(h[(i, j)].re.is_finite() && h[(i, j)].im.is_finite()))) {
            return Err(LatticeError::Singular(format!("non-finite generalized forces at k = {k}")));
        }
        matrices.push(h);
    }
    Ok(GafTable {
        description: format!("doublet lattice ({} boxes, {:?} kernel)", n, options.approximation),
        mach,
        reference_length: options.reference_length,
        coordinates: modes.names.clone(),
        reduced_frequencies: reduced_frequencies.to_vec(),
        matrices,
    })
}

/// Steady lifting pressures of each mode: Δc_p per unit generalized coordinate (boxes × modes),
/// `Δc_p = −D₀⁻¹ w/V` with the k = 0 normalwash `w/V = −∂h/∂x`, D₀ the steady AIC with the
/// symmetries of `options`. Consistent with [`generalized_forces`] at k = 0:
/// `H(0) = Φ_lᵀ S Δc_p`.
pub fn steady_pressures(
    lattice: &Lattice,
    modes: &BoxModes,
    mach: f64,
    options: GafOptions,
) -> Result<Mat<f64>, LatticeError> {
    use faer::linalg::solvers::Solve;
    let n = lattice.len();
    if modes.slope.nrows() != n {
        return Err(LatticeError::Surface {
            surface: "modes".into(),
            message: format!("the mode shapes have {} rows but the lattice has {n} boxes", modes.slope.nrows()),
        });
    }
    let d = steady_symmetric(lattice, mach, options.symmetry)?;
    // Δc_p = −D₀⁻¹ (−slope) = D₀⁻¹ slope.
    let cp = d.partial_piv_lu().solve(&modes.slope);
    if (0..cp.ncols()).any(|j| cp.col(j).iter().any(|v| !v.is_finite())) {
        return Err(LatticeError::Singular("the steady solve gave non-finite pressures".into()));
    }
    Ok(cp)
}

/// Generalized forces of lifting pressures, per unit dynamic pressure: `Φ_lᵀ S Δc_p`, the work of
/// the box forces Δc_p A n on each mode's normal displacement at the load points (`load`: boxes ×
/// modes, e.g. [`BoxModes::load`]; `pressures`: boxes × inputs, e.g. from [`steady_pressures`]).
/// Modes × inputs.
pub fn project_pressures(lattice: &Lattice, load: faer::MatRef<'_, f64>, pressures: faer::MatRef<'_, f64>) -> Mat<f64> {
    let weighted = Mat::from_fn(load.nrows(), load.ncols(), |b, i| load[(b, i)] * lattice.boxes[b].area);
    weighted.transpose() * pressures
}

/// The steady incidence field: a rigid nose-up rotation of the flow direction by a unit angle
/// (rad) about the y axis, as a mode whose only effect at k = 0 is its slope (−1 on boxes whose
/// normal is +z, scaled by the normal's z component). Its load-point displacement is zero, so it
/// adds a column (forces due to incidence) and no row to generalized forces.
pub fn incidence(lattice: &Lattice, name: &str) -> BoxModes {
    let n = lattice.len();
    let nz: Vec<f64> = lattice.boxes.iter().map(|b| b.normal.z).collect();
    BoxModes {
        names: vec![name.to_string()],
        load: Mat::zeros(n, 1),
        collocation: Mat::zeros(n, 1),
        slope: Mat::from_fn(n, 1, |b, _| -nz[b]),
    }
}

/// Generalized forces on the modes of a unit vertical gust (`w_g/V = 1` at `x0`), per k:
/// `H_g(ik) = Φ_lᵀ S (−D⁻¹) n_z e^{−ik (x − x₀)/L_a}`.
pub fn gust_column(
    lattice: &Lattice,
    modes: &BoxModes,
    mach: f64,
    k: f64,
    x0: f64,
    options: GafOptions,
) -> Result<Vec<c64>, LatticeError> {
    let n = lattice.len();
    let d = aic_symmetric(lattice, mach, k, options.reference_length, options.approximation, options.symmetry)?;
    let w = Mat::from_fn(n, 1, |b, _| {
        let bx = &lattice.boxes[b];
        c64::new(0.0, -k * (bx.collocation.x - x0) / options.reference_length).exp() * bx.normal.z
    });
    let cp = AicLu::new(d)?.solve(w.as_ref());
    Ok((0..modes.names.len())
        .map(|i| -(0..n).map(|b| cp[(b, 0)] * (modes.load[(b, i)] * lattice.boxes[b].area)).sum::<c64>())
        .collect())
}

/// Lifting pressures Δc_p = −D⁻¹ w/V at reduced frequency k of every mode and, in the last
/// column, of a unit vertical gust (`w_g/V = 1` at `x0`, as [`gust_column`]): boxes × (modes + 1).
/// The generalized forces are `Φ_lᵀ S Δc_p` ([`generalized_forces`], [`gust_column`]).
pub fn pressures_with_gust(
    lattice: &Lattice,
    modes: &BoxModes,
    mach: f64,
    k: f64,
    x0: f64,
    options: GafOptions,
) -> Result<Mat<c64>, LatticeError> {
    let n = lattice.len();
    let m = modes.names.len();
    if modes.load.nrows() != n || modes.collocation.nrows() != n || modes.slope.nrows() != n {
        return Err(LatticeError::Surface {
            surface: "modes".into(),
            message: format!("the mode shapes have {} rows but the lattice has {n} boxes", modes.load.nrows()),
        });
    }
    let d = aic_symmetric(lattice, mach, k, options.reference_length, options.approximation, options.symmetry)?;
    let wm = modes.normalwash(k, options.reference_length);
    let w = Mat::from_fn(n, m + 1, |b, j| {
        if j < m {
            wm[(b, j)]
        } else {
            let bx = &lattice.boxes[b];
            c64::new(0.0, -k * (bx.collocation.x - x0) / options.reference_length).exp() * bx.normal.z
        }
    });
    let cp = AicLu::new(d)?.solve(w.as_ref());
    let out = Mat::from_fn(n, m + 1, |b, j| -cp[(b, j)]);
    if (0..m + 1).any(|j| out.col(j).iter().any(|v| !(v.re.is_finite() && v.im.is_finite()))) {
        return Err(LatticeError::Singular(format!("non-finite pressures at k = {k}")));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Division, Surface};

    /// The pressures of the modes and of the gust project onto the same generalized forces as
    /// [`generalized_forces`] and [`gust_column`] (to round-off), at k = 0 and k = 0.7.
    #[test]
    fn pressures_with_gust_project_to_the_gaf_and_the_gust_column() {
        let lattice = Lattice::new(vec![Surface {
            name: "w".into(),
            root_leading_edge: [0.0, 0.0, 0.0],
            root_chord: 1.0,
            tip_leading_edge: [0.3, 3.0, 0.0],
            tip_chord: 0.6,
            chordwise: Division::Uniform(4),
            spanwise: Division::Uniform(6),
        }])
        .unwrap();
        let modes = BoxModes::heave_pitch(&lattice, [0.25, 0.0, 0.0]);
        let options = GafOptions::new(0.5);
        let ks = [0.0, 0.7];
        let table = generalized_forces(&lattice, &modes, 0.3, &ks, options).unwrap();
        for (t, &k) in ks.iter().enumerate() {
            let p = pressures_with_gust(&lattice, &modes, 0.3, k, -0.1, options).unwrap();
            let g = gust_column(&lattice, &modes, 0.3, k, -0.1, options).unwrap();
            for (i, gi) in g.iter().enumerate() {
                for j in 0..3 {
                    let h: c64 =
                        (0..lattice.len()).map(|b| p[(b, j)] * (modes.load[(b, i)] * lattice.boxes[b].area)).sum();
                    let want = if j < 2 { table.matrices[t][(i, j)] } else { *gi };
                    assert!((h - want).norm() <= 1e-10 * want.norm().max(1.0), "k = {k}, ({i}, {j}): {h} vs {want}");
                }
            }
        }
    }
}
