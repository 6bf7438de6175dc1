//! The Ledoit-Wolf intensity against its closed form. The expected values were computed
//! independently in plain Python (floats, no library) from the definition: standardise each
//! variable by its (N - 1) standard deviation, R = Z'Z / N, d^2 = sum_(i != j) R_ij^2,
//! b^2 = sum_k sum_(i != j) (z_ki z_kj - R_ij)^2 / N^2, delta = min(1, b^2 / d^2); and the
//! discordance u' Sigma^-1 u by Gauss-Jordan elimination with Sigma = S off the diagonal scaled
//! by 1 - delta. The Rust values agree to 3.6e-16 relative at most; the tolerances are 1e-14.

use fdi_outlier::{CovarianceEstimator, SlotModel};

/// Seven realizations of three variables, moderately correlated.
const A: [[f64; 3]; 7] = [
    [1.0, 2.0, 0.5],
    [2.0, 2.5, -0.3],
    [3.0, 4.1, 0.8],
    [4.0, 3.9, -1.2],
    [5.0, 6.2, 0.1],
    [6.0, 5.8, 1.5],
    [7.0, 7.4, -0.6],
];

/// Six realizations of two strongly correlated variables.
const C: [[f64; 2]; 6] = [
    [1.0, 1.1],
    [2.0, 1.9],
    [3.0, 3.2],
    [4.0, 3.8],
    [5.0, 5.1],
    [6.0, 6.05],
];

/// Five realizations of two nearly uncorrelated variables (R_12 = -0.039).
const D: [[f64; 2]; 5] = [
    [1.0, 0.3],
    [2.0, -0.2],
    [3.0, 0.1],
    [4.0, -0.4],
    [5.0, 0.35],
];

fn rows<const P: usize>(x: &[[f64; P]]) -> Vec<Vec<f64>> {
    x.iter().map(|r| r.to_vec()).collect()
}

fn fit(samples: &[Vec<f64>]) -> SlotModel {
    SlotModel::fit(samples, CovarianceEstimator::LedoitWolf, "A row", 0)
        .unwrap()
        .0
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-14 * want.abs()
}

#[test]
fn the_intensity_is_the_closed_form() {
    for (samples, want) in [
        (rows(&A), 0.312_913_751_052_616_26),
        (rows(&C), 0.122_058_694_108_280_6),
    ] {
        let model = fit(&samples);
        assert!(
            close(model.shrinkage, want),
            "{} vs {want}",
            model.shrinkage
        );
    }
    // The sample estimator does not shrink.
    let (sample, _) = SlotModel::fit(&rows(&A), CovarianceEstimator::Sample, "A row", 0).unwrap();
    assert_eq!(sample.shrinkage, 0.0);
}

#[test]
fn the_shrunk_covariance_gives_the_closed_form_discordance() {
    let model = fit(&rows(&A));
    let x = [4.0, 4.0, 0.0];
    // u' Sigma^-1 u with the intensity above; 0.1171 with delta = 0.5 and 1.1704 without
    // shrinkage, so the intensity used is the one estimated.
    let want = 0.153_544_233_081_327_53;
    let got = model.discordance(&x);
    assert!(close(got, want), "{got} vs {want}");
}

#[test]
fn nearly_uncorrelated_variables_shrink_fully_to_the_diagonal() {
    // b^2 / d^2 = 93.7 here: the intensity is clamped to 1 and the covariance is diagonal.
    let samples = rows(&D);
    let model = fit(&samples);
    assert_eq!(model.shrinkage, 1.0);
    let n = samples.len() as f64;
    let mean: Vec<f64> = (0..2)
        .map(|j| samples.iter().map(|s| s[j]).sum::<f64>() / n)
        .collect();
    let var: Vec<f64> = (0..2)
        .map(|j| {
            samples
                .iter()
                .map(|s| (s[j] - mean[j]).powi(2))
                .sum::<f64>()
                / (n - 1.0)
        })
        .collect();
    let x = [0.0, 1.0];
    let want: f64 = (0..2).map(|j| (x[j] - mean[j]).powi(2) / var[j]).sum();
    let got = model.discordance(&x);
    assert!(close(got, want), "{got} vs {want}");
}

#[test]
fn the_intensity_does_not_depend_on_the_units() {
    // Standardised variables: scaling and shifting a variable leaves delta unchanged.
    let scaled: Vec<Vec<f64>> = A
        .iter()
        .map(|r| vec![1e3 * r[0] - 7.0, r[1], 1e-4 * r[2]])
        .collect();
    let (a, b) = (fit(&rows(&A)).shrinkage, fit(&scaled).shrinkage);
    // Measured 5.6e-17 apart; allowed 5e-15.
    assert!((a - b).abs() < 5e-15, "{a} vs {b}");
}
