//! Error types of the mesh library.

use std::fmt;
use std::path::PathBuf;
use thiserror::Error;

/// An inconsistency in mesh data (indices, topology, orientation), independent of any file.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum MeshError {
    /// A point index outside `0..n_points`.
    #[error("{context}: point index {index} is out of range (the mesh has {n_points} points)")]
    PointIndex {
        /// Where the index was found (e.g. "cell 12").
        context: String,
        /// The offending index.
        index: usize,
        /// Number of points.
        n_points: usize,
    },
    /// A cell that cannot be used (wrong vertex count, repeated vertex, not closed, inverted).
    #[error("cell {cell}: {reason}")]
    Cell {
        /// Cell index (0-based, in the order the cells were given).
        cell: usize,
        /// What is wrong.
        reason: String,
    },
    /// A face that cannot be used (too few vertices, repeated vertex, shared by more than two cells).
    #[error("face {face}: {reason}")]
    Face {
        /// Face index (0-based, in the order the faces were given or derived).
        face: usize,
        /// What is wrong.
        reason: String,
    },
    /// Patch definitions that do not fit the faces.
    #[error("patch `{patch}`: {reason}")]
    Patch {
        /// Patch name.
        patch: String,
        /// What is wrong.
        reason: String,
    },
    /// Any other structural problem.
    #[error("{0}")]
    Topology(String),
}

/// Where in a file a problem was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line number of a text file.
    Line(usize),
    /// 0-based byte offset (binary data).
    Byte(usize),
    /// The file as a whole.
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Byte(b) => write!(f, "byte {b}"),
            Location::File => write!(f, "file"),
        }
    }
}

/// An error reading or writing a mesh file; every variant names the file.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MeshIoError {
    /// The operating system refused to read or write the file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is malformed or corrupt at a known place.
    #[error("{}:{at}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where the problem is.
        at: Location,
        /// What was found and what was expected.
        message: String,
    },
    /// The file is well formed but uses a feature this reader does not support.
    #[error("{}: unsupported: {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The feature.
        what: String,
    },
    /// The file parsed but describes an invalid mesh.
    #[error("{}: invalid mesh: {source}", path.display())]
    Mesh {
        /// The file.
        path: PathBuf,
        /// The mesh inconsistency.
        source: MeshError,
    },
}

impl MeshIoError {
    /// An I/O error for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        MeshIoError::Io { path: path.into(), source }
    }

    /// A mesh inconsistency found in the data of `path`.
    pub fn mesh(path: impl Into<PathBuf>, source: MeshError) -> Self {
        MeshIoError::Mesh { path: path.into(), source }
    }
}
