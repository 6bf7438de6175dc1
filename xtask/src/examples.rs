//! `cargo xtask examples`: regenerate `fixtures/examples/` with `fdi simulate`.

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
    let base = root.join("fixtures/examples");
    for (dir, tests, seed, faults) in SETS {
        let out = base.join(dir);
        if out.exists() {
            std::fs::remove_dir_all(&out)?;
        }
        let tests = tests.to_string();
        let seed = seed.to_string();
        let model = root.join("fixtures/models/five-dof.toml");
        let out_text = out.display().to_string();
        let model_text = model.display().to_string();
        let mut args = vec![
            "run",
            "--release",
            "--quiet",
            "-p",
            "fdi-cli",
            "--",
            "simulate",
            "--model",
            &model_text,
            "--excitation",
            "white",
            "--duration",
            "10",
            "--dt",
            "0.02",
            "--noise",
            "0.05",
            "--tests",
            &tests,
            "--seed",
            &seed,
            "--precision",
            "5",
            "--out",
            &out_text,
        ];
        for f in faults {
            args.push("--fault");
            args.push(f);
        }
        cargo(&args)?;
    }
    Ok(())
}
