//! The error type of `fdi-expert`.

use std::path::PathBuf;

use fdi_vocab::TomlError;

/// What can go wrong when reading thresholds or classifying.
#[derive(Debug, thiserror::Error)]
pub enum ExpertError {
    /// A thresholds file cannot be read.
    #[error("cannot read thresholds file {path}: {reason}")]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// The system's words.
        reason: String,
    },
    /// Thresholds that are not valid TOML or have unknown keys.
    #[error("invalid thresholds: {0}")]
    Parse(TomlError),
    /// What was wrong with the thresholds in a file.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        error: Box<ExpertError>,
    },
    /// A threshold that is not finite and positive.
    #[error("threshold {name} is {}; it must be finite and positive", fdi_vocab::Number(*value))]
    Threshold {
        /// Its key in the thresholds file.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A rule-set name that is neither `paper` nor `improved`.
    #[error("unknown rules '{name}' (paper or improved)")]
    UnknownRules {
        /// The name given.
        name: String,
    },
    /// Coefficients or evidence that cannot be classified.
    #[error(transparent)]
    Vocab(#[from] fdi_vocab::VocabError),
}

/// Result alias of this crate.
pub type Result<T, E = ExpertError> = std::result::Result<T, E>;
