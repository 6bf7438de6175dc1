//! The error type of `fdi-structure`.

use std::path::PathBuf;

/// Everything that can go wrong while building, analysing or simulating a model.
///
/// Indices inside messages are 1-based, as the user wrote them.
#[derive(Debug, thiserror::Error)]
pub enum StructureError {
    /// The model file could not be read.
    #[error("cannot read model file {path}: {error}")]
    Io {
        /// File that failed.
        path: PathBuf,
        /// Underlying I/O error (part of the message, so not repeated as a source).
        error: std::io::Error,
    },
    /// The model file is not valid TOML or does not match the schema.
    #[error("invalid model file {path}: {error}")]
    Parse {
        /// File that failed.
        path: PathBuf,
        /// Where and what the TOML reader reported.
        error: fdi_vocab::TomlError,
    },
    /// A value in the model description is out of range or inconsistent.
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// The mass matrix has no Cholesky factor.
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// The stiffness matrix has a clearly negative eigenvalue.
    #[error("the stiffness matrix is not positive semidefinite (eigenvalue {eigenvalue:e})")]
    StiffnessIndefinite {
        /// Most negative eigenvalue of the mass-normalised stiffness.
        eigenvalue: f64,
    },
    /// A fault or structural change refers to something the model lacks.
    #[error("{what} {index} is out of range: the model has {count}")]
    IndexOutOfRange {
        /// Kind of thing indexed (sensor, actuator, mass, spring, ...).
        what: &'static str,
        /// The 1-based index given.
        index: usize,
        /// How many the model has.
        count: usize,
    },
    /// A fault specification string could not be understood.
    #[error("invalid fault '{spec}': {reason}")]
    InvalidFault {
        /// The specification as given.
        spec: String,
        /// Why it was rejected.
        reason: String,
    },
    /// Simulation settings are invalid.
    #[error("invalid simulation settings: {0}")]
    InvalidSimulation(String),
    /// A dense decomposition failed to converge.
    #[error("{operation} failed to converge")]
    Decomposition {
        /// Which decomposition.
        operation: &'static str,
    },
    /// A computation produced NaN or infinity.
    #[error("{0} produced non-finite values")]
    NonFinite(&'static str),
}

/// Result alias of this crate.
pub type Result<T, E = StructureError> = std::result::Result<T, E>;
