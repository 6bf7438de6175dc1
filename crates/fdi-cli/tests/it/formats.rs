//! Every supported format through the commands: test files written by independent writers
//! (numpy, scipy.io.savemat, pyuff; fixtures/formats/make_fixtures.py) from the CSV examples
//! give the diagnosis and identification the CSV files give, value for value.

use std::fs;
use std::path::Path;

use crate::common::*;

/// The JSON report of `fdi diagnose` of `current` against `healthy`, without the two
/// directory names.
fn report(healthy: &Path, current: &Path, extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("r.json");
    let args = [
        &[
            "diagnose",
            "--healthy",
            arg(healthy),
            "--current",
            arg(current),
            "--json",
            arg(&json),
            "--quiet",
        ][..],
        extra,
    ]
    .concat();
    succeeded(fdi(&args, None));
    let mut v = read_json(&json);
    let settings = v["settings"].as_object_mut().unwrap();
    assert!(settings.remove("healthy").is_some() && settings.remove("current").is_some());
    v
}

#[test]
fn directories_mixing_every_format_diagnose_as_their_csv_files_do() {
    let csv = report(
        &fixture("examples/healthy"),
        &fixture("examples/sensor-2-damaged"),
        &[],
    );
    // healthy: .npz, v7 .mat, binary 58b, semicolons with decimal commas, v5 .mat holding
    // channels x samples; current: ASCII 58 in another channel order, stored .npz with `t`.
    let mixed = report(
        &fixture("formats/healthy"),
        &fixture("formats/sensor-2-damaged"),
        &[],
    );
    assert_eq!(mixed, csv);
    assert_eq!(csv["diagnosis"]["class"], "sensor");
    assert_eq!(csv["diagnosis"]["sensor"], 2);
}

#[test]
fn a_baseline_remembers_how_its_files_were_read() {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("b.json");
    let out = baseline_run(&fixture("formats/healthy"), &base, &["--quiet"]);
    let text = stderr(&out);
    assert!(out.status.success(), "{text}");
    // The Universal File's channels and units are reported.
    assert!(
        text.contains("inputs 1+Z (excitation force, N), 2+Z (excitation force, N)")
            && text.contains("outputs 11+Z (acceleration, m/s^2)"),
        "{text}"
    );
    let stored = read_json(&base);
    assert_eq!(stored["reading"]["inputs"], serde_json::Value::Null);
    let json = dir.path().join("r.json");
    let v = diagnose(&base, &fixture("formats/sensor-2-damaged"), &json);
    assert_eq!(v["diagnosis"]["sensor"], 2);
    // Other channels than the baseline's are refused.
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            arg(&base),
            "--current",
            arg(&fixture("formats/sensor-2-damaged")),
            "--outputs",
            "11+Z,12+Z",
            "--quiet",
        ],
        None,
    );
    assert_one_line_error(&out, "give the same --inputs and --outputs");
}

/// `fdi identify` of `data` with `extra`, the record's name line left out (`--wide`, so that
/// it is one line however long the name).
fn identify(data: &Path, extra: &[&str]) -> String {
    let text = fdi_ok(&[&["identify", "--wide", "--data", arg(data)], extra].concat());
    text.lines()
        .filter(|l| !l.contains(arg(data)))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_numpy_matrix_with_numbered_columns_identifies_as_its_csv_file() {
    let csv = identify(&fixture("examples/healthy/test-001.csv"), &[]);
    let npy = fixture("formats/npy/test-001.npy");
    assert!(csv.contains("order 10"), "{csv}");
    assert_eq!(
        identify(&npy, &["--inputs", "1,2,3", "--sample-rate", "50"]),
        csv
    );
    assert_eq!(identify(&npy, &["--inputs", "1,2,3", "--dt", "0.02"]), csv);
    let out = fdi(&["identify", "--data", arg(&npy), "--dt", "0.02"], None);
    assert_one_line_error(&out, "needs --inputs (column numbers from 1)");
    let out = fdi(
        &[
            "identify",
            "--data",
            arg(&npy),
            "--inputs",
            "1,9",
            "--dt",
            "0.02",
        ],
        None,
    );
    assert_one_line_error(&out, "'9' is not a column number from 1 to 8");
}

#[test]
fn convert_writes_csv_and_npz_that_read_back_to_the_same_test() {
    let dir = tempfile::tempdir().unwrap();
    let uff = fixture("formats/healthy/test-003.uff");
    let expected = identify(&fixture("examples/healthy/test-003.csv"), &[]);
    for name in ["t.csv", "t.npz"] {
        let out = dir.path().join(name);
        let text = fdi_ok(&["convert", arg(&uff), arg(&out)]);
        assert!(
            text.contains("500 samples, 3 inputs, 5 outputs, dt 0.02 s"),
            "{text}"
        );
        assert_eq!(identify(&out, &[]), expected, "{name}");
    }
    let out = fdi(
        &["convert", arg(&uff), arg(&dir.path().join("t.xlsx"))],
        None,
    );
    assert_one_line_error(&out, "the output must end in .csv or .npz");
    assert!(!dir.path().join("t.xlsx").exists());
}

#[test]
fn files_of_no_readable_format_are_named_with_what_they_are() {
    let dir = tempfile::tempdir().unwrap();
    let healthy = dir.path().join("h");
    fs::create_dir(&healthy).unwrap();
    for entry in fs::read_dir(fixture("examples/healthy")).unwrap() {
        let path = entry.unwrap().path();
        fs::copy(&path, healthy.join(path.file_name().unwrap())).unwrap();
    }
    let mut v73 = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Thu Dec 17".to_vec();
    v73.resize(512, 0);
    let bad = write_file(&healthy, "test-006.mat", &v73);
    let out = baseline_run(&healthy, &dir.path().join("b.json"), &["--quiet"]);
    assert_one_line_error(
        &out,
        &format!("{}: a MATLAB v7.3 MAT-file (HDF5)", bad.display()),
    );
    fs::remove_file(&bad).unwrap();
    let npz = write_file(
        &healthy,
        "test-006.npz",
        b"PK\x03\x04 not really a zip archive",
    );
    let out = baseline_run(&healthy, &dir.path().join("b.json"), &["--quiet"]);
    assert_one_line_error(&out, &format!("{} (NumPy .npz): ", npz.display()));
}
