//! SVG figures of the discordance patterns (placeholder until plotting lands in this task).
use std::path::Path;

use anyhow::Result;
use fdi_pipeline::study::StudyResult;

pub fn write_all(_result: &StudyResult, _dir: &Path) -> Result<()> {
    anyhow::bail!("--figures is not available yet")
}
