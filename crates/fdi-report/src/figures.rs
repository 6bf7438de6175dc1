//! The figures of a diagnosis, as files and as the HTML report shows them.

use fdi_pipeline::Report;

use crate::{Result, discordance_figure, frequency_figure, hankel_figure};

/// One figure of a diagnosis.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The file it is written to in a plots directory.
    pub file: &'static str,
    /// What it shows.
    pub caption: &'static str,
    /// The SVG text.
    pub svg: String,
}

/// The files [`figures`] writes into a plots directory, in its order.
pub const FIGURE_FILES: [&str; 3] = [
    "discordances.svg",
    "hankel-singular-values.svg",
    "frequencies.svg",
];

/// The figures of a report: the discordance patterns, the Hankel singular values and the
/// frequencies.
pub fn figures(report: &Report) -> Result<Vec<Figure>> {
    Ok(vec![
        Figure {
            file: FIGURE_FILES[0],
            caption: "Discordances of the healthy realizations, then of the current ones (log scale)",
            svg: discordance_figure(
                "discordance patterns",
                &report.healthy,
                &report.comparison.current,
                {
                    let t = &report.config.thresholds;
                    Some([t.a_dis_chg, t.b_dis_chg, t.c_dis_chg])
                },
            )?,
        },
        Figure {
            file: FIGURE_FILES[1],
            caption: "Hankel singular values of the reference realization",
            svg: hankel_figure(&report.hankel_singular_values, report.order)?,
        },
        Figure {
            file: FIGURE_FILES[2],
            caption: "Identified frequency of each reference mode, healthy against current (mean and one standard deviation), and the current shift",
            svg: frequency_figure(&report.healthy_frequencies, &report.current_frequencies)?,
        },
    ])
}
