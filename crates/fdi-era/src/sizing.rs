//! The Hankel matrix size from the data.
//!
//! A fixed 20 x 20 block Hankel matrix spans 41 samples. That is several periods of every mode
//! when the sampling is a few times the highest frequency, and less than one period of a slow
//! mode in a record sampled fifty times faster: ERA then places that mode where the short
//! window happens to put it (errors of several percent), and a real shift of it is lost in
//! the scatter. The size is therefore chosen from the healthy Markov parameters:
//!
//! 1. a preliminary ERA of their mean finds the *modes of interest*: oscillatory, stable,
//!    EMAC and MPC of at least 0.5, and a share of the response of at least 1e-3 of the
//!    largest (so an out-of-band mode that barely shows does not set the size);
//! 2. the block rows and columns are `stride` samples apart, at most an eighth of a period of
//!    the highest mode of interest (ERA still finds A itself, see
//!    [`hankel_strided`](crate::hankel_strided));
//! 3. they span [`PERIODS`] periods of the slowest mode of interest, but no further than the
//!    Markov parameters stand out of the test-to-test scatter (the *decay horizon*: the last lag
//!    at which the mean's energy exceeds one test's deviation from it, smoothed), and no further
//!    than the Markov parameters available;
//! 4. the blocks are split between rows and columns so that the two dimensions of the Hankel
//!    matrix are about equal, each at least [`MIN_DIMENSION`] and twice the preliminary order
//!    plus ten, within a budget of SVD work ([`SVD_BUDGET`]).
//!
//! Steps 1-4 run twice, the second time on the preliminary realization of the first size.

use serde::{Deserialize, Serialize};

use crate::era::{EraParams, OrderSelection, hankel_markov_count};
use crate::error::{EraError, Result};
use crate::markov::MarkovParameters;
use crate::modal::Mode;

/// The span covers this many periods of the slowest mode of interest.
pub const PERIODS: f64 = 3.0;
/// Block rows and columns are at most this fraction of the highest mode's period apart.
const BLOCKS_PER_PERIOD: f64 = 8.0;
/// Each Hankel dimension is at least this.
pub const MIN_DIMENSION: usize = 40;
/// rows x columns x min(rows, columns) of the Hankel matrix, the order of its SVD's work, stays
/// below this (a 250 x 250 matrix; about 10 ms per test on one core).
pub const SVD_BUDGET: f64 = 1.6e7;
/// Modes carrying less than this fraction of the largest mode's response do not set the size.
const MIN_SHARE: f64 = 1e-3;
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
/// of the same length and shape); `order` selects the preliminary realizations' order.
pub fn choose_hankel(markovs: &[MarkovParameters], order: OrderSelection) -> Result<HankelChoice> {
    let mean = match markovs {
        [] => {
            return Err(EraError::Shape(
                "no Markov parameters to size a Hankel matrix".into(),
            ));
        }
        [one] => one.clone(),
        many => MarkovParameters::average(many)?,
    };
    let (m, r, dt) = (mean.n_outputs(), mean.n_inputs(), mean.dt());
    let available = mean.len() - 1;
    let decay = (markovs.len() >= 2).then(|| decay_horizon(markovs, &mean));
    let usable = decay.map_or(available, |d| d.min(available));
    let first = FIRST_BLOCKS.min(available.saturating_sub(1)).max(2);
    let Some((alpha, beta)) = balanced(first, m, r, 1) else {
        return Err(EraError::TooShort(format!(
            "{} Markov parameters cannot fill a Hankel matrix",
            mean.len()
        )));
    };
    let mut choice = HankelChoice {
        size: HankelSize {
            alpha,
            beta,
            stride: 1,
        },
        slowest_hz: None,
        highest_hz: None,
        decay_samples: decay,
        limit: SpanLimit::NoModes,
    };
    for _ in 0..2 {
        let Some((slow, fast, n)) = modes_of_interest(&mean, choice.size, order) else {
            break;
        };
        choice = size_for(slow, fast, n, m, r, dt, usable, available, decay);
    }
    Ok(choice)
}

/// The slowest and highest mode of interest of a preliminary realization, and its order.
fn modes_of_interest(
    mean: &MarkovParameters,
    size: HankelSize,
    order: OrderSelection,
) -> Option<(f64, f64, usize)> {
    let realize = |o| size.era(o).check().ok()?.realize(mean).ok();
    let realization = realize(order).or_else(|| {
        realize(OrderSelection::LargestGap {
            even: true,
            max: None,
        })
    })?;
    let modes = realization.modes().ok()?;
    let candidates: Vec<&Mode> = modes.iter().filter(|m| m.is_consistent(0.5, 0.5)).collect();
    let largest = candidates.iter().fold(0.0f64, |a, m| a.max(m.contribution));
    let chosen: Vec<f64> = candidates
        .iter()
        .filter(|m| m.contribution >= MIN_SHARE * largest && m.frequency_hz > 0.0)
        .map(|m| m.frequency_hz)
        .collect();
    let slow = chosen.iter().copied().fold(f64::INFINITY, f64::min);
    let fast = chosen.iter().copied().fold(0.0f64, f64::max);
    (slow.is_finite() && fast > 0.0).then_some((slow, fast, realization.order()))
}

/// The size for modes of interest between `slow` and `fast` Hz and a preliminary order `n`.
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
    let stride = ((1.0 / (BLOCKS_PER_PERIOD * fast * dt)).floor() as usize).max(1);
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
