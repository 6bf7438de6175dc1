//! The error type of `fdi-pipeline`.

/// What can go wrong in the pipeline; each stage's error keeps its own message.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// A test could not be processed.
    #[error("{side} {name}: {message}")]
    Record {
        /// Healthy or current.
        side: crate::Side,
        /// The test ("test 3", or its file).
        name: String,
        /// What went wrong.
        message: String,
    },
    /// A data file is unreadable or malformed (the error names the file and line).
    #[error(transparent)]
    Data(#[from] fdi_data::DataError),
    /// Settings out of range.
    #[error("invalid settings: {0}")]
    Config(String),
    /// Healthy and current data (or a stored baseline) do not fit together.
    #[error("{0}")]
    Mismatch(String),
    /// Identification failed.
    #[error(transparent)]
    Era(#[from] fdi_era::EraError),
    /// Alignment failed.
    #[error(transparent)]
    Align(#[from] fdi_align::AlignError),
    /// Statistics failed.
    #[error(transparent)]
    Outlier(#[from] fdi_outlier::OutlierError),
    /// The expert system rejected its input.
    #[error(transparent)]
    Expert(#[from] fdi_expert::ExpertError),
    /// A result came out NaN or infinite; it is reported instead of being written.
    #[error("the {0} came out non-finite (NaN or infinite); please report this with the data")]
    NonFinite(String),
    /// Simulation settings or model.
    #[error(transparent)]
    Structure(#[from] fdi_structure::StructureError),
}

/// Result alias of this crate.
pub type Result<T, E = PipelineError> = std::result::Result<T, E>;
