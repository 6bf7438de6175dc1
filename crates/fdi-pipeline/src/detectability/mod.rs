//! Detectability: probability-of-detection curves over fault severity, false-alarm rates on
//! many healthy sets, and operational variability, on the structures of the robustness
//! matrix; each diagnosed with the paper's thresholds and with thresholds calibrated on its
//! baseline to a false-alarm rate.
//!
//! The sweep is described in TOML (`fixtures/detectability.toml`); `cargo xtask
//! detectability` runs it and draws the curves. Every current set is diagnosed once; the
//! second set of thresholds re-reads the same coefficients and evidence, so the two operating
//! points compare the same data.

mod stats;

use std::path::{Path, PathBuf};

use fdi_expert::{Class, Rules, Thresholds};
use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator, StructuralChange};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use stats::{clopper_pearson, clopper_pearson_lower, clopper_pearson_upper, crossing};

use crate::calibration::NullDraw;
use crate::error::{PipelineError, Result, SettingProblem};
use crate::robustness::{RobustnessConfig, StructureSettings, Truth};
use crate::{Pipeline, PipelineConfig, Progress, SimulatedSource};

/// The sweep's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectabilityConfig {
    /// The robustness matrix whose structures (and first condition of each) are swept,
    /// relative to this file.
    pub robustness: PathBuf,
    /// Only these structures (default: all).
    #[serde(default)]
    pub structures: Vec<String>,
    /// Seed of every simulation.
    pub seed: u64,
    /// Healthy tests of each baseline.
    pub healthy_tests: usize,
    /// Tests of each current set.
    pub current_tests: usize,
    /// Independent baselines per structure (each from its own random streams).
    pub baselines: usize,
    /// Current sets per severity point, spread evenly over the baselines.
    pub repeats: usize,
    /// Healthy current sets per structure, for the false-alarm rate.
    pub healthy_sets: usize,
    /// The false-alarm rate the thresholds are calibrated to.
    pub false_alarm_rate: f64,
    /// Stiffness losses swept (fractions: 0.05 is a 5 % loss), ascending.
    pub losses: Vec<f64>,
    /// Sensor and actuator gains swept, descending (0 is a dead channel).
    pub gains: Vec<f64>,
}

impl DetectabilityConfig {
    /// Reads a sweep file and the matrix it names.
    pub fn from_file(path: &Path) -> Result<(Self, RobustnessConfig)> {
        let text = crate::config::read_settings(path)?;
        let config: Self = toml::from_str(&text).map_err(|e| PipelineError::Toml {
            path: Some(path.to_path_buf()),
            error: fdi_vocab::TomlError::new(&text, &e),
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let matrix = RobustnessConfig::from_file(&dir.join(&config.robustness))?;
        config.check()?;
        Ok((config, matrix))
    }

    fn check(&self) -> Result<()> {
        let setting = |key, problem| Err(PipelineError::Setting { key, problem });
        for (key, min, found) in [
            ("healthy_tests", 4, self.healthy_tests),
            ("current_tests", 1, self.current_tests),
            ("baselines", 1, self.baselines),
            ("repeats", 1, self.repeats),
            ("healthy_sets", 1, self.healthy_sets),
        ] {
            if found < min {
                return setting(key, SettingProblem::AtLeast { min, found });
            }
        }
        let ascending = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
        if !ascending(&self.losses) || self.losses.iter().any(|l| !(0.0..1.0).contains(l)) {
            return setting(
                "losses",
                SettingProblem::Needs {
                    other: "ascending fractions in [0, 1)",
                    hint: "write losses as fractions, 0.05 for 5 %",
                },
            );
        }
        let severities: Vec<f64> = self.gains.iter().map(|g| 1.0 - g).collect();
        if !ascending(&severities) || self.gains.iter().any(|g| !(0.0..1.0).contains(g)) {
            return setting(
                "gains",
                SettingProblem::Needs {
                    other: "descending gains in [0, 1)",
                    hint: "0.99 is a 1 % loss of gain, 0 a dead channel",
                },
            );
        }
        CalibrationCheck(self.false_alarm_rate).check()
    }
}

struct CalibrationCheck(f64);

impl CalibrationCheck {
    fn check(&self) -> Result<()> {
        crate::CalibrationSettings {
            false_alarm_rate: Some(self.0),
            ..Default::default()
        }
        .check()
    }
}

/// What a point of the sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// A stiffness loss at one place.
    Stiffness,
    /// One sensor's gain.
    SensorGain,
    /// One actuator's gain.
    ActuatorGain,
    /// Healthy data recorded otherwise than the baseline.
    Operational,
}

/// One point: a fault (or an operational change) of given severity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// What it varies.
    pub family: Family,
    /// Where: "spring 2", "sensor 1", or the operational change.
    pub place: String,
    /// Loss of stiffness or of gain (fraction); 0 for an operational change.
    pub severity: f64,
    /// The truth.
    pub truth: Truth,
}

/// The outcome of one point under one set of thresholds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Tally {
    /// Current sets diagnosed.
    pub trials: usize,
    /// Any failure diagnosed.
    pub detected: usize,
    /// The right class (and sensor).
    pub right: usize,
    /// The failure test's score of each set (see [`NullDraw::score`]).
    pub scores: Vec<f64>,
    /// Runs that ended in an error.
    pub errors: usize,
}

/// One point's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// The structure.
    pub structure: String,
    /// The point.
    pub point: Point,
    /// With the paper's thresholds.
    pub paper: Tally,
    /// With the calibrated thresholds.
    pub calibrated: Tally,
}

/// A severity-swept fault's curve: where it reaches 90 % detection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// The structure.
    pub structure: String,
    /// Family and place.
    pub family: Family,
    /// See [`Point::place`].
    pub place: String,
    /// Which thresholds: "paper" or "calibrated".
    pub thresholds: String,
    /// Severities, ascending.
    pub severities: Vec<f64>,
    /// Probability of detection (any failure) at each.
    pub pod: Vec<f64>,
    /// Its 95 % Clopper-Pearson interval.
    pub interval: Vec<[f64; 2]>,
    /// Probability of the right class and place.
    pub right: Vec<f64>,
    /// The severity at which detection reaches 90 % (interpolated; `None`: not in the sweep).
    pub a90: Option<f64>,
    /// The severity at which the one-sided 95 % lower bound of detection reaches 90 %.
    pub a90_95: Option<f64>,
}

/// Builds the curves of a structure's severity sweeps from its point results.
pub fn curves(results: &[PointResult]) -> Vec<Curve> {
    let mut out = Vec::new();
    let mut keys: Vec<(String, Family, String)> = Vec::new();
    for r in results
        .iter()
        .filter(|r| r.point.family != Family::Operational)
    {
        let key = (r.structure.clone(), r.point.family, r.point.place.clone());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    for (structure, family, place) in keys {
        let points: Vec<&PointResult> = results
            .iter()
            .filter(|r| {
                r.structure == structure && r.point.family == family && r.point.place == place
            })
            .collect();
        for which in ["paper", "calibrated"] {
            let tally = |r: &PointResult| {
                if which == "paper" {
                    r.paper.clone()
                } else {
                    r.calibrated.clone()
                }
            };
            let tallies: Vec<Tally> = points.iter().map(|r| tally(r)).collect();
            let share = |x: usize, n: usize| x as f64 / n.max(1) as f64;
            let severities: Vec<f64> = points.iter().map(|r| r.point.severity).collect();
            let pod: Vec<f64> = tallies
                .iter()
                .map(|t| share(t.detected, t.trials))
                .collect();
            let lower: Vec<f64> = tallies
                .iter()
                .map(|t| clopper_pearson_lower(t.detected, t.trials, 0.95))
                .collect();
            out.push(Curve {
                structure: structure.clone(),
                family,
                place: place.clone(),
                thresholds: which.to_string(),
                a90: crossing(&severities, &pod, 0.9),
                a90_95: crossing(&severities, &lower, 0.9),
                interval: tallies
                    .iter()
                    .map(|t| clopper_pearson(t.detected, t.trials))
                    .collect(),
                right: tallies.iter().map(|t| share(t.right, t.trials)).collect(),
                severities,
                pod,
            });
        }
    }
    out
}

/// The points of a structure: each loss place and its severities, the first and last sensor
/// and the first actuator at each gain, and the operational changes.
pub fn points(config: &DetectabilityConfig, s: &StructureSettings, model: &Model) -> Vec<Point> {
    let mut out = Vec::new();
    for loss in &s.losses {
        let Fault::Structural(change) = loss else {
            continue;
        };
        let place = place_of(change);
        for &severity in &config.losses {
            out.push(Point {
                family: Family::Stiffness,
                place: place.clone(),
                severity,
                truth: Truth::Structural,
            });
        }
    }
    let sensors = model.sensors().len();
    let mut channels = vec![(true, 0)];
    if sensors > 1 {
        channels.push((true, sensors - 1));
    }
    channels.push((false, 0));
    for (sensor, index) in channels {
        for &gain in &config.gains {
            out.push(Point {
                family: if sensor {
                    Family::SensorGain
                } else {
                    Family::ActuatorGain
                },
                place: format!(
                    "{} {}",
                    if sensor { "sensor" } else { "actuator" },
                    index + 1
                ),
                severity: 1.0 - gain,
                truth: if sensor {
                    Truth::Sensor(index)
                } else {
                    Truth::Actuator(index)
                },
            });
        }
    }
    for change in OPERATIONAL {
        out.push(Point {
            family: Family::Operational,
            place: change.to_string(),
            severity: 0.0,
            truth: Truth::Healthy,
        });
    }
    out
}

/// The operational changes: healthy current sets recorded otherwise than the baseline.
pub const OPERATIONAL: [&str; 5] = [
    "same as the baseline",
    "another excitation band",
    "3x the output noise",
    "half the record length",
    "3 current tests",
];

/// "spring 2", "element 9".
fn place_of(change: &StructuralChange) -> String {
    let text = Fault::Structural(*change).to_string();
    let mut parts = text.split(':');
    match (parts.next(), parts.next()) {
        (Some(kind), Some(index)) => format!("{kind} {index}"),
        _ => text,
    }
}

/// The same change at a new scale.
fn rescaled(change: &StructuralChange, scale: f64) -> StructuralChange {
    use StructuralChange as S;
    match *change {
        S::Mass { index, .. } => S::Mass { index, scale },
        S::Spring { index, .. } => S::Spring { index, scale },
        S::MassEntry { row, col, .. } => S::MassEntry { row, col, scale },
        S::Element { index, .. } => S::Element { index, scale },
        S::StiffnessEntry { row, col, .. } => S::StiffnessEntry { row, col, scale },
    }
}

/// The faults and simulation of a point's current sets.
fn current_case(
    point: &Point,
    s: &StructureSettings,
    params: &SimulationParams,
    band_top: f64,
    tests: usize,
) -> (Vec<Fault>, SimulationParams, usize) {
    let mut params = params.clone();
    let mut tests = tests;
    let faults = match point.family {
        Family::Stiffness => s
            .losses
            .iter()
            .filter_map(|f| match f {
                Fault::Structural(c) if place_of(c) == point.place => {
                    Some(Fault::Structural(rescaled(c, 1.0 - point.severity)))
                }
                _ => None,
            })
            .take(1)
            .collect(),
        Family::SensorGain | Family::ActuatorGain => {
            let (sensor, index) = match point.truth {
                Truth::Sensor(i) => (true, i),
                Truth::Actuator(j) => (false, j),
                _ => (true, 0),
            };
            let gain = 1.0 - point.severity;
            vec![Fault::channel(
                sensor,
                index,
                (gain > 0.0).then_some(gain),
                None,
            )]
        }
        Family::Operational => {
            match OPERATIONAL.iter().position(|o| *o == point.place) {
                Some(1) => params.excitation = other_band(&params.excitation, band_top, params.dt),
                Some(2) => params.noise_level *= 3.0,
                Some(3) => params.samples /= 2,
                Some(4) => tests = tests.min(3),
                _ => {}
            }
            Vec::new()
        }
    };
    (faults, params, tests)
}

/// Another excitation: white noise for band-limited noise, and for white noise or a sweep
/// noise band-limited to 60 % of the band's top, which leaves the upper modes weakly driven.
fn other_band(e: &Excitation, band_top: f64, dt: f64) -> Excitation {
    match e {
        Excitation::LowPass { .. } => Excitation::WhiteNoise,
        _ => Excitation::LowPass {
            cutoff_hz: (0.6 * band_top).min(0.45 / dt),
            order: 4,
        },
    }
}

/// Everything one structure gives.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StructureResult {
    /// Its name.
    pub name: String,
    /// The condition swept.
    pub condition: String,
    /// Every point.
    pub points: Vec<PointResult>,
    /// The calibrated thresholds of each baseline (`None` where the rate was not supported).
    pub calibrated: Vec<Option<Thresholds>>,
    /// The false-alarm rate each baseline's draws estimate for its calibrated thresholds.
    pub estimated_rate: Vec<Option<f64>>,
    /// Healthy sets diagnosed, and false alarms with the paper's and the calibrated
    /// thresholds.
    pub healthy: Tally,
    /// See `healthy`.
    pub healthy_calibrated: Tally,
}

/// Runs the sweep of one structure.
pub fn run_structure(
    config: &DetectabilityConfig,
    matrix: &RobustnessConfig,
    s: &StructureSettings,
    progress: &dyn Progress,
) -> Result<StructureResult> {
    let model = Model::from_file(&s.model)?;
    let Some(condition) = s.conditions.first() else {
        return Err(PipelineError::Setting {
            key: "condition",
            problem: SettingProblem::AtLeast { min: 1, found: 0 },
        });
    };
    let mut pipeline_config: PipelineConfig = s.pipeline.clone().unwrap_or_default();
    pipeline_config.calibration.false_alarm_rate = Some(config.false_alarm_rate);
    pipeline_config.calibration.seed = config.seed;
    let pipeline = Pipeline::new(pipeline_config)?;
    let mut params = crate::robustness::simulation(&model, s, condition, matrix)?;
    params.seed = config.seed;
    let top = band_top(&model, s);
    let points = points(config, s, &model);
    let mut results: Vec<PointResult> = points
        .iter()
        .map(|p| PointResult {
            structure: s.name.clone(),
            point: p.clone(),
            paper: Tally::default(),
            calibrated: Tally::default(),
        })
        .collect();
    let (mut healthy, mut healthy_calibrated) = (Tally::default(), Tally::default());
    let (mut calibrated, mut estimated_rate) = (Vec::new(), Vec::new());
    let per_baseline = config.repeats.div_ceil(config.baselines);
    let healthy_per_baseline = config.healthy_sets.div_ceil(config.baselines);
    for b in 0..config.baselines {
        let base = 10_000_000 * (b as u64 + 1);
        let simulator = |faults: &[Fault], p: &SimulationParams| -> Result<Simulator> {
            Ok(Simulator::new(&model, faults, p.clone())?
                .with_input_noise(condition.input_noise)?)
        };
        let healthy_sim = simulator(&[], &params)?;
        let baseline = pipeline.baseline(
            &SimulatedSource::new(&healthy_sim, base, config.healthy_tests),
            progress,
        )?;
        let cal = baseline.calibration.calibrated.as_ref();
        calibrated.push(cal.map(|c| c.thresholds.clone()));
        estimated_rate.push(cal.map(|c| c.rate));
        // Every current set takes the next streams, in point order, so a set's data depend
        // on the sweep's settings alone.
        let mut stream = base + config.healthy_tests as u64;
        for (point, result) in points.iter().zip(results.iter_mut()) {
            let (faults, p, tests) = current_case(point, s, &params, top, config.current_tests);
            let sim = simulator(&faults, &p)?;
            let first = stream;
            stream += (per_baseline * tests) as u64;
            let judged: Vec<Option<Judged>> = (0..per_baseline)
                .into_par_iter()
                .map(|r| {
                    let source = SimulatedSource::new(&sim, first + (r * tests) as u64, tests);
                    judge(&pipeline, &baseline, &source, point.truth, progress)
                })
                .collect();
            judged.iter().for_each(|j| result.add(j.as_ref()));
        }
        let tests = config.current_tests;
        let first = stream;
        let judged: Vec<Option<Judged>> = (0..healthy_per_baseline)
            .into_par_iter()
            .map(|r| {
                let source = SimulatedSource::new(&healthy_sim, first + (r * tests) as u64, tests);
                judge(&pipeline, &baseline, &source, Truth::Healthy, progress)
            })
            .collect();
        for j in &judged {
            healthy.add(j.as_ref().map(|j| &j.paper));
            healthy_calibrated.add(j.as_ref().map(|j| &j.calibrated));
        }
    }
    Ok(StructureResult {
        name: s.name.clone(),
        condition: condition.label(),
        points: results,
        calibrated,
        estimated_rate,
        healthy,
        healthy_calibrated,
    })
}

/// The top of a structure's band (Hz).
fn band_top(model: &Model, s: &StructureSettings) -> f64 {
    match s.band_hz {
        Some([_, high]) => high,
        None => model
            .modal()
            .ok()
            .and_then(|m| m.natural_frequencies_hz.last().copied())
            .unwrap_or(1.0),
    }
}

/// One diagnosis under one set of thresholds.
#[derive(Debug, Clone, Copy)]
struct Verdict {
    detected: bool,
    right: bool,
    score: f64,
}

/// One current set judged with the paper's and the calibrated thresholds.
struct Judged {
    paper: Verdict,
    calibrated: Verdict,
}

impl Tally {
    /// Counts one verdict (`None`: the run ended in an error).
    fn add(&mut self, v: Option<&Verdict>) {
        self.trials += 1;
        match v {
            Some(v) => {
                self.detected += usize::from(v.detected);
                self.right += usize::from(v.right);
                self.scores.push(v.score);
            }
            None => self.errors += 1,
        }
    }
}

impl PointResult {
    fn add(&mut self, j: Option<&Judged>) {
        self.paper.add(j.map(|j| &j.paper));
        self.calibrated.add(j.map(|j| &j.calibrated));
    }
}

/// Diagnoses one current set, and classifies its coefficients and evidence again with the
/// paper's thresholds; `None` when the diagnosis ends in an error.
fn judge(
    pipeline: &Pipeline,
    baseline: &crate::Baseline,
    source: &SimulatedSource<'_>,
    truth: Truth,
    progress: &dyn Progress,
) -> Option<Judged> {
    let report = pipeline.diagnose(baseline, source, progress).ok()?;
    let rules: Rules = report.config.rules;
    let coefficients = &report.comparison.coefficients;
    let draw = NullDraw::of(coefficients, &report.evidence);
    let verdict = |t: &Thresholds| -> Option<Verdict> {
        let d = rules.diagnose(coefficients, &report.evidence, t).ok()?;
        Some(Verdict {
            detected: d.class != Class::Healthy,
            right: truth.matches(&d),
            score: draw.score(rules, t),
        })
    };
    Some(Judged {
        paper: verdict(&Thresholds::default())?,
        // The report's thresholds are the calibrated ones where the baseline has them.
        calibrated: verdict(&report.config.thresholds)?,
    })
}
