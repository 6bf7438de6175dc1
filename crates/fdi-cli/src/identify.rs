//! `fdi identify`: the realization and modes of one test.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_data::{Columns, TestRecord, read_test};
use fdi_era::serde_mat;
use fdi_pipeline::{Identification, MarkovMethod, MarkovSource, Pipeline, PipelineConfig};
use serde_json::json;

use crate::output::{Inputs, check_parent, write_atomic};

/// Arguments of `fdi identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Test record (CSV with `time`, `u1..ur`, `y1..ym` columns).
    #[arg(long)]
    data: PathBuf,
    /// Model order (number of states). Default: as `fdi baseline` chooses it, the Hankel
    /// singular directions that stand 3 times above the record's noise (measured on 4 blocks of
    /// it); for an impulse record, the even order at the largest drop of the singular values.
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

pub fn run(args: IdentifyArgs) -> Result<ExitCode> {
    if let Some(out) = &args.json {
        check_parent(out)?;
        Inputs::default()
            .file(&args.data)
            .check(&[("--json", out)])?;
    }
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
    if data.is_impulse() {
        config.identification.markov = MarkovMethod::Impulse;
    }
    let id = Pipeline::new(config)?
        .identify(&data)
        .with_context(|| path.display().to_string())?;
    out!("{}", report(&path, &data, &id));
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&to_json(&id))?;
        write_atomic(path, text.as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
}

fn to_json(id: &Identification) -> serde_json::Value {
    let (realization, sizes) = (&id.realization, &id.sizes);
    json!({
        "order": realization.order(),
        "dt": realization.dt,
        "observer_order": sizes.observer_order,
        "observer_scan": sizes.observer_scan,
        "hankel": sizes.hankel,
        "hankel_choice": sizes.hankel_choice,
        "order_rule": id.order_rule,
        "modes": id.modes.iter().map(|m| json!({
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
    })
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

fn report(path: &std::path::Path, data: &TestRecord, id: &Identification) -> String {
    let (sizes, realization, modes) = (&id.sizes, &id.realization, &id.modes);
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
    match id.source {
        MarkovSource::Impulse => {
            let _ = writeln!(s, "Markov parameters: read from the impulse response");
        }
        MarkovSource::Okid {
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
    let _ = writeln!(s, "order {} ({})", realization.order(), id.order_rule);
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
