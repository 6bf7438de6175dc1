//! The sweep's settings, read and checked once.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::ConditionSweep;
use crate::error::{PipelineError, Result, SettingProblem};
use crate::robustness::RobustnessConfig;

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
    /// The false-alarm rates the thresholds are calibrated to (each baseline draws enough
    /// healthy sets for the smallest).
    pub false_alarm_rates: Vec<f64>,
    /// Stiffness losses swept (fractions: 0.05 is a 5 % loss), ascending.
    pub losses: Vec<f64>,
    /// Sensor and actuator gains swept, descending (0 is a dead channel).
    pub gains: Vec<f64>,
    /// Offsets of each sensor swept (every sensor in turn), ascending, in units of its healthy RMS: a constant
    /// bias of that size, and a drift that reaches that size at the end of the record.
    #[serde(default)]
    pub offsets: Vec<f64>,
    /// Half-width of the temperature-like stiffness spread of a second baseline (0.01: its
    /// healthy tests are recorded with every stiffness scaled by 0.99 to 1.01). Current sets
    /// with a drift inside and outside it are then diagnosed against that baseline.
    #[serde(default)]
    pub temperature_spread: Option<f64>,
    /// The factor F over which the same baseline's excitation amplitude is spread (2: from
    /// half to twice the amplitude, at a fixed noise level), with a current set at
    /// F^-0.75 times the amplitude diagnosed against it.
    #[serde(default)]
    pub amplitude_spread: Option<f64>,
    /// The sweeps over recording conditions (noise, healthy tests, record length).
    #[serde(default)]
    pub conditions: Option<ConditionSweep>,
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
        if !ascending(&self.offsets) || self.offsets.iter().any(|o| !(*o > 0.0 && o.is_finite())) {
            return setting(
                "offsets",
                SettingProblem::Needs {
                    other: "ascending positive offsets",
                    hint: "offsets are in units of the sensor's healthy RMS, 0.5 for half of it",
                },
            );
        }
        if let Some(spread) = self.temperature_spread
            && !(spread > 0.0 && spread < 0.2)
        {
            return setting(
                "temperature_spread",
                SettingProblem::Needs {
                    other: "a fraction in (0, 0.2)",
                    hint: "0.01 spreads the baseline's stiffness over +-1 %",
                },
            );
        }
        if let Some(f) = self.amplitude_spread
            && !(f > 1.0 && f <= 10.0)
        {
            return setting(
                "amplitude_spread",
                SettingProblem::Needs {
                    other: "a factor in (1, 10]",
                    hint: "2 spreads the baseline's amplitude from half to twice",
                },
            );
        }
        if let Some(c) = &self.conditions {
            c.check()?;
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
        if self.false_alarm_rates.is_empty() {
            return setting(
                "false_alarm_rates",
                SettingProblem::AtLeast { min: 1, found: 0 },
            );
        }
        for &p in &self.false_alarm_rates {
            crate::CalibrationSettings {
                false_alarm_rate: Some(p),
                ..Default::default()
            }
            .check()?;
        }
        Ok(())
    }

    /// The smallest rate, which the baselines draw enough healthy sets for.
    pub(super) fn smallest_rate(&self) -> f64 {
        self.false_alarm_rates
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// The names of the threshold sets every point is judged with: the paper's, then each
    /// calibrated rate.
    pub fn threshold_labels(&self) -> Vec<String> {
        std::iter::once("paper".to_string())
            .chain(
                self.false_alarm_rates
                    .iter()
                    .map(|p| format!("calibrated {p}")),
            )
            .collect()
    }
}
