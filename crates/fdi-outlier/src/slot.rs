//! The statistics of one observation slot (one row of A, one column of B, ...): mean,
//! covariance estimate, its Cholesky factor, and Mahalanobis discordances.

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{OutlierError, Result};
use crate::refit::Refit;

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

/// Variances at or below this fraction of the largest one count as constant.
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
        if n < crate::MIN_HEALTHY {
            return Err(OutlierError::TooFewRealizations {
                group,
                slot: slot + 1,
                count: n,
                needed: crate::MIN_HEALTHY,
            });
        }
        let mean_all: Vec<f64> = (0..p_all)
            .map(|j| samples.iter().map(|s| s[j]).sum::<f64>() / n as f64)
            .collect();
        // Which variables vary is a relative rule, so the sums of squares serve as well as the
        // variances.
        let squares: Vec<f64> = (0..p_all)
            .map(|j| {
                samples
                    .iter()
                    .map(|s| (s[j] - mean_all[j]).powi(2))
                    .sum::<f64>()
            })
            .collect();
        let kept = varying(&squares);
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
            CovarianceEstimator::LedoitWolf => {
                let rows = samples
                    .iter()
                    .flat_map(|r| model.kept.iter().map(|&j| r[j]));
                LeaveOneOut::Refit(Refit::new(rows.collect(), model.mean.clone(), &s))
            }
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
        forward_norm_sq(|i, j| self.factor[(i, j)], &u)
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
    Refit(Refit),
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
                        let q = forward_norm_sq(|i, j| m_factor[(i, j)], &row(k));
                        lift * q / (1.0 - c * q).max(1e-12)
                    })
                    .collect()
            }
            (HealthyScoring::LeaveOneOut, LeaveOneOut::Refit(refit)) => {
                (0..n).map(|k| refit.discordance(k)).collect()
            }
            _ => (0..n)
                .map(|k| forward_norm_sq(|i, j| model.factor[(i, j)], &row(k)))
                .collect(),
        }
    }
}

/// The variables that vary, given their variances (or any common multiple of them): those
/// above [`CONSTANT`] times the largest (so above zero: the largest is at least 0). The fit
/// and every leave-one-out refit set the others aside.
pub(crate) fn varying(var: &[f64]) -> Vec<usize> {
    let largest = var.iter().fold(0.0f64, |a, b| a.max(*b));
    (0..var.len())
        .filter(|&j| var[j] > CONSTANT * largest)
        .collect()
}

/// |L^-1 u|^2 for the lower-triangular L whose entries `l(i, j)` gives.
pub(crate) fn forward_norm_sq(l: impl Fn(usize, usize) -> f64, u: &[f64]) -> f64 {
    let p = u.len();
    let mut z = vec![0.0; p];
    let mut total = 0.0;
    for i in 0..p {
        let mut acc = u[i];
        for (j, zj) in z.iter().enumerate().take(i) {
            acc -= l(i, j) * zj;
        }
        z[i] = acc / l(i, i);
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

/// The lower Cholesky factor, or `None` when the matrix is not numerically positive definite
/// ([`cholesky_rows`]).
fn cholesky(m: &Mat<f64>) -> Option<Mat<f64>> {
    let p = m.nrows();
    let mut a: Vec<f64> = (0..p * p).map(|t| m[(t / p, t % p)]).collect();
    cholesky_rows(&mut a, p)
        .then(|| Mat::from_fn(p, p, |i, j| if j <= i { a[i * p + j] } else { 0.0 }))
}

/// Overwrites the lower triangle of the row-major p x p matrix `a` with its Cholesky factor L.
/// False when `a` is not numerically positive definite, judged on its diagonal-scaled form so
/// that units do not matter: a pivot L_ii^2 at or below [`MIN_PIVOT_RATIO`] of a_ii, or a
/// non-finite entry. The slots are small (tens of variables) and the leave-one-out refits
/// factor thousands of them, so this is a plain loop rather than a library call.
pub(crate) fn cholesky_rows(a: &mut [f64], p: usize) -> bool {
    // 1 / L_jj, so that the p^2 / 2 off-diagonal entries cost a product, not a division.
    let mut reciprocal = vec![0.0; p];
    for i in 0..p {
        let diagonal = a[i * p + i];
        let (above, row) = a.split_at_mut(i * p);
        for j in 0..i {
            row[j] = (row[j] - dot(&row[..j], &above[j * p..j * p + j])) * reciprocal[j];
        }
        let pivot = row[i] - dot(&row[..i], &row[..i]);
        if !(pivot > MIN_PIVOT_RATIO * diagonal && pivot.is_finite()) {
            return false;
        }
        row[i] = pivot.sqrt();
        reciprocal[i] = 1.0 / row[i];
    }
    // A non-finite entry of row i of L enters that row's pivot as its square: no other
    // check is needed.
    true
}

/// x . y, in four interleaved partial sums (a single running sum would make every product
/// wait for the previous addition).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut partial = [0.0; 4];
    let (xs, xr) = x.split_at(x.len() - x.len() % 4);
    for (cx, cy) in xs.chunks_exact(4).zip(y.chunks_exact(4)) {
        for t in 0..4 {
            partial[t] += cx[t] * cy[t];
        }
    }
    let tail: f64 = xr.iter().zip(&y[xs.len()..]).map(|(a, b)| a * b).sum();
    (partial[0] + partial[1]) + (partial[2] + partial[3]) + tail
}

/// Ledoit and Wolf's (2004) estimate of the optimal shrinkage of the sample covariance `s` of
/// the centred samples `xc` towards its diagonal ([`intensity`]).
fn ledoit_wolf_intensity(xc: &Mat<f64>, s: &Mat<f64>) -> f64 {
    let (n, p) = (xc.nrows(), xc.ncols());
    let moments = (0..n).map(|k| {
        (0..p).fold((0.0, 0.0), |(q, w), j| {
            let z2 = xc[(k, j)].powi(2) / s[(j, j)];
            (q + z2, w + z2 * z2)
        })
    });
    intensity(p, n, |a, b| s[(a, b)], moments)
}

/// The Ledoit-Wolf intensity on the standardised variables (where the target is the identity):
/// delta = min(1, b^2 / d^2) with d^2 = |R - I|_F^2 and b^2 = sum_k |z_k z_k' - R|_F^2 / N^2,
/// R the (1/N) correlation matrix and z_k the standardised samples, off-diagonal parts only
/// (the target keeps the diagonal). `s(a, b)` is the sample covariance of the `n` samples of
/// `p` variables and `moments` gives each sample's (|z_k|^2, sum_j z_kj^4): since the z_k z_k'
/// average to R, sum_k |z_k z_k' - R|^2 = sum_k (|z_k|^4 - sum_j z_kj^4) - N d^2.
pub(crate) fn intensity(
    p: usize,
    n: usize,
    s: impl Fn(usize, usize) -> f64,
    moments: impl Iterator<Item = (f64, f64)>,
) -> f64 {
    if p <= 1 {
        return 0.0;
    }
    // R = (N - 1) / N times the correlation matrix, since S has the N - 1 denominator.
    let scale = (n - 1) as f64 / n as f64;
    let inverse: Vec<f64> = (0..p).map(|a| scale / s(a, a)).collect();
    let mut d2 = 0.0;
    for (a, ia) in inverse.iter().enumerate() {
        for (b, ib) in inverse.iter().enumerate() {
            if a != b {
                d2 += s(a, b).powi(2) * ia * ib;
            }
        }
    }
    if d2 <= 0.0 {
        return 0.0;
    }
    let products: f64 = moments.map(|(q, w)| q * q - w).sum();
    let b2 = (products - n as f64 * d2) / (n * n) as f64;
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
    fn the_cholesky_factor_is_faers_and_singular_matrices_are_refused() {
        // Against faer's LLT on an SPD matrix of mixed units; measured 1.3e-15 relative to
        // the larger of the two pivots, allowed 5e-14.
        let p = 7;
        let g = Mat::from_fn(p, p, |i, j| {
            ((i * 5 + j * 3) % 7) as f64 + if i == j { 4.0 } else { 0.0 }
        });
        let units = Mat::from_fn(p, p, |i, j| {
            if i == j {
                10f64.powi(i as i32 - 3)
            } else {
                0.0
            }
        });
        let m = &units * (&g * g.transpose()) * &units;
        let want = m.llt(faer::Side::Lower).unwrap().L().to_owned();
        let got = cholesky(&m).unwrap();
        for i in 0..p {
            for j in 0..p {
                let scale = want[(i, i)].abs().max(want[(j, j)].abs());
                assert!(
                    (got[(i, j)] - want[(i, j)]).abs() < 1e-14 * scale,
                    "({i}, {j})"
                );
            }
        }
        // Rank one, a negative pivot, a NaN and an infinite entry are all refused.
        let v = Mat::from_fn(3, 1, |i, _| 1.0 + i as f64);
        assert!(cholesky(&(&v * v.transpose())).is_none());
        let indefinite = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 2.0 });
        assert!(cholesky(&indefinite).is_none());
        let nan = Mat::from_fn(2, 2, |i, j| {
            if i == 1 && j == 0 {
                f64::NAN
            } else {
                1.0 + (i == j) as u8 as f64
            }
        });
        assert!(cholesky(&nan).is_none());
        let infinite = Mat::from_fn(3, 3, |i, j| match (i, j) {
            (2, 0) | (0, 2) => f64::INFINITY,
            _ if i == j => 2.0,
            _ => 0.5,
        });
        assert!(cholesky(&infinite).is_none());
        // Four times above the pivot limit is accepted, four times below is not: [[1, r s],
        // [r s, s^2]] has the pivot ratio 1 - r^2 whatever the second variable's unit s (here
        // 1e3, so that the ratio must be taken to the pivot's own diagonal entry).
        let near = |ratio: f64| {
            let (r, s) = ((1.0 - ratio).sqrt(), 1e3);
            Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 0) => 1.0,
                (1, 1) => s * s,
                _ => r * s,
            })
        };
        assert!(cholesky(&near(4.0 * MIN_PIVOT_RATIO)).is_some());
        assert!(cholesky(&near(0.25 * MIN_PIVOT_RATIO)).is_none());
    }

    #[test]
    fn a_variable_varies_above_1e_24_of_the_largest_variance_in_any_units() {
        // Exactly at the limit is constant; the limit scales with the largest variance, here
        // 1e-12 (a mutant dividing by it would set aside everything); nothing varies in a slot
        // of constants.
        assert_eq!(varying(&[1.0, 1e-24, 2e-24, 0.0]), vec![0, 2]);
        assert_eq!(varying(&[1e-12, 1e-36, 3e-36, 1e-30]), vec![0, 2, 3]);
        assert_eq!(varying(&[1e-12, 1e-40]), vec![0]);
        assert!(varying(&[0.0, 0.0]).is_empty());
        assert!(varying(&[]).is_empty());
    }

    /// `n` realizations of `p` variables, in general position.
    fn general(n: usize, p: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| {
                (0..p)
                    .map(|j| ((k * (j + 2)) as f64 * 0.7 + j as f64).sin() + 0.1 * k as f64)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_sample_covariance_takes_up_to_n_minus_2_variables() {
        // The leave-one-out estimate of N - 1 realizations has rank N - 2, so p = N - 2 is the
        // most it can take: accepted at N = 6, p = 4, refused at N = 5 (and N = 6, p = 5).
        for (n, p, fits) in [(6, 4, true), (5, 4, false), (6, 5, false), (3, 1, true)] {
            let got = SlotModel::fit(&general(n, p), CovarianceEstimator::Sample, "A row", 0);
            assert_eq!(got.is_ok(), fits, "N = {n}, p = {p}");
        }
    }

    #[test]
    fn three_realizations_are_scored_in_sample() {
        // Leaving one out of three leaves two: no covariance worth the name, so the scores
        // are the in-sample ones (docs/statistics.md); four are scored leave-one-out.
        for estimator in [CovarianceEstimator::Sample, CovarianceEstimator::LedoitWolf] {
            let (model, fitted) = SlotModel::fit(&general(3, 1), estimator, "A row", 0).unwrap();
            let loo = fitted.healthy(&model, HealthyScoring::LeaveOneOut);
            assert_eq!(
                loo,
                fitted.healthy(&model, HealthyScoring::InSample),
                "{estimator:?}"
            );
            let (model, fitted) = SlotModel::fit(&general(4, 1), estimator, "A row", 0).unwrap();
            let loo = fitted.healthy(&model, HealthyScoring::LeaveOneOut);
            let in_sample = fitted.healthy(&model, HealthyScoring::InSample);
            assert!(
                loo.iter().zip(&in_sample).all(|(a, b)| a > b),
                "{estimator:?}"
            );
        }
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
