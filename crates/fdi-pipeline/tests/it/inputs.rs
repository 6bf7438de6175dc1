//! Bad CSV files, study files and settings: each gets one error naming what is wrong and where.

use std::fs;
use std::path::{Path, PathBuf};

use fdi_pipeline::{
    Columns, CsvDirectory, PipelineConfig, RecordSource, Silent, read_test, study::StudyConfig,
};

/// A valid record: 200 rows at 0.01 s, one input, two outputs.
pub fn good_csv() -> String {
    let mut text = String::from("time,u1,y1,y2\n");
    for k in 0..200 {
        let t = k as f64 * 0.01;
        text.push_str(&format!(
            "{t},{},{},{}\n",
            (3.0 * t).sin(),
            (5.0 * t).cos(),
            (0.1 * k as f64).sin()
        ));
    }
    text
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, bytes).unwrap();
    path
}

/// `text` with the line starting with `prefix` replaced by `line`.
fn replace_line(text: &str, prefix: &str, line: &str) -> String {
    text.lines()
        .map(|l| if l.starts_with(prefix) { line } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

fn read(path: &Path) -> Result<fdi_structure::TestRecord, String> {
    read_test(path, &Columns::default(), 0).map_err(|e| e.to_string())
}

#[test]
fn byte_order_marks_crlf_blank_lines_and_quotes_are_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let plain = read(&write(dir.path(), "plain.csv", good_csv().as_bytes())).unwrap();
    assert_eq!(plain.inputs.nrows(), 200);
    assert!((plain.dt - 0.01).abs() < 1e-12);
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend(good_csv().replace('\n', "\r\n").as_bytes());
    let quoted = good_csv()
        .replacen("time,u1,y1,y2", "\"time\", \"u1\" ,\"y1\",\"y2\"", 1)
        .replace("\n0.5,", "\n\n0.5,")
        + "\n\n";
    for (name, bytes) in [("bom-crlf.csv", bom), ("quoted.csv", quoted.into_bytes())] {
        let other = read(&write(dir.path(), name, &bytes)).unwrap();
        assert_eq!(other.inputs, plain.inputs, "{name}");
        assert_eq!(other.outputs, plain.outputs, "{name}");
        assert_eq!(other.dt, plain.dt, "{name}");
    }
    // Named columns in any order, extra columns ignored.
    let named = good_csv().replacen("time,u1,y1,y2", "t,force,acc_a,acc_b", 1);
    let path = write(dir.path(), "named.csv", named.as_bytes());
    let columns = Columns {
        inputs: Some(vec!["force".into()]),
        outputs: Some(vec!["acc_b".into(), "acc_a".into()]),
    };
    let swapped = read_test(&path, &columns, 0).unwrap();
    assert_eq!(swapped.outputs.col(0), plain.outputs.col(1));
}

#[test]
fn malformed_files_name_file_line_and_fault() {
    let dir = tempfile::tempdir().unwrap();
    let good = good_csv();
    let crlf = good.replace('\n', "\r\n");
    let mut non_utf8_cell = good.replace("\n0.3,", "\n0.3,\u{1}").into_bytes();
    let at = non_utf8_cell.iter().position(|b| *b == 1).unwrap();
    non_utf8_cell[at] = 0xFF;
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty.csv", Vec::new(), "empty.csv: the file is empty"),
        (
            "blank.csv",
            b"\n\n  \n".to_vec(),
            "blank.csv: the file is empty",
        ),
        (
            "header.csv",
            b"time,u1,y1\n".to_vec(),
            "header.csv: 0 data rows",
        ),
        (
            "one.csv",
            b"time,u1,y1\n0,1,2\n".to_vec(),
            "one.csv: 1 data rows; a test needs at least 2 samples",
        ),
        (
            "nul.csv",
            b"time,u1\x00\x00\x01".to_vec(),
            "nul.csv: the file holds binary data (NUL bytes)",
        ),
        (
            "latin1.csv",
            b"time,\xE9u1,y1\n0,1,2\n".to_vec(),
            "latin1.csv:1: the header is not UTF-8 text",
        ),
        (
            "cell.csv",
            non_utf8_cell,
            "cell.csv:32: column `u1` holds bytes that are not text",
        ),
        (
            "cr.csv",
            good.replace('\n', "\r").into_bytes(),
            "cr.csv: lines end in a bare CR",
        ),
        (
            "inf.csv",
            crlf.replace("\r\n0.2,", "\r\n0.2,inf,")
                .replace(",inf,0.", ",inf,")
                .into_bytes(),
            "inf.csv:22:",
        ),
        (
            "nan.csv",
            good.replace("\n0.07,", "\n0.07,NaN,1,2\n0.075,")
                .into_bytes(),
            "nan.csv:9: column `u1` holds NaN",
        ),
        (
            "word.csv",
            replace_line(&good, "0.11,", "0.11,x,1,2").into_bytes(),
            "word.csv:13: column `u1` holds 'x', not a number",
        ),
        (
            "ragged.csv",
            crlf.replace("\r\n0.12,", "\r\n0.12,1,").into_bytes(),
            "ragged.csv:14: 5 fields where the header has 4",
        ),
        (
            "short-row.csv",
            good.replace("\n0.13,", "\n0.13\n0.131,").into_bytes(),
            "short-row.csv:15: 1 fields where the header has 4",
        ),
        (
            "dup.csv",
            good.replacen("y2", "y1", 1).into_bytes(),
            "dup.csv:1: column y1 appears twice",
        ),
        (
            "gap-out.csv",
            good.replacen("y2", "y3", 1).into_bytes(),
            "gap-out.csv:1: column y2 is missing",
        ),
        (
            "no-u.csv",
            good.replacen("u1", "v1", 1).into_bytes(),
            "no-u.csv:1: no input columns (u1, u2, ...)",
        ),
        (
            "two-times.csv",
            good.replacen("u1", "t", 1).into_bytes(),
            "two-times.csv:1: the header has two time columns",
        ),
        (
            "repeat.csv",
            crlf.replace("\r\n0.05,", "\r\n0.04,").into_bytes(),
            "repeat.csv:7: the time column does not increase: 0.04 s after 0.04 s",
        ),
        (
            "jump.csv",
            crlf.replace("\r\n1.5,", "\r\n1.505,").into_bytes(),
            "jump.csv:152: the time column is not uniform: a step of",
        ),
    ];
    for (name, bytes, needle) in cases {
        let err = read(&write(dir.path(), name, &bytes)).unwrap_err();
        assert!(
            err.contains(needle),
            "{name}: expected '{needle}' in: {err}"
        );
        assert!(!err.contains('\n'), "{name}: one line: {err}");
    }
    let err = read(&dir.path().join("absent.csv")).unwrap_err();
    assert!(err.contains("absent.csv: cannot read"), "{err}");
}

/// Writes `record` as a CSV file.
fn write_record(path: &Path, dt: f64, record: &fdi_structure::TestRecord) {
    let (r, m) = (record.inputs.ncols(), record.outputs.ncols());
    let mut text = String::from("time");
    (1..=r).for_each(|j| text.push_str(&format!(",u{j}")));
    (1..=m).for_each(|i| text.push_str(&format!(",y{i}")));
    text.push('\n');
    for k in 0..record.inputs.nrows() {
        text.push_str(&format!("{}", k as f64 * dt));
        (0..r).for_each(|j| text.push_str(&format!(",{}", record.inputs[(k, j)])));
        (0..m).for_each(|i| text.push_str(&format!(",{}", record.outputs[(k, i)])));
        text.push('\n');
    }
    fs::write(path, text).unwrap();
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
    let pipeline = PipelineConfig::default().check().unwrap();
    let source = CsvDirectory::open(dir.path(), Columns::default()).unwrap();
    assert_eq!(source.len(), 4);
    let err = pipeline.baseline(&source, &Silent).unwrap_err().to_string();
    assert!(
        err.contains("t2.csv has sample interval 0.025 s") && err.contains("t0.csv has 0.02 s"),
        "{err}"
    );
    // A file with one output fewer.
    let test = simulator.simulate(2);
    let fewer = fdi_structure::TestRecord {
        outputs: test.outputs.as_ref().subcols(0, 4).to_owned(),
        ..test
    };
    write_record(&dir.path().join("t2.csv"), 0.02, &fewer);
    let err = pipeline.baseline(&source, &Silent).unwrap_err().to_string();
    assert!(
        err.contains("t2.csv has 3 inputs and 4 outputs, ") && err.contains("t0.csv has 3 and 5"),
        "{err}"
    );
    // No CSV files at all.
    let empty = tempfile::tempdir().unwrap();
    fs::write(empty.path().join("notes.txt"), "not data").unwrap();
    let err = CsvDirectory::open(empty.path(), Columns::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("no .csv files in the directory"), "{err}");
}

#[test]
fn study_files_are_validated_on_load() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let text = fs::read_to_string(dir.join("table2.toml")).unwrap();
    assert!(StudyConfig::from_toml_str(&text, &dir).is_ok());
    let cases = [
        (text.replacen("seed", "sede", 1), "unknown field `sede`"),
        (
            text.replacen("[simulation]", "[simulation]\nrate = 50", 1),
            "unknown field `rate`",
        ),
        (
            text.replacen("dt = 0.02", "dt = 0.0", 1),
            "[simulation]: dt must be positive, got 0",
        ),
        (
            text.replacen("realizations = 100", "realizations = 2", 1),
            "realizations is 2; the statistics need at least 3",
        ),
        (
            text.replacen("system = \"multi\"", "system = \"four\"", 1),
            "uses unknown system 'four'",
        ),
        (
            text.replacen("\"sensor:1:gain=0.2\"", "\"sensr:1:gain=0.2\"", 1),
            "case sensor_damaged: fault 'sensr:1:gain=0.2'",
        ),
        (
            text.replacen("noise = ", "noise = -", 1),
            "noise must be finite and non-negative",
        ),
    ];
    for (text, needle) in cases {
        let err = StudyConfig::from_toml_str(&text, &dir)
            .unwrap_err()
            .to_string();
        assert!(err.contains(needle), "expected '{needle}' in: {err}");
    }
    let path = dir.join("table2.toml");
    assert!(StudyConfig::from_file(&path).is_ok());
}

#[test]
fn pipeline_settings_reject_unknown_keys_and_bad_values() {
    let err = PipelineConfig::from_toml_str("[identification]\nalfa = 3\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field `alfa`"), "{err}");
    let err = PipelineConfig::from_toml_str("[thresholds]\nf_chg = -1.0\n")
        .unwrap()
        .check()
        .unwrap_err()
        .to_string();
    assert!(err.contains("f_chg"), "{err}");
    let err = PipelineConfig::from_toml_str("[preparation]\nsegments = 0\n")
        .unwrap()
        .check()
        .unwrap_err()
        .to_string();
    assert!(err.contains("segments must be at least 1"), "{err}");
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
    let pipeline = config.check().unwrap();
    let baseline = pipeline.baseline(&tests(0), &Silent).unwrap();
    let healthy = pipeline.diagnose(&baseline, &tests(100), &Silent).unwrap();
    assert_eq!(healthy.diagnosis.class, fdi_expert::Class::Healthy);
    for value in [0.0, 2.5] {
        let report = pipeline
            .diagnose(&baseline, &stuck(tests(100), value), &Silent)
            .unwrap();
        assert_eq!(report.diagnosis.class, fdi_expert::Class::Sensor, "{value}");
        assert_eq!(report.diagnosis.sensor, Some(2), "{value}");
        assert!(
            report
                .warnings
                .iter()
                .any(|w| w.starts_with("current output 3 is constant")),
            "{:?}",
            report.warnings
        );
    }
    let err = pipeline
        .baseline(&stuck(tests(0), 0.0), &Silent)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("output 3 is identically zero")
            && err.contains("a baseline needs every channel working"),
        "{err}"
    );
}
