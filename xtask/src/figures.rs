//! SVG figures of a study's discordance patterns, like the paper's Figs. 2-5.

use std::path::Path;

use anyhow::{Context, Result};
use fdi_pipeline::study::StudyResult;

/// Writes `<system>-<case>.svg` for every scenario into `dir`.
pub fn write_all(result: &StudyResult, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for case in &result.cases {
        let title = format!(
            "{}-input system, {}: discordances (trials 1-{} healthy, then current)",
            if case.inputs == 1 { "single" } else { "multi" },
            case.case.replace('_', " "),
            case.report.healthy.len()
        );
        let svg = fdi_report::discordance_figure(
            &title,
            &case.report.healthy,
            &case.report.comparison.current,
            {
                let t = &case.report.config.thresholds;
                Some([t.a_dis_chg, t.b_dis_chg, t.c_dis_chg])
            },
        )?;
        let path = dir.join(format!("{}-{}.svg", case.system, case.case));
        std::fs::write(&path, svg).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}
