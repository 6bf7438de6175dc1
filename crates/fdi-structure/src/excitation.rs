//! The commanded input of a simulated test: random, swept-sine, impulse or supplied.
//!
//! # Random streams
//!
//! Test `k` draws from stream `k` of a ChaCha8 generator seeded with the user's seed, in this
//! order:
//!
//! 1. the command: for `white` and `lowpass`, one standard normal per sample and actuator,
//!    sample by sample (actuators inner); for `sweep`, one uniform start phase in [0, 2 pi) per
//!    actuator, in actuator order; nothing for `impulse` and supplied commands;
//! 2. measurement noise on the outputs, sample by sample (sensors inner), when the noise level
//!    is positive;
//! 3. measurement noise on the recorded inputs, sample by sample (actuators inner), when the
//!    input noise level is positive ([`crate::Simulator::with_input_noise`]).
//!
//! Each stage only appends draws, so adding one never changes the draws of the stages before.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use faer::Mat;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

use crate::error::{Result, StructureError};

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
    /// Opposite linear sine sweeps of amplitude sqrt(2) (unit RMS) over the whole test:
    /// actuators 1, 3, 5, ... (1-based) sweep from `f0_hz` up to `f1_hz`, actuators 2, 4, ...
    /// down from `f1_hz` to `f0_hz`, so that two shakers are at the same frequency only for an
    /// instant. Each test starts every actuator at its own random phase.
    Sweep {
        /// Lower frequency (Hz), positive.
        f0_hz: f64,
        /// Upper frequency (Hz), above `f0_hz` and below the Nyquist frequency.
        f1_hz: f64,
    },
    /// A unit pulse at sample 0: on every actuator (`None`) or on one (0-based).
    Impulse {
        /// The single pulsed actuator, or all of them.
        actuator: Option<usize>,
    },
    /// A command record supplied by the caller (samples x actuators), used for every test.
    Supplied(Mat<f64>),
}

impl fmt::Display for Excitation {
    /// The text form that [`FromStr`] reads back: `white`, `lowpass:F:N`, `sweep:F0-F1`,
    /// `impulse` or `impulse:J` (1-based; for actuator `usize::MAX` a J too large to read
    /// back). A supplied command prints as `supplied`, which does not parse: the text cannot
    /// hold the record.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Excitation::WhiteNoise => f.write_str("white"),
            Excitation::LowPass { cutoff_hz, order } => write!(f, "lowpass:{cutoff_hz}:{order}"),
            Excitation::Sweep { f0_hz, f1_hz } => write!(f, "sweep:{f0_hz}-{f1_hz}"),
            Excitation::Impulse { actuator: None } => f.write_str("impulse"),
            // Widened so that the last usize still prints its 1-based number.
            Excitation::Impulse { actuator: Some(j) } => write!(f, "impulse:{}", *j as u128 + 1),
            Excitation::Supplied(_) => f.write_str("supplied"),
        }
    }
}

/// The forms of a low-pass excitation, for the error of one that does not read.
const LOW_PASS_FORMS: &str = "lowpass:CUTOFF_HZ or lowpass:CUTOFF_HZ:ORDER";

/// The form of a sweep, for the error of one that does not read.
const SWEEP_FORM: &str = "sweep:F0-F1 (frequencies in Hz, e.g. sweep:0.5-20)";

impl FromStr for Excitation {
    type Err = StructureError;

    /// `white`, `lowpass:F` or `lowpass:F:N` (band-limited noise, cutoff F Hz, order N, default
    /// 4), `sweep:F0-F1` (opposite linear sweeps between F0 and F1 Hz), `impulse` (all
    /// actuators) or `impulse:J` (actuator J, 1-based).
    fn from_str(s: &str) -> Result<Self> {
        let malformed = |expected| StructureError::MalformedExcitation {
            text: s.to_string(),
            expected,
        };
        if let Some(rest) = s.trim().strip_prefix("lowpass:") {
            let bad = || malformed(LOW_PASS_FORMS);
            let (cutoff, order) = match rest.split_once(':') {
                Some((c, o)) => (c, o.trim().parse::<usize>().map_err(|_| bad())?),
                None => (rest, 4),
            };
            let cutoff_hz: f64 = cutoff.trim().parse().map_err(|_| bad())?;
            return Ok(Excitation::LowPass { cutoff_hz, order });
        }
        if let Some(rest) = s.trim().strip_prefix("sweep:") {
            return parse_sweep(rest).ok_or_else(|| malformed(SWEEP_FORM));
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
                _ => Err(StructureError::UnknownExcitation {
                    text: other.to_string(),
                }),
            },
        }
    }
}

/// `F0-F1`: the first '-' after which both sides are numbers, so that `1e-1-5` reads 0.1 to 5.
fn parse_sweep(text: &str) -> Option<Excitation> {
    text.match_indices('-').find_map(|(at, _)| {
        let f0_hz = text[..at].trim().parse::<f64>().ok()?;
        let f1_hz = text[at + 1..].trim().parse::<f64>().ok()?;
        Some(Excitation::Sweep { f0_hz, f1_hz })
    })
}

impl Excitation {
    /// Checks the excitation against the sample interval, the record length and the number of
    /// actuators `r`.
    pub(crate) fn check(&self, dt: f64, samples: usize, r: usize) -> Result<()> {
        let nyquist_hz = 0.5 / dt;
        match *self {
            Excitation::Impulse { actuator: Some(j) } if j >= r => {
                Err(StructureError::IndexOutOfRange {
                    what: "actuator",
                    index: j + 1,
                    count: r,
                })
            }
            Excitation::LowPass { cutoff_hz, order } => {
                if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < nyquist_hz) {
                    return Err(StructureError::LowPassCutoff {
                        cutoff_hz,
                        nyquist_hz,
                    });
                }
                if !(2..=16).contains(&order) || order % 2 == 1 {
                    return Err(StructureError::LowPassOrder { order });
                }
                Ok(())
            }
            Excitation::Sweep { f0_hz, f1_hz } => {
                if !(f0_hz.is_finite() && f1_hz.is_finite())
                    || f0_hz <= 0.0
                    || f1_hz <= f0_hz
                    || f1_hz >= nyquist_hz
                {
                    return Err(StructureError::SweepBand {
                        f0_hz,
                        f1_hz,
                        nyquist_hz,
                    });
                }
                Ok(())
            }
            Excitation::Supplied(ref u) => {
                if u.nrows() != samples || u.ncols() != r {
                    return Err(StructureError::SuppliedShape {
                        rows: u.nrows(),
                        cols: u.ncols(),
                        samples,
                        actuators: r,
                    });
                }
                if !u.is_all_finite() {
                    return Err(StructureError::SuppliedNonFinite);
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// True if every test gets the same command, so that its response is computed once.
    pub(crate) fn is_deterministic(&self) -> bool {
        matches!(self, Excitation::Impulse { .. } | Excitation::Supplied(_))
    }

    /// The command of a test (samples x r), its random draws taken from `rng`, the test's own
    /// stream (see the module documentation for the order).
    pub(crate) fn command(
        &self,
        rng: &mut ChaCha8Rng,
        samples: usize,
        r: usize,
        dt: f64,
    ) -> Mat<f64> {
        match self {
            Excitation::WhiteNoise | Excitation::LowPass { .. } => {
                // Drawn sample by sample so that the stream order never depends on layout.
                let mut u = Mat::<f64>::zeros(samples, r);
                for k in 0..samples {
                    for j in 0..r {
                        u[(k, j)] = StandardNormal.sample(rng);
                    }
                }
                if let Excitation::LowPass { cutoff_hz, order } = *self {
                    let filter = Butterworth::low_pass(cutoff_hz, order, dt);
                    for j in 0..r {
                        let column: Vec<f64> = u.col(j).iter().copied().collect();
                        for (k, v) in filter.apply(&column).into_iter().enumerate() {
                            u[(k, j)] = v;
                        }
                    }
                }
                u
            }
            Excitation::Sweep { f0_hz, f1_hz } => {
                let phases: Vec<f64> = (0..r)
                    .map(|_| {
                        let x: f64 = StandardUniform.sample(rng);
                        2.0 * PI * x
                    })
                    .collect();
                sweep(*f0_hz, *f1_hz, &phases, samples, dt)
            }
            Excitation::Impulse { actuator } => Mat::from_fn(samples, r, |k, j| {
                if k == 0 && actuator.is_none_or(|a| a == j) {
                    1.0
                } else {
                    0.0
                }
            }),
            Excitation::Supplied(u) => u.clone(),
        }
    }
}

/// Opposite linear sweeps of amplitude sqrt(2), one column per start phase (rad).
///
/// Column j (0-based) is sqrt(2) sin(phi_j + 2 pi (fa t + (fb - fa) t^2 / (2 T))) at t = k dt,
/// T = (samples - 1) dt, so that its instantaneous frequency fa + (fb - fa) t / T runs from fa
/// at the first sample to fb at the last: (fa, fb) = (f0, f1) for even j, (f1, f0) for odd j.
/// With more than two actuators, pair p = j / 2 of them starts p / ceil(r / 2) of the way
/// through its sweep and wraps round to the start when it reaches the end (the phase stays
/// continuous), so that no two actuators sweep through the same frequency at the same time:
/// two identical sweeps differ only by a phase, which is a lagged copy of one another, and no
/// identification could tell their effects apart.
pub fn sweep(f0_hz: f64, f1_hz: f64, phases: &[f64], samples: usize, dt: f64) -> Mat<f64> {
    let span = (samples.saturating_sub(1).max(1)) as f64 * dt;
    let pairs = phases.len().div_ceil(2).max(1);
    Mat::from_fn(samples, phases.len(), |k, j| {
        let (fa, fb) = if j % 2 == 0 {
            (f0_hz, f1_hz)
        } else {
            (f1_hz, f0_hz)
        };
        let start = (j / 2) as f64 / pairs as f64;
        // Phase accumulated from u0 to u (fractions of the sweep), per unit of 2 pi T.
        let swept = |u0: f64, u: f64| fa * (u - u0) + (fb - fa) * (u * u - u0 * u0) / 2.0;
        let u = k as f64 * dt / span + start;
        let turns = if u < 1.0 {
            swept(start, u)
        } else {
            swept(start, 1.0) + swept(0.0, u - 1.0)
        };
        let phase = phases[j] + 2.0 * PI * span * turns;
        std::f64::consts::SQRT_2 * phase.sin()
    })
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
