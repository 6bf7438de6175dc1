use std::path::Path;
use std::process::Output;

use crate::common::*;

/// Runs `fdi classify` on the coefficients file `coeffs` with `extra`.
fn classify(coeffs: &Path, extra: &[&str]) -> Output {
    fdi(
        &[&["classify", "--coefficients", arg(coeffs)], extra].concat(),
        None,
    )
}

/// The paper's multi-input "sensor dead" row of Table 2, peak at sensor 1.
const SENSOR_DEAD: &str = r#"{"a_dis_chg": 2.39e2, "b_dis_chg": 1.02e1, "c_dis_chg": 3.79e3, "n_cc": 11.0,
    "c_disrow_peak": 41.8, "f_chg": 2.6, "c_disrow_peak_row": 1}"#;

/// Single-input "actuator dead" of Table 2.
const ACTUATOR_DEAD: &str = r#"{"a_dis_chg": 118, "b_dis_chg": 6.71, "c_dis_chg": 4180, "n_cc": 4.31e-3, "c_disrow_peak": 1.52, "f_chg": 52.9}"#;

#[test]
fn classifies_coefficients_and_writes_json() {
    let dir = tempfile::tempdir().unwrap();
    let coeffs = write_file(dir.path(), "c.json", SENSOR_DEAD);
    let json = dir.path().join("d.json");
    let text = succeeded(classify(&coeffs, &["--inputs", "3", "--json", arg(&json)]));
    assert!(text.starts_with("diagnosis: sensor (sensor 1)"), "{text}");
    assert!(text.contains("C_disrow_peak = 4.180e1 > 1.000e1"), "{text}");
    let v = read_json(&json);
    assert_eq!(v["diagnosis"]["class"], "sensor");
    assert_eq!(v["diagnosis"]["sensor"], 1);
    assert!(v["diagnosis"]["trace"].as_array().unwrap().len() >= 2);
}

#[test]
fn thresholds_and_single_input_rules_apply() {
    let dir = tempfile::tempdir().unwrap();
    let coeffs = write_file(dir.path(), "c.json", ACTUATOR_DEAD);
    let limits = write_file(dir.path(), "t.toml", "f_chg = 100.0\n");
    let cases: [(&str, &[&str], &str); 3] = [
        ("one input", &["--inputs", "1"], "diagnosis: actuator"),
        ("three inputs", &["--inputs", "3"], "diagnosis: structural"),
        (
            "three inputs, f_chg limit 100",
            &["--inputs", "3", "--thresholds", arg(&limits)],
            "diagnosis: actuator",
        ),
    ];
    for (case, extra, start) in cases {
        let text = String::from_utf8(classify(&coeffs, extra).stdout).unwrap();
        assert!(text.starts_with(start), "{case}: {text}");
    }
}

#[test]
fn bad_inputs_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let partial = write_file(dir.path(), "partial.json", r#"{"a_dis_chg": 1.0}"#);
    let garbage = write_file(dir.path(), "garbage.json", "not json");
    let negative = write_file(
        dir.path(),
        "neg.json",
        r#"{"a_dis_chg": -1, "b_dis_chg": 1, "c_dis_chg": 1, "n_cc": 1, "c_disrow_peak": 1, "f_chg": 1}"#,
    );
    let limits = write_file(dir.path(), "t.toml", "f_chang = 3\n");
    let cases: [(&str, &Path, &[&str], &str); 5] = [
        (
            "partial",
            &partial,
            &["--inputs", "3"],
            "missing field `b_dis_chg`",
        ),
        (
            "garbage",
            &garbage,
            &["--inputs", "3"],
            "garbage.json: not valid JSON",
        ),
        ("negative", &negative, &["--inputs", "3"], "a_dis_chg is -1"),
        (
            "misspelt threshold",
            &negative,
            &["--inputs", "3", "--thresholds", arg(&limits)],
            "f_chang",
        ),
        (
            "no inputs",
            &negative,
            &["--inputs", "0"],
            "--input-count must be at least 1",
        ),
    ];
    for (case, coeffs, extra, needle) in cases {
        assert_case_error(case, &classify(coeffs, extra), needle);
    }
}

#[test]
fn a_diagnose_report_classifies_to_the_verdict_diagnose_gave() {
    let dir = tempfile::tempdir().unwrap();
    let healthy = fixture("examples/healthy");
    for (case, rules) in [
        ("sensor-2-damaged", "improved"),
        ("actuator-2-dead", "improved"),
        ("structural", "improved"),
        ("sensor-2-damaged", "paper"),
        ("actuator-2-dead", "paper"),
    ] {
        let report = dir.path().join(format!("{case}-{rules}.json"));
        succeeded(fdi(
            &[
                "diagnose",
                "--healthy",
                arg(&healthy),
                "--current",
                arg(&fixture(&format!("examples/{case}"))),
                "--rules",
                rules,
                "--json",
                arg(&report),
                "--quiet",
            ],
            None,
        ));
        let again = dir.path().join(format!("{case}-{rules}-classified.json"));
        // No --inputs: the report's settings give them.
        succeeded(fdi(
            &[
                "classify",
                "--coefficients",
                arg(&report),
                "--json",
                arg(&again),
            ],
            None,
        ));
        let (a, b) = (read_json(&report), read_json(&again));
        assert_eq!(
            a["diagnosis"], b["diagnosis"],
            "{case} with the {rules} rules"
        );
    }
}
