//! `cargo xtask bench-numpy`: times `fdi diagnose`'s computation against the straightforward
//! numpy/scipy implementation in `crates/fdi-pipeline/benches/numpy_reference.py`, on the same
//! files (20 healthy and 20 current tests of 4000 samples, 3 inputs, 12 accelerometers, order
//! 24). Needs python3 with numpy and scipy.

use std::process::Command;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result, ensure};
use fdi_data::{DataDirectory, ReadOptions, RecordSource};
use fdi_pipeline::{Pipeline, PipelineConfig, Silent};

use crate::workspace_root;

const REPEATS: usize = 7;

/// Records how long each stage of the pipeline takes (the time between one stage's start and
/// the next's is counted as "between stages").
#[derive(Default)]
struct StageTimes {
    open: Mutex<Option<(String, Instant)>>,
    done: Mutex<Vec<(String, f64)>>,
}

impl fdi_pipeline::Progress for StageTimes {
    fn start(&self, stage: &str, _total: usize) {
        *self.open.lock().unwrap_or_else(|e| e.into_inner()) =
            Some((stage.to_string(), Instant::now()));
    }
    fn finish(&self) {
        if let Some((stage, t)) = self.open.lock().unwrap_or_else(|e| e.into_inner()).take() {
            self.done
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .push((stage, t.elapsed().as_secs_f64()));
        }
    }
}

/// Runs a Python reference script with `args`; returns the number it prints second (its
/// median time, s) and all it printed.
pub(crate) fn run_reference(
    script: &std::path::Path,
    args: &[std::ffi::OsString],
) -> Result<(f64, String)> {
    let output = Command::new("python3")
        .arg(script)
        .args(args)
        .output()
        .context("cannot run python3 (numpy and scipy are needed)")?;
    ensure!(
        output.status.success(),
        "the numpy reference failed: {}",
        String::from_utf8_lossy(&output.stderr).trim()
    );
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    let seconds: f64 = text
        .split_whitespace()
        .nth(1)
        .context("unexpected output of the numpy reference")?
        .parse()?;
    Ok((seconds, text))
}

/// Simulates the benchmark's data set into `dir`: 20 healthy tests and 20 with sensor 7 at gain
/// 0.2, of 4000 samples each, from the 12-storey foundation chain.
pub(crate) fn simulate_data_set(dir: &std::path::Path) -> Result<()> {
    let model = workspace_root().join("fixtures/models/foundation-chain-12.toml");
    for (name, seed, extra) in [
        ("healthy", 1, &[][..]),
        ("current", 2, &["--fault", "sensor:7:gain=0.2"][..]),
    ] {
        crate::examples::simulate(&model, &dir.join(name), 80, 20, seed, extra)?;
    }
    Ok(())
}

pub fn run() -> Result<()> {
    let root = workspace_root();
    let dir = root.join("target/bench-numpy");
    simulate_data_set(&dir)?;
    let load = |name: &str| -> Result<Vec<fdi_data::TestRecord>> {
        let source = DataDirectory::open(&dir.join(name), ReadOptions::default())?;
        (0..source.len())
            .map(|k| source.load(k).map_err(anyhow::Error::msg))
            .collect()
    };
    let (healthy, current) = (load("healthy")?, load("current")?);
    let mut config = PipelineConfig::default();
    config.identification.order = Some(24);
    let pipeline = Pipeline::new(config)?;
    let mut times = Vec::new();
    let mut without_calibration = Vec::new();
    let mut stages = Vec::new();
    let mut verdict = String::new();
    for _ in 0..REPEATS {
        let record = StageTimes::default();
        let start = Instant::now();
        let baseline = pipeline.baseline(&healthy, &record)?;
        let report = pipeline.diagnose(&baseline, &current, &record)?;
        let total = start.elapsed().as_secs_f64();
        times.push(total);
        let done = record.done.into_inner().unwrap_or_default();
        let calibration: f64 = done
            .iter()
            .filter(|(stage, _)| stage == fdi_pipeline::calibration::STAGE)
            .map(|(_, t)| t)
            .sum();
        without_calibration.push(total - calibration);
        stages.push((total, done));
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
    without_calibration.sort_by(f64::total_cmp);
    let (rust, like_for_like) = (times[REPEATS / 2], without_calibration[REPEATS / 2]);
    println!("fdi (Rust): median {rust:.4} s over {REPEATS} runs; diagnosis: {verdict}");
    println!(
        "fdi without the false-alarm calibration (which the reference does not do): median \
         {like_for_like:.4} s"
    );
    stages.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (total, median_stages) = &stages[REPEATS / 2];
    let staged: f64 = median_stages.iter().map(|(_, t)| t).sum();
    println!("  stages of the median run ({total:.4} s):");
    for (stage, t) in median_stages {
        println!("    {t:8.4} s  {stage}");
    }
    println!("    {:8.4} s  between stages", total - staged);
    // The reference is given the sizes fdi chose from the data (it does not choose them), so
    // both compute the same realizations; fdi's time includes choosing them.
    let sizes = pipeline.baseline(&healthy, &Silent)?.sizes;
    let (p, h) = (sizes.observer_order.unwrap_or(1), sizes.hankel);
    println!(
        "sizes chosen by fdi: observer order {p}, {} x {} block Hankel, stride {}, decimation {}",
        h.alpha, h.beta, h.stride, sizes.decimation
    );
    let script = root.join("crates/fdi-pipeline/benches/numpy_reference.py");
    let mut args: Vec<std::ffi::OsString> =
        vec![dir.join("healthy").into(), dir.join("current").into()];
    for value in [24, p, 5, h.alpha, h.beta, h.stride] {
        args.push(value.to_string().into());
    }
    let (numpy, text) = run_reference(&script, &args)?;
    println!(
        "numpy/scipy: median {numpy:.4} s over 5 runs; {}",
        text.trim()
    );
    println!(
        "speed-up on the computation both do: {:.1}x (target: at least 10x); with fdi's \
         false-alarm calibration too: {:.1}x",
        numpy / like_for_like,
        numpy / rust
    );
    Ok(())
}
