//! The terminal report of a diagnosis.

use std::fmt::Write as _;

use fdi_expert::RuleTests;
use fdi_pipeline::{Baseline, Report};

/// The terminal report: the verdict first, then the coefficients, the trace and the modes.
pub fn render_text(report: &Report, baseline: &Baseline) -> String {
    let t = &report.config.thresholds;
    let mut s = String::new();
    let d = &report.diagnosis;
    let _ = writeln!(s, "diagnosis: {d}");
    let _ = writeln!(s, "{}", crate::alarm::rate_line(report));
    let _ = writeln!(s, "{}", crate::alarm::thresholds_line(report, baseline));
    let _ = writeln!(s);
    let k = &report.comparison.coefficients;
    let _ = writeln!(s, "coefficient              value     rule");
    for test in RuleTests::new(k, &report.evidence, t, report.config.rules).all() {
        let rule = format!(
            "{} {:.0e} {}",
            if test.above { ">" } else { "<" },
            test.limit,
            test.role
        );
        let _ = writeln!(
            s,
            "{:<20} {:>10.3e}     {rule}{}",
            test.name,
            test.value,
            if test.exceeded { "   <- exceeded" } else { "" }
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "rule trace:");
    for line in &d.trace {
        let _ = writeln!(s, "  - {line}");
    }
    let _ = writeln!(s);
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
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "order {} ({}); {} healthy and {} current realizations",
        baseline.order,
        baseline.order_rule,
        baseline.tests,
        report.conditions.len()
    );
    if let Some(d) = baseline.sizes.describe_decimation(baseline.dt) {
        let _ = writeln!(s, "records {d}");
    }
    let _ = writeln!(s, "{}", baseline.sizes.describe_observer());
    let _ = writeln!(
        s,
        "{}",
        baseline.sizes.describe_hankel(baseline.reference.dt)
    );
    let _ = writeln!(s, "rules: {}", report.config.rules);
    for w in &report.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}
