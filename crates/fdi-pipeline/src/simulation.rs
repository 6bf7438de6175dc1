//! The settings of a simulated test campaign (`fdi simulate`, `fdi.simulate` in Python),
//! checked in one place: a positive duration and interval, at least one test, a sample count
//! from 2 to 1e9, the excitation and the faults as written by the user.
//!
//! Messages name each setting as the front end that took it names it (`--dt` on the command
//! line, `dt` in Python): [`SimulationRequest::simulator`] takes the naming.

use fdi_data::TestRecord;
use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};

use crate::error::{PipelineError, Result};

/// The fewest and the most samples of a simulated test.
pub const SAMPLE_RANGE: (f64, f64) = (2.0, 1e9);

/// A simulated test campaign as a user states it.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationRequest {
    /// Commanded input (`white`, `lowpass:F[:N]`, `sweep:F0-F1`, `impulse`, `impulse:J`).
    pub excitation: String,
    /// Length of each test (s).
    pub duration: f64,
    /// Sample interval (s).
    pub dt: f64,
    /// Output measurement noise, as a fraction of each channel's healthy RMS.
    pub noise: f64,
    /// Input measurement noise, as a fraction of each command's RMS.
    pub input_noise: f64,
    /// Number of tests.
    pub tests: usize,
    /// Seed; test k draws from stream k.
    pub seed: u64,
    /// Faults to inject, in `fdi simulate --fault` syntax (1-based).
    pub faults: Vec<String>,
}

/// A simulation setting out of its range; each names the setting as the front end does.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationProblem {
    /// A duration or interval that is not a positive number.
    #[error("{name} must be a positive number of seconds, got {found}")]
    NotPositive {
        /// The setting.
        name: String,
        /// The value given.
        found: f64,
    },
    /// No tests asked for.
    #[error("{name} must be at least 1")]
    NoTests {
        /// The setting.
        name: String,
    },
    /// A duration and an interval that give too few or too many samples.
    #[error("{duration_name} {duration} / {dt_name} {dt} gives {samples} samples; need 2 to 1e9")]
    Samples {
        /// The duration setting.
        duration_name: String,
        /// Its value (s).
        duration: f64,
        /// The interval setting.
        dt_name: String,
        /// Its value (s).
        dt: f64,
        /// Samples they give.
        samples: f64,
    },
}

impl SimulationRequest {
    /// Samples per test, once the duration and the interval are checked; `name` turns a
    /// setting's key (`duration`, `dt`, `tests`) into the front end's name for it.
    pub fn samples(&self, name: &dyn Fn(&str) -> String) -> Result<usize> {
        for (key, value) in [("duration", self.duration), ("dt", self.dt)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SimulationProblem::NotPositive {
                    name: name(key),
                    found: value,
                }
                .into());
            }
        }
        if self.tests == 0 {
            return Err(SimulationProblem::NoTests {
                name: name("tests"),
            }
            .into());
        }
        let samples = (self.duration / self.dt).round();
        if !(SAMPLE_RANGE.0..=SAMPLE_RANGE.1).contains(&samples) {
            return Err(SimulationProblem::Samples {
                duration_name: name("duration"),
                duration: self.duration,
                dt_name: name("dt"),
                dt: self.dt,
                samples,
            }
            .into());
        }
        Ok(samples as usize)
    }

    /// The simulator of `model` with these settings, every one checked ([`Self::samples`]);
    /// `name` names the settings in messages (keys `duration`, `dt`, `tests`, `excitation`,
    /// `input_noise`).
    pub fn simulator(&self, model: &Model, name: &dyn Fn(&str) -> String) -> Result<Simulator> {
        let samples = self.samples(name)?;
        let within = |key: &str| {
            let context = name(key);
            move |e: fdi_structure::StructureError| PipelineError::Within {
                context,
                error: Box::new(e.into()),
            }
        };
        let excitation: Excitation = self.excitation.parse().map_err(within("excitation"))?;
        let faults = self
            .faults
            .iter()
            .map(|s| s.parse::<Fault>())
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let params = SimulationParams {
            dt: self.dt,
            samples,
            excitation,
            noise_level: self.noise,
            seed: self.seed,
        };
        Simulator::new(model, &faults, params)?
            .with_input_noise(self.input_noise)
            .map_err(within("input_noise"))
    }

    /// Every test of the campaign, simulated in parallel, in test order (test k from stream k,
    /// so the records do not depend on the number of threads).
    pub fn records(&self, simulator: &Simulator) -> Vec<TestRecord> {
        simulator.simulate_batch(0, self.tests)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> SimulationRequest {
        SimulationRequest {
            excitation: "white".into(),
            duration: 2.0,
            dt: 0.01,
            noise: 0.0,
            input_noise: 0.0,
            tests: 1,
            seed: 0,
            faults: Vec::new(),
        }
    }

    #[test]
    fn settings_are_named_as_the_front_end_names_them() {
        let cli = |k: &str| format!("--{}", k.replace('_', "-"));
        let plain = |k: &str| k.to_string();
        let bad = SimulationRequest {
            dt: -0.01,
            ..request()
        };
        assert_eq!(
            bad.samples(&cli).unwrap_err().to_string(),
            "--dt must be a positive number of seconds, got -0.01"
        );
        assert_eq!(
            bad.samples(&plain).unwrap_err().to_string(),
            "dt must be a positive number of seconds, got -0.01"
        );
        let none = SimulationRequest {
            tests: 0,
            ..request()
        };
        assert_eq!(
            none.samples(&plain).unwrap_err().to_string(),
            "tests must be at least 1"
        );
        let short = SimulationRequest {
            duration: 0.01,
            ..request()
        };
        assert_eq!(
            short.samples(&cli).unwrap_err().to_string(),
            "--duration 0.01 / --dt 0.01 gives 1 samples; need 2 to 1e9"
        );
        assert_eq!(request().samples(&plain).unwrap(), 200);
    }
}
