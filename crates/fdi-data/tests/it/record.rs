use faer::Mat;
use fdi_data::TestRecord;

fn record(inputs: Mat<f64>) -> TestRecord {
    let n = inputs.nrows();
    TestRecord {
        index: 0,
        dt: 0.01,
        inputs,
        outputs: Mat::from_fn(n, 2, |i, j| (i + j) as f64),
    }
}

#[test]
fn an_impulse_test_pulses_once_per_input() {
    // One pulse on each of two inputs, at different samples.
    let pulses = Mat::from_fn(50, 2, |i, j| if i == 3 * j { 1.0 } else { 0.0 });
    assert!(record(pulses).is_impulse());
    // One input pulsed, the other silent: still an impulse record (identification then says
    // which input has no pulse).
    let one = Mat::from_fn(50, 2, |i, j| if i == 0 && j == 0 { 2.5 } else { 0.0 });
    assert!(record(one).is_impulse());
}

#[test]
fn a_second_nonzero_sample_or_no_pulse_is_not_an_impulse() {
    let twice = Mat::from_fn(50, 1, |i, _| if i == 0 || i == 49 { 1.0 } else { 0.0 });
    assert!(!record(twice).is_impulse());
    let silent = Mat::<f64>::zeros(50, 2);
    assert!(!record(silent).is_impulse());
    let noise = Mat::from_fn(50, 1, |i, _| ((i * 7919) % 13) as f64 - 6.0);
    assert!(!record(noise).is_impulse());
    assert_eq!(record(Mat::zeros(50, 1)).samples(), 50);
}

#[test]
fn columns_read_as_the_names_a_user_gives() {
    use fdi_data::Columns;
    assert_eq!(
        Columns::default().to_string(),
        "inputs u1, u2, ... and outputs y1, y2, ..."
    );
    let named = Columns {
        inputs: Some(vec!["force".into()]),
        outputs: Some(vec!["a1".into(), "a2".into()]),
    };
    assert_eq!(named.to_string(), "inputs force and outputs a1, a2");
}

/// Deterministic noise in [-1, 1): a linear congruential sequence.
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

#[test]
fn a_glitch_stands_out_and_ordinary_signals_do_not() {
    let n = 4000;
    let (u, y) = (noise(n, 1), noise(n, 2));
    let sine: Vec<f64> = (0..n).map(|k| (0.05 * k as f64).sin()).collect();
    let clean = TestRecord {
        index: 0,
        dt: 0.01,
        inputs: Mat::from_fn(n, 1, |i, _| u[i]),
        outputs: Mat::from_fn(n, 2, |i, j| if j == 0 { y[i] } else { sine[i] }),
    };
    assert!(clean.gross_outliers().is_empty());
    let mut glitched = clean.clone();
    glitched.outputs[(1234, 1)] = 1e300;
    let found = glitched.gross_outliers();
    assert_eq!(found.len(), 1, "{found:?}");
    let g = &found[0];
    assert_eq!(
        (g.role, g.channel, g.sample, g.value),
        (fdi_data::Role::Output, 1, 1234, 1e300)
    );
    assert!(
        g.to_string()
            .starts_with("output 2 sample 1235 is 1.000e300"),
        "{g}"
    );
    // A spike of 500 robust standard deviations is a large response, not a glitch; 2000 is.
    for (size, flagged) in [(500.0, false), (2000.0, true)] {
        let mut spiked = clean.clone();
        // The uniform noise's robust standard deviation: 1.4826 x its MAD of 0.5.
        spiked.inputs[(10, 0)] = size * 1.4826 * 0.5;
        assert_eq!(
            !spiked.gross_outliers().is_empty(),
            flagged,
            "spike of {size}"
        );
    }
    // A pulse (all but one sample zero) has no spread to stand out from: not judged.
    let mut pulse = clean.clone();
    pulse.inputs = Mat::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
    assert!(pulse.gross_outliers().is_empty());
}

/// A one-output record of the given samples.
fn one_output(values: &[f64]) -> TestRecord {
    TestRecord {
        index: 0,
        dt: 0.01,
        inputs: Mat::from_fn(values.len(), 1, |k, _| (k as f64).sin()),
        outputs: Mat::from_fn(values.len(), 1, |k, _| values[k]),
    }
}

#[test]
fn the_robust_z_score_is_measured_from_the_median_and_judged_strictly() {
    // A strain gauge with an offset of 256 (exact in binary beside these values): median 256, deviations 0 or 1 (MAD 1), so a sample
    // 1482.6 away stands exactly GLITCH_Z = 1000 robust standard deviations (1.4826 x MAD)
    // out, and is not "more than" it; a hair further is.
    let offset = 256.0;
    let at_limit = [-1.0, -1.0, -1.0, 0.0, 1.0, 1.0, 1482.6].map(|v| offset + v);
    assert!(one_output(&at_limit).gross_outliers().is_empty());
    let beyond = [-1.0, -1.0, -1.0, 0.0, 1.0, 1.0, 1483.0].map(|v| offset + v);
    let found = one_output(&beyond).gross_outliers();
    assert_eq!(found.len(), 1, "{found:?}");
    // z from its closed form: (1483 - 0) / (1.4826 x 1).
    let z = 1483.0 / 1.4826;
    assert!((found[0].z - z).abs() < 1e-9 * z, "{} vs {z}", found[0].z);
    assert_eq!((found[0].sample, found[0].value), (6, offset + 1483.0));
}
