//! `fdi baseline` and `fdi diagnose`: the method on a user's own test data.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_data::{ReadOptions, RecordSource};
use fdi_expert::{Class, Rules};
use fdi_outlier::StatsPreset;
use fdi_pipeline::{AnalysisSettings, Baseline, Copies, PipelineConfig, Report};

use crate::data::{BaselineFile, ReadArgs, check_same_reading, load_baseline, open};
use crate::output::{
    Inputs, any_std, check_parent, ensure_dir, is_std, report, write_all_atomic, write_atomic,
};
use crate::progress::Bar;

/// Exit code of `fdi diagnose --fail-on-fault` when a failure is diagnosed.
pub const EXIT_FAULT: u8 = 3;

/// Analysis settings shared by both commands.
#[derive(Debug, Args)]
pub struct AnalysisArgs {
    /// Model order (states). Default: the Hankel singular directions of the reference (the ERA
    /// of the averaged healthy Markov parameters) that stand 3 times above a single healthy
    /// test's noise, rounded down to even.
    #[arg(long, value_name = "N")]
    order: Option<usize>,
    /// Cut every test into K consecutive blocks, each its own realization.
    #[arg(long, value_name = "K")]
    segments: Option<usize>,
    /// Statistics: robust (Ledoit-Wolf shrinkage, leave-one-out healthy discordances; default)
    /// or paper (the published estimator).
    #[arg(long, value_name = "robust|paper")]
    stats: Option<StatsPreset>,
    /// OKID observer order. Default: the minimum of the information criterion (BIC) of the
    /// one-step prediction residual on a few healthy tests.
    #[arg(long = "observer-order", value_name = "P")]
    observer_order: Option<usize>,
    /// Hankel block rows and columns. Default: chosen from the healthy tests (several periods
    /// of the slowest mode, within the decay of the Markov parameters).
    #[arg(long, value_name = "ALPHA,BETA")]
    hankel: Option<String>,
    /// Calibrate the failure test's thresholds on the healthy tests so that a healthy current
    /// set alarms with probability P (e.g. 0.05), by resampling the healthy realizations.
    /// Default: keep the paper's thresholds (their rate is still estimated and reported).
    #[arg(long = "false-alarm-rate", value_name = "P")]
    false_alarm_rate: Option<f64>,
    /// Full pipeline settings (TOML; - reads standard input); the options above override it.
    #[arg(long, value_name = "FILE.toml")]
    config: Option<PathBuf>,
}

impl AnalysisArgs {
    fn given(&self) -> bool {
        self.order.is_some()
            || self.segments.is_some()
            || self.stats.is_some()
            || self.config.is_some()
            || self.observer_order.is_some()
            || self.hankel.is_some()
            || self.false_alarm_rate.is_some()
    }

    /// `inputs` and the settings file these options read.
    fn inputs(&self, inputs: Inputs) -> Inputs {
        match &self.config {
            Some(path) => inputs.file(path),
            None => inputs,
        }
    }

    /// The options as settings, `copies` (`fdi baseline --augment N --noise LEVEL`) beside.
    fn settings(&self, copies: Option<Copies>) -> Result<AnalysisSettings> {
        let hankel = match &self.hankel {
            Some(text) => Some(crate::identify::parse_pair(text).context("--hankel")?),
            None => None,
        };
        Ok(AnalysisSettings {
            order: self.order,
            segments: self.segments,
            observer_order: self.observer_order,
            hankel,
            stats: self.stats,
            false_alarm_rate: self.false_alarm_rate,
            copies,
        })
    }

    /// The settings file's configuration (or the defaults) with the options on top.
    fn apply(&self, copies: Option<Copies>) -> Result<PipelineConfig> {
        let config = match &self.config {
            Some(path) => crate::settings::pipeline(path)?,
            None => PipelineConfig::default(),
        };
        Ok(self.settings(copies)?.apply(config))
    }
}

/// Arguments of `fdi baseline`.
#[derive(Debug, Args)]
pub struct BaselineArgs {
    /// Directory of healthy tests, one file each (text, UFF, .npy/.npz or .mat).
    #[arg(long, value_name = "DIR")]
    healthy: PathBuf,
    #[command(flatten)]
    reading: ReadArgs,
    #[command(flatten)]
    analysis: AnalysisArgs,
    /// Replace every healthy test by N copies with added output noise (for a baseline from few
    /// tests).
    #[arg(long, value_name = "N")]
    augment: Option<usize>,
    /// Noise of those copies, as a fraction of each output's RMS (e.g. 0.05).
    #[arg(long, allow_negative_numbers = true, value_name = "LEVEL")]
    noise: Option<f64>,
    /// Seed of that noise.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Where to write the baseline (JSON; - for standard output). `--out` is an old name.
    #[arg(long = "json", alias = "out", value_name = "FILE.json")]
    json: PathBuf,
    /// Lines as long as their content (default: wrapped at 100 columns).
    #[arg(long)]
    wide: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Arguments of `fdi diagnose`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("healthy-side").args(["healthy", "baseline"]).required(true)))]
pub struct DiagnoseArgs {
    /// Directory of healthy tests (the baseline is computed on the fly).
    #[arg(long, value_name = "DIR")]
    healthy: Option<PathBuf>,
    /// A baseline written by `fdi baseline` (- for standard input).
    #[arg(long, value_name = "FILE.json")]
    baseline: Option<PathBuf>,
    /// Directory of current tests, one file each (text, UFF, .npy/.npz or .mat).
    #[arg(long, value_name = "DIR")]
    current: PathBuf,
    #[command(flatten)]
    reading: ReadArgs,
    #[command(flatten)]
    analysis: AnalysisArgs,
    /// Decision thresholds (TOML; missing keys keep the paper's Table 3 values; - reads
    /// standard input).
    #[arg(long, value_name = "FILE.toml")]
    thresholds: Option<PathBuf>,
    /// Decision rules: improved (default: frequencies in the failure test, coordinate-free
    /// gains first) or paper (the published Fig. 6 exactly).
    #[arg(long, value_name = "improved|paper")]
    rules: Option<Rules>,
    /// Write the result as JSON (- for standard output).
    #[arg(long, value_name = "FILE.json")]
    json: Option<PathBuf>,
    /// Write a self-contained HTML report (- for standard output).
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
    /// Write SVG plots into this directory.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Exit with code 3 when a failure is diagnosed.
    #[arg(long)]
    fail_on_fault: bool,
    /// Lines as long as their content (default: wrapped at 100 columns).
    #[arg(long)]
    wide: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

pub fn run_baseline(args: BaselineArgs) -> Result<ExitCode> {
    let copies = match (args.augment, args.noise) {
        (Some(count), Some(noise)) => Some(Copies {
            count,
            noise,
            seed: args.seed,
        }),
        (None, None) => None,
        _ => bail!("--augment N and --noise LEVEL go together"),
    };
    let config = args.analysis.apply(copies)?;
    let pipeline = fdi_pipeline::Pipeline::new(config)?;
    check_parent(&args.json)?;
    args.analysis
        .inputs(Inputs::default().dir(&args.healthy))
        .check(&[("--json", &args.json)])?;
    let reading = args.reading.options()?;
    let healthy = open(&args.healthy, &reading)?;
    let bar = Bar::new(args.quiet);
    let baseline = pipeline.baseline(&healthy, &bar)?;
    let file = BaselineFile::new(
        &format!("fdi {}", env!("CARGO_PKG_VERSION")),
        &args.healthy.display().to_string(),
        &healthy,
        &reading,
        baseline,
    );
    write_atomic(&args.json, file.to_json()?.as_bytes())?;
    let width = fdi_report::Width::wide_if(args.wide);
    let mut text = fdi_report::render_baseline(
        &file.baseline,
        file.healthy_files.len(),
        &file.healthy_directory,
        width,
    );
    let to_stdout = is_std(&args.json);
    let place = if to_stdout {
        "standard output".to_string()
    } else {
        args.json.display().to_string()
    };
    text.push_str(&width.paragraph(&format!("written to {place}"), "  "));
    report(&text, to_stdout);
    Ok(ExitCode::SUCCESS)
}

/// Fails if an output of `diagnose` would land on one of its inputs, or two on one file.
fn check_diagnose_outputs(args: &DiagnoseArgs) -> Result<()> {
    let mut inputs = args.analysis.inputs(Inputs::default().dir(&args.current));
    for path in [&args.healthy, &args.baseline, &args.thresholds]
        .into_iter()
        .flatten()
    {
        inputs = inputs.path(path);
    }
    let plots: Vec<PathBuf> = args
        .plots
        .iter()
        .flat_map(|dir| fdi_report::FIGURE_FILES.map(|f| dir.join(f)))
        .collect();
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    if let Some(p) = &args.json {
        outputs.push(("--json", p));
    }
    if let Some(p) = &args.report {
        outputs.push(("--report", p));
    }
    if let Some(dir) = &args.plots {
        outputs.push(("--plots", dir));
    }
    outputs.extend(plots.iter().map(|p| ("--plots", p.as_path())));
    inputs.check(&outputs)
}

pub fn run_diagnose(args: DiagnoseArgs) -> Result<ExitCode> {
    crate::settings::one_stdin(&[
        ("--baseline", args.baseline.as_deref()),
        ("--config", args.analysis.config.as_deref()),
        ("--thresholds", args.thresholds.as_deref()),
    ])?;
    let reading = args.reading.options()?;
    let thresholds = match &args.thresholds {
        Some(p) => Some(crate::settings::thresholds(p)?),
        None => None,
    };
    // Check every output location before any computation.
    if args.plots.as_deref().is_some_and(is_std) {
        bail!("--plots takes a directory; - (standard output) holds one file only");
    }
    for path in [&args.json, &args.report].into_iter().flatten() {
        check_parent(path)?;
    }
    check_diagnose_outputs(&args)?;
    let bar = Bar::new(args.quiet);
    let healthy = healthy_side(&args, &reading, &bar)?;
    let baseline = &healthy.baseline;
    let pipeline = baseline.diagnosis_pipeline(thresholds, args.rules)?;
    let current = open(&args.current, &reading)?;
    let report = pipeline.diagnose(baseline, &current, &bar)?;
    let data = fdi_report::DataSet {
        healthy: healthy.directory.clone(),
        baseline: healthy.file.clone(),
        healthy_files: healthy.files,
        current: args.current.display().to_string(),
        current_files: current.len(),
    };
    // Every output is rendered before any is written, so a failure leaves the previous set of
    // files as it was rather than a new JSON next to an old report.
    let outputs = render_outputs(&args, &report, baseline, &data)?;
    if let Some(dir) = &args.plots {
        ensure_dir(dir)?;
    }
    write_all_atomic(&outputs)?;
    let text = fdi_report::render_text(&report, baseline, fdi_report::Width::wide_if(args.wide));
    crate::output::report(&text, any_std([&args.json, &args.report]));
    if args.fail_on_fault && report.diagnosis.class != Class::Healthy {
        return Ok(ExitCode::from(EXIT_FAULT));
    }
    Ok(ExitCode::SUCCESS)
}

/// The healthy side of a diagnosis: its baseline and how the reports name where it came from.
struct HealthySide {
    baseline: Baseline,
    /// The healthy directory (for a stored baseline, the one it was built from).
    directory: String,
    /// The stored baseline file, if one was read.
    file: Option<String>,
    /// Healthy files the baseline was built from.
    files: usize,
}

/// Loads the stored baseline (`--baseline`, checked against the columns and fixed settings)
/// or computes one from the healthy directory (`--healthy`).
fn healthy_side(args: &DiagnoseArgs, reading: &ReadOptions, bar: &Bar) -> Result<HealthySide> {
    match (&args.baseline, &args.healthy) {
        (Some(path), _) => {
            if args.analysis.given() {
                bail!(
                    "--order, --segments, --stats, --observer-order, --hankel, \
                     --false-alarm-rate and --config are fixed by the baseline {}; build a new \
                     baseline to change them",
                    path.display()
                );
            }
            let file = load_baseline(path)?;
            check_same_reading(path, &file, reading)?;
            let files = file.healthy_files.len();
            Ok(HealthySide {
                baseline: file.baseline,
                directory: file.healthy_directory,
                file: Some(path.display().to_string()),
                files,
            })
        }
        (None, Some(dir)) => {
            let mut config = args.analysis.apply(None)?;
            // The current set's size is known: calibrate for it, unless the settings say.
            if config.calibration.current_tests.is_none() {
                let current = fdi_data::DataDirectory::open(&args.current, reading.clone())
                    .map(|d| d.files().len())
                    .unwrap_or(0);
                let realizations = current * config.preparation.segments;
                config.calibration.current_tests = (realizations > 0).then_some(realizations);
            }
            let pipeline = fdi_pipeline::Pipeline::new(config)?;
            let healthy = open(dir, reading)?;
            let files = healthy.len();
            Ok(HealthySide {
                baseline: pipeline.baseline(&healthy, bar)?,
                directory: dir.display().to_string(),
                file: None,
                files,
            })
        }
        (None, None) => bail!("give --healthy DIR or --baseline FILE.json"),
    }
}

/// Renders every requested output (JSON, SVG plots, HTML report) with the file it goes to,
/// without writing any.
fn render_outputs(
    args: &DiagnoseArgs,
    report: &Report,
    baseline: &Baseline,
    data: &fdi_report::DataSet,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    if let Some(path) = &args.json {
        let text = fdi_report::report_json_text(report, baseline, data);
        outputs.push((path.clone(), text.into_bytes()));
    }
    let figures = if args.plots.is_some() || args.report.is_some() {
        fdi_report::figures(report)?
    } else {
        Vec::new()
    };
    if let Some(dir) = &args.plots {
        for figure in &figures {
            outputs.push((dir.join(figure.file), figure.svg.clone().into_bytes()));
        }
    }
    if let Some(path) = &args.report {
        let html = fdi_report::diagnosis_html(report, baseline, data, figures);
        outputs.push((path.clone(), html.into_bytes()));
    }
    Ok(outputs)
}
