//! Delimited text as loggers write it: semicolons with decimal commas, tabs, runs of spaces, a
//! preamble before the header, no time column. Each variant reads to exactly the record the
//! plain CSV holds, and each contradiction is refused with its line.

use fdi_data::{CsvProblem, DataError, Delimiter, ReadOptions, TestRecord, read_file};
use proptest::prelude::*;

use crate::read::{good_csv, write};

/// The plain CSV's record.
fn plain(dir: &std::path::Path) -> TestRecord {
    read_file(
        &write(dir, "plain.csv", good_csv().as_bytes()),
        &ReadOptions::default(),
        0,
    )
    .unwrap()
}

/// `good_csv()` with its commas turned into `delimiter` and its decimal points into `point`.
fn variant(delimiter: &str, point: char) -> String {
    good_csv()
        .lines()
        .map(|l| {
            l.split(',')
                .map(|cell| cell.replace('.', &point.to_string()))
                .collect::<Vec<_>>()
                .join(delimiter)
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn assert_same(a: &TestRecord, b: &TestRecord, what: &str) {
    assert_eq!(a.inputs, b.inputs, "{what}");
    assert_eq!(a.outputs, b.outputs, "{what}");
    assert_eq!(a.dt, b.dt, "{what}");
}

fn problem(e: DataError) -> (Option<u64>, CsvProblem) {
    match e {
        DataError::Csv { line, problem, .. } => (line, problem),
        other => panic!("not a text problem: {other}"),
    }
}

#[test]
fn every_delimiter_and_a_decimal_comma_read_the_same_record() {
    let dir = tempfile::tempdir().unwrap();
    let plain = plain(dir.path());
    for (name, text, detected) in [
        ("semicolon.csv", variant(";", '.'), Delimiter::Semicolon),
        ("european.csv", variant(";", ','), Delimiter::Semicolon),
        ("tabs.tsv", variant("\t", '.'), Delimiter::Tab),
        ("tabs-comma.txt", variant("\t", ','), Delimiter::Tab),
        ("spaces.dat", variant("   ", '.'), Delimiter::Whitespace),
        (
            "aligned.txt",
            format!("  {}", variant(" \t ", '.').replace('\n', "\n  ")),
            Delimiter::Whitespace,
        ),
    ] {
        let path = write(dir.path(), name, text.as_bytes());
        let record = read_file(&path, &ReadOptions::default(), 0).unwrap();
        assert_same(&record, &plain, name);
        // Naming the delimiter gives the same; naming a wrong one finds no columns.
        let named = ReadOptions {
            delimiter: Some(detected),
            ..ReadOptions::default()
        };
        assert_same(&read_file(&path, &named, 0).unwrap(), &plain, name);
        let wrong = ReadOptions {
            delimiter: Some(if detected == Delimiter::Comma {
                Delimiter::Tab
            } else {
                Delimiter::Comma
            }),
            ..ReadOptions::default()
        };
        assert!(read_file(&path, &wrong, 0).is_err(), "{name}");
    }
}

#[test]
fn a_comma_is_a_decimal_separator_only_when_it_is_not_the_delimiter() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "c.csv", b"time,u1,y1\n0,1,2\n0.5,\"1,5\",3\n");
    match problem(read_file(&path, &ReadOptions::default(), 0).unwrap_err()) {
        (Some(3), CsvProblem::NotANumber { column, text }) => {
            assert_eq!((column.as_str(), text.as_str()), ("u1", "1,5"));
        }
        other => panic!("{other:?}"),
    }
    let path = write(
        dir.path(),
        "s.csv",
        b"time;u1;y1\n0;1;2\n0,5;1,25;-3,5e-1\n",
    );
    let record = read_file(&path, &ReadOptions::default(), 0).unwrap();
    assert_eq!(record.dt, 0.5);
    assert_eq!(record.inputs[(1, 0)], 1.25);
    assert_eq!(record.outputs[(1, 0)], -0.35);
}

#[test]
fn a_preamble_is_skipped_and_lines_are_counted_from_the_top_of_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let plain = plain(dir.path());
    let preamble = "Logger XYZ-8, serial 1234\nDate;2026-12-17\n\n";
    let body = variant(";", ',');
    let path = write(
        dir.path(),
        "log.csv",
        format!("{preamble}{body}").as_bytes(),
    );
    let options = ReadOptions {
        skip_rows: 3,
        ..ReadOptions::default()
    };
    assert_same(&read_file(&path, &options, 0).unwrap(), &plain, "preamble");
    // Row 11 (time 0,1) is line 3 + 12.
    let bad = body.replacen("\n0,1;", "\n0,1x;", 1);
    let path = write(dir.path(), "bad.csv", format!("{preamble}{bad}").as_bytes());
    match problem(read_file(&path, &options, 0).unwrap_err()) {
        (Some(15), CsvProblem::NotANumber { text, .. }) => assert_eq!(text, "0,1x"),
        other => panic!("{other:?}"),
    }
    let short = write(dir.path(), "short.csv", b"one\ntwo\n");
    let skip = |n| ReadOptions {
        skip_rows: n,
        ..ReadOptions::default()
    };
    assert_eq!(
        problem(read_file(&short, &skip(5), 0).unwrap_err()),
        (None, CsvProblem::SkippedEverything { skipped: 2 })
    );
}

#[test]
fn without_a_time_column_the_interval_given_is_used_and_with_one_it_must_agree() {
    let dir = tempfile::tempdir().unwrap();
    let plain = plain(dir.path());
    let untimed: String = good_csv()
        .lines()
        .map(|l| l.split_once(',').unwrap().1.to_string() + "\n")
        .collect();
    let path = write(dir.path(), "untimed.csv", untimed.as_bytes());
    assert_eq!(
        problem(read_file(&path, &ReadOptions::default(), 0).unwrap_err()),
        (Some(1), CsvProblem::NoTimeColumn)
    );
    let at = |dt| ReadOptions {
        dt: Some(dt),
        ..ReadOptions::default()
    };
    let record = read_file(&path, &at(0.01), 0).unwrap();
    assert_eq!(record.inputs, plain.inputs);
    assert_eq!(record.outputs, plain.outputs);
    assert_eq!(record.dt, 0.01);
    let timed = write(dir.path(), "timed.csv", good_csv().as_bytes());
    // Within the time column's own tolerance (0.1 %) the two agree; beyond it they do not.
    assert!((read_file(&timed, &at(0.010_009), 0).unwrap().dt - 0.01).abs() < 1e-12);
    match problem(read_file(&timed, &at(0.0101), 0).unwrap_err()) {
        (None, CsvProblem::IntervalDisagrees { file, given }) => {
            assert!(
                (file - 0.01).abs() < 1e-12 && given == 0.0101,
                "{file} {given}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        read_file(&timed, &at(-1.0), 0),
        Err(DataError::Options { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    /// The fast number parser reads every printed form of a double as the standard library's
    /// parser does, bit for bit, with either decimal separator.
    #[test]
    fn cells_parse_as_the_standard_library_parses_them(
        bits in any::<u64>(),
        digits in 1usize..18,
        form in 0usize..3,
    ) {
        let v = f64::from_bits(bits);
        prop_assume!(v.is_finite());
        let text = match form {
            0 => format!("{v:e}"),
            1 => format!("{:.*e}", digits - 1, v),
            _ => format!("{v}"),
        };
        let expected: f64 = text.parse().unwrap();
        let dir = tempfile::tempdir().unwrap();
        let comma = write(dir.path(), "a.csv", format!("time,u1,y1\n0,{text},1\n1,0,1\n").as_bytes());
        let record = read_file(&comma, &ReadOptions::default(), 0).unwrap();
        prop_assert_eq!(record.inputs[(0, 0)].to_bits(), expected.to_bits());
        let european = text.replace('.', ",");
        let semi = write(dir.path(), "b.csv", format!("time;u1;y1\n0;{european};1\n1;0;1\n").as_bytes());
        let record = read_file(&semi, &ReadOptions::default(), 0).unwrap();
        prop_assert_eq!(record.inputs[(0, 0)].to_bits(), expected.to_bits());
    }
}
