//! The error type of `fdi-expert`.

/// What can go wrong when reading thresholds or classifying.
#[derive(Debug, thiserror::Error)]
pub enum ExpertError {
    /// A thresholds file is not valid TOML or has unknown keys.
    #[error("invalid thresholds: {0}")]
    Parse(String),
    /// A threshold or a rule name is out of range.
    #[error("{0}")]
    Invalid(String),
    /// Coefficients or evidence that cannot be classified.
    #[error(transparent)]
    Vocab(#[from] fdi_vocab::VocabError),
}

/// Result alias of this crate.
pub type Result<T, E = ExpertError> = std::result::Result<T, E>;
