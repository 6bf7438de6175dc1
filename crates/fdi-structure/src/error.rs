//! The error type of `fdi-structure`.

use std::path::PathBuf;

use fdi_vocab::Number;

use crate::fault::Fault;
use crate::frame::Direction;
use crate::model::Grounding;

mod subject;

pub use subject::Subject;
use subject::valued;

/// Everything that can go wrong while building, analysing or simulating a model.
///
/// Indices inside messages are 1-based, as the user wrote them. The variants from
/// [`OutOfRange`](Self::OutOfRange) to [`InapplicableChange`](Self::InapplicableChange) are
/// invalid model descriptions (their messages start `invalid model:`), those from
/// [`NoActuators`](Self::NoActuators) to [`UnknownExcitation`](Self::UnknownExcitation) invalid
/// simulation settings (`invalid simulation settings:`).
#[derive(Debug, thiserror::Error)]
pub enum StructureError {
    /// The model file could not be read.
    #[error("cannot read model file {path}: {error}")]
    Io {
        /// File that failed.
        path: PathBuf,
        /// Underlying I/O error (part of the message, so not repeated as a source).
        error: std::io::Error,
    },
    /// The model file is not valid TOML or does not match the schema.
    #[error("invalid model file {path}: {error}")]
    Parse {
        /// File that failed.
        path: PathBuf,
        /// Where and what the TOML reader reported.
        error: fdi_vocab::TomlError,
    },
    /// A value of the model is out of its range: a mass, a stiffness, a damping ratio, a
    /// section property, a scale factor.
    #[error("invalid model: {}; it must be {expected}", valued(.what, .quantity, .value))]
    OutOfRange {
        /// What holds the value (`mass 2`, `element 1 ('brace')`, `the damping ratio`).
        what: Subject,
        /// Which of its quantities, when it has several (`stiffness`, `area`).
        quantity: Option<&'static str>,
        /// The value given.
        value: f64,
        /// The rule (`positive`, `non-negative`, `in [0, 1)`, ...).
        expected: &'static str,
    },
    /// A part of the model lacks something it needs, or has a combination of keys it cannot.
    #[error("invalid model: {what} needs {needs}")]
    Needs {
        /// The part (`a chain`, `sensor 2`, `element 1`).
        what: Subject,
        /// What it needs (`at least one mass`, ``exactly one of `dof` ... or `weights` ``).
        needs: &'static str,
    },
    /// A chain's springs do not match its masses and grounding.
    #[error(
        "invalid model: a chain of {masses} masses grounded '{grounded}' needs {expected} \
         springs, found {found}"
    )]
    ChainSprings {
        /// Number of masses.
        masses: usize,
        /// Grounding.
        grounded: Grounding,
        /// Springs it needs.
        expected: usize,
        /// Springs given.
        found: usize,
    },
    /// The mass and stiffness matrices differ in size.
    #[error(
        "invalid model: mass matrix is {mass}x{mass} but stiffness matrix is {stiffness}x{stiffness}"
    )]
    MatrixSizes {
        /// Rows of the mass matrix.
        mass: usize,
        /// Rows of the stiffness matrix.
        stiffness: usize,
    },
    /// Modal damping does not give one ratio per mode.
    #[error("invalid model: modal damping needs one ratio per mode ({modes}), found {found}")]
    DampingRatioCount {
        /// Number of modes.
        modes: usize,
        /// Ratios given.
        found: usize,
    },
    /// Rayleigh damping leaves a mode with a ratio of 1 or more.
    #[error(
        "invalid model: Rayleigh damping makes mode {mode} critically damped or overdamped \
         (ratio {ratio})"
    )]
    Overdamped {
        /// The 1-based mode.
        mode: usize,
        /// Its damping ratio (infinite for a rigid-body mode with mass-proportional damping).
        ratio: f64,
    },
    /// A frame actuator's force vector is not finite, is zero, or comes with weights.
    #[error(
        "invalid model: actuator {actuator}: a force vector must be finite and not zero, \
         without weights"
    )]
    ForceVector {
        /// The 1-based actuator.
        actuator: usize,
    },
    /// Weights (of an actuator, a sensor, a rank-one element) not one per degree of freedom.
    #[error("invalid model: {what} has {found} weights; the model has {dofs} degrees of freedom")]
    WeightCount {
        /// Whose weights.
        what: Subject,
        /// Weights given.
        found: usize,
        /// Degrees of freedom of the model.
        dofs: usize,
    },
    /// Weights with a non-finite entry, or all zero.
    #[error("invalid model: {what} weights must be {expected}")]
    BadWeights {
        /// Whose weights.
        what: Subject,
        /// The rule (`finite and not all zero`, `finite`).
        expected: &'static str,
    },
    /// A degree of freedom outside the model.
    #[error("invalid model: {what} is at dof {dof}; dofs are numbered 1..{count}")]
    DofOutOfRange {
        /// What is placed there.
        what: Subject,
        /// The 1-based dof given.
        dof: usize,
        /// Degrees of freedom of the model.
        count: usize,
    },
    /// An element lists a degree of freedom twice.
    #[error("invalid model: {what} lists dof {dof} twice")]
    RepeatedDof {
        /// The element.
        what: Subject,
        /// The 1-based dof.
        dof: usize,
    },
    /// An element with `dofs` and no `matrix` lists neither one nor two dofs.
    #[error(
        "invalid model: {what} lists {count} dofs without a `matrix`: a spring joins one dof \
         to ground or two dofs"
    )]
    SpringDofs {
        /// The element.
        what: Subject,
        /// Dofs listed.
        count: usize,
    },
    /// An element matrix whose size is not that of its dofs.
    #[error("invalid model: {what} has {dofs} dofs but its matrix has {rows} rows")]
    ElementMatrixSize {
        /// The element.
        what: Subject,
        /// Dofs listed.
        dofs: usize,
        /// Rows of its matrix.
        rows: usize,
    },
    /// A node outside a frame or truss.
    #[error("invalid model: {what} is at node {node}; nodes are numbered 1..{count}")]
    NodeOutOfRange {
        /// What is placed there (an actuator, sensor, spring, support or point mass).
        what: Subject,
        /// The 1-based node given.
        node: usize,
        /// Nodes of the frame.
        count: usize,
    },
    /// An element joins a node outside the frame, or a node to itself.
    #[error(
        "invalid model: {what} joins nodes {} and {}; nodes are numbered 1..{count} and must \
         differ",
        .nodes[0],
        .nodes[1]
    )]
    ElementNodes {
        /// The element.
        what: Subject,
        /// Its 1-based end nodes as given.
        nodes: [usize; 2],
        /// Nodes of the frame.
        count: usize,
    },
    /// An actuator or sensor placed by node in a model that has no nodes.
    #[error(
        "invalid model: {what} is placed by node, which only frames and trusses have; use `dof`"
    )]
    NotAFrame {
        /// The actuator or sensor.
        what: Subject,
    },
    /// A node direction that is supported, or that the model does not keep.
    #[error(
        "invalid model: {what} is at node {node} direction {direction}, which is supported or \
         does not exist"
    )]
    NoSuchDof {
        /// What is placed there (an actuator, sensor or spring).
        what: Subject,
        /// The 1-based node.
        node: usize,
        /// The direction.
        direction: Direction,
    },
    /// A rotation named in a truss, which has translations only.
    #[error("invalid model: {what}: a truss has no rotation {direction}")]
    TrussRotation {
        /// What names it (a spring, or the node of a support).
        what: Subject,
        /// The rotation.
        direction: Direction,
    },
    /// A beam element in a truss.
    #[error("invalid model: {what} is a beam, but a truss has no rotations")]
    TrussBeam {
        /// The element.
        what: Subject,
    },
    /// An element names a section the file does not define.
    #[error("invalid model: {what} uses unknown section '{section}'")]
    UnknownSection {
        /// The element.
        what: Subject,
        /// The section name as given.
        section: String,
    },
    /// A beam's section lacks a positive torsion or bending property.
    #[error(
        "invalid model: section '{section}' of beam {what}: {property} is {value}; it must be \
         positive"
    )]
    BeamSection {
        /// The beam element.
        what: Subject,
        /// Its section.
        section: String,
        /// The property (`g`, `iy`, `iz` or `j`).
        property: &'static str,
        /// Its value.
        value: f64,
    },
    /// An element whose end nodes coincide.
    #[error("invalid model: {what} has zero length")]
    ZeroLength {
        /// The element.
        what: Subject,
    },
    /// A node coordinate is NaN or infinite.
    #[error("invalid model: node {node} has a non-finite coordinate")]
    NonFiniteCoordinate {
        /// The 1-based node.
        node: usize,
    },
    /// A frame or truss with no free degree of freedom.
    #[error("invalid model: every degree of freedom is supported")]
    AllSupported,
    /// A lumped-mass frame with a rotation that has no stiffness, which cannot be condensed.
    #[error(
        "invalid model: with lumped mass the rotations are condensed out, but some rotation has \
         no stiffness (a node joined by bars only): support it or use consistent mass"
    )]
    FreeRotation,
    /// A matrix without rows.
    #[error("invalid model: the {matrix} matrix is empty")]
    EmptyMatrix {
        /// Which matrix (`mass`, `stiffness`, `element 2`).
        matrix: Subject,
    },
    /// A matrix row of the wrong length.
    #[error(
        "invalid model: the {matrix} matrix has {rows} rows but row {row} has {entries} entries"
    )]
    RaggedMatrix {
        /// Which matrix.
        matrix: Subject,
        /// Its rows.
        rows: usize,
        /// The 1-based row.
        row: usize,
        /// Entries of that row.
        entries: usize,
    },
    /// A matrix entry is NaN or infinite.
    #[error("invalid model: the {matrix} matrix entry ({row}, {col}) is not finite")]
    NonFiniteEntry {
        /// Which matrix.
        matrix: Subject,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
    },
    /// A matrix that is not symmetric.
    #[error(
        "invalid model: the {matrix} matrix is not symmetric: entry ({row}, {col}) = {value} \
         but ({col}, {row}) = {mirror}"
    )]
    Asymmetric {
        /// Which matrix.
        matrix: Subject,
        /// 1-based row of the entry.
        row: usize,
        /// 1-based column of the entry.
        col: usize,
        /// Entry (row, col).
        value: f64,
        /// Entry (col, row).
        mirror: f64,
    },
    /// An element matrix of zeros.
    #[error("invalid model: the {matrix} matrix is zero")]
    ZeroMatrix {
        /// The element's matrix.
        matrix: Subject,
    },
    /// An element matrix with a clearly negative eigenvalue.
    #[error(
        "invalid model: the {matrix} matrix is not positive semi-definite (eigenvalue \
         {eigenvalue:e})"
    )]
    NotSemiDefinite {
        /// The element's matrix.
        matrix: Subject,
        /// Its most negative eigenvalue.
        eigenvalue: f64,
    },
    /// A natural frequency above the highest a model may have (1e9 Hz).
    #[error(
        "invalid model: a natural frequency of {} Hz, above {} Hz: check the masses and \
         stiffnesses for a unit error",
        Number(*.frequency_hz),
        Number(*.limit_hz)
    )]
    FrequencyTooHigh {
        /// The highest natural frequency (Hz).
        frequency_hz: f64,
        /// The limit (Hz).
        limit_hz: f64,
    },
    /// Natural frequencies spread wider than a model may have (a ratio of 1e8).
    #[error(
        "invalid model: natural frequencies from {} to {} Hz, a spread of {} (at most {}): no \
         sample interval records both ends; check the masses and stiffnesses for a unit error",
        Number(*.lowest_hz),
        Number(*.highest_hz),
        Number(*.spread),
        Number(*.limit)
    )]
    FrequencySpread {
        /// The lowest non-rigid natural frequency (Hz).
        lowest_hz: f64,
        /// The highest (Hz).
        highest_hz: f64,
        /// Their ratio.
        spread: f64,
        /// The largest ratio allowed.
        limit: f64,
    },
    /// Modes at 0 Hz beyond the rigid-body modes the stiffness allows: lost to round-off.
    #[error(
        "invalid model: {lost} of its modes come out at 0 Hz although the stiffness matrix \
         allows {rigid_body} rigid-body modes: masses or stiffnesses spread over so many orders \
         of magnitude (highest mode {} Hz) that the low modes are lost to round-off; check for \
         a unit error",
        Number(*.highest_hz)
    )]
    ModesLost {
        /// Modes at 0 Hz.
        lost: usize,
        /// Null directions of the stiffness matrix.
        rigid_body: usize,
        /// The highest natural frequency (Hz).
        highest_hz: f64,
    },
    /// A structural change the structure has nothing to apply to.
    #[error("invalid model: {structure} has no {lacks}: scale {instead} instead")]
    InapplicableChange {
        /// The structure (`the chain`, `the matrix model`, `the frame or truss`, ...).
        structure: &'static str,
        /// What the change would scale (`springs`, `elements`, `matrix entries`, ...).
        lacks: &'static str,
        /// What can be scaled instead.
        instead: &'static str,
    },
    /// The model has no actuators to excite it.
    #[error("invalid simulation settings: the model has no actuators")]
    NoActuators,
    /// The model has no sensors to record.
    #[error("invalid simulation settings: the model has no sensors")]
    NoSensors,
    /// A simulation setting out of its range: the sample interval, a noise level.
    #[error("invalid simulation settings: {what} must be {expected}, got {value}")]
    SettingOutOfRange {
        /// The setting (`dt`, `the noise level`, `the sample interval`, ...).
        what: &'static str,
        /// The value given.
        value: f64,
        /// The rule (`positive`, `non-negative`, `finite and non-negative`).
        expected: &'static str,
    },
    /// Fewer than two samples per test.
    #[error("invalid simulation settings: a test needs at least 2 samples, got {samples}")]
    TooFewSamples {
        /// Samples asked for.
        samples: usize,
    },
    /// A low-pass cutoff not strictly between 0 and the Nyquist frequency.
    #[error(
        "invalid simulation settings: the low-pass cutoff must lie between 0 and the Nyquist \
         frequency {nyquist_hz} Hz, got {cutoff_hz}"
    )]
    LowPassCutoff {
        /// The cutoff given (Hz).
        cutoff_hz: f64,
        /// Half the sampling rate (Hz).
        nyquist_hz: f64,
    },
    /// A low-pass order that is odd or outside 2 to 16.
    #[error("invalid simulation settings: the low-pass order must be even, 2 to 16, got {order}")]
    LowPassOrder {
        /// The order given.
        order: usize,
    },
    /// A sweep band not within (0, Nyquist) or upside down.
    #[error(
        "invalid simulation settings: a sweep needs 0 < F0 < F1 < the Nyquist frequency \
         {nyquist_hz} Hz, got {f0_hz} to {f1_hz} Hz"
    )]
    SweepBand {
        /// Lower frequency given (Hz).
        f0_hz: f64,
        /// Upper frequency given (Hz).
        f1_hz: f64,
        /// Half the sampling rate (Hz).
        nyquist_hz: f64,
    },
    /// A supplied command that is not samples x actuators.
    #[error(
        "invalid simulation settings: the supplied command is {rows}x{cols}, expected \
         {samples} samples x {actuators} actuators"
    )]
    SuppliedShape {
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
        /// Samples per test.
        samples: usize,
        /// Actuators of the model.
        actuators: usize,
    },
    /// A supplied command with NaN or infinite values.
    #[error("invalid simulation settings: the supplied command holds non-finite values")]
    SuppliedNonFinite,
    /// A sensor or actuator fault whose gain, bias or drift is NaN or infinite.
    #[error(
        "invalid simulation settings: fault gains, biases and drifts must be finite, got {fault}"
    )]
    NonFiniteGain {
        /// The fault.
        fault: Fault,
    },
    /// A matrix exponential of a matrix that is not square.
    #[error("invalid simulation settings: expm needs a square matrix, got {rows}x{cols}")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// An excitation text of a known kind whose parameters do not read.
    #[error("invalid simulation settings: '{text}' is not {expected}")]
    MalformedExcitation {
        /// The text as given.
        text: String,
        /// The form it should have.
        expected: &'static str,
    },
    /// An excitation text of no known kind.
    #[error(
        "invalid simulation settings: unknown excitation '{text}' (white, lowpass:F, \
         sweep:F0-F1, impulse or impulse:J)"
    )]
    UnknownExcitation {
        /// The text as given (trimmed).
        text: String,
    },
    /// A fault window that is empty, starts before 0 or has a non-finite end.
    #[error("window [{}, {}] s is empty, negative or not finite", Number(*.start), Number(*.end))]
    EmptyWindow {
        /// Start given (s).
        start: f64,
        /// End given (s).
        end: f64,
    },
    /// The mass matrix has no Cholesky factor.
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// The stiffness matrix has a clearly negative eigenvalue.
    #[error("the stiffness matrix is not positive semidefinite (eigenvalue {eigenvalue:e})")]
    StiffnessIndefinite {
        /// Most negative eigenvalue of the mass-normalised stiffness.
        eigenvalue: f64,
    },
    /// A fault or structural change refers to something the model lacks.
    #[error("{what} {index} is out of range: the model has {count}")]
    IndexOutOfRange {
        /// Kind of thing indexed (sensor, actuator, mass, spring, ...).
        what: &'static str,
        /// The 1-based index given.
        index: usize,
        /// How many the model has.
        count: usize,
    },
    /// A fault specification string could not be understood.
    #[error("invalid fault '{spec}': {reason}")]
    InvalidFault {
        /// The specification as given.
        spec: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A dense decomposition failed to converge.
    #[error("{operation} failed to converge")]
    Decomposition {
        /// Which decomposition.
        operation: &'static str,
    },
    /// A computation produced NaN or infinity.
    #[error("{0} produced non-finite values")]
    NonFinite(&'static str),
}

/// Result alias of this crate.
pub type Result<T, E = StructureError> = std::result::Result<T, E>;
