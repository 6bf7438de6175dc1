//! False alarms: how often the failure test fires on healthy data, estimated by resampling the
//! healthy realizations, and thresholds calibrated to a chosen rate.
//!
//! The healthy realizations are split many times into a pseudo-current set of k and a
//! pseudo-healthy set of the others. The statistics and the gains are fitted to the
//! pseudo-healthy set, the pseudo-current set is compared with them exactly as a current data
//! set is, and the values the failure test reads are kept ([`NullDraw`]). Those draws are the
//! distribution of the failure test's inputs when nothing has changed, for a current set of k
//! realizations and a baseline of N - k: the fraction that fires for some thresholds is the
//! false-alarm rate those thresholds imply, and the thresholds that make that fraction P are
//! the calibrated ones.
//!
//! The baseline keeps the draws for several current-set sizes ([`CURRENT_SIZES`]), so that a
//! diagnosis can state the rate of the thresholds it used for a current set of its own size.
//! The pseudo-healthy set is never smaller than half the realizations: the estimate then errs
//! towards more alarms, since a smaller baseline scatters more.

use faer::Mat;
use fdi_expert::{Coefficients, Evidence, Rules, Thresholds};
use fdi_outlier::Observation;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result, SettingProblem};
use crate::gains::{GainScatter, Spectrum, mean_spectrum};

/// The name of the progress stage that draws the resampled healthy sets (timing tools single
/// it out: it is the one stage a plain identify-and-score implementation does not have).
pub const STAGE: &str = "false-alarm rate: resampled healthy sets";

/// The level above which a diagnosis warns that its thresholds alarm too often on healthy data,
/// when the baseline was not calibrated to another one.
pub const DEFAULT_FALSE_ALARM_LEVEL: f64 = 0.05;

/// A rate P is calibrated only when the distinct pseudo-current sets would give at least this
/// many alarms at P, and the draws as many: the threshold is then read between two ranked
/// draws that several distinct sets support, rather than extrapolated beyond the largest.
pub const MIN_EXPECTED_ALARMS: f64 = 10.0;

/// The current-set sizes the draws are made for (those up to half the realizations), about a
/// factor 3 apart: the failure test's statistics are normalised by the scatter of both sets,
/// so their law changes slowly with the sizes, and each size costs as much as a baseline.
pub const CURRENT_SIZES: [usize; 7] = [1, 3, 10, 30, 100, 300, 1000];

/// How the false-alarm rate is estimated and the thresholds calibrated (`[calibration]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationSettings {
    /// Calibrate the failure test's thresholds so that a healthy current set alarms with this
    /// probability (`None`: keep the configured thresholds, and only estimate their rate).
    pub false_alarm_rate: Option<f64>,
    /// The size of current set the thresholds are calibrated for (default: the largest the
    /// healthy realizations support, half of them). Draws are made for this size too.
    pub current_tests: Option<usize>,
    /// Resampled pseudo-current sets per size (more are drawn to calibrate a small rate).
    pub resamples: usize,
    /// Seed of the resampling.
    pub seed: u64,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        Self {
            false_alarm_rate: None,
            current_tests: None,
            resamples: 100,
            seed: 0,
        }
    }
}

impl CalibrationSettings {
    /// A rate in (0, 0.5] and at least 20 resamples.
    pub(crate) fn check(&self) -> Result<()> {
        if let Some(p) = self.false_alarm_rate
            && !(p > 0.0 && p <= 0.5)
        {
            return Err(PipelineError::Setting {
                key: "false_alarm_rate",
                problem: SettingProblem::Above {
                    limit: 0.5,
                    found: p,
                    why: "a false-alarm rate lies in (0, 0.5]",
                },
            });
        }
        if self.current_tests == Some(0) {
            return Err(PipelineError::Setting {
                key: "current_tests",
                problem: SettingProblem::AtLeast { min: 1, found: 0 },
            });
        }
        if self.resamples < 20 {
            return Err(PipelineError::Setting {
                key: "resamples",
                problem: SettingProblem::AtLeast {
                    min: 20,
                    found: self.resamples,
                },
            });
        }
        Ok(())
    }

    /// The level a diagnosis is held to: the rate asked for, or the default.
    pub fn level(&self) -> f64 {
        self.false_alarm_rate.unwrap_or(DEFAULT_FALSE_ALARM_LEVEL)
    }
}

/// What the failure test reads of one healthy pseudo-current set. Stored as the array
/// `[A_dis_chg, B_dis_chg, C_dis_chg, f_chg, f_chg (medians), gain deviation, misfit_chg]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 7]", into = "[f64; 7]")]
pub struct NullDraw {
    /// A_dis_chg.
    pub a_dis_chg: f64,
    /// B_dis_chg.
    pub b_dis_chg: f64,
    /// C_dis_chg.
    pub c_dis_chg: f64,
    /// f_chg.
    pub f_chg: f64,
    /// f_chg of the medians (what the improved rules test).
    pub f_chg_median: f64,
    /// The largest |gain deviation| of any output or input.
    pub gain_deviation: f64,
    /// misfit_chg.
    pub misfit_chg: f64,
}

impl From<[f64; 7]> for NullDraw {
    fn from(v: [f64; 7]) -> Self {
        Self {
            a_dis_chg: v[0],
            b_dis_chg: v[1],
            c_dis_chg: v[2],
            f_chg: v[3],
            f_chg_median: v[4],
            gain_deviation: v[5],
            misfit_chg: v[6],
        }
    }
}

impl From<NullDraw> for [f64; 7] {
    fn from(d: NullDraw) -> Self {
        [
            d.a_dis_chg,
            d.b_dis_chg,
            d.c_dis_chg,
            d.f_chg,
            d.f_chg_median,
            d.gain_deviation,
            d.misfit_chg,
        ]
    }
}

impl NullDraw {
    /// The values the failure test reads of a comparison's coefficients and evidence.
    pub fn of(c: &Coefficients, e: &Evidence) -> Self {
        let cap = fdi_outlier::DISCORDANCE_CAP;
        Self {
            a_dis_chg: c.a_dis_chg,
            b_dis_chg: c.b_dis_chg,
            c_dis_chg: c.c_dis_chg,
            f_chg: c.f_chg,
            f_chg_median: c.f_chg_median.unwrap_or(c.f_chg),
            gain_deviation: e.largest_deviation().unwrap_or(0.0).min(cap),
            misfit_chg: e.misfit_chg.unwrap_or(0.0).min(cap),
        }
    }

    /// How far the failure test of `rules` stands above its limits `t`: the largest ratio of a
    /// statistic it reads to its limit. The test fires exactly when this exceeds 1, so scaling
    /// every limit by one factor moves the operating point along a ROC curve.
    pub fn score(&self, rules: Rules, t: &Thresholds) -> f64 {
        crate::false_alarm::failure_statistics(rules)
            .iter()
            .map(|(key, value)| value(self) / t.get(key).unwrap_or(f64::INFINITY))
            .fold(0.0, f64::max)
    }

    /// Whether the failure test of `rules` fires on this draw with thresholds `t`.
    pub fn alarms(&self, rules: Rules, t: &Thresholds) -> bool {
        // Only the failure test is evaluated, and it reads nothing else: the other
        // coefficients are set where no test they enter could fire.
        let c = Coefficients {
            a_dis_chg: self.a_dis_chg,
            b_dis_chg: self.b_dis_chg,
            c_dis_chg: self.c_dis_chg,
            n_cc: 1.0,
            c_disrow_peak: 1.0,
            f_chg: self.f_chg,
            c_disrow_peak_row: None,
            n_cc_healthy: Some(1.0),
            f_chg_median: Some(self.f_chg_median),
        };
        let e = Evidence {
            output_deviations: vec![self.gain_deviation],
            misfit_chg: Some(self.misfit_chg),
            ..Evidence::inputs(1)
        };
        rules.failure_present(&c, &e, t)
    }

    /// The values finite and not negative.
    pub(crate) fn is_valid(&self) -> bool {
        <[f64; 7]>::from(*self)
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0)
    }
}

/// The draws for one size of pseudo-current set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NullSample {
    /// Realizations in each pseudo-current set (k).
    pub current: usize,
    /// Realizations in each pseudo-healthy set (N - k).
    pub healthy: usize,
    /// Distinct pseudo-current sets there are, C(N, k) (as a float: it can be astronomical).
    pub distinct: f64,
    /// One draw per pseudo-current set (all of them when there are no more than asked).
    pub draws: Vec<NullDraw>,
}

impl NullSample {
    /// The fraction of draws on which the failure test fires.
    pub fn rate(&self, rules: Rules, t: &Thresholds) -> f64 {
        let alarms = self.draws.iter().filter(|d| d.alarms(rules, t)).count();
        alarms as f64 / self.draws.len().max(1) as f64
    }
}

/// C(n, k) as a float.
pub(crate) fn binomial(n: usize, k: usize) -> f64 {
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The sizes of pseudo-current set that `n` realizations support, with `extra` among them:
/// at most half of them, and at least [`fdi_outlier::MIN_HEALTHY`] left to fit the statistics.
pub(crate) fn sizes_for(n: usize, extra: Option<usize>) -> Vec<usize> {
    let mut sizes: Vec<usize> = CURRENT_SIZES.into_iter().chain(extra).collect();
    sizes.sort_unstable();
    sizes.dedup();
    sizes.retain(|&k| k > 0 && 2 * k <= n && n - k >= fdi_outlier::MIN_HEALTHY);
    sizes
}

/// The size the thresholds are calibrated at: the one asked for when it is supported, else the
/// largest supported.
pub(crate) fn calibration_size(sizes: &[usize], asked: Option<usize>) -> Option<usize> {
    match asked {
        Some(k) if sizes.contains(&k) => Some(k),
        _ => sizes.last().copied(),
    }
}

/// The pseudo-current sets of size `k` of `n` realizations: all of them (in lexicographic
/// order) when there are at most `count`, else `count` drawn at random from the seed and size
/// alone, each sorted.
pub(crate) fn subsets(n: usize, k: usize, count: usize, seed: u64) -> Vec<Vec<usize>> {
    if binomial(n, k) <= count as f64 {
        let mut out = Vec::new();
        let mut set: Vec<usize> = (0..k).collect();
        loop {
            out.push(set.clone());
            // The rightmost index that can still advance, then everything after it reset.
            let Some(i) = (0..k).rev().find(|&i| set[i] < n - k + i) else {
                return out;
            };
            set[i] += 1;
            for j in i + 1..k {
                set[j] = set[j - 1] + 1;
            }
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(k as u64);
    (0..count)
        .map(|_| {
            // A partial Fisher-Yates shuffle: the first k of a random permutation.
            let mut order: Vec<usize> = (0..n).collect();
            for i in 0..k {
                let j = rng.random_range(i..n);
                order.swap(i, j);
            }
            let mut set = order[..k].to_vec();
            set.sort_unstable();
            set
        })
        .collect()
}

/// What the resampling needs of the healthy realizations.
pub(crate) struct HealthySet<'a> {
    /// The aligned observations, and the realization each belongs to.
    pub(crate) observations: &'a [Observation],
    pub(crate) observed: &'a [usize],
    /// Every realization's weighted transfer functions (the gain evidence).
    pub(crate) spectra: &'a [Spectrum],
    /// Every realization's output zeros.
    pub(crate) zeros: &'a [&'a [crate::zeros::Zero]],
    /// The statistics settings.
    pub(crate) statistics: &'a fdi_outlier::StatsParams,
    /// Every realization's input autocorrelation, and what turns two sets of them into each
    /// compared mode's excitation, as a diagnosis does.
    pub(crate) autocorrelations: &'a [Mat<f64>],
    pub(crate) excitation: Excitation<'a>,
}

/// The compared reference modes, their frequencies (Hz) and the interval of the Markov
/// parameters.
pub(crate) struct Excitation<'a> {
    pub(crate) modes: Vec<&'a fdi_era::Mode>,
    pub(crate) frequencies_hz: &'a [f64],
    pub(crate) step: f64,
}

impl Excitation<'_> {
    /// The input spectra of the realizations `set` at every compared mode.
    fn psd(&self, autocorrelations: &[&Mat<f64>]) -> Vec<Vec<f64>> {
        let Some(first) = autocorrelations.first() else {
            return Vec::new();
        };
        let n = autocorrelations.len() as f64;
        let mean = Mat::from_fn(first.nrows(), first.ncols(), |i, j| {
            autocorrelations.iter().map(|a| a[(i, j)]).sum::<f64>() / n
        });
        self.frequencies_hz
            .iter()
            .map(|f| crate::evidence::input_psd(&mean, self.step, *f))
            .collect()
    }
}

impl HealthySet<'_> {
    /// The draw of one pseudo-current set (sorted realization indices), or `None` when its
    /// split leaves too few aligned realizations on either side or a statistic fails.
    fn draw(&self, current: &[usize]) -> Option<NullDraw> {
        let n = self.spectra.len();
        let in_current = |k: &usize| current.binary_search(k).is_ok();
        let (mut obs_c, mut obs_h) = (Vec::new(), Vec::new());
        for (o, k) in self.observations.iter().zip(self.observed) {
            if in_current(k) {
                &mut obs_c
            } else {
                &mut obs_h
            }
            .push(o.clone());
        }
        // The statistics refuse such a split themselves; refused here before the gains and
        // zeros are fitted for nothing.
        if obs_c.is_empty() || obs_h.len() < fdi_outlier::MIN_HEALTHY {
            return None;
        }
        let (mut spec_c, mut spec_h) = (Vec::new(), Vec::new());
        let (mut auto_c, mut auto_h) = (Vec::new(), Vec::new());
        let (mut zero_c, mut zero_h) = (Vec::new(), Vec::new());
        for k in 0..n {
            let (spec, auto, zero) = if in_current(&k) {
                (&mut spec_c, &mut auto_c, &mut zero_c)
            } else {
                (&mut spec_h, &mut auto_h, &mut zero_h)
            };
            spec.push(&self.spectra[k]);
            auto.push(&self.autocorrelations[k]);
            zero.push(self.zeros[k]);
        }
        let center = mean_spectrum(&spec_h)?;
        let gains = GainScatter::fit(&spec_h, &center).compare(&center, &spec_c);
        let x = &self.excitation;
        let excitation =
            crate::evidence::mode_excitation(&x.modes, &x.psd(&auto_h), &x.psd(&auto_c), &gains);
        let stats = fdi_outlier::Baseline::fit(&obs_h, self.statistics).ok()?;
        let comparison = stats.compare_with_excitation(&obs_c, &excitation).ok()?;
        // The evidence a diagnosis would hand the rules, built by the same function.
        let offsets = crate::zeros::ZeroBaseline::fit(&zero_h).compare(&zero_c);
        let inputs = gains.input_gains.len();
        let evidence = crate::run::capped_evidence(inputs, &gains, offsets, Vec::new());
        let draw = NullDraw::of(&comparison.coefficients, &evidence);
        draw.is_valid().then_some(draw)
    }

    /// The draws for every supported size, `resamples` per size (more for the largest when a
    /// small rate is to be calibrated).
    pub(crate) fn samples(&self, settings: &CalibrationSettings) -> Vec<NullSample> {
        let n = self.spectra.len();
        let sizes = sizes_for(n, settings.current_tests);
        let last = calibration_size(&sizes, settings.current_tests);
        sizes
            .into_iter()
            .map(|k| {
                let count = match settings.false_alarm_rate {
                    Some(p) if Some(k) == last => settings
                        .resamples
                        .max((MIN_EXPECTED_ALARMS / p).ceil() as usize),
                    _ => settings.resamples,
                };
                let sets = subsets(n, k, count, settings.seed);
                let draws: Vec<Option<NullDraw>> =
                    sets.par_iter().map(|set| self.draw(set)).collect();
                NullSample {
                    current: k,
                    healthy: n - k,
                    distinct: binomial(n, k),
                    draws: draws.into_iter().flatten().collect(),
                }
            })
            .filter(|s| !s.draws.is_empty())
            .collect()
    }
}

impl crate::Pipeline {
    /// The draws of the healthy realizations and, when a rate is asked for, the calibrated
    /// thresholds.
    pub(crate) fn calibration(
        &self,
        reduced: &[crate::reduce::Reduced],
        observations: &[Observation],
        observed: &[usize],
        band: &crate::gains::Band,
        excitation: Excitation<'_>,
    ) -> crate::false_alarm::Calibration {
        let settings = &self.config.calibration;
        let markovs: Vec<&fdi_era::MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
        let autocorrelations: Vec<Mat<f64>> = reduced
            .iter()
            .map(|r| r.input_autocorrelation.clone())
            .collect();
        let spectra = band.transform_all(&markovs);
        let zeros = crate::run::zeros_of_all(reduced);
        let set = HealthySet {
            observations,
            observed,
            spectra: &spectra,
            zeros: &zeros,
            statistics: &self.config.statistics,
            autocorrelations: &autocorrelations,
            excitation,
        };
        let samples = set.samples(settings);
        let (calibrated, not_calibrated) = match settings.false_alarm_rate {
            Some(p) => match crate::false_alarm::calibrate(
                &samples,
                settings.current_tests,
                self.config.rules,
                &self.config.thresholds,
                p,
            ) {
                Ok(c) => (Some(c), None),
                Err(why) => (None, Some(why)),
            },
            None => (None, None),
        };
        crate::false_alarm::Calibration {
            requested: settings.false_alarm_rate,
            samples,
            calibrated,
            not_calibrated,
        }
    }
}

#[cfg(test)]
#[path = "resampling_tests.rs"]
mod resampling_tests;
