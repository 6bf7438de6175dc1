//! The terminal report of a diagnosis, and the summary `fdi baseline` prints.

use std::fmt::Write as _;

use fdi_expert::{RuleTest, RuleTests};
use fdi_pipeline::{Baseline, Report};

use crate::layout::{Width, count, limit};

/// The rule tests a report shows: every test the rules read, the n_cc test only in a
/// single-input system (the only one where the rules read it).
pub(crate) fn shown_tests(report: &Report) -> Vec<RuleTest> {
    let k = &report.comparison.coefficients;
    let t = &report.config.thresholds;
    let tests = RuleTests::new(k, &report.evidence, t, report.config.rules);
    let single_input = report.evidence.inputs == 1;
    tests
        .all()
        .into_iter()
        .filter(|test| single_input || !std::ptr::eq(*test, &tests.n_cc))
        .cloned()
        .collect()
}

/// "> 1e1" or "< 1e-2": the side on which a test fires and its limit.
pub(crate) fn rule_text(test: &RuleTest) -> String {
    format!(
        "{} {}",
        if test.above { ">" } else { "<" },
        limit(test.limit)
    )
}

/// The terminal report: the verdict first, then the coefficients, the trace and the modes.
/// `Width::Narrow` keeps every line within [`crate::COLUMNS`].
pub fn render_text(report: &Report, baseline: &Baseline, width: Width) -> String {
    let mut s = String::new();
    let d = &report.diagnosis;
    let _ = writeln!(s, "diagnosis: {d}");
    s.push_str(&width.paragraph(&crate::alarm::rate_line(report), "  "));
    s.push_str(&width.paragraph(&crate::alarm::thresholds_line(report, baseline), "  "));
    let _ = writeln!(s);
    write_coefficients(&mut s, report, width);
    let _ = writeln!(s);
    let _ = writeln!(s, "rule trace:");
    for line in &d.trace {
        let _ = writeln!(s, "{}", width.wrap("  - ", line, "    "));
    }
    let _ = writeln!(s);
    write_modes(&mut s, report);
    let _ = writeln!(s);
    let order = format!(
        "order {} ({}); {} healthy and {} current realizations",
        baseline.order,
        baseline.order_rule,
        baseline.tests,
        report.conditions.len()
    );
    s.push_str(&width.paragraph(&order, "  "));
    write_sizes(&mut s, baseline, width);
    let _ = writeln!(s, "rules: {}", report.config.rules);
    for w in &report.warnings {
        let _ = writeln!(s, "{}", width.wrap("warning: ", w, "  "));
    }
    s
}

/// Each rule test with its value and limit. Wide: the rule and its use on one line, the hit
/// marked at the end; narrow: a column says which tests fired.
fn write_coefficients(s: &mut String, report: &Report, width: Width) {
    let tests = shown_tests(report);
    match width {
        Width::Wide => {
            let _ = writeln!(s, "coefficient              value     rule");
            for test in &tests {
                let _ = writeln!(
                    s,
                    "{:<20} {:>10.3e}     {} {}{}",
                    test.name,
                    test.value,
                    rule_text(test),
                    test.role,
                    if test.exceeded { "   <- exceeded" } else { "" }
                );
            }
        }
        Width::Narrow => {
            let _ = writeln!(
                s,
                "{:<19} {:>9}  {:<9} {:<8}  used for",
                "coefficient", "value", "rule", "exceeded"
            );
            let indent = " ".repeat(19 + 1 + 9 + 2 + 9 + 1 + 8 + 2);
            for test in &tests {
                let columns = format!(
                    "{:<19} {:>9.3e}  {:<9} {:<8}  ",
                    test.name,
                    test.value,
                    rule_text(test),
                    if test.exceeded { "yes" } else { "" }
                );
                let _ = writeln!(s, "{}", width.wrap(&columns, test.role, &indent));
            }
        }
    }
}

/// The identified frequencies of every reference mode, healthy against current.
fn write_modes(s: &mut String, report: &Report) {
    let _ = writeln!(s, "identified frequencies (Hz), healthy against current:");
    let _ = writeln!(
        s,
        "mode      healthy mean ± sd           current mean ± sd   found  status"
    );
    for (i, m) in report.comparison.modes.iter().enumerate() {
        let current = match (m.current_mean_hz, m.current_std_hz) {
            (Some(c), Some(sd)) => format!("{c:>10.5} ± {sd:.2e}"),
            (Some(c), None) => format!("{c:>10.5}"),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            s,
            "{:>4}  {:>10.5} ± {:.2e}  {current:>24}  {:>4.0} %  {}",
            i + 1,
            m.healthy_mean_hz,
            m.healthy_std_hz,
            100.0 * m.present_fraction,
            m.status.label()
        );
    }
}

/// How the records were decimated, and the observer order and Hankel size used.
fn write_sizes(s: &mut String, baseline: &Baseline, width: Width) {
    if let Some(d) = baseline.sizes.describe_decimation(baseline.dt) {
        s.push_str(&width.paragraph(&format!("records {d}"), "  "));
    }
    s.push_str(&width.paragraph(&baseline.sizes.describe_observer(), "  "));
    let hankel = baseline.sizes.describe_hankel(baseline.reference.dt);
    s.push_str(&width.paragraph(&hankel, "  "));
}

/// What `fdi baseline` prints of a baseline built from `files` healthy files in `directory`:
/// its sizes, order and reference frequencies, the false-alarm estimate and its warnings.
pub fn render_baseline(baseline: &Baseline, files: usize, directory: &str, width: Width) -> String {
    let b = baseline;
    let mut s = String::new();
    let head = format!(
        "baseline of {} from {} in {directory}: {}, {}, dt {} s",
        count(b.tests, "healthy realization"),
        count(files, "file"),
        count(b.inputs, "input"),
        count(b.outputs, "output"),
        b.dt
    );
    s.push_str(&width.paragraph(&head, "  "));
    write_sizes(&mut s, b, width);
    s.push_str(&width.paragraph(&format!("order {} ({})", b.order, b.order_rule), "  "));
    let freqs: Vec<String> = b
        .reference_frequencies_hz
        .iter()
        .map(|f| format!("{f:.4}"))
        .collect();
    let freqs = format!("reference frequencies (Hz): {}", freqs.join(", "));
    s.push_str(&width.paragraph(&freqs, "  "));
    for line in crate::alarm::describe_calibration(b) {
        s.push_str(&width.paragraph(&line, "  "));
    }
    for w in &b.warnings {
        let _ = writeln!(s, "{}", width.wrap("warning: ", w, "  "));
    }
    s
}
