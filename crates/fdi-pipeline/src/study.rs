//! The paper's simulation study (its Table 2): scenarios on a structural model, each a healthy
//! baseline and a current set of simulated tests, run through the pipeline.
//!
//! The settings the paper leaves open live in a TOML file (`fixtures/table2.toml`); the study
//! is what `cargo xtask reproduce-table2` runs and what the workspace's integration tests run
//! at reduced size.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fdi_data::TestRecord;
use fdi_structure::{Actuator, Excitation, Fault, Model, SimulationParams, Simulator, Window};
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result, SettingProblem};
use crate::{Baseline, PipelineConfig, Progress, RecordSource, Report, SimulatedSource};

/// Simulation settings of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSettings {
    /// Sample interval (s).
    pub dt: f64,
    /// Samples per test.
    pub samples: usize,
    /// The commanded input, in its text form (`white`, `lowpass:F`, `sweep:F0-F1`, `impulse`
    /// or `impulse:J`).
    #[serde(with = "fdi_vocab::text_form")]
    pub excitation: Excitation,
    /// Output noise level (fraction of the healthy RMS).
    pub noise: f64,
}

/// One system of a study: a model (or the study's), its actuators, and what differs from the
/// study's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSettings {
    /// Model file, relative to the study file (default: the study's model).
    #[serde(default)]
    pub model: Option<PathBuf>,
    /// 1-based degrees of freedom that carry a point-force actuator (default: the model's own
    /// actuators).
    #[serde(default)]
    pub actuators: Option<Vec<usize>>,
    /// Simulation settings (default: the study's).
    #[serde(default)]
    pub simulation: Option<SimulationSettings>,
    /// Pipeline settings (default: the study's).
    #[serde(default)]
    pub pipeline: Option<PipelineConfig>,
    /// Only the samples in [start, end) seconds of every simulated test become the test record
    /// (the rest of the simulation sets up the initial state).
    #[serde(default)]
    pub window: Option<Window>,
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
    pub faults: Vec<Fault>,
}

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyConfig {
    /// Default model file, relative to the study file.
    #[serde(default)]
    pub model: Option<PathBuf>,
    /// Healthy and current tests per scenario.
    pub realizations: usize,
    /// Default seed.
    pub seed: u64,
    /// Default simulation settings.
    #[serde(default)]
    pub simulation: Option<SimulationSettings>,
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
    /// Reads a study file; the model path is resolved against the file's directory. The
    /// settings are validated ([`StudyConfig::validate`]); errors name the file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::config::read_settings(path)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml_str(&text, &dir).map_err(|e| match e {
            PipelineError::Toml { error, .. } => PipelineError::Toml {
                path: Some(path.to_path_buf()),
                error,
            },
            other => PipelineError::Within {
                context: path.display().to_string(),
                error: Box::new(other),
            },
        })
    }

    /// Parses and validates a study; relative model paths are resolved against `dir`.
    pub fn from_toml_str(text: &str, dir: &Path) -> Result<Self> {
        let mut config: StudyConfig = toml::from_str(text).map_err(|e| PipelineError::Toml {
            path: None,
            error: fdi_vocab::TomlError::new(text, &e),
        })?;
        let resolve = |m: &mut PathBuf| {
            if m.is_relative() {
                *m = dir.join(&*m);
            }
        };
        if let Some(m) = config.model.as_mut() {
            resolve(m);
        }
        for system in config.systems.values_mut() {
            if let Some(m) = system.model.as_mut() {
                resolve(m);
            }
        }
        config.check()?;
        Ok(config)
    }

    /// Classifies every system with `rules` (the study's and each system's own settings).
    pub fn set_rules(&mut self, rules: fdi_expert::Rules) {
        self.pipeline.rules = rules;
        for system in self.systems.values_mut() {
            if let Some(p) = system.pipeline.as_mut() {
                p.rules = rules;
            }
        }
    }

    /// Checks everything that can be checked without reading the models: counts, simulation
    /// settings, windows, faults, pipeline settings and that every case names a system.
    pub fn check(&self) -> Result<()> {
        if self.realizations < fdi_outlier::MIN_HEALTHY {
            return Err(PipelineError::Setting {
                key: "realizations",
                problem: SettingProblem::AtLeast {
                    min: fdi_outlier::MIN_HEALTHY,
                    found: self.realizations,
                },
            });
        }
        if self.cases.is_empty() {
            return Err(PipelineError::NoCases);
        }
        if let Some(sim) = &self.simulation {
            check_simulation(sim).map_err(within("[simulation]"))?;
        }
        crate::Pipeline::new(self.pipeline.clone()).map_err(within("[pipeline]"))?;
        for (name, system) in &self.systems {
            self.check_system(name, system)?;
        }
        for case in &self.cases {
            self.check_case(case)?;
        }
        Ok(())
    }

    /// Checks one system: its simulation settings (or the study's), a model, its actuators
    /// and its own pipeline settings.
    fn check_system(&self, name: &str, system: &SystemSettings) -> Result<()> {
        let context = format!("system '{name}'");
        let missing = |what| PipelineError::MissingForSystem {
            system: name.to_string(),
            what,
        };
        match (&system.simulation, &self.simulation) {
            (Some(sim), _) => check_simulation(sim).map_err(within(&context))?,
            (None, Some(_)) => {}
            (None, None) => return Err(missing("simulation settings")),
        }
        if system.model.is_none() && self.model.is_none() {
            return Err(missing("model"));
        }
        // Degrees of freedom are 1-based, and a list needs one at least.
        if let Some(dofs) = &system.actuators
            && (dofs.is_empty() || dofs.contains(&0))
        {
            return Err(within(&context)(PipelineError::Setting {
                key: "actuators",
                problem: SettingProblem::AtLeast { min: 1, found: 0 },
            }));
        }
        if let Some(p) = &system.pipeline {
            crate::Pipeline::new(p.clone()).map_err(within(&format!("{context}: pipeline")))?;
        }
        Ok(())
    }

    /// Checks that a case names a known system.
    fn check_case(&self, case: &CaseSettings) -> Result<()> {
        if !self.systems.contains_key(&case.system) {
            return Err(PipelineError::UnknownSystem {
                case: case.name.clone(),
                system: case.system.clone(),
            });
        }
        Ok(())
    }
}

/// Wraps an error in the part of the settings it belongs to.
fn within(context: &str) -> impl Fn(PipelineError) -> PipelineError + '_ {
    move |error| PipelineError::Within {
        context: context.to_string(),
        error: Box::new(error),
    }
}

/// Checks simulation settings: a positive interval, at least two samples and a usable noise
/// level (the excitation was parsed with the file).
fn check_simulation(sim: &SimulationSettings) -> Result<()> {
    let setting = |key, problem| Err(PipelineError::Setting { key, problem });
    if !(sim.dt.is_finite() && sim.dt > 0.0) {
        return setting("dt", SettingProblem::NotPositive { found: sim.dt });
    }
    if sim.samples < 2 {
        return setting(
            "samples",
            SettingProblem::AtLeast {
                min: 2,
                found: sim.samples,
            },
        );
    }
    if !(sim.noise.is_finite() && sim.noise >= 0.0) {
        return setting("noise", SettingProblem::Negative { found: sim.noise });
    }
    Ok(())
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
    /// The observer order and Hankel size of the system's baseline.
    pub sizes: crate::Sizes,
    /// The system's sample interval (s).
    pub dt: f64,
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

/// A system ready to run: its model, simulation settings, pipeline and window.
struct System {
    model: Model,
    params: SimulationParams,
    pipeline: crate::Pipeline,
    window: Option<(usize, usize)>,
    baseline: Baseline,
    inputs: usize,
}

/// The records of a simulator, cut to a window of samples.
struct Windowed<'a> {
    inner: SimulatedSource<'a>,
    window: Option<(usize, usize)>,
}

impl RecordSource for Windowed<'_> {
    fn len(&self) -> usize {
        self.inner.len()
    }

    fn load(&self, index: usize) -> fdi_data::Result<TestRecord> {
        let test = self.inner.load(index)?;
        let Some((a, b)) = self.window else {
            return Ok(test);
        };
        let b = b.min(test.inputs.nrows());
        if b <= a + 1 {
            return Err(fdi_data::DataError::Source {
                name: self.name(index),
                reason: format!("the window holds {} samples", b.saturating_sub(a)),
            });
        }
        Ok(TestRecord {
            index: test.index,
            dt: test.dt,
            inputs: test.inputs.as_ref().subrows(a, b - a).to_owned(),
            outputs: test.outputs.as_ref().subrows(a, b - a).to_owned(),
        })
    }
}

/// Runs every scenario: one healthy baseline per system (tests 0..N of the seed), and for each
/// case the current tests N..2N with the case's faults.
pub fn run(config: &StudyConfig, seed: u64, progress: &dyn Progress) -> Result<StudyResult> {
    let start = Instant::now();
    let n = config.realizations;
    let mut systems: BTreeMap<&str, System> = BTreeMap::new();
    let mut realizations = 0;
    let mut cases = Vec::with_capacity(config.cases.len());
    for case in &config.cases {
        let spec =
            config
                .systems
                .get(&case.system)
                .ok_or_else(|| PipelineError::UnknownSystem {
                    case: case.name.clone(),
                    system: case.system.clone(),
                })?;
        if !systems.contains_key(case.system.as_str()) {
            let system = prepare(config, spec, &case.system, seed, progress)?;
            realizations += n;
            systems.insert(case.system.as_str(), system);
        }
        let Some(system) = systems.get(case.system.as_str()) else {
            continue;
        };
        let current = Simulator::new(&system.model, &case.faults, system.params.clone())?;
        let source = Windowed {
            inner: SimulatedSource::new(&current, n as u64, n),
            window: system.window,
        };
        let report = system
            .pipeline
            .diagnose(&system.baseline, &source, progress)?;
        realizations += n;
        cases.push(CaseResult {
            system: case.system.clone(),
            case: case.name.clone(),
            inputs: system.inputs,
            sizes: system.baseline.sizes.clone(),
            dt: system.params.dt,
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

/// Builds a system and its healthy baseline.
fn prepare(
    config: &StudyConfig,
    spec: &SystemSettings,
    name: &str,
    seed: u64,
    progress: &dyn Progress,
) -> Result<System> {
    let missing = |what| PipelineError::MissingForSystem {
        system: name.to_string(),
        what,
    };
    let path = spec
        .model
        .as_ref()
        .or(config.model.as_ref())
        .ok_or_else(|| missing("model"))?;
    let base = Model::from_file(path)?;
    let model = match &spec.actuators {
        Some(dofs) => with_point_actuators(&base, dofs)?,
        None => base,
    };
    let sim = spec
        .simulation
        .as_ref()
        .or(config.simulation.as_ref())
        .ok_or_else(|| missing("simulation settings"))?;
    let params = SimulationParams {
        dt: sim.dt,
        samples: sim.samples,
        excitation: sim.excitation.clone(),
        noise_level: sim.noise,
        seed,
    };
    let pipeline = crate::Pipeline::new(
        spec.pipeline
            .clone()
            .unwrap_or_else(|| config.pipeline.clone()),
    )?;
    let window = spec.window.map(|w| w.samples(sim.dt));
    let healthy = Simulator::new(&model, &[], params.clone())?;
    let source = Windowed {
        inner: SimulatedSource::new(&healthy, 0, config.realizations),
        window,
    };
    let baseline = pipeline.baseline(&source, progress)?;
    let inputs = model.actuators().len();
    Ok(System {
        model,
        params,
        pipeline,
        window,
        baseline,
        inputs,
    })
}

/// The model with point-force actuators at the given 1-based degrees of freedom.
fn with_point_actuators(model: &Model, dofs: &[usize]) -> Result<Model> {
    let n = model.n_dof();
    let actuators = dofs
        .iter()
        .map(|&d| {
            if d == 0 || d > n {
                return Err(PipelineError::ActuatorOutside { dof: d, dofs: n });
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
