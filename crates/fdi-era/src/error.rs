//! The error type of `fdi-era`.

use std::fmt;

/// Everything that can go wrong while estimating Markov parameters or a realization.
///
/// Channel, record, set and input numbers in the variants are 1-based, as a user counts them;
/// Markov parameter numbers k are those of Yk (Y0 = D).
#[derive(Debug, thiserror::Error)]
pub enum EraError {
    /// Nothing was given where at least one item is needed.
    #[error("no {what}")]
    Empty {
        /// What is missing, with what it was for ("Markov parameters given", "records to
        /// choose an observer order on").
        what: &'static str,
    },
    /// The inputs and outputs of a record have different numbers of samples.
    #[error("inputs have {inputs} samples but outputs have {outputs}")]
    LengthMismatch {
        /// Samples (rows) of the inputs.
        inputs: usize,
        /// Samples (rows) of the outputs.
        outputs: usize,
    },
    /// A record or a Markov parameter without inputs or without outputs.
    #[error("{what} needs at least one input and one output (has {inputs} and {outputs})")]
    NoChannels {
        /// "a record" or "a Markov parameter".
        what: &'static str,
        /// Inputs it has.
        inputs: usize,
        /// Outputs it has.
        outputs: usize,
    },
    /// A Markov parameter whose shape differs from Y0's.
    #[error(
        "Markov parameter {block} is {}x{}, expected {}x{}",
        .found.0, .found.1, .expected.0, .expected.1
    )]
    BlockShape {
        /// k of the block Yk.
        block: usize,
        /// Shape (outputs, inputs) of Y0.
        expected: (usize, usize),
        /// Shape (rows, columns) of Yk.
        found: (usize, usize),
    },
    /// A matrix of the wrong shape.
    #[error(
        "{what} is {}x{}, expected {}x{}",
        .found.0, .found.1, .expected.0, .expected.1
    )]
    ShapeMismatch {
        /// Which matrix ("D", "the similarity transform", "the inverse similarity transform").
        what: &'static str,
        /// Shape (rows, columns) it must have.
        expected: (usize, usize),
        /// Shape (rows, columns) it has.
        found: (usize, usize),
    },
    /// A, B and C of a realization disagree on the number of states.
    #[error(
        "inconsistent realization: A {}x{}, B {}x{}, C {}x{}",
        .a.0, .a.1, .b.0, .b.1, .c.0, .c.1
    )]
    InconsistentRealization {
        /// Shape (rows, columns) of A.
        a: (usize, usize),
        /// Shape (rows, columns) of B.
        b: (usize, usize),
        /// Shape (rows, columns) of C.
        c: (usize, usize),
    },
    /// Markov parameter sets to average differ in length or block shape from the first.
    #[error(
        "set {set} has {blocks} blocks of {}x{}, the first has {first_blocks} of {}x{}",
        .shape.0, .shape.1, .first_shape.0, .first_shape.1
    )]
    SetsDiffer {
        /// 1-based number of the set.
        set: usize,
        /// Blocks of the set.
        blocks: usize,
        /// Block shape (outputs, inputs) of the set.
        shape: (usize, usize),
        /// Blocks of the first set.
        first_blocks: usize,
        /// Block shape (outputs, inputs) of the first set.
        first_shape: (usize, usize),
    },
    /// Markov parameter sets to average differ in sample interval from the first.
    #[error("set {set} has sample interval {dt} s, the first {first} s")]
    IntervalsDiffer {
        /// 1-based number of the set.
        set: usize,
        /// Sample interval of the set (s).
        dt: f64,
        /// Sample interval of the first set (s).
        first: f64,
    },
    /// Records that must share their channels differ from the first.
    #[error(
        "record {record} has {} inputs and {} outputs, the first has {} and {}",
        .channels.0, .channels.1, .first.0, .first.1
    )]
    RecordsDiffer {
        /// 1-based number of the record.
        record: usize,
        /// Channels (inputs, outputs) of the record.
        channels: (usize, usize),
        /// Channels (inputs, outputs) of the first record.
        first: (usize, usize),
    },
    /// Measured impulse responses differ in outputs from the first.
    #[error("impulse response {response} has {outputs} outputs, the first has {first}")]
    ResponsesDiffer {
        /// 1-based number of the response (the input pulsed).
        response: usize,
        /// Outputs (columns) of the response.
        outputs: usize,
        /// Outputs of the first response.
        first: usize,
    },
    /// No impulse record pulses an input.
    #[error("impulse record: input {input} is never pulsed")]
    NeverPulsed {
        /// 1-based input.
        input: usize,
    },
    /// An input of an impulse record holds more than one nonzero sample.
    #[error(
        "impulse record: record {record}, input {input}: {nonzero} nonzero samples; an \
         impulse input has one (use OKID for general inputs)"
    )]
    NotImpulse {
        /// 1-based record.
        record: usize,
        /// 1-based input.
        input: usize,
        /// Nonzero samples of the input.
        nonzero: usize,
    },
    /// Two inputs of an impulse record are pulsed at the same sample.
    #[error(
        "impulse record: record {record}: inputs {} and {} are pulsed at the same sample \
         {sample}; their responses cannot be separated (pulse one input per record)",
        .inputs.0, .inputs.1
    )]
    SimultaneousPulses {
        /// 1-based record.
        record: usize,
        /// The two 1-based inputs, in order.
        inputs: (usize, usize),
        /// 0-based sample of the pulses (sample k is at time k dt).
        sample: usize,
    },
    /// Fewer samples follow a pulse than the Markov parameters requested.
    #[error(
        "record too short: {}: {samples} samples after the pulse, {needed} Markov parameters \
         need {needed}",
        PulseSource { record: *.record, input: *.input }
    )]
    ImpulseTooShort {
        /// 1-based impulse record; `None` for a measured impulse response.
        record: Option<usize>,
        /// 1-based input pulsed (for a measured response, its number).
        input: usize,
        /// Samples from the pulse on (up to the next pulse or the end).
        samples: usize,
        /// Markov parameters requested, which need as many samples.
        needed: usize,
    },
    /// Too few Markov parameters for any Hankel matrix.
    #[error(
        "record too short: {count} Markov parameters cannot fill a Hankel matrix (at least \
         {needed} are needed)"
    )]
    TooFewMarkov {
        /// Markov parameters available (Y0 included).
        count: usize,
        /// Markov parameters the smallest Hankel pair needs.
        needed: usize,
    },
    /// The Hankel pair asked for reads beyond the Markov parameters available.
    #[error(
        "record too short: a {alpha} x {beta} block Hankel pair{} needs Markov parameters \
         Y0..Y{}, but only Y0..Y{} are available",
        StrideNote(*.stride), .needed.saturating_sub(1), .available.saturating_sub(1)
    )]
    HankelTooLarge {
        /// Block rows.
        alpha: usize,
        /// Block columns.
        beta: usize,
        /// Samples between blocks.
        stride: usize,
        /// Markov parameters the pair reads (Y0 included).
        needed: usize,
        /// Markov parameters available (Y0 included).
        available: usize,
    },
    /// So many channels that even a one-block Hankel matrix exceeds the SVD budget.
    #[error(
        "{outputs} outputs and {inputs} inputs make even a 1 x 1 block Hankel matrix exceed \
         the SVD budget"
    )]
    HankelBudget {
        /// Outputs of the Markov parameters.
        outputs: usize,
        /// Inputs of the Markov parameters.
        inputs: usize,
    },
    /// A record too short for the OKID regression of the observer order.
    #[error(
        "record too short: {samples} samples cannot determine an observer of order \
         {observer_order}: the regression has {unknowns} unknowns per output and needs at \
         least {needed} samples"
    )]
    ObserverTooShort {
        /// Samples of the record.
        samples: usize,
        /// Observer order p.
        observer_order: usize,
        /// Unknowns of the regression per output, r + p (r + m).
        unknowns: usize,
        /// Samples needed, p + unknowns.
        needed: usize,
    },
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
    /// Every input is constant: nothing excites the structure.
    #[error("every input is constant over the record: nothing excites the structure")]
    NoExcitation,
    /// Every output is constant: nothing was measured.
    #[error("every output is constant over the record: nothing was measured")]
    NothingMeasured,
    /// A channel that is zero (or overflows) over the rows of the observer-order scan.
    #[error("{what} {column} is zero over the record; no observer order can be chosen")]
    ScanSilentChannel {
        /// "input" or "output".
        what: &'static str,
        /// 1-based column.
        column: usize,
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
    /// A channel that is one spike: a single sample holds nearly all of its energy.
    #[error(
        "{what} {column} is one spike: sample {sample} ({value:e}) holds over 99.9 % of its \
         energy (a glitch or an overflow marker in the recording?)"
    )]
    SpikeChannel {
        /// "input" or "output".
        what: &'static str,
        /// 1-based column.
        column: usize,
        /// 1-based sample of the spike.
        sample: usize,
        /// The value of the spike.
        value: f64,
    },
    /// A channel whose values are so small that underflow has taken their precision.
    #[error(
        "{what} {column} peaks at {peak:.1e}: values this small lose their precision; record \
         it in other units"
    )]
    UnderflowChannel {
        /// "input" or "output".
        what: &'static str,
        /// 1-based column.
        column: usize,
        /// Largest magnitude of the channel.
        peak: f64,
    },
    /// A real-valued setting out of its range.
    #[error("invalid setting: {name} must {rule}, got {value}")]
    Setting {
        /// The setting ("the sample interval", "mode matching: max_cost").
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must do ("be positive", "lie in (0, 1)").
        rule: &'static str,
    },
    /// A count setting out of its range.
    #[error("invalid setting: {name} must {rule}, got {value}")]
    CountSetting {
        /// The setting ("the observer order", "the Hankel stride").
        name: &'static str,
        /// Its value.
        value: usize,
        /// What it must do ("be at least 1").
        rule: &'static str,
    },
    /// More (or fewer than one) Markov parameters to keep than there are.
    #[error("invalid setting: cannot keep {count} of {available} Markov parameters")]
    CannotKeep {
        /// Markov parameters asked for.
        count: usize,
        /// Markov parameters there are.
        available: usize,
    },
    /// A model order that the Hankel matrix's dimensions cannot hold.
    #[error(
        "invalid setting: order {order} needs alpha * outputs and beta * inputs of at least \
         {order} (have {rows} and {columns})"
    )]
    OrderExceedsHankel {
        /// Requested order.
        order: usize,
        /// Rows of the Hankel matrix, alpha * outputs.
        rows: usize,
        /// Columns of the Hankel matrix, beta * inputs.
        columns: usize,
    },
    /// The requested order exceeds what the Hankel matrix supports.
    #[error("order {requested} exceeds the numerical rank {rank} of the Hankel matrix")]
    OrderTooHigh {
        /// Requested order.
        requested: usize,
        /// Numerical rank of H(0).
        rank: usize,
    },
    /// A dense decomposition failed to converge.
    #[error("{0} failed to converge")]
    Decomposition(&'static str),
    /// A computation produced NaN or infinity.
    #[error("{0} produced non-finite values")]
    NumericalFailure(&'static str),
}

/// Where a pulse's response comes from: "record 2, input 1", or "response 3" when measured.
struct PulseSource {
    record: Option<usize>,
    input: usize,
}

impl fmt::Display for PulseSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.record {
            Some(record) => write!(f, "record {record}, input {}", self.input),
            None => write!(f, "response {}", self.input),
        }
    }
}

/// " with stride s" for strides above 1, nothing for 1.
struct StrideNote(usize);

impl fmt::Display for StrideNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0 > 1 {
            write!(f, " with stride {}", self.0)
        } else {
            Ok(())
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = EraError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::EraError;

    /// The wording of the messages whose text is assembled from parts.
    #[test]
    fn record_too_short_messages_read_as_sentences() {
        let shown = |e: EraError| e.to_string();
        assert_eq!(
            shown(EraError::ImpulseTooShort {
                record: Some(2),
                input: 1,
                samples: 30,
                needed: 40
            }),
            "record too short: record 2, input 1: 30 samples after the pulse, 40 Markov \
             parameters need 40"
        );
        assert_eq!(
            shown(EraError::ImpulseTooShort {
                record: None,
                input: 3,
                samples: 5,
                needed: 8
            }),
            "record too short: response 3: 5 samples after the pulse, 8 Markov parameters need 8"
        );
        let hankel = |stride| EraError::HankelTooLarge {
            alpha: 30,
            beta: 20,
            stride,
            needed: 51,
            available: 41,
        };
        assert_eq!(
            shown(hankel(1)),
            "record too short: a 30 x 20 block Hankel pair needs Markov parameters Y0..Y50, but \
             only Y0..Y40 are available"
        );
        assert!(shown(hankel(3)).contains("pair with stride 3 needs"));
    }

    /// The wording of the shape, channel and setting messages.
    #[test]
    fn shapes_channels_and_settings_read_as_sentences() {
        let shown = |e: EraError| e.to_string();
        assert_eq!(
            shown(EraError::BlockShape {
                block: 1,
                expected: (2, 1),
                found: (1, 2)
            }),
            "Markov parameter 1 is 1x2, expected 2x1"
        );
        assert_eq!(
            shown(EraError::InconsistentRealization {
                a: (2, 2),
                b: (3, 1),
                c: (1, 2)
            }),
            "inconsistent realization: A 2x2, B 3x1, C 1x2"
        );
        assert_eq!(
            shown(EraError::SimultaneousPulses {
                record: 1,
                inputs: (1, 3),
                sample: 0
            }),
            "impulse record: record 1: inputs 1 and 3 are pulsed at the same sample 0; their \
             responses cannot be separated (pulse one input per record)"
        );
        assert_eq!(
            shown(EraError::SpikeChannel {
                what: "output",
                column: 2,
                sample: 701,
                value: 1e308
            }),
            "output 2 is one spike: sample 701 (1e308) holds over 99.9 % of its energy (a glitch \
             or an overflow marker in the recording?)"
        );
        assert_eq!(
            shown(EraError::Setting {
                name: "the sample interval",
                value: 0.0,
                rule: "be positive"
            }),
            "invalid setting: the sample interval must be positive, got 0"
        );
        assert_eq!(
            shown(EraError::CountSetting {
                name: "the observer order",
                value: 0,
                rule: "be at least 1"
            }),
            "invalid setting: the observer order must be at least 1, got 0"
        );
    }
}
