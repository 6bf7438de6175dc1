use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

/// Runs the `fdi` binary with `args`, with RAYON_NUM_THREADS set if given.
pub fn fdi(args: &[&str], threads: Option<usize>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_fdi"));
    cmd.args(args);
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t.to_string());
    }
    cmd.output().unwrap()
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts a failed run with exactly one line of error text on stderr naming `needle`.
pub fn assert_one_line_error(out: &Output, needle: &str) {
    let text = stderr(out);
    assert_eq!(out.status.code(), Some(1), "exit code 1 expected: {text}");
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "one line expected: {text}"
    );
    assert!(text.starts_with("error: "), "{text}");
    assert!(text.contains(needle), "expected '{needle}' in: {text}");
    assert!(!text.contains("panicked"), "{text}");
}

/// Simulates `tests` records of the 5-DOF fixture into `dir` (extra arguments appended).
pub fn simulate_five_dof(dir: &Path, tests: usize, extra: &[&str]) {
    let model = fixture("models/five-dof.toml");
    let tests = tests.to_string();
    let mut args = vec![
        "simulate",
        "--model",
        model.to_str().unwrap(),
        "--duration",
        "40",
        "--dt",
        "0.02",
        "--noise",
        "0.05",
        "--tests",
        &tests,
        "--seed",
        "5",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = fdi(&args, None);
    assert!(out.status.success(), "{}", stderr(&out));
}
