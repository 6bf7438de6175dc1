//! Settings files (a model, pipeline settings, thresholds) read from their file or, for `-`,
//! from standard input, whose errors then name it.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use fdi_expert::{ExpertError, Thresholds};
use fdi_pipeline::{PipelineConfig, PipelineError};
use fdi_structure::{Model, StructureError};

use crate::output::{is_std, read_text};

/// What an error says a setting read from standard input came from.
const STDIN: &str = "standard input";

/// A structural model (TOML).
pub fn model(path: &Path) -> Result<Model> {
    if !is_std(path) {
        return Ok(Model::from_file(path)?);
    }
    Model::from_toml_str(&read_text(path)?).map_err(|e| match e {
        StructureError::Parse { error, .. } => StructureError::Parse {
            path: PathBuf::from(STDIN),
            error,
        }
        .into(),
        other => other.into(),
    })
}

/// Pipeline settings (TOML).
pub fn pipeline(path: &Path) -> Result<PipelineConfig> {
    if !is_std(path) {
        return Ok(PipelineConfig::from_file(path)?);
    }
    PipelineConfig::from_toml_str(&read_text(path)?).map_err(|e| match e {
        PipelineError::Toml { error, .. } => PipelineError::Toml {
            path: Some(PathBuf::from(STDIN)),
            error,
        }
        .into(),
        other => other.into(),
    })
}

/// Decision thresholds (TOML).
pub fn thresholds(path: &Path) -> Result<Thresholds> {
    if !is_std(path) {
        return Ok(Thresholds::from_file(path)?);
    }
    Thresholds::from_toml_str(&read_text(path)?).map_err(|e| {
        ExpertError::InFile {
            path: PathBuf::from(STDIN),
            error: Box::new(e),
        }
        .into()
    })
}

/// Fails when more than one of the inputs (each named by its option) is `-`: standard input
/// can be read once.
pub fn one_stdin(inputs: &[(&str, Option<&Path>)]) -> Result<()> {
    let named: Vec<&str> = inputs
        .iter()
        .filter(|(_, p)| p.is_some_and(is_std))
        .map(|(option, _)| *option)
        .collect();
    if let [first, second, ..] = named[..] {
        bail!("{first} and {second} both read standard input (-); give at most one input as -");
    }
    Ok(())
}
