//! The false-alarm rate of a set of thresholds, read from a baseline's draws, and the
//! thresholds calibrated to a rate (see `calibration` for how the draws are made).

use fdi_expert::{Rules, Thresholds};
use serde::{Deserialize, Serialize};

use crate::calibration::{MIN_EXPECTED_ALARMS, NullDraw, NullSample};

/// What a baseline knows of false alarms: the draws, and the calibration if one was asked.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Calibration {
    /// The false-alarm rate asked for, if any.
    pub requested: Option<f64>,
    /// The draws, one sample per pseudo-current size, smallest first; empty when there were too
    /// few healthy realizations to split (fewer than 4).
    pub samples: Vec<NullSample>,
    /// The calibrated thresholds, when a rate was asked for and the draws support it.
    pub calibrated: Option<Calibrated>,
    /// Why a rate asked for was not calibrated (the configured thresholds are kept).
    pub not_calibrated: Option<String>,
}

/// Thresholds calibrated to a false-alarm rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibrated {
    /// The thresholds, the configured ones with the failure test's limits replaced.
    pub thresholds: Thresholds,
    /// The configured thresholds they were calibrated from; a diagnosis uses the calibrated
    /// ones only while it is configured with these (other thresholds given win).
    pub configured: Thresholds,
    /// The rules whose failure test was calibrated.
    pub rules: Rules,
    /// The threshold keys calibrated.
    pub keys: Vec<String>,
    /// The size of pseudo-current set calibrated for.
    pub current: usize,
    /// Draws used.
    pub draws: usize,
    /// Draws flagged by each calibrated limit on its own (of `draws`).
    pub flagged_each: usize,
    /// The rate the calibrated thresholds give on the draws.
    pub rate: f64,
}

/// Where the thresholds of a diagnosis came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ThresholdSource {
    /// Calibrated on the baseline to a false-alarm rate.
    Calibrated,
    /// The configured ones (the paper's Table 3 unless given).
    Configured,
}

/// The false-alarm rate of a diagnosis' thresholds for its baseline and current-set size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FalseAlarm {
    /// Where the thresholds came from.
    pub thresholds: ThresholdSource,
    /// The estimated rate, `None` when the baseline has too few healthy realizations (or
    /// predates the estimate).
    pub rate: Option<f64>,
    /// Its 95 % Wilson interval over the draws (the draws overlap, so it is a lower bound on
    /// the uncertainty).
    pub interval: Option<[f64; 2]>,
    /// The rate the diagnosis is held to (the one asked for, else 0.05).
    pub level: f64,
    /// Pseudo-current realizations of the estimate (the largest size not above the current
    /// set's) and pseudo-healthy ones.
    pub pseudo_current: Option<usize>,
    /// See `pseudo_current`.
    pub pseudo_healthy: Option<usize>,
    /// Draws the estimate rests on.
    pub draws: usize,
    /// The rate is above the level (beyond its interval), or unknown.
    pub too_high: bool,
}

impl FalseAlarm {
    /// The warning a diagnosis carries when its rate is too high or unknown.
    pub fn warning(&self, healthy: usize) -> Option<String> {
        if !self.too_high {
            return None;
        }
        let advice = "record more healthy tests, cut them into more segments (--segments) or \
                      add noisy copies (--augment)";
        Some(match (self.rate, self.pseudo_current) {
            (Some(rate), Some(k)) => format!(
                "these thresholds alarm on {:.1} % of healthy data sets of {k} realizations \
                 (resampled from the {healthy} healthy ones), above the {:.1} % level: a \
                 failure diagnosed here may be a false alarm; {advice}, or calibrate the \
                 thresholds (fdi baseline --false-alarm-rate)",
                100.0 * rate,
                100.0 * self.level
            ),
            _ => format!(
                "the false-alarm rate of these thresholds is unknown: {healthy} healthy \
                 realizations are too few to estimate it (at least 4 are needed), and with so \
                 few a healthy structure is easily diagnosed as failed; {advice}"
            ),
        })
    }
}

/// The 95 % Wilson score interval of `x` successes in `n` trials.
pub fn wilson(x: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let (z, n) = (1.959_963_984_540_054, n as f64);
    let p = x as f64 / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

impl Calibration {
    /// The thresholds a diagnosis configured with `configured` and `rules` uses: the calibrated
    /// ones when they were calibrated from exactly these for these rules, else `configured`.
    pub fn thresholds_for(
        &self,
        configured: &Thresholds,
        rules: Rules,
    ) -> (Thresholds, ThresholdSource) {
        match &self.calibrated {
            Some(c) if &c.configured == configured && c.rules == rules => {
                (c.thresholds.clone(), ThresholdSource::Calibrated)
            }
            _ => (configured.clone(), ThresholdSource::Configured),
        }
    }

    /// Thresholds calibrated from these draws to rate `p` for current sets of `current`
    /// realizations (what the baseline did for the rate asked for, for another rate).
    pub fn calibrate_to(
        &self,
        rules: Rules,
        configured: &Thresholds,
        p: f64,
        current: Option<usize>,
    ) -> Result<Calibrated, String> {
        calibrate(&self.samples, current, rules, configured, p)
    }

    /// The rate of `t` under `rules` for a current set of `current` realizations, held to
    /// `level`.
    pub fn false_alarm(
        &self,
        rules: Rules,
        t: &Thresholds,
        source: ThresholdSource,
        current: usize,
        level: f64,
    ) -> FalseAlarm {
        let sample = self
            .samples
            .iter()
            .rev()
            .find(|s| s.current <= current)
            .or(self.samples.first());
        let Some(s) = sample else {
            return FalseAlarm {
                thresholds: source,
                rate: None,
                interval: None,
                level,
                pseudo_current: None,
                pseudo_healthy: None,
                draws: 0,
                too_high: true,
            };
        };
        let alarms = s.draws.iter().filter(|d| d.alarms(rules, t)).count();
        let interval = wilson(alarms, s.draws.len());
        FalseAlarm {
            thresholds: source,
            rate: Some(alarms as f64 / s.draws.len() as f64),
            interval: Some(interval),
            level,
            pseudo_current: Some(s.current),
            pseudo_healthy: Some(s.healthy),
            draws: s.draws.len(),
            too_high: interval[0] > level,
        }
    }
}

/// The statistics the failure test of `rules` reads, as (threshold key, value of a draw).
type Statistic = (&'static str, fn(&NullDraw) -> f64);

pub(crate) fn failure_statistics(rules: Rules) -> Vec<Statistic> {
    match rules {
        Rules::Paper => vec![
            ("a_dis_chg", |d| d.a_dis_chg),
            ("b_dis_chg", |d| d.b_dis_chg),
            ("c_dis_chg", |d| d.c_dis_chg),
        ],
        Rules::Improved => vec![
            ("f_chg", |d| d.f_chg_median),
            ("gain_deviation", |d| d.gain_deviation),
            ("misfit_chg", |d| d.misfit_chg),
        ],
    }
}

/// Calibrates the failure test of `rules` to rate `p` on the sample of `current` realizations
/// (the largest sample when that size has none). Every statistic
/// the test reads gets the limit that its own J largest draws exceed, with one J for all, the
/// largest at which the draws exceeding any limit are at most a fraction `p`: the statistics
/// share the rate in proportion to how often they alarm together. Each limit lies halfway
/// between the J-th and (J+1)-th largest value. `Err(why)` when the draws cannot support `p`.
pub(crate) fn calibrate(
    samples: &[NullSample],
    current: Option<usize>,
    rules: Rules,
    configured: &Thresholds,
    p: f64,
) -> Result<Calibrated, String> {
    let sizes: Vec<usize> = samples.iter().map(|s| s.current).collect();
    let size = crate::calibration::calibration_size(&sizes, current);
    let Some(sample) = samples.iter().find(|s| Some(s.current) == size) else {
        return Err("fewer than 4 healthy realizations: none can be set aside".into());
    };
    let (n, draws) = (sample.current + sample.healthy, sample.draws.len());
    let needed = MIN_EXPECTED_ALARMS / p;
    if sample.distinct < needed || (draws as f64) < needed {
        return Err(format!(
            "{n} healthy realizations give {} distinct sets of {} to resample ({draws} \
             drawn), and a rate of {p} needs at least {needed:.0}",
            fdi_vocab::Number(sample.distinct),
            sample.current
        ));
    }
    let statistics = failure_statistics(rules);
    // Each statistic's draws, ranked from the largest.
    let ranked: Vec<Vec<usize>> = statistics
        .iter()
        .map(|(_, value)| {
            let mut order: Vec<usize> = (0..draws).collect();
            order.sort_by(|&a, &b| value(&sample.draws[b]).total_cmp(&value(&sample.draws[a])));
            order
        })
        .collect();
    // The limits at rank j: halfway between each statistic's j-th and (j+1)-th largest draw;
    // a statistic with no positive value there (zero on most draws: no compared mode) keeps its
    // configured limit.
    let limits_at = |j: usize| -> Thresholds {
        let mut t = configured.clone();
        for ((key, value), order) in statistics.iter().zip(&ranked) {
            let limit = 0.5 * (value(&sample.draws[order[j - 1]]) + value(&sample.draws[order[j]]));
            if limit > 0.0 && limit.is_finite() {
                t.set(key, limit);
            }
        }
        t
    };
    let alarms = |t: &Thresholds| sample.draws.iter().filter(|d| d.alarms(rules, t)).count();
    let allowed = (p * draws as f64).floor() as usize;
    // The largest rank whose limits alarm on at most `allowed` draws: each step lowers every
    // limit, so the count only grows, and with at least 10 / P draws rank 1 alarms on at most
    // one draw per statistic.
    let mut j = 1;
    while j + 1 < draws && alarms(&limits_at(j + 1)) <= allowed {
        j += 1;
    }
    let thresholds = limits_at(j);
    let keys: Vec<String> = statistics
        .iter()
        .filter(|(key, _)| thresholds.get(key) != configured.get(key))
        .map(|(key, _)| (*key).to_string())
        .collect();
    let rate = sample.rate(rules, &thresholds);
    Ok(Calibrated {
        thresholds,
        configured: configured.clone(),
        rules,
        keys,
        current: sample.current,
        draws,
        flagged_each: j,
        rate,
    })
}

#[cfg(test)]
#[path = "calibration_tests.rs"]
mod tests;
