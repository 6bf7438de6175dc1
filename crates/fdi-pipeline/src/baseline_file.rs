//! A baseline as stored on disk (`fdi baseline --json`, `fdi.Baseline.save` in Python): the
//! pipeline's [`Baseline`] and where its healthy data came from, parsed and checked here for
//! every program that reads one.

use std::path::Path;

use fdi_data::ReadOptions;
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result};
use crate::{Baseline, RecordSource};

/// A baseline file: the baseline and the healthy data it was built from.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineFile {
    /// Program that wrote it (`fdi 0.1.0`).
    pub created_by: String,
    /// Healthy data directory (or what stood for one: arrays given in memory).
    pub healthy_directory: String,
    /// Healthy files (or tests), in test order.
    pub healthy_files: Vec<String>,
    /// How the files were read (`columns` in files written before other formats were read,
    /// which held the channels alone).
    #[serde(alias = "columns")]
    pub reading: ReadOptions,
    /// The baseline itself.
    pub baseline: Baseline,
}

impl BaselineFile {
    /// The file of a baseline built from the tests of `source` (named as `source` names them)
    /// read from `directory` as `reading` says, written by `created_by` (`fdi 0.1.0`).
    pub fn new(
        created_by: &str,
        directory: &str,
        source: &dyn RecordSource,
        reading: &ReadOptions,
        baseline: Baseline,
    ) -> Self {
        Self {
            created_by: created_by.to_string(),
            healthy_directory: directory.to_string(),
            healthy_files: (0..source.len()).map(|k| source.name(k)).collect(),
            reading: reading.clone(),
            baseline,
        }
    }

    /// Parses the text of a baseline file and checks the baseline against itself; errors name
    /// the file as `name`.
    pub fn from_json(text: &str, name: &str) -> Result<Self> {
        let file: Self =
            serde_json::from_str(text).map_err(|e| PipelineError::NotABaselineFile {
                name: name.to_string(),
                reason: e.to_string(),
            })?;
        file.baseline.check().map_err(|e| PipelineError::Within {
            context: name.to_string(),
            error: Box::new(e),
        })?;
        Ok(file)
    }

    /// Reads and checks the baseline file `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| PipelineError::CannotRead {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_json(&text, &path.display().to_string())
    }

    /// The text of the file (compact JSON, every number as it round-trips).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| PipelineError::CannotSerialize {
            what: "the baseline",
            reason: e.to_string(),
        })
    }
}
