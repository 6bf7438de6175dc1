//! Project tasks, run as `cargo xtask <task>` (see `.cargo/config.toml`).
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{Context, Result, bail};
use clap::Parser;

mod bench_io;
mod bench_numpy;
mod detectability;
mod examples;
mod figures;
mod large_csv;
mod robustness;
mod scaling;
mod table2;
mod table4;

/// Project tasks of fdi.
#[derive(Debug, Parser)]
#[command(
    name = "cargo xtask",
    about = "Project tasks of fdi",
    disable_version_flag = true
)]
enum Task {
    /// The paper's simulation study (Table 2).
    ReproduceTable2(table2::Options),
    /// Analogues of the paper's experiments (Table 4).
    ReproduceTable4(table4::Options),
    /// The robustness matrix: every sensor and actuator failed, stiffness losses and healthy
    /// sets on four structures under several conditions.
    Robustness(robustness::Options),
    /// Probability of detection against fault severity, false-alarm rates with the paper's and
    /// calibrated thresholds, and operational variability.
    Detectability(detectability::Options),
    /// Time fdi diagnose's computation against a numpy/scipy implementation.
    BenchNumpy,
    /// Time every stage against sensors, order, realizations and record length.
    BenchScaling,
    /// One point of bench-scaling, run in its own process.
    #[command(hide = true)]
    BenchScalingPoint {
        /// Sensors, order, realizations and samples.
        sizes: Vec<usize>,
    },
    /// Reading speed against numpy.loadtxt and the disk, and what reading costs fdi diagnose.
    BenchIo,
    /// Peak memory and speed of reading a 1,000,000-row test file.
    BenchLargeCsv {
        /// Rows of the file.
        #[arg(long, default_value_t = 1_000_000)]
        rows: usize,
    },
    /// One read of bench-large-csv, run in its own process.
    #[command(hide = true)]
    BenchLargeCsvChild {
        /// The file (or `-`) and the number of reads.
        args: Vec<String>,
    },
    /// Regenerate fixtures/examples/ with fdi simulate.
    Examples,
    /// Run what CI runs: cargo fmt --check, clippy -D warnings, the test suite, a build of the
    /// benchmarks, the reduced detectability sweep.
    Ci,
}

impl Task {
    /// Tasks that time or reproduce numerical runs: they run in an optimised build, like a
    /// user's.
    fn is_optimised(&self) -> bool {
        matches!(
            self,
            Task::ReproduceTable2(_)
                | Task::ReproduceTable4(_)
                | Task::Robustness(_)
                | Task::Detectability(_)
                | Task::BenchNumpy
                | Task::BenchScaling
                | Task::BenchIo
                | Task::BenchLargeCsv { .. }
        )
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // Parsed before any rebuild, so that a typo is refused at once.
    let task = match Task::try_parse_from(
        std::iter::once("cargo xtask".to_string()).chain(args.clone()),
    ) {
        Ok(task) => task,
        Err(e) => e.exit(),
    };
    // `cargo xtask` builds in the dev profile; its times would be those of unoptimised code.
    if cfg!(debug_assertions) && task.is_optimised() {
        return rerun_optimised(&args);
    }
    let result = match task {
        Task::Ci => ci(),
        Task::ReproduceTable2(o) => table2::run(&o),
        Task::ReproduceTable4(o) => table4::run(&o),
        Task::Robustness(o) => robustness::run(&o),
        Task::Detectability(o) => detectability::run(&o),
        Task::Examples => examples::run(),
        Task::BenchNumpy => bench_numpy::run(),
        Task::BenchScaling => scaling::run(),
        Task::BenchScalingPoint { sizes } => scaling::point(&sizes),
        Task::BenchIo => bench_io::run(),
        Task::BenchLargeCsv { rows } => large_csv::run(rows),
        Task::BenchLargeCsvChild { args } => large_csv::child(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// Runs this task again from a release build of xtask and passes its exit status on.
fn rerun_optimised(args: &[String]) -> ExitCode {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = Command::new(cargo)
        .args(["run", "--release", "--quiet", "--package", "xtask", "--"])
        .args(args)
        .current_dir(workspace_root())
        .status();
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) => ExitCode::from(u8::try_from(s.code().unwrap_or(1)).unwrap_or(1)),
        Err(e) => {
            eprintln!("error: cannot run the release build of xtask: {e}");
            ExitCode::from(1)
        }
    }
}

/// The workspace root (xtask lives one level below it).
pub(crate) fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

pub(crate) fn cargo(args: &[&str]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    println!("$ cargo {}", args.join(" "));
    let status = Command::new(cargo)
        .args(args)
        .current_dir(workspace_root())
        .status()
        .with_context(|| format!("cannot run cargo {}", args.join(" ")))?;
    if !status.success() {
        bail!("cargo {} failed ({status})", args.join(" "));
    }
    Ok(())
}

fn ci() -> Result<()> {
    cargo(&["fmt", "--all", "--", "--check"])?;
    cargo(&[
        "clippy",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ])?;
    cargo(&["test", "--workspace"])?;
    cargo(&["bench", "--workspace", "--no-run"])?;
    cargo(&["xtask", "detectability", "--quick"])
}
