//! `fdi modal`: the natural frequencies and damping of a model file.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use fdi_structure::Model;

/// Arguments of `fdi modal`.
#[derive(Debug, Args)]
pub struct ModalArgs {
    /// Model file (TOML).
    #[arg(long)]
    model: PathBuf,
}

pub fn run(args: ModalArgs) -> Result<ExitCode> {
    let model = Model::from_file(&args.model)?;
    let modal = model.modal()?;
    outln!(
        "{}: {} degrees of freedom ({} states), {} actuators, {} sensors",
        model.name(),
        model.n_dof(),
        2 * model.n_dof(),
        model.actuators().len(),
        model.sensors().len()
    );
    outln!("mode  natural (Hz)   damped (Hz)  damping (%)");
    for i in 0..model.n_dof() {
        outln!(
            "{:>4}  {:>12.5}  {:>12.5}  {:>11.3}",
            i + 1,
            modal.natural_frequencies_hz[i],
            modal.damped_frequencies_hz[i],
            100.0 * modal.damping_ratios[i]
        );
    }
    Ok(ExitCode::SUCCESS)
}
