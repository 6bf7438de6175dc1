//! The error type of `fdi-align`.

/// What can go wrong while aligning realizations.
///
/// Mode numbers in the variants are 1-based, in the reference's order.
#[derive(Debug, thiserror::Error)]
pub enum AlignError {
    /// The reference has no states, so there is nothing to align to.
    #[error("the reference has no states")]
    NoStates,
    /// The realization and the reference differ in order, inputs or outputs.
    #[error(
        "cannot align a realization with {} states, {} inputs and {} outputs to a reference \
         with {}, {} and {}",
        .found.0, .found.1, .found.2, .expected.0, .expected.1, .expected.2
    )]
    ShapeMismatch {
        /// (states, inputs, outputs) of the reference.
        expected: (usize, usize, usize),
        /// (states, inputs, outputs) of the realization.
        found: (usize, usize, usize),
    },
    /// The transform is numerically singular.
    #[error("the similarity transform is singular (condition {condition:.2e})")]
    Singular {
        /// Condition number of T (infinite if not finite).
        condition: f64,
    },
    /// The realization and the reference have different numbers of oscillatory or real modes.
    #[error(
        "modal alignment: the reference has {reference_oscillatory} oscillatory and \
         {reference_real} real modes, the realization {oscillatory} and {real}"
    )]
    ModeCounts {
        /// Oscillatory modes (complex pairs) of the reference.
        reference_oscillatory: usize,
        /// Real modes of the reference.
        reference_real: usize,
        /// Oscillatory modes of the realization.
        oscillatory: usize,
        /// Real modes of the realization.
        real: usize,
    },
    /// No mode of the realization pairs with an oscillatory mode of the reference.
    #[error("modal alignment: no mode pairs with reference mode {mode} at {frequency_hz:.4} Hz")]
    UnpairedMode {
        /// 1-based reference mode.
        mode: usize,
        /// Its frequency (Hz).
        frequency_hz: f64,
    },
    /// The paired modes span a different number of states than the realization has.
    #[error("modal alignment: the modes span {spanned} of {states} states")]
    ModesSpan {
        /// States the paired modes span (two per oscillatory mode, one per real mode).
        spanned: usize,
        /// States of the realization.
        states: usize,
    },
    /// A count setting out of its range.
    #[error("invalid setting: {name} must {rule}, got {value}")]
    Setting {
        /// The setting ("blocks").
        name: &'static str,
        /// Its value.
        value: usize,
        /// What it must do ("be at least 1").
        rule: &'static str,
    },
    /// Too few blocks of Q (or P) to determine the states.
    #[error(
        "invalid setting: {blocks} blocks of {channels} {what} cannot determine {states} states"
    )]
    TooFewBlocks {
        /// Blocks of Q (P).
        blocks: usize,
        /// Inputs (outputs) per block.
        channels: usize,
        /// "inputs" (controllability) or "outputs" (observability).
        what: &'static str,
        /// States of the reference.
        states: usize,
    },
    /// The aligner lacks what its method needs of the reference (a bug: it is prepared with it).
    #[error("the aligner was prepared without the reference's {what}")]
    Unprepared {
        /// What is missing ("observability pseudo-inverse").
        what: &'static str,
    },
    /// A decomposition failed.
    #[error("{0} failed to converge")]
    Decomposition(&'static str),
    /// An error of the realization layer.
    #[error(transparent)]
    Era(#[from] fdi_era::EraError),
}

/// Result alias of this crate.
pub type Result<T, E = AlignError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::AlignError;

    /// The wording of the messages assembled from fields.
    #[test]
    fn messages_read_as_sentences() {
        assert_eq!(
            AlignError::ShapeMismatch {
                expected: (6, 2, 3),
                found: (4, 2, 3)
            }
            .to_string(),
            "cannot align a realization with 4 states, 2 inputs and 3 outputs to a reference \
             with 6, 2 and 3"
        );
        assert_eq!(
            AlignError::UnpairedMode {
                mode: 2,
                frequency_hz: 3.25
            }
            .to_string(),
            "modal alignment: no mode pairs with reference mode 2 at 3.2500 Hz"
        );
        assert_eq!(
            AlignError::Setting {
                name: "blocks",
                value: 0,
                rule: "be at least 1"
            }
            .to_string(),
            "invalid setting: blocks must be at least 1, got 0"
        );
        assert_eq!(
            AlignError::TooFewBlocks {
                blocks: 2,
                channels: 2,
                what: "inputs",
                states: 6
            }
            .to_string(),
            "invalid setting: 2 blocks of 2 inputs cannot determine 6 states"
        );
    }
}
