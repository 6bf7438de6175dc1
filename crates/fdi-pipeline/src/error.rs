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
    /// A settings file (pipeline, study or robustness matrix) cannot be read.
    #[error("cannot read settings file {path}: {reason}")]
    Unreadable {
        /// The file.
        path: std::path::PathBuf,
        /// The system's words.
        reason: String,
    },
    /// Settings that are not valid TOML or have unknown keys.
    #[error("invalid settings{}: {error}", path.as_ref().map(|p| format!(" in {}", p.display())).unwrap_or_default())]
    Toml {
        /// The file, when they came from one.
        path: Option<std::path::PathBuf>,
        /// Where and what.
        error: fdi_vocab::TomlError,
    },
    /// A current test with other channels than the baseline's.
    #[error("channel mismatch: {expected} {what} in the baseline, {found} in {name}")]
    ChannelMismatch {
        /// `inputs` or `outputs`.
        what: &'static str,
        /// The baseline's count.
        expected: usize,
        /// The test's count.
        found: usize,
        /// The test.
        name: String,
    },
    /// A current test sampled at another interval than the baseline's.
    #[error(
        "sample interval mismatch: {} s in the baseline, {} s in {name}",
        fdi_vocab::Number(*expected),
        fdi_vocab::Number(*found)
    )]
    IntervalMismatch {
        /// The baseline's interval (s).
        expected: f64,
        /// The test's interval (s).
        found: f64,
        /// The test.
        name: String,
    },
    /// A Hankel matrix longer than the records.
    #[error(
        "the {alpha} x {beta} block Hankel matrix (stride {stride}) needs {needed} Markov \
         parameters, more than the {samples} samples of {name} can give; {hint}"
    )]
    HankelTooLong {
        /// Block rows.
        alpha: usize,
        /// Block columns.
        beta: usize,
        /// Samples between blocks.
        stride: usize,
        /// Markov parameters it needs.
        needed: usize,
        /// Samples of the record (after decimation).
        samples: usize,
        /// The record.
        name: String,
        /// What to do about it.
        hint: &'static str,
    },
    /// A Hankel matrix too large for memory.
    #[error(
        "the {alpha} x {beta} block Hankel matrix would be {rows} x {cols} ({gib:.1} GiB); \
         at most {limit_gib} GiB is allowed: give a smaller --hankel"
    )]
    HankelTooLarge {
        /// Block rows.
        alpha: usize,
        /// Block columns.
        beta: usize,
        /// Matrix rows (alpha x outputs).
        rows: usize,
        /// Matrix columns (beta x inputs).
        cols: usize,
        /// Its size in GiB.
        gib: f64,
        /// The limit in GiB.
        limit_gib: f64,
    },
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
