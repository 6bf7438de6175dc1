//! `fdi identify`: the realization and modes of one test.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_pipeline::{Pipeline, PipelineConfig, StabilisationParams};

use crate::data::read_record;
use crate::output::{Inputs, any_std, check_parent, ensure_dir, is_std, report, write_all_atomic};

/// Arguments of `fdi identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Test record: text with `time`, `u1..ur`, `y1..ym` columns, a Universal File, .npy/.npz
    /// or .mat (see --inputs); - reads standard input.
    #[arg(long, value_name = "FILE")]
    data: PathBuf,
    #[command(flatten)]
    reading: crate::data::ReadArgs,
    /// Model order (number of states). Default: as `fdi baseline` chooses it, the Hankel
    /// singular directions that stand 3 times above the record's noise (measured on 4 blocks of
    /// it); for an impulse record, the even order at the largest drop of the singular values.
    #[arg(long, value_name = "N")]
    order: Option<usize>,
    /// OKID observer order. Default: the minimum of the information criterion (BIC) of the
    /// one-step prediction residual, as `fdi baseline` chooses it.
    #[arg(long = "observer-order", value_name = "P")]
    observer_order: Option<usize>,
    /// Hankel block rows and columns, ALPHA,BETA. Default: chosen from the data, as `fdi
    /// baseline` chooses it (several periods of the slowest mode).
    #[arg(long, value_name = "ALPHA,BETA")]
    hankel: Option<String>,
    /// Write the realization and modes as JSON (- for standard output).
    #[arg(long, value_name = "FILE.json")]
    json: Option<PathBuf>,
    /// Write the Hankel singular values and the stabilisation diagram as SVG files into this
    /// directory (created if missing).
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Highest order of the stabilisation diagram. Default: twice the order, or the order plus
    /// 20 if that is more, within what the Hankel matrix supports.
    #[arg(long = "max-order", value_name = "N")]
    max_order: Option<usize>,
    /// Lines as long as their content (default: wrapped at 100 columns).
    #[arg(long)]
    wide: bool,
}

pub fn run(args: IdentifyArgs) -> Result<ExitCode> {
    check_outputs(&args)?;
    let data = read_record(&args.data, &args.reading.options()?)?;
    let path = args.data.clone();
    let label = if is_std(&path) {
        "standard input".to_string()
    } else {
        path.display().to_string()
    };
    let hankel = match &args.hankel {
        Some(text) => Some(parse_pair(text).context("--hankel")?),
        None => None,
    };
    let config = PipelineConfig::for_record(&data, args.order, args.observer_order, hankel);
    let stabilisation = StabilisationParams {
        max_order: args.max_order,
        ..StabilisationParams::default()
    };
    let id = Pipeline::new(config)?
        .with_stabilisation(stabilisation)
        .context("--max-order")?
        .identify(&data)
        .with_context(|| label.clone())?;
    // Every output is rendered before any is written.
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&fdi_report::identification_json(&id))?;
        outputs.push((path.clone(), text.into_bytes()));
    }
    if let Some(dir) = &args.plots {
        for figure in fdi_report::identification_figures(&id)? {
            outputs.push((dir.join(figure.file), figure.svg.into_bytes()));
        }
        ensure_dir(dir)?;
    }
    write_all_atomic(&outputs)?;
    let width = fdi_report::Width::wide_if(args.wide);
    let text = fdi_report::render_identification(&label, &data, &id, width);
    report(&text, any_std([&args.json]));
    Ok(ExitCode::SUCCESS)
}

/// Fails before any computation if an output would land on the record, or two on one file.
fn check_outputs(args: &IdentifyArgs) -> Result<()> {
    if args.plots.as_deref().is_some_and(is_std) {
        bail!("--plots takes a directory; - (standard output) holds one file only");
    }
    if let Some(out) = &args.json {
        check_parent(out)?;
    }
    let plots: Vec<PathBuf> = args
        .plots
        .iter()
        .flat_map(|dir| fdi_report::IDENTIFICATION_FIGURE_FILES.map(|f| dir.join(f)))
        .collect();
    let mut outputs: Vec<(&str, &std::path::Path)> = Vec::new();
    if let Some(p) = &args.json {
        outputs.push(("--json", p));
    }
    outputs.extend(plots.iter().map(|p| ("--plots", p.as_path())));
    Inputs::default().file(&args.data).check(&outputs)
}

pub(crate) fn parse_pair(text: &str) -> Result<(usize, usize)> {
    let parse = |s: &str| -> Result<usize> {
        match s.trim().parse::<usize>() {
            Ok(v) if v >= 1 => Ok(v),
            _ => bail!("'{s}' is not a positive integer"),
        }
    };
    match text.split_once(',') {
        Some((a, b)) => Ok((parse(a)?, parse(b)?)),
        None => bail!("expected ALPHA,BETA (e.g. 20,20), got '{text}'"),
    }
}
