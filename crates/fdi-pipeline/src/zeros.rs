//! Every output's zero: the record's mean and its linear drift over the record, each in units of
//! the channel's dynamic RMS, against the healthy tests'.
//!
//! OKID's regression on past inputs and outputs absorbs a constant or slowly ramping offset in
//! its output lags, so a biased or drifting sensor leaves the Markov parameters, the
//! realizations and every coefficient as healthy (a bias of ten times a channel's RMS moves no
//! coefficient past 4 on the shear frame of `fixtures/robustness.toml`). The zero is read from
//! the record itself: per output, the least-squares line through the samples gives the mean
//! (at the record's middle) and the drift (the line's rise over the record); the spread of the
//! samples about the line is the unit. The healthy tests give each output's mean zero and its
//! test-to-test scatter.
//!
//! A zero belongs to a session rather than to a test: amplifiers are re-zeroed and sensors
//! remounted between sessions, while the tests of one session share them. So the current set's
//! mean zero is compared with the spread of single healthy tests, in units of
//! sqrt(v_h (1 + 1 / N_h)), not with the standard error of a mean: a set of five tests is one
//! session's zero, not five independent ones. A mean-against-mean test would also let the
//! false-alarm calibration see too little of the zero's tail: with it, thresholds calibrated to
//! 5 % alarmed on 10 % of fresh healthy sets of the shear frame.

use faer::MatRef;
use serde::{Deserialize, Serialize};

use crate::gains::mean_sd;

/// The zero of one output of one test: [mean, drift over the record], in dynamic RMS.
pub type Zero = [f64; 2];

/// A zero's test-to-test standard deviation is taken as at least this (1 % of the channel's
/// RMS): identical or noise-free healthy records would otherwise make any change infinite.
pub const ZERO_SCATTER_FLOOR: f64 = 0.01;

/// The zero of every output of a record sampled at `dt`: a channel with no spread about its
/// line (constant, or a pure ramp) has zero 0, which leaves it to the gain test.
pub(crate) fn zeros_of(outputs: MatRef<'_, f64>, dt: f64) -> Vec<Zero> {
    let n = outputs.nrows();
    let duration = n as f64 * dt;
    // Times centred on the record's middle, in samples, so the intercept is the mean.
    let centre = (n as f64 - 1.0) / 2.0;
    let tt: f64 = (0..n).map(|k| (k as f64 - centre).powi(2)).sum();
    (0..outputs.ncols())
        .map(|i| {
            let y = outputs.col(i);
            let mean = y.iter().sum::<f64>() / n.max(1) as f64;
            let slope = if tt > 0.0 {
                y.iter()
                    .enumerate()
                    .map(|(k, v)| (k as f64 - centre) * v)
                    .sum::<f64>()
                    / tt
            } else {
                0.0
            };
            let spread = (y
                .iter()
                .enumerate()
                .map(|(k, v)| (v - mean - slope * (k as f64 - centre)).powi(2))
                .sum::<f64>()
                / n.max(1) as f64)
                .sqrt();
            if spread > 0.0 && spread.is_finite() {
                [mean / spread, slope / dt * duration / spread]
            } else {
                [0.0, 0.0]
            }
        })
        .collect()
}

/// The healthy zeros: per output, the mean and standard deviation of its mean and its drift.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZeroBaseline {
    /// Per output, the healthy tests' mean [mean, drift].
    pub mean: Vec<Zero>,
    /// Per output, their test-to-test standard deviation.
    pub sd: Vec<Zero>,
    /// Healthy tests.
    pub tests: usize,
}

impl ZeroBaseline {
    /// The statistics of the healthy tests' zeros (one list of outputs per test).
    pub(crate) fn fit<Z: AsRef<[Zero]>>(healthy: &[Z]) -> Self {
        let outputs = healthy.first().map_or(0, |z| z.as_ref().len());
        let stats = |i: usize, c: usize| mean_sd(healthy.iter().map(|z| z.as_ref()[i][c]));
        let (mean, sd) = (0..outputs)
            .map(|i| {
                let (m0, s0) = stats(i, 0);
                let (m1, s1) = stats(i, 1);
                ([m0, m1], [s0, s1])
            })
            .unzip();
        Self {
            mean,
            sd,
            tests: healthy.len(),
        }
    }

    /// Per output, how far the current tests' mean zero lies from the healthy one, in units of
    /// one healthy test's scatter (and the healthy mean's): the mean's or the drift's deviation,
    /// whichever is larger in size (with its sign).
    pub(crate) fn compare<Z: AsRef<[Zero]>>(&self, current: &[Z]) -> Vec<f64> {
        let nh = self.tests.max(1) as f64;
        (0..self.mean.len())
            .map(|i| {
                let deviation = |c: usize| {
                    let (cm, _) = mean_sd(current.iter().map(|z| z.as_ref()[i][c]));
                    let healthy = self.sd[i][c].max(ZERO_SCATTER_FLOOR).powi(2);
                    (cm - self.mean[i][c]) / (healthy * (1.0 + 1.0 / nh)).sqrt()
                };
                let (bias, drift) = (deviation(0), deviation(1));
                if drift.abs() > bias.abs() {
                    drift
                } else {
                    bias
                }
            })
            .collect()
    }

    /// `Err(what)` unless there are `outputs` finite zeros.
    pub(crate) fn check(&self, outputs: usize) -> std::result::Result<(), &'static str> {
        if self.mean.len() != outputs || self.sd.len() != outputs {
            return Err("the healthy zeros do not have one entry per output");
        }
        let finite = self
            .mean
            .iter()
            .chain(&self.sd)
            .flatten()
            .all(|v| v.is_finite());
        if !finite {
            return Err("a healthy zero is not finite");
        }
        Ok(())
    }
}

#[cfg(test)]
#[path = "zeros_tests.rs"]
mod tests;
