//! The JSON report of a diagnosis (its layout is documented in `docs/data-format.md`), and
//! the description of the data sets that the JSON and HTML reports share.

use fdi_outlier::ModeStatus;
use fdi_pipeline::{Baseline, Report};
use serde_json::json;

/// The version of the JSON report's layout ([`report_json`], `docs/report.schema.json`): it
/// changes whenever a key is renamed, moved or removed, or a value changes meaning. Reports
/// without `format_version` were written before it existed.
pub const REPORT_FORMAT_VERSION: u32 = 1;

/// The data sets a diagnosis compared, as the reports describe them.
#[derive(Debug, Clone, PartialEq)]
pub struct DataSet {
    /// The healthy data directory (for a stored baseline, the one it was built from).
    pub healthy: String,
    /// The stored baseline file the healthy side was read from, if it was.
    pub baseline: Option<String>,
    /// Healthy files the baseline was built from.
    pub healthy_files: usize,
    /// The current data directory.
    pub current: String,
    /// Current files read.
    pub current_files: usize,
}

impl DataSet {
    /// Label/value rows for the HTML report's data-set table.
    pub fn rows(&self, report: &Report, baseline: &Baseline) -> Vec<(String, String)> {
        let row = |k: &str, v: String| (k.to_string(), v);
        let mut rows = vec![row("healthy data", self.healthy.clone())];
        if let Some(file) = &self.baseline {
            rows.push(row("baseline file", file.clone()));
        }
        rows.extend([
            row("healthy files", self.healthy_files.to_string()),
            row("healthy realizations", baseline.tests.to_string()),
            row("current data", self.current.clone()),
            row("current files", self.current_files.to_string()),
            row("current realizations", report.conditions.len().to_string()),
            row(
                "inputs / outputs",
                format!("{} / {}", baseline.inputs, baseline.outputs),
            ),
            row("sample interval", format!("{} s", baseline.dt)),
            row(
                "model order",
                format!("{} ({})", baseline.order, baseline.order_rule),
            ),
        ]);
        rows
    }
}

/// The JSON report. Its keys come in the order `docs/data-format.md` documents (and
/// `docs/report.schema.json` lists), `format_version` first.
pub fn report_json(report: &Report, baseline: &Baseline, data: &DataSet) -> serde_json::Value {
    let d = &report.diagnosis;
    let k = &report.comparison.coefficients;
    let modes = &report.comparison.modes;
    let missing: Vec<serde_json::Value> = modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.status != ModeStatus::Included)
        .map(|(i, m)| {
            json!({
                "mode": i + 1,
                "healthy_frequency_hz": m.healthy_mean_hz,
                "status": m.status,
                "present_fraction": m.present_fraction,
                "variance_ratio": m.variance_ratio,
                "shift_over_scatter": m.shift_over_scatter,
                "excitation": m.excitation,
            })
        })
        .collect();
    let mut warnings = report.warnings.clone();
    warnings.extend(report.comparison.notes.iter().cloned());
    json!({
        "format_version": REPORT_FORMAT_VERSION,
        "diagnosis": {
            "class": d.class,
            "sensor": d.sensor.map(|s| s + 1),
            "actuator": d.actuator.map(|j| j + 1),
            "detail": d.detail,
            "trace": d.trace,
        },
        "coefficients": k.to_json(),
        "false_alarm": crate::alarm::false_alarm_json(report, baseline),
        "f_chg_median": k.f_chg_median,
        "evidence": evidence_json(&report.evidence),
        "rules": report.config.rules,
        "c_disrow_peak_row": k.c_disrow_peak_row.map(|r| r + 1),
        "n_cc_healthy": k.n_cc_healthy,
        "c_disrow": report.comparison.c_disrow,
        "frequencies_hz": {
            "healthy": modes.iter().map(|m| m.healthy_mean_hz).collect::<Vec<_>>(),
            "current": modes.iter().map(|m| m.current_mean_hz).collect::<Vec<_>>(),
        },
        "missing_modes": missing,
        "order": baseline.order,
        "settings": {
            "healthy": data.healthy,
            "baseline": data.baseline,
            "healthy_files": data.healthy_files,
            "healthy_realizations": baseline.tests,
            "current": data.current,
            "current_files": data.current_files,
            "current_realizations": report.conditions.len(),
            "inputs": baseline.inputs,
            "outputs": baseline.outputs,
            "dt": baseline.dt,
            "order_rule": baseline.order_rule,
            "pipeline": report.config,
        },
        "warnings": warnings,
    })
}

/// The JSON report as text, as `fdi diagnose --json` writes it (pretty-printed, two spaces).
pub fn report_json_text(report: &Report, baseline: &Baseline, data: &DataSet) -> String {
    // The alternate form of a `Value` is serde_json's pretty printer, which cannot fail.
    format!("{:#}", report_json(report, baseline, data))
}

/// The coordinate-free evidence the improved rules read: every output's and input's gain
/// against healthy and its deviation in units of the healthy scatter (in channel order, so
/// entry k is sensor or actuator k + 1), every output's zero deviation, and the misfit of the
/// mean Markov parameters.
fn evidence_json(e: &fdi_expert::Evidence) -> serde_json::Value {
    json!({
        "output_gains": e.output_gains,
        "input_gains": e.input_gains,
        "output_deviations": e.output_deviations,
        "input_deviations": e.input_deviations,
        "output_offsets": e.output_offsets,
        "misfit_chg": e.misfit_chg,
        // What the rules were told about modes left out, so that `fdi classify` on this
        // report traces the same way.
        "notes": e.notes,
    })
}
