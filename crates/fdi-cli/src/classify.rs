//! `fdi classify`: the expert system on coefficients computed elsewhere.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_expert::{Coefficients, Diagnosis, Evidence, Thresholds, diagnose};
use serde_json::json;

use crate::output::{Inputs, write_atomic};

/// Arguments of `fdi classify`.
#[derive(Debug, Args)]
pub struct ClassifyArgs {
    /// JSON with a_dis_chg, b_dis_chg, c_dis_chg, n_cc, c_disrow_peak, f_chg (optionally
    /// c_disrow_peak_row, 1-based, and n_cc_healthy); a `fdi diagnose` JSON report also works.
    #[arg(long)]
    coefficients: PathBuf,
    /// Number of inputs (actuators) of the system.
    #[arg(long)]
    inputs: usize,
    /// Decision thresholds (TOML; missing keys keep the paper's Table 3 values).
    #[arg(long)]
    thresholds: Option<PathBuf>,
    /// Write the diagnosis as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

pub fn run(args: ClassifyArgs) -> Result<ExitCode> {
    if args.inputs == 0 {
        bail!("--inputs must be at least 1");
    }
    let path = &args.coefficients;
    if let Some(out) = &args.json {
        let inputs = Inputs::default().file(path);
        let inputs = match &args.thresholds {
            Some(t) => inputs.file(t),
            None => inputs,
        };
        inputs.check(&[("--json", out)])?;
    }
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", path.display()))?;
    // Accept the coefficients object itself or a report that holds one.
    let object = value.get("coefficients").cloned().unwrap_or(value);
    let coefficients: Coefficients = serde_json::from_value(object)
        .with_context(|| format!("{}: not a coefficients object", path.display()))?;
    let thresholds = match &args.thresholds {
        Some(p) => Thresholds::from_file(p)?,
        None => Thresholds::default(),
    };
    let diagnosis = diagnose(&coefficients, &Evidence::inputs(args.inputs), &thresholds)?;
    out!("{}", render(&diagnosis));
    if let Some(out) = &args.json {
        let value = json!({ "diagnosis": diagnosis });
        write_atomic(out, serde_json::to_string_pretty(&value)?.as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The verdict on one line, then the trace.
pub fn render(diagnosis: &Diagnosis) -> String {
    let mut s = format!("diagnosis: {diagnosis}\n");
    for line in &diagnosis.trace {
        s.push_str("  - ");
        s.push_str(line);
        s.push('\n');
    }
    s
}
