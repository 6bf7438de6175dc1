//! `cargo xtask examples`: regenerate `fixtures/examples/` with `fdi simulate`.

use std::path::Path;

use anyhow::Result;

use crate::{cargo, workspace_root};

/// (directory, tests, seed, faults)
const SETS: [(&str, usize, u64, &[&str]); 4] = [
    ("healthy", 5, 1, &[]),
    ("sensor-2-damaged", 2, 11, &["sensor:2:gain=0.2"]),
    (
        "structural",
        2,
        12,
        &["mass:4:scale=0.5", "spring:2:scale=0.5"],
    ),
    ("actuator-2-dead", 2, 13, &["actuator:2:dead"]),
];

pub fn run() -> Result<()> {
    let root = workspace_root();
    let model = root.join("fixtures/models/five-dof.toml");
    for (dir, tests, seed, faults) in SETS {
        let mut extra = vec!["--excitation", "white", "--precision", "5"];
        for f in faults {
            extra.extend(["--fault", f]);
        }
        let out = root.join("fixtures/examples").join(dir);
        simulate(&model, &out, 10, tests, seed, &extra)?;
    }
    Ok(())
}

/// Runs `fdi simulate` from a release build: `tests` records of `duration` s of the model in
/// `model` into `out` (removed first), sampled at 0.02 s with 5 % noise from `seed`, with the
/// `extra` arguments.
pub(crate) fn simulate(
    model: &Path,
    out: &Path,
    duration: u32,
    tests: usize,
    seed: u64,
    extra: &[&str],
) -> Result<()> {
    if out.exists() {
        std::fs::remove_dir_all(out)?;
    }
    let (model, out) = (model.display().to_string(), out.display().to_string());
    let (duration, tests, seed) = (duration.to_string(), tests.to_string(), seed.to_string());
    let mut args = vec![
        "run",
        "--release",
        "--quiet",
        "-p",
        "fdi-cli",
        "--",
        "simulate",
    ];
    for (flag, value) in [
        ("--model", model.as_str()),
        ("--duration", &duration),
        ("--dt", "0.02"),
        ("--noise", "0.05"),
        ("--tests", &tests),
        ("--seed", &seed),
        ("--out", &out),
    ] {
        args.extend([flag, value]);
    }
    args.extend_from_slice(extra);
    cargo(&args)
}
