//! Modal analysis of a finite-element model and the modal model file (`collar-modal` version 1,
//! JSON; `docs/fem-format.md`): generalized mass, stiffness and damping, frequencies and the mode
//! shapes at the grids, in basic axes. A modal run of another code can be written in the same
//! format to enter collar's analyses.

use super::eigen::{ModeOptions, Modes, lowest_modes};
use super::rigid::rigid_body_modes;
use super::{FeModel, assembly::multiply};
use crate::{GeneralizedModel, StructureError};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// The modes of a model over all grid DOFs.
#[derive(Debug, Clone)]
pub struct ModalSolution {
    /// The solver's output over the free DOFs.
    pub modes: Modes,
    /// Mass-normalized shapes over all 6 × grids DOFs, basic axes (one column per mode).
    pub shapes: Mat<f64>,
    /// Effective masses per mode for the six rigid directions about `reference` (kg, kg·m²):
    /// Γ², Γ = φᵀ M Φ_R.
    pub effective_mass: Vec<[f64; 6]>,
    /// The rigid-body mass about the reference, diagonal (the sums the effective masses tend to).
    pub rigid_mass: [f64; 6],
    /// DOFs constrained automatically for lack of stiffness and mass.
    pub auto_constrained: Vec<(usize, usize)>,
    /// The weight generator's mass properties about the reference.
    pub mass_properties: super::rigid::MassProperties,
}

impl FeModel {
    /// The lowest modes, with effective masses about `reference`.
    pub fn modes(&self, opts: &ModeOptions, reference: [f64; 3]) -> Result<ModalSolution, StructureError> {
        let a = self.assemble()?;
        let modes = lowest_modes(&a.stiffness, &a.mass, opts)?;
        let shapes_g = a.reduction.expand(modes.vectors.as_ref());
        let phi_r = rigid_body_modes(self, reference);
        let m_phi_r = multiply(&a.global.mass, phi_r.as_ref());
        let gamma = shapes_g.transpose() * &m_phi_r;
        let mrr = phi_r.transpose() * &m_phi_r;
        let mass_properties = super::rigid::mass_properties_from(&mrr, reference)?;
        let effective_mass = (0..shapes_g.ncols()).map(|i| std::array::from_fn(|d| gamma[(i, d)].powi(2))).collect();
        Ok(ModalSolution {
            shapes: self.to_basic(shapes_g.as_ref()),
            effective_mass,
            rigid_mass: std::array::from_fn(|d| mrr[(d, d)]),
            mass_properties,
            modes,
            auto_constrained: a.auto_constrained,
        })
    }
}

/// A modal model: what the aeroelastic analyses consume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModalModel {
    /// Must be "collar-modal".
    pub format: String,
    /// Must be 1.
    pub version: u32,
    /// Names of the modal coordinates.
    pub coordinates: Vec<String>,
    /// Natural frequencies in Hz.
    pub frequencies_hz: Vec<f64>,
    /// Generalized mass (rows).
    pub mass: Vec<Vec<f64>>,
    /// Generalized stiffness (rows), N·m per unit modal coordinate.
    pub stiffness: Vec<Vec<f64>>,
    /// Generalized viscous damping (rows).
    pub damping: Vec<Vec<f64>>,
    /// Grid ids.
    pub grid_ids: Vec<u32>,
    /// Grid positions in m (basic axes).
    pub grid_positions: Vec<[f64; 3]>,
    /// Mode shapes: per mode, per grid (u, v, w, θx, θy, θz) in m and rad per unit modal
    /// coordinate, basic axes.
    pub shapes: Vec<Vec<[f64; 6]>>,
}

fn rows(a: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..a.nrows()).map(|i| (0..a.ncols()).map(|j| a[(i, j)]).collect()).collect()
}

impl ModalModel {
    /// From a modal solution: M = I, K = diag(ω²), C = diag(2 ζ ω) from modal viscous damping
    /// ratios ζ if given (for a structural damping g, the equivalent viscous ζ = g/2 at resonance).
    pub fn from_solution(model: &FeModel, sol: &ModalSolution, damping_ratios: Option<&[f64]>) -> Self {
        let n = sol.modes.eigenvalues.len();
        let omega: Vec<f64> = sol.modes.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect();
        let zeta = |i: usize| damping_ratios.and_then(|z| z.get(i).copied()).unwrap_or(0.0);
        ModalModel {
            format: "collar-modal".into(),
            version: 1,
            coordinates: (1..=n).map(|i| format!("mode{i}")).collect(),
            frequencies_hz: sol.modes.frequencies_hz(),
            mass: rows(&Mat::identity(n, n)),
            stiffness: rows(&Mat::from_fn(n, n, |i, j| if i == j { sol.modes.eigenvalues[i].max(0.0) } else { 0.0 })),
            damping: rows(&Mat::from_fn(n, n, |i, j| if i == j { 2.0 * zeta(i) * omega[i] } else { 0.0 })),
            grid_ids: model.grids.iter().map(|g| g.id).collect(),
            grid_positions: model.grids.iter().map(|g| g.position).collect(),
            shapes: (0..n)
                .map(|m| (0..model.grids.len()).map(|g| std::array::from_fn(|c| sol.shapes[(6 * g + c, m)])).collect())
                .collect(),
        }
    }

    /// Check the sizes and turn it into a generalized model.
    pub fn to_generalized(&self) -> Result<GeneralizedModel, StructureError> {
        if self.format != "collar-modal" || self.version != 1 {
            return Err(StructureError::Model(format!(
                "format \"{}\" version {} is not supported: expected \"collar-modal\" version 1",
                self.format, self.version
            )));
        }
        let n = self.coordinates.len();
        let (ng, np) = (self.grid_ids.len(), self.grid_positions.len());
        if ng != np {
            return Err(StructureError::Model(format!("{ng} grid ids but {np} grid positions")));
        }
        if self.shapes.len() != n || self.shapes.iter().any(|s| s.len() != ng) {
            return Err(StructureError::Model(format!("shapes must be {n} modes × {ng} grids × 6 components")));
        }
        let mat = |name: &'static str, r: &Vec<Vec<f64>>| -> Result<Mat<f64>, StructureError> {
            if r.len() != n || r.iter().any(|row| row.len() != n) {
                return Err(StructureError::Model(format!("{name} must be {n} × {n}")));
            }
            Ok(Mat::from_fn(n, n, |i, j| r[i][j]))
        };
        GeneralizedModel::new(
            self.coordinates.clone(),
            mat("mass", &self.mass)?,
            mat("damping", &self.damping)?,
            mat("stiffness", &self.stiffness)?,
        )
    }
}
