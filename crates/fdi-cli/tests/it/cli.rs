//! The command line as a whole: `-` for standard input and output, the JSON report against its
//! schema, the errors of missing options, `--version`, `--wide` and `completions`.

use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::common::*;

/// Runs `fdi` with `args`, `input` on its standard input.
fn fdi_with_stdin(args: &[&str], input: &[u8], dir: &Path) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_fdi"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

fn examples(set: &str) -> String {
    fixture("examples").join(set).display().to_string()
}

fn schema() -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/report.schema.json");
    read_json(&path)
}

#[test]
fn real_reports_match_the_documented_schema() {
    let validator = jsonschema::validator_for(&schema()).unwrap();
    assert_eq!(
        schema()["properties"]["format_version"]["const"],
        fdi_report::REPORT_FORMAT_VERSION,
        "docs/report.schema.json and REPORT_FORMAT_VERSION disagree"
    );
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("b.json");
    baseline(Path::new(&examples("healthy")), &base, &[]);
    for set in [
        "sensor-2-damaged",
        "actuator-2-dead",
        "structural",
        "healthy",
    ] {
        let json = dir.path().join(format!("{set}.json"));
        let report = diagnose(&base, Path::new(&examples(set)), &json);
        let errors: Vec<String> = validator
            .iter_errors(&report)
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{set}: {errors:#?}");
        assert_eq!(report["settings"]["baseline"], base.display().to_string());
        assert_eq!(report["settings"]["healthy"], examples("healthy"));
    }
    // The schema does catch a report that strays from it.
    let mut wrong = read_json(&dir.path().join("sensor-2-damaged.json"));
    wrong["diagnosis"]["sensor"] = serde_json::json!(0);
    assert!(!validator.is_valid(&wrong));
    wrong["diagnosis"]["sensor"] = serde_json::json!(2);
    assert!(validator.is_valid(&wrong));
    wrong["extra"] = serde_json::json!(1);
    assert!(!validator.is_valid(&wrong));
}

#[test]
fn the_failed_actuator_is_a_field_numbered_from_one() {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("b.json");
    baseline(Path::new(&examples("healthy")), &base, &[]);
    let v = diagnose(
        &base,
        Path::new(&examples("actuator-2-dead")),
        &dir.path().join("r.json"),
    );
    assert_eq!(v["diagnosis"]["class"], "actuator");
    assert_eq!(v["diagnosis"]["actuator"], 2);
    assert!(v["diagnosis"]["sensor"].is_null());
    let v = diagnose(
        &base,
        Path::new(&examples("sensor-2-damaged")),
        &dir.path().join("s.json"),
    );
    assert!(v["diagnosis"]["actuator"].is_null());
}

#[test]
fn a_dash_is_standard_output_and_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let healthy = examples("healthy");
    // baseline --json -: the baseline on stdout, the summary on stderr, no file named '-'.
    let out = fdi_with_stdin(
        &["baseline", "--healthy", &healthy, "--json", "-", "--quiet"],
        b"",
        dir.path(),
    );
    let stored = succeeded_keep(&out);
    assert!(stored.starts_with("{\"created_by\""), "{stored}");
    assert!(stderr(&out).contains("written to standard output"));
    assert!(!dir.path().join("-").exists());
    // diagnose --baseline - --json -: the baseline read from stdin, the report to stdout.
    let current = examples("sensor-2-damaged");
    let out = fdi_with_stdin(
        &[
            "diagnose",
            "--baseline",
            "-",
            "--current",
            &current,
            "--json",
            "-",
            "--quiet",
        ],
        stored.as_bytes(),
        dir.path(),
    );
    let report: serde_json::Value = serde_json::from_str(&succeeded_keep(&out)).unwrap();
    assert_eq!(report["diagnosis"]["sensor"], 2);
    assert!(stderr(&out).starts_with("diagnosis: sensor (sensor 2)"));
    // classify --coefficients -: the report read back from stdin.
    let out = fdi_with_stdin(
        &["classify", "--coefficients", "-"],
        report.to_string().as_bytes(),
        dir.path(),
    );
    assert!(succeeded_keep(&out).starts_with("diagnosis: sensor (sensor 2)"));
    // identify --data -: a record on stdin, named so in the report.
    let record = std::fs::read(fixture("examples/healthy/test-001.csv")).unwrap();
    let out = fdi_with_stdin(&["identify", "--data", "-"], &record, dir.path());
    let text = succeeded_keep(&out);
    assert!(
        text.starts_with("standard input: 500 samples, 3 inputs"),
        "{text}"
    );
    assert!(!dir.path().join("-").exists());
    // Two outputs cannot share standard output.
    let out = fdi_with_stdin(
        &[
            "diagnose",
            "--healthy",
            &healthy,
            "--current",
            &current,
            "--json",
            "-",
            "--report",
            "-",
        ],
        b"",
        dir.path(),
    );
    assert_one_line_error(&out, "both name standard output");
}

/// [`succeeded`] that leaves the output to be inspected.
fn succeeded_keep(out: &Output) -> String {
    assert!(out.status.success(), "{}", stderr(out));
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn without_a_healthy_side_the_error_names_both_options() {
    let out = fdi(&["diagnose", "--current", "c"], None);
    assert_eq!(out.status.code(), Some(2));
    let text = stderr(&out);
    assert!(
        text.contains("--healthy") && text.contains("--baseline"),
        "{text}"
    );
}

#[test]
fn version_and_completions() {
    let version = succeeded(fdi(&["--version"], None));
    assert_eq!(version.trim(), format!("fdi {}", env!("CARGO_PKG_VERSION")));
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let script = succeeded(fdi(&["completions", shell], None));
        assert!(
            script.contains("diagnose") && script.contains("modal"),
            "{shell}"
        );
    }
    let out = fdi(&["completions", "tcsh"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("tcsh"));
}

#[test]
fn lines_fit_in_100_columns_unless_wide() {
    let healthy = examples("healthy");
    let current = examples("structural");
    let args = [
        "diagnose",
        "--healthy",
        &healthy,
        "--current",
        &current,
        "--quiet",
    ];
    let narrow = succeeded(fdi(&args, None));
    let widest = |t: &str| t.lines().map(|l| l.chars().count()).max().unwrap();
    assert!(widest(&narrow) <= 100, "{narrow}");
    let wide = succeeded(fdi(&[&args[..], &["--wide"]].concat(), None));
    assert!(widest(&wide) > 100, "{wide}");
    assert!(wide.lines().count() < narrow.lines().count());
    // Multi-input: the single-input n_cc test is not shown.
    assert!(!narrow.contains("n_cc / n_cc_healthy"));
}

/// Single-input "actuator dead" of Table 2: f_chg 52.9, so a limit of 100 changes the verdict.
const ACTUATOR_DEAD: &str = r#"{"a_dis_chg": 118, "b_dis_chg": 6.71, "c_dis_chg": 4180, "n_cc": 4.31e-3, "c_disrow_peak": 1.52, "f_chg": 52.9}"#;

#[test]
fn settings_read_from_standard_input_act_as_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let model = fixture("models/five-dof.toml");
    let from_file = fdi_ok(&["modal", "--model", arg(&model)]);
    let piped = fdi_with_stdin(
        &["modal", "--model", "-"],
        &std::fs::read(&model).unwrap(),
        dir.path(),
    );
    assert_eq!(succeeded(piped), from_file);

    let coeffs = write_file(dir.path(), "c.json", ACTUATOR_DEAD);
    let limits = write_file(dir.path(), "t.toml", "f_chg = 100.0\n");
    let classify = [
        "classify",
        "--coefficients",
        arg(&coeffs),
        "--input-count",
        "1",
    ];
    let with_file = fdi_ok(&[&classify[..], &["--thresholds", arg(&limits)]].concat());
    let piped = fdi_with_stdin(
        &[&classify[..], &["--thresholds", "-"]].concat(),
        b"f_chg = 100.0\n",
        dir.path(),
    );
    let piped = succeeded(piped);
    assert_eq!(piped, with_file);
    assert_ne!(
        piped,
        fdi_ok(&classify),
        "the piped thresholds were not applied"
    );
}

#[test]
fn bad_settings_on_standard_input_are_named_so() {
    let dir = tempfile::tempdir().unwrap();
    let model = fdi_with_stdin(&["modal", "--model", "-"], b"name = 3\n", dir.path());
    assert_one_line_error(&model, "invalid model file standard input");
    let limits = write_file(dir.path(), "c.json", ACTUATOR_DEAD);
    let thresholds = fdi_with_stdin(
        &[
            "classify",
            "--coefficients",
            arg(&limits),
            "--input-count",
            "1",
            "--thresholds",
            "-",
        ],
        b"f_chg = \"high\"\n",
        dir.path(),
    );
    assert_one_line_error(&thresholds, "standard input");
    let healthy = examples("healthy");
    let json = dir.path().join("b.json");
    let config = fdi_with_stdin(
        &[
            "baseline",
            "--healthy",
            &healthy,
            "--config",
            "-",
            "--json",
            arg(&json),
        ],
        b"no_such_key = 1\n",
        dir.path(),
    );
    assert_one_line_error(&config, "invalid settings in standard input");
    assert!(!json.exists());
    // Standard input is read once.
    let twice = fdi_with_stdin(
        &["classify", "--coefficients", "-", "--thresholds", "-"],
        b"",
        dir.path(),
    );
    assert_one_line_error(
        &twice,
        "--coefficients and --thresholds both read standard input",
    );
}
