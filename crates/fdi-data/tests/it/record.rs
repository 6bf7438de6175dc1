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
