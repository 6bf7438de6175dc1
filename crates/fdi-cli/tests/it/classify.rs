use std::fs;

use crate::common::*;

#[test]
fn classifies_coefficients_and_writes_json() {
    let dir = tempfile::tempdir().unwrap();
    let coeffs = dir.path().join("c.json");
    // The paper's multi-input "sensor dead" row of Table 2, peak at sensor 1.
    fs::write(
        &coeffs,
        r#"{"a_dis_chg": 2.39e2, "b_dis_chg": 1.02e1, "c_dis_chg": 3.79e3, "n_cc": 11.0,
            "c_disrow_peak": 41.8, "f_chg": 2.6, "c_disrow_peak_row": 1}"#,
    )
    .unwrap();
    let json = dir.path().join("d.json");
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            coeffs.to_str().unwrap(),
            "--inputs",
            "3",
            "--json",
            json.to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("diagnosis: sensor (sensor 1)"), "{text}");
    assert!(text.contains("C_disrow_peak = 4.180e1 > 1.000e1"), "{text}");
    let v: serde_json::Value = serde_json::from_str(&fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["diagnosis"]["class"], "sensor");
    assert_eq!(v["diagnosis"]["sensor"], 1);
    assert!(v["diagnosis"]["trace"].as_array().unwrap().len() >= 2);
}

#[test]
fn thresholds_and_single_input_rules_apply() {
    let dir = tempfile::tempdir().unwrap();
    let coeffs = dir.path().join("c.json");
    // Single-input "actuator dead" of Table 2.
    fs::write(
        &coeffs,
        r#"{"a_dis_chg": 118, "b_dis_chg": 6.71, "c_dis_chg": 4180, "n_cc": 4.31e-3, "c_disrow_peak": 1.52, "f_chg": 52.9}"#,
    )
    .unwrap();
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            coeffs.to_str().unwrap(),
            "--inputs",
            "1",
        ],
        None,
    );
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .starts_with("diagnosis: actuator")
    );
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            coeffs.to_str().unwrap(),
            "--inputs",
            "3",
        ],
        None,
    );
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .starts_with("diagnosis: structural")
    );
    let limits = dir.path().join("t.toml");
    fs::write(&limits, "f_chg = 100.0\n").unwrap();
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            coeffs.to_str().unwrap(),
            "--inputs",
            "3",
            "--thresholds",
            limits.to_str().unwrap(),
        ],
        None,
    );
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .starts_with("diagnosis: actuator")
    );
}

#[test]
fn bad_inputs_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        fs::write(&p, text).unwrap();
        p
    };
    let partial = write("partial.json", r#"{"a_dis_chg": 1.0}"#);
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            partial.to_str().unwrap(),
            "--inputs",
            "3",
        ],
        None,
    );
    assert_one_line_error(&out, "missing field `b_dis_chg`");
    let garbage = write("garbage.json", "not json");
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            garbage.to_str().unwrap(),
            "--inputs",
            "3",
        ],
        None,
    );
    assert_one_line_error(&out, "garbage.json: not valid JSON");
    let negative = write(
        "neg.json",
        r#"{"a_dis_chg": -1, "b_dis_chg": 1, "c_dis_chg": 1, "n_cc": 1, "c_disrow_peak": 1, "f_chg": 1}"#,
    );
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            negative.to_str().unwrap(),
            "--inputs",
            "3",
        ],
        None,
    );
    assert_one_line_error(&out, "a_dis_chg is -1");
    let limits = write("t.toml", "f_chang = 3\n");
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            negative.to_str().unwrap(),
            "--inputs",
            "3",
            "--thresholds",
            limits.to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "f_chang");
    let out = fdi(
        &[
            "classify",
            "--coefficients",
            negative.to_str().unwrap(),
            "--inputs",
            "0",
        ],
        None,
    );
    assert_one_line_error(&out, "--inputs must be at least 1");
}
