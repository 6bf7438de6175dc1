//! The false-alarm rate of a diagnosis' thresholds and where the thresholds came from, in the
//! words every report uses.

use fdi_expert::Thresholds;
use fdi_pipeline::{Baseline, Report, ThresholdSource};
use serde_json::json;

use crate::layout::{limit, percent};

/// "1 realization", "5 realizations".
fn realizations(k: usize) -> String {
    crate::layout::count(k, "realization")
}

/// "false-alarm rate 2.0 % (95 % interval 0.8-4.9 %) over 200 resampled healthy sets of 10
/// realizations against 10; level 5.0 %".
pub(crate) fn rate_line(report: &Report) -> String {
    let f = &report.false_alarm;
    match (f.rate, f.interval, f.pseudo_current, f.pseudo_healthy) {
        (Some(rate), Some([low, high]), Some(k), Some(n)) => format!(
            "false-alarm rate {} (95 % interval {}-{}) over {} resampled healthy sets of {} \
             against {n}; level {}",
            percent(rate),
            percent(low),
            percent(high),
            f.draws,
            realizations(k),
            percent(f.level)
        ),
        _ => format!(
            "false-alarm rate unknown (too few healthy realizations to resample); level {}",
            percent(f.level)
        ),
    }
}

/// "thresholds calibrated to a false-alarm rate of 5.0 %: f_chg 3.21e0 (paper 1e1), ..." or
/// "thresholds as configured".
pub(crate) fn thresholds_line(report: &Report, baseline: &Baseline) -> String {
    let c = &baseline.calibration;
    match (report.false_alarm.thresholds, &c.calibrated) {
        (ThresholdSource::Calibrated, Some(cal)) => {
            format!(
                "thresholds calibrated to a false-alarm rate of {} on the baseline's healthy \
                 sets of {}: {}",
                percent(c.requested.unwrap_or(report.false_alarm.level)),
                cal.current,
                calibrated_limits(cal)
            )
        }
        _ if report.config.thresholds == Thresholds::default() => {
            "thresholds: the paper's Table 3".to_string()
        }
        _ => "thresholds: as configured".to_string(),
    }
}

/// "f_chg 3.21e0 (paper 1e1), gain_deviation 4.05e0 (paper 1e1)", in the form the tables of
/// every report give limits.
fn calibrated_limits(cal: &fdi_pipeline::Calibrated) -> String {
    let paper = Thresholds::default();
    let each: Vec<String> = cal
        .keys
        .iter()
        .map(|k| {
            format!(
                "{k} {} (paper {})",
                limit(cal.thresholds.get(k).unwrap_or(f64::NAN)),
                limit(paper.get(k).unwrap_or(f64::NAN))
            )
        })
        .collect();
    each.join(", ")
}

/// The JSON form.
pub(crate) fn false_alarm_json(report: &Report, baseline: &Baseline) -> serde_json::Value {
    let f = &report.false_alarm;
    let c = &baseline.calibration;
    let paper = Thresholds::default();
    let calibrated = c.calibrated.as_ref().map(|cal| {
        let keys: serde_json::Map<String, serde_json::Value> = cal
            .keys
            .iter()
            .map(|k| {
                (
                    k.clone(),
                    json!({"calibrated": cal.thresholds.get(k), "paper": paper.get(k)}),
                )
            })
            .collect();
        json!({
            "requested_rate": c.requested,
            "pseudo_current": cal.current,
            "draws": cal.draws,
            "rate_on_draws": cal.rate,
            "thresholds": keys,
        })
    });
    json!({
        "rate": f.rate,
        "interval": f.interval,
        "level": f.level,
        "too_high": f.too_high,
        "pseudo_current": f.pseudo_current,
        "pseudo_healthy": f.pseudo_healthy,
        "draws": f.draws,
        "thresholds": f.thresholds,
        "calibration": calibrated,
        "not_calibrated": c.not_calibrated,
    })
}

/// What `fdi baseline` prints of the false-alarm estimate: the rate of the configured
/// thresholds on the largest resampled sets, and the calibration if one was asked.
pub fn describe_calibration(baseline: &Baseline) -> Vec<String> {
    let c = &baseline.calibration;
    let config = &baseline.config;
    let Some(sample) = c.samples.last() else {
        return vec![format!(
            "false-alarm rate unknown: {} healthy realizations are too few to resample (at \
             least 4)",
            baseline.tests
        )];
    };
    let rate = sample.rate(config.rules, &config.thresholds);
    let mut lines = vec![format!(
        "false-alarm rate of the configured thresholds {} over {} resampled healthy sets of {} \
         against {}",
        percent(rate),
        sample.draws.len(),
        realizations(sample.current),
        sample.healthy
    )];
    if let Some(cal) = &c.calibrated {
        lines.push(format!(
            "thresholds calibrated to {} ({} on the draws): {}",
            percent(c.requested.unwrap_or(0.0)),
            percent(cal.rate),
            calibrated_limits(cal)
        ));
    }
    lines
}
