//! `fdi convert`: one test file of any supported format written as the project's CSV or as
//! `.npz`, for users who want to look at their data.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Args;
use fdi_data::{read_file, to_csv, to_npz};

use crate::data::ReadArgs;
use crate::output::{Inputs, check_parent, write_atomic};

/// Arguments of `fdi convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The test file to read (text, UFF, .npy/.npz or .mat).
    input: PathBuf,
    /// Where to write it: `.csv` (a `time` column, then u1..ur and y1..ym, every value as it
    /// reads back exactly) or `.npz` (arrays u, y and dt).
    output: PathBuf,
    #[command(flatten)]
    reading: ReadArgs,
}

/// The formats `fdi convert` writes.
enum Target {
    Csv,
    Npz,
}

pub fn run(args: ConvertArgs) -> Result<ExitCode> {
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let target = match ext.as_deref() {
        Some("csv") => Target::Csv,
        Some("npz") => Target::Npz,
        _ => bail!(
            "{}: the output must end in .csv or .npz",
            args.output.display()
        ),
    };
    check_parent(&args.output)?;
    Inputs::default()
        .file(&args.input)
        .check(&[("OUTPUT", &args.output)])?;
    let record = read_file(&args.input, &args.reading.options()?, 0)?;
    let bytes = match target {
        Target::Csv => to_csv(&record, None).into_bytes(),
        Target::Npz => to_npz(&record)?,
    };
    write_atomic(&args.output, &bytes)?;
    outln!(
        "{} -> {}: {} samples, {} inputs, {} outputs, dt {} s",
        args.input.display(),
        args.output.display(),
        record.samples(),
        record.inputs.ncols(),
        record.outputs.ncols(),
        record.dt
    );
    Ok(ExitCode::SUCCESS)
}
