//! The reader's limits: lines no valid file has, time stamps rounded to their printed places,
//! columns listed twice or numbered in other digits.

use fdi_data::{Columns, CsvProblem, DataError, ReadOptions, Role, read_file};

use crate::read::{good_csv, read, write};

#[test]
fn a_line_longer_than_any_valid_line_is_refused_where_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    // Line 3 holds 20 MB in one cell; four columns allow 4 x 65 + 256 = 516 bytes.
    let mut text = String::from("time,u1,y1,y2\n0,1,2,3\n0.01,");
    text.push_str(&"7".repeat(20 << 20));
    text.push_str(",1,2\n0.02,1,2,3\n");
    let path = write(dir.path(), "long.csv", text.as_bytes());
    match read(&path) {
        Err(DataError::Csv {
            line: Some(3),
            problem: CsvProblem::LineTooLong { limit: 516 },
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    // A header line beyond 1 MiB is refused on line 1.
    let header = format!("time,u1,y1,{}\n0,1,2,3\n", "y".repeat(2 << 20));
    let path = write(dir.path(), "header.csv", header.as_bytes());
    match read(&path) {
        Err(DataError::Csv {
            line: Some(1),
            problem: CsvProblem::LineTooLong { limit },
            ..
        }) => assert_eq!(limit, 1 << 20),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_widest_valid_lines_still_read() {
    // 300 outputs, each value with 17 significant digits, sign and exponent (24 bytes), padded
    // with spaces to 40: well within the 64 bytes a cell may take.
    let dir = tempfile::tempdir().unwrap();
    let names: Vec<String> = (1..=300).map(|k| format!("y{k}")).collect();
    let mut text = format!("time,u1,{}\n", names.join(","));
    for k in 0..50 {
        let cell = format!(
            "{:>40}",
            format!("{:.16e}", -1.2345678901234567e-300 * (k + 1) as f64)
        );
        let cells = vec![cell; 301].join(",");
        text.push_str(&format!("{},{cells}\n", k as f64 * 0.01));
    }
    let record = read(&write(dir.path(), "wide.csv", text.as_bytes())).unwrap();
    assert_eq!((record.samples(), record.outputs.ncols()), (50, 300));
    assert_eq!(record.outputs[(49, 299)], -1.2345678901234567e-300 * 50.0);
}

/// A 3 kHz record of `n` samples from `start` s, time stamps printed with `decimals` places,
/// sample `drop` left out if given.
fn fast_record(n: usize, start: f64, decimals: usize, drop: Option<usize>) -> String {
    let mut text = String::from("time,u1,y1\n");
    for k in (0..n).filter(|k| Some(*k) != drop) {
        let t = start + k as f64 / 3000.0;
        text.push_str(&format!(
            "{t:.decimals$},{},{}\n",
            (0.3 * k as f64).sin(),
            k % 7
        ));
    }
    text
}

#[test]
fn time_stamps_rounded_to_their_printed_places_still_step_uniformly() {
    let dir = tempfile::tempdir().unwrap();
    // Steps of 333 and 334 us, 0.3 % apart: beyond 0.1 %, within the microsecond rounding.
    for start in [0.0, 3600.0] {
        let path = write(
            dir.path(),
            "fast.csv",
            fast_record(6000, start, 6, None).as_bytes(),
        );
        let record = read(&path).unwrap();
        // The interval from the end points: off by at most one microsecond over 5999 steps.
        assert!(
            (record.dt * 3000.0 - 1.0).abs() < 1e-6,
            "start {start}: dt {}",
            record.dt
        );
    }
    // The same stamps written as whole microseconds in exponent form ("333e-6"): the exponent
    // sets the places.
    let micro = fast_record(6000, 0.0, 6, None)
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                return l.to_string();
            }
            let (t, rest) = l.split_once(',').unwrap();
            let us = (t.parse::<f64>().unwrap() * 1e6).round() as u64;
            format!("{us}e-6,{rest}")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let record = read(&write(dir.path(), "micro.csv", micro.as_bytes())).unwrap();
    assert!((record.dt * 3000.0 - 1.0).abs() < 1e-6, "dt {}", record.dt);
    // A dropped sample is still a gap, named where it is.
    let path = write(
        dir.path(),
        "gap.csv",
        fast_record(600, 0.0, 6, Some(300)).as_bytes(),
    );
    assert!(matches!(
        read(&path),
        Err(DataError::Csv {
            line: Some(302),
            problem: CsvProblem::NotUniform { .. },
            ..
        })
    ));
    // Stamps rounded to 0.1 ms are too coarse (30 % of the step) to vouch for a uniform step.
    let path = write(
        dir.path(),
        "coarse.csv",
        fast_record(600, 0.0, 4, None).as_bytes(),
    );
    assert!(matches!(
        read(&path),
        Err(DataError::Csv {
            problem: CsvProblem::NotUniform { .. },
            ..
        })
    ));
}

#[test]
fn a_column_listed_twice_or_numbered_in_other_digits_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "good.csv", good_csv().as_bytes());
    let columns = Columns {
        inputs: None,
        outputs: Some(vec!["y1".into(), "y2".into(), "y1".into()]),
    };
    match read_file(&path, &ReadOptions::with_columns(columns.clone()), 0) {
        Err(DataError::Csv {
            line: Some(1),
            problem:
                CsvProblem::ListedTwice {
                    name,
                    role: Role::Output,
                    positions: [1, 3],
                },
            ..
        }) => assert_eq!(name, "y1"),
        other => panic!("{other:?}"),
    }
    let wide = good_csv().replacen("time,u1,y1,y2", "time,u1,y1,y2,y\u{ff15}", 1);
    let wide = wide
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                l.to_string()
            } else {
                format!("{l},0")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let path = write(dir.path(), "wide.csv", wide.as_bytes());
    match read(&path) {
        Err(DataError::Csv {
            problem: CsvProblem::NumberNotAscii { name },
            ..
        }) => assert_eq!(name, "y\u{ff15}"),
        other => panic!("{other:?}"),
    }
}
