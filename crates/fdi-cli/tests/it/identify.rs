use std::fs;
use std::path::Path;
use std::process::Output;

use crate::common::*;

/// Damped frequencies of the 5-DOF model (fixtures/reference/README.md).
const F_D: [f64; 5] = include!("../../../../fixtures/reference/five-dof-damped-hz.json");

/// Runs `fdi identify` on the record `data` with `extra`.
fn identify(data: &Path, extra: &[&str]) -> Output {
    fdi(&[&["identify", "--data", arg(data)], extra].concat(), None)
}

/// Identifies one simulated record of the 5-DOF model with `extra`, writing JSON; returns the
/// printed text and the JSON.
fn identify_five_dof(extra: &[&str]) -> (String, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    simulate_five_dof(dir.path(), 1, &[]);
    let json = dir.path().join("id.json");
    let extra = [extra, &["--json", arg(&json)]].concat();
    let text = succeeded(identify(&dir.path().join("test-001.csv"), &extra));
    (text, read_json(&json))
}

#[test]
fn identifies_the_five_modes_and_writes_json() {
    let (text, v) = identify_five_dof(&[]);
    assert!(text.contains("order 10"), "{text}");
    assert_eq!(v["order"], 10);
    assert!((v["dt"].as_f64().unwrap() - 0.02).abs() < 1e-12);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 5);
    for (m, f) in modes.iter().zip(F_D) {
        let got = m["frequency_hz"].as_f64().unwrap();
        assert!((got - f).abs() / f < 0.005, "{got} vs {f}");
        assert!(m["damping_ratio"].as_f64().unwrap() > 0.0);
        assert_eq!(m["shape"].as_array().unwrap().len(), 5);
    }
    assert_eq!(v["a"].as_array().unwrap().len(), 10);
    assert_eq!(v["b"].as_array().unwrap()[0].as_array().unwrap().len(), 3);
    assert_eq!(v["c"].as_array().unwrap().len(), 5);
    assert_eq!(v["d"].as_array().unwrap().len(), 5);
    // The Hankel size chosen from the data: alpha x 5 rows, beta x 3 columns, all singular
    // values kept; it spans at least 3 periods of the slowest mode (2.53 Hz at 50 Hz: 60
    // samples).
    let (alpha, beta) = (
        v["hankel"]["alpha"].as_u64().unwrap() as usize,
        v["hankel"]["beta"].as_u64().unwrap() as usize,
    );
    let svs = v["hankel_singular_values"].as_array().unwrap().len();
    assert_eq!(svs, (5 * alpha).min(3 * beta));
    let stride = v["hankel"]["stride"].as_u64().unwrap() as usize;
    assert!(
        (alpha + beta - 2) * stride + 2 >= 60,
        "{alpha} {beta} {stride}"
    );
}

#[test]
fn options_override_the_defaults() {
    let (text, v) = identify_five_dof(&[
        "--order",
        "12",
        "--observer-order",
        "6",
        "--hankel",
        "15,18",
    ]);
    assert!(
        text.contains("observer order 6") && text.contains("15 x 18 block Hankel"),
        "{text}"
    );
    assert_eq!(v["order"], 12);
    assert_eq!(v["hankel_singular_values"].as_array().unwrap().len(), 54);
}

#[test]
fn impulse_records_are_read_directly() {
    let dir = tempfile::tempdir().unwrap();
    let model = fixture(FIVE_DOF);
    // One actuator at mass 1, so that one impulse record holds every input's response.
    let text = fs::read_to_string(&model).unwrap();
    let start = text.find("[[actuators]]").unwrap();
    let end = text.find("[[sensors]]").unwrap();
    let single = write_file(
        dir.path(),
        "single.toml",
        format!(
            "{}[[actuators]]\ndof = 1\n\n{}",
            &text[..start],
            &text[end..]
        ),
    );
    let impulse = |model: &Path, excitation: &str, out: &Path| {
        let options = format!("--excitation {excitation} --duration 4 --dt 0.02");
        succeeded(simulate(model, out, &options, &[], None));
        out.join("test-001.csv")
    };
    let data = impulse(&single, "impulse", &dir.path().join("data"));
    // Exact data: the table's five decimals, at the order given and at the order chosen.
    let modes_match = |text: &str| {
        let freqs: Vec<f64> = text
            .lines()
            .skip_while(|l| !l.starts_with("mode"))
            .skip(1)
            .take(5)
            .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
            .collect();
        assert_eq!(freqs.len(), 5, "{text}");
        for (got, want) in freqs.iter().zip(F_D) {
            assert!((got - want).abs() < 1e-5, "{got} vs {want}");
        }
    };
    let text = succeeded(identify(&data, &["--order", "10"]));
    assert!(text.contains("read from the impulse response"), "{text}");
    modes_match(&text);
    // An impulse record has no noise blocks to measure: the largest drop chooses the order.
    let text = succeeded(identify(&data, &[]));
    assert!(
        text.contains("order 10 (") && text.contains("drop"),
        "{text}"
    );
    modes_match(&text);
    let three = tempfile::tempdir().unwrap();
    let data = impulse(&model, "impulse:1", three.path());
    assert_one_line_error(&identify(&data, &[]), "input 2 is never pulsed");
}

/// `text` with the line starting with `prefix` replaced by `line`.
fn replace_line(text: &str, prefix: &str, line: &str) -> String {
    text.lines()
        .map(|l| if l.starts_with(prefix) { line } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn malformed_records_give_one_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, body: &str| write_file(dir.path(), name, body);
    let mut good = String::from("time,u1,y1\n");
    for k in 0..200 {
        good.push_str(&format!(
            "{},{},{}\n",
            k as f64 * 0.01,
            (k as f64).sin(),
            (k as f64 * 0.3).cos()
        ));
    }
    let cases = [
        (
            write(
                "gap.csv",
                &good
                    .lines()
                    .filter(|l| !l.starts_with("0.5,"))
                    .collect::<Vec<_>>()
                    .join("\n"),
            ),
            "gap.csv:52: the time column is not uniform",
        ),
        (
            write("back.csv", &good.replace("\n0.5,", "\n0.52,")),
            "back.csv:53: the time column does not increase: 0.51 s after 0.52 s",
        ),
        (
            write(
                "blank.csv",
                &good
                    .replace("\n0.3,", "\n\n0.3,")
                    .replace("\n0.5,", "\n0.55,"),
            ),
            "blank.csv:54: the time column does not increase",
        ),
        (
            write(
                "blankgap.csv",
                &good
                    .replace("\n0.3,", "\n\n\n0.3,")
                    .lines()
                    .filter(|l| !l.starts_with("0.5,"))
                    .collect::<Vec<_>>()
                    .join("\n"),
            ),
            "blankgap.csv:54: the time column is not uniform",
        ),
        (write("empty.csv", ""), "empty.csv: the file is empty"),
        (
            write("dup.csv", &good.replace("time,u1,y1", "time,u1,u1")),
            "column u1 appears twice",
        ),
        (
            write("twotime.csv", &good.replace("time,u1,y1", "time,t,y1")),
            "two time columns",
        ),
        (
            write("binary.csv", "\u{0}\u{1}\u{7f}PNG\r\n\u{1a}\n\u{0}\u{0}"),
            "binary.csv: the file holds binary data",
        ),
        (
            write("nan.csv", &replace_line(&good, "0.1,", "0.1,NaN,0.5")),
            "holds NaN",
        ),
        (
            write("text.csv", &replace_line(&good, "0.1,", "0.1,abc,0.5")),
            "column `u1` holds 'abc', not a number",
        ),
        (
            write("notime.csv", &good.replace("time,", "when,")),
            "no `time` column",
        ),
        (
            write("noy.csv", &good.replace(",y1", ",z1")),
            "no output columns",
        ),
        (
            write("ragged.csv", &good.replace("\n0.2,", "\n0.2,1,")),
            "4 fields where the header has 3",
        ),
        (write("header.csv", "time,u1,y1\n"), "0 data rows"),
        (
            write("u2.csv", &good.replace("u1", "u2")),
            "column u1 is missing",
        ),
        (
            write(
                "short.csv",
                &good.lines().take(30).collect::<Vec<_>>().join("\n"),
            ),
            "short.csv",
        ),
        (dir.path().join("absent.csv"), "absent.csv"),
    ];
    for (path, needle) in cases {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert_case_error(&name, &identify(&path, &[]), needle);
    }
    let path = write("ok.csv", &good);
    let options: [(&[&str], &str); 2] = [
        (&["--hankel", "20"], "ALPHA,BETA"),
        (&["--order", "0"], "at least 1"),
    ];
    for (extra, needle) in options {
        assert_case_error(&extra.join(" "), &identify(&path, extra), needle);
    }
}

#[test]
fn a_short_record_is_named_as_the_record_not_as_a_healthy_test() {
    // `identify` reads one record: the set vocabulary of a baseline ("healthy test 1") would
    // send the user looking for a set that does not exist.
    let dir = tempfile::tempdir().unwrap();
    // Too short for the Hankel matrix, or long enough but with a dead input.
    for (rows, input) in [(12, 1.0), (20, 1.0), (31, 1.0), (400, 0.0)] {
        let mut body = String::from("time,u1,y1\n");
        for k in 0..rows {
            let t = k as f64 * 0.01;
            let u = input * (k as f64).sin();
            body.push_str(&format!("{t},{u},{}\n", (k as f64 * 0.3).cos()));
        }
        let path = write_file(dir.path(), &format!("rows{rows}.csv"), &body);
        let out = identify(&path, &[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{rows} rows: {err}");
        assert!(err.contains(&format!("rows{rows}.csv")), "{err}");
        // Nor the baseline's advice: one record is not a baseline.
        for set_word in ["healthy", "test 1", "baseline"] {
            assert!(!err.contains(set_word), "{rows} rows: {err}");
        }
    }
}

/// Four equal storeys (m = 1000 kg, k = 1.6e6 N/m, fixed at the base), shakers on floors 2 and
/// 4, accelerometers on every floor, 2 % damping on every mode.
const FOUR_STOREYS: &str = r#"
name = "four-storey"
structure = { kind = "chain", masses = [1000.0, 1000.0, 1000.0, 1000.0], springs = [1.6e6, 1.6e6, 1.6e6, 1.6e6], grounded = "left" }
damping = { uniform = 0.02 }
actuators = [{ dof = 2 }, { dof = 4 }]
sensors = [{ dof = 1, quantity = "acceleration" }, { dof = 2, quantity = "acceleration" }, { dof = 3, quantity = "acceleration" }, { dof = 4, quantity = "acceleration" }]
"#;

#[test]
fn noise_free_data_give_the_exact_modes_with_the_default_settings() {
    let dir = tempfile::tempdir().unwrap();
    let model = write_file(dir.path(), "four.toml", FOUR_STOREYS);
    let data = dir.path().join("exact");
    let options = "--duration 40 --dt 0.01 --noise 0 --tests 1 --seed 3";
    succeeded(simulate(&model, &data, options, &[], None));
    let json = dir.path().join("id.json");
    let text = succeeded(identify(
        &data.join("test-001.csv"),
        &["--json", arg(&json)],
    ));
    // The regression of noise-free data has no unique solution: said, and solved exactly.
    assert!(
        text.contains("noise-free data: one lag above the first exact fit"),
        "{text}"
    );
    let v = read_json(&json);
    assert_eq!(v["order"], 8, "{text}");
    // A fixed-free chain of N equal masses and springs: omega_j = 2 sqrt(k / m)
    // sin((2 j - 1) pi / (2 (2 N + 1))), damped by sqrt(1 - zeta^2).
    let (k, m, zeta) = (1.6e6f64, 1000.0f64, 0.02f64);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    for (j, mode) in modes.iter().enumerate() {
        let omega =
            2.0 * (k / m).sqrt() * (((2 * j + 1) as f64) * std::f64::consts::PI / 18.0).sin();
        let f_d = omega * (1.0 - zeta * zeta).sqrt() / (2.0 * std::f64::consts::PI);
        let f = mode["frequency_hz"].as_f64().unwrap();
        let z = mode["damping_ratio"].as_f64().unwrap();
        assert!(
            (f - f_d).abs() / f_d < 1e-6,
            "mode {}: {f} Hz vs {f_d}",
            j + 1
        );
        assert!((z - zeta).abs() < 1e-5, "mode {}: damping {z}", j + 1);
    }
}

#[test]
fn plots_draw_the_stabilisation_diagram_whose_stable_columns_are_the_modes() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("plots");
    let (text, v) = identify_five_dof(&["--plots", arg(&plots), "--max-order", "24"]);
    for name in ["hankel-singular-values.svg", "stabilisation.svg"] {
        let svg = fs::read_to_string(plots.join(name)).unwrap();
        assert!(svg.starts_with("<svg"), "{name}");
    }
    assert!(text.contains("stabilisation (orders 2-24)"), "{text}");
    let diagram = &v["stabilisation"];
    assert_eq!(diagram["chosen_order"], 10);
    let rows = diagram["rows"].as_array().unwrap();
    let orders: Vec<u64> = rows.iter().map(|r| r["order"].as_u64().unwrap()).collect();
    assert_eq!(orders, (1..=12).map(|k| 2 * k).collect::<Vec<_>>());
    // Above the order that resolves them, every mode is a stable column.
    for row in rows.iter().filter(|r| r["order"].as_u64().unwrap() >= 14) {
        for f in F_D {
            let nearest = row["poles"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|p| p["status"] == "stable")
                .map(|p| (p["frequency_hz"].as_f64().unwrap() - f).abs() / f)
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 0.005, "order {}: {f} Hz, {nearest}", row["order"]);
        }
    }
}

#[test]
fn bad_plot_settings_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    simulate_five_dof(dir.path(), 1, &[]);
    let data = dir.path().join("test-001.csv");
    let failed = identify(&data, &["--max-order", "1"]);
    assert_eq!(failed.status.code(), Some(1));
    let message = stderr(&failed);
    assert!(
        message.contains("--max-order") && message.contains("highest order"),
        "{message}"
    );
    let failed = identify(&data, &["--plots", "-"]);
    assert_eq!(failed.status.code(), Some(1));
    assert!(stderr(&failed).contains("--plots takes a directory"));
}
