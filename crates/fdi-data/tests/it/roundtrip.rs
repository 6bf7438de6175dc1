//! What `to_csv` writes, `read_file` reads back bit for bit.

use faer::Mat;
use fdi_data::{ReadOptions, TestRecord, read_file, to_csv};
use proptest::prelude::*;

fn record(samples: usize, inputs: usize, outputs: usize, values: &[f64], dt: f64) -> TestRecord {
    let at = |k: usize| values[k % values.len()] * (1.0 + k as f64 * 1e-3);
    TestRecord {
        index: 0,
        dt,
        inputs: Mat::from_fn(samples, inputs, |k, j| at(k * 7 + j)),
        outputs: Mat::from_fn(samples, outputs, |k, i| -at(k * 11 + i + 3)),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn records_read_back_exactly(
        samples in 2usize..60,
        inputs in 1usize..4,
        outputs in 1usize..6,
        values in proptest::collection::vec(-1e12f64..1e12, 1..20),
        dt in 1e-5f64..1.0,
    ) {
        let written = record(samples, inputs, outputs, &values, dt);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        std::fs::write(&path, to_csv(&written, None)).unwrap();
        let read = read_file(&path, &ReadOptions::default(), 5).unwrap();
        prop_assert_eq!(read.index, 5);
        prop_assert_eq!(&read.inputs, &written.inputs);
        prop_assert_eq!(&read.outputs, &written.outputs);
        // The time column holds k dt as printed; the interval comes back to rounding.
        prop_assert!((read.dt - dt).abs() <= 1e-12 * dt, "{} vs {}", read.dt, dt);
    }
}

#[test]
fn fixed_digits_round_to_that_many_significant_digits() {
    let written = record(3, 1, 1, &[std::f64::consts::PI, -2.0 / 3.0], 0.5);
    let text = to_csv(&written, Some(4));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,u1,y1"));
    assert_eq!(lines.next(), Some("0,3.142e0,6.687e-1"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    std::fs::write(&path, &text).unwrap();
    let read = read_file(&path, &ReadOptions::default(), 0).unwrap();
    for k in 0..3 {
        let (a, b) = (read.inputs[(k, 0)], written.inputs[(k, 0)]);
        assert!((a - b).abs() <= 5e-4 * b.abs(), "{a} vs {b}");
    }
}

#[test]
fn records_in_memory_are_a_source() {
    use fdi_data::{DataError, RecordSource};
    let records = vec![record(3, 1, 1, &[1.0], 0.1), record(4, 1, 1, &[2.0], 0.1)];
    // Through the trait (the inherent `len` and `is_empty` of Vec and slices would shadow it).
    let source: &dyn RecordSource = &records;
    assert_eq!(source.len(), 2);
    assert!(!source.is_empty());
    assert!((&Vec::<TestRecord>::new() as &dyn RecordSource).is_empty());
    let slice = records.as_slice();
    assert_eq!(RecordSource::len(slice), 2);
    assert!(!RecordSource::is_empty(slice));
    assert!(RecordSource::is_empty(&records[..0]));
    assert_eq!(records.load(1).unwrap().samples(), 4);
    assert_eq!(records.name(1), "test 2");
    let e = records.load(2).unwrap_err();
    assert!(matches!(e, DataError::NoTest { index: 2, count: 2 }));
    assert_eq!(e.to_string(), "no test 3 (the source holds 2)");
}
