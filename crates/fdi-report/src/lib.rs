//! Figures and reports of `fdi` diagnoses: the last, presentational stage.
//!
//! [`discordance_figure`] draws the discordance patterns of the paper's Figs. 2-5: one panel
//! each for the rows of A, the columns of B, the rows of C and the modal frequencies, discordance
//! on a log scale against trial number (healthy trials first, then current ones, the boundary
//! marked), one series per row, column or mode, and the level at which a set's mean would trip
//! its threshold. [`hankel_figure`] and [`frequency_figure`] show the Hankel singular values and
//! the identified frequencies (mean and standard deviation per mode), healthy against current.
//! [`stabilisation_figure`] draws a stabilisation diagram: the poles of every order against
//! frequency, marked by the criteria they meet against the order below.
//!
//! [`render_html`] assembles one self-contained HTML file (inline CSS and SVG, no scripts, no
//! external assets) with the diagnosis, the coefficients against their thresholds, the rule
//! trace, per-sensor and per-mode tables, the figures, and the data set and settings.
//!
//! Everything is SVG text made with plotters' SVG backend, which needs no system fonts (text is
//! left to the viewer), so figures can be written to files or inlined into HTML.
//!
//! # Example
//!
//! ```
//! use fdi_outlier::Discordances;
//!
//! let healthy = Discordances { a: vec![vec![1.0, 2.0]], b: vec![vec![1.0, 1.5]], c: vec![vec![0.5, 1.0]], f: vec![vec![Some(1.0), None]] };
//! let current = Discordances { a: vec![vec![30.0, 40.0]], ..healthy.clone() };
//! let svg = fdi_report::discordance_figure("example", &healthy, &current, Some([10.0; 3]))?;
//! assert!(svg.starts_with("<svg") && svg.contains("rows of A") && svg.contains("limit (10 x"));
//! # Ok::<(), fdi_report::ReportError>(())
//! ```

mod alarm;
mod detectability;
mod figures;
mod frequency_plot;
mod html;
mod identify;
mod json;
mod layout;
mod plots;
mod stabilisation_plot;
mod text;

pub use alarm::describe_calibration;
pub use detectability::{pod_figure, roc_figure, roc_points};
pub use figures::{
    FIGURE_FILES, Figure, IDENTIFICATION_FIGURE_FILES, figures, identification_figures,
};
pub use frequency_plot::frequency_figure;
pub use html::{HtmlReport, escape, render_html};
pub use identify::{identification_json, render_identification};
pub use json::{DataSet, REPORT_FORMAT_VERSION, report_json, report_json_text};
pub use layout::{COLUMNS, Width, count, count_as, limit};
pub use plots::{discordance_figure, hankel_figure};
pub use stabilisation_plot::stabilisation_figure;
pub use text::{render_baseline, render_text};

/// The settings of a diagnosis as the TOML a user could give back with `--config` (the Debug
/// form if a setting has no TOML form).
pub fn settings_toml(config: &fdi_pipeline::PipelineConfig) -> String {
    toml::to_string_pretty(config).unwrap_or_else(|_| format!("{config:#?}"))
}

/// The title of the HTML report of a diagnosis.
pub const DIAGNOSIS_TITLE: &str = "fdi diagnosis";

/// The self-contained HTML report of a diagnosis, as `fdi diagnose --report` writes it, with
/// the `figures` of [`figures`] (drawn by the caller, who may write them as SVG files too).
pub fn diagnosis_html(
    report: &fdi_pipeline::Report,
    baseline: &fdi_pipeline::Baseline,
    data: &DataSet,
    figures: Vec<Figure>,
) -> String {
    render_html(&HtmlReport {
        title: DIAGNOSIS_TITLE,
        report,
        baseline,
        data,
        figures,
    })
}

/// What can go wrong while drawing.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The plotting library failed.
    #[error("cannot draw {figure}: {message}")]
    Plot {
        /// Which figure.
        figure: String,
        /// What plotters reported.
        message: String,
    },
}

/// Result alias of this crate.
pub type Result<T, E = ReportError> = std::result::Result<T, E>;
