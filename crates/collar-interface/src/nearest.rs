//! Nearest neighbour: each aerodynamic point takes the displacement of the nearest structural
//! point (k-d tree, kiddo). The baseline: constant fields (rigid translations) and the total force
//! are exact, rotations and moments are not (the moment error is Σ (x_a − x_s) × F_a).
//! Ties go to the structural point the tree returns first.

use crate::geometry::{check_inputs, kd_tree};
use crate::{InterfaceError, Layout, Operator, Spline};
use faer::Mat;
use kiddo::SquaredEuclidean;

/// The nearest-neighbour spline (no parameters).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NearestNeighbour;

impl Spline for NearestNeighbour {
    fn name(&self) -> &'static str {
        "nearest neighbour"
    }

    fn operator(&self, structural: &[[f64; 3]], aerodynamic: &[[f64; 3]]) -> Result<Operator, InterfaceError> {
        check_inputs(self.name(), structural, aerodynamic, 1)?;
        let tree = kd_tree(self.name(), structural)?;
        let mut h = Mat::<f64>::zeros(aerodynamic.len(), structural.len());
        for (j, p) in aerodynamic.iter().enumerate() {
            let i = tree.query(p).nearest_one::<SquaredEuclidean<f64>>().execute().item as usize;
            h[(j, i)] = 1.0;
        }
        Operator::new(Layout::Scalar, h)
    }
}
