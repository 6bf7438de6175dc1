//! NumPy arrays (`.npy`, `.npz`) written by NumPy itself (fixtures/npy/make_fixtures.py), read
//! and compared sample by sample with the signals they hold; bad files, each refused with one
//! typed error; and `to_npz`, read back exactly.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use faer::Mat;
use fdi_data::{ArrayProblem, Columns, CsvProblem, DataError, ReadOptions, Role, TestRecord};
use fdi_data::{read_file, to_npz};
use proptest::prelude::*;

/// The fixtures' sample interval (s) and samples.
pub const DT: f64 = 1.0 / 512.0;
pub const N: usize = 200;

/// A signal of make_fixtures.py at time `t`, and its amplitude (for the tolerance's floor).
pub fn signal(name: &str, t: f64) -> (f64, f64) {
    match name {
        "u1" => (10.0 * (2.0 * PI * 5.0 * t).sin(), 10.0),
        "u2" => (4.0 * (2.0 * PI * 12.0 * t).cos(), 4.0),
        "y1" => (0.5 * (2.0 * PI * 20.0 * t).sin() + 0.1, 0.6),
        "y2" => (1e-3 * (2.0 * PI * 7.5 * t + 0.3).sin(), 1e-3),
        "y3" => (2.0 * (2.0 * PI * 31.0 * t).cos() * (-t).exp(), 2.0),
        _ => panic!("no signal {name}"),
    }
}

/// The pattern of `dtypes.npz` and `classes.mat`: (k M + C) mod 2^bits, less 2^(bits - 1) when
/// signed, as f64 (rounded as NumPy's astype(float) rounds).
pub fn integers(bits: u32, signed: bool) -> Vec<f64> {
    const M: u128 = 0x9E37_79B9_7F4A_7C15;
    let modulus = 1u128 << bits;
    (0..64u128)
        .map(|k| {
            let v = (k * M + 12345) % modulus;
            if signed {
                (v as i128 - (modulus / 2) as i128) as f64
            } else {
                v as f64
            }
        })
        .collect()
}

/// The floats of `dtypes.npz` and `classes.mat`, exact in float32.
pub fn floats() -> Vec<f64> {
    (0..64)
        .map(|k| ((37 * k) % 1000 - 500) as f64 / 8.0)
        .collect()
}

/// Every sample of column `j` of `mat` against signal `name`, within `relative` of the value
/// plus `relative` of the amplitude (NumPy's sine and Rust's differ in their last bits).
pub fn assert_signal(mat: &Mat<f64>, j: usize, name: &str, relative: f64, what: &str) {
    assert_eq!(mat.nrows(), N, "{what}");
    for k in 0..N {
        let (exact, amplitude) = signal(name, k as f64 * DT);
        let got = mat[(k, j)];
        assert!(
            (got - exact).abs() <= relative * (exact.abs() + amplitude),
            "{what}: {name} sample {k}: {got} where the signal is {exact}"
        );
    }
}

/// Every column of `mat` against the signals `names`, in order.
pub fn assert_signals(mat: &Mat<f64>, names: &[&str], relative: f64, what: &str) {
    assert_eq!(mat.ncols(), names.len(), "{what}");
    for (j, name) in names.iter().enumerate() {
        assert_signal(mat, j, name, relative, what);
    }
}

/// Column `j` of `mat`.
pub fn column(mat: &Mat<f64>, j: usize) -> Vec<f64> {
    mat.col(j).iter().copied().collect()
}

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/npy")
        .join(name)
}

/// Options naming the inputs and outputs (`None`: the defaults) and the interval.
pub fn options(inputs: Option<&[&str]>, outputs: Option<&[&str]>, dt: Option<f64>) -> ReadOptions {
    let list = |l: Option<&[&str]>| l.map(|l| l.iter().map(|s| s.to_string()).collect());
    ReadOptions {
        columns: Columns {
            inputs: list(inputs),
            outputs: list(outputs),
        },
        dt,
        ..ReadOptions::default()
    }
}

fn read(name: &str, options: &ReadOptions) -> Result<TestRecord, DataError> {
    read_file(&fixture(name), options, 0)
}

/// The array problem of an error (and that it names the file and format).
pub fn problem(error: DataError, path: &Path, format: fdi_data::Format) -> ArrayProblem {
    match error {
        DataError::Array {
            path: p,
            format: f,
            problem,
        } => {
            assert_eq!(p, path);
            assert_eq!(f, format);
            problem
        }
        other => panic!("not an array error: {other}"),
    }
}

fn npz_problem(name: &str, options: &ReadOptions) -> ArrayProblem {
    problem(
        read(name, options).unwrap_err(),
        &fixture(name),
        fdi_data::Format::Npz,
    )
}

fn npy_problem(name: &str, options: &ReadOptions) -> ArrayProblem {
    problem(
        read(name, options).unwrap_err(),
        &fixture(name),
        fdi_data::Format::Npy,
    )
}

#[test]
fn float64_matrices_in_either_byte_order_are_read_by_column_number() {
    for name in ["matrix-f64.npy", "matrix-f64-be.npy"] {
        let record = read(name, &options(Some(&["1"]), None, Some(DT))).unwrap();
        assert_eq!(record.dt, DT);
        assert_eq!(record.index, 0);
        // Measured: bit for bit (NumPy's sine and Rust's agree here); 1e-15 allows for a few
        // ulps where they do not.
        assert_signals(&record.inputs, &["u1"], 1e-15, name);
        assert_signals(&record.outputs, &["y1", "y2"], 1e-15, name);
    }
    // Outputs numbered, in their order.
    let record = read(
        "matrix-f64.npy",
        &options(Some(&["2"]), Some(&["3", "1"]), Some(DT)),
    )
    .unwrap();
    assert_signals(&record.inputs, &["y1"], 1e-15, "numbered");
    assert_signals(&record.outputs, &["y2", "u1"], 1e-15, "numbered");
}

#[test]
fn a_float32_fortran_order_matrix_is_read_in_c_order() {
    let record = read(
        "matrix-f32-fortran.npy",
        &options(Some(&["1"]), None, Some(DT)),
    )
    .unwrap();
    // float32 rounds to 2^-24 = 5.96e-8 of the value (measured: 5.7e-8).
    assert_signals(&record.inputs, &["u1"], 6e-8, "f32");
    assert_signals(&record.outputs, &["y1", "y2"], 6e-8, "f32");
}

#[test]
fn int16_counts_are_read_exactly() {
    let record = read("matrix-i16.npy", &options(Some(&["1"]), None, Some(DT))).unwrap();
    let counts = |name: &str, scale: f64| -> Vec<f64> {
        (0..N)
            .map(|k| (scale * signal(name, k as f64 * DT).0).round())
            .collect()
    };
    assert_eq!(column(&record.inputs, 0), counts("u1", 1e3));
    assert_eq!(column(&record.outputs, 0), counts("y1", 1e4));
    assert_eq!(column(&record.outputs, 1), counts("y2", 1e7));
}

#[test]
fn npz_u_y_and_dt_are_read_by_default() {
    let record = read("test.npz", &ReadOptions::default()).unwrap();
    assert_eq!(record.dt, DT);
    assert_signals(&record.inputs, &["u1", "u2"], 1e-15, "test.npz");
    assert_signals(&record.outputs, &["y1", "y2", "y3"], 1e-15, "test.npz");
    // The interval given agrees.
    let record = read("test.npz", &options(None, None, Some(DT))).unwrap();
    assert_eq!(record.dt, DT);
}

#[test]
fn npz_time_vectors_give_the_interval() {
    let record = read("with-time.npz", &ReadOptions::default()).unwrap();
    assert_eq!(record.dt, DT);
    assert_signals(&record.inputs, &["u1"], 1e-15, "with-time.npz");
    assert_signals(&record.outputs, &["y1", "y2", "y3"], 1e-15, "with-time.npz");
}

#[test]
fn npz_arrays_are_named_by_the_options() {
    let given = options(Some(&["force"]), Some(&["acc2", "acc1"]), None);
    let record = read("named.npz", &given).unwrap();
    assert_eq!(record.dt, DT);
    assert_signals(&record.inputs, &["u1"], 1e-15, "named.npz");
    assert_signals(&record.outputs, &["y3", "y1"], 1e-15, "named.npz");
    // Without them: no `u`, and the message lists the arrays.
    let p = npz_problem("named.npz", &ReadOptions::default());
    assert!(
        matches!(&p, ArrayProblem::Absent { name, role: Role::Input, available }
            if name == "u" && available == &["force", "acc1", "acc2", "t"]),
        "{p:?}"
    );
}

#[test]
fn every_integer_width_and_float_in_either_byte_order_is_read_exactly() {
    let names = [
        "i2", "i2be", "i4", "i4be", "i8", "i8be", "u1", "u2", "u2be", "u4", "u4be", "u8", "u8be",
        "f4", "f4be", "f8", "f8be",
    ];
    let record = read(
        "dtypes.npz",
        &options(Some(&["i1"]), Some(&names), Some(DT)),
    )
    .unwrap();
    assert_eq!(column(&record.inputs, 0), integers(8, true));
    for (j, name) in names.iter().enumerate() {
        let bits = name[1..2].parse::<u32>().unwrap() * 8;
        let expected = match &name[..1] {
            "i" => integers(bits, true),
            "u" => integers(bits, false),
            _ => floats(),
        };
        assert_eq!(column(&record.outputs, j), expected, "{name}");
    }
}

#[test]
fn bad_npz_files_give_their_problem() {
    let p = npz_problem("complex.npz", &ReadOptions::default());
    assert!(
        matches!(&p, ArrayProblem::NotNumeric { name, kind } if name == "y" && kind == "complex128"),
        "{p:?}"
    );
    let p = npz_problem("strings.npz", &ReadOptions::default());
    assert!(
        matches!(&p, ArrayProblem::NotNumeric { name, kind } if name == "y" && kind == "<U5"),
        "{p:?}"
    );
    let p = npz_problem("nan.npz", &ReadOptions::default());
    assert!(
        matches!(&p, ArrayProblem::NonFinite { name, sample: 13, channel: 2, value }
            if name == "y" && value.is_nan()),
        "{p:?}"
    );
    let p = npz_problem("cube.npz", &ReadOptions::default());
    assert!(
        matches!(&p, ArrayProblem::NotAMatrix { name, shape } if name == "y" && shape == &[20, 3, 2]),
        "{p:?}"
    );
    let p = npz_problem("jitter.npz", &ReadOptions::default());
    assert!(
        matches!(
            &p,
            ArrayProblem::Time {
                sample: 11,
                problem: CsvProblem::NotUniform { .. }
            }
        ),
        "{p:?}"
    );
    // Refused from its header, before memory is set aside.
    let p = npz_problem("too-large.npz", &ReadOptions::default());
    assert_eq!(
        p,
        ArrayProblem::TooLarge {
            name: "y".into(),
            values: 300_000_000
        }
    );
}

#[test]
fn dtypes_that_are_not_real_numbers_are_named_and_not_listed() {
    for (name, expected) in [
        ("b", "bool"),
        ("c8", "complex64"),
        ("c16", "complex128"),
        ("s", "|S3"),
        ("o", "|O"),
        ("rec", "[('a', '<f8'), ('b', '<i4'), ]"),
        ("f2", "float16"),
        ("when", "<M8[s]"),
    ] {
        let p = npz_problem("bad-dtypes.npz", &options(None, Some(&[name]), None));
        assert!(
            matches!(&p, ArrayProblem::NotNumeric { name: n, kind } if n == name && kind == expected),
            "{name}: {p:?}"
        );
    }
    let p = npz_problem("bad-dtypes.npz", &options(None, Some(&["y"]), None));
    assert!(
        matches!(&p, ArrayProblem::Absent { name, role: Role::Output, available }
            if name == "y" && available == &["u", "dt"]),
        "{p:?}"
    );
}

#[test]
fn a_string_npy_is_not_numeric() {
    let p = npy_problem("strings.npy", &options(Some(&["1"]), None, Some(DT)));
    assert_eq!(
        p,
        ArrayProblem::NotNumeric {
            name: "the array".into(),
            kind: "<U5".into()
        }
    );
}

#[test]
fn npy_columns_must_be_numbered_and_in_range() {
    let p = npy_problem("matrix-f64.npy", &options(None, None, Some(DT)));
    assert_eq!(p, ArrayProblem::InputsNotNumbered { columns: 3 });
    for (inputs, outputs, text, role) in [
        (&["4"][..], None, "4", Role::Input),
        (&["0"][..], None, "0", Role::Input),
        (&["1"][..], Some(&["2", "x"][..]), "x", Role::Output),
    ] {
        let p = npy_problem("matrix-f64.npy", &options(Some(inputs), outputs, Some(DT)));
        assert_eq!(
            p,
            ArrayProblem::BadColumn {
                text: text.into(),
                role,
                columns: 3
            }
        );
    }
}

#[test]
fn an_interval_given_must_agree_with_the_file() {
    let p = npz_problem("test.npz", &options(None, None, Some(0.01)));
    assert_eq!(
        p,
        ArrayProblem::IntervalsDisagree {
            file: DT,
            given: 0.01
        }
    );
}

#[test]
fn an_npz_renamed_dat_is_still_read_as_npz() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("test-001.dat");
    std::fs::copy(fixture("test.npz"), &path).unwrap();
    let record = read_file(&path, &ReadOptions::default(), 3).unwrap();
    assert_eq!(record.index, 3);
    assert_signals(&record.outputs, &["y1", "y2", "y3"], 1e-15, "renamed");
}

/// The problem reading the first `len` bytes of fixture `name`, written as `as_name`.
fn cut(name: &str, len: usize, as_name: &str, options: &ReadOptions) -> ArrayProblem {
    let bytes = std::fs::read(fixture(name)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(as_name);
    std::fs::write(&path, &bytes[..len]).unwrap();
    let format = if as_name.ends_with(".npy") {
        fdi_data::Format::Npy
    } else {
        fdi_data::Format::Npz
    };
    problem(read_file(&path, options, 0).unwrap_err(), &path, format)
}

#[test]
fn a_truncated_npy_is_refused_without_panic() {
    let given = options(Some(&["1"]), None, Some(DT));
    let full = std::fs::read(fixture("matrix-f64.npy")).unwrap().len();
    // The header is 128 bytes: cut inside it, the file is malformed.
    for len in (6..128).chain([8, 9, 10]) {
        let p = cut("matrix-f64.npy", len, "cut.npy", &given);
        assert!(matches!(p, ArrayProblem::Malformed { .. }), "{len}: {p:?}");
    }
    // Cut inside the values, it holds fewer than its header declares.
    for len in (128..full).step_by(37).chain([128, full - 1]) {
        let p = cut("matrix-f64.npy", len, "cut.npy", &given);
        assert_eq!(
            p,
            ArrayProblem::TooLarge {
                name: "the array".into(),
                values: 600
            },
            "{len}"
        );
    }
}

#[test]
fn a_truncated_or_foreign_npz_is_malformed() {
    let full = std::fs::read(fixture("test.npz")).unwrap().len();
    for len in [0, 3, 100, full / 2, full - 1] {
        let p = cut("test.npz", len, "cut.npz", &ReadOptions::default());
        assert!(matches!(p, ArrayProblem::Malformed { .. }), "{len}: {p:?}");
    }
}

#[test]
fn a_damaged_npz_entry_fails_its_checksum() {
    // with-time.npz is stored (not deflated): change one value of `y`, its second array.
    let mut bytes = std::fs::read(fixture("with-time.npz")).unwrap();
    let starts: Vec<usize> = (0..bytes.len() - 6)
        .filter(|&i| bytes[i..].starts_with(b"\x93NUMPY"))
        .collect();
    bytes[starts[1] + 128 + 8 * 10] ^= 0x40;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("damaged.npz");
    std::fs::write(&path, bytes).unwrap();
    let error = read_file(&path, &ReadOptions::default(), 0).unwrap_err();
    let p = problem(error, &path, fdi_data::Format::Npz);
    assert!(
        matches!(&p, ArrayProblem::Malformed { reason } if reason.starts_with("`y.npy` in the archive is damaged")),
        "{p:?}"
    );
}

/// A record of `samples` x `inputs` and `samples` x `outputs` from `values`, cycled.
fn record(samples: usize, inputs: usize, outputs: usize, dt: f64, values: &[f64]) -> TestRecord {
    let at = |k: usize| values[k % values.len()];
    TestRecord {
        index: 7,
        dt,
        inputs: Mat::from_fn(samples, inputs, |k, j| at(k * inputs + j)),
        outputs: Mat::from_fn(samples, outputs, |k, j| at(3 + k * outputs + j)),
    }
}

/// `record` written by `to_npz` and read back.
fn round_trip(record: &TestRecord) -> TestRecord {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("back.npz");
    std::fs::write(&path, to_npz(record).unwrap()).unwrap();
    read_file(&path, &ReadOptions::default(), record.index).unwrap()
}

#[test]
fn to_npz_round_trips_exactly() {
    let original = record(50, 2, 3, DT, &[1.5, -2.25e-300, 3.0e300, 0.1, -0.0, 7.0]);
    let back = round_trip(&original);
    assert_eq!(back.dt.to_bits(), original.dt.to_bits());
    assert_eq!(back.inputs, original.inputs);
    assert_eq!(back.outputs, original.outputs);
    // The bytes are the same every time (no time stamps).
    assert_eq!(to_npz(&original).unwrap(), to_npz(&original).unwrap());
}

#[test]
fn arrays_longer_than_one_read_block_round_trip() {
    // 20,000 values in `y`, 2.4 blocks of 8192: every block, the short last one included.
    let values: Vec<f64> = (0..997).map(|k| (k as f64 * 0.37).sin()).collect();
    let original = record(5000, 1, 4, DT, &values);
    let back = round_trip(&original);
    assert_eq!(back.outputs, original.outputs);
    assert_eq!(back.inputs, original.inputs);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn to_npz_round_trips_any_small_record(
        inputs in 1usize..4,
        outputs in 1usize..5,
        extra in 0usize..30,
        dt in 1e-6f64..1.0,
        values in prop::collection::vec(-1e12f64..1e12, 1..40),
    ) {
        // At least as many samples as channels, the longer dimension being samples.
        let samples = 4 + extra;
        let original = record(samples, inputs, outputs, dt, &values);
        let back = round_trip(&original);
        prop_assert_eq!(back.dt.to_bits(), dt.to_bits());
        prop_assert_eq!(&back.inputs, &original.inputs);
        prop_assert_eq!(&back.outputs, &original.outputs);
    }
}
