//! Project tasks, run as `cargo xtask <task>` (see `.cargo/config.toml`).
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{Context, Result, bail};

mod bench_numpy;
mod examples;
mod figures;
mod large_csv;
mod robustness;
mod scaling;
mod table2;
mod table4;

const USAGE: &str = "usage: cargo xtask <task> [options]

tasks:
  reproduce-table2 [--seed S] [--config FILE] [--json OUT] [--figures DIR] [--stats paper|robust]
                   [--rules improved|paper]
                   the paper's simulation study (Table 2)
  reproduce-table4 [--seed S] [--config FILE] [--json OUT] [--figures DIR] [--compare-stats] [--verbose]
                   [--rules improved|paper]
                   analogues of the paper's experiments (Table 4)
  robustness [--config FILE] [--seed S] [--structure NAME]... [--json OUT]
                   the robustness matrix: every sensor and actuator failed, stiffness losses and
                   healthy sets on four structures under several conditions
  bench-numpy      time fdi diagnose's computation against a numpy/scipy implementation
  bench-scaling    time every stage against sensors, order, realizations and record length
  bench-large-csv [--rows N]
                   peak memory and speed of reading a 1,000,000-row test file
  examples         regenerate fixtures/examples/ with fdi simulate
  ci               run what CI runs: cargo fmt --check, clippy -D warnings, the test suite,
                   a build of the benchmarks";

/// Tasks that time or reproduce numerical runs: they run in an optimised build, like a user's.
const OPTIMISED: [&str; 6] = [
    "reproduce-table2",
    "reproduce-table4",
    "robustness",
    "bench-numpy",
    "bench-scaling",
    "bench-large-csv",
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // `cargo xtask` builds in the dev profile; its times would be those of unoptimised code.
    if cfg!(debug_assertions)
        && args
            .first()
            .is_some_and(|task| OPTIMISED.contains(&task.as_str()))
    {
        return rerun_optimised(&args);
    }
    let result = match args.first().map(String::as_str) {
        Some("ci") => ci(),
        Some("reproduce-table2") => table2::run(&args[1..]),
        Some("reproduce-table4") => table4::run(&args[1..]),
        Some("robustness") => robustness::run(&args[1..]),
        Some("examples") => examples::run(),
        Some("bench-numpy") => bench_numpy::run(),
        Some("bench-scaling") => scaling::run(&args[1..]),
        Some("bench-scaling-point") => scaling::point(&args[1..]),
        Some("bench-large-csv") => large_csv::run(&args[1..]),
        Some("bench-large-csv-child") => large_csv::child(&args[1..]),
        Some("-h" | "--help" | "help") | None => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(anyhow::anyhow!("unknown task '{other}'\n{USAGE}")),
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
    cargo(&["bench", "--workspace", "--no-run"])
}
