//! Universal Files (dataset 58, ASCII and binary 58b) written by an independent writer, pyuff
//! (fixtures/uff/make_fixtures.py), read and compared sample by sample with the analytic
//! signals they hold; and bad files, each refused with one typed error.

use std::f64::consts::PI;
use std::fs;
use std::path::{Path, PathBuf};

use faer::Mat;
use fdi_data::UffProblem as P;
use fdi_data::{
    DataDirectory, DataError, NodeDof, ReadOptions, RecordSource, Role, TestRecord,
    UffAbscissaPart, UffChannels, UffInfo, UffPlace, UffPrecision, UffProblem, read_uff,
};

/// The fixtures' sample interval (s) and samples.
const DT: f64 = 1.0 / 512.0;
const N: usize = 200;

/// The channels of every fixture test in file order: node and direction, ordinate specific
/// data type, units label, amplitude (for the tolerance's floor).
const CHANNELS: [(&str, i64, &str, f64); 5] = [
    ("101+X", 12, "m/s^2", 0.6),
    ("1+Z", 13, "N", 10.0),
    ("3-Z", 8, "m", 1e-3),
    ("2-Y", 13, "N", 4.0),
    ("101+Y", 11, "m/s", 2.0),
];

/// Channel `c`'s signal at time `t`, as make_fixtures.py states it.
fn signal(c: usize, t: f64) -> f64 {
    match c {
        0 => 0.5 * (2.0 * PI * 20.0 * t).sin() + 0.1,
        1 => 10.0 * (2.0 * PI * 5.0 * t).sin(),
        2 => 1e-3 * (2.0 * PI * 7.5 * t + 0.3).sin(),
        3 => 4.0 * (2.0 * PI * 12.0 * t).cos(),
        _ => 2.0 * (2.0 * PI * 31.0 * t).cos() * (-t).exp(),
    }
}

/// The default roles: the forces (channels 1 and 3) are the inputs, the rest the outputs.
const INPUTS: [usize; 2] = [1, 3];
const OUTPUTS: [usize; 3] = [0, 2, 4];

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/uff")
        .join(name)
}

fn read(path: &Path) -> Result<(TestRecord, UffInfo), DataError> {
    read_uff(path, &UffChannels::default(), 0)
}

fn dof(text: &str) -> NodeDof {
    text.parse().unwrap()
}

/// Every sample of column `j` of `mat` against channel `c`'s signal, within `relative` of the
/// value (the rounding of the format) plus 1e-13 of the amplitude (the sine's own rounding).
fn assert_column(mat: &Mat<f64>, j: usize, c: usize, relative: f64, what: &str) {
    assert_eq!(mat.nrows(), N, "{what}");
    let floor = 1e-13 * CHANNELS[c].3;
    for k in 0..N {
        let exact = signal(c, k as f64 * DT);
        let got = mat[(k, j)];
        assert!(
            (got - exact).abs() <= relative * exact.abs() + floor,
            "{what}: channel {c} sample {k}: {got} where the signal is {exact}"
        );
    }
}

/// A fixture test read with the default channels, checked against the signals.
fn check_test(name: &str, relative: f64, precision: UffPrecision, binary: bool) -> TestRecord {
    let (record, info) = read(&fixture(name)).unwrap();
    // dt is record 7's increment, printed to six significant digits.
    assert!(
        (record.dt - DT).abs() < 1e-5 * DT,
        "{name}: dt {}",
        record.dt
    );
    assert_eq!(
        (record.inputs.ncols(), record.outputs.ncols()),
        (2, 3),
        "{name}"
    );
    for (j, &c) in INPUTS.iter().enumerate() {
        assert_column(&record.inputs, j, c, relative, name);
    }
    for (j, &c) in OUTPUTS.iter().enumerate() {
        assert_column(&record.outputs, j, c, relative, name);
    }
    let want = INPUTS.iter().chain(&OUTPUTS).map(|&c| {
        let (at, data_type, units, _) = CHANNELS[c];
        let role = [Role::Output, Role::Input][usize::from(data_type == 13)];
        (dof(at), role, data_type, Some(units), precision, binary)
    });
    let got = info.channels.iter().map(|c| {
        let units = c.ordinate.units.as_deref();
        (
            c.dof,
            c.role,
            c.ordinate.data_type,
            units,
            c.precision,
            c.binary,
        )
    });
    assert_eq!(got.collect::<Vec<_>>(), want.collect::<Vec<_>>(), "{name}");
    assert_eq!(info.abscissa.data_type, 17, "{name}");
    assert_eq!(info.abscissa.data_type_name(), Some("time"));
    assert_eq!(info.abscissa.units.as_deref(), Some("s"), "{name}");
    assert_eq!(info.start, 0.0, "{name}");
    assert_eq!(info.inputs().count(), 2);
    assert_eq!(info.outputs().count(), 3);
    record
}

#[test]
fn ascii_double_precision_among_other_datasets_reads_every_sample() {
    // pyuff prints doubles %20.11e: 12 significant digits.
    check_test("ascii-double.uff", 1e-11, UffPrecision::Double, false);
    let (_, info) = read(&fixture("ascii-double.uff")).unwrap();
    // 151 and 164 first, a complex FRF (dataset 5) between the time responses, 2411 last.
    let datasets: Vec<usize> = info.channels.iter().map(|c| c.dataset).collect();
    assert_eq!(datasets, [4, 7, 3, 6, 8]);
    let force = &info.channels[0];
    assert_eq!(force.description.as_deref(), Some("force at 1"));
    assert_eq!(force.ordinate.label.as_deref(), Some("force"));
    assert_eq!(force.ordinate.data_type_name(), Some("excitation force"));
}

#[test]
fn ascii_single_precision_reads_every_sample_to_its_six_digits() {
    check_test("ascii-single.uff", 1e-5, UffPrecision::Single, false);
}

#[test]
fn binary_58b_reads_in_both_byte_orders_and_precisions() {
    check_test("binary-double.uff", 1e-14, UffPrecision::Double, true);
    check_test("binary-double-be.unv", 1e-14, UffPrecision::Double, true);
    check_test("binary-single.uff", 1e-7, UffPrecision::Single, true);
}

#[test]
fn ascii_and_binary_versions_give_the_same_record() {
    for (ascii, binary, relative) in [
        ("ascii-double.uff", "binary-double.uff", 1e-11),
        ("ascii-double.uff", "binary-double-be.unv", 1e-11),
        ("ascii-single.uff", "binary-single.uff", 1e-5),
    ] {
        let (a, a_info) = read(&fixture(ascii)).unwrap();
        let (b, b_info) = read(&fixture(binary)).unwrap();
        assert_eq!(a.dt, b.dt, "{binary}");
        for (x, y) in [(&a.inputs, &b.inputs), (&a.outputs, &b.outputs)] {
            assert_eq!((x.nrows(), x.ncols()), (y.nrows(), y.ncols()));
            for j in 0..x.ncols() {
                for k in 0..x.nrows() {
                    let (p, q) = (x[(k, j)], y[(k, j)]);
                    assert!(
                        (p - q).abs() <= relative * q.abs() + 1e-15,
                        "{binary} {k} {j}"
                    );
                }
            }
        }
        let dofs = |i: &UffInfo| {
            i.channels
                .iter()
                .map(|c| (c.dof, c.role))
                .collect::<Vec<_>>()
        };
        assert_eq!(dofs(&a_info), dofs(&b_info), "{binary}");
    }
}

#[test]
fn uneven_abscissa_uniform_within_rounding_is_read_and_jitter_refused() {
    let even = read(&fixture("ascii-double.uff")).unwrap().0;
    let (uneven, _) = read(&fixture("uneven-double.uff")).unwrap();
    // The step of the x-y pairs, from the first to the last abscissa value.
    assert!((uneven.dt - DT).abs() < 1e-8 * DT, "dt {}", uneven.dt);
    assert_eq!(uneven.outputs, even.outputs);
    assert_eq!(uneven.inputs, even.inputs);
    let (line, dataset, problem) = uff_problem(read(&fixture("uneven-jitter.uff")).unwrap_err());
    assert_eq!((line, dataset), (None, Some(1)));
    assert!(
        matches!(problem, UffProblem::NotUniform { point: 101, .. }),
        "{problem:?}"
    );
}

#[test]
fn channels_are_chosen_by_node_and_direction() {
    let path = fixture("ascii-double.uff");
    let named = UffChannels {
        inputs: Some(vec![dof("2-Y")]),
        outputs: Some(vec![dof("101+Y"), dof("3-Z")]),
    };
    let (record, info) = read_uff(&path, &named, 7).unwrap();
    assert_eq!(record.index, 7);
    assert_column(&record.inputs, 0, 3, 1e-11, "named");
    assert_column(&record.outputs, 0, 4, 1e-11, "named");
    assert_column(&record.outputs, 1, 2, 1e-11, "named");
    let shown: Vec<String> = info.channels.iter().map(|c| c.dof.to_string()).collect();
    assert_eq!(shown, ["2-Y", "101+Y", "3-Z"]);

    // Inputs named, outputs by default: the force not named is no channel.
    let inputs_only = UffChannels {
        inputs: Some(vec![dof("2-Y")]),
        outputs: None,
    };
    let (record, _) = read_uff(&path, &inputs_only, 0).unwrap();
    assert_eq!((record.inputs.ncols(), record.outputs.ncols()), (1, 3));
    assert_column(&record.inputs, 0, 3, 1e-11, "inputs only");

    // A force named as an output leaves the inputs' default.
    let outputs_only = UffChannels {
        inputs: None,
        outputs: Some(vec![dof("1+Z"), dof("101+X")]),
    };
    let (record, info) = read_uff(&path, &outputs_only, 0).unwrap();
    assert_eq!((record.inputs.ncols(), record.outputs.ncols()), (1, 2));
    assert_column(&record.inputs, 0, 3, 1e-11, "outputs only");
    assert_column(&record.outputs, 0, 1, 1e-11, "outputs only");
    assert_eq!(info.channels[1].role, Role::Output);
}

#[test]
fn bad_channel_lists_are_refused() {
    let path = fixture("ascii-double.uff");
    let with = |inputs: Option<Vec<&str>>, outputs: Option<Vec<&str>>| {
        let list = |l: Option<Vec<&str>>| l.map(|l| l.into_iter().map(dof).collect());
        let channels = UffChannels {
            inputs: list(inputs),
            outputs: list(outputs),
        };
        uff_problem(read_uff(&path, &channels, 0).unwrap_err()).2
    };
    let (input, output) = (Role::Input, Role::Output);
    let channel = dof("5+X");
    let absent = P::ChannelAbsent {
        channel,
        role: input,
    };
    assert_eq!(with(Some(vec!["5+X"]), None), absent);
    let (channel, positions) = (dof("3-Z"), [1, 3]);
    let twice = P::ListedTwice {
        channel,
        role: output,
        positions,
    };
    assert_eq!(with(None, Some(vec!["3-Z", "101+X", "3-Z"])), twice);
    let channel = dof("1+Z");
    let both = P::InputAndOutput { channel };
    assert_eq!(with(Some(vec!["1+Z"]), Some(vec!["1+Z"])), both);
    assert_eq!(with(Some(vec![]), None), P::NoneNamed { role: input });
    // Every time response an input: no outputs.
    let all: Vec<&str> = CHANNELS.iter().map(|c| c.0).collect();
    assert_eq!(with(Some(all), None), P::NoChannels { role: output });
}

/// The line, dataset and problem of a UFF error (panics on any other error).
fn uff_problem(e: DataError) -> (Option<u64>, Option<usize>, UffProblem) {
    match e {
        DataError::Uff {
            line,
            dataset,
            problem,
            ..
        } => (line, dataset, problem),
        other => panic!("not a UFF problem: {other}"),
    }
}

/// Reads `bytes` written as file `name`: the line, dataset and problem of its error, whose
/// message must start with the file.
fn refused(name: &str, bytes: impl AsRef<[u8]>) -> (Option<u64>, Option<usize>, UffProblem) {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), name, bytes.as_ref());
    let err = read(&path).unwrap_err();
    let shown = err.to_string();
    assert!(shown.starts_with(&path.display().to_string()), "{shown}");
    uff_problem(err)
}

#[test]
fn files_of_the_independent_writer_that_no_test_can_hold_are_refused() {
    let (line, dataset, problem) = uff_problem(read(&fixture("mixed-abscissa.uff")).unwrap_err());
    assert_eq!((line, dataset), (Some(3 * 64 + 9), Some(4)));
    assert!(
        matches!(
            problem,
            UffProblem::AbscissaDiffers {
                part: UffAbscissaPart::Increment,
                reference_dataset: 1,
                ..
            }
        ),
        "{problem:?}"
    );
    let path = fixture("complex-time.uff");
    let err = read(&path).unwrap_err();
    let shown = format!(
        "{}:137: dataset 3: complex values (ordinate data type 6): a time response is real",
        path.display()
    );
    assert_eq!(err.to_string(), shown);
    let (_, dataset, problem) = uff_problem(err);
    assert_eq!((dataset, problem), (Some(3), P::Complex { code: 6 }));
    let (_, _, problem) = uff_problem(read(&fixture("no-time-response.uff")).unwrap_err());
    assert_eq!(problem, UffProblem::NoTimeResponse { datasets: 3 });
}

/// `text` with line `line` (1-based) replaced by `with`, or removed when `with` is `None`.
fn with_line(text: &str, line: usize, with: Option<&str>) -> String {
    let mut lines: Vec<&str> = text.split('\n').collect();
    match with {
        Some(new) => lines[line - 1] = new,
        None => {
            lines.remove(line - 1);
        }
    }
    lines.join("\n")
}

/// `text` with columns `start..start + new.len()` of line `line` (1-based) replaced by `new`.
fn with_columns(text: &str, line: usize, start: usize, new: &str) -> String {
    let old = text.split('\n').nth(line - 1).unwrap();
    let changed = format!("{}{new}{}", &old[..start], &old[start + new.len()..]);
    with_line(text, line, Some(&changed))
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, bytes).unwrap();
    path
}

/// ascii-single.uff: five datasets of 48 lines (-1, 58, records 1 to 11 on lines 3 to 13, 34
/// data lines from 14, -1 on line 48).
fn single_text() -> String {
    fs::read_to_string(fixture("ascii-single.uff")).unwrap()
}

fn not_a_number(place: UffPlace, text: &str) -> UffProblem {
    let text = text.to_string();
    P::NotANumber { place, text }
}

#[test]
fn bad_values_are_named_by_line_dataset_and_position() {
    let good = single_text();
    let value = |index| UffPlace::Value { index };
    let letter = with_columns(&good, 15, 26, "  1.00000Q+00");
    let want = (Some(15), Some(1), not_a_number(value(9), "1.00000Q+00"));
    assert_eq!(refused("letter.uff", letter), want);
    let (place, text) = (value(1), "NaN".to_string());
    let nan = with_columns(&good, 62, 0, "          NaN");
    assert_eq!(
        refused("nan.uff", nan),
        (Some(62), Some(2), P::NonFinite { place, text })
    );
    let found = "1.00000e+00".to_string();
    let extra = with_line(&good, 48, Some("  1.00000e+00\n    -1"));
    assert_eq!(
        refused("extra.uff", extra),
        (Some(48), Some(1), P::ExtraData { found })
    );
    let (read, expected) = (194, 200);
    let want = (Some(47), Some(1), P::TooFewValues { read, expected });
    assert_eq!(
        refused("missing-line.uff", with_line(&good, 20, None)),
        want
    );
}

/// The byte at which line `line` (1-based) of `text` starts.
fn byte_of_line(text: &str, line: usize) -> usize {
    text.split('\n').take(line - 1).map(|l| l.len() + 1).sum()
}

#[test]
fn bad_headers_are_named_by_line_dataset_and_field() {
    let good = single_text();
    let increment = -1.95312e-3;
    let cases = [
        (
            "count",
            10,
            "      2x0 ",
            not_a_number(
                UffPlace::Record {
                    record: 7,
                    field: 2,
                },
                "2x0",
            ),
        ),
        ("one-point", 10, "         1", P::TooFewPoints { points: 1 }),
        ("spacing", 20, "         2", P::Spacing { code: 2 }),
        ("complex", 0, "         5", P::Complex { code: 5 }),
        ("type", 0, "         3", P::OrdinateType { code: 3 }),
        ("increment", 43, " -1.95312e-03", P::Increment { increment }),
    ];
    for (name, column, new, problem) in cases {
        let text = with_columns(&good, 9, column, new);
        assert_eq!(refused(name, text), (Some(9), Some(1), problem), "{name}");
    }
    let room = (good.len() - byte_of_line(&good, 14)) as u64 / 13;
    let declared = 2_000_000_000;
    let want = (Some(9), Some(1), P::TooManyPoints { declared, room });
    assert_eq!(
        refused("absurd.uff", with_columns(&good, 9, 10, "2000000000")),
        want
    );
    let want = (Some(8), Some(1), P::Direction { code: 7 });
    assert_eq!(
        refused("direction.uff", with_columns(&good, 8, 51, "   7")),
        want
    );
    let found = "hello".to_string();
    let want = (Some(2), Some(1), P::DatasetNumber { found });
    assert_eq!(
        refused("number.uff", with_line(&good, 2, Some("hello"))),
        want
    );
    let found = "time,u1".to_string();
    let want = (Some(1), None, P::ExpectedStart { found });
    assert_eq!(refused("csv.uff", "time,u1\n0,1\n"), want);
    assert_eq!(refused("empty.uff", ""), (None, None, P::Empty));
}

#[test]
fn truncated_files_are_refused() {
    let good = single_text();
    let at = |line| byte_of_line(&good, line);
    let want = (Some(5), Some(1), P::EndInHeader { record: 4 });
    assert_eq!(refused("cut-in-header.uff", &good[..at(6)]), want);
    // In the values of the last dataset, whose record 7 (line 201) declares 200 points.
    let cut = at(212) + 5;
    let (declared, room) = (200, (cut - at(206)) as u64 / 13);
    let want = (Some(201), Some(5), P::TooManyPoints { declared, room });
    assert_eq!(refused("cut-in-data.uff", &good[..cut]), want);
    let want = (Some(239), Some(5), P::Unterminated);
    assert_eq!(refused("cut-before-close.uff", &good[..at(240)]), want);
    let binary = fs::read(fixture("binary-single.uff")).unwrap();
    let (_, dataset, problem) = refused("cut.uff", &binary[..binary.len() - 100]);
    let room = (800 - 93) / 4;
    assert_eq!(
        (dataset, problem),
        (Some(5), P::TooManyPoints { declared, room })
    );
}

/// `bytes` with the first `old` replaced by `new`.
fn replace_bytes(bytes: &[u8], old: &[u8], new: &[u8]) -> Vec<u8> {
    let at = bytes.windows(old.len()).position(|w| w == old).unwrap();
    [&bytes[..at], new, &bytes[at + old.len()..]].concat()
}

/// A 58b dataset-number line.
fn id_line(byte_order: i64, float_format: i64, lines: i64, bytes: i64) -> Vec<u8> {
    format!("    58b{byte_order:6}{float_format:6}{lines:12}{bytes:12}").into_bytes()
}

#[test]
fn malformed_binary_files_are_refused() {
    let good = fs::read(fixture("binary-single.uff")).unwrap();
    let id = id_line(1, 2, 11, 800);
    let format = |byte_order, float_format| P::BinaryFormat {
        byte_order,
        float_format,
    };
    let (declared, expected) = (804, 800);
    let cases = [
        (id_line(3, 2, 11, 800), format(3, 2)),
        (id_line(1, 1, 11, 800), format(1, 1)),
        (id_line(1, 2, 12, 800), P::BinaryHeaderLines { lines: 12 }),
        (id_line(1, 2, 11, 804), P::BinarySize { declared, expected }),
    ];
    for (new, problem) in cases {
        let bytes = replace_bytes(&good, &id, &new);
        assert_eq!(refused("bad.uff", bytes), (Some(2), Some(1), problem));
    }
    // A NaN as the second value: the values start after the 13th line end.
    let ends: Vec<usize> = (0..good.len()).filter(|&k| good[k] == b'\n').collect();
    let start = ends[12] + 1;
    let mut with_nan = good.clone();
    with_nan[start + 4..start + 8].copy_from_slice(&f32::NAN.to_le_bytes());
    let (_, dataset, problem) = refused("nan.uff", with_nan);
    let absurd = replace_bytes(&good, b"         2       200", b"         29999999999");
    let (declared, room) = (9_999_999_999, (good.len() - start) as u64 / 4);
    let want = (Some(9), Some(1), P::TooManyPoints { declared, room });
    assert_eq!(refused("absurd.uff", absurd), want);
    assert_eq!(dataset, Some(1));
    let place = UffPlace::Value { index: 2 };
    assert!(matches!(problem, P::NonFinite { place: p, .. } if p == place));
}

/// Reads `bytes` written as file `name`.
fn read_bytes(name: &str, bytes: impl AsRef<[u8]>) -> (TestRecord, UffInfo) {
    let dir = tempfile::tempdir().unwrap();
    read(&write(dir.path(), name, bytes.as_ref())).unwrap()
}

#[test]
fn functions_that_are_no_channel_are_skipped_whatever_their_bytes() {
    // The first dataset made an FRF (function type 4) that writes 100 kB more than it declares
    // (as pyuff does for complex 58b), in lines longer than any record.
    let good = fs::read(fixture("binary-single.uff")).unwrap();
    let record6 = b"    1         0    0         0       NONE       101   1";
    let frf = replace_bytes(&good, record6, &[b"    4", &record6[5..]].concat());
    let close = b"    -1\n    -1\n    58b";
    let frf = replace_bytes(&frf, close, &[&[b'A'; 100_000][..], close].concat());
    let (record, info) = read_bytes("frf.uff", frf);
    assert_eq!((record.inputs.ncols(), record.outputs.ncols()), (2, 2));
    assert_eq!(info.outputs().next().unwrap().dataset, 3);
    assert_column(&record.outputs, 0, 2, 1e-7, "after the FRF");
}

#[test]
fn touching_fields_crlf_and_fortran_exponents_read() {
    let single = single_text();
    // Six 13-character values with no space between them, and D exponents.
    let touching = with_line(
        &single,
        14,
        Some("-1.234567E+01-2.345678E+01 3.000000D-01-4.0000000+00  5.00000E-01  6.00000E+00"),
    );
    let crlf = touching.replace('\n', "\r\n");
    let (record, _) = read_bytes("touching.uff", crlf);
    let first: Vec<f64> = (0..6).map(|k| record.outputs[(k, 0)]).collect();
    assert_eq!(first, [-12.34567, -23.45678, 0.3, -4.0, 0.5, 6.0]);
    assert_column(&record.inputs, 0, 1, 1e-5, "crlf");

    let double = fs::read_to_string(fixture("ascii-double.uff")).unwrap();
    // Dataset 3's first data line: four 20-character values touching.
    let touching = with_line(
        &double,
        30,
        Some("-1.2345678901234E+01-2.3456789012345E+01 3.0000000000000E-01 4.0000000000000E+00"),
    );
    let (record, _) = read_bytes("touching-double.uff", touching);
    let first: Vec<f64> = (0..4).map(|k| record.outputs[(k, 0)]).collect();
    assert_eq!(first, [-12.345678901234, -23.456789012345, 0.3, 4.0]);
}

#[test]
fn a_directory_lists_universal_files_sorted_skipping_hidden_ones() {
    let dir = tempfile::tempdir().unwrap();
    for (name, from) in [
        ("b.uff", "ascii-single.uff"),
        ("a.UNV", "binary-double.uff"),
        ("._a.uff", "ascii-single.uff"),
        ("notes.md", "ascii-single.uff"),
    ] {
        fs::copy(fixture(from), dir.path().join(name)).unwrap();
    }
    let source = DataDirectory::open(dir.path(), ReadOptions::default()).unwrap();
    let names = crate::file_names(source.files());
    assert_eq!(names, ["a.UNV", "b.uff"]);
    assert_eq!(source.len(), 2);
    assert_eq!(source.hidden_skipped(), 1);
    assert_eq!(
        source.name(1),
        dir.path().join("b.uff").display().to_string()
    );
    let record = source.load(1).unwrap();
    assert_eq!(record.index, 1);
    assert_column(&record.inputs, 0, 1, 1e-5, "directory");
    let (_, info) = source.load_with_info(0).unwrap();
    let info = info.unwrap();
    assert!(info.channels.iter().all(|c| c.binary));
    assert!(matches!(
        source.load(2),
        Err(DataError::NoTest { index: 2, count: 2 })
    ));
    let empty = tempfile::tempdir().unwrap();
    assert!(matches!(
        DataDirectory::open(empty.path(), ReadOptions::default()),
        Err(DataError::NoTestFiles { .. })
    ));
    assert!(matches!(
        DataDirectory::open(&empty.path().join("absent"), ReadOptions::default()),
        Err(DataError::UnreadableDirectory { .. })
    ));
}
