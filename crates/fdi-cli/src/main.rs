//! `fdi`: fault detection and classification for vibrating structures, from the command line.
//!
//! Exit codes: 0 success; 1 an error (bad input, unreadable file, failed computation), with a
//! one-line message on stderr; 2 a usage error reported by the argument parser; 3 a failure
//! diagnosed by `fdi diagnose --fail-on-fault`.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

/// `println!` that ends the program quietly when stdout is closed (`fdi ... | head`) instead of
/// panicking.
macro_rules! outln {
    ($($t:tt)*) => { $crate::output::emit(&format!("{}\n", format_args!($($t)*))) };
}

mod classify;
mod convert;
mod data;
mod diagnose;
mod identify;
mod lock;
mod modal;
mod output;
mod progress;
mod settings;
mod simulate;

/// Fault detection and classification for vibrating structures. Wherever a command reads or
/// writes one file, `-` is standard input or standard output.
#[derive(Debug, Parser)]
#[command(name = "fdi", version, args_override_self = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate tests of a structural model, optionally with faults, and write one CSV per test.
    Simulate(simulate::SimulateArgs),
    /// Print the natural frequencies and damping of a model.
    Modal(modal::ModalArgs),
    /// Identify a state-space realization and its modes from one test record.
    Identify(identify::IdentifyArgs),
    /// Build a baseline from a directory of healthy tests.
    Baseline(diagnose::BaselineArgs),
    /// Diagnose a directory of current tests against healthy tests or a stored baseline.
    Diagnose(diagnose::DiagnoseArgs),
    /// Classify a failure from the six coefficients alone (the expert system of Fig. 6).
    Classify(classify::ClassifyArgs),
    /// Write one test file of any supported format as CSV or .npz.
    Convert(convert::ConvertArgs),
    /// Print a shell completion script for fdi (e.g. `fdi completions bash > fdi.bash`).
    Completions {
        /// The shell: bash, elvish, fish, powershell or zsh.
        #[arg(value_name = "SHELL")]
        shell: clap_complete::Shell,
    },
}

/// More worker threads than this many per core only add start-up time and memory: the work
/// is split by test, and results do not depend on the count.
const THREADS_PER_CORE: usize = 4;

/// Clamps `RAYON_NUM_THREADS` to [`THREADS_PER_CORE`] per core, with a warning.
fn clamp_threads() {
    let Some(asked) = std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
    else {
        return;
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let limit = THREADS_PER_CORE * cores;
    if asked > limit {
        eprintln!(
            "warning: RAYON_NUM_THREADS={asked} is more than {THREADS_PER_CORE} per core; using \
             {limit} threads"
        );
        // Building the global pool once, before any parallel work, cannot conflict.
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(limit)
            .build_global();
    }
}

/// Writes the completion script of `shell` to standard output.
fn completions(shell: clap_complete::Shell) -> anyhow::Result<ExitCode> {
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "fdi", &mut script);
    output::emit(&String::from_utf8_lossy(&script));
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    clamp_threads();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Identify(args) => identify::run(args),
        Command::Modal(args) => modal::run(args),
        Command::Classify(args) => classify::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Baseline(args) => diagnose::run_baseline(args),
        Command::Diagnose(args) => diagnose::run_diagnose(args),
        Command::Completions { shell } => completions(shell),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // One line: the chain of causes joined, most specific last.
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

#[cfg(test)]
mod tests;
