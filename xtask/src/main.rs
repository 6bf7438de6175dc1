//! Project tasks, run as `cargo xtask <task>` (see `.cargo/config.toml`).
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{Context, Result, bail};
use clap::Parser;

mod bench_io;
mod bench_numpy;
mod claims;
mod detectability;
mod examples;
mod features;
mod figures;
mod large_csv;
mod mutants;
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
    /// Every claim of docs/reproduction.md on the studies' decisions: Table 2 on seeds 1-20
    /// and Table 4 on seeds 1-8, with each statistics option and rule set; fails on any miss.
    VerifyClaims,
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
    /// Mutation testing (cargo-mutants) of the analysis crates, each against its own tests,
    /// within a time budget per crate; CI does not run it (docs/testing.md).
    Mutants(mutants::Options),
    /// Regenerate fixtures/examples/ with fdi simulate.
    Examples,
    /// Check that the main command, the tests and `cargo run -p fdi-cli` build every shared
    /// dependency with the same features (nothing is built twice).
    Features,
    /// Run what CI runs (.ci/run): cargo fmt --check, clippy -D warnings, the test suite, a
    /// build of the benchmarks, the reduced detectability sweep, the reduced studies with
    /// --check.
    Ci,
}

impl Task {
    /// Tasks whose timings are results (the benchmarks) or that run for many minutes (the
    /// robustness matrix, the full detectability sweep, every claimed seed of the studies) run
    /// in the release build, like a user's `fdi`. The rest run in the build `cargo xtask` made,
    /// which is the one the tests and the README's walk-through use: one run of the Table 2 or
    /// 4 study takes seconds to minutes there, and nothing is built twice.
    fn is_optimised(&self) -> bool {
        match self {
            Task::Detectability(o) => !o.quick,
            Task::Robustness(_)
            | Task::VerifyClaims
            | Task::BenchNumpy
            | Task::BenchScaling
            | Task::BenchIo
            | Task::BenchLargeCsv { .. } => true,
            _ => false,
        }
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
        Task::VerifyClaims => claims::verify(),
        Task::Robustness(o) => robustness::run(&o),
        Task::Detectability(o) => detectability::run(&o),
        Task::Mutants(o) => mutants::run(&o),
        Task::Examples => examples::run(),
        Task::Features => features::run(),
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
    // Cargo's own progress shows: the first release build takes minutes.
    eprintln!("this task runs optimised code: building xtask in the release profile");
    let status = Command::new(cargo)
        .args(["run", "--release", "--package", "xtask", "--"])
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

/// Runs `.ci/run`, the one list of what CI runs.
fn ci() -> Result<()> {
    let script = workspace_root().join(".ci/run");
    println!("$ bash {}", script.display());
    let status = Command::new("bash")
        .arg(&script)
        .current_dir(workspace_root())
        .status()
        .with_context(|| format!("cannot run {}", script.display()))?;
    if !status.success() {
        bail!("{} failed ({status})", script.display());
    }
    Ok(())
}
