//! `cargo xtask bench-numpy`: times `fdi diagnose`'s computation against the straightforward
//! numpy/scipy implementation in `crates/fdi-pipeline/benches/numpy_reference.py`, on the same
//! files (20 healthy and 20 current tests of 4000 samples, 3 inputs, 12 accelerometers, order
//! 24). Needs python3 with numpy and scipy.

use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fdi_pipeline::{Columns, CsvDirectory, PipelineConfig, RecordSource, Silent};

use crate::{cargo, workspace_root};

const REPEATS: usize = 7;

pub fn run() -> Result<()> {
    let root = workspace_root();
    let dir = root.join("target/bench-numpy");
    let model = root
        .join("fixtures/models/foundation-chain-12.toml")
        .display()
        .to_string();
    for (name, seed, fault) in [
        ("healthy", "1", None),
        ("current", "2", Some("sensor:7:gain=0.2")),
    ] {
        let out = dir.join(name);
        if out.exists() {
            std::fs::remove_dir_all(&out)?;
        }
        let out_text = out.display().to_string();
        let mut args = vec![
            "run",
            "--release",
            "--quiet",
            "-p",
            "fdi-cli",
            "--",
            "simulate",
            "--model",
            &model,
            "--duration",
            "80",
            "--dt",
            "0.02",
            "--noise",
            "0.05",
            "--tests",
            "20",
            "--seed",
            seed,
            "--out",
            &out_text,
        ];
        if let Some(f) = fault {
            args.extend(["--fault", f]);
        }
        cargo(&args)?;
    }
    let load = |name: &str| -> Result<Vec<fdi_structure::TestRecord>> {
        let source = CsvDirectory::open(&dir.join(name), Columns::default())?;
        (0..source.len())
            .map(|k| source.load(k).map_err(anyhow::Error::msg))
            .collect()
    };
    let (healthy, current) = (load("healthy")?, load("current")?);
    let mut config = PipelineConfig::default();
    config.identification.order = Some(24);
    let pipeline = config.check()?;
    let mut times = Vec::new();
    let mut verdict = String::new();
    for _ in 0..REPEATS {
        let start = Instant::now();
        let baseline = pipeline.baseline(&healthy, &Silent)?;
        let report = pipeline.diagnose(&baseline, &current, &Silent)?;
        times.push(start.elapsed().as_secs_f64());
        let k = &report.comparison.coefficients;
        verdict = format!(
            "{}; a_dis_chg {:.4e} b_dis_chg {:.4e} c_dis_chg {:.4e} c_disrow_peak {:.4e} f_chg {:.4e} n_cc(rel) {:.4e}",
            report.diagnosis,
            k.a_dis_chg,
            k.b_dis_chg,
            k.c_dis_chg,
            k.c_disrow_peak,
            k.f_chg,
            k.n_cc / k.n_cc_healthy.unwrap_or(1.0)
        );
    }
    times.sort_by(f64::total_cmp);
    let rust = times[REPEATS / 2];
    println!("fdi (Rust): median {rust:.4} s over {REPEATS} runs; diagnosis: {verdict}");
    let script = root.join("crates/fdi-pipeline/benches/numpy_reference.py");
    let output = Command::new("python3")
        .arg(&script)
        .arg(dir.join("healthy"))
        .arg(dir.join("current"))
        .args(["24", "5", "5"])
        .output()
        .context("cannot run python3 (numpy and scipy are needed)")?;
    if !output.status.success() {
        bail!(
            "the numpy reference failed: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let text = String::from_utf8_lossy(&output.stdout);
    let numpy: f64 = text
        .split_whitespace()
        .nth(1)
        .context("unexpected output of the numpy reference")?
        .parse()?;
    println!(
        "numpy/scipy: median {numpy:.4} s over 5 runs; {}",
        text.trim()
    );
    println!("speed-up: {:.1}x (target: at least 10x)", numpy / rust);
    Ok(())
}
