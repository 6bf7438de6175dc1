//! `cargo xtask bench-large-csv [--rows N]`: reads a long test file (1,000,000 rows by default;
//! time, 3 inputs, 5 outputs) and reports the reader's peak memory against the size of the
//! record it returns, and its speed.
//!
//! Each measurement runs in a fresh process (`cargo xtask bench-large-csv-child FILE`), so that
//! its peak resident set size (VmHWM) is the reader's alone; a child that reads nothing gives
//! the process's own footprint, which is subtracted. Times are medians of five reads.

use std::fmt::Write as _;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fdi_data::{ReadOptions, read_file};

use crate::scaling::peak_memory_mb;
use crate::workspace_root;

const INPUTS: usize = 3;
const OUTPUTS: usize = 5;

/// Writes a file of `rows` samples at 1 kHz: swept sines on the inputs, decaying mixtures on the
/// outputs, six significant digits (what data-acquisition exports look like).
fn write_file(path: &Path, rows: usize) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut out = BufWriter::new(file);
    write!(out, "time")?;
    (1..=INPUTS).try_for_each(|j| write!(out, ",u{j}"))?;
    (1..=OUTPUTS).try_for_each(|i| write!(out, ",y{i}"))?;
    writeln!(out)?;
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut noise = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for k in 0..rows {
        let t = k as f64 * 1e-3;
        write!(out, "{t}")?;
        for j in 0..INPUTS {
            write!(
                out,
                ",{:.5e}",
                (t * (3.0 + j as f64) * (1.0 + 1e-4 * t)).sin() + 0.1 * noise()
            )?;
        }
        for i in 0..OUTPUTS {
            write!(
                out,
                ",{:.5e}",
                1e-3 * ((t * (2.0 + i as f64)).cos() + 0.05 * noise())
            )?;
        }
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}

/// The child: reads `file` (or nothing, for `-`) `reads` times and prints
/// "seconds-median peak-MB samples channels".
pub fn child(args: &[String]) -> Result<()> {
    let Some(file) = args.first() else {
        bail!("bench-large-csv-child FILE|-");
    };
    if file == "-" {
        println!("0 {:.3} 0 0", peak_memory_mb());
        return Ok(());
    }
    let reads: usize = args
        .get(1)
        .map_or(Ok(1), |s| s.parse())
        .context("read count")?;
    let mut times = Vec::with_capacity(reads);
    let mut shape = (0, 0);
    for _ in 0..reads {
        let start = Instant::now();
        let record = read_file(Path::new(file), &ReadOptions::default(), 0)?;
        times.push(start.elapsed().as_secs_f64());
        shape = (
            record.inputs.nrows(),
            record.inputs.ncols() + record.outputs.ncols(),
        );
        drop(record);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} {:.3} {} {}",
        times[times.len() / 2],
        peak_memory_mb(),
        shape.0,
        shape.1
    );
    Ok(())
}

fn run_child(args: &[&str]) -> Result<Vec<f64>> {
    let exe = std::env::current_exe().context("cannot find the xtask executable")?;
    let out = Command::new(exe)
        .arg("bench-large-csv-child")
        .args(args)
        .output()?;
    if !out.status.success() {
        bail!("child failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|v| v.parse::<f64>().context("child output"))
        .collect()
}

/// The task.
pub fn run(rows: usize) -> Result<()> {
    let dir = workspace_root().join("target").join("bench-large-csv");
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("large-{rows}.csv"));
    if !path.exists() {
        println!("writing {} ...", path.display());
        write_file(&path, rows)?;
    }
    let file_mb = std::fs::metadata(&path)?.len() as f64 / 1e6;
    let empty = run_child(&["-"])?;
    // Peak memory from a single read (a fresh process), time from five reads in another.
    let one = run_child(&[path.to_str().context("path")?, "1"])?;
    let five = run_child(&[path.to_str().context("path")?, "5"])?;
    let (samples, channels) = (one[2], one[3]);
    let record_mb = samples * channels * 8.0 / (1024.0 * 1024.0);
    let reader_mb = one[1] - empty[1];
    let mut report = String::new();
    writeln!(
        report,
        "file            {} rows, {file_mb:.1} MB ({INPUTS} inputs, {OUTPUTS} outputs and time)",
        samples
    )?;
    writeln!(
        report,
        "record          {record_mb:.1} MiB ({channels} channels of f64)"
    )?;
    writeln!(report, "process alone   {:.1} MiB peak", empty[1])?;
    writeln!(
        report,
        "reading         {:.1} MiB peak, {reader_mb:.1} MiB above the process alone = {:.2} x the record",
        one[1],
        reader_mb / record_mb
    )?;
    writeln!(
        report,
        "time            {:.3} s median of 5 ({:.0} MB/s, {:.2} M rows/s)",
        five[0],
        file_mb / five[0],
        samples / five[0] / 1e6
    )?;
    print!("{report}");
    Ok(())
}
