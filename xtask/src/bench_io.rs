//! `cargo xtask bench-io`: how fast test files are read, against numpy and against the disk,
//! and what reading costs `fdi diagnose` as a whole.
//!
//! On the bench-numpy data set (20 healthy and 20 current tests of 4000 samples, 3 inputs, 12
//! outputs, CSV) it times, side by side in one run:
//! - one CSV file read by fdi and by `numpy.loadtxt` (crates/fdi-data/benches/io_reference.py);
//! - the same test as .npy, .npz and .mat (written by numpy and scipy), read by fdi, against
//!   reading the file's bytes alone;
//! - the `fdi diagnose` command on the 40 files, against the same diagnosis on records already
//!   in memory (its numerical part).
//!
//! Times are medians. Needs python3 with numpy and scipy.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{Result, ensure};
use fdi_data::{DataDirectory, ReadOptions, RecordSource, read_file};
use fdi_pipeline::{Pipeline, PipelineConfig, Silent};

use crate::workspace_root;

/// Reads of one file timed.
const FILE_REPEATS: usize = 21;
/// Runs of the whole diagnosis timed.
const RUN_REPEATS: usize = 5;

/// The median of `repeats` timings of `f` (s).
fn median_time(repeats: usize, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let start = Instant::now();
        f()?;
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok(times[repeats / 2])
}

fn megabytes(path: &Path) -> Result<f64> {
    Ok(std::fs::metadata(path)?.len() as f64 / 1e6)
}

pub fn run() -> Result<()> {
    let root = workspace_root();
    let dir = root.join("target/bench-numpy");
    crate::bench_numpy::simulate_data_set(&dir)?;
    let csv = dir.join("healthy/test-001.csv");
    let binary = dir.join("io");
    let script = root.join("crates/fdi-data/benches/io_reference.py");
    let args = [
        csv.clone().into_os_string(),
        binary.clone().into_os_string(),
        FILE_REPEATS.to_string().into(),
    ];
    let (loadtxt, _) = crate::bench_numpy::run_reference(&script, &args)?;
    let size = megabytes(&csv)?;
    let options = ReadOptions::default();
    let fdi = median_time(FILE_REPEATS, || {
        read_file(&csv, &options, 0)?;
        Ok(())
    })?;
    println!("one CSV file ({size:.2} MB, 4000 rows x 16 columns), median of {FILE_REPEATS}:");
    println!(
        "  fdi            {:8.2} ms  {:7.1} MB/s",
        fdi * 1e3,
        size / fdi
    );
    println!(
        "  numpy.loadtxt  {:8.2} ms  {:7.1} MB/s",
        loadtxt * 1e3,
        size / loadtxt
    );
    println!(
        "  fdi is {:.1}x numpy.loadtxt (goal: at least 4x)",
        loadtxt / fdi
    );
    binary_formats(&binary)?;
    whole_command(&root, &dir)
}

/// Each binary format against reading its bytes alone.
fn binary_formats(dir: &Path) -> Result<()> {
    println!("the same test in binary formats, median of {FILE_REPEATS}:");
    for (name, options) in [
        (
            "test.npy",
            ReadOptions {
                columns: fdi_data::Columns {
                    inputs: Some(vec!["1".into(), "2".into(), "3".into()]),
                    outputs: None,
                },
                dt: Some(1e-2),
                ..ReadOptions::default()
            },
        ),
        ("test.npz", ReadOptions::default()),
        ("test.mat", ReadOptions::default()),
    ] {
        let path = dir.join(name);
        let size = megabytes(&path)?;
        let read = median_time(FILE_REPEATS, || {
            read_file(&path, &options, 0)?;
            Ok(())
        })?;
        let bytes = median_time(FILE_REPEATS, || {
            std::hint::black_box(std::fs::read(&path)?);
            Ok(())
        })?;
        println!(
            "  {name:9} {size:5.2} MB: fdi {:7.2} ms ({:6.0} MB/s), the bytes alone {:6.2} ms: \
             {:.1}x",
            read * 1e3,
            size / read,
            bytes * 1e3,
            read / bytes
        );
    }
    Ok(())
}

/// `fdi diagnose` on the files against the same diagnosis on records in memory.
fn whole_command(root: &Path, dir: &Path) -> Result<()> {
    crate::cargo(&["build", "--release", "--quiet", "-p", "fdi-cli"])?;
    let binary = root.join("target/release/fdi");
    let (healthy, current) = (dir.join("healthy"), dir.join("current"));
    let command = median_time(RUN_REPEATS, || {
        let status = Command::new(&binary)
            .args(["diagnose", "--order", "24", "--quiet", "--healthy"])
            .arg(&healthy)
            .arg("--current")
            .arg(&current)
            .stdout(std::process::Stdio::null())
            .status()?;
        ensure!(status.success(), "fdi diagnose failed");
        Ok(())
    })?;
    let load = |d: &Path| -> Result<Vec<fdi_data::TestRecord>> {
        let source = DataDirectory::open(d, ReadOptions::default())?;
        (0..source.len())
            .map(|k| source.load(k).map_err(anyhow::Error::from))
            .collect()
    };
    let read_both = median_time(RUN_REPEATS, || {
        load(&healthy)?;
        load(&current)?;
        Ok(())
    })?;
    let (h, c) = (load(&healthy)?, load(&current)?);
    let mut config = PipelineConfig::default();
    config.identification.order = Some(24);
    let pipeline = Pipeline::new(config)?;
    let numerical = median_time(RUN_REPEATS, || {
        let baseline = pipeline.baseline(&h, &Silent)?;
        pipeline.diagnose(&baseline, &c, &Silent)?;
        Ok(())
    })?;
    println!("fdi diagnose on 20 + 20 files, median of {RUN_REPEATS}:");
    println!("  the command          {:8.3} s", command);
    println!(
        "  its numerical part   {:8.3} s (records in memory)",
        numerical
    );
    println!(
        "  reading the 40 files {:8.3} s, one after another",
        read_both
    );
    println!(
        "  the command is {:.2}x its numerical part (goal: at most 2x)",
        command / numerical
    );
    Ok(())
}
