//! The robustness matrix: structures that the reproduction studies do not model, each sensor
//! and actuator failed in turn, stiffness losses at several places and healthy sets, under
//! several excitations and sample rates, scored against the truth.
//!
//! The matrix is described in TOML (`fixtures/robustness.toml`); `cargo xtask robustness` runs
//! it whole and prints confusion matrices, and the integration tests run a reduced form.

use std::path::{Path, PathBuf};

use fdi_expert::{Class, Diagnosis};
use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result, SettingProblem};
use crate::{PipelineConfig, Progress, SimulatedSource};

/// The excitation of a condition; frequencies follow from the structure's band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExcitationKind {
    /// Independent white noise on every actuator.
    White,
    /// White noise through a 4th-order Butterworth low-pass at 1.25 times the band's top (or
    /// 0.45 of the sample rate, if lower).
    Lowpass,
    /// Linear sweeps from half the band's bottom to 1.25 times its top, in opposite directions
    /// on alternate actuators.
    Sweep,
}

/// One way of testing a structure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// The commanded input.
    pub excitation: ExcitationKind,
    /// Sample rate over the top of the band (5 to 50 in the matrix).
    pub rate: f64,
    /// Output noise, a fraction of each channel's healthy RMS.
    pub noise: f64,
    /// Noise on the recorded inputs, a fraction of each command's RMS.
    #[serde(default)]
    pub input_noise: f64,
}

impl Condition {
    /// A sample rate above 2 (Nyquist) and finite, non-negative noise levels.
    fn check(&self) -> Result<()> {
        let setting = |key, problem| Err(PipelineError::Setting { key, problem });
        if !(self.rate.is_finite() && self.rate > 2.0) {
            return setting(
                "rate",
                SettingProblem::NotAbove {
                    limit: 2.0,
                    found: self.rate,
                },
            );
        }
        for (key, found) in [("noise", self.noise), ("input_noise", self.input_noise)] {
            if !(found.is_finite() && found >= 0.0) {
                return setting(key, SettingProblem::Negative { found });
            }
        }
        Ok(())
    }

    /// "white, 20x, 5 % noise", for reports.
    pub fn label(&self) -> String {
        let kind = match self.excitation {
            ExcitationKind::White => "white",
            ExcitationKind::Lowpass => "band-limited",
            ExcitationKind::Sweep => "swept sine",
        };
        let input = if self.input_noise > 0.0 {
            format!(", {:.0} % input noise", 100.0 * self.input_noise)
        } else {
            String::new()
        };
        format!(
            "{kind}, {}x, {:.0} % noise{input}",
            self.rate,
            100.0 * self.noise
        )
    }
}

/// One structure of the matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StructureSettings {
    /// Name in reports.
    pub name: String,
    /// Model file, relative to the matrix file.
    pub model: PathBuf,
    /// The band of interest [lowest, highest] (Hz); default: the model's natural frequencies.
    #[serde(default)]
    pub band_hz: Option<[f64; 2]>,
    /// Three stiffness losses at different places, in `fdi simulate` fault syntax.
    pub losses: Vec<Fault>,
    /// The conditions it is tested under.
    #[serde(rename = "condition")]
    pub conditions: Vec<Condition>,
    /// Pipeline settings (default: the defaults of `fdi diagnose`).
    #[serde(default)]
    pub pipeline: Option<PipelineConfig>,
}

/// The whole matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustnessConfig {
    /// Seed of every simulation.
    pub seed: u64,
    /// Healthy tests of each baseline.
    pub healthy_tests: usize,
    /// Tests of each current set.
    pub current_tests: usize,
    /// Healthy current sets per structure and condition, each from other random streams.
    pub healthy_sets: usize,
    /// Record length in periods of the band's lowest frequency ...
    pub periods: f64,
    /// ... within this many samples.
    pub samples: [usize; 2],
    /// The structures.
    #[serde(rename = "structure")]
    pub structures: Vec<StructureSettings>,
}

impl RobustnessConfig {
    /// Reads a matrix file; model paths are resolved against its directory.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::config::read_settings(path)?;
        let mut config: Self = toml::from_str(&text).map_err(|e| PipelineError::Toml {
            path: Some(path.to_path_buf()),
            error: fdi_vocab::TomlError::new(&text, &e),
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        for s in &mut config.structures {
            if s.model.is_relative() {
                s.model = dir.join(&s.model);
            }
        }
        config.check()?;
        Ok(config)
    }

    /// Counts, the record length and every condition in range (the losses were parsed with
    /// the file).
    fn check(&self) -> Result<()> {
        let setting = |key, problem| Err(PipelineError::Setting { key, problem });
        for (key, min, found) in [
            ("healthy_tests", 3, self.healthy_tests),
            ("current_tests", 1, self.current_tests),
        ] {
            if found < min {
                return setting(key, SettingProblem::AtLeast { min, found });
            }
        }
        if !(self.periods.is_finite() && self.periods > 0.0) {
            return setting(
                "periods",
                SettingProblem::NotPositive {
                    found: self.periods,
                },
            );
        }
        if self.samples[0] > self.samples[1] {
            let [low, high] = self.samples.map(|n| n as f64);
            return setting("samples", SettingProblem::Reversed { low, high });
        }
        for s in &self.structures {
            for c in &s.conditions {
                c.check().map_err(|error| PipelineError::Within {
                    context: format!("structure {}: condition {}", s.name, c.label()),
                    error: Box::new(error),
                })?;
            }
        }
        Ok(())
    }
}

/// What a case should be diagnosed as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "class", content = "index")]
pub enum Truth {
    /// No fault.
    Healthy,
    /// Sensor i (0-based) failed.
    Sensor(usize),
    /// Actuator j (0-based) failed.
    Actuator(usize),
    /// The structure changed.
    Structural,
}

impl Truth {
    /// The class this truth belongs to.
    pub fn class(self) -> Class {
        match self {
            Truth::Healthy => Class::Healthy,
            Truth::Sensor(_) => Class::Sensor,
            Truth::Actuator(_) => Class::Actuator,
            Truth::Structural => Class::Structural,
        }
    }

    /// Right class, and for a sensor the right sensor.
    pub fn matches(self, d: &Diagnosis) -> bool {
        d.class == self.class()
            && match self {
                Truth::Sensor(i) => d.sensor == Some(i),
                _ => true,
            }
    }
}

/// One case: the faults of its current tests and what they should give.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSpec {
    /// "sensor 3 dead", "loss spring:2:scale=0.9", "healthy set 4", ...
    pub name: String,
    /// Faults of the current tests.
    pub faults: Vec<Fault>,
    /// The truth.
    pub truth: Truth,
    /// First random stream of its current tests.
    pub first_stream: u64,
}

/// The cases of a structure with `sensors` outputs and `actuators` inputs.
pub fn cases(
    config: &RobustnessConfig,
    s: &StructureSettings,
    sensors: usize,
    actuators: usize,
) -> Vec<CaseSpec> {
    let faulty = config.healthy_tests as u64;
    let mut out = Vec::new();
    let mut push = |name: String, faults: Vec<Fault>, truth: Truth, first_stream: u64| {
        out.push(CaseSpec {
            name,
            faults,
            truth,
            first_stream,
        })
    };
    // Each sensor at half gain and dead, then each actuator dead and at half gain, alone.
    let sensor_cases = (0..sensors).flat_map(|i| [(true, i, Some(0.5)), (true, i, None)]);
    let actuator_cases = (0..actuators).flat_map(|j| [(false, j, None), (false, j, Some(0.5))]);
    for (sensor, index, gain) in sensor_cases.chain(actuator_cases) {
        let (kind, truth) = if sensor {
            ("sensor", Truth::Sensor(index))
        } else {
            ("actuator", Truth::Actuator(index))
        };
        let action = gain.map_or("dead".to_string(), |g| format!("gain {g}"));
        let name = format!("{kind} {} {action}", index + 1);
        let fault = Fault::channel(sensor, index, gain, None);
        push(name, vec![fault], truth, faulty);
    }
    for f in &s.losses {
        push(format!("loss {f}"), vec![*f], Truth::Structural, faulty);
    }
    for k in 0..config.healthy_sets {
        let first = faulty + ((k + 1) * config.current_tests) as u64;
        push(
            format!("healthy set {}", k + 1),
            Vec::new(),
            Truth::Healthy,
            first,
        );
    }
    out
}

/// The outcome of one case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseOutcome {
    /// Structure name.
    pub structure: String,
    /// Condition label.
    pub condition: String,
    /// The case.
    pub case: CaseSpec,
    /// The diagnosis, or the error that stopped it.
    pub diagnosis: std::result::Result<Diagnosis, String>,
    /// Whether it matches the truth.
    pub correct: bool,
    /// The six coefficients and the evidence, for the list of misses.
    pub summary: String,
}

/// How a structure is tested under a condition: sample interval, samples and excitation.
pub(crate) fn simulation(
    model: &Model,
    s: &StructureSettings,
    c: &Condition,
    config: &RobustnessConfig,
) -> Result<SimulationParams> {
    let natural = model.modal()?.natural_frequencies_hz;
    let [low, high] = s.band_hz.unwrap_or([
        natural.first().copied().unwrap_or(1.0),
        natural.last().copied().unwrap_or(1.0),
    ]);
    let fs = c.rate * high;
    let dt = 1.0 / fs;
    let samples =
        ((config.periods * fs / low).ceil() as usize).clamp(config.samples[0], config.samples[1]);
    let top = (1.25 * high).min(0.45 * fs);
    let excitation = match c.excitation {
        ExcitationKind::White => Excitation::WhiteNoise,
        ExcitationKind::Lowpass => Excitation::LowPass {
            cutoff_hz: top,
            order: 4,
        },
        ExcitationKind::Sweep => Excitation::Sweep {
            f0_hz: 0.5 * low,
            f1_hz: top,
        },
    };
    Ok(SimulationParams {
        dt,
        samples,
        excitation,
        noise_level: c.noise,
        seed: config.seed,
    })
}

/// Runs every case of every structure (or of those `keep` accepts) under each condition.
pub fn run(
    config: &RobustnessConfig,
    keep: &dyn Fn(&StructureSettings, &CaseSpec) -> bool,
    progress: &dyn Progress,
) -> Result<Vec<CaseOutcome>> {
    let mut out = Vec::new();
    for s in &config.structures {
        let model = Model::from_file(&s.model)?;
        let pipeline = crate::Pipeline::new(s.pipeline.clone().unwrap_or_default())?;
        let list: Vec<CaseSpec> = cases(config, s, model.sensors().len(), model.actuators().len())
            .into_iter()
            .filter(|c| keep(s, c))
            .collect();
        if list.is_empty() {
            continue;
        }
        for condition in &s.conditions {
            let params = simulation(&model, s, condition, config)?;
            let simulator = |faults: &[Fault]| -> Result<Simulator> {
                Ok(Simulator::new(&model, faults, params.clone())?
                    .with_input_noise(condition.input_noise)?)
            };
            let healthy = simulator(&[])?;
            let baseline = pipeline
                .baseline(
                    &SimulatedSource::new(&healthy, 0, config.healthy_tests),
                    progress,
                )
                .map_err(|e| e.to_string());
            for case in &list {
                let outcome = match &baseline {
                    Ok(b) => diagnose_case(
                        &pipeline,
                        b,
                        case,
                        &simulator,
                        config.current_tests,
                        progress,
                    ),
                    Err(e) => Err(format!("baseline: {e}")),
                };
                let (diagnosis, summary) = match outcome {
                    Ok((d, summary)) => (Ok(d), summary),
                    Err(e) => (Err(e), String::new()),
                };
                out.push(CaseOutcome {
                    structure: s.name.clone(),
                    condition: condition.label(),
                    correct: diagnosis.as_ref().is_ok_and(|d| case.truth.matches(d)),
                    diagnosis,
                    case: case.clone(),
                    summary,
                });
            }
        }
    }
    Ok(out)
}

/// The diagnosis of one case, and its coefficients and evidence in one line.
fn diagnose_case(
    pipeline: &crate::Pipeline,
    baseline: &crate::Baseline,
    case: &CaseSpec,
    simulator: &dyn Fn(&[Fault]) -> Result<Simulator>,
    tests: usize,
    progress: &dyn Progress,
) -> std::result::Result<(Diagnosis, String), String> {
    let current = simulator(&case.faults).map_err(|e| e.to_string())?;
    let source = SimulatedSource::new(&current, case.first_stream, tests);
    let report = pipeline
        .diagnose(baseline, &source, progress)
        .map_err(|e| e.to_string())?;
    let k = &report.comparison.coefficients;
    let summary = format!(
        "A {:.1e} B {:.1e} C {:.1e} peak {:.1e} f {:.1e} (median {:.1e}) gain dev {:.1e} \
         misfit {:.1e}",
        k.a_dis_chg,
        k.b_dis_chg,
        k.c_dis_chg,
        k.c_disrow_peak,
        k.f_chg,
        k.f_chg_median.unwrap_or(0.0),
        report.evidence.largest_deviation().unwrap_or(0.0),
        report.evidence.misfit_chg.unwrap_or(0.0)
    );
    Ok((report.diagnosis, summary))
}

/// Counts of true class (rows) against diagnosed class (columns), in the order healthy,
/// sensor, actuator, structural, and a fifth column for cases that ended in an error; sensor
/// faults diagnosed as a sensor fault at the wrong sensor are counted apart.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Confusion {
    /// `counts[true][diagnosed]`, diagnosed 4 = an error.
    pub counts: [[usize; 5]; 4],
    /// Sensor faults put at the wrong sensor.
    pub wrong_sensor: usize,
}

fn index(c: Class) -> usize {
    match c {
        Class::Healthy => 0,
        Class::Sensor => 1,
        Class::Actuator => 2,
        Class::Structural => 3,
    }
}

impl Confusion {
    /// The confusion of some outcomes.
    pub fn of<'a>(outcomes: impl IntoIterator<Item = &'a CaseOutcome>) -> Self {
        let mut c = Self::default();
        for o in outcomes {
            let t = index(o.case.truth.class());
            let d = o.diagnosis.as_ref().map_or(4, |d| index(d.class));
            c.counts[t][d] += 1;
            if t == d && !o.correct {
                c.wrong_sensor += 1;
            }
        }
        c
    }

    /// Cases.
    pub fn total(&self) -> usize {
        self.counts.iter().flatten().sum()
    }

    /// Cases diagnosed right (class, and sensor where there is one).
    pub fn correct(&self) -> usize {
        (0..4).map(|i| self.counts[i][i]).sum::<usize>() - self.wrong_sensor
    }

    /// Healthy cases diagnosed as a failure (or that ended in an error).
    pub fn false_alarms(&self) -> usize {
        self.counts[0][1..].iter().sum()
    }
}
