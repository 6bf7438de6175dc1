//! The statistics of one observation slot (one row of A, one column of B, ...): mean,
//! covariance estimate, its Cholesky factor, and Mahalanobis discordances.

use faer::{Mat, Side};
use serde::{Deserialize, Serialize};

use crate::error::{OutlierError, Result};

/// Covariance estimator of a slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CovarianceEstimator {
    /// The sample covariance (N - 1 denominator), as in the paper. Singular once the slot has
    /// N - 1 or more variables.
    Sample,
    /// Ledoit-Wolf shrinkage of the sample covariance towards its own diagonal (the
    /// correlations shrink towards zero), with the shrinkage intensity estimated from the data.
    /// Always positive definite; costs one extra pass over the samples.
    LedoitWolf,
}

/// How the healthy realizations' own discordances are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HealthyScoring {
    /// Against the statistics they helped estimate, as in the paper: biased low (on average
    /// p (N-1) / N against about p (N-1)(N+1) / (N (N-p-2)) for a new healthy observation).
    InSample,
    /// Each against the statistics of the other N - 1, so healthy and current discordances are
    /// on the same footing: an exact rank-one downdate for the sample covariance; for
    /// Ledoit-Wolf a refit of the other N - 1 (their own mean, covariance, intensity and
    /// target), one Cholesky per realization.
    LeaveOneOut,
}

/// Fitted statistics of one slot.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlotModel {
    /// Variables that vary in the healthy set (constant ones carry no information).
    pub kept: Vec<usize>,
    /// Mean of the kept variables.
    pub mean: Vec<f64>,
    /// Lower Cholesky factor of the covariance estimate (kept variables).
    #[serde(with = "fdi_era::serde_mat")]
    pub factor: Mat<f64>,
    /// Ledoit-Wolf shrinkage intensity (0 for the sample estimator).
    pub shrinkage: f64,
    /// Healthy realizations used.
    pub count: usize,
}

/// Variances below this fraction of the largest one count as constant.
const CONSTANT: f64 = 1e-24;
/// Cholesky factors whose squared diagonal ratio falls below this are singular.
const MIN_PIVOT_RATIO: f64 = 1e-14;

impl SlotModel {
    /// Fits a slot to samples (one row per realization).
    pub fn fit(
        samples: &[Vec<f64>],
        estimator: CovarianceEstimator,
        group: &'static str,
        slot: usize,
    ) -> Result<(Self, Fitted)> {
        let n = samples.len();
        let p_all = samples.first().map_or(0, Vec::len);
        if n < 3 {
            return Err(OutlierError::TooFewRealizations {
                group,
                slot: slot + 1,
                count: n,
                needed: 3,
            });
        }
        let mean_all: Vec<f64> = (0..p_all)
            .map(|j| samples.iter().map(|s| s[j]).sum::<f64>() / n as f64)
            .collect();
        let var: Vec<f64> = (0..p_all)
            .map(|j| {
                samples
                    .iter()
                    .map(|s| (s[j] - mean_all[j]).powi(2))
                    .sum::<f64>()
                    / (n - 1) as f64
            })
            .collect();
        let largest = var.iter().fold(0.0f64, |a, b| a.max(*b));
        let kept: Vec<usize> = (0..p_all)
            .filter(|&j| var[j] > CONSTANT * largest && var[j] > 0.0)
            .collect();
        let p = kept.len();
        let mean: Vec<f64> = kept.iter().map(|&j| mean_all[j]).collect();
        // Centred samples, N x p.
        let xc = Mat::from_fn(n, p, |k, j| samples[k][kept[j]] - mean[j]);
        let scatter = xc.transpose() * &xc;
        let s = (1.0 / (n - 1) as f64) * &scatter;
        let singular = || OutlierError::SingularCovariance {
            group,
            slot: slot + 1,
            variables: p,
            realizations: n,
        };
        let (sigma, shrinkage) = match estimator {
            CovarianceEstimator::Sample => {
                // Rank at most N - 1; the leave-one-out estimate needs N - 2 > p - 1.
                if p > 0 && p + 2 > n {
                    return Err(singular());
                }
                (s.clone(), 0.0)
            }
            CovarianceEstimator::LedoitWolf => {
                let delta = ledoit_wolf_intensity(&xc, &s);
                (shrunk(&s, delta), delta)
            }
        };
        let factor = cholesky(&sigma).ok_or_else(singular)?;
        let model = Self {
            kept,
            mean,
            factor,
            shrinkage,
            count: n,
        };
        let loo = match estimator {
            _ if n <= 3 => LeaveOneOut::InSample,
            CovarianceEstimator::Sample => leave_one_out_factor(&s, n)
                .map_or(LeaveOneOut::InSample, |(f, c)| LeaveOneOut::Downdate(f, c)),
            CovarianceEstimator::LedoitWolf => LeaveOneOut::Refit,
        };
        Ok((model, Fitted { centred: xc, loo }))
    }

    /// Squared Mahalanobis distance of `x` (all variables of the slot) from the healthy mean.
    pub fn discordance(&self, x: &[f64]) -> f64 {
        let u: Vec<f64> = self
            .kept
            .iter()
            .zip(&self.mean)
            .map(|(&j, m)| x[j] - m)
            .collect();
        forward_norm_sq(&self.factor, &u)
    }
}

/// What the fit keeps only long enough to score the healthy realizations themselves.
pub struct Fitted {
    centred: Mat<f64>,
    loo: LeaveOneOut,
}

/// How [`Fitted::healthy`] scores leave-one-out.
enum LeaveOneOut {
    /// Three realizations or fewer (or a singular downdate): in-sample scores instead.
    InSample,
    /// Sample covariance: the factor of M and the scale c of the Sherman-Morrison downdate.
    Downdate(Mat<f64>, f64),
    /// Ledoit-Wolf: a refit of the other N - 1 for each realization.
    Refit,
}

impl Fitted {
    /// Discordances of the healthy realizations (in fit order).
    pub fn healthy(&self, model: &SlotModel, scoring: HealthyScoring) -> Vec<f64> {
        let n = self.centred.nrows();
        let p = self.centred.ncols();
        let row = |k: usize| -> Vec<f64> { (0..p).map(|j| self.centred[(k, j)]).collect() };
        match (scoring, &self.loo) {
            (HealthyScoring::LeaveOneOut, LeaveOneOut::Downdate(m_factor, c)) => {
                // x_k - mean_(k) = N / (N - 1) u and Sigma_(k) = M - c u u', so by
                // Sherman-Morrison D_(k) = (N / (N-1))^2 q / (1 - c q) with q = u' M^-1 u.
                let lift = (n as f64 / (n - 1) as f64).powi(2);
                (0..n)
                    .map(|k| {
                        let q = forward_norm_sq(m_factor, &row(k));
                        lift * q / (1.0 - c * q).max(1e-12)
                    })
                    .collect()
            }
            (HealthyScoring::LeaveOneOut, LeaveOneOut::Refit) => (0..n)
                .map(|k| refit_discordance(&self.centred, k))
                .collect(),
            _ => (0..n)
                .map(|k| forward_norm_sq(&model.factor, &row(k)))
                .collect(),
        }
    }
}

/// |L^-1 u|^2 for lower-triangular L.
fn forward_norm_sq(l: &Mat<f64>, u: &[f64]) -> f64 {
    let p = u.len();
    let mut z = vec![0.0; p];
    let mut total = 0.0;
    for i in 0..p {
        let mut acc = u[i];
        for j in 0..i {
            acc -= l[(i, j)] * z[j];
        }
        z[i] = acc / l[(i, i)];
        total += z[i] * z[i];
    }
    total
}

/// What the leave-one-out downdate of `n` realizations (more than three) with sample
/// covariance `s` needs: the factor of M = (N-1)/(N-2) S, and the scale c = N / ((N-1)(N-2)).
/// `None` when M is singular.
fn leave_one_out_factor(s: &Mat<f64>, n: usize) -> Option<(Mat<f64>, f64)> {
    let m = ((n - 1) as f64 / (n - 2) as f64) * s;
    cholesky(&m).map(|f| (f, n as f64 / ((n - 1) * (n - 2)) as f64))
}

/// The Ledoit-Wolf estimate (1 - delta) S + delta diag(S).
fn shrunk(s: &Mat<f64>, delta: f64) -> Mat<f64> {
    let mut sigma = (1.0 - delta) * s;
    for j in 0..s.nrows() {
        sigma[(j, j)] = s[(j, j)];
    }
    sigma
}

/// The discordance of realization `k` against a Ledoit-Wolf fit of the others, which is what
/// fitting them alone would give: their own mean, sample covariance S_(k), intensity (by
/// [`ledoit_wolf_intensity`], on the others standardised by their own variances) and target
/// diag(S_(k)). Variables constant among the others are set aside, as in a fit. `xc` holds all
/// N realizations centred on their mean (N > 3). NaN when the estimate is singular, which
/// `Baseline::fit` reports as a non-finite discordance.
fn refit_discordance(xc: &Mat<f64>, k: usize) -> f64 {
    let (n, p) = (xc.nrows(), xc.ncols());
    let others = n - 1;
    // With u = x_k - mean, the others' mean is mean - u / (N - 1), so their centred rows are
    // xc_i + u / (N - 1), and x_k - mean_(k) = N / (N - 1) u.
    let shift: Vec<f64> = (0..p).map(|j| xc[(k, j)] / others as f64).collect();
    let row = |i: usize| if i < k { i } else { i + 1 };
    let var: Vec<f64> = (0..p)
        .map(|j| {
            (0..others)
                .map(|i| (xc[(row(i), j)] + shift[j]).powi(2))
                .sum::<f64>()
                / (others - 1) as f64
        })
        .collect();
    let largest = var.iter().fold(0.0f64, |a, b| a.max(*b));
    let kept: Vec<usize> = (0..p)
        .filter(|&j| var[j] > CONSTANT * largest && var[j] > 0.0)
        .collect();
    let rest = Mat::from_fn(others, kept.len(), |i, j| {
        xc[(row(i), kept[j])] + shift[kept[j]]
    });
    let s = (1.0 / (others - 1) as f64) * (rest.transpose() * &rest);
    let delta = ledoit_wolf_intensity(&rest, &s);
    let Some(factor) = cholesky(&shrunk(&s, delta)) else {
        return f64::NAN;
    };
    let lift = n as f64 / others as f64;
    let u: Vec<f64> = kept.iter().map(|&j| lift * xc[(k, j)]).collect();
    forward_norm_sq(&factor, &u)
}

/// The lower Cholesky factor, or `None` when the matrix is not numerically positive definite
/// (judged on its diagonal-scaled form, so that units do not matter).
fn cholesky(m: &Mat<f64>) -> Option<Mat<f64>> {
    let p = m.nrows();
    if p == 0 {
        return Some(Mat::zeros(0, 0));
    }
    let llt = m.llt(Side::Lower).ok()?;
    let l = llt.L().to_owned();
    let ratio = (0..p)
        .map(|i| l[(i, i)] * l[(i, i)] / m[(i, i)])
        .fold(f64::INFINITY, f64::min);
    (l.is_all_finite() && ratio > MIN_PIVOT_RATIO).then_some(l)
}

/// Ledoit and Wolf's (2004) estimate of the optimal shrinkage of the sample covariance towards
/// its diagonal, computed on the standardised variables (so the target is the identity there):
/// delta = min(1, b^2 / d^2) with d^2 = |R - I|_F^2 and b^2 = sum_k |z_k z_k' - R|_F^2 / N^2,
/// R the (1/N) correlation matrix and z_k the standardised samples.
fn ledoit_wolf_intensity(xc: &Mat<f64>, s: &Mat<f64>) -> f64 {
    let (n, p) = (xc.nrows(), xc.ncols());
    if p <= 1 {
        return 0.0;
    }
    let sd: Vec<f64> = (0..p).map(|j| s[(j, j)].sqrt()).collect();
    let z = Mat::from_fn(n, p, |k, j| xc[(k, j)] / sd[j]);
    let r = (1.0 / n as f64) * (z.transpose() * &z);
    let mut d2 = 0.0;
    for i in 0..p {
        for j in 0..p {
            let target = if i == j { r[(i, i)] } else { 0.0 };
            d2 += (r[(i, j)] - target).powi(2);
        }
    }
    if d2 <= 0.0 {
        return 0.0;
    }
    // sum_k |z_k z_k' - R|^2 = sum_k |z_k|^4 - N |R|^2 (off-diagonal parts only, as the
    // target keeps the diagonal), summed term by term. On plain row-major copies: this loop
    // dominates the leave-one-out refits.
    let z_rows: Vec<f64> = (0..n * p).map(|t| z[(t / p, t % p)]).collect();
    let r_rows: Vec<f64> = (0..p * p).map(|t| r[(t / p, t % p)]).collect();
    let mut b2 = 0.0;
    for zk in z_rows.chunks_exact(p) {
        for ((i, zki), ri) in zk.iter().enumerate().zip(r_rows.chunks_exact(p)) {
            for ((j, zkj), rij) in zk.iter().enumerate().zip(ri) {
                if i != j {
                    b2 += (zki * zkj - rij).powi(2);
                }
            }
        }
    }
    b2 /= (n * n) as f64;
    (b2 / d2).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leave_one_out_matches_a_refit() {
        // Deterministic samples; leave-one-out must equal fitting the other points alone, with
        // the same estimator (for Ledoit-Wolf: their own intensity and target). Measured
        // 6.5e-16 relative at most; allowed 1e-14.
        let samples: Vec<Vec<f64>> = (0..12)
            .map(|k| {
                let t = k as f64;
                vec![
                    (t * 0.7).sin() + 0.1 * t,
                    (t * 1.3).cos(),
                    (t * 0.4).sin() * 2.0 - t * 0.05,
                ]
            })
            .collect();
        let mut worst = 0.0f64;
        for estimator in [CovarianceEstimator::Sample, CovarianceEstimator::LedoitWolf] {
            let (model, fitted) = SlotModel::fit(&samples, estimator, "A row", 0).unwrap();
            let loo = fitted.healthy(&model, HealthyScoring::LeaveOneOut);
            for k in 0..samples.len() {
                let rest: Vec<Vec<f64>> = samples
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != k)
                    .map(|(_, s)| s.clone())
                    .collect();
                let (refit, _) = SlotModel::fit(&rest, estimator, "A row", 0).unwrap();
                if estimator == CovarianceEstimator::LedoitWolf {
                    assert!(refit.shrinkage > 0.0 && refit.shrinkage != model.shrinkage);
                }
                let want = refit.discordance(&samples[k]);
                let diff = (loo[k] - want).abs() / want.max(1.0);
                worst = worst.max(diff);
                assert!(diff < 1e-14, "{estimator:?} k={k}: {} vs {want}", loo[k]);
            }
        }
        assert!(worst < 1e-14);
    }

    #[test]
    fn leave_one_out_sets_aside_what_the_others_hold_constant() {
        // The second variable varies only at the last point: without it, the refit keeps the
        // first variable alone, as fitting the others would.
        let samples: Vec<Vec<f64>> = (0..8)
            .map(|k| vec![(k as f64 * 0.9).sin(), if k == 7 { 1.0 } else { 0.0 }])
            .collect();
        let (model, fitted) =
            SlotModel::fit(&samples, CovarianceEstimator::LedoitWolf, "A row", 0).unwrap();
        let loo = fitted.healthy(&model, HealthyScoring::LeaveOneOut);
        let (refit, _) =
            SlotModel::fit(&samples[..7], CovarianceEstimator::LedoitWolf, "A row", 0).unwrap();
        assert_eq!(refit.kept, vec![0]);
        let want = refit.discordance(&samples[7]);
        assert!(
            (loo[7] - want).abs() < 1e-12 * want.max(1.0),
            "{} vs {want}",
            loo[7]
        );
        assert!(loo.iter().all(|d| d.is_finite()));
    }

    #[test]
    fn singular_sample_covariance_is_an_error_and_shrinkage_is_not() {
        let samples: Vec<Vec<f64>> = (0..4)
            .map(|k| (0..6).map(|j| ((k * 7 + j * 3) % 5) as f64).collect())
            .collect();
        let err = SlotModel::fit(&samples, CovarianceEstimator::Sample, "C row", 2)
            .err()
            .unwrap();
        assert!(
            matches!(
                err,
                OutlierError::SingularCovariance {
                    group: "C row",
                    slot: 3,
                    variables: 6,
                    realizations: 4
                }
            ),
            "{err}"
        );
        let (model, _) =
            SlotModel::fit(&samples, CovarianceEstimator::LedoitWolf, "C row", 2).unwrap();
        assert!(model.shrinkage > 0.0 && model.shrinkage <= 1.0);
        assert!(model.discordance(&samples[0]).is_finite());
    }

    #[test]
    fn constant_variables_are_set_aside() {
        let samples: Vec<Vec<f64>> = (0..10)
            .map(|k| vec![k as f64, 3.0, (k * k) as f64])
            .collect();
        let (model, _) = SlotModel::fit(&samples, CovarianceEstimator::Sample, "A row", 0).unwrap();
        assert_eq!(model.kept, vec![0, 2]);
    }
}
