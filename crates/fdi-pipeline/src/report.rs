//! The outcome of a diagnosis.

use fdi_expert::{Diagnosis, Evidence};
use fdi_outlier::{Comparison, Discordances};
use serde::{Deserialize, Serialize};

/// The outcome of a diagnosis, with everything a report or plot needs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    /// The verdict.
    pub diagnosis: Diagnosis,
    /// How often the thresholds applied alarm on healthy data sets of this size, from the
    /// baseline's resampled healthy realizations.
    pub false_alarm: crate::FalseAlarm,
    /// The settings that produced it: the rules that reached it, the thresholds they applied,
    /// and how the tests were identified.
    pub config: crate::PipelineConfig,
    /// Coefficients, per-row and per-mode details and the current discordances.
    pub comparison: Comparison,
    /// Healthy discordances (from the baseline).
    pub healthy: Discordances,
    /// Current frequencies per reference mode per test (Hz).
    pub current_frequencies: Vec<Vec<Option<f64>>>,
    /// Healthy frequencies per reference mode per test (Hz).
    pub healthy_frequencies: Vec<Vec<Option<f64>>>,
    /// Reference frequencies (Hz).
    pub reference_frequencies_hz: Vec<f64>,
    /// Condition number of each current alignment.
    pub conditions: Vec<f64>,
    /// What the expert system was told besides the coefficients.
    pub evidence: Evidence,
    /// The gain fit behind the evidence: gains, deviations and the misfit with its noise.
    pub gains: crate::gains::GainComparison,
    /// Things the user should know (fallbacks taken, ill-conditioned alignments, ...).
    pub warnings: Vec<String>,
    /// Model order.
    pub order: usize,
    /// Reference Hankel singular values.
    pub hankel_singular_values: Vec<f64>,
    /// The baseline's stabilisation diagram of the reference, if it kept one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stabilisation: Option<fdi_era::StabilisationDiagram>,
}

impl Report {
    /// The first number of the report that is NaN or infinite, by name; `None` when every
    /// number is finite (the pipeline never returns a report for which this is `Some`).
    pub fn first_non_finite(&self) -> Option<String> {
        fn scan<'a>(name: &str, values: impl IntoIterator<Item = &'a f64>) -> Option<String> {
            values
                .into_iter()
                .position(|v| !v.is_finite())
                .map(|i| format!("{name} [{}]", i + 1))
        }
        fn scan_opt<'a>(
            name: &str,
            values: impl IntoIterator<Item = &'a Option<f64>>,
        ) -> Option<String> {
            scan(name, values.into_iter().flatten())
        }
        let c = &self.comparison.coefficients;
        let named = c
            .named()
            .map(|(k, v)| (k.symbol(), v))
            .into_iter()
            .chain([("healthy n_cc", c.n_cc_healthy.unwrap_or(0.0))]);
        if let Some((name, _)) = named.into_iter().find(|(_, v)| !v.is_finite()) {
            return Some(name.to_string());
        }
        let discordances = |which: &str, d: &Discordances| {
            scan(&format!("{which} A discordances"), d.a.iter().flatten())
                .or_else(|| scan(&format!("{which} B discordances"), d.b.iter().flatten()))
                .or_else(|| scan(&format!("{which} C discordances"), d.c.iter().flatten()))
                .or_else(|| scan_opt(&format!("{which} mode discordances"), d.f.iter().flatten()))
        };
        let modes = self.comparison.modes.iter().flat_map(|m| {
            [
                Some(m.healthy_mean_hz),
                Some(m.healthy_std_hz),
                m.current_mean_hz,
                m.current_std_hz,
                Some(m.present_fraction),
                m.variance_ratio,
                m.discordance_ratio,
            ]
        });
        let modes: Vec<Option<f64>> = modes.collect();
        scan("C_disrow", &self.comparison.c_disrow)
            .or_else(|| scan_opt("mode comparison", &modes))
            .or_else(|| discordances("current", &self.comparison.current))
            .or_else(|| discordances("healthy", &self.healthy))
            .or_else(|| {
                scan_opt(
                    "current frequencies",
                    self.current_frequencies.iter().flatten(),
                )
            })
            .or_else(|| {
                scan_opt(
                    "healthy frequencies",
                    self.healthy_frequencies.iter().flatten(),
                )
            })
            .or_else(|| scan("reference frequencies", &self.reference_frequencies_hz))
            .or_else(|| scan("alignment conditions", &self.conditions))
            .or_else(|| scan("output gains", &self.evidence.output_gains))
            .or_else(|| scan("input gains", &self.evidence.input_gains))
            .or_else(|| scan("output deviations", &self.evidence.output_deviations))
            .or_else(|| scan("input deviations", &self.evidence.input_deviations))
            .or_else(|| scan("output zero deviations", &self.evidence.output_offsets))
            .or_else(|| scan_opt("misfit", &[self.evidence.misfit_chg]))
            .or_else(|| scan("Hankel singular values", &self.hankel_singular_values))
    }
}
