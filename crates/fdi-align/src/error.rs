//! The error type of `fdi-align`.

/// What can go wrong while aligning realizations.
#[derive(Debug, thiserror::Error)]
pub enum AlignError {
    /// The realization and the reference differ in order, inputs or outputs.
    #[error("{0}")]
    Shape(String),
    /// The transform is numerically singular.
    #[error("the similarity transform is singular (condition {condition:.2e})")]
    Singular {
        /// Condition number of T (infinite if not finite).
        condition: f64,
    },
    /// The modes of a realization cannot be paired one-to-one with the reference's.
    #[error("modal alignment: {0}")]
    ModeMismatch(String),
    /// An option is out of range.
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    /// A decomposition failed.
    #[error("{0} failed to converge")]
    Decomposition(&'static str),
    /// An error of the realization layer.
    #[error(transparent)]
    Era(#[from] fdi_era::EraError),
}

/// Result alias of this crate.
pub type Result<T, E = AlignError> = std::result::Result<T, E>;
