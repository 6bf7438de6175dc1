//! Good CSV files in their accepted variants, and bad ones: each gets one error that names the
//! file, the line where there is one, and what is wrong (a [`CsvProblem`] with its fields).

use std::fs;
use std::path::{Path, PathBuf};

use fdi_data::{
    Columns, CsvProblem, DataDirectory, DataError, ReadOptions, RecordSource, Role, TestRecord,
    read_file,
};

/// A valid record: 200 rows at 0.01 s, one input, two outputs.
pub(crate) fn good_csv() -> String {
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

pub(crate) fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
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

pub(crate) fn read(path: &Path) -> Result<TestRecord, DataError> {
    read_file(path, &ReadOptions::default(), 0)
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
    let swapped = read_file(&path, &ReadOptions::with_columns(columns.clone()), 0).unwrap();
    assert_eq!(swapped.outputs.col(0), plain.outputs.col(1));
}

/// The problem and line of a CSV error (panics on any other error).
fn csv_problem(e: DataError) -> (Option<u64>, CsvProblem) {
    match e {
        DataError::Csv { line, problem, .. } => (line, problem),
        other => panic!("not a CSV problem: {other}"),
    }
}

#[test]
fn malformed_files_name_file_line_and_fault() {
    let dir = tempfile::tempdir().unwrap();
    let good = good_csv();
    let crlf = good.replace('\n', "\r\n");
    let mut non_utf8_cell = good.replace("\n0.3,", "\n0.3,\u{1}").into_bytes();
    let at = non_utf8_cell.iter().position(|b| *b == 1).unwrap();
    non_utf8_cell[at] = 0xFF;
    let column = |c: &str| c.to_string();
    let cases: Vec<(&str, Vec<u8>, Option<u64>, CsvProblem)> = vec![
        ("empty.csv", Vec::new(), None, CsvProblem::Empty),
        ("blank.csv", b"\n\n  \n".to_vec(), None, CsvProblem::Empty),
        (
            "header.csv",
            b"time,u1,y1\n".to_vec(),
            None,
            CsvProblem::TooFewRows { rows: 0 },
        ),
        (
            "one.csv",
            b"time,u1,y1\n0,1,2\n".to_vec(),
            None,
            CsvProblem::TooFewRows { rows: 1 },
        ),
        (
            "nul.csv",
            b"time,u1\x00\x00\x01".to_vec(),
            None,
            CsvProblem::Binary,
        ),
        (
            "latin1.csv",
            b"time,\xE9u1,y1\n0,1,2\n".to_vec(),
            Some(1),
            CsvProblem::HeaderNotUtf8,
        ),
        (
            "cell.csv",
            non_utf8_cell,
            Some(32),
            CsvProblem::NotText {
                column: column("u1"),
            },
        ),
        (
            "cr.csv",
            good.replace('\n', "\r").into_bytes(),
            None,
            CsvProblem::BareCr,
        ),
        (
            "inf.csv",
            replace_line(&good, "0.2,", "0.2,inf,1,2")
                .replace('\n', "\r\n")
                .into_bytes(),
            Some(22),
            CsvProblem::NonFinite {
                column: column("u1"),
                text: "inf".into(),
            },
        ),
        (
            "nan.csv",
            good.replace("\n0.07,", "\n0.07,NaN,1,2\n0.075,")
                .into_bytes(),
            Some(9),
            CsvProblem::NonFinite {
                column: column("u1"),
                text: "NaN".into(),
            },
        ),
        (
            "word.csv",
            replace_line(&good, "0.11,", "0.11,x,1,2").into_bytes(),
            Some(13),
            CsvProblem::NotANumber {
                column: column("u1"),
                text: "x".into(),
            },
        ),
        (
            "ragged.csv",
            crlf.replace("\r\n0.12,", "\r\n0.12,1,").into_bytes(),
            Some(14),
            CsvProblem::FieldCount {
                expected: 4,
                found: 5,
            },
        ),
        (
            "short-row.csv",
            good.replace("\n0.13,", "\n0.13\n0.131,").into_bytes(),
            Some(15),
            CsvProblem::FieldCount {
                expected: 4,
                found: 1,
            },
        ),
        (
            "dup.csv",
            good.replacen("y2", "y1", 1).into_bytes(),
            Some(1),
            CsvProblem::NumberedColumnTwice {
                role: Role::Output,
                number: 1,
            },
        ),
        (
            "gap-out.csv",
            good.replacen("y2", "y3", 1).into_bytes(),
            Some(1),
            CsvProblem::NumberedColumnMissing {
                role: Role::Output,
                number: 2,
            },
        ),
        (
            "no-u.csv",
            good.replacen("u1", "v1", 1).into_bytes(),
            Some(1),
            CsvProblem::NoNumberedColumns { role: Role::Input },
        ),
        (
            "two-times.csv",
            good.replacen("u1", "t", 1).into_bytes(),
            Some(1),
            CsvProblem::TwoTimeColumns,
        ),
        (
            "no-time.csv",
            good.replacen("time", "clock", 1).into_bytes(),
            Some(1),
            CsvProblem::NoTimeColumn,
        ),
        (
            "repeat.csv",
            crlf.replace("\r\n0.05,", "\r\n0.04,").into_bytes(),
            Some(7),
            CsvProblem::TimeNotIncreasing {
                time: 0.04,
                previous: 0.04,
            },
        ),
    ];
    for (name, bytes, line, expected) in cases {
        let path = write(dir.path(), name, &bytes);
        let err = read(&path).unwrap_err();
        let text = err.to_string();
        // One line, naming the file (and the line, after a colon).
        assert!(!text.contains('\n'), "{name}: one line: {text}");
        let place = match line {
            Some(l) => format!("{}:{l}: ", path.display()),
            None => format!("{}: ", path.display()),
        };
        assert!(text.starts_with(&place), "{name}: {text}");
        assert_eq!(csv_problem(err), (line, expected), "{name}");
    }
    // A non-uniform step is named at its line, with the step and the median step.
    let jump = write(
        dir.path(),
        "jump.csv",
        crlf.replace("\r\n1.5,", "\r\n1.505,").as_bytes(),
    );
    match csv_problem(read(&jump).unwrap_err()) {
        (Some(152), CsvProblem::NotUniform { step, median }) => {
            assert!(
                (step - 0.015).abs() < 1e-9 && (median - 0.01).abs() < 1e-9,
                "{step} {median}"
            );
        }
        other => panic!("jump.csv: {other:?}"),
    }
    let absent = dir.path().join("absent.csv");
    let err = read(&absent).unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("{}: cannot read: ", absent.display())),
        "{err}"
    );
    assert!(matches!(err, DataError::Unreadable { path, .. } if path == absent));
}

#[test]
fn blank_lines_shift_the_lines_that_errors_name_and_time_may_start_anywhere() {
    let dir = tempfile::tempdir().unwrap();
    // The record starts at 12.5 s (a window of a longer run); blank and white-space lines
    // stand before rows 3 (two) and 10 (one).
    let mut with_blanks = String::from("time,u1,y1,y2\n");
    for k in 0..200 {
        match k {
            3 => with_blanks.push_str("\n   \n"),
            10 => with_blanks.push('\n'),
            _ => {}
        }
        let t = 12.5 + k as f64 * 0.01;
        with_blanks.push_str(&format!("{t:.2},{},{},{}\n", t.sin(), t.cos(), 0.5 * t));
    }
    let record = read(&write(dir.path(), "late.csv", with_blanks.as_bytes())).unwrap();
    assert_eq!(record.samples(), 200);
    assert!((record.dt - 0.01).abs() < 1e-12, "{}", record.dt);
    // Row 150 (time 14.0 s) sits on line 152 plus the three blank lines before it.
    let jump = with_blanks.replacen("\n14.00,", "\n14.005,", 1);
    match csv_problem(read(&write(dir.path(), "jump.csv", jump.as_bytes())).unwrap_err()) {
        (Some(155), CsvProblem::NotUniform { .. }) => {}
        other => panic!("jump.csv: {other:?}"),
    }
    // A problem between the blank lines is named at its own line.
    let word = with_blanks.replacen("\n12.55,", "\n12.55x,", 1);
    assert_ne!(word, with_blanks);
    match csv_problem(read(&write(dir.path(), "word.csv", word.as_bytes())).unwrap_err()) {
        (Some(9), CsvProblem::NotANumber { .. }) => {}
        other => panic!("word.csv: {other:?}"),
    }
}

#[test]
fn the_first_numbered_column_must_be_one() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "t.csv",
        good_csv().replacen("y1,y2", "y2,y3", 1).as_bytes(),
    );
    assert_eq!(
        csv_problem(read(&path).unwrap_err()),
        (
            Some(1),
            CsvProblem::NumberedColumnMissing {
                role: Role::Output,
                number: 1
            }
        )
    );
    let e = read(&path).unwrap_err().to_string();
    assert!(e.ends_with("column y1 is missing"), "{e}");
    let path = write(
        dir.path(),
        "u.csv",
        good_csv().replacen("u1", "v1", 1).as_bytes(),
    );
    let e = read(&path).unwrap_err().to_string();
    assert!(
        e.ends_with("no input columns (u1, u2, ...) in the header"),
        "{e}"
    );
    assert_eq!(
        (Role::Input.to_string(), Role::Output.to_string()),
        ("input".into(), "output".into())
    );
}

#[test]
fn names_of_forty_characters_are_shown_whole() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "ok.csv", good_csv().as_bytes());
    let forty = "f".repeat(40);
    let columns = Columns {
        inputs: Some(vec![forty.clone()]),
        outputs: None,
    };
    let e = read_file(&path, &ReadOptions::with_columns(columns.clone()), 0)
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with(&format!("no column `{forty}` (named as an input)")),
        "{e}"
    );
}

#[test]
fn named_columns_must_exist_once_and_not_be_the_time() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "t.csv",
        good_csv().replacen("y2", "y1", 1).as_bytes(),
    );
    let named = |inputs: &[&str], outputs: &[&str]| Columns {
        inputs: Some(inputs.iter().map(|s| s.to_string()).collect()),
        outputs: Some(outputs.iter().map(|s| s.to_string()).collect()),
    };
    let problem = |columns: Columns| {
        csv_problem(read_file(&path, &ReadOptions::with_columns(columns.clone()), 0).unwrap_err()).1
    };
    assert_eq!(
        problem(named(&[], &["y1"])),
        CsvProblem::NoneNamed { role: Role::Input }
    );
    assert_eq!(
        problem(named(&["force"], &["u1"])),
        CsvProblem::NamedColumnAbsent {
            name: "force".into(),
            role: Role::Input
        }
    );
    assert_eq!(
        problem(named(&["u1"], &["y1"])),
        CsvProblem::NamedColumnRepeated {
            name: "y1".into(),
            times: 2
        }
    );
    assert_eq!(
        problem(named(&["time"], &["u1"])),
        CsvProblem::TimeIsChannel {
            name: "time".into()
        }
    );
    let path = write(dir.path(), "ok.csv", good_csv().as_bytes());
    let err = read_file(
        &path,
        &ReadOptions::with_columns(named(&["u1"], &["y1", "u1"])),
        0,
    )
    .unwrap_err();
    assert_eq!(
        csv_problem(err).1,
        CsvProblem::InputAndOutput { name: "u1".into() }
    );
    // Messages show a long or multi-line name on one line, cut at 40 characters.
    let long = format!("a\n{}", "b".repeat(60));
    let err = read_file(
        &path,
        &ReadOptions::with_columns(named(&[&long], &["y1"])),
        0,
    )
    .unwrap_err()
    .to_string();
    assert!(
        !err.contains('\n') && err.contains(&format!("a\\n{}...", "b".repeat(38))),
        "{err}"
    );
}

#[test]
fn a_directory_lists_its_csv_files_in_name_order() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["b.csv", "a.CSV", "c.md"] {
        write(dir.path(), name, good_csv().as_bytes());
    }
    // macOS resource forks: not CSV at all, and hidden.
    write(dir.path(), "._b.csv", b"\x00\x05\x16\x07");
    write(dir.path(), ".hidden.csv", good_csv().as_bytes());
    fs::create_dir(dir.path().join("d.csv")).unwrap();
    let source = DataDirectory::open(dir.path(), ReadOptions::default()).unwrap();
    let names = crate::file_names(source.files());
    assert_eq!(names, ["a.CSV", "b.csv"]);
    assert_eq!(source.len(), 2);
    assert_eq!(source.hidden_skipped(), 2);
    assert_eq!(
        source.name(1),
        dir.path().join("b.csv").display().to_string()
    );
    assert_eq!(source.load(1).unwrap().index, 1);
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
