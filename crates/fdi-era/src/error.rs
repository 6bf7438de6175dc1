//! The error type of `fdi-era`.

/// Everything that can go wrong while estimating Markov parameters or a realization.
#[derive(Debug, thiserror::Error)]
pub enum EraError {
    /// Input and output records disagree or are empty.
    #[error("{0}")]
    Shape(String),
    /// A sample is NaN or infinite.
    #[error("{what} holds a non-finite value at sample {sample} (column {column})")]
    NonFinite {
        /// Which record (inputs or outputs).
        what: &'static str,
        /// 0-based sample.
        sample: usize,
        /// 1-based column.
        column: usize,
    },
    /// The record cannot support the requested estimate.
    #[error("record too short: {0}")]
    TooShort(String),
    /// The OKID regression has no unique solution.
    #[error(
        "the OKID regression is rank deficient (scaled condition estimate {condition:.2e}); \
         lower the observer order (now {observer_order}), excite every input, or set a \
         regularisation"
    )]
    RankDeficient {
        /// Observer order used.
        observer_order: usize,
        /// Estimated condition number of the scaled normal equations.
        condition: f64,
    },
    /// A channel is identically zero, so its coefficients are undetermined.
    #[error("{what} {column} is identically zero; its response cannot be estimated")]
    SilentChannel {
        /// "input" or "output".
        what: &'static str,
        /// 1-based column.
        column: usize,
    },
    /// A channel holds the same nonzero value throughout (a stuck sensor or an unexcited input).
    #[error(
        "{what} {column} is constant ({value}) over the record; a constant carries no dynamic \
         information"
    )]
    ConstantChannel {
        /// "input" or "output".
        what: &'static str,
        /// 1-based column.
        column: usize,
        /// The value it holds.
        value: f64,
    },
    /// Two channels are proportional, so the regression cannot separate them.
    #[error(
        "{first} and {second} are proportional (the same signal up to a factor), so their \
         effects cannot be told apart; remove one or drive the inputs independently"
    )]
    ProportionalChannels {
        /// The first channel ("input 1").
        first: String,
        /// The second channel.
        second: String,
    },
    /// A channel that no regression can use (one spike, or values lost to underflow).
    #[error("{0}")]
    Degenerate(String),
    /// An option is out of range.
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    /// The requested order exceeds what the Hankel matrix supports.
    #[error("order {requested} exceeds the numerical rank {rank} of the Hankel matrix")]
    OrderTooHigh {
        /// Requested order.
        requested: usize,
        /// Numerical rank of H(0).
        rank: usize,
    },
    /// Impulse records that cannot be turned into Markov parameters.
    #[error("impulse record: {0}")]
    Impulse(String),
    /// A dense decomposition failed to converge.
    #[error("{0} failed to converge")]
    Decomposition(&'static str),
    /// A computation produced NaN or infinity.
    #[error("{0} produced non-finite values")]
    NumericalFailure(&'static str),
}

/// Result alias of this crate.
pub type Result<T, E = EraError> = std::result::Result<T, E>;
