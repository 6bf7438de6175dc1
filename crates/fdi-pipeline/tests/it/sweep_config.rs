//! The detectability sweep's settings are checked once, each bad value named by its key.

use fdi_pipeline::detectability::DetectabilityConfig;

const GOOD: &str = r#"
robustness = "ROBUSTNESS"
seed = 1
healthy_tests = 20
current_tests = 5
baselines = 1
repeats = 2
healthy_sets = 10
false_alarm_rates = [0.05]
losses = [0.01, 0.5]
gains = [0.9, 0.0]
offsets = [0.3, 10.0]
temperature_spread = 0.01
amplitude_spread = 2.0

[conditions]
healthy_tests = [5, 50]
noise_levels = [0.15]
record_lengths = [0.5]
repeats = 4
healthy_sets = 10
loss = 0.05
gain = 0.9
"#;

fn read(text: &str) -> Result<DetectabilityConfig, String> {
    let dir = tempfile::tempdir().unwrap();
    let robustness =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robustness.toml");
    let text = text.replace("ROBUSTNESS", &robustness.display().to_string());
    let path = dir.path().join("sweep.toml");
    std::fs::write(&path, text).unwrap();
    DetectabilityConfig::from_file(&path)
        .map(|(c, _)| c)
        .map_err(|e| e.to_string())
}

#[test]
fn a_good_sweep_reads_and_each_bad_value_is_named() {
    let c = read(GOOD).unwrap();
    assert_eq!(c.offsets, [0.3, 10.0]);
    assert_eq!(c.amplitude_spread, Some(2.0));
    assert_eq!(c.conditions.as_ref().unwrap().healthy_tests, [5, 50]);
    for (from, to, key) in [
        ("offsets = [0.3, 10.0]", "offsets = [10.0, 0.3]", "offsets"),
        ("offsets = [0.3, 10.0]", "offsets = [0.0, 1.0]", "offsets"),
        (
            "temperature_spread = 0.01",
            "temperature_spread = 0.5",
            "temperature_spread",
        ),
        (
            "amplitude_spread = 2.0",
            "amplitude_spread = 1.0",
            "amplitude_spread",
        ),
        (
            "healthy_tests = [5, 50]",
            "healthy_tests = [1, 50]",
            "healthy_tests",
        ),
        (
            "noise_levels = [0.15]",
            "noise_levels = [-0.1]",
            "noise_levels",
        ),
        ("loss = 0.05", "loss = 1.5", "loss"),
        ("repeats = 4", "repeats = 0", "repeats"),
    ] {
        assert!(GOOD.contains(from), "{from}");
        let err = read(&GOOD.replace(from, to)).unwrap_err();
        assert!(err.contains(key), "{to}: {err}");
    }
}
