//! Errors of structural models.

use thiserror::Error;

/// Why a structural model is not acceptable.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StructureError {
    /// A matrix is not square.
    #[error("the {matrix} matrix is not square: {rows} rows × {cols} columns")]
    NotSquare {
        /// Which matrix.
        matrix: &'static str,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix has the wrong size.
    #[error("the {matrix} matrix is {found}×{found} but the model has {expected} coordinates")]
    SizeMismatch {
        /// Which matrix.
        matrix: &'static str,
        /// Size of the model.
        expected: usize,
        /// Size of this matrix.
        found: usize,
    },
    /// A matrix has a NaN or infinite entry.
    #[error("the {matrix} matrix has a non-finite entry {value} at row {row}, column {col} (1-based)")]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
        /// The value.
        value: f64,
    },
    /// A matrix that must be symmetric is not.
    #[error(
        "the {matrix} matrix is not symmetric: entries ({row},{col}) = {a} and ({col},{row}) = {b} differ (1-based)"
    )]
    NotSymmetric {
        /// Which matrix.
        matrix: &'static str,
        /// 1-based row of the worst pair.
        row: usize,
        /// 1-based column of the worst pair.
        col: usize,
        /// Entry (row, col).
        a: f64,
        /// Entry (col, row).
        b: f64,
    },
    /// A matrix that must be positive definite is not.
    #[error("the {matrix} matrix is not positive definite (smallest eigenvalue {min_eigenvalue:e})")]
    NotPositiveDefinite {
        /// Which matrix.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A matrix that must be positive semi-definite is not.
    #[error("the {matrix} matrix is not positive semi-definite (smallest eigenvalue {min_eigenvalue:e})")]
    NotPositiveSemiDefinite {
        /// Which matrix.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The model has no coordinates.
    #[error("the model has no generalized coordinates")]
    Empty,
    /// A parameter is outside its valid range.
    #[error("{name} = {value} is invalid: expected {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// A list has the wrong length.
    #[error("{name} has {found} entries but the model has {expected} coordinates")]
    WrongLength {
        /// What list.
        name: &'static str,
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// An element is not acceptable.
    #[error("{kind} {id}: {message}")]
    Element {
        /// Element kind.
        kind: &'static str,
        /// User id.
        id: u32,
        /// What is wrong.
        message: String,
    },
    /// A rigid link is not acceptable.
    #[error("rigid link {id}: {message}")]
    Link {
        /// User id.
        id: u32,
        /// What is wrong.
        message: String,
    },
    /// The model as a whole is not acceptable.
    #[error("{0}")]
    Model(String),
    /// The constrained model can move without straining (a mechanism).
    #[error("the model has a mechanism: {0}")]
    Mechanism(String),
    /// A numerical decomposition failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
}
