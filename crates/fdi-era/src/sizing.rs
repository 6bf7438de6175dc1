//! The Hankel matrix size from the data.
//!
//! A fixed 20 x 20 block Hankel matrix spans 41 samples. That is several periods of every mode
//! when the sampling is a few times the highest frequency, and less than one period of a slow
//! mode in a record sampled fifty times faster: ERA then places that mode where the short
//! window happens to put it (errors of several percent), and a real shift of it is lost in
//! the scatter. The size is therefore chosen from the healthy Markov parameters:
//!
//! 1. the spectrum of their mean (the Parzen lag-window estimate of |Y(f)|^2, every
//!    output-input pair scaled to unit energy and summed) shows the *resonances*: its local
//!    peaks at least 1e-3 of the highest and no higher than the top of the excited band (when
//!    the caller knows it), so that an out-of-band mode that barely shows does not set the size;
//! 2. the block rows and columns are `stride` samples apart, at most an eighth of a period of
//!    the highest mode of interest or of the band's top (ERA still finds A itself, see
//!    [`hankel_strided`](crate::hankel_strided));
//! 3. they span [`PERIODS`] periods of the slowest mode of interest, but no further than the
//!    Markov parameters stand out of the test-to-test scatter (the *decay horizon*: the last lag
//!    at which the mean's energy exceeds one test's deviation from it, smoothed), and no further
//!    than the Markov parameters available;
//! 4. the blocks are split between rows and columns so that the two dimensions of the Hankel
//!    matrix are about equal, each at least [`MIN_DIMENSION`] and four times the number of
//!    resonances plus ten, within a budget of SVD work ([`SVD_BUDGET`]).

use serde::{Deserialize, Serialize};

use faer::Mat;

use crate::era::{EraParams, OrderSelection, hankel_markov_count};
use crate::error::{EraError, Result};
use crate::markov::MarkovParameters;

/// The span covers this many periods of the slowest mode of interest.
pub const PERIODS: f64 = 3.0;
/// Block rows and columns are at most this fraction of the highest mode's period apart.
const BLOCKS_PER_PERIOD: f64 = 8.0;
/// Each Hankel dimension is at least this.
pub const MIN_DIMENSION: usize = 40;
/// rows x columns x min(rows, columns) of the Hankel matrix, the order of its SVD's work, stays
/// below this (a 250 x 250 matrix; about 10 ms per test on one core).
pub const SVD_BUDGET: f64 = 1.6e7;
/// The preliminary ERA starts from this many blocks (the classical 20 x 20).
const FIRST_BLOCKS: usize = 40;

/// Block rows, block columns and the samples between consecutive blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct HankelSize {
    /// Block rows.
    pub alpha: usize,
    /// Block columns.
    pub beta: usize,
    /// Samples between consecutive block rows and columns.
    pub stride: usize,
}

impl HankelSize {
    /// Markov parameters Y0.. the Hankel pair reads.
    pub fn markov_count(&self) -> usize {
        hankel_markov_count(self.alpha, self.beta, self.stride)
    }

    /// Samples the Hankel pair spans.
    pub fn span(&self) -> usize {
        self.markov_count() - 1
    }

    /// ERA settings of this size with the given order selection.
    pub fn era(&self, order: OrderSelection) -> EraParams {
        EraParams {
            alpha: Some(self.alpha),
            beta: Some(self.beta),
            stride: self.stride,
            order,
        }
    }
}

/// What bounded the span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpanLimit {
    /// [`PERIODS`] periods of the slowest mode of interest.
    Periods,
    /// The decay horizon: beyond it the Markov parameters are scatter.
    Decay,
    /// The Markov parameters available.
    Available,
    /// The SVD budget.
    Budget,
    /// The minimum dimensions alone (the span asked for less).
    Minimum,
    /// No mode of interest was found: the classical 20 x 20 size.
    NoModes,
}

/// The size chosen and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HankelChoice {
    /// The size.
    pub size: HankelSize,
    /// Slowest mode of interest (Hz).
    pub slowest_hz: Option<f64>,
    /// Highest mode of interest (Hz).
    pub highest_hz: Option<f64>,
    /// Decay horizon (samples), when several tests give a scatter to measure it against.
    pub decay_samples: Option<usize>,
    /// What bounded the span.
    pub limit: SpanLimit,
}

impl HankelChoice {
    /// One line for reports.
    pub fn describe(&self, dt: f64) -> String {
        let s = self.size;
        let span = s.span() as f64 * dt;
        let why = match (self.limit, self.slowest_hz) {
            (SpanLimit::NoModes, _) => "no mode of interest found: the classical size".to_string(),
            (limit, Some(f)) => {
                let periods = span * f;
                let bound = match limit {
                    SpanLimit::Periods => "as aimed",
                    SpanLimit::Decay => "cut at the decay horizon",
                    SpanLimit::Available => "cut at the Markov parameters available",
                    SpanLimit::Budget => "cut to the SVD budget",
                    SpanLimit::Minimum | SpanLimit::NoModes => "the minimum size",
                };
                format!("{periods:.1} periods of the slowest mode ({f:.4} Hz), {bound}")
            }
            (_, None) => "the minimum size".to_string(),
        };
        format!(
            "{} x {} block Hankel, stride {}, span {:.4} s ({why})",
            s.alpha, s.beta, s.stride, span
        )
    }
}

/// How many Markov parameters to estimate before the size is known: a third of the record,
/// within the longest span the SVD budget can afford for `outputs` and `inputs`.
pub fn sizing_markov_count(samples: usize, outputs: usize, inputs: usize) -> usize {
    let split = balanced(100_000, outputs, inputs, MIN_DIMENSION);
    // The budget bounds the blocks; a stride could stretch them, up to 16 samples each.
    let blocks = split.map_or(FIRST_BLOCKS, |(a, b)| a + b);
    let affordable = hankel_markov_count(blocks, 0, 16);
    (samples / 3).clamp(FIRST_BLOCKS + 3, affordable.max(FIRST_BLOCKS + 3))
}

/// Chooses the Hankel size from the Markov parameters of the healthy tests (one or more, all
/// of the same length and shape); `band_top_hz`, when known, is the top of the excited band
/// (see [`band_top`](crate::band_top)).
pub fn choose_hankel(
    markovs: &[MarkovParameters],
    band_top_hz: Option<f64>,
) -> Result<HankelChoice> {
    let mean = match markovs {
        [] => {
            return Err(EraError::Empty {
                what: "Markov parameters to size a Hankel matrix",
            });
        }
        [one] => one.clone(),
        many => MarkovParameters::average(many)?,
    };
    let (m, r, dt) = (mean.n_outputs(), mean.n_inputs(), mean.dt());
    let available = mean.len() - 1;
    let decay = (markovs.len() >= 2).then(|| decay_horizon(markovs, &mean));
    let usable = decay.map_or(available, |d| d.min(available));
    let top = band_top_hz.filter(|f| f.is_finite() && *f > 0.0);
    let peaks: Vec<f64> = resonances(&mean)
        .into_iter()
        .filter(|f| top.is_none_or(|t| *f <= t))
        .collect();
    match (peaks.first(), peaks.last()) {
        (Some(&slow), Some(&fast)) => {
            let fast = top.map_or(1.25 * fast, |t| (1.25 * fast).min(t));
            Ok(size_for(
                slow,
                fast,
                2 * peaks.len(),
                m,
                r,
                dt,
                usable,
                available,
                decay,
            ))
        }
        _ => {
            let first = FIRST_BLOCKS.min(available.saturating_sub(1)).max(2);
            // Only a single block over the budget leaves no split.
            let (alpha, beta) = balanced(first, m, r, 1).ok_or(EraError::HankelBudget {
                outputs: m,
                inputs: r,
            })?;
            Ok(HankelChoice {
                size: HankelSize {
                    alpha,
                    beta,
                    stride: 1,
                },
                slowest_hz: None,
                highest_hz: None,
                decay_samples: decay,
                limit: SpanLimit::NoModes,
            })
        }
    }
}

/// Peaks of the spectrum below this fraction of the highest are not resonances of interest.
const MIN_PEAK: f64 = 1e-3;
/// Frequencies at which the spectrum is evaluated, from 0 to the Nyquist frequency.
const SPECTRUM_POINTS: usize = 1024;
/// Lags of the Parzen lag-window estimate of the Markov parameters' spectrum, at most.
const SPECTRUM_LAGS: usize = 512;

/// The resonances of Markov parameters (Hz, ascending): the local peaks of their spectrum, each
/// output-input pair scaled to unit energy so that units do not weigh, that reach
/// 1e-3 of the highest (`MIN_PEAK`).
pub fn resonances(markov: &MarkovParameters) -> Vec<f64> {
    let (m, r, len) = (markov.n_outputs(), markov.n_inputs(), markov.len());
    if len < 4 {
        return Vec::new();
    }
    let pairs = m * r;
    let mut sequences = Mat::from_fn(len - 1, pairs, |k, c| markov.get(k + 1)[(c / r, c % r)]);
    for c in 0..pairs {
        let energy = sequences.col(c).squared_norm_l2();
        if energy > 0.0 {
            let scale = 1.0 / energy.sqrt();
            sequences.col_mut(c).iter_mut().for_each(|x| *x *= scale);
        }
    }
    let lags = (len - 2).min(SPECTRUM_LAGS);
    // The spectrum is linear in the autocorrelation: the pairs' sum is that of their sum.
    let columns: Vec<Vec<f64>> = (0..pairs)
        .map(|c| sequences.col(c).iter().copied().collect())
        .collect();
    let sums = crate::fft::summed_autocorrelation(columns.iter().map(|c| &c[..]), len - 1, lags);
    let total = Mat::from_fn(lags + 1, 1, |k, _| sums[k] / (len - 1) as f64);
    let nyquist = 0.5 / markov.dt();
    let power = crate::spectrum::psd_grid(&total, SPECTRUM_POINTS);
    let highest = power.iter().copied().fold(0.0f64, f64::max);
    (1..SPECTRUM_POINTS)
        .filter(|&i| {
            power[i] > power[i - 1] && power[i] >= power[i + 1] && power[i] >= MIN_PEAK * highest
        })
        .map(|i| nyquist * i as f64 / SPECTRUM_POINTS as f64)
        .collect()
}

/// The size for resonances between `slow` and `fast` Hz, `n` states expected.
#[allow(clippy::too_many_arguments)]
fn size_for(
    slow: f64,
    fast: f64,
    n: usize,
    m: usize,
    r: usize,
    dt: f64,
    usable: usize,
    available: usize,
    decay: Option<usize>,
) -> HankelChoice {
    let stride = stride_for(fast, dt);
    let aimed = (PERIODS / (slow * dt)).ceil() as usize;
    let (mut span, mut limit) = (aimed, SpanLimit::Periods);
    if span > usable {
        span = usable;
        limit = if decay.is_some_and(|d| d < available) {
            SpanLimit::Decay
        } else {
            SpanLimit::Available
        };
    }
    let dimension = MIN_DIMENSION.max(2 * n + 10);
    // (alpha + beta - 2) stride + 2 samples.
    let wanted = (span.saturating_sub(2) / stride + 2).max(2);
    let most = ((available.saturating_sub(2)) / stride + 2).max(2);
    let (alpha, beta) = match balanced(wanted, m, r, dimension) {
        Some((a, b)) if a + b > wanted => {
            limit = SpanLimit::Minimum;
            (a, b)
        }
        Some((a, b)) => {
            if a + b < wanted {
                limit = SpanLimit::Budget;
            }
            (a, b)
        }
        None => {
            limit = SpanLimit::Minimum;
            balanced(wanted, m, r, 1).unwrap_or((1, 1))
        }
    };
    // The minimum dimensions may ask for more blocks than there are Markov parameters.
    let (alpha, beta) = if alpha + beta > most {
        limit = SpanLimit::Available;
        balanced(most, m, r, 1).unwrap_or((1, 1))
    } else {
        (alpha, beta)
    };
    HankelChoice {
        size: HankelSize {
            alpha,
            beta,
            stride,
        },
        slowest_hz: Some(slow),
        highest_hz: Some(fast),
        decay_samples: decay,
        limit,
    }
}

/// Samples between blocks: an eighth of a period of `f_hz`, at least 1.
fn stride_for(f_hz: f64, dt: f64) -> usize {
    ((1.0 / (BLOCKS_PER_PERIOD * f_hz * dt)).floor() as usize).max(1)
}

/// Blocks split between rows (`m` channels each) and columns (`r` each) so that the dimensions
/// are about equal and each at least `dimension`, with at most `blocks` blocks unless the
/// minimum needs more, and within [`SVD_BUDGET`]. `None` if even the minimum exceeds it.
fn balanced(blocks: usize, m: usize, r: usize, dimension: usize) -> Option<(usize, usize)> {
    let cost = |a: usize, b: usize| {
        let (rows, cols) = ((a * m) as f64, (b * r) as f64);
        rows * cols * rows.min(cols)
    };
    let (a_min, b_min) = (dimension.div_ceil(m).max(1), dimension.div_ceil(r).max(1));
    if cost(a_min, b_min) > SVD_BUDGET {
        return None;
    }
    let split = |k: usize| {
        let k = k.max(a_min + b_min);
        let a = ((k * r) as f64 / (m + r) as f64).round() as usize;
        let a = a.clamp(a_min, k - b_min);
        (a, k - a)
    };
    let (mut lo, mut hi) = (a_min + b_min, blocks.max(a_min + b_min));
    if cost(split(hi).0, split(hi).1) <= SVD_BUDGET {
        return Some(split(hi));
    }
    // The largest block count within the budget (cost grows with the count).
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        let (a, b) = split(mid);
        if cost(a, b) <= SVD_BUDGET {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(split(lo))
}

/// The last lag (samples) at which the mean Markov parameters' energy, smoothed, exceeds the
/// smoothed scatter of a single test about the mean.
fn decay_horizon(markovs: &[MarkovParameters], mean: &MarkovParameters) -> usize {
    let len = mean.len();
    let n = markovs.len() as f64;
    let energy: Vec<f64> = (0..len).map(|k| mean.get(k).squared_norm_l2()).collect();
    let scatter: Vec<f64> = (0..len)
        .map(|k| {
            let y = mean.get(k);
            markovs
                .iter()
                .map(|t| (t.get(k) - y).squared_norm_l2())
                .sum::<f64>()
                / (n - 1.0)
        })
        .collect();
    let half = (len / 80).max(2);
    let window = |v: &[f64], k: usize| -> f64 {
        let (a, b) = (k.saturating_sub(half), (k + half + 1).min(len));
        v[a..b].iter().sum::<f64>()
    };
    (1..len)
        .rev()
        .find(|&k| window(&energy, k) > window(&scatter, k))
        .unwrap_or(1)
}
