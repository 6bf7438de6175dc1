//! The error type of `fdi-vocab`.

/// Coefficients or evidence that cannot be classified.
#[derive(Debug, thiserror::Error)]
pub enum VocabError {
    /// Coefficients JSON that does not parse (or has unknown keys).
    #[error("invalid coefficients: {reason}")]
    Parse {
        /// The JSON reader's words.
        reason: String,
    },
    /// A coefficient is negative, NaN or infinite.
    #[error("coefficient {name} is {}; it must be finite and non-negative", crate::Number(*value))]
    Coefficient {
        /// Its key (`a_dis_chg`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The healthy n_cc, a divisor, is zero.
    #[error("n_cc_healthy must be positive")]
    ZeroHealthyNcc,
    /// A system without inputs.
    #[error("the system must have at least one input")]
    NoInputs,
    /// A gain, deviation or misfit is NaN or infinite.
    #[error("evidence value {}; gains, deviations and misfit must be finite", crate::Number(*value))]
    Evidence {
        /// The value given.
        value: f64,
    },
    /// A negative misfit.
    #[error("misfit_chg must be non-negative")]
    NegativeMisfit,
}

/// Result alias of this crate.
pub type Result<T, E = VocabError> = std::result::Result<T, E>;
