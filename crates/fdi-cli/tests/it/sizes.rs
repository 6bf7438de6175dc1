//! Sizes the data cannot support, or memory cannot hold, are refused before anything is
//! allocated: one error line, exit code 1, no panic or abort.

use crate::common::*;

#[test]
fn hankel_sizes_beyond_the_record_or_memory_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    // 10 s at 50 Hz: 500 samples.
    simulate_records(FIVE_DOF, &data, 4, 1, "10", &[]);
    let test = data.join("test-001.csv");
    let config = write_file(
        dir.path(),
        "big.toml",
        "[identification]\nalpha = 1000\nbeta = 1000\nobserver_order = 6\n",
    );
    let out_json = dir.path().join("b.json");
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "identify, 300 x 300 blocks on 500 samples",
            vec!["identify", "--data", arg(&test), "--hankel", "300,300"],
            "needs 601 Markov parameters, more than the 500 samples",
        ),
        (
            "identify, 20000 x 20000 blocks (the faer allocation panic before)",
            vec!["identify", "--data", arg(&test), "--hankel", "20000,20000"],
            "(3.0 GiB); at most 2 GiB is allowed",
        ),
        (
            "identify, a Hankel matrix no memory holds",
            vec![
                "identify",
                "--data",
                arg(&test),
                "--hankel",
                "99999999999999,3",
            ],
            "GiB is allowed",
        ),
        (
            "baseline, 1000 x 1000 blocks from a settings file",
            vec![
                "baseline",
                "--healthy",
                arg(&data),
                "--out",
                arg(&out_json),
                "--config",
                arg(&config),
                "--quiet",
            ],
            "needs 2001 Markov parameters, more than the 500 samples",
        ),
    ];
    for (case, args, needle) in cases {
        let start = std::time::Instant::now();
        let out = fdi(&args, None);
        assert_case_error(case, &out, needle);
        assert_eq!(out.status.code(), Some(1), "{case}");
        // Refused before any heavy work (the 1000 x 1000 case ran past a minute before).
        assert!(
            start.elapsed().as_secs() < 30,
            "{case}: {:?}",
            start.elapsed()
        );
    }
    assert!(!out_json.exists());
}

#[test]
fn counts_beyond_what_helps_are_refused_or_clamped() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    simulate_records(FIVE_DOF, &data, 2, 1, "10", &[]);
    let out = dir.path().join("b.json");
    let baseline_with = |augment: &str, noise: &str| {
        fdi(
            &[
                "baseline",
                "--healthy",
                arg(&data),
                "--out",
                arg(&out),
                "--augment",
                augment,
                "--noise",
                noise,
                "--quiet",
            ],
            None,
        )
    };
    // It grew at 600 MB/s before.
    assert_one_line_error(&baseline_with("100000", "0.05"), "at most 1000");
    assert_one_line_error(
        &baseline_with("3", "1e300"),
        "augment_noise is 1e300, above 1",
    );
    assert!(!out.exists());
    // A thread count far beyond the cores is clamped with a warning, and the run completes.
    let threads = simulate(
        &fixture(FIVE_DOF),
        &dir.path().join("threads"),
        "--duration 2 --dt 0.02 --tests 3",
        &[],
        Some(100000),
    );
    let warning = stderr(&threads);
    assert!(threads.status.success(), "{warning}");
    assert!(
        warning.contains("RAYON_NUM_THREADS=100000 is more than 4 per core"),
        "{warning}"
    );
}
