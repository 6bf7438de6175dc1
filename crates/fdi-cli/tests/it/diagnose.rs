use std::fs;
use std::path::Path;

use crate::common::*;

/// Simulates `tests` records of `model` into `dir` with `faults`.
fn simulate(model: &str, dir: &Path, tests: usize, seed: u64, duration: &str, faults: &[&str]) {
    let model = fixture(model);
    let tests = tests.to_string();
    let seed = seed.to_string();
    let mut args = vec![
        "simulate",
        "--model",
        model.to_str().unwrap(),
        "--duration",
        duration,
        "--dt",
        "0.02",
        "--noise",
        "0.05",
        "--tests",
        &tests,
        "--seed",
        &seed,
        "--out",
        dir.to_str().unwrap(),
    ];
    for f in faults {
        args.push("--fault");
        args.push(f);
    }
    let out = fdi(&args, None);
    assert!(out.status.success(), "{}", stderr(&out));
}

fn baseline(healthy: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "baseline",
        "--healthy",
        healthy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let run = fdi(&args, None);
    assert!(run.status.success(), "{}", stderr(&run));
}

/// Diagnoses `current` against a stored baseline; returns the JSON report.
fn diagnose(base: &Path, current: &Path, json: &Path) -> serde_json::Value {
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            base.to_str().unwrap(),
            "--current",
            current.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
            "--quiet",
        ],
        None,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_str(&fs::read_to_string(json).unwrap()).unwrap()
}

fn check_cases(model: &str, cases: &[(&str, &[&str], &str, Option<u64>)]) {
    let dir = tempfile::tempdir().unwrap();
    let healthy = dir.path().join("healthy");
    simulate(model, &healthy, 20, 1, "40", &[]);
    let base = dir.path().join("base.json");
    baseline(&healthy, &base, &[]);
    for (name, faults, class, sensor) in cases {
        let current = dir.path().join(name);
        simulate(model, &current, 20, 2, "40", faults);
        let v = diagnose(&base, &current, &dir.path().join(format!("{name}.json")));
        assert_eq!(
            v["diagnosis"]["class"], *class,
            "{model} {name}: {}",
            v["diagnosis"]
        );
        assert_eq!(v["diagnosis"]["sensor"].as_u64(), *sensor, "{model} {name}");
        check_gains(&v, faults, &format!("{model} {name}"));
    }
}

/// A channel's gain fault is measured, in the JSON's coordinate-free evidence, as the gain
/// injected; a healthy set's gains are all 1 and its misfit within the two sets' noise.
fn check_gains(v: &serde_json::Value, faults: &[&str], what: &str) {
    let gains = |key: &str| -> Vec<f64> {
        v["evidence"][key]
            .as_array()
            .unwrap_or_else(|| panic!("{what}: no evidence.{key} in {v}"))
            .iter()
            .map(|g| g.as_f64().unwrap())
            .collect()
    };
    let (outputs, inputs) = (gains("output_gains"), gains("input_gains"));
    for fault in faults {
        let parts: Vec<&str> = fault.split(':').collect();
        let Some(gain) = parts.get(2).and_then(|p| p.strip_prefix("gain=")) else {
            continue;
        };
        let gain: f64 = gain.parse().unwrap();
        let channel: usize = parts[1].parse().unwrap();
        let measured = if parts[0] == "sensor" {
            &outputs
        } else {
            &inputs
        }[channel - 1];
        assert!(
            // Measured within 0.23 % on both models.
            (measured - gain).abs() < 0.03 * gain,
            "{what}: {fault} measured as gain {measured}"
        );
    }
    if faults.is_empty() {
        let worst = outputs
            .iter()
            .chain(&inputs)
            .map(|g| (g - 1.0).abs())
            .fold(0.0, f64::max);
        let misfit = v["evidence"]["misfit_chg"].as_f64().unwrap();
        // Measured 0.19 % and 0.03.
        assert!(worst < 0.05, "{what}: a healthy gain is off by {worst}");
        assert!(misfit < 2.0, "{what}: healthy misfit_chg {misfit}");
    }
}

#[test]
fn every_failure_type_on_the_five_dof_model() {
    check_cases(
        "models/five-dof.toml",
        &[
            ("healthy", &[], "healthy", None),
            ("sensor_damaged", &["sensor:1:gain=0.2"], "sensor", Some(1)),
            ("sensor_dead", &["sensor:4:dead"], "sensor", Some(4)),
            (
                "structural",
                &["mass:4:scale=0.5", "spring:2:scale=0.5"],
                "structural",
                None,
            ),
            ("actuator_dead", &["actuator:2:dead"], "actuator", None),
            ("actuator_damaged", &["actuator:1:gain=2"], "actuator", None),
        ],
    );
}

#[test]
fn every_failure_type_on_an_eight_dof_accelerometer_model() {
    check_cases(
        "models/foundation-chain-8.toml",
        &[
            ("healthy", &[], "healthy", None),
            ("sensor_damaged", &["sensor:5:gain=0.2"], "sensor", Some(5)),
            ("sensor_dead", &["sensor:2:dead"], "sensor", Some(2)),
            ("structural", &["mass:3:scale=0.8"], "structural", None),
            ("actuator_dead", &["actuator:2:dead"], "actuator", None),
            (
                "actuator_damaged",
                &["actuator:3:gain=0.5"],
                "actuator",
                None,
            ),
        ],
    );
}

#[test]
fn outputs_exit_codes_and_determinism() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, faulty) = (dir.path().join("h"), dir.path().join("f"));
    simulate("models/five-dof.toml", &healthy, 12, 1, "40", &[]);
    simulate(
        "models/five-dof.toml",
        &faulty,
        12,
        2,
        "40",
        &["sensor:2:gain=0.2"],
    );
    let (json, html, plots) = (
        dir.path().join("r.json"),
        dir.path().join("r.html"),
        dir.path().join("plots"),
    );
    let args = |threads: Option<usize>, fail: bool| {
        let mut a = vec![
            "diagnose".to_string(),
            "--healthy".into(),
            healthy.display().to_string(),
            "--current".into(),
            faulty.display().to_string(),
            "--json".into(),
            json.display().to_string(),
            "--report".into(),
            html.display().to_string(),
            "--plots".into(),
            plots.display().to_string(),
        ];
        if fail {
            a.push("--fail-on-fault".into());
        }
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        fdi(&refs, threads)
    };
    let out = args(Some(1), false);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("diagnosis: sensor (sensor 2): damaged (gain 0.20)"),
        "{text}"
    );
    for needle in [
        "A_dis_chg",
        "C_disrow_peak",
        "rule trace:",
        "identified frequencies",
        "order 10",
    ] {
        assert!(text.contains(needle), "{needle} missing:\n{text}");
    }
    let one = fs::read_to_string(&json).unwrap();
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    for key in [
        "diagnosis",
        "coefficients",
        "c_disrow",
        "frequencies_hz",
        "missing_modes",
        "order",
        "settings",
        "warnings",
    ] {
        assert!(v.get(key).is_some(), "{key} missing in the JSON");
    }
    for key in [
        "a_dis_chg",
        "b_dis_chg",
        "c_dis_chg",
        "n_cc",
        "c_disrow_peak",
        "f_chg",
    ] {
        assert!(v["coefficients"][key].as_f64().unwrap().is_finite());
    }
    assert_eq!(v["frequencies_hz"]["healthy"].as_array().unwrap().len(), 5);
    assert_eq!(v["c_disrow"].as_array().unwrap().len(), 5);
    let page = fs::read_to_string(&html).unwrap();
    assert!(
        page.starts_with("<!DOCTYPE html>") && page.contains("<svg") && page.contains("sensor 2")
    );
    assert!(
        !page.contains("<script") && !page.contains("src=\"http") && !page.contains("href=\"http")
    );
    for name in [
        "discordances.svg",
        "hankel-singular-values.svg",
        "frequencies.svg",
    ] {
        assert!(
            fs::read_to_string(plots.join(name))
                .unwrap()
                .starts_with("<svg"),
            "{name}"
        );
    }
    // Same JSON with two threads.
    assert!(args(Some(2), false).status.success());
    assert!(
        fs::read_to_string(&json).unwrap() == one,
        "the JSON differs between 1 and 2 threads"
    );
    // --fail-on-fault: 3 for a fault, 0 for healthy data.
    assert_eq!(args(None, true).status.code(), Some(3));
    let out = fdi(
        &[
            "diagnose",
            "--healthy",
            healthy.to_str().unwrap(),
            "--current",
            healthy.to_str().unwrap(),
            "--fail-on-fault",
            "--quiet",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .starts_with("diagnosis: healthy")
    );
}

#[test]
fn one_long_test_can_be_segmented_and_few_tests_augmented() {
    let dir = tempfile::tempdir().unwrap();
    let (long, faulty) = (dir.path().join("long"), dir.path().join("f"));
    // One 400 s test cut into 20 blocks of 1000 samples (20 s).
    simulate("models/five-dof.toml", &long, 1, 1, "400", &[]);
    simulate(
        "models/five-dof.toml",
        &faulty,
        1,
        2,
        "400",
        &["sensor:5:dead"],
    );
    let base = dir.path().join("b.json");
    baseline(&long, &base, &["--segments", "20"]);
    let stored: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&base).unwrap()).unwrap();
    assert_eq!(stored["baseline"]["tests"], 20);
    let v = diagnose(&base, &faulty, &dir.path().join("r.json"));
    assert_eq!(v["diagnosis"]["class"], "sensor");
    assert_eq!(v["diagnosis"]["sensor"], 5);
    assert_eq!(
        v["settings"]["current_realizations"], 20,
        "the current test is segmented like the healthy ones"
    );
    // Two healthy tests, each replaced by 10 noisy copies.
    let few = dir.path().join("few");
    simulate("models/five-dof.toml", &few, 2, 1, "40", &[]);
    let aug = dir.path().join("aug.json");
    baseline(
        &few,
        &aug,
        &["--augment", "10", "--noise", "0.05", "--seed", "4"],
    );
    let stored: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&aug).unwrap()).unwrap();
    assert_eq!(stored["baseline"]["tests"], 20);
}

#[test]
fn bad_inputs_give_one_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let healthy = dir.path().join("h");
    simulate("models/five-dof.toml", &healthy, 6, 1, "20", &[]);
    let base = dir.path().join("b.json");
    baseline(&healthy, &base, &[]);
    let h = healthy.to_str().unwrap();
    let b = base.to_str().unwrap();
    // An empty directory.
    let empty = dir.path().join("empty");
    fs::create_dir_all(&empty).unwrap();
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            b,
            "--current",
            empty.to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "no .csv files");
    // Data of another structure (other channels) against the baseline.
    let other = dir.path().join("other");
    simulate("models/foundation-chain-8.toml", &other, 3, 1, "20", &[]);
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            b,
            "--current",
            other.to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(
        &out,
        "the current tests have 3 inputs and 8 outputs, the baseline 3 and 5",
    );
    // A directory mixing channel counts.
    let mixed = dir.path().join("mixed");
    simulate("models/five-dof.toml", &mixed, 2, 1, "20", &[]);
    fs::copy(other.join("test-001.csv"), mixed.join("test-003.csv")).unwrap();
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            b,
            "--current",
            mixed.to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "test-003.csv has 3 inputs and 8 outputs");
    // Another sample interval.
    let slow = dir.path().join("slow");
    let model = fixture("models/five-dof.toml");
    let run = fdi(
        &[
            "simulate",
            "--model",
            model.to_str().unwrap(),
            "--duration",
            "40",
            "--dt",
            "0.04",
            "--noise",
            "0.05",
            "--tests",
            "2",
            "--out",
            slow.to_str().unwrap(),
        ],
        None,
    );
    assert!(run.status.success());
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            b,
            "--current",
            slow.to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "sample interval 0.04 s, the baseline 0.02 s");
    // A truncated baseline, and one from another format version.
    let text = fs::read_to_string(&base).unwrap();
    let cut = dir.path().join("cut.json");
    fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            cut.to_str().unwrap(),
            "--current",
            h,
        ],
        None,
    );
    assert_one_line_error(&out, "cut.json: not a valid baseline file");
    let old = dir.path().join("old.json");
    fs::write(
        &old,
        text.replace("\"format_version\":2", "\"format_version\":7"),
    )
    .unwrap();
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            old.to_str().unwrap(),
            "--current",
            h,
        ],
        None,
    );
    assert_one_line_error(&out, "format version 7");
    // Hand edits: a stated order that the stored matrices do not have, a number out of range.
    for (edit, needle) in [
        (
            text.replacen("\"order\":10", "\"order\":12", 1),
            "inconsistent baseline: the reference realization does not match",
        ),
        (
            text.replacen("\"dt\":0.02", "\"dt\":1e999", 1),
            "not a valid baseline file",
        ),
        (
            text.replacen("\"dt\":0.02", "\"dt\":-0.02", 1),
            "inconsistent baseline: sample interval -0.02",
        ),
    ] {
        assert_ne!(edit, text, "the edit for '{needle}' changed nothing");
        let edited = dir.path().join("edited.json");
        fs::write(&edited, edit).unwrap();
        let out = fdi(
            &[
                "diagnose",
                "--baseline",
                edited.to_str().unwrap(),
                "--current",
                h,
            ],
            None,
        );
        assert_one_line_error(&out, needle);
    }
    // Options that a stored baseline fixes, and options that go together.
    let out = fdi(
        &["diagnose", "--baseline", b, "--current", h, "--order", "12"],
        None,
    );
    assert_one_line_error(&out, "fixed by the baseline");
    let out = fdi(
        &[
            "baseline",
            "--healthy",
            h,
            "--augment",
            "5",
            "--out",
            dir.path().join("x.json").to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "--augment N and --noise LEVEL go together");
    let out = fdi(
        &[
            "diagnose",
            "--healthy",
            h,
            "--current",
            h,
            "--stats",
            "fancy",
        ],
        None,
    );
    // A value outside the choices is a usage error, reported by the argument parser.
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(
        text.starts_with("error: invalid value 'fancy' for '--stats <robust|paper>'")
            && text.contains("(robust or paper)"),
        "{text}"
    );
    let out = fdi(
        &[
            "diagnose",
            "--healthy",
            h,
            "--current",
            h,
            "--json",
            "/nonexistent/dir/r.json",
        ],
        None,
    );
    assert_one_line_error(&out, "/nonexistent/dir does not exist");
    // The paper's estimator cannot handle more variables than realizations: a clear error.
    let out = fdi(
        &[
            "diagnose",
            "--healthy",
            h,
            "--current",
            h,
            "--stats",
            "paper",
        ],
        None,
    );
    assert_one_line_error(&out, "is singular (10 variables from 6 realizations)");
    // Named columns that do not exist.
    let out = fdi(
        &[
            "diagnose",
            "--healthy",
            h,
            "--current",
            h,
            "--outputs",
            "y1,y9",
        ],
        None,
    );
    assert_one_line_error(&out, "no column `y9`");
}

/// Copies every CSV file of `from` into `to`, with column `column` (header name) replaced by
/// `value` on every row, or by a copy of column `value` if that names a column.
fn rewrite_column(from: &Path, to: &Path, column: &str, value: &str) {
    fs::create_dir_all(to).unwrap();
    for entry in fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let text = fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let at = header.iter().position(|h| *h == column).unwrap();
        let source = header.iter().position(|h| *h == value);
        let mut out = header.join(",");
        out.push('\n');
        for line in lines {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells[at] = source.map_or(value, |s| cells[s]);
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        fs::write(to.join(path.file_name().unwrap()), out).unwrap();
    }
}

#[test]
fn degenerate_channels_are_diagnosed_or_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, current) = (dir.path().join("h"), dir.path().join("c"));
    simulate("models/five-dof.toml", &healthy, 12, 1, "40", &[]);
    simulate("models/five-dof.toml", &current, 12, 2, "40", &[]);
    let base = dir.path().join("b.json");
    baseline(&healthy, &base, &[]);
    // In current data a stuck or silent sensor, or an actuator whose measured force is zero,
    // is a failure to diagnose, with a warning saying what was done.
    for (column, value, class, sensor, warning) in [
        ("y3", "0", "sensor", Some(3), "current output 3 is constant"),
        (
            "y3",
            "2.5",
            "sensor",
            Some(3),
            "current output 3 is constant",
        ),
        ("u2", "0", "actuator", None, "current input 2 is constant"),
    ] {
        let broken = dir.path().join(format!("{column}-{value}"));
        rewrite_column(&current, &broken, column, value);
        let v = diagnose(&base, &broken, &dir.path().join("r.json"));
        assert_eq!(v["diagnosis"]["class"], class, "{column}={value}");
        assert_eq!(
            v["diagnosis"]["sensor"].as_u64(),
            sensor,
            "{column}={value}"
        );
        let warnings = v["warnings"].as_array().unwrap();
        assert!(
            warnings
                .iter()
                .any(|w| w.as_str().unwrap().starts_with(warning)),
            "{warnings:?}"
        );
        for (name, c) in v["coefficients"].as_object().unwrap() {
            assert!(c.as_f64().is_some_and(f64::is_finite), "{name} = {c}");
        }
    }
    // In healthy data the same channels make no baseline; nor do two proportional inputs,
    // anywhere.
    let h = healthy.to_str().unwrap();
    for (column, value, needle) in [
        ("y3", "0", "output 3 is identically zero"),
        ("y3", "2.5", "output 3 is constant (2.5)"),
        ("u2", "u1", "input 1 and input 2 are proportional"),
    ] {
        let broken = dir.path().join(format!("healthy-{column}-{value}"));
        rewrite_column(&healthy, &broken, column, value);
        let out = fdi(
            &[
                "baseline",
                "--healthy",
                broken.to_str().unwrap(),
                "--out",
                dir.path().join("x.json").to_str().unwrap(),
            ],
            None,
        );
        assert_one_line_error(&out, needle);
        let out = fdi(
            &[
                "diagnose",
                "--healthy",
                h,
                "--current",
                broken.to_str().unwrap(),
            ],
            None,
        );
        if column == "u2" {
            assert_one_line_error(&out, needle);
        } else {
            assert!(out.status.success(), "{}", stderr(&out));
        }
    }
    // Noisy copies would make a stuck channel look alive: the test itself is checked.
    let stuck = dir.path().join("healthy-y3-2.5");
    let out = fdi(
        &[
            "baseline",
            "--healthy",
            stuck.to_str().unwrap(),
            "--augment",
            "3",
            "--noise",
            "0.05",
            "--out",
            dir.path().join("x.json").to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "output 3 is constant (2.5)");
    assert!(!dir.path().join("x.json").exists());
    // Every input silent: nothing to diagnose from.
    let quiet = dir.path().join("quiet");
    rewrite_column(&current, &quiet, "u1", "0");
    let quieter = dir.path().join("quieter");
    rewrite_column(&quiet, &quieter, "u2", "0");
    let quietest = dir.path().join("quietest");
    rewrite_column(&quieter, &quietest, "u3", "0");
    let out = fdi(
        &[
            "diagnose",
            "--baseline",
            base.to_str().unwrap(),
            "--current",
            quietest.to_str().unwrap(),
        ],
        None,
    );
    assert_one_line_error(&out, "every input is constant over the record");
}
