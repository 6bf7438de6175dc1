//! MATLAB level 5 MAT-files (v6 uncompressed, v7 compressed) written by SciPy
//! (fixtures/mat/make_fixtures.py), read and compared sample by sample with the signals they
//! hold (restated in `npy.rs`); and bad files, each refused with one typed error.

use std::path::PathBuf;

use fdi_data::{ArrayProblem, DataError, Format, ReadOptions, Role, TestRecord, read_file};

use crate::npy::{DT, assert_signals, column, floats, integers, options, problem};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/mat")
        .join(name)
}

fn read(name: &str, options: &ReadOptions) -> Result<TestRecord, DataError> {
    read_file(&fixture(name), options, 0)
}

fn mat_problem(name: &str, options: &ReadOptions) -> ArrayProblem {
    problem(
        read(name, options).unwrap_err(),
        &fixture(name),
        Format::Mat,
    )
}

#[test]
fn v6_and_v7_files_give_u_y_and_dt() {
    for name in ["test-v6.mat", "test-v7.mat"] {
        let record = read(name, &ReadOptions::default()).unwrap();
        assert_eq!(record.dt, DT, "{name}");
        // Measured: bit for bit (NumPy's sine and Rust's agree here); 1e-15 allows for a few
        // ulps where they do not.
        assert_signals(&record.inputs, &["u1", "u2"], 1e-15, name);
        assert_signals(&record.outputs, &["y1", "y2", "y3"], 1e-15, name);
    }
}

#[test]
fn row_vectors_and_channels_by_rows_are_read_along_the_samples() {
    let record = read("row-vectors.mat", &ReadOptions::default()).unwrap();
    assert_eq!(record.dt, DT);
    assert_signals(&record.inputs, &["u1"], 1e-15, "row-vectors.mat");
    assert_signals(&record.outputs, &["y1", "y2"], 1e-15, "row-vectors.mat");
}

#[test]
fn variables_are_named_by_the_options() {
    let given = options(Some(&["force"]), Some(&["acc1", "acc2"]), None);
    let record = read("named.mat", &given).unwrap();
    assert_eq!(record.dt, DT);
    assert_signals(&record.inputs, &["u1"], 1e-15, "named.mat");
    assert_signals(&record.outputs, &["y1", "y3"], 1e-15, "named.mat");
}

#[test]
fn every_numeric_class_is_read_exactly() {
    let classes = [
        "s", "int8", "uint8", "int16", "uint16", "uint32", "int64", "uint64",
    ];
    let record = read("classes.mat", &options(Some(&["d"]), Some(&classes), None)).unwrap();
    assert_eq!(record.dt, DT);
    assert_eq!(column(&record.inputs, 0), floats());
    for (j, class) in classes.iter().enumerate() {
        let expected = match *class {
            "s" => floats(),
            c => {
                let bits = c.trim_start_matches(|ch: char| ch.is_alphabetic());
                integers(bits.parse().unwrap(), !c.starts_with('u'))
            }
        };
        assert_eq!(column(&record.outputs, j), expected, "{class}");
    }
}

#[test]
fn a_complex_variable_is_refused_by_name() {
    let p = mat_problem("complex-y.mat", &ReadOptions::default());
    assert_eq!(
        p,
        ArrayProblem::NotNumeric {
            name: "y".into(),
            kind: "complex double".into()
        }
    );
}

#[test]
fn complex_char_struct_cell_and_sparse_variables_are_not_listed() {
    let p = mat_problem("no-y.mat", &ReadOptions::default());
    assert_eq!(
        p,
        ArrayProblem::Absent {
            name: "y".into(),
            role: Role::Output,
            available: vec!["u".into(), "dt".into()]
        }
    );
    let p = mat_problem("char-only.mat", &ReadOptions::default());
    assert_eq!(
        p,
        ArrayProblem::Absent {
            name: "u".into(),
            role: Role::Input,
            available: vec![]
        }
    );
}

#[test]
fn an_int32_variable_fails_the_whole_file_in_matfile() {
    // matfile 0.5 checks an int32 variable's data against uint32 and refuses the file; when a
    // release fixes it, this test fails and int32 joins `every_numeric_class_is_read_exactly`.
    let p = mat_problem("int32.mat", &ReadOptions::default());
    assert!(matches!(p, ArrayProblem::Malformed { .. }), "{p:?}");
}

/// The problem reading the first `len` bytes of fixture `name`.
fn cut(name: &str, len: usize) -> ArrayProblem {
    let bytes = std::fs::read(fixture(name)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cut.mat");
    std::fs::write(&path, &bytes[..len]).unwrap();
    let error = read_file(&path, &ReadOptions::default(), 0).unwrap_err();
    problem(error, &path, Format::Mat)
}

#[test]
fn a_truncated_mat_file_is_malformed_not_short_of_variables() {
    for name in ["test-v6.mat", "test-v7.mat"] {
        let full = std::fs::read(fixture(name)).unwrap().len();
        // Inside the header, inside the first tag, inside each variable, inside the last.
        for len in [
            0,
            20,
            127,
            131,
            135,
            136,
            1000,
            full / 2,
            full - 9,
            full - 1,
        ] {
            let p = cut(name, len);
            let ArrayProblem::Malformed { reason } = &p else {
                panic!("{name} cut at {len}: {p:?}");
            };
            let expected = match len {
                0..128 => "An error occurred while parsing the file",
                131 | 135 => "the file ends inside the tag of variable 1",
                136 | 1000 => "the file ends inside variable 1, which declares",
                _ if len == full - 1 => "the file ends inside variable 3, which declares",
                _ => "the file ends inside variable",
            };
            assert!(
                reason.starts_with(expected),
                "{name} cut at {len}: {reason}"
            );
        }
    }
}
