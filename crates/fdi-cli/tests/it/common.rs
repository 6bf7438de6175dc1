use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The 5-DOF model that most tests simulate.
pub const FIVE_DOF: &str = "models/five-dof.toml";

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

/// [`fdi`] with owned arguments.
pub fn fdi_owned(args: &[String], threads: Option<usize>) -> Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    fdi(&refs, threads)
}

/// Runs the `fdi` binary with `args`, asserts that it succeeded and returns its stdout.
pub fn fdi_ok(args: &[&str]) -> String {
    succeeded(fdi(args, None))
}

/// Asserts that a run succeeded (its stderr in the message); returns its stdout.
pub fn succeeded(out: Output) -> String {
    assert!(out.status.success(), "{}", stderr(&out));
    String::from_utf8(out.stdout).unwrap()
}

/// `path` as a command-line argument.
pub fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Writes `contents` to the file `name` in `dir`; returns its path.
pub fn write_file(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, contents).unwrap();
    path
}

/// `path` with field `field` (0-based) of line `line` (1-based) replaced by `value`.
pub fn glitch(path: &Path, line: usize, field: usize, value: &str) {
    let text = fs::read_to_string(path).unwrap();
    let edited: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k + 1 != line {
                return l.to_string();
            }
            let mut cells: Vec<&str> = l.split(',').collect();
            cells[field] = value;
            cells.join(",")
        })
        .collect();
    fs::write(path, edited.join("\n") + "\n").unwrap();
}

/// The JSON document in the file `path`.
pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts a failed run with exactly one line of error text on stderr naming `needle`.
pub fn assert_one_line_error(out: &Output, needle: &str) {
    check_one_line_error("", out, needle);
}

/// [`assert_one_line_error`] for the case `case` of a table, named in every message.
pub fn assert_case_error(case: &str, out: &Output, needle: &str) {
    check_one_line_error(&format!("{case}: "), out, needle);
}

fn check_one_line_error(case: &str, out: &Output, needle: &str) {
    let text = stderr(out);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{case}exit code 1 expected: {text}"
    );
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "{case}one line expected: {text}"
    );
    assert!(text.starts_with("error: "), "{case}{text}");
    assert!(
        text.contains(needle),
        "{case}expected '{needle}' in: {text}"
    );
    assert!(!text.contains("panicked"), "{case}{text}");
}

/// Runs `fdi simulate` of `model` into `out` with `options` (words parted by white space) and
/// then `extra`, with RAYON_NUM_THREADS set if given.
pub fn simulate(
    model: &Path,
    out: &Path,
    options: &str,
    extra: &[&str],
    threads: Option<usize>,
) -> Output {
    let mut args = vec!["simulate", "--model", arg(model), "--out", arg(out)];
    args.extend(options.split_whitespace());
    args.extend_from_slice(extra);
    fdi(&args, threads)
}

/// Simulates `tests` records of the fixture `model`, `duration` seconds at 50 Hz with 5 % noise
/// and seed `seed`, into `dir` (extra arguments appended).
pub fn simulate_records(
    model: &str,
    dir: &Path,
    tests: usize,
    seed: u64,
    duration: &str,
    extra: &[&str],
) {
    let options =
        format!("--duration {duration} --dt 0.02 --noise 0.05 --tests {tests} --seed {seed}");
    succeeded(simulate(&fixture(model), dir, &options, extra, None));
}

/// Simulates `tests` records of the 5-DOF fixture into `dir` (extra arguments appended).
pub fn simulate_five_dof(dir: &Path, tests: usize, extra: &[&str]) {
    simulate_records(FIVE_DOF, dir, tests, 5, "40", extra);
}

/// Runs `fdi baseline` of the records in `healthy`, written to `out`, with `extra`.
pub fn baseline_run(healthy: &Path, out: &Path, extra: &[&str]) -> Output {
    let args = [
        &["baseline", "--healthy", arg(healthy), "--out", arg(out)],
        extra,
    ]
    .concat();
    fdi(&args, None)
}

/// Stores the baseline of `healthy` in `out` (quietly, `extra` appended); asserts success.
pub fn baseline(healthy: &Path, out: &Path, extra: &[&str]) {
    succeeded(baseline_run(healthy, out, &[&["--quiet"], extra].concat()));
}

/// Diagnoses `current` against a stored baseline; returns the JSON report.
pub fn diagnose(base: &Path, current: &Path, json: &Path) -> serde_json::Value {
    let args = [
        "diagnose",
        "--baseline",
        arg(base),
        "--current",
        arg(current),
        "--json",
        arg(json),
        "--quiet",
    ];
    succeeded(fdi(&args, None));
    read_json(json)
}

/// `fdi diagnose` of `current` against `healthy` writing every output (JSON, HTML report,
/// plots) into `out`: the report path is argument 8.
pub fn diagnose_args(healthy: &Path, current: &Path, out: &Path) -> Vec<String> {
    let path = |name: &str| out.join(name).display().to_string();
    let mut args = vec![
        "diagnose".to_string(),
        "--healthy".into(),
        healthy.display().to_string(),
        "--current".into(),
        current.display().to_string(),
    ];
    for (flag, name) in [
        ("--json", "r.json"),
        ("--report", "r.html"),
        ("--plots", "plots"),
    ] {
        args.push(flag.into());
        args.push(path(name));
    }
    args
}

/// A temporary directory with `healthy` five-DOF tests in `h/` (seed 1) and `current` ones in
/// `c/` (seed 2), each `seconds` long.
pub fn five_dof_sets(
    healthy: usize,
    current: usize,
    seconds: &str,
) -> (tempfile::TempDir, std::path::PathBuf, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let (h, c) = (dir.path().join("h"), dir.path().join("c"));
    simulate_records(FIVE_DOF, &h, healthy, 1, seconds, &[]);
    simulate_records(FIVE_DOF, &c, current, 2, seconds, &[]);
    (dir, h, c)
}
