//! The paper's simulation study (its Table 2): scenarios on a structural model, each a healthy
//! baseline and a current set of simulated tests, run through the pipeline.
//!
//! The settings the paper leaves open live in a TOML file (`fixtures/table2.toml`); the study
//! is what `cargo xtask reproduce-table2` runs and what the workspace's integration tests run
//! at reduced size.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fdi_structure::{Actuator, Excitation, Fault, Model, SimulationParams, Simulator};
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result};
use crate::{Baseline, PipelineConfig, Progress, Report, SimulatedSource};

/// Simulation settings of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSettings {
    /// Sample interval (s).
    pub dt: f64,
    /// Samples per test.
    pub samples: usize,
    /// `white`, `impulse` or `impulse:J`.
    pub excitation: String,
    /// Output noise level (fraction of the healthy RMS).
    pub noise: f64,
}

/// One input configuration of the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSettings {
    /// 1-based degrees of freedom that carry a point-force actuator.
    pub actuators: Vec<usize>,
}

/// One scenario: a system and the faults of its current tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSettings {
    /// System name (a key of `systems`).
    pub system: String,
    /// Case name (`healthy`, `sensor_damaged`, ...).
    pub name: String,
    /// Faults of the current tests, in `fdi simulate` syntax.
    #[serde(default)]
    pub faults: Vec<String>,
}

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyConfig {
    /// Model file, relative to the study file.
    pub model: PathBuf,
    /// Healthy and current tests per scenario.
    pub realizations: usize,
    /// Default seed.
    pub seed: u64,
    /// Simulation settings.
    pub simulation: SimulationSettings,
    /// Input configurations by name.
    pub systems: BTreeMap<String, SystemSettings>,
    /// Scenarios, in report order.
    #[serde(rename = "case")]
    pub cases: Vec<CaseSettings>,
    /// Pipeline settings.
    #[serde(default)]
    pub pipeline: PipelineConfig,
}

impl StudyConfig {
    /// Reads a study file; the model path is resolved against the file's directory.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| PipelineError::Config(format!("cannot read {}: {e}", path.display())))?;
        let mut config: StudyConfig = toml::from_str(&text).map_err(|e| {
            PipelineError::Config(format!(
                "{}: {}",
                path.display(),
                e.to_string().trim_end().replace('\n', " ")
            ))
        })?;
        if config.model.is_relative()
            && let Some(dir) = path.parent()
        {
            config.model = dir.join(&config.model);
        }
        Ok(config)
    }
}

/// The result of one scenario.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseResult {
    /// System name.
    pub system: String,
    /// Case name.
    pub case: String,
    /// Inputs of the system.
    pub inputs: usize,
    /// The pipeline's report.
    pub report: Report,
}

/// The result of a study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyResult {
    /// Seed used.
    pub seed: u64,
    /// Wall time of the whole run (s).
    pub seconds: f64,
    /// Realizations computed (healthy baselines once per system, plus every current set).
    pub realizations: usize,
    /// Scenarios in configuration order.
    pub cases: Vec<CaseResult>,
}

/// Runs every scenario: one healthy baseline per system (tests 0..N of the seed), and for each
/// case the current tests N..2N with the case's faults.
pub fn run(config: &StudyConfig, seed: u64, progress: &dyn Progress) -> Result<StudyResult> {
    let start = Instant::now();
    let model = Model::from_file(&config.model)?;
    let n = config.realizations;
    let pipeline = config.pipeline.clone().check()?;
    let params = SimulationParams {
        dt: config.simulation.dt,
        samples: config.simulation.samples,
        excitation: config.simulation.excitation.parse::<Excitation>()?,
        noise_level: config.simulation.noise,
        seed,
    };
    let mut systems: BTreeMap<&str, (Model, Baseline)> = BTreeMap::new();
    let mut realizations = 0;
    let mut cases = Vec::with_capacity(config.cases.len());
    for case in &config.cases {
        let spec = config.systems.get(&case.system).ok_or_else(|| {
            PipelineError::Config(format!(
                "case {} uses unknown system '{}'",
                case.name, case.system
            ))
        })?;
        if !systems.contains_key(case.system.as_str()) {
            let system = with_point_actuators(&model, &spec.actuators)?;
            let healthy = Simulator::new(&system, &[], params.clone())?;
            let baseline = pipeline.baseline(&SimulatedSource::new(&healthy, 0, n), progress)?;
            realizations += n;
            systems.insert(case.system.as_str(), (system, baseline));
        }
        let Some((system, baseline)) = systems.get(case.system.as_str()) else {
            continue;
        };
        let faults = case
            .faults
            .iter()
            .map(|s| s.parse::<Fault>())
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let current = Simulator::new(system, &faults, params.clone())?;
        let report = pipeline.diagnose(
            baseline,
            &SimulatedSource::new(&current, n as u64, n),
            progress,
        )?;
        realizations += n;
        cases.push(CaseResult {
            system: case.system.clone(),
            case: case.name.clone(),
            inputs: spec.actuators.len(),
            report,
        });
    }
    Ok(StudyResult {
        seed,
        seconds: start.elapsed().as_secs_f64(),
        realizations,
        cases,
    })
}

/// The model with point-force actuators at the given 1-based degrees of freedom.
fn with_point_actuators(model: &Model, dofs: &[usize]) -> Result<Model> {
    let n = model.n_dof();
    let actuators = dofs
        .iter()
        .map(|&d| {
            if d == 0 || d > n {
                return Err(PipelineError::Config(format!(
                    "actuator at dof {d}; the model has dofs 1..{n}"
                )));
            }
            let mut weights = vec![0.0; n];
            weights[d - 1] = 1.0;
            Ok(Actuator {
                name: format!("f{d}"),
                weights,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(model.with_actuators(actuators)?)
}
