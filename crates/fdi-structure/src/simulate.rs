//! Discrete-time simulation of a model with injected faults and measurement noise.

use std::str::FromStr;

use faer::{Mat, MatRef};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

use crate::error::{Result, StructureError};
use crate::fault::Fault;
use crate::model::{Model, StructuralChange};
use crate::state_space::DiscreteStateSpace;

/// The commanded input of a test.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// Independent unit-variance Gaussian white noise on every actuator.
    WhiteNoise,
    /// A unit pulse at sample 0: on every actuator (`None`) or on one (0-based).
    Impulse {
        /// The single pulsed actuator, or all of them.
        actuator: Option<usize>,
    },
    /// A command record supplied by the caller (samples x actuators), used for every test.
    Supplied(Mat<f64>),
}

impl FromStr for Excitation {
    type Err = StructureError;

    /// `white`, `impulse` (all actuators) or `impulse:J` (actuator J, 1-based).
    fn from_str(s: &str) -> Result<Self> {
        match s.trim() {
            "white" => Ok(Excitation::WhiteNoise),
            "impulse" => Ok(Excitation::Impulse { actuator: None }),
            other => match other
                .strip_prefix("impulse:")
                .map(|j| j.trim().parse::<usize>())
            {
                Some(Ok(j)) if j >= 1 => Ok(Excitation::Impulse {
                    actuator: Some(j - 1),
                }),
                _ => Err(StructureError::InvalidSimulation(format!(
                    "unknown excitation '{other}' (white, impulse or impulse:J)"
                ))),
            },
        }
    }
}

/// Simulation settings as a caller states them; [`Simulator::new`] validates them.
#[derive(Debug, Clone)]
pub struct SimulationParams {
    /// Sample interval (s).
    pub dt: f64,
    /// Samples per test.
    pub samples: usize,
    /// Commanded input.
    pub excitation: Excitation,
    /// Measurement noise standard deviation as a fraction of the RMS of each channel's
    /// noise-free healthy response (0.05 is the paper's 5 %).
    pub noise_level: f64,
    /// Seed; test `k` draws from stream `k` of a ChaCha8 generator with this seed.
    pub seed: u64,
}

/// One simulated test: the recorded commands and the measured outputs.
#[derive(Debug, Clone)]
pub struct TestRecord {
    /// Index of the test (the random stream it was drawn from).
    pub index: u64,
    /// Sample interval (s).
    pub dt: f64,
    /// Recorded commands, samples x actuators.
    pub inputs: Mat<f64>,
    /// Measured outputs, samples x sensors.
    pub outputs: Mat<f64>,
}

/// A validated, ready-to-run simulation of a (possibly faulty) model.
#[derive(Debug, Clone)]
pub struct Simulator {
    params: SimulationParams,
    healthy: DiscreteStateSpace,
    /// The changed structure, when structural faults are present.
    changed: Option<DiscreteStateSpace>,
    sensor_gains: Vec<f64>,
    actuator_gains: Vec<f64>,
}

impl Simulator {
    /// Validates settings and faults against the model and discretises it.
    pub fn new(model: &Model, faults: &[Fault], params: SimulationParams) -> Result<Self> {
        let r = model.actuators().len();
        let m = model.sensors().len();
        let bad = |msg: String| Err(StructureError::InvalidSimulation(msg));
        if r == 0 {
            return bad("the model has no actuators".into());
        }
        if m == 0 {
            return bad("the model has no sensors".into());
        }
        if !(params.dt.is_finite() && params.dt > 0.0) {
            return bad(format!("dt must be positive, got {}", params.dt));
        }
        if params.samples < 2 {
            return bad(format!(
                "a test needs at least 2 samples, got {}",
                params.samples
            ));
        }
        if !(params.noise_level.is_finite() && params.noise_level >= 0.0) {
            return bad(format!(
                "the noise level must be non-negative, got {}",
                params.noise_level
            ));
        }
        match &params.excitation {
            Excitation::Impulse { actuator: Some(j) } if *j >= r => {
                return Err(StructureError::IndexOutOfRange {
                    what: "actuator",
                    index: j + 1,
                    count: r,
                });
            }
            Excitation::Supplied(u) => {
                if u.nrows() != params.samples || u.ncols() != r {
                    return bad(format!(
                        "the supplied command is {}x{}, expected {} samples x {r} actuators",
                        u.nrows(),
                        u.ncols(),
                        params.samples
                    ));
                }
                if !u.is_all_finite() {
                    return bad("the supplied command holds non-finite values".into());
                }
            }
            _ => {}
        }
        let mut sensor_gains = vec![1.0; m];
        let mut actuator_gains = vec![1.0; r];
        let mut changes: Vec<StructuralChange> = Vec::new();
        for fault in faults {
            match *fault {
                Fault::SensorGain { sensor, .. } | Fault::SensorDead { sensor } if sensor >= m => {
                    return Err(StructureError::IndexOutOfRange {
                        what: "sensor",
                        index: sensor + 1,
                        count: m,
                    });
                }
                Fault::ActuatorGain { actuator, .. } | Fault::ActuatorDead { actuator }
                    if actuator >= r =>
                {
                    return Err(StructureError::IndexOutOfRange {
                        what: "actuator",
                        index: actuator + 1,
                        count: r,
                    });
                }
                Fault::SensorGain { sensor, gain } => sensor_gains[sensor] *= gain,
                Fault::SensorDead { sensor } => sensor_gains[sensor] = 0.0,
                Fault::ActuatorGain { actuator, gain } => actuator_gains[actuator] *= gain,
                Fault::ActuatorDead { actuator } => actuator_gains[actuator] = 0.0,
                Fault::Structural(change) => changes.push(change),
            }
        }
        if sensor_gains
            .iter()
            .chain(&actuator_gains)
            .any(|g| !g.is_finite())
        {
            return bad("fault gains must be finite".into());
        }
        let healthy = model.state_space()?.discretize(params.dt)?;
        let changed = if changes.is_empty() {
            None
        } else {
            Some(
                model
                    .with_changes(&changes)?
                    .state_space()?
                    .discretize(params.dt)?,
            )
        };
        Ok(Self {
            params,
            healthy,
            changed,
            sensor_gains,
            actuator_gains,
        })
    }

    /// The settings in force.
    pub fn params(&self) -> &SimulationParams {
        &self.params
    }

    /// The discretised healthy model.
    pub fn healthy_model(&self) -> &DiscreteStateSpace {
        &self.healthy
    }

    /// The discretised model the data actually come from, before sensor and actuator faults.
    pub fn structure_model(&self) -> &DiscreteStateSpace {
        self.changed.as_ref().unwrap_or(&self.healthy)
    }

    /// Simulates test `index`: its randomness comes from (seed, index) alone.
    pub fn simulate(&self, index: u64) -> TestRecord {
        let p = &self.params;
        let (samples, r, m) = (
            p.samples,
            self.actuator_gains.len(),
            self.sensor_gains.len(),
        );
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        rng.set_stream(index);
        let commands = match &p.excitation {
            Excitation::WhiteNoise => {
                // Drawn sample by sample so that the stream order never depends on layout.
                let mut u = Mat::<f64>::zeros(samples, r);
                for k in 0..samples {
                    for j in 0..r {
                        u[(k, j)] = StandardNormal.sample(&mut rng);
                    }
                }
                u
            }
            Excitation::Impulse { actuator } => Mat::from_fn(samples, r, |k, j| {
                if k == 0 && actuator.is_none_or(|a| a == j) {
                    1.0
                } else {
                    0.0
                }
            }),
            Excitation::Supplied(u) => u.clone(),
        };
        let healthy = self.healthy.simulate(commands.as_ref());
        let actuators_changed = self.actuator_gains.iter().any(|g| *g != 1.0);
        let mut outputs = if self.changed.is_some() || actuators_changed {
            let applied =
                Mat::from_fn(samples, r, |k, j| commands[(k, j)] * self.actuator_gains[j]);
            self.structure_model().simulate(applied.as_ref())
        } else {
            healthy.clone()
        };
        for (i, g) in self.sensor_gains.iter().enumerate() {
            if *g != 1.0 {
                for k in 0..samples {
                    outputs[(k, i)] *= g;
                }
            }
        }
        if p.noise_level > 0.0 {
            let sigma: Vec<f64> = (0..m)
                .map(|i| p.noise_level * rms(healthy.as_ref(), i))
                .collect();
            for k in 0..samples {
                for (i, s) in sigma.iter().enumerate() {
                    let e: f64 = StandardNormal.sample(&mut rng);
                    outputs[(k, i)] += s * e;
                }
            }
        }
        TestRecord {
            index,
            dt: p.dt,
            inputs: commands,
            outputs,
        }
    }

    /// Simulates tests `first..first + count` in parallel; the result does not depend on the
    /// number of threads.
    pub fn simulate_batch(&self, first: u64, count: usize) -> Vec<TestRecord> {
        (0..count as u64)
            .into_par_iter()
            .map(|k| self.simulate(first + k))
            .collect()
    }
}

/// Root mean square of column `col`.
pub fn rms(data: MatRef<'_, f64>, col: usize) -> f64 {
    let n = data.nrows();
    if n == 0 {
        return 0.0;
    }
    (data.col(col).iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt()
}
