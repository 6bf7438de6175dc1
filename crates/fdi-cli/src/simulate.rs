//! `fdi simulate`: write simulated tests of a model as CSV files.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Args;
use fdi_pipeline::SimulationRequest;
use rayon::prelude::*;

use fdi_report::count;

use crate::output::{Inputs, ensure_dir, write_atomic};

/// Arguments of `fdi simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Model file (TOML), e.g. fixtures/models/five-dof.toml; - reads standard input.
    #[arg(long, value_name = "FILE.toml")]
    model: PathBuf,
    /// Commanded input: white (unit-variance Gaussian on every actuator), `lowpass:F[:N]`
    /// (white noise through an order-N Butterworth low-pass at F Hz, N = 4 by default),
    /// sweep:F0-F1 (unit-RMS linear sine sweeps from F0 to F1 Hz on actuators 1, 3, ... and from
    /// F1 to F0 on actuators 2, 4, ..., random start phases), impulse (unit pulse at t = 0 on
    /// every actuator) or impulse:J (on actuator J only).
    #[arg(long, default_value = "white", value_name = "KIND")]
    excitation: String,
    /// Length of each test (s).
    #[arg(long, allow_negative_numbers = true, value_name = "SECONDS")]
    duration: f64,
    /// Sample interval (s).
    #[arg(long, allow_negative_numbers = true, value_name = "S")]
    dt: f64,
    /// Measurement noise as a fraction of each channel's healthy RMS (0.05 = 5 %).
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value_t = 0.0,
        value_name = "LEVEL"
    )]
    noise: f64,
    /// Measurement noise on the recorded inputs as a fraction of each command's RMS; the
    /// structure still feels the command itself.
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value_t = 0.0,
        value_name = "LEVEL"
    )]
    input_noise: f64,
    /// Number of tests to write.
    #[arg(long, default_value_t = 1, value_name = "N")]
    tests: usize,
    /// Random seed; test k uses stream k of this seed.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Fault to inject (repeatable): sensor:I:gain=G, sensor:I:dead, sensor:I:bias=B (B times
    /// the channel's healthy RMS), sensor:I:drift=R (R times that RMS per second),
    /// actuator:J:gain=G, actuator:J:dead, mass:I:scale=F, spring:I:scale=F, element:I:scale=F,
    /// stiffness:all:scale=F (1-based).
    #[arg(long = "fault", value_name = "SPEC")]
    faults: Vec<String>,
    /// Significant digits of the written values (default: as many as round-trip exactly).
    #[arg(long, value_name = "DIGITS")]
    precision: Option<usize>,
    /// Output directory (created if missing; an existing one must be empty).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Write into a non-empty output directory, replacing its `test-NNN.csv` files.
    #[arg(long)]
    force: bool,
}

/// How `fdi simulate` names a setting in messages: its option.
fn option_name(key: &str) -> String {
    format!("--{}", key.replace('_', "-"))
}

pub fn run(args: SimulateArgs) -> Result<ExitCode> {
    let request = SimulationRequest {
        excitation: args.excitation.clone(),
        duration: args.duration,
        dt: args.dt,
        noise: args.noise,
        input_noise: args.input_noise,
        tests: args.tests,
        seed: args.seed,
        faults: args.faults.clone(),
    };
    let samples = request.samples(&option_name)?;
    if args.precision.is_some_and(|p| !(1..=17).contains(&p)) {
        bail!("--precision must be 1 to 17 significant digits");
    }
    check_out_dir(&args)?;
    let model = crate::settings::model(&args.model)?;
    let simulator = request.simulator(&model, &option_name)?;
    ensure_dir(&args.out)?;
    let width = args.tests.to_string().len().max(3);
    // Every test is attempted, and the first failure in test order is reported, whichever
    // thread met it first.
    (0..args.tests)
        .into_par_iter()
        .map(|k| {
            let record = simulator.simulate(k as u64);
            let path = args.out.join(format!("test-{:0width$}.csv", k + 1));
            write_atomic(&path, fdi_data::to_csv(&record, args.precision).as_bytes())
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<()>>()?;
    outln!(
        "wrote {} of {} ({}, {}, dt {} s) to {}",
        count(args.tests, "test"),
        count(samples, "sample"),
        count(model.actuators().len(), "input"),
        count(model.sensors().len(), "output"),
        args.dt,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Fails if the output directory holds anything (unless `--force`) or is the model's.
fn check_out_dir(args: &SimulateArgs) -> Result<()> {
    Inputs::default()
        .file(&args.model)
        .check(&[("--out", &args.out)])?;
    if args.out.exists() && !args.out.is_dir() {
        bail!("--out {} is a file, not a directory", args.out.display());
    }
    let entries = match std::fs::read_dir(&args.out) {
        Ok(entries) => entries.count(),
        Err(_) => 0,
    };
    if entries > 0 && !args.force {
        bail!(
            "--out {} is not empty ({entries} entries); choose a new directory, or give --force \
             to replace its test files",
            args.out.display()
        );
    }
    Ok(())
}
