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
fn a_current_zero_is_measured_against_the_spread_of_single_healthy_tests() {
    // Healthy means 0, 1, 2, 3 of output 1 (mean 1.5, variance 5/3); drifts all 0 (floor).
    let healthy: Vec<Vec<Zero>> = (0..4).map(|k| vec![[k as f64, 0.0]]).collect();
    let b = ZeroBaseline::fit(&healthy);
    assert_eq!(b.mean, [[1.5, 0.0]]);
    assert!((b.sd[0][0] - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    // One current test at 11.5: 10 over sqrt(5/3 (1 + 1/4)).
    let unit = (5.0 / 3.0 * 1.25f64).sqrt();
    let d = b.compare(&[vec![[11.5, 0.0]]]);
    assert!((d[0] - 10.0 / unit).abs() < 1e-12, "{d:?}");
    // Two current tests at 10.5 and 12.5, one session: their mean, in the same unit (their
    // own scatter does not enter).
    let d = b.compare(&[vec![[10.5, 0.0]], vec![[12.5, 0.0]]]);
    assert!((d[0] - 10.0 / unit).abs() < 1e-12, "{d:?}");
    // A drift of 0.2 against the 1 % floor beats a mean deviation of 0, with its sign.
    let d = b.compare(&[vec![[1.5, -0.2]], vec![[1.5, -0.2]]]);
    assert!((d[0] + 0.2 / (1e-4 * 1.25f64).sqrt()).abs() < 1e-9, "{d:?}");
    assert!(b.check(1).is_ok() && b.check(2).is_err());
    // Either list one short, or any value not finite, is refused.
    let one_entry = "the healthy zeros do not have one entry per output";
    let mut short = b.clone();
    short.sd.clear();
    assert_eq!(short.check(1), Err(one_entry));
    let mut short = b.clone();
    short.mean.clear();
    assert_eq!(short.check(1), Err(one_entry));
    let mut bad = b.clone();
    bad.sd[0][1] = f64::NAN;
    assert_eq!(bad.check(1), Err("a healthy zero is not finite"));
}
