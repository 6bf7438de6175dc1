//! The false-alarm estimate and the calibrated thresholds through the whole pipeline.

use fdi_expert::{Class, Thresholds};
use fdi_pipeline::{Baseline, Pipeline, PipelineConfig, Silent, SimulatedSource, ThresholdSource};
use fdi_structure::{Excitation, Model, SimulationParams, Simulator};

fn simulator(faults: &[&str]) -> Simulator {
    crate::common::five_dof_with(faults, 11)
}

fn calibrated_pipeline(rate: Option<f64>) -> Pipeline {
    let mut config = PipelineConfig::default();
    config.calibration.false_alarm_rate = rate;
    Pipeline::new(config).unwrap()
}

fn baseline(pipeline: &Pipeline, tests: usize) -> Baseline {
    pipeline
        .baseline(&SimulatedSource::new(&simulator(&[]), 0, tests), &Silent)
        .unwrap()
}

#[test]
fn calibrated_thresholds_are_stored_used_and_reported() {
    let pipeline = calibrated_pipeline(Some(0.05));
    let b = baseline(&pipeline, 20);
    let sizes: Vec<usize> = b.calibration.samples.iter().map(|s| s.current).collect();
    assert_eq!(sizes, [1, 3, 10]);
    // Leave-one-out is enumerated (20 sets), the others drawn: 100, and 200 where 5 % is
    // calibrated.
    let draws: Vec<usize> = b
        .calibration
        .samples
        .iter()
        .map(|s| s.draws.len())
        .collect();
    assert_eq!(draws, [20, 100, 200]);
    let cal = b
        .calibration
        .calibrated
        .clone()
        .expect("C(20, 10) sets support 5 %");
    assert_eq!(cal.keys, ["f_chg", "gain_deviation", "misfit_chg"]);
    assert!(cal.rate <= 0.05 && cal.rate >= 0.04, "{}", cal.rate);
    assert_eq!(cal.current, 10);
    // The calibration only moves the failure test's limits.
    assert_eq!(cal.thresholds.c_disrow_peak, 10.0);
    assert_eq!(cal.thresholds.dead_gain, 0.1);
    // A fresh healthy set of 10 is diagnosed with them, and told their rate.
    let healthy = simulator(&[]);
    let fresh = SimulatedSource::new(&healthy, 100, 10);
    let report = pipeline.diagnose(&b, &fresh, &Silent).unwrap();
    assert_eq!(report.false_alarm.thresholds, ThresholdSource::Calibrated);
    assert_eq!(report.config.thresholds, cal.thresholds);
    assert_eq!(report.false_alarm.pseudo_current, Some(10));
    assert_eq!(report.false_alarm.rate, Some(cal.rate));
    assert!(!report.false_alarm.too_high);
    // A damaged sensor is still found.
    let faulty = simulator(&["sensor:2:gain=0.5"]);
    let report = pipeline
        .diagnose(&b, &SimulatedSource::new(&faulty, 200, 10), &Silent)
        .unwrap();
    assert_eq!(
        (report.diagnosis.class, report.diagnosis.sensor),
        (Class::Sensor, Some(1))
    );
    // Thresholds given win over the calibrated ones.
    let given = PipelineConfig {
        thresholds: Thresholds {
            f_chg: 20.0,
            ..Thresholds::default()
        },
        ..PipelineConfig::default()
    };
    let report = Pipeline::new(given.clone())
        .unwrap()
        .diagnose(&b, &fresh, &Silent)
        .unwrap();
    assert_eq!(report.false_alarm.thresholds, ThresholdSource::Configured);
    assert_eq!(report.config.thresholds, given.thresholds);
}

#[test]
fn the_paper_thresholds_rate_is_estimated_without_calibrating() {
    let pipeline = calibrated_pipeline(None);
    let b = baseline(&pipeline, 8);
    assert!(b.calibration.calibrated.is_none() && b.calibration.not_calibrated.is_none());
    let sizes: Vec<usize> = b.calibration.samples.iter().map(|s| s.current).collect();
    assert_eq!(sizes, [1, 3]);
    // Two current tests: the estimate is that of one (the largest size not above two).
    let report = pipeline
        .diagnose(&b, &SimulatedSource::new(&simulator(&[]), 100, 2), &Silent)
        .unwrap();
    let f = &report.false_alarm;
    assert_eq!(
        (f.thresholds, f.pseudo_current, f.pseudo_healthy),
        (ThresholdSource::Configured, Some(1), Some(7))
    );
    assert_eq!(f.draws, 8);
    assert_eq!(f.level, 0.05);
}

#[test]
fn too_few_healthy_realizations_are_said_and_keep_the_paper_thresholds() {
    // Three realizations cannot be split; a rate asked for cannot be calibrated.
    let pipeline = calibrated_pipeline(Some(0.05));
    let b = baseline(&pipeline, 3);
    assert!(b.calibration.samples.is_empty() && b.calibration.calibrated.is_none());
    assert!(
        b.warnings.iter().any(|w| w.contains("not calibrated")),
        "{:?}",
        b.warnings
    );
    let report = pipeline
        .diagnose(&b, &SimulatedSource::new(&simulator(&[]), 100, 3), &Silent)
        .unwrap();
    assert!(report.false_alarm.too_high && report.false_alarm.rate.is_none());
    assert_eq!(report.config.thresholds, Thresholds::default());
    assert!(
        report
            .warnings
            .iter()
            .any(|w| w.contains("3 healthy realizations are too few") && w.contains("--augment")),
        "{:?}",
        report.warnings
    );
}

#[test]
fn the_calibration_does_not_depend_on_the_thread_count() {
    let pipeline = calibrated_pipeline(Some(0.05));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let b = pool.install(|| baseline(&pipeline, 12));
        serde_json::to_string(&b.calibration).unwrap()
    };
    assert!(
        run(1) == run(2),
        "the calibration differs between 1 and 2 threads"
    );
}

/// Healthy current data recorded with half the record length, or with fewer tests, than the
/// baseline's stay healthy with the paper's thresholds. Thresholds calibrated for sets like
/// the baseline's tests are not held to that (docs/detectability.md): the diagnosis of the 3
/// tests reads its false-alarm rate at its own size.
#[test]
fn shorter_records_and_fewer_tests_do_not_alarm_with_the_paper_thresholds() {
    let pipeline = calibrated_pipeline(None);
    let b = baseline(&pipeline, 20);
    let short = {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/models/five-dof.toml");
        let params = SimulationParams {
            dt: 0.02,
            samples: 1000,
            excitation: Excitation::WhiteNoise,
            noise_level: 0.05,
            seed: 11,
        };
        Simulator::new(&Model::from_file(path).unwrap(), &[], params).unwrap()
    };
    let healthy = simulator(&[]);
    for (what, source, size) in [
        ("half the record", SimulatedSource::new(&short, 300, 10), 10),
        ("3 tests", SimulatedSource::new(&healthy, 400, 3), 3),
    ] {
        let report = pipeline.diagnose(&b, &source, &Silent).unwrap();
        let d = &report.diagnosis;
        assert_eq!(d.class, Class::Healthy, "{what}: {:?}", d.trace);
        assert_eq!(report.false_alarm.pseudo_current, Some(size), "{what}");
    }
}
