use std::fs;
use std::path::Path;
use std::process::Output;

use crate::common::*;

/// Four 10 s records of the 5-DOF model under white-noise excitation, into `out`.
fn simulate_white(out: &Path, extra: &[&str], threads: Option<usize>) -> Output {
    let options = "--excitation white --duration 10 --dt 0.02 --noise 0.05 --tests 4 --seed 11";
    simulate(&fixture(FIVE_DOF), out, options, extra, threads)
}

#[test]
fn writes_one_csv_per_test_with_the_documented_header() {
    let dir = tempfile::tempdir().unwrap();
    let faults = [
        "--fault",
        "mass:4:scale=0.5",
        "--fault",
        "spring:2:scale=0.5",
    ];
    succeeded(simulate_white(dir.path(), &faults, None));
    let mut names: Vec<String> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "test-001.csv",
            "test-002.csv",
            "test-003.csv",
            "test-004.csv"
        ]
    );
    let text = fs::read_to_string(dir.path().join("test-001.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "time,u1,u2,u3,y1,y2,y3,y4,y5");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 500);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 9);
        assert!((row[0] - k as f64 * 0.02).abs() < 1e-12);
    }
    // Unit-variance commands.
    let var: f64 = rows.iter().map(|r| r[1] * r[1]).sum::<f64>() / rows.len() as f64;
    assert!((var - 1.0).abs() < 0.2, "command variance {var}");
}

#[test]
fn files_are_identical_for_one_and_two_threads() {
    let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for (dir, threads) in [(&one, 1), (&two, 2)] {
        let out = simulate_white(dir.path(), &["--fault", "sensor:1:dead"], Some(threads));
        assert!(out.status.success(), "{threads} threads: {}", stderr(&out));
    }
    for k in 1..=4 {
        let name = format!("test-{k:03}.csv");
        let a = fs::read(one.path().join(&name)).unwrap();
        let b = fs::read(two.path().join(&name)).unwrap();
        assert!(a == b, "{name} differs between thread counts");
    }
}

#[test]
fn impulse_excitation_pulses_at_time_zero() {
    let dir = tempfile::tempdir().unwrap();
    let options = "--excitation impulse:2 --duration 1 --dt 0.01";
    succeeded(simulate(&fixture(FIVE_DOF), dir.path(), options, &[], None));
    let text = fs::read_to_string(dir.path().join("test-001.csv")).unwrap();
    let row = |k: usize| -> Vec<f64> {
        let line = text.lines().nth(k).unwrap();
        line.split(',').map(|v| v.parse().unwrap()).collect()
    };
    assert_eq!(&row(1)[1..4], &[0.0, 1.0, 0.0]);
    assert_eq!(&row(2)[1..4], &[0.0, 0.0, 0.0]);
}

#[test]
fn bad_input_gives_one_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["--fault", "sensor:6:dead"], "sensor 6 is out of range"),
        (&["--fault", "valve:1:dead"], "unknown kind 'valve'"),
        (&["--fault", "actuator:0:dead"], "indices start at 1"),
        (&["--fault", "spring:2:scale=abc"], "not a finite number"),
        (&["--dt", "0"], "--dt must be a positive"),
        (&["--excitation", "sine"], "unknown excitation 'sine'"),
    ];
    for (extra, needle) in cases {
        let out = simulate_white(dir.path(), extra, None);
        assert_case_error(&extra.join(" "), &out, needle);
    }
    let bad = write_file(
        dir.path(),
        "bad.toml",
        fs::read_to_string(fixture(FIVE_DOF))
            .unwrap()
            .replace("100.0, 30.0", "-100.0, 30.0"),
    );
    let indefinite = write_file(
        dir.path(),
        "indef.toml",
        "[structure]\nkind = \"matrices\"\nmass = [[1.0, 2.0], [2.0, 1.0]]\nstiffness = [[1.0, 0.0], [0.0, 1.0]]\n[damping]\nmodal = [0.01, 0.01]\n[[actuators]]\ndof = 1\n[[sensors]]\ndof = 1\nquantity = \"displacement\"\n",
    );
    for (model, needle) in [
        (Path::new("/nonexistent.toml"), "/nonexistent.toml"),
        (&bad, "mass 1 is -100"),
        (&indefinite, "not positive definite"),
    ] {
        let out = simulate(model, Path::new("x"), "--duration 1 --dt 0.01", &[], None);
        assert_case_error(&model.display().to_string(), &out, needle);
    }
}

#[test]
fn negative_numbers_reach_the_range_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("data");
    for (options, needle) in [
        (
            "--duration 2 --dt -0.01",
            "--dt must be a positive number of seconds, got -0.01",
        ),
        (
            "--duration -2 --dt 0.01",
            "--duration must be a positive number of seconds, got -2",
        ),
        ("--duration 2 --dt 0.01 --noise -0.1", "noise"),
    ] {
        let run = simulate(&fixture(FIVE_DOF), &out, options, &[], None);
        // A range error (exit 1), not the argument parser's "unexpected argument '-0'" (2).
        assert_eq!(run.status.code(), Some(1), "{options}: {}", stderr(&run));
        assert_case_error(options, &run, needle);
    }
}
