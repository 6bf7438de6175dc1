//! `fdi identify`: the realization and modes of one test.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_data::{Columns, TestRecord, read_test};
use fdi_era::{MarkovParameters, Realization, Record, serde_mat};
use fdi_pipeline::{MarkovMethod, PipelineConfig, Sizes};
use serde_json::json;

use crate::output::write_atomic;

/// Arguments of `fdi identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Test record (CSV with `time`, `u1..ur`, `y1..ym` columns).
    #[arg(long)]
    data: PathBuf,
    /// Model order (number of states). Default: the even order at the largest drop of the
    /// Hankel singular values.
    #[arg(long)]
    order: Option<usize>,
    /// OKID observer order. Default: the minimum of the information criterion (BIC) of the
    /// one-step prediction residual, as `fdi baseline` chooses it.
    #[arg(long = "observer-order")]
    observer_order: Option<usize>,
    /// Hankel block rows and columns, ALPHA,BETA. Default: chosen from the data, as `fdi
    /// baseline` chooses it (several periods of the slowest mode).
    #[arg(long, value_name = "ALPHA,BETA")]
    hankel: Option<String>,
    /// Write the realization and modes as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// How the Markov parameters were obtained.
enum Source {
    Impulse,
    Okid {
        condition: f64,
        deficient: Option<(usize, usize)>,
    },
}

pub fn run(args: IdentifyArgs) -> Result<ExitCode> {
    let data = read_test(&args.data, &Columns::default(), 0)?;
    let path = args.data.clone();
    let mut config = PipelineConfig::default();
    config.identification.order = args.order;
    config.identification.observer_order = args.observer_order;
    if let Some(text) = &args.hankel {
        let (alpha, beta) = parse_pair(text).context("--hankel")?;
        config.identification.alpha = Some(alpha);
        config.identification.beta = Some(beta);
    }
    if is_impulse(&data) {
        config.identification.markov = MarkovMethod::Impulse;
    }
    // The same rules as a baseline: the sizes come from this one record.
    let pipeline = config.check()?;
    let sizes = pipeline
        .choose_sizes(&vec![data.clone()])
        .with_context(|| path.display().to_string())?;
    let prepared = sizes.decimated(&data);
    let record = Record::new(
        prepared.dt,
        prepared.inputs.as_ref(),
        prepared.outputs.as_ref(),
    )
    .with_context(|| path.display().to_string())?;
    let (markov, source) = markov_parameters(&pipeline, &sizes, &record)
        .with_context(|| path.display().to_string())?;
    let selection = pipeline
        .config()
        .reference_order(sizes.observer_order, record.n_outputs());
    let realization = sizes
        .hankel
        .era(selection)
        .check()?
        .realize(&markov)
        .with_context(|| format!("{}: ERA", path.display()))?;
    let modes = realization.modes()?;
    out!(
        "{}",
        report(
            &path,
            &data,
            &source,
            &sizes,
            args.order,
            &realization,
            &modes
        )
    );
    if let Some(path) = &args.json {
        let value = json!({
            "order": realization.order(),
            "dt": realization.dt,
            "observer_order": sizes.observer_order,
            "observer_scan": sizes.observer_scan,
            "hankel": sizes.hankel,
            "hankel_choice": sizes.hankel_choice,
            "modes": modes.iter().map(|m| json!({
                "frequency_hz": m.frequency_hz,
                "natural_frequency_hz": m.natural_frequency_hz,
                "damping_ratio": m.damping_ratio,
                "oscillatory": m.oscillatory,
                "stable": m.stable,
                "mpc": m.mpc,
                "emac": m.emac,
                "emac_output": m.emac_output,
                "emac_input": m.emac_input,
                "contribution": m.contribution,
                "eigenvalue": [m.eigenvalue.re, m.eigenvalue.im],
                "shape": m.shape.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "hankel_singular_values": realization.hankel_singular_values,
            "a": serde_mat::to_rows(&realization.a),
            "b": serde_mat::to_rows(&realization.b),
            "c": serde_mat::to_rows(&realization.c),
            "d": serde_mat::to_rows(&realization.d),
        });
        let text = serde_json::to_string_pretty(&value)?;
        write_atomic(path, text.as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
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

/// True when every input column is zero but for at most one pulse, and some input is pulsed:
/// then the record is an impulse test (and must pulse every input).
fn is_impulse(data: &TestRecord) -> bool {
    let counts: Vec<usize> = (0..data.inputs.ncols())
        .map(|j| data.inputs.col(j).iter().filter(|x| **x != 0.0).count())
        .collect();
    counts.iter().all(|&c| c <= 1) && counts.contains(&1)
}

fn markov_parameters(
    pipeline: &fdi_pipeline::Pipeline,
    sizes: &Sizes,
    record: &Record<'_>,
) -> Result<(MarkovParameters, Source)> {
    let count = sizes.markov_count();
    let Some(p) = sizes.observer_order else {
        let markov = MarkovParameters::from_impulse_records(std::slice::from_ref(record), count)?;
        return Ok((markov, Source::Impulse));
    };
    let estimate = pipeline.config().okid(Some(p), count)?.estimate(record)?;
    Ok((
        estimate.markov,
        Source::Okid {
            condition: estimate.condition,
            deficient: estimate.deficient_rank.map(|r| (r, estimate.unknowns)),
        },
    ))
}

fn report(
    path: &std::path::Path,
    data: &TestRecord,
    source: &Source,
    sizes: &Sizes,
    order: Option<usize>,
    realization: &Realization,
    modes: &[fdi_era::Mode],
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} samples, {} inputs, {} outputs, dt {} s",
        path.display(),
        data.inputs.nrows(),
        data.inputs.ncols(),
        data.outputs.ncols(),
        data.dt
    );
    match source {
        Source::Impulse => {
            let _ = writeln!(s, "Markov parameters: read from the impulse response");
        }
        Source::Okid {
            condition,
            deficient,
        } => {
            let _ = writeln!(
                s,
                "Markov parameters: OKID, {} (condition {condition:.1e})",
                sizes.describe_observer()
            );
            if let Some((rank, unknowns)) = deficient {
                let _ = writeln!(
                    s,
                    "warning: the regression has no unique solution (rank {rank} of {unknowns} \
                     unknowns: noise-free data, or more lags than the data support); the \
                     minimum-norm solution was used"
                );
            }
        }
    }
    if let Some(d) = sizes.describe_decimation(data.dt) {
        let _ = writeln!(s, "records {d}");
    }
    let _ = writeln!(s, "ERA: {}", sizes.describe_hankel(realization.dt));
    let _ = writeln!(
        s,
        "order {} ({})",
        realization.order(),
        if order.is_some() {
            "as requested"
        } else {
            "largest drop of the singular values"
        }
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "mode  frequency (Hz)  damping (%)    MPC   EMAC  contribution  notes"
    );
    for (i, m) in modes.iter().enumerate() {
        let mut notes = Vec::new();
        if !m.oscillatory {
            notes.push("real pole");
        }
        if !m.stable {
            notes.push("unstable");
        }
        if m.oscillatory && m.stable && !m.is_consistent(0.5, 0.5) {
            notes.push("low consistency");
        }
        let _ = writeln!(
            s,
            "{:>4}  {:>14.5}  {:>11.3}  {:>5.3}  {:>5}  {:>12.3e}  {}",
            i + 1,
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.mpc,
            m.emac.map_or("-".to_string(), |e| format!("{e:.3}")),
            m.contribution,
            notes.join(", ")
        );
    }
    let _ = writeln!(s);
    let sv = &realization.hankel_singular_values;
    let first = sv.first().copied().unwrap_or(1.0);
    let shown = sv.len().min(2 * realization.order() + 10);
    let _ = writeln!(
        s,
        "Hankel singular values / first ({} of {}; the order is marked |):",
        shown,
        sv.len()
    );
    let mut line = String::from(" ");
    for (i, v) in sv.iter().take(shown).enumerate() {
        if i == realization.order() {
            line.push_str(" |");
        }
        let _ = write!(line, " {:.2e}", v / first);
        if line.len() > 80 {
            let _ = writeln!(s, "{line}");
            line = String::from(" ");
        }
    }
    if !line.trim().is_empty() {
        let _ = writeln!(s, "{line}");
    }
    s
}
