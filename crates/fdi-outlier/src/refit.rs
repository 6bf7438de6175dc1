//! The Ledoit-Wolf leave-one-out discordances: each healthy realization scored against a fit
//! of the other N - 1 alone (their own mean, covariance, intensity and target).
//!
//! The false-alarm calibration repeats this for every realization of hundreds of resampled
//! healthy sets, so nothing here costs N p^2 per realization: S_(k) is a rank-one downdate of
//! the full S, the intensity needs only each row's first two moments of z^2, and the factor is
//! a p^3 / 6 Cholesky on plain row-major buffers.

use faer::Mat;

use crate::slot::{cholesky_rows, forward_norm_sq, intensity, varying};

/// A kept variable whose variance among the others falls below this fraction of its variance
/// over all N is dominated by the realization left out: the downdate would lose the digits
/// that remain, so the others' products are summed afresh.
const DOWNDATE_FLOOR: f64 = 1e-6;

/// The healthy samples of the kept variables, row-major, their mean and their sample
/// covariance.
pub(crate) struct Refit {
    n: usize,
    p: usize,
    rows: Vec<f64>,
    mean: Vec<f64>,
    covariance: Vec<f64>,
}

impl Refit {
    /// From the N realizations (N > 3) `rows` (row-major, p per realization), their `mean`
    /// and their sample covariance `s`.
    pub(crate) fn new(rows: Vec<f64>, mean: Vec<f64>, s: &Mat<f64>) -> Self {
        let p = mean.len();
        Self {
            n: rows.len() / p.max(1),
            p,
            rows,
            mean,
            covariance: (0..p * p).map(|t| s[(t / p, t % p)]).collect(),
        }
    }

    fn row(&self, i: usize) -> &[f64] {
        &self.rows[i * self.p..(i + 1) * self.p]
    }

    /// Rows other than `k`, in order.
    fn others(&self, k: usize) -> impl Iterator<Item = &[f64]> {
        self.rows
            .chunks_exact(self.p)
            .enumerate()
            .filter_map(move |(i, r)| (i != k).then_some(r))
    }

    /// The discordance of realization `k` against the Ledoit-Wolf fit of the others. Their
    /// mean and variances are summed afresh, in the order a fit of them would: a variable that
    /// varies mostly at `k` is then recognised, and kept or set aside, exactly as such a fit
    /// would. NaN when the estimate is singular, which `Baseline::fit` reports as a
    /// non-finite discordance.
    pub(crate) fn discordance(&self, k: usize) -> f64 {
        let (n, p) = (self.n, self.p);
        if p == 0 {
            return 0.0;
        }
        let others = (n - 1) as f64;
        let mut mean = vec![0.0; p];
        for r in self.others(k) {
            mean.iter_mut().zip(r).for_each(|(m, x)| *m += x);
        }
        mean.iter_mut().for_each(|m| *m /= others);
        let mut var = vec![0.0; p];
        for r in self.others(k) {
            for ((v, x), m) in var.iter_mut().zip(r).zip(&mean) {
                *v += (x - m).powi(2);
            }
        }
        var.iter_mut().for_each(|v| *v /= others - 1.0);
        let kept = varying(&var);
        let q = kept.len();
        let mut sigma = self.others_covariance(k, &kept, &mean, &var);
        let inverse: Vec<f64> = var.iter().map(|v| 1.0 / v).collect();
        let moments = self.others(k).map(|r| {
            kept.iter().fold((0.0, 0.0), |(s2, s4), &j| {
                let z2 = (r[j] - mean[j]).powi(2) * inverse[j];
                (s2 + z2, s4 + z2 * z2)
            })
        });
        let delta = intensity(q, n - 1, |a, b| sigma[a * q + b], moments);
        for a in 0..q {
            for b in (0..q).filter(|&b| b != a) {
                sigma[a * q + b] *= 1.0 - delta;
            }
        }
        if !cholesky_rows(&mut sigma, q) {
            return f64::NAN;
        }
        let u: Vec<f64> = kept.iter().map(|&j| self.row(k)[j] - mean[j]).collect();
        forward_norm_sq(|a, b| sigma[a * q + b], &u)
    }

    /// S_(k), the sample covariance of all realizations but `k` on the `kept` variables, given
    /// the others' `mean` and variances `var`, row-major: ((N - 1) S - N / (N - 1) u u') /
    /// (N - 2) with u = x_k - mean, unless a kept variance fell below [`DOWNDATE_FLOOR`] of
    /// its full value, when the others' products are summed afresh.
    fn others_covariance(&self, k: usize, kept: &[usize], mean: &[f64], var: &[f64]) -> Vec<f64> {
        let (n, p, q) = (self.n as f64, self.p, kept.len());
        let s = |a: usize, b: usize| self.covariance[a * p + b];
        let mut sigma = vec![0.0; q * q];
        if kept.iter().all(|&j| var[j] >= DOWNDATE_FLOOR * s(j, j)) {
            let u: Vec<f64> = self
                .row(k)
                .iter()
                .zip(&self.mean)
                .map(|(x, m)| x - m)
                .collect();
            let (whole, part) = ((n - 1.0) / (n - 2.0), n / ((n - 1.0) * (n - 2.0)));
            for (a, &ja) in kept.iter().enumerate() {
                for (b, &jb) in kept.iter().enumerate() {
                    sigma[a * q + b] = whole * s(ja, jb) - part * u[ja] * u[jb];
                }
            }
        } else {
            for r in self.others(k) {
                for (a, &ja) in kept.iter().enumerate() {
                    let xa = (r[ja] - mean[ja]) / (n - 2.0);
                    for (b, &jb) in kept.iter().enumerate() {
                        sigma[a * q + b] += xa * (r[jb] - mean[jb]);
                    }
                }
            }
        }
        // The variances as summed afresh, so that the diagonal is exactly the target's.
        for (a, &j) in kept.iter().enumerate() {
            sigma[a * q + a] = var[j];
        }
        sigma
    }
}

#[cfg(test)]
mod tests {
    use crate::slot::{CovarianceEstimator, HealthyScoring, SlotModel};

    /// Each realization's leave-one-out discordance, and what fitting the others alone gives.
    fn against_refits(samples: &[Vec<f64>]) -> Vec<(f64, f64)> {
        let (model, fitted) =
            SlotModel::fit(samples, CovarianceEstimator::LedoitWolf, "B column", 0).unwrap();
        let loo = fitted.healthy(&model, HealthyScoring::LeaveOneOut);
        (0..samples.len())
            .map(|k| {
                let rest: Vec<Vec<f64>> = (0..samples.len())
                    .filter(|&i| i != k)
                    .map(|i| samples[i].clone())
                    .collect();
                let (refit, _) =
                    SlotModel::fit(&rest, CovarianceEstimator::LedoitWolf, "B column", 0).unwrap();
                (loo[k], refit.discordance(&samples[k]))
            })
            .collect()
    }

    /// Each leave-one-out discordance within `tolerance` of its refit's, relative to the
    /// larger of the refit's and 1.
    fn agree(pairs: &[(f64, f64)], tolerance: f64) {
        for (k, (got, want)) in pairs.iter().enumerate() {
            assert!(
                (got - want).abs() < tolerance * want.max(1.0),
                "k={k}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn a_variable_that_varies_mostly_at_one_realization_is_summed_afresh() {
        // The third variable is 1e-9 sin(k) except 1 at the last realization: without it its
        // variance is 1e-18 of the full one, and the downdate (N - 1) S - N/(N-1) u u' would
        // lose its digits (4e-11 relative at the last realization when planted). Measured
        // 5.6e-16 relative against the refits; allowed 5e-14.
        let samples: Vec<Vec<f64>> = (0..9)
            .map(|k| {
                let t = k as f64;
                let third = if k == 8 { 1.0 } else { 1e-9 * (1.7 * t).sin() };
                vec![
                    (0.8 * t).sin(),
                    (1.1 * t).cos() + 0.3 * (0.8 * t).sin(),
                    third,
                ]
            })
            .collect();
        let pairs = against_refits(&samples);
        let (got, want) = pairs[8];
        assert!(want > 1e10, "{want}");
        assert!((got - want).abs() < 5e-14 * want, "{got} vs {want}");
        agree(&pairs, 5e-14);
    }

    #[test]
    fn a_slot_that_varies_mostly_at_one_realization_is_summed_afresh_in_any_units() {
        // Both variables (strongly correlated among the others, so the intensity is small
        // and the covariance counts) vary by about 1e-9 of their size at the last realization,
        // in units of 1e4: the downdate would keep no correct digit of their covariance, and a
        // floor that did not scale with the full variance would choose it. Among the others
        // they sit 1e3 of their spread away from zero, so the products must be of centred
        // values. Measured 6.2e-16 relative against the refits; allowed 5e-14.
        let samples: Vec<Vec<f64>> = (0..12)
            .map(|k| {
                let t = k as f64;
                if k == 11 {
                    vec![1e4, 5e3]
                } else {
                    let common = (0.8 * t).sin();
                    vec![
                        0.01 + 1e-5 * common,
                        0.01 + 1e-5 * (common + 0.3 * (1.3 * t).cos()),
                    ]
                }
            })
            .collect();
        agree(&against_refits(&samples), 5e-14);
    }

    #[test]
    fn the_downdate_agrees_with_refits_on_correlated_variables() {
        // Six variables, strongly correlated (the intensity varies from one left-out
        // realization to the next). Measured 4.7e-15 relative at most; allowed 1e-13.
        let samples: Vec<Vec<f64>> = (0..11)
            .map(|k| {
                let t = k as f64;
                let common = (0.9 * t).sin();
                (0..6)
                    .map(|j| {
                        common * (1.0 + 0.1 * j as f64) + 0.2 * (t * (1.3 + 0.4 * j as f64)).cos()
                    })
                    .collect()
            })
            .collect();
        agree(&against_refits(&samples), 1e-13);
    }
}
