use faer::Mat;
use fdi_outlier::{
    Baseline, CovarianceEstimator, HealthyScoring, Observation, OutlierError, StatsParams,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn runner(cases: u32) -> TestRunner {
    // A fixed seed keeps the suite deterministic.
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[5; 32]);
    TestRunner::new_with_rng(Config::with_cases(cases), rng)
}

/// Observations whose A (n x n), B (n x r) and C (m x n) entries are correlated Gaussians
/// (a fixed random mixing of independent normals), drawn from stream `stream` of `seed`.
fn gaussian_observations(
    count: usize,
    n: usize,
    r: usize,
    m: usize,
    seed: u64,
    stream: u64,
    shift: f64,
) -> Vec<Observation> {
    mixed_observations(count, (n, r, m), seed, stream, shift, 0.3)
}

/// [`gaussian_observations`] with off-diagonal mixing weights `coupling` times a normal
/// (0: independent variables of unequal scales).
fn mixed_observations(
    count: usize,
    (n, r, m): (usize, usize, usize),
    seed: u64,
    stream: u64,
    shift: f64,
    coupling: f64,
) -> Vec<Observation> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    let mut mix_rng = ChaCha8Rng::seed_from_u64(999);
    let mut mixing = |p: usize| -> Mat<f64> {
        Mat::from_fn(p, p, |i, j| {
            let z: f64 = StandardNormal.sample(&mut mix_rng);
            if i == j {
                1.0 + 0.3 * z.abs()
            } else {
                coupling * z
            }
        })
    };
    let (ma, mb, mc) = (mixing(n), mixing(n), mixing(n));
    let mut draw = |rows: usize, cols: usize, mix: &Mat<f64>, by_rows: bool| -> Mat<f64> {
        let z = Mat::from_fn(rows, cols, |_, _| {
            let v: f64 = StandardNormal.sample(&mut rng);
            v
        });
        if by_rows {
            &z * mix.transpose()
        } else {
            mix * &z
        }
    };
    (0..count)
        .map(|_| {
            let a = draw(n, n, &ma, true) + Mat::from_fn(n, n, |_, _| shift);
            let b = draw(n, r, &mb, false);
            let c = draw(m, n, &mc, true);
            Observation::new(a, b, c, vec![], 1.0)
        })
        .collect()
}

/// x -> G x + h applied to every slot vector (rows of A and C, columns of B).
fn affine(obs: &[Observation], g: &Mat<f64>, h: &[f64]) -> Vec<Observation> {
    let n = g.nrows();
    let hr = Mat::from_fn(1, n, |_, j| h[j]);
    obs.iter()
        .map(|o| {
            let rows = |m: &Mat<f64>| -> Mat<f64> {
                let moved = m * g.transpose();
                Mat::from_fn(m.nrows(), n, |i, j| moved[(i, j)] + hr[(0, j)])
            };
            let moved_b = g * &o.b;
            let b = Mat::from_fn(n, o.b.ncols(), |i, j| moved_b[(i, j)] + h[i]);
            Observation::new(rows(&o.a), b, rows(&o.c), vec![], o.c_norm)
        })
        .collect()
}

#[test]
fn discordance_is_invariant_under_affine_changes_of_variables() {
    let strategy = proptest::collection::vec(-1.0f64..1.0, 64);
    for healthy in [HealthyScoring::InSample, HealthyScoring::LeaveOneOut] {
        let params = StatsParams {
            covariance: CovarianceEstimator::Sample,
            healthy,
            ..StatsParams::paper()
        };
        runner(24)
            .run(&strategy, |u| {
                let n = 4;
                let obs = gaussian_observations(40, n, 2, 3, (u[0].abs() * 1e6) as u64, 0, 0.0);
                let current = gaussian_observations(10, n, 2, 3, 7, 1, 0.3);
                // A random invertible G (diagonally dominant) and offset h.
                let g = Mat::from_fn(n, n, |i, j| {
                    if i == j {
                        2.0 + u[i]
                    } else {
                        0.5 * u[4 + i * n + j]
                    }
                });
                let h: Vec<f64> = (0..n).map(|i| 10.0 * u[40 + i]).collect();
                let base = Baseline::fit(&obs, &params).unwrap();
                let moved = Baseline::fit(&affine(&obs, &g, &h), &params).unwrap();
                let same = |x: &[Vec<f64>], y: &[Vec<f64>]| -> Result<(), TestCaseError> {
                    for (a, b) in x.iter().flatten().zip(y.iter().flatten()) {
                        prop_assert!((a - b).abs() <= 1e-8 * a.abs().max(1.0), "{a} vs {b}");
                    }
                    Ok(())
                };
                same(&base.healthy.a, &moved.healthy.a)?;
                same(&base.healthy.b, &moved.healthy.b)?;
                same(&base.healthy.c, &moved.healthy.c)?;
                let s1 = base.score(&current).unwrap();
                let s2 = moved.score(&affine(&current, &g, &h)).unwrap();
                same(&s1.a, &s2.a)?;
                same(&s1.c, &s2.c)?;
                Ok(())
            })
            .unwrap();
    }
}

/// Mean current over mean healthy summed discordance of the A rows, healthy vs healthy data.
fn a_ratio(count: usize, params: &StatsParams, seed: u64) -> f64 {
    let healthy = gaussian_observations(count, 5, 1, 1, seed, 0, 0.0);
    let current = gaussian_observations(count, 5, 1, 1, seed, 1, 0.0);
    let base = Baseline::fit(&healthy, params).unwrap();
    base.compare(&current).unwrap().coefficients.a_dis_chg
}

#[test]
fn ledoit_wolf_leave_one_out_coefficients_are_unbiased() {
    // Healthy vs healthy, N = 40 realizations, p = 10 independent variables per A row (where
    // the shrinkage is strongest, intensity about 0.9), 100 seeds. Measured: mean A ratio
    // 1.0001, spread 0.031 per seed, so 0.0031 for the mean; the band is 5 of those. Keeping
    // the full set's intensity and target (the former closed form) gave 1.056.
    let ratios: Vec<f64> = (1..=100)
        .map(|seed| {
            let draw = |stream| mixed_observations(40, (10, 1, 1), seed, stream, 0.0, 0.0);
            let base = Baseline::fit(&draw(0), &StatsParams::robust()).unwrap();
            base.compare(&draw(1)).unwrap().coefficients.a_dis_chg
        })
        .collect();
    let count = ratios.len() as f64;
    let mean = ratios.iter().sum::<f64>() / count;
    let sd = (ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (count - 1.0)).sqrt();
    eprintln!("Ledoit-Wolf leave-one-out A ratio: mean {mean:.4}, spread {sd:.4}");
    assert!(
        (mean - 1.0).abs() < 0.015,
        "mean ratio {mean} (spread {sd})"
    );
}

/// Leave-one-out healthy discordances against fitting the other N - 1 realizations with
/// [`Baseline::fit`] and scoring the one left out, for both estimators.
#[test]
fn leave_one_out_equals_a_refit_without_each_realization() {
    let obs = gaussian_observations(15, 4, 2, 3, 11, 0, 0.0);
    let mut worst = 0.0f64;
    for covariance in [CovarianceEstimator::Sample, CovarianceEstimator::LedoitWolf] {
        let params = StatsParams {
            covariance,
            healthy: HealthyScoring::LeaveOneOut,
            ..StatsParams::paper()
        };
        let full = Baseline::fit(&obs, &params).unwrap();
        for k in 0..obs.len() {
            let mut rest = obs.clone();
            let left_out = rest.remove(k);
            let refit = Baseline::fit(&rest, &params).unwrap();
            let scored = refit.score(std::slice::from_ref(&left_out)).unwrap();
            let pairs = [
                (&full.healthy.a, &scored.a),
                (&full.healthy.b, &scored.b),
                (&full.healthy.c, &scored.c),
            ];
            for (have, want) in pairs {
                for (slot, want) in have.iter().zip(want) {
                    let (d, w) = (slot[k], want[0]);
                    let diff = (d - w).abs() / w.max(1.0);
                    worst = worst.max(diff);
                    // Measured 3.4e-15 relative at most; allowed 1e-13.
                    assert!(diff < 1e-13, "{covariance:?} k={k}: {d} vs {w}");
                }
            }
        }
    }
    eprintln!("leave-one-out against Baseline::fit refits: {worst:.1e} relative at most");
}

#[test]
fn leave_one_out_coefficients_approach_one_as_the_healthy_set_grows() {
    let loo = StatsParams {
        covariance: CovarianceEstimator::Sample,
        healthy: HealthyScoring::LeaveOneOut,
        ..StatsParams::paper()
    };
    // Average over seeds so that the comparison is about bias, not one draw's noise.
    let mean_dev = |count: usize, params: &StatsParams| -> f64 {
        (1..=8)
            .map(|s| (a_ratio(count, params, s) - 1.0).abs())
            .sum::<f64>()
            / 8.0
    };
    let small = mean_dev(30, &loo);
    let large = mean_dev(1000, &loo);
    assert!(large < 0.05, "N = 1000: mean |ratio - 1| = {large}");
    assert!(large < small, "{large} vs {small}");
    // In-sample scoring is biased at small N: about (N + 1) / (N - p - 2) = 31 / 23 for p = 5.
    let biased = (1..=8)
        .map(|s| a_ratio(30, &StatsParams::paper(), s))
        .sum::<f64>()
        / 8.0;
    assert!(
        (biased - 31.0 / 23.0).abs() < 0.15,
        "in-sample ratio {biased}"
    );
    let unbiased = (1..=8).map(|s| a_ratio(30, &loo, s)).sum::<f64>() / 8.0;
    assert!(
        (unbiased - 1.0).abs() < 0.1,
        "leave-one-out ratio {unbiased}"
    );
}

#[test]
fn shrinkage_handles_more_variables_than_realizations() {
    // 12 variables per A row from 8 realizations: the sample covariance is singular.
    let healthy = gaussian_observations(8, 12, 1, 2, 3, 0, 0.0);
    let err = Baseline::fit(&healthy, &StatsParams::paper()).unwrap_err();
    assert!(
        matches!(
            err,
            OutlierError::SingularCovariance {
                group: "A row",
                variables: 12,
                realizations: 8,
                ..
            }
        ),
        "{err}"
    );
    let base = Baseline::fit(&healthy, &StatsParams::robust()).unwrap();
    let same = base
        .compare(&gaussian_observations(8, 12, 1, 2, 3, 1, 0.0))
        .unwrap();
    let moved = base
        .compare(&gaussian_observations(8, 12, 1, 2, 3, 1, 10.0))
        .unwrap();
    assert!(
        same.coefficients.a_dis_chg < 3.0,
        "{}",
        same.coefficients.a_dis_chg
    );
    assert!(
        moved.coefficients.a_dis_chg > 10.0 * same.coefficients.a_dis_chg,
        "{} vs {}",
        moved.coefficients.a_dis_chg,
        same.coefficients.a_dis_chg
    );
}
