//! Discrete-time simulation of a model with injected faults and measurement noise.

use std::str::FromStr;

use faer::{Mat, MatRef};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

use crate::error::{Result, StructureError};
use crate::fault::{Fault, Window};
use crate::modal_ss::ModalStateSpace;
use crate::model::{Model, StructuralChange};
use crate::state_space::DiscreteStateSpace;

/// The commanded input of a test.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// Independent unit-variance Gaussian white noise on every actuator.
    WhiteNoise,
    /// Band-limited random excitation: independent white noise through a Butterworth low-pass
    /// filter of the given order and cutoff (the recorded command is the filtered signal).
    LowPass {
        /// Cutoff frequency (Hz), below the Nyquist frequency.
        cutoff_hz: f64,
        /// Filter order (even, 2 to 16).
        order: usize,
    },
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

    /// `white`, `lowpass:F` or `lowpass:F:N` (band-limited noise, cutoff F Hz, order N, default
    /// 4), `impulse` (all actuators) or `impulse:J` (actuator J, 1-based).
    fn from_str(s: &str) -> Result<Self> {
        if let Some(rest) = s.trim().strip_prefix("lowpass:") {
            let bad = || {
                StructureError::InvalidSimulation(format!(
                    "'{s}' is not lowpass:CUTOFF_HZ or lowpass:CUTOFF_HZ:ORDER"
                ))
            };
            let (cutoff, order) = match rest.split_once(':') {
                Some((c, o)) => (c, o.trim().parse::<usize>().map_err(|_| bad())?),
                None => (rest, 4),
            };
            let cutoff_hz: f64 = cutoff.trim().parse().map_err(|_| bad())?;
            return Ok(Excitation::LowPass { cutoff_hz, order });
        }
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
                    "unknown excitation '{other}' (white, lowpass:F, impulse or impulse:J)"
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

/// A validated, ready-to-run simulation of a (possibly faulty) model.
#[derive(Debug, Clone)]
pub struct Simulator {
    params: SimulationParams,
    healthy: DiscreteStateSpace,
    healthy_dynamics: Dynamics,
    /// The changed structure, when structural faults are present.
    changed: Option<Dynamics>,
    sensors: Schedule,
    actuators: Schedule,
    /// Noise-free healthy response and faulty response (before sensor faults) when the
    /// excitation is deterministic: the same for every test, so computed once.
    cache: Option<(Mat<f64>, Mat<f64>, Mat<f64>)>,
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
            Excitation::LowPass { cutoff_hz, order } => {
                let nyquist = 0.5 / params.dt;
                if !(cutoff_hz.is_finite() && *cutoff_hz > 0.0 && *cutoff_hz < nyquist) {
                    return bad(format!(
                        "the low-pass cutoff must lie between 0 and the Nyquist frequency {nyquist} Hz, got {cutoff_hz}"
                    ));
                }
                if *order < 2 || *order > 16 || order % 2 == 1 {
                    return bad(format!(
                        "the low-pass order must be even, 2 to 16, got {order}"
                    ));
                }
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
        let to_samples = |w: Option<Window>| {
            w.map(|w| {
                let at = |t: f64| (t / params.dt - 1e-9).ceil().max(0.0) as usize;
                (at(w.start), at(w.end))
            })
        };
        let mut sensors: Schedule = vec![Vec::new(); m];
        let mut actuators: Schedule = vec![Vec::new(); r];
        let mut changes: Vec<StructuralChange> = Vec::new();
        for fault in faults {
            match *fault {
                Fault::SensorGain { sensor, .. } | Fault::SensorDead { sensor, .. }
                    if sensor >= m =>
                {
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
                Fault::SensorGain {
                    sensor,
                    gain,
                    window,
                } => {
                    sensors[sensor].push((to_samples(window), gain));
                }
                Fault::SensorDead { sensor, window } => {
                    sensors[sensor].push((to_samples(window), 0.0))
                }
                Fault::ActuatorGain {
                    actuator,
                    gain,
                    window,
                } => {
                    actuators[actuator].push((to_samples(window), gain));
                }
                Fault::ActuatorDead { actuator, window } => {
                    actuators[actuator].push((to_samples(window), 0.0));
                }
                Fault::Structural(change) => changes.push(change),
            }
        }
        if sensors
            .iter()
            .chain(&actuators)
            .flatten()
            .any(|(_, g)| !g.is_finite())
        {
            return bad("fault gains must be finite".into());
        }
        let healthy = model.state_space()?.discretize(params.dt)?;
        let healthy_dynamics = if model.n_dof() > MODAL_ABOVE_DOF {
            Dynamics::of(model, params.dt)?
        } else {
            Dynamics::Dense(healthy.clone())
        };
        let changed = if changes.is_empty() {
            None
        } else {
            Some(Dynamics::of(&model.with_changes(&changes)?, params.dt)?)
        };
        let mut sim = Self {
            params,
            healthy,
            healthy_dynamics,
            changed,
            sensors,
            actuators,
            cache: None,
        };
        if !matches!(
            sim.params.excitation,
            Excitation::WhiteNoise | Excitation::LowPass { .. }
        ) {
            let commands = sim.deterministic_commands();
            let (healthy, faulty) = sim.responses(&commands);
            sim.cache = Some((commands, healthy, faulty));
        }
        Ok(sim)
    }

    /// The settings in force.
    pub fn params(&self) -> &SimulationParams {
        &self.params
    }

    /// The discretised healthy model (dense form).
    pub fn healthy_model(&self) -> &DiscreteStateSpace {
        &self.healthy
    }

    fn deterministic_commands(&self) -> Mat<f64> {
        let (samples, r) = (self.params.samples, self.actuators.len());
        match &self.params.excitation {
            Excitation::Impulse { actuator } => Mat::from_fn(samples, r, |k, j| {
                if k == 0 && actuator.is_none_or(|a| a == j) {
                    1.0
                } else {
                    0.0
                }
            }),
            Excitation::Supplied(u) => u.clone(),
            Excitation::WhiteNoise | Excitation::LowPass { .. } => Mat::zeros(samples, r),
        }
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
        let (commands, healthy, mut outputs) = match &self.cache {
            Some((c, h, f)) => (c.clone(), h.clone(), f.clone()),
            None => {
                // Drawn sample by sample so that the stream order never depends on layout.
                let mut u = Mat::<f64>::zeros(samples, r);
                for k in 0..samples {
                    for j in 0..r {
                        u[(k, j)] = StandardNormal.sample(&mut rng);
                    }
                }
                if let Excitation::LowPass { cutoff_hz, order } = p.excitation {
                    let filter = Butterworth::low_pass(cutoff_hz, order, p.dt);
                    for j in 0..r {
                        let column: Vec<f64> = u.col(j).iter().copied().collect();
                        for (k, v) in filter.apply(&column).into_iter().enumerate() {
                            u[(k, j)] = v;
                        }
                    }
                }
                let (h, f) = self.responses(&u);
                (u, h, f)
            }
        };
        for i in 0..m {
            if !self.sensors[i].is_empty() {
                for k in 0..samples {
                    outputs[(k, i)] *= factor(&self.sensors, i, k);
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

/// A digital Butterworth low-pass filter: a cascade of second-order sections (bilinear
/// transform with prewarped cutoff, the "audio EQ cookbook" low-pass biquad with the Butterworth
/// quality factors 1 / (2 cos((2k+1) pi / (2N)))).
#[derive(Debug, Clone)]
pub struct Butterworth {
    /// Each section's (b0, b1, b2, a1, a2), normalised by a0.
    sections: Vec<[f64; 5]>,
}

impl Butterworth {
    /// Order `order` (even) with cutoff `cutoff_hz` at sample interval `dt`.
    pub fn low_pass(cutoff_hz: f64, order: usize, dt: f64) -> Self {
        let w0 = 2.0 * std::f64::consts::PI * cutoff_hz * dt;
        let (sin, cos) = w0.sin_cos();
        let sections = (0..order / 2)
            .map(|k| {
                let q = 1.0
                    / (2.0
                        * ((2 * k + 1) as f64 * std::f64::consts::PI / (2 * order) as f64).cos());
                let alpha = sin / (2.0 * q);
                let a0 = 1.0 + alpha;
                [
                    (1.0 - cos) / 2.0 / a0,
                    (1.0 - cos) / a0,
                    (1.0 - cos) / 2.0 / a0,
                    -2.0 * cos / a0,
                    (1.0 - alpha) / a0,
                ]
            })
            .collect();
        Self { sections }
    }

    /// Filters a signal from rest.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        for &[b0, b1, b2, a1, a2] in &self.sections {
            let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
            for v in y.iter_mut() {
                let x0 = *v;
                let out = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, out);
                *v = out;
            }
        }
        y
    }

    /// The magnitude of the frequency response at `f_hz` (sample interval `dt`).
    pub fn gain(&self, f_hz: f64, dt: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f_hz * dt;
        let z1 = (w.cos(), -w.sin());
        let z2 = ((2.0 * w).cos(), -(2.0 * w).sin());
        self.sections.iter().fold(1.0, |g, &[b0, b1, b2, a1, a2]| {
            let num = (b0 + b1 * z1.0 + b2 * z2.0, b1 * z1.1 + b2 * z2.1);
            let den = (1.0 + a1 * z1.0 + a2 * z2.0, a1 * z1.1 + a2 * z2.1);
            g * (num.0.hypot(num.1) / den.0.hypot(den.1))
        })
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
