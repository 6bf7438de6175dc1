//! The figures of a diagnosis and of one identification, as files and as the HTML report shows
//! them.

use fdi_pipeline::{Identification, Report};

use crate::{Result, discordance_figure, frequency_figure, hankel_figure, stabilisation_figure};

/// One figure of a diagnosis.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The file it is written to in a plots directory.
    pub file: &'static str,
    /// What it shows.
    pub caption: &'static str,
    /// The SVG text.
    pub svg: String,
    /// Shown in the report's appendix rather than with the diagnosis's figures.
    pub appendix: bool,
}

/// The files [`figures`] may write into a plots directory, in its order (the last only for a
/// baseline that kept its stabilisation diagram).
pub const FIGURE_FILES: [&str; 4] = [
    "discordances.svg",
    "hankel-singular-values.svg",
    "frequencies.svg",
    STABILISATION_FILE,
];

/// The files [`identification_figures`] writes into a plots directory, in its order.
pub const IDENTIFICATION_FIGURE_FILES: [&str; 2] = [HANKEL_FILE, STABILISATION_FILE];

const HANKEL_FILE: &str = "hankel-singular-values.svg";
const STABILISATION_FILE: &str = "stabilisation.svg";
const HANKEL_CAPTION: &str = "Hankel singular values of the reference realization";
const STABILISATION_CAPTION: &str = "Stabilisation diagram of the reference's Markov parameters: the poles of each model order, marked by the criteria they meet against the order below";

/// The figures of a report: the discordance patterns, the Hankel singular values, the
/// frequencies and, in the appendix, the baseline's stabilisation diagram if it kept one.
pub fn figures(report: &Report) -> Result<Vec<Figure>> {
    let mut figures = vec![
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
            appendix: false,
        },
        Figure {
            file: HANKEL_FILE,
            caption: HANKEL_CAPTION,
            svg: hankel_figure(&report.hankel_singular_values, report.order, "reference")?,
            appendix: false,
        },
        Figure {
            file: FIGURE_FILES[2],
            caption: "Identified frequency of each reference mode, healthy against current (mean and one standard deviation), and the current shift",
            svg: frequency_figure(&report.healthy_frequencies, &report.current_frequencies)?,
            appendix: false,
        },
    ];
    if let Some(diagram) = &report.stabilisation {
        figures.push(Figure {
            file: STABILISATION_FILE,
            caption: STABILISATION_CAPTION,
            svg: stabilisation_figure(diagram)?,
            appendix: true,
        });
    }
    Ok(figures)
}

/// The figures of one identification (`fdi identify --plots`): its Hankel singular values and
/// its stabilisation diagram.
pub fn identification_figures(id: &Identification) -> Result<Vec<Figure>> {
    let order = id.realization.order();
    Ok(vec![
        Figure {
            file: HANKEL_FILE,
            caption: "Hankel singular values of the record",
            svg: hankel_figure(&id.realization.hankel_singular_values, order, "record")?,
            appendix: false,
        },
        Figure {
            file: STABILISATION_FILE,
            caption: "Stabilisation diagram of the record",
            svg: stabilisation_figure(&id.stabilisation)?,
            appendix: false,
        },
    ])
}
