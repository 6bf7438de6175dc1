//! The exceptions of `fdi`: one base, [`FdiError`], and a class per kind of problem. Every
//! message is the library's own, the one `fdi` prints after `error: ` on the command line.

use fdi_era::EraError;
use fdi_pipeline::{PipelineError, RecordProblem};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

pyo3::create_exception!(
    fdi,
    FdiError,
    PyException,
    "Base class of every error fdi raises (bad data, settings, baselines, failed analyses)."
);
pyo3::create_exception!(
    fdi,
    DataError,
    FdiError,
    "Test data that cannot be used: an unreadable or malformed file, arrays of the wrong \
     shape, NaN or infinite samples, channels or sample intervals that differ between tests."
);
pyo3::create_exception!(
    fdi,
    ConfigError,
    FdiError,
    "Settings out of their range, or a settings or thresholds file that does not parse."
);
pyo3::create_exception!(
    fdi,
    ModelError,
    FdiError,
    "A structural model that does not parse or is not physical, or simulation settings \
     (excitation, faults) that do not read."
);
pyo3::create_exception!(
    fdi,
    BaselineError,
    FdiError,
    "A baseline file that cannot be read, is not a baseline, or contradicts itself."
);
pyo3::create_exception!(
    fdi,
    AnalysisError,
    FdiError,
    "An identification, alignment or statistic that failed on data that read well (too few \
     healthy realizations, a record too short for its Hankel matrix, ...)."
);

/// The exception classes, by the names `fdi` exports them under.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("FdiError", py.get_type::<FdiError>())?;
    m.add("DataError", py.get_type::<DataError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("BaselineError", py.get_type::<BaselineError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    Ok(())
}

/// The kinds of problem, one per exception class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Data,
    Config,
    Model,
    Baseline,
    Analysis,
}

/// Whether an identification error says the record itself is unusable (its shape, its
/// values, a dead channel) rather than that a computation on it failed.
fn era_kind(e: &EraError) -> Kind {
    match e {
        EraError::LengthMismatch { .. }
        | EraError::NoChannels { .. }
        | EraError::Empty { .. }
        | EraError::NonFinite { .. }
        | EraError::SilentChannel { .. }
        | EraError::ConstantChannel { .. }
        | EraError::NoExcitation
        | EraError::NothingMeasured
        | EraError::ScanSilentChannel { .. }
        | EraError::ProportionalChannels { .. }
        | EraError::SpikeChannel { .. }
        | EraError::UnderflowChannel { .. }
        | EraError::NeverPulsed { .. }
        | EraError::NotImpulse { .. }
        | EraError::SimultaneousPulses { .. } => Kind::Data,
        EraError::Setting { .. } | EraError::CountSetting { .. } => Kind::Config,
        _ => Kind::Analysis,
    }
}

fn kind(e: &PipelineError) -> Kind {
    match e {
        PipelineError::Data(_)
        | PipelineError::ChannelMismatch { .. }
        | PipelineError::IntervalMismatch { .. }
        | PipelineError::ChannelsDiffer { .. }
        | PipelineError::IntervalsDiffer { .. }
        | PipelineError::NoTests { .. } => Kind::Data,
        PipelineError::Record { problem, .. } | PipelineError::Single { problem } => {
            match problem {
                RecordProblem::Era(e) => era_kind(e),
                RecordProblem::Align(_) => Kind::Analysis,
                RecordProblem::HealthyChannel { .. }
                | RecordProblem::HealthyGlitch { .. }
                | RecordProblem::TooShortToCut { .. } => Kind::Data,
            }
        }
        PipelineError::Era(e) => era_kind(e),
        PipelineError::Within { error, .. } => kind(error),
        PipelineError::NotABaselineFile { .. }
        | PipelineError::CannotRead { .. }
        | PipelineError::InconsistentBaseline { .. } => Kind::Baseline,
        PipelineError::Structure(_) => Kind::Model,
        PipelineError::Unreadable { .. }
        | PipelineError::Toml { .. }
        | PipelineError::Setting { .. }
        | PipelineError::Simulation(_)
        | PipelineError::Expert(_)
        | PipelineError::HankelTooLarge { .. }
        | PipelineError::NoReferenceTest { .. } => Kind::Config,
        _ => Kind::Analysis,
    }
}

fn raise(kind: Kind, message: String) -> PyErr {
    match kind {
        Kind::Data => DataError::new_err(message),
        Kind::Config => ConfigError::new_err(message),
        Kind::Model => ModelError::new_err(message),
        Kind::Baseline => BaselineError::new_err(message),
        Kind::Analysis => AnalysisError::new_err(message),
    }
}

/// The exception of a pipeline error, with its message.
pub fn pipeline(e: PipelineError) -> PyErr {
    raise(kind(&e), e.to_string())
}

/// The exception of a data error (a file that does not read).
pub fn data(e: fdi_data::DataError) -> PyErr {
    DataError::new_err(e.to_string())
}

/// The exception of a model error (a model file or text that does not build).
pub fn model(e: fdi_structure::StructureError) -> PyErr {
    ModelError::new_err(e.to_string())
}

/// The exception of a settings error (a value that does not parse, a thresholds file).
pub fn config(e: impl std::fmt::Display) -> PyErr {
    ConfigError::new_err(e.to_string())
}

/// A [`DataError`] with a message of the Python layer (an array of the wrong shape).
pub fn data_message(message: String) -> PyErr {
    DataError::new_err(message)
}
