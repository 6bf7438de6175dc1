//! `fdi convert`: one test file of any supported format written as the project's CSV or as
//! `.npz`, for users who want to look at their data.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Args;
use fdi_data::{to_csv, to_npz};
use fdi_report::count;

use crate::data::{ReadArgs, read_record};
use crate::output::{Inputs, check_parent, is_std, report, write_atomic};

/// Arguments of `fdi convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The test file to read (text, UFF, .npy/.npz or .mat; - for standard input).
    #[arg(value_name = "FILE")]
    input: PathBuf,
    /// Where to write it: `.csv` (a `time` column, then u1..ur and y1..ym, every value as it
    /// reads back exactly), `.npz` (arrays u, y and dt), or - (CSV on standard output).
    #[arg(value_name = "OUTPUT")]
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
        _ if is_std(&args.output) => Target::Csv,
        Some("csv") => Target::Csv,
        Some("npz") => Target::Npz,
        _ => bail!(
            "{}: the output must end in .csv or .npz, or be - (CSV on standard output)",
            args.output.display()
        ),
    };
    check_parent(&args.output)?;
    Inputs::default()
        .file(&args.input)
        .check(&[("OUTPUT", &args.output)])?;
    let record = read_record(&args.input, &args.reading.options()?)?;
    let bytes = match target {
        Target::Csv => to_csv(&record, None).into_bytes(),
        Target::Npz => to_npz(&record)?,
    };
    write_atomic(&args.output, &bytes)?;
    let name = |p: &std::path::Path, stream: &str| {
        if is_std(p) {
            format!("standard {stream}")
        } else {
            p.display().to_string()
        }
    };
    let line = format!(
        "{} -> {}: {}, {}, {}, dt {} s\n",
        name(&args.input, "input"),
        name(&args.output, "output"),
        count(record.samples(), "sample"),
        count(record.inputs.ncols(), "input"),
        count(record.outputs.ncols(), "output"),
        record.dt
    );
    report(&line, is_std(&args.output));
    Ok(ExitCode::SUCCESS)
}
