use std::fs;

use crate::common::*;

/// Diagnoses, against a baseline of `model`, healthy data and then each case (name, faults,
/// expected class, expected sensor).
fn check_cases(model: &str, cases: &[(&str, &[&str], &str, Option<u64>)]) {
    let dir = tempfile::tempdir().unwrap();
    let healthy = dir.path().join("healthy");
    simulate_records(model, &healthy, 20, 1, "40", &[]);
    let base = dir.path().join("base.json");
    baseline(&healthy, &base, &[]);
    let healthy_case: (&str, &[&str], &str, Option<u64>) = ("healthy", &[], "healthy", None);
    for (name, faults, class, sensor) in std::iter::once(&healthy_case).chain(cases) {
        let current = dir.path().join(format!("current-{name}"));
        let faults_args: Vec<&str> = faults.iter().flat_map(|f| ["--fault", f]).collect();
        simulate_records(model, &current, 20, 2, "40", &faults_args);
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
        FIVE_DOF,
        &[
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
fn outputs_and_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, faulty) = (dir.path().join("h"), dir.path().join("f"));
    simulate_records(FIVE_DOF, &healthy, 12, 1, "40", &[]);
    let fault = ["--fault", "sensor:2:gain=0.2"];
    simulate_records(FIVE_DOF, &faulty, 12, 2, "40", &fault);
    let (json, html, plots) = (
        dir.path().join("r.json"),
        dir.path().join("r.html"),
        dir.path().join("plots"),
    );
    let args = |threads: Option<usize>, fail: bool| {
        let mut a = diagnose_args(&healthy, &faulty, dir.path());
        if fail {
            a.push("--fail-on-fault".into());
        }
        fdi_owned(&a, threads)
    };
    let text = succeeded(args(Some(1), false));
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
    // The stabilisation diagram closes the report, after the settings.
    let appendix = page
        .find("<h2>Appendix: choosing the model order</h2>")
        .unwrap();
    assert!(page.find("<h2>Settings</h2>").unwrap() < appendix);
    assert!(page[appendix..].contains("stabilisation diagram"));
    assert!(
        !page.contains("<script") && !page.contains("src=\"http") && !page.contains("href=\"http")
    );
    for name in [
        "discordances.svg",
        "hankel-singular-values.svg",
        "frequencies.svg",
        "stabilisation.svg",
    ] {
        assert!(
            fs::read_to_string(plots.join(name))
                .unwrap()
                .starts_with("<svg"),
            "{name}"
        );
    }
    // Every output file under 1 and 2 threads: tests/it/determinism.rs.
    // --fail-on-fault: 3 for a fault, 0 for healthy data.
    assert_eq!(args(None, true).status.code(), Some(3));
    let h = arg(&healthy);
    let text = fdi_ok(&[
        "diagnose",
        "--healthy",
        h,
        "--current",
        h,
        "--fail-on-fault",
        "--quiet",
    ]);
    assert!(text.starts_with("diagnosis: healthy"), "{text}");
}

#[test]
fn one_long_test_can_be_segmented_and_few_tests_augmented() {
    let dir = tempfile::tempdir().unwrap();
    let (long, faulty) = (dir.path().join("long"), dir.path().join("f"));
    // One 400 s test cut into 20 blocks of 1000 samples (20 s).
    simulate_records(FIVE_DOF, &long, 1, 1, "400", &[]);
    simulate_records(
        FIVE_DOF,
        &faulty,
        1,
        2,
        "400",
        &["--fault", "sensor:5:dead"],
    );
    let base = dir.path().join("b.json");
    baseline(&long, &base, &["--segments", "20"]);
    assert_eq!(read_json(&base)["baseline"]["tests"], 20);
    let v = diagnose(&base, &faulty, &dir.path().join("r.json"));
    assert_eq!(v["diagnosis"]["class"], "sensor");
    assert_eq!(v["diagnosis"]["sensor"], 5);
    assert_eq!(
        v["settings"]["current_realizations"], 20,
        "the current test is segmented like the healthy ones"
    );
    // Two healthy tests, each replaced by 10 noisy copies.
    let few = dir.path().join("few");
    simulate_records(FIVE_DOF, &few, 2, 1, "40", &[]);
    let aug = dir.path().join("aug.json");
    baseline(
        &few,
        &aug,
        &["--augment", "10", "--noise", "0.05", "--seed", "4"],
    );
    assert_eq!(read_json(&aug)["baseline"]["tests"], 20);
}

/// Three healthy tests cannot be resampled: the terminal, the JSON and the HTML report each say
/// that the false-alarm rate is unknown; twenty give a rate, and calibrating to 5 % is applied
/// and shown beside the paper's values.
#[test]
fn every_report_states_the_false_alarm_rate_of_its_thresholds() {
    let dir = tempfile::tempdir().unwrap();
    let (few, many, current) = (
        dir.path().join("few"),
        dir.path().join("many"),
        dir.path().join("c"),
    );
    simulate_five_dof(&few, 3, &[]);
    simulate_records(FIVE_DOF, &many, 20, 1, "40", &[]);
    simulate_records(FIVE_DOF, &current, 5, 2, "40", &[]);
    let html = dir.path().join("r.html");
    let json = dir.path().join("r.json");
    let run = |healthy: &std::path::Path, extra: &[&str]| {
        let args = [
            &[
                "diagnose",
                "--healthy",
                arg(healthy),
                "--current",
                arg(&current),
                "--json",
                arg(&json),
                "--report",
                arg(&html),
                "--quiet",
                "--wide",
            ],
            extra,
        ]
        .concat();
        let text = succeeded(fdi(&args, None));
        (text, read_json(&json), fs::read_to_string(&html).unwrap())
    };
    let (text, v, page) = run(&few, &[]);
    let unknown = "3 healthy realizations are too few to estimate it";
    assert!(text.contains(unknown), "{text}");
    assert!(text.contains("false-alarm rate unknown"), "{text}");
    assert_eq!(v["false_alarm"]["too_high"], true);
    assert!(v["false_alarm"]["rate"].is_null());
    assert!(
        v["warnings"].to_string().contains(unknown),
        "{}",
        v["warnings"]
    );
    assert!(page.contains(unknown) && page.contains("false-alarm rate unknown"));
    // Twenty healthy tests, calibrated to 5 % for these 5 current tests.
    let (text, v, page) = run(&many, &["--false-alarm-rate", "0.05"]);
    assert_eq!(v["false_alarm"]["thresholds"], "calibrated");
    assert_eq!(v["false_alarm"]["too_high"], false);
    assert_eq!(v["false_alarm"]["pseudo_current"], 5);
    let limits = &v["false_alarm"]["calibration"]["thresholds"];
    assert_eq!(limits["f_chg"]["paper"], 10.0);
    let f_chg = limits["f_chg"]["calibrated"].as_f64().unwrap();
    assert_eq!(
        v["settings"]["pipeline"]["thresholds"]["f_chg"].as_f64(),
        Some(f_chg)
    );
    assert!(
        text.contains("thresholds calibrated to a false-alarm rate of 5.0 %"),
        "{text}"
    );
    // Both reports give the limits in one form: the calibrated one and the paper's 1e1.
    let calibrated = format!("f_chg {} (paper 1e1)", fdi_report::limit(f_chg));
    assert!(
        page.contains(&calibrated),
        "the HTML report shows the paper's limits"
    );
    assert!(text.contains(&calibrated), "{text}");
    assert!(!text.contains("warning: these thresholds alarm"), "{text}");
}
