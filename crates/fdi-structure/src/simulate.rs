//! Discrete-time simulation of a model with injected faults and measurement noise.

use faer::{Mat, MatRef};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

use fdi_data::TestRecord;

use crate::change::StructuralChange;
use crate::error::{Result, StructureError};
use crate::excitation::Excitation;
use crate::fault::{Fault, Window};
use crate::modal_ss::ModalStateSpace;
use crate::model::Model;
use crate::state_space::DiscreteStateSpace;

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
    /// Seed; test `k` draws from stream `k` of a ChaCha8 generator with this seed (the order of
    /// the draws is in [`crate::excitation`]).
    pub seed: u64,
}

/// A model discretised for simulation: dense, or in modal coordinates when large.
#[derive(Debug, Clone)]
enum Dynamics {
    Dense(DiscreteStateSpace),
    Modal(ModalStateSpace),
}

impl Dynamics {
    fn of(model: &Model, dt: f64) -> Result<Self> {
        if model.n_dof() > MODAL_ABOVE_DOF {
            Ok(Dynamics::Modal(model.modal_state_space(dt)?))
        } else {
            Ok(Dynamics::Dense(model.state_space()?.discretize(dt)?))
        }
    }

    fn simulate(&self, u: MatRef<'_, f64>) -> Mat<f64> {
        match self {
            Dynamics::Dense(d) => d.simulate(u),
            Dynamics::Modal(m) => m.simulate(u),
        }
    }
}

/// Models with more degrees of freedom than this are simulated in modal coordinates (exactly
/// equivalent, O(n) instead of O(n^2) per sample); smaller ones with the dense model.
pub const MODAL_ABOVE_DOF: usize = 20;

/// Per channel, the faults that scale it: (sample window or always, factor).
type Schedule = Vec<Vec<(Option<(usize, usize)>, f64)>>;

/// The factor of channel `j` at sample `k`.
fn factor(schedule: &Schedule, j: usize, k: usize) -> f64 {
    schedule[j]
        .iter()
        .filter(|(w, _)| w.is_none_or(|(a, b)| k >= a && k < b))
        .map(|(_, f)| f)
        .product()
}

/// Per sensor, the offset faults on it: (sample window or always, bias, drift per second), both
/// as fractions of the channel's noise-free healthy RMS.
type Offsets = Vec<Vec<(Option<(usize, usize)>, f64, f64)>>;

/// The offset of sensor `i` at sample `k` (interval `dt`), in units of its healthy RMS: each
/// fault's bias plus its drift since the start of its window.
fn offset(offsets: &Offsets, i: usize, k: usize, dt: f64) -> f64 {
    offsets[i]
        .iter()
        .filter_map(|&(w, bias, rate)| match w {
            None => Some(bias + rate * k as f64 * dt),
            Some((a, b)) if k >= a && k < b => Some(bias + rate * (k - a) as f64 * dt),
            Some(_) => None,
        })
        .sum()
}

/// A validated, ready-to-run simulation of a (possibly faulty) model.
#[derive(Debug, Clone)]
pub struct Simulator {
    params: SimulationParams,
    healthy_dynamics: Dynamics,
    /// The changed structure, when structural faults are present.
    changed: Option<Dynamics>,
    sensors: Schedule,
    actuators: Schedule,
    offsets: Offsets,
    /// Noise-free healthy response and faulty response (before sensor faults) when the
    /// excitation is deterministic: the same for every test, so computed once.
    cache: Option<(Mat<f64>, Mat<f64>, Mat<f64>)>,
    /// Input measurement noise as a fraction of each command's RMS.
    input_noise: f64,
    /// Factor on the command (1: as the excitation gives it).
    amplitude: f64,
}

impl Simulator {
    /// Validates settings and faults against the model and discretises it.
    pub fn new(model: &Model, faults: &[Fault], params: SimulationParams) -> Result<Self> {
        let r = model.actuators().len();
        let m = model.sensors().len();
        if r == 0 {
            return Err(StructureError::NoActuators);
        }
        if m == 0 {
            return Err(StructureError::NoSensors);
        }
        if !(params.dt.is_finite() && params.dt > 0.0) {
            return Err(StructureError::SettingOutOfRange {
                what: "dt",
                value: params.dt,
                expected: "positive",
            });
        }
        if params.samples < 2 {
            return Err(StructureError::TooFewSamples {
                samples: params.samples,
            });
        }
        if !(params.noise_level.is_finite() && params.noise_level >= 0.0) {
            return Err(StructureError::SettingOutOfRange {
                what: "the noise level",
                value: params.noise_level,
                expected: "non-negative",
            });
        }
        params.excitation.check(params.dt, params.samples, r)?;
        let (sensors, actuators, changes) = schedules(faults, m, r, params.dt)?;
        let offsets = offsets(faults, m, params.dt)?;
        let healthy_dynamics = Dynamics::of(model, params.dt)?;
        let changed = if changes.is_empty() {
            None
        } else {
            Some(Dynamics::of(&model.with_changes(&changes)?, params.dt)?)
        };
        let mut sim = Self {
            params,
            healthy_dynamics,
            changed,
            sensors,
            actuators,
            offsets,
            cache: None,
            input_noise: 0.0,
            amplitude: 1.0,
        };
        if sim.params.excitation.is_deterministic() {
            // A deterministic command draws nothing, so any generator will do.
            let mut rng = ChaCha8Rng::seed_from_u64(sim.params.seed);
            let commands =
                sim.params
                    .excitation
                    .command(&mut rng, sim.params.samples, r, sim.params.dt);
            let (healthy, faulty) = sim.responses(&commands);
            sim.cache = Some((commands, healthy, faulty));
        }
        Ok(sim)
    }

    /// The same simulation with input measurement noise: every recorded command becomes the
    /// command plus Gaussian noise of standard deviation `level` times the RMS of that
    /// actuator's command in the test, while the structure still feels the command itself
    /// (times any actuator fault). The noise is drawn after every other draw of the test's
    /// stream, so the outputs are those without input noise, bit for bit.
    pub fn with_input_noise(self, level: f64) -> Result<Self> {
        if !(level.is_finite() && level >= 0.0) {
            return Err(StructureError::SettingOutOfRange {
                what: "the input noise level",
                value: level,
                expected: "finite and non-negative",
            });
        }
        Ok(Self {
            input_noise: level,
            ..self
        })
    }

    /// The same simulation with the command `amplitude` times larger, while the measurement
    /// noise on outputs and inputs keeps the level it has at the excitation's own amplitude:
    /// sensors and their electronics do not get quieter when the shaker is turned down, so
    /// 0.5 halves the signal-to-noise ratio. `amplitude` must be finite and positive.
    pub fn with_amplitude(self, amplitude: f64) -> Result<Self> {
        if !(amplitude.is_finite() && amplitude > 0.0) {
            return Err(StructureError::SettingOutOfRange {
                what: "the excitation amplitude",
                value: amplitude,
                expected: "finite and positive",
            });
        }
        Ok(Self { amplitude, ..self })
    }

    /// The settings in force.
    pub fn params(&self) -> &SimulationParams {
        &self.params
    }

    /// The input measurement noise level (a fraction of each command's RMS).
    pub fn input_noise(&self) -> f64 {
        self.input_noise
    }

    /// Noise-free healthy response, and the response of the (changed) structure to the force the
    /// (faulty) actuators apply, before sensor faults.
    fn responses(&self, commands: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        let healthy = self.healthy_dynamics.simulate(commands.as_ref());
        let actuators_faulty = self.actuators.iter().any(|a| !a.is_empty());
        let faulty = if self.changed.is_some() || actuators_faulty {
            let (samples, r) = (commands.nrows(), commands.ncols());
            let applied = Mat::from_fn(samples, r, |k, j| {
                commands[(k, j)] * factor(&self.actuators, j, k)
            });
            self.changed
                .as_ref()
                .unwrap_or(&self.healthy_dynamics)
                .simulate(applied.as_ref())
        } else {
            healthy.clone()
        };
        (healthy, faulty)
    }

    /// Simulates test `index`: its randomness comes from (seed, index) alone.
    pub fn simulate(&self, index: u64) -> TestRecord {
        let p = &self.params;
        let (samples, r, m) = (p.samples, self.actuators.len(), self.sensors.len());
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        rng.set_stream(index);
        let (mut commands, healthy, mut outputs) = match &self.cache {
            Some((c, h, f)) => (c.clone(), h.clone(), f.clone()),
            None => {
                let u = p.excitation.command(&mut rng, samples, r, p.dt);
                let (h, f) = self.responses(&u);
                (u, h, f)
            }
        };
        // The system is linear: the response to a scaled command is the scaled response. An
        // offset is the sensor's own, whatever the shaker does.
        let a = self.amplitude;
        for i in 0..m {
            let healthy_rms = rms(healthy.as_ref(), i);
            for k in 0..samples {
                outputs[(k, i)] = a * outputs[(k, i)] * factor(&self.sensors, i, k)
                    + healthy_rms * offset(&self.offsets, i, k, p.dt);
            }
        }
        if p.noise_level > 0.0 {
            let sigma: Vec<f64> = (0..m)
                .map(|i| p.noise_level * rms(healthy.as_ref(), i))
                .collect();
            add_noise(&mut outputs, &sigma, &mut rng);
        }
        let sigma: Vec<f64> = (0..r)
            .map(|j| self.input_noise * rms(commands.as_ref(), j))
            .collect();
        commands *= faer::Scale(a);
        if self.input_noise > 0.0 {
            add_noise(&mut commands, &sigma, &mut rng);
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

/// Adds Gaussian noise of standard deviation `sigma[i]` to column i, drawn sample by sample
/// (columns inner) so that the stream order never depends on layout.
fn add_noise(data: &mut Mat<f64>, sigma: &[f64], rng: &mut ChaCha8Rng) {
    for k in 0..data.nrows() {
        for (i, s) in sigma.iter().enumerate() {
            let e: f64 = StandardNormal.sample(rng);
            data[(k, i)] += s * e;
        }
    }
}

/// The sensor and actuator fault schedules and the structural changes of `faults`, checked
/// against `m` sensors and `r` actuators.
fn schedules(
    faults: &[Fault],
    m: usize,
    r: usize,
    dt: f64,
) -> Result<(Schedule, Schedule, Vec<StructuralChange>)> {
    let to_samples = |w: Option<Window>| w.map(|w| w.samples(dt));
    let mut sensors: Schedule = vec![Vec::new(); m];
    let mut actuators: Schedule = vec![Vec::new(); r];
    let mut changes: Vec<StructuralChange> = Vec::new();
    for fault in faults {
        match *fault {
            Fault::SensorGain { sensor, .. } | Fault::SensorDead { sensor, .. } if sensor >= m => {
                return Err(StructureError::IndexOutOfRange {
                    what: "sensor",
                    index: sensor + 1,
                    count: m,
                });
            }
            Fault::ActuatorGain { actuator, .. } | Fault::ActuatorDead { actuator, .. }
                if actuator >= r =>
            {
                return Err(StructureError::IndexOutOfRange {
                    what: "actuator",
                    index: actuator + 1,
                    count: r,
                });
            }
            Fault::SensorGain { gain, .. } | Fault::ActuatorGain { gain, .. }
                if !gain.is_finite() =>
            {
                return Err(StructureError::NonFiniteGain { fault: *fault });
            }
            Fault::SensorGain {
                sensor,
                gain,
                window,
            } => sensors[sensor].push((to_samples(window), gain)),
            Fault::SensorDead { sensor, window } => sensors[sensor].push((to_samples(window), 0.0)),
            Fault::ActuatorGain {
                actuator,
                gain,
                window,
            } => actuators[actuator].push((to_samples(window), gain)),
            Fault::ActuatorDead { actuator, window } => {
                actuators[actuator].push((to_samples(window), 0.0))
            }
            Fault::Structural(change) => changes.push(change),
            // Added to the reading after the gains ([`offsets`]).
            Fault::SensorBias { .. } | Fault::SensorDrift { .. } => {}
        }
    }
    Ok((sensors, actuators, changes))
}

/// The offset faults of `faults` per sensor, checked against `m` sensors.
fn offsets(faults: &[Fault], m: usize, dt: f64) -> Result<Offsets> {
    let mut out: Offsets = vec![Vec::new(); m];
    for fault in faults {
        let Some((sensor, bias, rate, window)) = fault.offset() else {
            continue;
        };
        if sensor >= m {
            return Err(StructureError::IndexOutOfRange {
                what: "sensor",
                index: sensor + 1,
                count: m,
            });
        }
        if !(bias.is_finite() && rate.is_finite()) {
            return Err(StructureError::NonFiniteGain { fault: *fault });
        }
        out[sensor].push((window.map(|w| w.samples(dt)), bias, rate));
    }
    Ok(out)
}

/// Root mean square of column `col`.
pub fn rms(data: MatRef<'_, f64>, col: usize) -> f64 {
    let n = data.nrows();
    if n == 0 {
        return 0.0;
    }
    (data.col(col).iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt()
}
