//! Outlier statistics: Mahalanobis discordances of aligned realizations against the healthy
//! population, reduced to the six coefficients of the paper's Table 1.
//!
//! This stage follows `fdi-align` and feeds `fdi-expert`. Every aligned realization yields
//! [`Observation`]s in four groups, each group made of *slots*:
//!
//! | group | slots | variables per slot |
//! |---|---|---|
//! | A | each row of A (n) | n |
//! | B | each column of B (r) | n |
//! | C | each row of C (m) | n |
//! | frequencies | each oscillatory mode of the reference | 1 (damped frequency, Hz) |
//!
//! For every slot the healthy realizations give a mean and a covariance estimate; the
//! discordance of a realization in that slot is its squared Mahalanobis distance from the
//! healthy mean, D = (x - mean)' S^-1 (x - mean) (Eq. 3), evaluated through the Cholesky factor
//! of S, never an explicit inverse. [`Baseline::fit`] estimates the slots and scores the healthy
//! realizations; [`Baseline::compare`] scores current ones and forms the coefficients.
//!
//! Frequencies need their modes matched first: each realization's modes are paired with the
//! reference's by frequency and shape ([`fdi_era::ModeMatching`]), so that a spurious or missing
//! mode is recorded as missing rather than compared with the wrong reference mode.
//!
//! Two options keep the statistics honest when the healthy set is small (see `docs/statistics.md`):
//! the Ledoit-Wolf shrinkage covariance ([`CovarianceEstimator::LedoitWolf`]) and leave-one-out
//! healthy discordances ([`HealthyScoring::LeaveOneOut`]). [`StatsParams::paper`] is the
//! published estimator, [`StatsParams::robust`] the two options together.
//!
//! # Example
//!
//! ```
//! use faer::Mat;
//! use fdi_outlier::{Baseline, Observation, StatsParams};
//!
//! // Scalar "realizations" whose A, B, C entries scatter around 0.9, 1 and 2.
//! let obs = |k: usize, shift: f64| {
//!     let e = ((k * 7919) % 101) as f64 / 101.0 - 0.5;
//!     let one = |v: f64| Mat::from_fn(1, 1, |_, _| v);
//!     Observation::new(one(0.9 + 0.01 * e + shift), one(1.0 - 0.02 * e), one(2.0 + 0.01 * e * e), vec![], 1.0)
//! };
//! let healthy: Vec<Observation> = (0..50).map(|k| obs(k, 0.0)).collect();
//! let baseline = Baseline::fit(&healthy, &StatsParams::robust())?;
//! let same = baseline.compare(&(50..100).map(|k| obs(k, 0.0)).collect::<Vec<_>>())?;
//! let moved = baseline.compare(&(50..100).map(|k| obs(k, 0.05)).collect::<Vec<_>>())?;
//! assert!(same.coefficients.a_dis_chg < 2.0);
//! assert!(moved.coefficients.a_dis_chg > 100.0);
//! # Ok::<(), fdi_outlier::OutlierError>(())
//! ```

mod error;
mod fdist;
mod modes;
mod observation;
mod refit;
mod slot;

use fdi_vocab::Coefficients;
use serde::{Deserialize, Serialize};

pub use error::{OutlierError, Result};
pub use modes::{ModeComparison, ModeStatus};
pub use observation::{Discordances, Group, Observation};
pub use slot::{CovarianceEstimator, HealthyScoring, SlotModel};

/// The four observation groups, as messages name one of their slots (in the order of
/// [`Baseline::slots`]: the three [`Group`]s, then the modes).
pub const GROUPS: [&str; 4] = ["A row", "B column", "C row", "mode"];

/// Where the modes' slot models stand in [`Baseline::slots`].
pub const MODES: usize = 3;

/// The fewest healthy values a slot's mean and covariance are estimated from: with fewer,
/// a leave-one-out refit (and any spread) has a single value left.
pub const MIN_HEALTHY: usize = 3;

/// Statistics settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StatsParams {
    /// Covariance estimator of every slot.
    pub covariance: CovarianceEstimator,
    /// How healthy realizations score themselves.
    pub healthy: HealthyScoring,
    /// A mode whose current frequency variance exceeds this multiple of its healthy variance
    /// is *poorly excited* (the data no longer drive it well), not shifted, and is left out of
    /// f_chg; see also `excitation_false_alarm`.
    pub excitation_variance_ratio: f64,
    /// For small sets the variance ratio scatters widely even for a healthy mode, so the limit
    /// is raised to the (1 - this) quantile of the F distribution with the sets' degrees of
    /// freedom when that is larger.
    pub excitation_false_alarm: f64,
    /// A mode found in less than this fraction of the current realizations is *missing* and is
    /// left out of f_chg.
    pub min_present_fraction: f64,
    /// A mode to which the working inputs and sensors give less than this fraction of its
    /// healthy excitation is *unexcited* and left out of f_chg.
    pub unexcited_fraction: f64,
    /// A scattered mode is *poorly excited* only while its excitation (when known) is below
    /// this fraction of the healthy one: a fully excited mode that scatters has changed.
    pub excited_fraction: f64,
    /// Without excitation evidence, a scattered mode is *poorly excited* only while its median
    /// moved by at most this many current standard deviations: a shift moves the estimates
    /// beyond their scatter.
    pub shift_scatter: f64,
}

/// The two named sets of statistics settings, as the command line and the studies name them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StatsPreset {
    /// [`StatsParams::paper`]: sample covariances, in-sample healthy discordances.
    Paper,
    /// [`StatsParams::robust`]: Ledoit-Wolf shrinkage, leave-one-out healthy discordances.
    Robust,
}

impl StatsPreset {
    /// The settings of the preset.
    pub fn params(self) -> StatsParams {
        match self {
            StatsPreset::Paper => StatsParams::paper(),
            StatsPreset::Robust => StatsParams::robust(),
        }
    }
}

impl std::str::FromStr for StatsPreset {
    type Err = OutlierError;

    fn from_str(s: &str) -> Result<Self> {
        let presets = [StatsPreset::Paper, StatsPreset::Robust];
        fdi_vocab::text_form::named(&presets, s).ok_or_else(|| OutlierError::UnknownPreset {
            name: s.to_string(),
        })
    }
}

impl std::fmt::Display for StatsPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StatsPreset::Paper => "paper",
            StatsPreset::Robust => "robust",
        })
    }
}

impl Default for StatsParams {
    fn default() -> Self {
        Self::robust()
    }
}

impl StatsParams {
    /// The paper's estimator: sample covariances, in-sample healthy discordances.
    pub fn paper() -> Self {
        Self {
            covariance: CovarianceEstimator::Sample,
            healthy: HealthyScoring::InSample,
            excitation_variance_ratio: 4.0,
            excitation_false_alarm: 1e-3,
            min_present_fraction: 0.5,
            unexcited_fraction: 0.1,
            excited_fraction: 0.9,
            shift_scatter: 1.0,
        }
    }

    /// Ledoit-Wolf shrinkage and leave-one-out healthy discordances.
    pub fn robust() -> Self {
        Self {
            covariance: CovarianceEstimator::LedoitWolf,
            healthy: HealthyScoring::LeaveOneOut,
            ..Self::paper()
        }
    }

    /// Checks the settings.
    pub fn check(&self) -> Result<()> {
        if !(self.excitation_variance_ratio.is_finite() && self.excitation_variance_ratio > 1.0) {
            return Err(OutlierError::Setting {
                name: "excitation_variance_ratio",
                value: self.excitation_variance_ratio,
                rule: "exceed 1",
            });
        }
        if !(self.excitation_false_alarm > 0.0 && self.excitation_false_alarm < 1.0) {
            return Err(OutlierError::Setting {
                name: "excitation_false_alarm",
                value: self.excitation_false_alarm,
                rule: "lie in (0, 1)",
            });
        }
        if !(0.0 < self.unexcited_fraction
            && self.unexcited_fraction < self.excited_fraction
            && self.excited_fraction <= 1.0)
        {
            return Err(OutlierError::FractionOrder {
                unexcited: self.unexcited_fraction,
                excited: self.excited_fraction,
            });
        }
        if !(self.shift_scatter.is_finite() && self.shift_scatter > 0.0) {
            return Err(OutlierError::Setting {
                name: "shift_scatter",
                value: self.shift_scatter,
                rule: "be positive",
            });
        }
        if !(0.0..=1.0).contains(&self.min_present_fraction) {
            return Err(OutlierError::Setting {
                name: "min_present_fraction",
                value: self.min_present_fraction,
                rule: "lie in [0, 1]",
            });
        }
        Ok(())
    }
}

/// Current against healthy: the coefficients and what they were made of.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Comparison {
    /// The six coefficients (with the peaking row and the healthy n_cc).
    pub coefficients: Coefficients,
    /// C_disrow(i): mean current discordance of each row of C (Eq. 8).
    pub c_disrow: Vec<f64>,
    /// Per reference mode, the frequency comparison.
    pub modes: Vec<ModeComparison>,
    /// The current discordances, for plotting.
    pub current: Discordances,
    /// Remarks for the report (modes left out of f_chg and why).
    pub notes: Vec<String>,
}

/// Everything the healthy realizations determine.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    /// Settings used.
    pub params: StatsParams,
    /// Slot models per group (A rows, B columns, C rows, modes); `None` for an unusable mode.
    pub slots: [Vec<Option<SlotModel>>; 4],
    /// Healthy discordances.
    pub healthy: Discordances,
    /// Healthy frequencies per mode per realization (Hz).
    pub healthy_frequencies: Vec<Vec<Option<f64>>>,
    /// Healthy c_norm per realization.
    pub healthy_c_norms: Vec<f64>,
    /// Dimensions (states, inputs, outputs, modes).
    pub shape: (usize, usize, usize, usize),
}

impl Baseline {
    /// Fits the slots to the healthy observations and scores them.
    pub fn fit(healthy: &[Observation], params: &StatsParams) -> Result<Self> {
        params.check()?;
        let Some(first) = healthy.first() else {
            return Err(OutlierError::Empty {
                what: "healthy realizations",
            });
        };
        let shape = first.shape();
        check_shapes(healthy, shape)?;
        let n = healthy.len();
        let mut slots: [Vec<Option<SlotModel>>; 4] = Default::default();
        let mut disc = Discordances::default();
        for g in Group::ALL {
            let per: Vec<Vec<Vec<f64>>> = healthy.iter().map(|o| o.slots(g)).collect();
            let count = per[0].len();
            for s in 0..count {
                let samples: Vec<Vec<f64>> = per.iter().map(|o| o[s].clone()).collect();
                let (model, fitted) =
                    SlotModel::fit(&samples, params.covariance, g.slot_name(), s)?;
                let scores = fitted.healthy(&model, params.healthy);
                check_finite(&scores)?;
                disc.group_mut(g).push(scores);
                slots[g.index()].push(Some(model));
            }
        }
        let modes = shape.3;
        let healthy_frequencies: Vec<Vec<Option<f64>>> = (0..modes)
            .map(|i| healthy.iter().map(|o| o.frequencies[i]).collect())
            .collect();
        for (i, values) in healthy_frequencies.iter().enumerate() {
            let present: Vec<(usize, Vec<f64>)> = values
                .iter()
                .enumerate()
                .filter_map(|(k, v)| v.map(|f| (k, vec![f])))
                .collect();
            let samples: Vec<Vec<f64>> = present.iter().map(|(_, v)| v.clone()).collect();
            let fitted = if present.len() * 2 >= n.max(3) {
                SlotModel::fit(&samples, params.covariance, GROUPS[MODES], i)
                    .ok()
                    .filter(|(m, _)| !m.kept.is_empty())
            } else {
                None
            };
            let mut scores = vec![None; n];
            if let Some((model, fit)) = &fitted {
                for ((k, _), d) in present.iter().zip(fit.healthy(model, params.healthy)) {
                    scores[*k] = Some(d);
                }
            }
            disc.f.push(scores);
            slots[MODES].push(fitted.map(|(m, _)| m));
        }
        Ok(Self {
            params: *params,
            slots,
            healthy: disc,
            healthy_frequencies,
            healthy_c_norms: healthy.iter().map(|o| o.c_norm).collect(),
            shape,
        })
    }

    /// Discordances of further realizations against the healthy statistics.
    pub fn score(&self, observations: &[Observation]) -> Result<Discordances> {
        check_shapes(observations, self.shape)?;
        let mut disc = Discordances::default();
        for g in Group::ALL {
            let per: Vec<Vec<Vec<f64>>> = observations.iter().map(|o| o.slots(g)).collect();
            for (s, model) in self.slots[g.index()].iter().enumerate() {
                let scores: Vec<f64> = per
                    .iter()
                    .map(|o| capped(model.as_ref().map_or(0.0, |m| m.discordance(&o[s]))))
                    .collect();
                check_finite(&scores)?;
                disc.group_mut(g).push(scores);
            }
        }
        for (i, model) in self.slots[MODES].iter().enumerate() {
            disc.f.push(
                observations
                    .iter()
                    .map(|o| {
                        let m = model.as_ref()?;
                        o.frequencies[i].map(|f| capped(m.discordance(&[f])))
                    })
                    .collect(),
            );
        }
        let frequencies_finite = disc.f.iter().flatten().flatten().all(|x| x.is_finite());
        if !frequencies_finite {
            return Err(OutlierError::NonFinite("a frequency discordance"));
        }
        Ok(disc)
    }

    /// Scores the current realizations and forms the coefficients of Table 1.
    pub fn compare(&self, current: &[Observation]) -> Result<Comparison> {
        self.compare_with_excitation(current, &[])
    }

    /// [`Baseline::compare`] with, per compared mode, the fraction of its healthy excitation
    /// that the current tests still give it (`excitation[i]`, 1 = as healthy; from the gains of
    /// the inputs and sensors and the input spectra, see `fdi-pipeline`). A mode whose
    /// excitation has nearly gone is left out of f_chg whatever its estimates do, and one that
    /// is still fully excited is never called poorly excited. An empty slice means unknown.
    pub fn compare_with_excitation(
        &self,
        current: &[Observation],
        excitation: &[Option<f64>],
    ) -> Result<Comparison> {
        if current.is_empty() {
            return Err(OutlierError::Empty {
                what: "current realizations",
            });
        }
        let disc = self.score(current)?;
        let h = &self.healthy;
        let ratio = |g: Group| mean(&disc.sums(g)) / mean(&h.sums(g)).max(f64::MIN_POSITIVE);
        let c_disrow: Vec<f64> = disc.c.iter().map(|row| mean(row)).collect();
        let (c_disrow_peak, peak_row) = peak_ratio(&c_disrow);
        let mut notes = Vec::new();
        let capped_count = [&disc.a, &disc.b, &disc.c]
            .iter()
            .flat_map(|g| g.iter().flatten())
            .chain(disc.f.iter().flatten().flatten())
            .filter(|x| **x >= DISCORDANCE_CAP)
            .count();
        if capped_count > 0 {
            notes.push(format!(
                "{capped_count} current discordances exceeded {DISCORDANCE_CAP:.0e} and were \
                 capped there: those realizations are numerically unrelated to the healthy ones \
                 (a channel off by many orders of magnitude?)"
            ));
        }
        let (modes, f_chg, f_chg_median) =
            modes::compare(self, current, &disc, excitation, &mut notes);
        let n_cc_healthy = mean(&self.healthy_c_norms);
        let coefficients = Coefficients {
            a_dis_chg: ratio(Group::A),
            b_dis_chg: ratio(Group::B),
            c_dis_chg: ratio(Group::C),
            n_cc: mean(&current.iter().map(|o| o.c_norm).collect::<Vec<_>>()),
            c_disrow_peak,
            f_chg,
            c_disrow_peak_row: peak_row,
            n_cc_healthy: (n_cc_healthy > 0.0).then_some(n_cc_healthy),
            f_chg_median: Some(f_chg_median),
        };
        let all = [
            coefficients.a_dis_chg,
            coefficients.b_dis_chg,
            coefficients.c_dis_chg,
            coefficients.n_cc,
            coefficients.c_disrow_peak,
            coefficients.f_chg,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(OutlierError::NonFinite("the coefficients"));
        }
        Ok(Comparison {
            coefficients,
            c_disrow,
            modes,
            current: disc,
            notes,
        })
    }
}

fn check_shapes(obs: &[Observation], shape: (usize, usize, usize, usize)) -> Result<()> {
    for (k, o) in obs.iter().enumerate() {
        let (n, r, m, f) = o.shape();
        let consistent = o.a.ncols() == n && o.b.nrows() == n && o.c.ncols() == n;
        if (n, r, m, f) != shape || !consistent {
            return Err(OutlierError::ShapeMismatch {
                realization: k + 1,
                expected: shape,
                found: (n, r, m, f),
            });
        }
        if !(o.a.is_all_finite()
            && o.b.is_all_finite()
            && o.c.is_all_finite()
            && o.c_norm.is_finite())
        {
            return Err(OutlierError::NonFinite("an observation"));
        }
    }
    Ok(())
}

/// The largest discordance reported. Thresholds are O(10); a realization this far from the
/// healthy population is off by orders of magnitude, and capping keeps the coefficients (means
/// of sums of discordances) finite where the squared distance itself would overflow.
pub const DISCORDANCE_CAP: f64 = 1e100;

/// A discordance, with overflow (and anything beyond the cap) set to the cap; NaN stays NaN
/// so that [`check_finite`] reports it.
fn capped(d: f64) -> f64 {
    if d.is_nan() {
        d
    } else {
        d.min(DISCORDANCE_CAP)
    }
}

fn check_finite(v: &[f64]) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(OutlierError::NonFinite("a discordance"))
    }
}

pub(crate) fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

pub(crate) fn mean_present(v: &[Option<f64>]) -> Option<f64> {
    let present: Vec<f64> = v.iter().flatten().copied().collect();
    (!present.is_empty()).then(|| mean(&present))
}

pub(crate) fn mean_var(v: &[f64]) -> (Option<f64>, Option<f64>) {
    if v.is_empty() {
        return (None, None);
    }
    let m = mean(v);
    let var = (v.len() > 1)
        .then(|| v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64);
    (Some(m), var)
}

/// Largest over second-largest entry (Eqs. 9-10) and the index of the largest; 1 with a single
/// entry (one sensor cannot stand out from others).
fn peak_ratio(v: &[f64]) -> (f64, Option<usize>) {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    match order[..] {
        [] => (1.0, None),
        [only] => (1.0, Some(only)),
        [.., second, first] => {
            let ratio = if v[second] > 0.0 {
                v[first] / v[second]
            } else if v[first] > 0.0 {
                f64::MAX
            } else {
                1.0
            };
            (ratio, Some(first))
        }
    }
}
