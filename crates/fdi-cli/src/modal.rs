//! `fdi modal`: the natural frequencies and damping of a model file.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_structure::Fault;

/// Arguments of `fdi modal`.
#[derive(Debug, Args)]
pub struct ModalArgs {
    /// Model file (TOML); - reads standard input.
    #[arg(long, value_name = "FILE.toml")]
    model: PathBuf,
    /// A structural change to apply first (repeatable), in `fdi simulate` syntax: the
    /// frequencies of the damaged structure, and how far each mode moved.
    #[arg(long = "fault", value_name = "SPEC")]
    faults: Vec<String>,
}

pub fn run(args: ModalArgs) -> Result<ExitCode> {
    let healthy = crate::settings::model(&args.model)?;
    let mut changes = Vec::new();
    for spec in &args.faults {
        match spec
            .parse::<Fault>()
            .with_context(|| format!("--fault {spec}"))?
        {
            Fault::Structural(c) => changes.push(c),
            _ => bail!("--fault {spec}: only structural changes have frequencies of their own"),
        }
    }
    let model = healthy.with_changes(&changes)?;
    let modal = model.modal()?;
    let before = healthy.modal()?;
    outln!(
        "{}: {} ({}), {}, {}",
        model.name(),
        fdi_report::count_as(model.n_dof(), "degree of freedom", "degrees of freedom"),
        fdi_report::count(2 * model.n_dof(), "state"),
        fdi_report::count(model.actuators().len(), "actuator"),
        fdi_report::count(model.sensors().len(), "sensor")
    );
    let shifted = !changes.is_empty();
    outln!(
        "mode  natural (Hz)   damped (Hz)  damping (%){}",
        if shifted { "   change (%)" } else { "" }
    );
    for i in 0..model.n_dof() {
        let change = if shifted {
            let (a, b) = (
                before.natural_frequencies_hz[i],
                modal.natural_frequencies_hz[i],
            );
            format!("  {:>11.4}", 100.0 * (b - a) / a)
        } else {
            String::new()
        };
        outln!(
            "{:>4}  {:>12.5}  {:>12.5}  {:>11.3}{change}",
            i + 1,
            modal.natural_frequencies_hz[i],
            modal.damped_frequencies_hz[i],
            100.0 * modal.damping_ratios[i]
        );
    }
    Ok(ExitCode::SUCCESS)
}
