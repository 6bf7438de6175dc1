//! The error type of `fdi-outlier`.

/// What can go wrong while scoring realizations.
#[derive(Debug, thiserror::Error)]
pub enum OutlierError {
    /// The sample covariance of a slot cannot be inverted.
    #[error(
        "the healthy covariance of {group} {slot} is singular ({variables} variables from \
         {realizations} realizations); use the robust statistics (shrinkage covariance)"
    )]
    SingularCovariance {
        /// "A row", "B column", "C row" or "mode".
        group: &'static str,
        /// 1-based slot.
        slot: usize,
        /// Variables of the slot.
        variables: usize,
        /// Healthy realizations that entered the estimate.
        realizations: usize,
    },
    /// Observations of different shapes or too few of them.
    #[error("{0}")]
    Shape(String),
    /// An option is out of range.
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    /// A computation produced NaN or infinity.
    #[error("{0} produced non-finite values")]
    NonFinite(&'static str),
}

/// Result alias of this crate.
pub type Result<T, E = OutlierError> = std::result::Result<T, E>;
