//! Unit tests of the zeros.
use super::*;
use faer::Mat;

/// +1, -1, -1, +1 repeated: zero sum and orthogonal to the sample index over every whole
/// block, so a line through a + b k + c s_k is exactly a + b k, with residual RMS |c|.
fn pattern(k: usize) -> f64 {
    match k % 4 {
        0 | 3 => 1.0,
        _ => -1.0,
    }
}

#[test]
fn the_zero_of_a_line_plus_a_pattern_is_its_mean_and_rise_over_the_spread() {
    let (n, dt) = (400, 0.01);
    let y = Mat::from_fn(n, 3, |k, i| match i {
        0 => 2.0 + 0.003 * k as f64 + 0.5 * pattern(k),
        1 => -0.25 * pattern(k),
        _ => 7.0,
    });
    let z = zeros_of(y.as_ref(), dt);
    // Mean 2 + 0.003 * 199.5 over spread 0.5; rise 0.003 per sample over 400 samples.
    let want = [(2.0 + 0.003 * 199.5) / 0.5, 0.003 * 400.0 / 0.5];
    for (got, want) in z[0].iter().zip(want) {
        assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
    }
    assert!(z[1][0].abs() < 1e-15 && z[1][1].abs() < 1e-12, "{:?}", z[1]);
    // A constant channel has no spread: zero 0, left to the gain test.
    assert_eq!(z[2], [0.0, 0.0]);
}

#[test]
fn a_current_zero_is_measured_in_standard_errors_of_the_set_means() {
    // Healthy means 0, 1, 2, 3 of output 1 (mean 1.5, variance 5/3); drifts all 0 (floor).
    let healthy: Vec<Vec<Zero>> = (0..4).map(|k| vec![[k as f64, 0.0]]).collect();
    let b = ZeroBaseline::fit(&healthy);
    assert_eq!(b.mean, [[1.5, 0.0]]);
    assert!((b.sd[0][0] - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    // One current test at 11.5: 10 over sqrt(5/3 / 4 + 5/3).
    let se = (5.0 / 3.0 / 4.0 + 5.0 / 3.0f64).sqrt();
    let d = b.compare(&[vec![[11.5, 0.0]]]);
    assert!((d[0] - 10.0 / se).abs() < 1e-12, "{d:?}");
    // A drift of 0.2 against the 1 % floor on both sides beats a mean deviation of 0.
    let d = b.compare(&[vec![[1.5, 0.2]], vec![[1.5, 0.2]]]);
    let se = set_mean_variance(1e-4, 4.0, Some(1e-4), 2.0).sqrt();
    assert!((d[0] - 0.2 / se).abs() < 1e-9, "{d:?}");
    assert!(b.check(1).is_ok() && b.check(2).is_err());
}
