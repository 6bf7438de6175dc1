//! Data sets that disagree, bad study files and settings: each gets one error naming what is
//! wrong and where (the CSV reader's own errors are tested in `fdi-data`).

use std::fs;
use std::path::{Path, PathBuf};

use fdi_pipeline::{
    DataDirectory, Pipeline, PipelineConfig, PipelineError, ReadOptions, RecordSource,
    SettingProblem, Side, Silent, study::StudyConfig,
};

/// Writes `record` as a CSV file, claiming sample interval `dt`.
fn write_record(path: &Path, dt: f64, record: &fdi_data::TestRecord) {
    let claimed = fdi_data::TestRecord {
        dt,
        ..record.clone()
    };
    fs::write(path, fdi_data::to_csv(&claimed, None)).unwrap();
}

#[test]
fn a_directory_must_agree_on_sample_interval_and_channels() {
    use fdi_structure::{Excitation, Model, SimulationParams, Simulator};
    let model = Model::from_file(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/models/five-dof.toml"),
    )
    .unwrap();
    let simulator = Simulator::new(
        &model,
        &[],
        SimulationParams {
            dt: 0.02,
            samples: 1500,
            excitation: Excitation::WhiteNoise,
            noise_level: 0.05,
            seed: 9,
        },
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    for k in 0..4 {
        let test = simulator.simulate(k);
        // The third file claims another sample interval.
        let dt = if k == 2 { 0.025 } else { 0.02 };
        write_record(&dir.path().join(format!("t{k}.csv")), dt, &test);
    }
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    let source = DataDirectory::open(dir.path(), ReadOptions::default()).unwrap();
    assert_eq!(source.len(), 4);
    let err = pipeline.baseline(&source, &Silent).unwrap_err();
    assert!(
        matches!(
            &err,
            PipelineError::IntervalsDiffer { side: Side::Healthy, name, dt, first, first_dt }
                if name.ends_with("t2.csv") && *dt == 0.025
                    && first.ends_with("t0.csv") && *first_dt == 0.02
        ),
        "{err}"
    );
    // A file with one output fewer.
    let test = simulator.simulate(2);
    let fewer = fdi_structure::TestRecord {
        outputs: test.outputs.as_ref().subcols(0, 4).to_owned(),
        ..test
    };
    write_record(&dir.path().join("t2.csv"), 0.02, &fewer);
    let err = pipeline.baseline(&source, &Silent).unwrap_err();
    assert!(
        matches!(
            &err,
            PipelineError::ChannelsDiffer { side: Side::Healthy, name, inputs: 3, outputs: 4,
                first, first_inputs: 3, first_outputs: 5 }
                if name.ends_with("t2.csv") && first.ends_with("t0.csv")
        ),
        "{err}"
    );
    // No test file of any format.
    let empty = tempfile::tempdir().unwrap();
    fs::write(empty.path().join("notes.md"), "not data").unwrap();
    let err = DataDirectory::open(empty.path(), ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no test files in the directory (looked for .csv, .txt"),
        "{err}"
    );
}

#[test]
fn study_files_are_validated_on_load() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let text = fs::read_to_string(dir.join("table2.toml")).unwrap();
    assert!(StudyConfig::from_toml_str(&text, &dir).is_ok());
    let load = |from: &str, to: &str| {
        StudyConfig::from_toml_str(&text.replacen(from, to, 1), &dir).unwrap_err()
    };
    // Typos and text forms are refused by the TOML reader, which locates them.
    for (from, to, needle) in [
        ("seed", "sede", "unknown field `sede`"),
        (
            "[simulation]",
            "[simulation]\nrate = 50",
            "unknown field `rate`",
        ),
        (
            "\"sensor:1:gain=0.2\"",
            "\"sensr:1:gain=0.2\"",
            "sensr:1:gain=0.2",
        ),
        ("excitation = \"white\"", "excitation = \"whyte\"", "whyte"),
    ] {
        let err = load(from, to);
        assert!(
            matches!(&err, PipelineError::Toml { error, .. } if error.line.is_some()
                && error.message.contains(needle)),
            "expected '{needle}' in: {err}"
        );
    }
    // Values out of range: the key, the rule and where.
    let err = load("dt = 0.02", "dt = 0.0");
    let PipelineError::Within { context, error } = &err else {
        panic!("{err}");
    };
    assert_eq!(context, "[simulation]");
    assert!(matches!(
        **error,
        PipelineError::Setting { key: "dt", problem: SettingProblem::NotPositive { found } }
            if found == 0.0
    ));
    assert!(matches!(
        load("realizations = 100", "realizations = 2"),
        PipelineError::Setting {
            key: "realizations",
            problem: SettingProblem::AtLeast { min: 3, found: 2 }
        }
    ));
    assert!(matches!(
        load("system = \"multi\"", "system = \"four\""),
        PipelineError::UnknownSystem { system, .. } if system == "four"
    ));
    let err = load("noise = ", "noise = -");
    assert!(
        matches!(&err, PipelineError::Within { error, .. } if matches!(**error,
            PipelineError::Setting { key: "noise", problem: SettingProblem::Negative { .. } })),
        "{err}"
    );
    let path = dir.join("table2.toml");
    assert!(StudyConfig::from_file(&path).is_ok());
}

#[test]
fn pipeline_settings_reject_unknown_keys_and_bad_values() {
    let err = PipelineConfig::from_toml_str("[identification]\nalfa = 3\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field `alfa`"), "{err}");
    let err = Pipeline::new(PipelineConfig::from_toml_str("[thresholds]\nf_chg = -1.0\n").unwrap())
        .unwrap_err();
    assert!(
        matches!(
            err,
            PipelineError::Expert(fdi_expert::ExpertError::Threshold { name: "f_chg", value }) if value == -1.0
        ),
        "{err}"
    );
    let err =
        Pipeline::new(PipelineConfig::from_toml_str("[preparation]\nsegments = 0\n").unwrap())
            .unwrap_err();
    assert!(
        matches!(
            err,
            PipelineError::Setting {
                key: "segments",
                problem: SettingProblem::AtLeast { min: 1, found: 0 }
            }
        ),
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "invalid settings: segments must be at least 1, got 0"
    );
    let err = fdi_expert::Thresholds::from_toml_str("a_dis_chg = 10.0\nb_dis = 3.0\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("b_dis"), "{err}");
}

#[test]
fn stuck_sensors_in_impulse_tests_are_diagnosed_in_current_data_and_refused_in_healthy() {
    use fdi_structure::{Actuator, Excitation, Model, SimulationParams, Simulator, TestRecord};
    let five = Model::from_file(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/models/five-dof.toml"),
    )
    .unwrap();
    // One impulse input at mass 1, as in the paper's frame experiment.
    let model = five
        .with_actuators(vec![Actuator {
            name: "f1".into(),
            weights: vec![1.0, 0.0, 0.0, 0.0, 0.0],
        }])
        .unwrap();
    let params = SimulationParams {
        dt: 0.02,
        samples: 200,
        excitation: Excitation::Impulse { actuator: None },
        noise_level: 0.02,
        seed: 3,
    };
    let simulator = Simulator::new(&model, &[], params).unwrap();
    let tests = |first: u64| -> Vec<TestRecord> {
        (first..first + 8).map(|k| simulator.simulate(k)).collect()
    };
    let stuck = |mut records: Vec<TestRecord>, value: f64| {
        for r in &mut records {
            r.outputs.col_mut(2).fill(value);
        }
        records
    };
    let mut config = PipelineConfig::default();
    config.identification.markov = fdi_pipeline::MarkovMethod::Impulse;
    let pipeline = Pipeline::new(config).unwrap();
    let baseline = pipeline.baseline(&tests(0), &Silent).unwrap();
    let healthy = pipeline.diagnose(&baseline, &tests(100), &Silent).unwrap();
    assert_eq!(healthy.diagnosis.class, fdi_expert::Class::Healthy);
    for value in [0.0, 2.5] {
        let report = pipeline
            .diagnose(&baseline, &stuck(tests(100), value), &Silent)
            .unwrap();
        assert_eq!(report.diagnosis.class, fdi_expert::Class::Sensor, "{value}");
        assert_eq!(report.diagnosis.sensor, Some(2), "{value}");
        let constant = |w: &String| w.starts_with("current output 3 is constant");
        assert!(
            report.warnings.iter().any(constant),
            "{value}: {:?}",
            report.warnings
        );
    }
    let err = pipeline
        .baseline(&stuck(tests(0), 0.0), &Silent)
        .unwrap_err();
    assert!(
        matches!(
            &err,
            PipelineError::Record {
                side: Side::Healthy,
                problem: fdi_pipeline::RecordProblem::HealthyChannel { .. },
                ..
            }
        ),
        "{err}"
    );
    let text = err.to_string();
    assert!(text.contains("output 3 is identically zero"), "{text}");
}
