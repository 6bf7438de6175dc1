//! The error type of `fdi-outlier`.

use fdi_vocab::Number;

/// What can go wrong while scoring realizations.
///
/// Slot and realization numbers in the variants are 1-based.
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
    /// No realizations were given where some are needed.
    #[error("no {what}")]
    Empty {
        /// "healthy realizations" or "current realizations".
        what: &'static str,
    },
    /// A realization whose dimensions differ from the first healthy one's.
    #[error(
        "realization {realization} has {} states, {} inputs, {} outputs and {} modes; \
         expected {}, {}, {} and {}",
        .found.0, .found.1, .found.2, .found.3,
        .expected.0, .expected.1, .expected.2, .expected.3
    )]
    ShapeMismatch {
        /// 1-based realization, in the order given.
        realization: usize,
        /// (states, inputs, outputs, modes) of the first healthy realization.
        expected: (usize, usize, usize, usize),
        /// (states, inputs, outputs, modes) of this one.
        found: (usize, usize, usize, usize),
    },
    /// Too few healthy values of a slot to estimate its mean and covariance.
    #[error("{group} {slot}: {count} healthy values; at least {needed} are needed")]
    TooFewRealizations {
        /// "A row", "B column", "C row" or "mode".
        group: &'static str,
        /// 1-based slot.
        slot: usize,
        /// Healthy values of the slot.
        count: usize,
        /// Values the estimate needs.
        needed: usize,
    },
    /// A real-valued setting out of its range.
    #[error("invalid setting: {name} must {rule}, got {}", Number(*.value))]
    Setting {
        /// The setting ("shift_scatter").
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must do ("be positive", "lie in (0, 1)").
        rule: &'static str,
    },
    /// The excitation fractions are not ordered within (0, 1].
    #[error(
        "invalid setting: need 0 < unexcited_fraction < excited_fraction <= 1, got {} and {}",
        Number(*.unexcited), Number(*.excited)
    )]
    FractionOrder {
        /// `unexcited_fraction`.
        unexcited: f64,
        /// `excited_fraction`.
        excited: f64,
    },
    /// A name of statistics settings that is neither preset.
    #[error("invalid setting: unknown statistics '{name}' (robust or paper)")]
    UnknownPreset {
        /// The name given.
        name: String,
    },
    /// A computation produced NaN or infinity.
    #[error("{0} produced non-finite values")]
    NonFinite(&'static str),
}

/// Result alias of this crate.
pub type Result<T, E = OutlierError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::OutlierError;

    /// The wording of the messages assembled from fields.
    #[test]
    fn messages_read_as_sentences() {
        assert_eq!(
            OutlierError::ShapeMismatch {
                realization: 1,
                expected: (2, 1, 2, 1),
                found: (3, 1, 3, 2)
            }
            .to_string(),
            "realization 1 has 3 states, 1 inputs, 3 outputs and 2 modes; expected 2, 1, 2 and 1"
        );
        assert_eq!(
            OutlierError::Setting {
                name: "excitation_false_alarm",
                value: 1e-9,
                rule: "lie in (0, 1)"
            }
            .to_string(),
            "invalid setting: excitation_false_alarm must lie in (0, 1), got 1e-9"
        );
        assert_eq!(
            OutlierError::FractionOrder {
                unexcited: 0.95,
                excited: 0.9
            }
            .to_string(),
            "invalid setting: need 0 < unexcited_fraction < excited_fraction <= 1, got 0.95 and \
             0.9"
        );
        assert_eq!(
            OutlierError::TooFewRealizations {
                group: "A row",
                slot: 1,
                count: 2,
                needed: 3
            }
            .to_string(),
            "A row 1: 2 healthy values; at least 3 are needed"
        );
    }
}
