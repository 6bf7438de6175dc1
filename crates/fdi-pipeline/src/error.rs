//! The error type of `fdi-pipeline`.

use fdi_vocab::Number;

use crate::Side;

/// What can go wrong in the pipeline; each stage's error keeps its own message.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// A test could not be processed.
    #[error("{side} {name}: {problem}")]
    Record {
        /// Healthy or current.
        side: Side,
        /// The test ("test 3", or its file).
        name: String,
        /// What went wrong.
        problem: RecordProblem,
    },
    /// The one record of an identification (`fdi identify`) could not be processed.
    #[error("{problem}")]
    Single {
        /// What went wrong.
        problem: RecordProblem,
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
    /// A setting out of its range.
    #[error("invalid settings: {key} {problem}")]
    Setting {
        /// The key, as written in the settings file.
        key: &'static str,
        /// What is wrong with its value.
        problem: SettingProblem,
    },
    /// An error inside one part of a settings file (a file, a section, a system).
    #[error("{context}: {error}")]
    Within {
        /// The part: a file, `[pipeline]`, `system 'frame'`, ...
        context: String,
        /// What went wrong there.
        error: Box<PipelineError>,
    },
    /// A study without scenarios.
    #[error("invalid settings: the study has no [[case]]")]
    NoCases,
    /// A case naming a system the study does not define.
    #[error("invalid settings: case {case} uses unknown system '{system}'")]
    UnknownSystem {
        /// The case.
        case: String,
        /// The system it names.
        system: String,
    },
    /// A system without a model or simulation settings, and no study-wide default.
    #[error("invalid settings: system '{system}' has no {what} (and the study none)")]
    MissingForSystem {
        /// The system.
        system: String,
        /// `model` or `simulation settings`.
        what: &'static str,
    },
    /// A point actuator outside the model.
    #[error("invalid settings: actuator at dof {dof}; the model has dofs 1..{dofs}")]
    ActuatorOutside {
        /// The 1-based degree of freedom asked.
        dof: usize,
        /// The model's degrees of freedom.
        dofs: usize,
    },
    /// A reference test that does not exist.
    #[error("invalid settings: reference test {test} does not exist ({tests} healthy tests)")]
    NoReferenceTest {
        /// The 1-based test asked.
        test: usize,
        /// Healthy tests there are.
        tests: usize,
    },
    /// A test with other channels than the first of its set.
    #[error(
        "{side} {name} has {inputs} inputs and {outputs} outputs, {first} has {first_inputs} and \
         {first_outputs}"
    )]
    ChannelsDiffer {
        /// Healthy or current.
        side: Side,
        /// The test.
        name: String,
        /// Its inputs.
        inputs: usize,
        /// Its outputs.
        outputs: usize,
        /// The first test of the set.
        first: String,
        /// Its inputs.
        first_inputs: usize,
        /// Its outputs.
        first_outputs: usize,
    },
    /// A test sampled at another interval than the first of its set.
    #[error(
        "{side} {name} has sample interval {} s, {first} has {} s",
        Number(*dt),
        Number(*first_dt)
    )]
    IntervalsDiffer {
        /// Healthy or current.
        side: Side,
        /// The test.
        name: String,
        /// Its interval (s).
        dt: f64,
        /// The first test of the set.
        first: String,
        /// Its interval (s).
        first_dt: f64,
    },
    /// No tests on one side.
    #[error("no {side} tests")]
    NoTests {
        /// Healthy or current.
        side: Side,
    },
    /// Too few healthy realizations for the statistics.
    #[error(
        "{found} healthy realizations; at least {} are needed for statistics (more tests, \
         --segments or --augment)",
        fdi_outlier::MIN_HEALTHY
    )]
    TooFewRealizations {
        /// Realizations there are.
        found: usize,
    },
    /// Too few healthy realizations aligned to the reference.
    #[error(
        "only {found} healthy realizations could be aligned to the reference; at least {} are \
         needed for statistics",
        fdi_outlier::MIN_HEALTHY
    )]
    TooFewAligned {
        /// Realizations aligned.
        found: usize,
    },
    /// Too few healthy tests for the gain scatter.
    #[error("the gain scatter needs at least two healthy tests, got {found}")]
    TooFewForGains {
        /// Tests there are.
        found: usize,
    },
    /// No realization of one side reached the reference's coordinates.
    #[error(
        "no {side} realization can be brought into the reference's coordinates (every \
         similarity transform is singular)"
    )]
    NoneAligned {
        /// Healthy or current.
        side: Side,
    },
    /// A stored baseline that contradicts itself (truncated or hand-edited).
    #[error("inconsistent baseline: {detail}")]
    InconsistentBaseline {
        /// Which part of it.
        part: BaselinePart,
        /// What is wrong, with the numbers.
        detail: String,
    },
    /// A file that does not parse as a baseline file.
    #[error("{name}: not a valid baseline file: {reason}")]
    NotABaselineFile {
        /// The file.
        name: String,
        /// What the JSON reader reported.
        reason: String,
    },
    /// A file that cannot be read (a baseline file).
    #[error("cannot read {}: {reason}", path.display())]
    CannotRead {
        /// The file.
        path: std::path::PathBuf,
        /// The system's words.
        reason: String,
    },
    /// A result that cannot be written as JSON.
    #[error("cannot write {what} as JSON: {reason}")]
    CannotSerialize {
        /// What was written.
        what: &'static str,
        /// What the JSON writer reported.
        reason: String,
    },
    /// A simulation setting out of its range.
    #[error(transparent)]
    Simulation(#[from] crate::simulation::SimulationProblem),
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
    #[error("the {field} came out non-finite (NaN or infinite); please report this with the data")]
    NonFinite {
        /// The first such number of the report, by name.
        field: String,
    },
    /// Simulation settings or model.
    #[error(transparent)]
    Structure(#[from] fdi_structure::StructureError),
}

/// What is wrong with one setting's value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingProblem {
    /// A count below its minimum.
    #[error("must be at least {min}, got {found}")]
    AtLeast {
        /// The smallest allowed.
        min: usize,
        /// The value given.
        found: usize,
    },
    /// A count above its maximum.
    #[error("is {found}; at most {max}: {why}")]
    AtMost {
        /// The largest allowed.
        max: usize,
        /// The value given.
        found: usize,
        /// Why the limit is there.
        why: &'static str,
    },
    /// A number that must be positive and finite.
    #[error("must be positive, got {}", Number(*found))]
    NotPositive {
        /// The value given.
        found: f64,
    },
    /// A number that must exceed a bound.
    #[error("must be above {}, got {}", Number(*limit), Number(*found))]
    NotAbove {
        /// The bound.
        limit: f64,
        /// The value given.
        found: f64,
    },
    /// A number that must be finite and non-negative.
    #[error("must be finite and non-negative, got {}", Number(*found))]
    Negative {
        /// The value given.
        found: f64,
    },
    /// A number above its limit.
    #[error("is {}, above {}: {why}", Number(*found), Number(*limit))]
    Above {
        /// The largest allowed.
        limit: f64,
        /// The value given.
        found: f64,
        /// Why the limit is there.
        why: &'static str,
    },
    /// A setting that is meaningless without another one.
    #[error("needs {other}: {hint}")]
    Needs {
        /// The key it needs.
        other: &'static str,
        /// What to do.
        hint: &'static str,
    },
    /// A range [low, high] given the wrong way round.
    #[error("must be [low, high], got [{low}, {high}]")]
    Reversed {
        /// The first value given.
        low: f64,
        /// The second value given.
        high: f64,
    },
}

/// What is wrong with one test record.
#[derive(Debug, thiserror::Error)]
pub enum RecordProblem {
    /// Identification or its checks failed.
    #[error(transparent)]
    Era(#[from] fdi_era::EraError),
    /// Alignment failed.
    #[error(transparent)]
    Align(#[from] fdi_align::AlignError),
    /// A silent or constant channel in a healthy test.
    #[error("{error}; a baseline needs every channel working")]
    HealthyChannel {
        /// The channel check's error.
        error: fdi_era::EraError,
    },
    /// A gross outlier in a healthy test.
    #[error(
        "{glitch}: a recording fault (a glitch); repair or remove the sample, since a healthy \
         test defines what normal is"
    )]
    HealthyGlitch {
        /// The first one.
        glitch: fdi_data::Glitch,
    },
    /// A record too short for its segments.
    #[error("{samples} samples cannot be cut into {segments} segments of at least 2 samples")]
    TooShortToCut {
        /// Samples of the record.
        samples: usize,
        /// Segments asked.
        segments: usize,
    },
}

/// The part of a stored baseline found inconsistent, in the order it is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaselinePart {
    /// The file format version.
    Format,
    /// The reference realization.
    Reference,
    /// The statistics' slot models.
    SlotModels,
    /// The shapes of the healthy summaries.
    Shapes,
    /// The gain baseline.
    Gains,
    /// The healthy zeros of the outputs.
    Zeros,
    /// The healthy summaries' values (finite).
    Values,
    /// Values that are finite but impossible (counts, frequencies, shrinkage, caps).
    Ranges,
    /// The stabilisation diagram of the reference.
    Stabilisation,
}

/// Result alias of this crate.
pub type Result<T, E = PipelineError> = std::result::Result<T, E>;
