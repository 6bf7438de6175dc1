//! Markov parameters Y0 = D, Yk = C A^(k-1) B: the discrete impulse response of a system.

use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

use crate::error::{EraError, Result};
use crate::record::Record;
use crate::serde_mat;

/// The sequence Y0, Y1, ..., each an outputs x inputs matrix, at sample interval `dt`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MarkovParameters {
    dt: f64,
    #[serde(with = "serde_mat::vec")]
    blocks: Vec<Mat<f64>>,
}

impl MarkovParameters {
    /// Wraps blocks Y0.. after checking they are non-empty, equally shaped and finite.
    pub fn new(dt: f64, blocks: Vec<Mat<f64>>) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(EraError::Setting {
                name: "the sample interval",
                value: dt,
                rule: "be positive",
            });
        }
        let Some(first) = blocks.first() else {
            return Err(EraError::Empty {
                what: "Markov parameters given",
            });
        };
        let shape = (first.nrows(), first.ncols());
        if shape.0 == 0 || shape.1 == 0 {
            return Err(EraError::NoChannels {
                what: "a Markov parameter",
                inputs: shape.1,
                outputs: shape.0,
            });
        }
        for (k, b) in blocks.iter().enumerate() {
            if (b.nrows(), b.ncols()) != shape {
                return Err(EraError::BlockShape {
                    block: k,
                    expected: shape,
                    found: (b.nrows(), b.ncols()),
                });
            }
            if !b.is_all_finite() {
                return Err(EraError::NumericalFailure("Markov parameter estimation"));
            }
        }
        Ok(Self { dt, blocks })
    }

    /// Sample interval (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of blocks (Y0 included).
    pub fn len(&self) -> usize {
        self.blocks.len()
    }

    /// Always false: construction requires one block at least.
    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }

    /// Outputs (rows of each block).
    pub fn n_outputs(&self) -> usize {
        self.blocks[0].nrows()
    }

    /// Inputs (columns of each block).
    pub fn n_inputs(&self) -> usize {
        self.blocks[0].ncols()
    }

    /// Block Yk.
    pub fn get(&self, k: usize) -> MatRef<'_, f64> {
        self.blocks[k].as_ref()
    }

    /// All blocks.
    pub fn blocks(&self) -> &[Mat<f64>] {
        &self.blocks
    }

    /// The first `count` blocks.
    pub fn truncated(&self, count: usize) -> Result<Self> {
        if count == 0 || count > self.len() {
            return Err(EraError::CannotKeep {
                count,
                available: self.len(),
            });
        }
        Ok(Self {
            dt: self.dt,
            blocks: self.blocks[..count].to_vec(),
        })
    }

    /// The element-wise mean of several sets (e.g. a low-noise reference from healthy tests).
    pub fn average(sets: &[MarkovParameters]) -> Result<Self> {
        let Some(first) = sets.first() else {
            return Err(EraError::Empty {
                what: "Markov parameter sets to average",
            });
        };
        for (i, s) in sets.iter().enumerate() {
            if s.len() != first.len()
                || s.n_inputs() != first.n_inputs()
                || s.n_outputs() != first.n_outputs()
            {
                return Err(EraError::SetsDiffer {
                    set: i + 1,
                    blocks: s.len(),
                    shape: (s.n_outputs(), s.n_inputs()),
                    first_blocks: first.len(),
                    first_shape: (first.n_outputs(), first.n_inputs()),
                });
            }
            if !crate::same_interval(s.dt, first.dt) {
                return Err(EraError::IntervalsDiffer {
                    set: i + 1,
                    dt: s.dt,
                    first: first.dt,
                });
            }
        }
        let scale = 1.0 / sets.len() as f64;
        let blocks = (0..first.len())
            .map(|k| {
                let mut sum = Mat::<f64>::zeros(first.n_outputs(), first.n_inputs());
                for s in sets {
                    sum += &s.blocks[k];
                }
                scale * sum
            })
            .collect();
        Ok(Self {
            dt: first.dt,
            blocks,
        })
    }

    /// Frobenius norm of the stacked blocks Y1.. (D excluded: it is zero for displacement and
    /// velocity sensors and says nothing about the dynamics).
    pub fn norm(&self) -> f64 {
        self.blocks[1..]
            .iter()
            .map(|b| b.squared_norm_l2())
            .sum::<f64>()
            .sqrt()
    }

    /// Largest block difference relative to the largest block of `reference`:
    /// max_k |Yk - Rk|_F / max_k |Rk|_F over the common length.
    pub fn relative_difference(&self, reference: &MarkovParameters) -> f64 {
        let n = self.len().min(reference.len());
        let scale = reference.blocks[..n]
            .iter()
            .map(|b| b.norm_l2())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        (0..n)
            .map(|k| (&self.blocks[k] - &reference.blocks[k]).norm_l2())
            .fold(0.0, f64::max)
            / scale
    }

    /// Markov parameters from measured impulse responses: `responses[j]` is the response
    /// (samples x outputs) to a unit pulse on input j at sample 0.
    pub fn from_impulse_responses(
        dt: f64,
        responses: &[MatRef<'_, f64>],
        count: usize,
    ) -> Result<Self> {
        let Some(first) = responses.first() else {
            return Err(EraError::Empty {
                what: "impulse responses given",
            });
        };
        let m = first.ncols();
        for (j, r) in responses.iter().enumerate() {
            if r.ncols() != m {
                return Err(EraError::ResponsesDiffer {
                    response: j + 1,
                    outputs: r.ncols(),
                    first: m,
                });
            }
            if r.nrows() < count {
                return Err(EraError::ImpulseTooShort {
                    record: None,
                    input: j + 1,
                    samples: r.nrows(),
                    needed: count,
                });
            }
        }
        let blocks = (0..count)
            .map(|k| Mat::from_fn(m, responses.len(), |i, j| responses[j][(k, i)]))
            .collect();
        Self::new(dt, blocks)
    }

    /// Markov parameters from impulse-test records.
    ///
    /// Every input column of a record is either all zero or a single nonzero sample (a pulse of
    /// any amplitude). One record may pulse one input, or several inputs at *different* samples:
    /// the response after each pulse is taken until the next pulse, which assumes the earlier
    /// response has died out by then. Pulses on several inputs at the same sample cannot be
    /// separated and are an error. Inputs pulsed in several records are averaged.
    pub fn from_impulse_records(records: &[Record<'_>], count: usize) -> Result<Self> {
        let Some(first) = records.first() else {
            return Err(EraError::Empty {
                what: "impulse records given",
            });
        };
        if count == 0 {
            return Err(EraError::CountSetting {
                name: "the number of Markov parameters",
                value: count,
                rule: "be at least 1",
            });
        }
        let (r, m, dt) = (first.n_inputs(), first.n_outputs(), first.dt);
        let mut sums: Vec<Mat<f64>> = vec![Mat::zeros(m, r); count];
        let mut hits = vec![0usize; r];
        for (n, rec) in records.iter().enumerate() {
            if rec.n_inputs() != r || rec.n_outputs() != m {
                return Err(EraError::RecordsDiffer {
                    record: n + 1,
                    channels: (rec.n_inputs(), rec.n_outputs()),
                    first: (r, m),
                });
            }
            let pulses = pulses_of(rec, n)?;
            add_pulse_responses(rec, n, &pulses, &mut sums, &mut hits)?;
        }
        if let Some(j) = hits.iter().position(|&h| h == 0) {
            return Err(EraError::NeverPulsed { input: j + 1 });
        }
        for block in &mut sums {
            for (j, &h) in hits.iter().enumerate() {
                for i in 0..m {
                    block[(i, j)] /= h as f64;
                }
            }
        }
        Self::new(dt, sums)
    }
}

/// The pulses (sample, input, amplitude) of record `n` (0-based), in time order, after
/// checking that each input has one pulse at most and no two share a sample.
fn pulses_of(rec: &Record<'_>, n: usize) -> Result<Vec<(usize, usize, f64)>> {
    let mut pulses: Vec<(usize, usize, f64)> = Vec::new();
    for j in 0..rec.n_inputs() {
        let nonzero: Vec<usize> = (0..rec.samples())
            .filter(|&k| rec.inputs[(k, j)] != 0.0)
            .collect();
        match nonzero[..] {
            [] => {}
            [k] => pulses.push((k, j, rec.inputs[(k, j)])),
            _ => {
                return Err(EraError::NotImpulse {
                    record: n + 1,
                    input: j + 1,
                    nonzero: nonzero.len(),
                });
            }
        }
    }
    pulses.sort_by_key(|p| p.0);
    for w in pulses.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(EraError::SimultaneousPulses {
                record: n + 1,
                inputs: (w[0].1 + 1, w[1].1 + 1),
                sample: w[0].0,
            });
        }
    }
    Ok(pulses)
}

/// Adds the response to each pulse of record `n`, per unit amplitude, to the column of its
/// input in `sums`, and counts it in `hits`; the response runs until the next pulse.
fn add_pulse_responses(
    rec: &Record<'_>,
    n: usize,
    pulses: &[(usize, usize, f64)],
    sums: &mut [Mat<f64>],
    hits: &mut [usize],
) -> Result<()> {
    let count = sums.len();
    for (p, &(start, j, amplitude)) in pulses.iter().enumerate() {
        let end = pulses.get(p + 1).map_or(rec.samples(), |next| next.0);
        if end - start < count {
            return Err(EraError::ImpulseTooShort {
                record: Some(n + 1),
                input: j + 1,
                samples: end - start,
                needed: count,
            });
        }
        for (k, block) in sums.iter_mut().enumerate() {
            for i in 0..rec.n_outputs() {
                block[(i, j)] += rec.outputs[(start + k, i)] / amplitude;
            }
        }
        hits[j] += 1;
    }
    Ok(())
}
