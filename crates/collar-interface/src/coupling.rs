//! Several splines combined into one global operator.
//!
//! Each part of a [`Coupling`] is a spline with the list of structural points that drive it and
//! the list of aerodynamic points that follow it (indices into the global point lists: one part
//! per lifting surface or structural component, a wing spline driven by the wing grids, a tail
//! spline by the tail grids…). The parts' operators are scattered into one sparse matrix
//! (faer CSC) of the global sizes; every aerodynamic point must be driven by exactly one part.
//! All parts must have the same [`Layout`].

use crate::{InterfaceError, Layout, Operator, PointSet, Spline};
use faer::Mat;
use faer::sparse::{SparseColMat, Triplet};

struct Part {
    spline: Box<dyn Spline>,
    structural: Vec<usize>,
    aerodynamic: Vec<usize>,
}

/// A set of splines, each with its driving structural points and driven aerodynamic points.
#[derive(Default)]
pub struct Coupling {
    parts: Vec<Part>,
}

impl std::fmt::Debug for Coupling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut l = f.debug_list();
        for p in &self.parts {
            l.entry(&(p.spline.name(), p.structural.len(), p.aerodynamic.len()));
        }
        l.finish()
    }
}

/// The assembled global operator: sparse, u_a = I u_s, F_s = Iᵀ F_a.
#[derive(Debug, Clone)]
pub struct GlobalOperator {
    layout: Layout,
    matrix: SparseColMat<usize, f64>,
}

impl Coupling {
    /// An empty coupling.
    pub fn new() -> Self {
        Coupling::default()
    }

    /// Adds a part: `spline` maps the structural points `structural` to the aerodynamic points
    /// `aerodynamic` (global indices). Returns the part's number (for messages).
    pub fn add(&mut self, spline: impl Spline + 'static, structural: Vec<usize>, aerodynamic: Vec<usize>) -> usize {
        self.parts.push(Part { spline: Box::new(spline), structural, aerodynamic });
        self.parts.len() - 1
    }

    /// Builds every part's operator and assembles the global one.
    pub fn assemble(
        &self,
        structural: &[[f64; 3]],
        aerodynamic: &[[f64; 3]],
    ) -> Result<GlobalOperator, InterfaceError> {
        let mut owner: Vec<Option<usize>> = vec![None; aerodynamic.len()];
        for (part, p) in self.parts.iter().enumerate() {
            for (set, ids, len) in [
                (PointSet::Structural, &p.structural, structural.len()),
                (PointSet::Aerodynamic, &p.aerodynamic, aerodynamic.len()),
            ] {
                if let Some(&index) = ids.iter().find(|&&i| i >= len) {
                    return Err(InterfaceError::IndexOutOfRange { part, set, index, len });
                }
            }
            for &j in &p.aerodynamic {
                match owner[j] {
                    Some(first) => return Err(InterfaceError::AssignedTwice { index: j, first, second: part }),
                    None => owner[j] = Some(part),
                }
            }
        }
        if let Some(index) = owner.iter().position(Option::is_none) {
            return Err(InterfaceError::Unassigned { index });
        }
        let mut layout = None;
        let mut triplets = Vec::new();
        for (part, p) in self.parts.iter().enumerate() {
            let s: Vec<[f64; 3]> = p.structural.iter().map(|&i| structural[i]).collect();
            let a: Vec<[f64; 3]> = p.aerodynamic.iter().map(|&j| aerodynamic[j]).collect();
            let op = p
                .spline
                .operator(&s, &a)
                .map_err(|e| InterfaceError::Part { part, source: Box::new(globalise(e, p)) })?;
            let expected = *layout.get_or_insert(op.layout());
            if op.layout() != expected {
                return Err(InterfaceError::LayoutMismatch { part, expected, found: op.layout() });
            }
            let (ra, cs) = expected.dofs();
            let m = op.matrix();
            for r in 0..m.nrows() {
                let row = ra * p.aerodynamic[r / ra] + r % ra;
                for c in 0..m.ncols() {
                    let v = m[(r, c)];
                    if v != 0.0 {
                        triplets.push(Triplet::new(row, cs * p.structural[c / cs] + c % cs, v));
                    }
                }
            }
        }
        let layout = layout.unwrap_or(Layout::Scalar);
        let (ra, cs) = layout.dofs();
        let matrix = SparseColMat::try_new_from_triplets(ra * aerodynamic.len(), cs * structural.len(), &triplets)
            .map_err(|e| InterfaceError::Singular { spline: "coupling", detail: format!("sparse assembly: {e:?}") })?;
        Ok(GlobalOperator { layout, matrix })
    }
}

/// Maps the point indices of a part's error to the global lists.
fn globalise(e: InterfaceError, p: &Part) -> InterfaceError {
    let s = |i: usize| p.structural.get(i).copied().unwrap_or(i);
    match e {
        InterfaceError::NonFinite { spline, set, index } => {
            let index = match set {
                PointSet::Structural => s(index),
                PointSet::Aerodynamic => p.aerodynamic.get(index).copied().unwrap_or(index),
            };
            InterfaceError::NonFinite { spline, set, index }
        }
        InterfaceError::OutsideSupport { spline, index, distance, radius } => InterfaceError::OutsideSupport {
            spline,
            index: p.aerodynamic.get(index).copied().unwrap_or(index),
            distance,
            radius,
        },
        InterfaceError::Duplicate { spline, first, second } => {
            InterfaceError::Duplicate { spline, first: s(first), second: s(second) }
        }
        InterfaceError::ZeroSegment { spline, segment, first, second } => {
            InterfaceError::ZeroSegment { spline, segment, first: s(first), second: s(second) }
        }
        other => other,
    }
}

impl GlobalOperator {
    /// The layout shared by the parts.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The sparse matrix I.
    pub fn matrix(&self) -> &SparseColMat<usize, f64> {
        &self.matrix
    }

    /// I as a dense matrix.
    pub fn to_dense(&self) -> Mat<f64> {
        let mut d = Mat::<f64>::zeros(self.matrix.nrows(), self.matrix.ncols());
        let (ptr, rows, vals) = (self.matrix.col_ptr(), self.matrix.row_idx(), self.matrix.val());
        for c in 0..self.matrix.ncols() {
            for k in ptr[c]..ptr[c + 1] {
                d[(rows[k], c)] += vals[k];
            }
        }
        d
    }

    /// I as a dense [`Operator`] (with its displacement and force helpers).
    pub fn to_operator(&self) -> Result<Operator, InterfaceError> {
        Operator::new(self.layout, self.to_dense())
    }

    /// y = I x.
    pub fn apply(&self, x: &[f64]) -> Result<Vec<f64>, InterfaceError> {
        let n = self.matrix.ncols();
        if x.len() != n {
            return Err(InterfaceError::Dimension { what: "structural DOFs", expected: n, got: x.len() });
        }
        let mut y = vec![0.0; self.matrix.nrows()];
        let (ptr, rows, vals) = (self.matrix.col_ptr(), self.matrix.row_idx(), self.matrix.val());
        for c in 0..n {
            for k in ptr[c]..ptr[c + 1] {
                y[rows[k]] += vals[k] * x[c];
            }
        }
        Ok(y)
    }

    /// y = Iᵀ f.
    pub fn apply_transpose(&self, f: &[f64]) -> Result<Vec<f64>, InterfaceError> {
        let m = self.matrix.nrows();
        if f.len() != m {
            return Err(InterfaceError::Dimension { what: "aerodynamic DOFs", expected: m, got: f.len() });
        }
        let (ptr, rows, vals) = (self.matrix.col_ptr(), self.matrix.row_idx(), self.matrix.val());
        Ok((0..self.matrix.ncols()).map(|c| (ptr[c]..ptr[c + 1]).map(|k| vals[k] * f[rows[k]]).sum()).collect())
    }
}
