//! The frequency comparison of each reference mode: found or missing, excited or not, shifted
//! or merely scattered, and f_chg over the modes that can be compared.

use serde::{Deserialize, Serialize};

use crate::observation::{Discordances, Observation};
use crate::{Baseline, fdist, mean_present, mean_var};

/// Why a mode is or is not part of f_chg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeStatus {
    /// Compared.
    Included,
    /// Found in too few current realizations.
    Missing,
    /// Found, but scattering far more than in the healthy tests around an unmoved mean, while
    /// the excitation evidence says the data drive it less: the data no longer excite it well.
    PoorlyExcited,
    /// The inputs and sensors that still work carry almost none of its healthy excitation (it
    /// was driven or seen by a failed channel alone), so its estimates say nothing about the
    /// structure.
    Unexcited,
    /// Its healthy frequency does not vary (or is found in too few healthy realizations), so it
    /// has no discordance scale.
    Unusable,
}

impl ModeStatus {
    /// How reports name the status.
    pub fn label(self) -> &'static str {
        match self {
            ModeStatus::Included => "compared",
            ModeStatus::Missing => "missing",
            ModeStatus::PoorlyExcited => "poorly excited",
            ModeStatus::Unexcited => "unexcited",
            ModeStatus::Unusable => "no healthy scatter",
        }
    }
}

/// The frequency comparison of one reference mode.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModeComparison {
    /// Mean healthy frequency (Hz).
    pub healthy_mean_hz: f64,
    /// Healthy standard deviation (Hz).
    pub healthy_std_hz: f64,
    /// Mean current frequency (Hz), where found.
    pub current_mean_hz: Option<f64>,
    /// Current standard deviation (Hz), where found twice or more.
    pub current_std_hz: Option<f64>,
    /// Fraction of current realizations in which the mode was found.
    pub present_fraction: f64,
    /// Current variance over healthy variance.
    pub variance_ratio: Option<f64>,
    /// Mean current discordance over mean healthy discordance of this mode.
    pub discordance_ratio: Option<f64>,
    /// |current median - healthy mean| over the current standard deviation: a shift moves the
    /// estimates by more than their scatter, a loss of excitation mostly widens the scatter.
    #[serde(default)]
    pub shift_over_scatter: Option<f64>,
    /// The fraction of its healthy excitation the current tests still give it, when known.
    #[serde(default)]
    pub excitation: Option<f64>,
    /// Whether it entered f_chg.
    pub status: ModeStatus,
}

/// Every compared mode's comparison, f_chg (Eq. 11 over the included modes) and its median
/// form (the ratio of the sums of the modes' median discordances, which a few outlying
/// estimates of a mode cannot move); the reason for each mode left out goes to `notes`.
pub(crate) fn compare(
    base: &Baseline,
    current: &[Observation],
    disc: &Discordances,
    excitation: &[Option<f64>],
    notes: &mut Vec<String>,
) -> (Vec<ModeComparison>, f64, f64) {
    let modes: Vec<ModeComparison> = (0..base.shape.3)
        .map(|i| {
            let x = excitation.get(i).copied().flatten();
            comparison(base, i, current, disc, x)
        })
        .collect();
    for (i, m) in modes.iter().enumerate() {
        let what = match m.status {
            ModeStatus::Included => continue,
            ModeStatus::Missing => format!(
                "found in {:.0} % of the current realizations",
                100.0 * m.present_fraction
            ),
            ModeStatus::PoorlyExcited => format!(
                "poorly excited: current frequency variance {:.1} x healthy around a median moved \
                 by {:.2} current standard deviations",
                m.variance_ratio.unwrap_or(0.0),
                m.shift_over_scatter.unwrap_or(0.0)
            ),
            ModeStatus::Unexcited => format!(
                "the working inputs and sensors carry {:.1} % of its healthy excitation",
                100.0 * m.excitation.unwrap_or(0.0)
            ),
            ModeStatus::Unusable => "no healthy scatter to compare against".to_string(),
        };
        notes.push(format!(
            "mode {} ({:.3} Hz) left out of f_chg: {what}",
            i + 1,
            m.healthy_mean_hz
        ));
    }
    let included: Vec<usize> = (0..modes.len())
        .filter(|&i| modes[i].status == ModeStatus::Included)
        .collect();
    let ratio = |center: fn(&[Option<f64>]) -> Option<f64>| -> Option<f64> {
        let (mut cur, mut hea) = (0.0, 0.0);
        for &i in &included {
            cur += center(&disc.f[i])?;
            hea += center(&base.healthy.f[i])?;
        }
        // Without an included mode the healthy sum is 0: no ratio.
        (hea > 0.0).then(|| cur / hea)
    };
    let f_chg_median = ratio(median_present).unwrap_or(1.0);
    let f_chg = ratio(mean_present).unwrap_or_else(|| {
        // No mode can be compared: the data no longer excite (or never matched) the reference
        // modes. That is no evidence of a frequency shift.
        notes.push(
            "no mode could be compared (all missing, unexcited, poorly excited or unusable): \
             f_chg is set to 1, no evidence of a frequency shift"
                .into(),
        );
        1.0
    });
    (modes, f_chg, f_chg_median)
}

/// The median of the present values.
fn median_present(v: &[Option<f64>]) -> Option<f64> {
    let present: Vec<f64> = v.iter().flatten().copied().collect();
    median(&present)
}

/// The median, None for no values.
fn median(v: &[f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut present = v.to_vec();
    present.sort_by(f64::total_cmp);
    let n = present.len();
    Some(if n % 2 == 1 {
        present[n / 2]
    } else {
        0.5 * (present[n / 2 - 1] + present[n / 2])
    })
}

fn comparison(
    base: &Baseline,
    i: usize,
    current: &[Observation],
    disc: &Discordances,
    excitation: Option<f64>,
) -> ModeComparison {
    let params = &base.params;
    let healthy: Vec<f64> = base.healthy_frequencies[i]
        .iter()
        .flatten()
        .copied()
        .collect();
    let now: Vec<f64> = current.iter().filter_map(|o| o.frequencies[i]).collect();
    let (hm, hv) = mean_var(&healthy);
    let (cm, cv) = mean_var(&now);
    let present_fraction = now.len() as f64 / current.len() as f64;
    let variance_ratio = match (hv, cv) {
        (Some(h), Some(c)) if h > 0.0 => Some(c / h),
        _ => None,
    };
    // The median locates the current estimates: a poorly excited mode is sometimes paired
    // with a neighbour, which drags the mean (not the median) away, while a shift moves them all.
    let now_median = median(&now);
    let shift_over_scatter = match (hm, now_median, cv) {
        (Some(h), Some(c), Some(v)) if v > 0.0 => Some((c - h).abs() / v.sqrt()),
        _ => None,
    };
    let discordance_ratio = match (mean_present(&disc.f[i]), mean_present(&base.healthy.f[i])) {
        (Some(c), Some(h)) if h > 0.0 => Some(c / h),
        _ => None,
    };
    let limit = if now.len() > 1 && healthy.len() > 1 {
        let f = fdist::f_quantile(
            1.0 - params.excitation_false_alarm,
            (now.len() - 1) as f64,
            (healthy.len() - 1) as f64,
        );
        params.excitation_variance_ratio.max(f)
    } else {
        params.excitation_variance_ratio
    };
    // Scatter beyond the healthy one says the data drive the mode poorly when the excitation
    // evidence says they drive it less; without that evidence only a scatter the shift does
    // not exceed does (a real change cannot hide behind its scatter).
    let scattered = variance_ratio.is_some_and(|v| v > limit)
        && match excitation {
            Some(x) => x < params.excited_fraction,
            None => shift_over_scatter.is_none_or(|s| s <= params.shift_scatter),
        };
    let status = if base.slots[crate::MODES][i].is_none() {
        ModeStatus::Unusable
    } else if present_fraction < params.min_present_fraction || now.is_empty() {
        ModeStatus::Missing
    } else if excitation.is_some_and(|x| x < params.unexcited_fraction) {
        ModeStatus::Unexcited
    } else if scattered {
        ModeStatus::PoorlyExcited
    } else {
        ModeStatus::Included
    };
    ModeComparison {
        healthy_mean_hz: hm.unwrap_or(0.0),
        healthy_std_hz: hv.unwrap_or(0.0).sqrt(),
        current_mean_hz: cm,
        current_std_hz: cv.map(f64::sqrt),
        present_fraction,
        variance_ratio,
        discordance_ratio,
        shift_over_scatter,
        excitation,
        status,
    }
}
