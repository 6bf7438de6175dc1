//! `fdi baseline` and `fdi diagnose` on data and options they cannot use, and on degenerate
//! channels.

use std::fs;
use std::path::Path;

use crate::common::*;

#[test]
fn bad_inputs_give_one_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let healthy = dir.path().join("h");
    simulate_records(FIVE_DOF, &healthy, 6, 1, "20", &[]);
    let base = dir.path().join("b.json");
    baseline(&healthy, &base, &[]);
    let h = arg(&healthy);
    let b = arg(&base);
    // An empty directory.
    let empty = dir.path().join("empty");
    fs::create_dir_all(&empty).unwrap();
    // Data of another structure (other channels) against the baseline.
    let other = dir.path().join("other");
    simulate_records("models/foundation-chain-8.toml", &other, 3, 1, "20", &[]);
    // A directory mixing channel counts.
    let mixed = dir.path().join("mixed");
    simulate_records(FIVE_DOF, &mixed, 2, 1, "20", &[]);
    fs::copy(other.join("test-001.csv"), mixed.join("test-003.csv")).unwrap();
    // Another sample interval.
    let slow = dir.path().join("slow");
    let options = "--duration 40 --dt 0.04 --noise 0.05 --tests 2";
    succeeded(simulate(&fixture(FIVE_DOF), &slow, options, &[], None));
    let named = |dir: &std::path::Path, file: &str| dir.join(file).display().to_string();
    for (current, needle) in [
        (
            &empty,
            "no test files in the directory (looked for .csv".to_string(),
        ),
        (
            &other,
            format!(
                "channel mismatch: 5 outputs in the baseline, 8 in {}",
                named(&other, "test-001.csv")
            ),
        ),
        (
            &mixed,
            format!(
                "channel mismatch: 5 outputs in the baseline, 8 in {}",
                named(&mixed, "test-003.csv")
            ),
        ),
        (
            &slow,
            format!(
                "sample interval mismatch: 0.02 s in the baseline, 0.04 s in {}",
                named(&slow, "test-001.csv")
            ),
        ),
    ] {
        let out = fdi(
            &["diagnose", "--baseline", b, "--current", arg(current)],
            None,
        );
        assert_case_error(&current.display().to_string(), &out, &needle);
    }
    // A truncated baseline, one from another format version, and hand edits: a stated order
    // that the stored matrices do not have, a number out of range.
    let text = fs::read_to_string(&base).unwrap();
    for (name, edit, needle) in [
        (
            "cut.json",
            text[..text.len() / 2].to_string(),
            "cut.json: not a valid baseline file",
        ),
        (
            "old.json",
            text.replace(
                &format!(
                    "\"format_version\":{}",
                    fdi_pipeline::BASELINE_FORMAT_VERSION
                ),
                "\"format_version\":7",
            ),
            "format version 7",
        ),
        (
            "order.json",
            text.replacen("\"order\":10", "\"order\":12", 1),
            "inconsistent baseline: the reference realization does not match",
        ),
        (
            "huge-dt.json",
            text.replacen("\"dt\":0.02", "\"dt\":1e999", 1),
            "not a valid baseline file",
        ),
        (
            "negative-dt.json",
            text.replacen("\"dt\":0.02", "\"dt\":-0.02", 1),
            "inconsistent baseline: sample interval -0.02",
        ),
    ] {
        assert_ne!(
            edit, text,
            "{name}: the edit for '{needle}' changed nothing"
        );
        let edited = write_file(dir.path(), name, edit);
        let out = fdi(
            &["diagnose", "--baseline", arg(&edited), "--current", h],
            None,
        );
        assert_case_error(name, &out, needle);
    }
    // Options that a stored baseline fixes, an output that cannot be written, the paper's
    // estimator with more variables than realizations, named columns that do not exist.
    let cases: [(&[&str], &str); 4] = [
        (&["--baseline", b, "--order", "12"], "fixed by the baseline"),
        (
            &["--healthy", h, "--json", "/nonexistent/dir/r.json"],
            "/nonexistent/dir does not exist",
        ),
        (
            &["--healthy", h, "--stats", "paper"],
            "is singular (10 variables from 6 realizations)",
        ),
        (&["--healthy", h, "--outputs", "y1,y9"], "no column `y9`"),
    ];
    for (options, needle) in cases {
        let out = fdi(&[&["diagnose", "--current", h], options].concat(), None);
        assert_case_error(&options.join(" "), &out, needle);
    }
    // Options that go together.
    let out = baseline_run(&healthy, &dir.path().join("x.json"), &["--augment", "5"]);
    assert_one_line_error(&out, "--augment N and --noise LEVEL go together");
    // A value outside the choices is a usage error, reported by the argument parser.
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
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(
        text.starts_with("error: invalid value 'fancy' for '--stats <robust|paper>'")
            && text.contains("(robust or paper)"),
        "{text}"
    );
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
    let (dir, healthy, current) = five_dof_sets(12, 12, "40");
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
            "{column}={value}: {warnings:?}"
        );
        for (name, c) in v["coefficients"].as_object().unwrap() {
            assert!(
                c.as_f64().is_some_and(f64::is_finite),
                "{column}={value}: {name} = {c}"
            );
        }
    }
    // In healthy data the same channels make no baseline; nor do two proportional inputs,
    // anywhere.
    let h = arg(&healthy);
    let x = dir.path().join("x.json");
    for (column, value, needle) in [
        ("y3", "0", "output 3 is identically zero"),
        ("y3", "2.5", "output 3 is constant (2.5)"),
        ("u2", "u1", "input 1 and input 2 are proportional"),
    ] {
        let case = format!("{column}={value}");
        let broken = dir.path().join(format!("healthy-{column}-{value}"));
        rewrite_column(&healthy, &broken, column, value);
        assert_case_error(&case, &baseline_run(&broken, &x, &[]), needle);
        let out = fdi(
            &["diagnose", "--healthy", h, "--current", arg(&broken)],
            None,
        );
        if column == "u2" {
            assert_case_error(&case, &out, needle);
        } else {
            assert!(out.status.success(), "{case}: {}", stderr(&out));
        }
    }
    // Noisy copies would make a stuck channel look alive: the test itself is checked.
    let stuck = dir.path().join("healthy-y3-2.5");
    let out = baseline_run(&stuck, &x, &["--augment", "3", "--noise", "0.05"]);
    assert_one_line_error(&out, "output 3 is constant (2.5)");
    assert!(!x.exists());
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
            arg(&base),
            "--current",
            arg(&quietest),
        ],
        None,
    );
    assert_one_line_error(&out, "every input is constant over the record");
}

#[test]
fn a_glitch_is_refused_in_healthy_data_and_flagged_in_current_data() {
    let (dir, h, c) = five_dof_sets(6, 2, "20");
    // Line 201 is sample 200; field 6 is y3 (time, u1..u3, y1..y5).
    glitch(&h.join("test-003.csv"), 201, 6, "1e300");
    let base = dir.path().join("b.json");
    let out = baseline_run(&h, &base, &["--quiet"]);
    assert_one_line_error(&out, "test-003.csv: output 3 sample 200 is 1.000e300");
    assert!(stderr(&out).contains("a recording fault"));
    assert!(!base.exists());
    // Repaired, the baseline builds; a glitch in current data is kept and flagged.
    simulate_records(FIVE_DOF, &h, 6, 1, "20", &["--force"]);
    baseline(&h, &base, &[]);
    glitch(&c.join("test-002.csv"), 301, 4, "-3e12");
    let json = dir.path().join("d.json");
    let v = diagnose(&base, &c, &json);
    let warnings = v["warnings"].as_array().unwrap();
    assert!(
        warnings.iter().any(|w| {
            let w = w.as_str().unwrap();
            w.contains("test-002.csv: output 1 sample 300 is -3.000e12")
                && w.contains("may be wrong")
        }),
        "{warnings:?}"
    );
}

#[test]
fn tampered_baselines_are_refused_with_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("b.json");
    baseline(&fixture("examples/healthy"), &base, &[]);
    let good = read_json(&base);
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit, &str); 7] = [
        (
            "an unknown key",
            |v| v["baseline"]["extra"] = 1.into(),
            "unknown field `extra`",
        ),
        (
            "a zero healthy response",
            |v| v["baseline"]["gains"]["output_mean"][0] = 0.0.into(),
            "a healthy output or input response that is not positive",
        ),
        (
            "a negative input response",
            |v| v["baseline"]["gains"]["input_mean"][1] = (-1.0).into(),
            "a healthy output or input response that is not positive",
        ),
        (
            "a healthy discordance of 1e308",
            |v| v["baseline"]["statistics"]["healthy"]["a"][0][0] = 1e308.into(),
            "above the cap 1e100",
        ),
        (
            "no realizations",
            |v| v["baseline"]["tests"] = 0.into(),
            "at least 3 are needed",
        ),
        (
            "a negative frequency",
            |v| v["baseline"]["reference_frequencies_hz"][0] = (-2.5).into(),
            "a frequency that is not positive",
        ),
        (
            "a negative shrinkage",
            |v| {
                let slots = v["baseline"]["statistics"]["slots"][0]
                    .as_array_mut()
                    .unwrap();
                let slot = slots.iter_mut().find(|s| !s.is_null()).unwrap();
                slot["shrinkage"] = (-0.5).into();
            },
            "a shrinkage intensity outside [0, 1]",
        ),
    ];
    for (case, edit, needle) in cases {
        let mut v = good.clone();
        edit(&mut v);
        assert_ne!(v, good, "{case}: the edit changed the baseline");
        let path = write_file(
            dir.path(),
            "tampered.json",
            serde_json::to_string(&v).unwrap(),
        );
        let out = fdi(
            &[
                "diagnose",
                "--baseline",
                arg(&path),
                "--current",
                arg(&fixture("examples/structural")),
                "--quiet",
            ],
            None,
        );
        assert_case_error(case, &out, needle);
    }
}
