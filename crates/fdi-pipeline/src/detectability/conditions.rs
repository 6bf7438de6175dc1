//! The sweeps over recording conditions: how the false-alarm rate and the detection of one
//! fault of each type move with the noise level, the number of healthy tests and the record
//! length, each recorded the same way in the baseline and the current sets.

use serde::{Deserialize, Serialize};

use super::{DetectabilityConfig, PointResult, Tally};
use crate::Progress;
use crate::error::{PipelineError, Result, SettingProblem};
use crate::robustness::{RobustnessConfig, StructureSettings};

/// The `[conditions]` section of a sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionSweep {
    /// The structure swept (default: the first of the sweep).
    #[serde(default)]
    pub structure: Option<String>,
    /// Healthy tests per baseline.
    #[serde(default)]
    pub healthy_tests: Vec<usize>,
    /// Output noise levels (fractions of each channel's healthy RMS).
    #[serde(default)]
    pub noise_levels: Vec<f64>,
    /// Record lengths, as factors on the structure's own.
    #[serde(default)]
    pub record_lengths: Vec<f64>,
    /// Current sets per fault and value.
    pub repeats: usize,
    /// Healthy current sets per value, for the false-alarm rate.
    pub healthy_sets: usize,
    /// The stiffness loss diagnosed at each value (at the structure's first place).
    pub loss: f64,
    /// The gain of the first sensor and of the first actuator diagnosed at each value.
    pub gain: f64,
}

impl ConditionSweep {
    pub(super) fn check(&self) -> Result<()> {
        let setting = |key, problem| Err(PipelineError::Setting { key, problem });
        for (key, found) in [
            ("repeats", self.repeats),
            ("healthy_sets", self.healthy_sets),
        ] {
            if found == 0 {
                return setting(key, SettingProblem::AtLeast { min: 1, found });
            }
        }
        if let Some(&found) = self.healthy_tests.iter().find(|&&n| n < 2) {
            return setting("healthy_tests", SettingProblem::AtLeast { min: 2, found });
        }
        let positive = |v: &[f64]| v.iter().all(|x| x.is_finite() && *x > 0.0);
        if !positive(&self.noise_levels) || !positive(&self.record_lengths) {
            return setting(
                "noise_levels",
                SettingProblem::Needs {
                    other: "positive noise levels and record lengths",
                    hint: "0.05 is 5 % noise; a record length of 0.5 halves the record",
                },
            );
        }
        if !(0.0..1.0).contains(&self.loss) || !(0.0..1.0).contains(&self.gain) {
            return setting(
                "loss",
                SettingProblem::Needs {
                    other: "a loss and a gain in [0, 1)",
                    hint: "loss 0.05 is a 5 % stiffness loss, gain 0.9 a 10 % loss of gain",
                },
            );
        }
        Ok(())
    }

    /// Every (condition, value) swept, in file order.
    fn values(&self) -> Vec<(Condition, f64)> {
        let tests = self
            .healthy_tests
            .iter()
            .map(|&n| (Condition::HealthyTests, n as f64));
        let noise = self
            .noise_levels
            .iter()
            .map(|&v| (Condition::NoiseLevel, v));
        let length = self
            .record_lengths
            .iter()
            .map(|&v| (Condition::RecordLength, v));
        tests.chain(noise).chain(length).collect()
    }
}

/// What a condition value sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// Healthy tests per baseline.
    HealthyTests,
    /// Output noise level.
    NoiseLevel,
    /// Record length (factor on the structure's).
    RecordLength,
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Condition::HealthyTests => "healthy tests",
            Condition::NoiseLevel => "noise level",
            Condition::RecordLength => "record length",
        })
    }
}

/// The outcome at one condition value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionValue {
    /// What was varied.
    pub condition: Condition,
    /// Its value: tests, a noise fraction, or a factor on the record length.
    pub value: f64,
    /// The three faults (stiffness, sensor, actuator) under each set of thresholds.
    pub points: Vec<PointResult>,
    /// The fresh healthy sets under each set of thresholds.
    pub healthy: Vec<Tally>,
    /// Whether the baseline's draws supported each calibrated rate (else the paper's
    /// thresholds stood in).
    pub calibrated: Vec<bool>,
    /// Why the value could not be run (a baseline refused, say), if it could not.
    pub error: Option<String>,
}

/// The condition sweeps of one structure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionResult {
    /// The structure.
    pub structure: String,
    /// The threshold sets, in the order of every tally.
    pub labels: Vec<String>,
    /// Every value.
    pub values: Vec<ConditionValue>,
}

/// Runs the condition sweeps of `config` on structure `s`: one baseline per value, then the
/// healthy sets and `repeats` current sets of each fault, all recorded under that value.
pub fn run_conditions(
    config: &DetectabilityConfig,
    matrix: &RobustnessConfig,
    s: &StructureSettings,
    progress: &dyn Progress,
) -> Result<Option<ConditionResult>> {
    let Some(sweep) = &config.conditions else {
        return Ok(None);
    };
    let labels = config.threshold_labels();
    let mut values = Vec::new();
    for (condition, value) in sweep.values() {
        let mut one = DetectabilityConfig {
            baselines: 1,
            repeats: sweep.repeats,
            healthy_sets: sweep.healthy_sets,
            losses: vec![sweep.loss],
            gains: vec![sweep.gain],
            offsets: Vec::new(),
            temperature_spread: None,
            amplitude_spread: None,
            conditions: None,
            ..config.clone()
        };
        if condition == Condition::HealthyTests {
            one.healthy_tests = value as usize;
        }
        let adjust = |p: &mut fdi_structure::SimulationParams| match condition {
            Condition::NoiseLevel => p.noise_level = value,
            Condition::RecordLength => p.samples = (p.samples as f64 * value).round() as usize,
            Condition::HealthyTests => {}
        };
        let keep = |p: &super::Point| p.family.is_fault_sweep();
        let run = super::run::sweep_structure(&one, matrix, s, progress, &adjust, &keep);
        values.push(match run {
            Ok(r) => ConditionValue {
                condition,
                value,
                calibrated: r.thresholds[0][1..].iter().map(Option::is_some).collect(),
                points: r.points,
                healthy: r.healthy,
                error: None,
            },
            Err(e) => ConditionValue {
                condition,
                value,
                points: Vec::new(),
                healthy: Vec::new(),
                calibrated: Vec::new(),
                error: Some(e.to_string()),
            },
        });
    }
    Ok(Some(ConditionResult {
        structure: s.name.clone(),
        labels,
        values,
    }))
}
