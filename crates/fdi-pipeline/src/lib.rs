//! The `fdi` pipeline: healthy and current test records in, a diagnosis out.
//!
//! This crate composes the stages of the method (section III of the paper):
//!
//! 1. **Markov parameters** of every test (OKID or impulse records, `fdi-era`);
//! 2. a **reference** realization from the averaged healthy Markov parameters (or one chosen
//!    healthy test), which also fixes the model order;
//! 3. an **ERA realization** of every test at that order, **aligned** to the reference
//!    (`fdi-align`), and its modes paired with the reference's;
//! 4. **discordances** of every realization against the healthy population and the six
//!    **coefficients** (`fdi-outlier`);
//! 5. the **diagnosis** of the expert system (`fdi-expert`).
//!
//! Tests are processed in parallel with rayon; faer is switched to sequential for the duration
//! of a call so that the two levels of parallelism do not compete for the cores. Every result is
//! collected in test order, so the output is bit-identical for any number of threads.
//!
//! The healthy side is computed once into a [`Baseline`], which serialises with serde: a
//! current data set can later be diagnosed against a stored baseline without the healthy
//! records. Records are read through a [`RecordSource`] one at a time and reduced to Markov
//! parameters at once, so no more than a few records are held in memory.
//!
//! # Example
//!
//! ```no_run
//! use fdi_pipeline::{Pipeline, PipelineConfig, Silent, SimulatedSource};
//! use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};
//!
//! let model = Model::from_file("fixtures/models/five-dof.toml")?;
//! let params = SimulationParams {
//!     dt: 0.02, samples: 2000, excitation: Excitation::WhiteNoise, noise_level: 0.05, seed: 1,
//! };
//! let healthy = Simulator::new(&model, &[], params.clone())?;
//! let faulty = Simulator::new(&model, &["sensor:1:gain=0.2".parse::<Fault>()?], params)?;
//!
//! let pipeline = Pipeline::new(PipelineConfig::default())?;
//! let baseline = pipeline.baseline(&SimulatedSource::new(&healthy, 0, 100), &Silent)?;
//! let report = pipeline.diagnose(&baseline, &SimulatedSource::new(&faulty, 100, 100), &Silent)?;
//! println!("{}", report.diagnosis); // sensor (sensor 1): damaged (gain 0.20)
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod baseline;
mod baseline_file;
pub mod calibration;
mod config;
mod decimation;
pub mod detectability;
mod error;
pub mod evidence;
mod false_alarm;
pub mod gains;
mod noise;
mod observe;
mod overrides;
mod prepare;
mod reduce;
mod report;
pub mod robustness;
mod run;
pub mod simulation;
mod single;
mod sizes;
mod source;
pub mod study;
pub mod zeros;

pub use baseline::Baseline;
pub use baseline_file::BaselineFile;
pub use calibration::CalibrationSettings;
pub use config::{
    IdentificationConfig, MarkovMethod, PipelineConfig, Preparation, ReferenceChoice,
};
pub use decimation::decimation;
pub use error::{BaselinePart, PipelineError, RecordProblem, Result, SettingProblem};
pub use false_alarm::{Calibrated, Calibration, FalseAlarm, ThresholdSource, wilson};
pub use fdi_data::{Columns, DataDirectory, ReadOptions, RecordSource, TestRecord, read_file};
// The stabilisation settings `Pipeline::with_stabilisation` takes, and the diagrams it returns.
pub use fdi_era::{StabilisationDiagram, StabilisationParams};
pub use noise::{NOISE_MARGIN, OrderRule};
pub use overrides::{AnalysisSettings, Copies};
pub use reduce::Side;
pub use report::Report;
pub use simulation::{SimulationProblem, SimulationRequest};
pub use single::{Identification, MarkovSource, NOISE_SEGMENTS};
pub use sizes::{SIZING_TESTS, Sizes};
pub use source::{Progress, Silent, SimulatedSource};

/// Version of the [`Baseline`] file format.
pub const BASELINE_FORMAT_VERSION: u32 = 4;

pub use fdi_era::{SAME_INTERVAL, same_interval};

/// Validated settings: the entry point of the pipeline.
#[derive(Debug, Clone)]
pub struct Pipeline {
    pub(crate) config: PipelineConfig,
    /// The orders and criteria of the stabilisation diagrams it draws.
    pub(crate) stabilisation: fdi_era::Stabilisation,
}

/// Sets faer to sequential while any guard lives. The guards of pipelines running on several
/// threads at once share one count: the first saves the parallelism it found and the last
/// restores it, so that no run sees faer turn parallel under it (its products would then sum
/// in another order, and its results would depend on the threads).
struct SequentialFaer;

/// Guards alive, and the parallelism the first one found.
static SEQUENTIAL: std::sync::Mutex<(usize, Option<faer::Par>)> = std::sync::Mutex::new((0, None));

impl SequentialFaer {
    fn new() -> Self {
        let mut state = SEQUENTIAL.lock().unwrap_or_else(|e| e.into_inner());
        if state.0 == 0 {
            state.1 = Some(faer::get_global_parallelism());
            faer::set_global_parallelism(faer::Par::Seq);
        }
        state.0 += 1;
        Self
    }
}

impl Drop for SequentialFaer {
    fn drop(&mut self) {
        let mut state = SEQUENTIAL.lock().unwrap_or_else(|e| e.into_inner());
        state.0 -= 1;
        if state.0 == 0
            && let Some(previous) = state.1.take()
        {
            faer::set_global_parallelism(previous);
        }
    }
}
