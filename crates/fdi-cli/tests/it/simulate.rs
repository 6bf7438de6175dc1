use std::fs;

use crate::common::*;

fn simulate(out: &std::path::Path, extra: &[&str], threads: Option<usize>) -> std::process::Output {
    let model = fixture("models/five-dof.toml");
    let mut args = vec![
        "simulate",
        "--model",
        model.to_str().unwrap(),
        "--excitation",
        "white",
        "--duration",
        "10",
        "--dt",
        "0.02",
        "--noise",
        "0.05",
        "--tests",
        "4",
        "--seed",
        "11",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    fdi(&args, threads)
}

#[test]
fn writes_one_csv_per_test_with_the_documented_header() {
    let dir = tempfile::tempdir().unwrap();
    let out = simulate(
        dir.path(),
        &[
            "--fault",
            "mass:4:scale=0.5",
            "--fault",
            "spring:2:scale=0.5",
        ],
        None,
    );
    assert!(out.status.success(), "{}", stderr(&out));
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
    assert!(
        simulate(one.path(), &["--fault", "sensor:1:dead"], Some(1))
            .status
            .success()
    );
    assert!(
        simulate(two.path(), &["--fault", "sensor:1:dead"], Some(2))
            .status
            .success()
    );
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
    let model = fixture("models/five-dof.toml");
    let out = fdi(
        &[
            "simulate",
            "--model",
            model.to_str().unwrap(),
            "--excitation",
            "impulse:2",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = fs::read_to_string(dir.path().join("test-001.csv")).unwrap();
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(&first[1..4], &[0.0, 1.0, 0.0]);
    let second: Vec<f64> = text
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(&second[1..4], &[0.0, 0.0, 0.0]);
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
        let out = simulate(dir.path(), extra, None);
        assert_one_line_error(&out, needle);
    }
    let out = fdi(
        &[
            "simulate",
            "--model",
            "/nonexistent.toml",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--out",
            "x",
        ],
        None,
    );
    assert_one_line_error(&out, "/nonexistent.toml");
    let bad = dir.path().join("bad.toml");
    fs::write(
        &bad,
        fs::read_to_string(fixture("models/five-dof.toml"))
            .unwrap()
            .replace("100.0, 30.0", "-100.0, 30.0"),
    )
    .unwrap();
    let out = fdi(
        &[
            "simulate",
            "--model",
            bad.to_str().unwrap(),
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--out",
            "x",
        ],
        None,
    );
    assert_one_line_error(&out, "mass 1 is -100");
    let indefinite = dir.path().join("indef.toml");
    fs::write(
        &indefinite,
        "[structure]\nkind = \"matrices\"\nmass = [[1.0, 2.0], [2.0, 1.0]]\nstiffness = [[1.0, 0.0], [0.0, 1.0]]\n[damping]\nmodal = [0.01, 0.01]\n[[actuators]]\ndof = 1\n[[sensors]]\ndof = 1\nquantity = \"displacement\"\n",
    )
    .unwrap();
    let out = fdi(
        &[
            "simulate",
            "--model",
            indefinite.to_str().unwrap(),
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--out",
            "x",
        ],
        None,
    );
    assert_one_line_error(&out, "not positive definite");
}
