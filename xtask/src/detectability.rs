//! `cargo xtask detectability`: probability-of-detection curves, a90 and a90/95 per fault
//! type, false-alarm rates with the paper's and with calibrated thresholds, and operational
//! variability, on the structures of the robustness matrix (`fixtures/detectability.toml`).
//! Exits with an error when detection does not rise with severity, or the 95 % interval of the
//! calibrated false-alarm rate on fresh healthy sets lies above the rate asked for or below
//! half of it (a miss of the rate itself warns).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fdi_pipeline::Silent;
use fdi_pipeline::detectability::{
    self, ConditionResult, Curve, DetectabilityConfig, Family, StructureResult, Tally,
    clopper_pearson,
};
use serde_json::json;

use crate::workspace_root;

/// Options of the task.
#[derive(Debug, clap::Args)]
pub(crate) struct Options {
    /// The sweep file (default: fixtures/detectability.toml, or -quick.toml with --quick).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// The reduced sweep CI runs.
    #[arg(long)]
    pub(crate) quick: bool,
    /// Only this structure (repeatable).
    #[arg(long = "structure", value_name = "NAME")]
    structures: Vec<String>,
    /// Write every point and curve as JSON.
    #[arg(long, value_name = "OUT")]
    json: Option<PathBuf>,
    /// Write POD and ROC curves as SVG into this directory.
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
    /// Draw the figures (into --figures) of a sweep written with --json, without running it.
    #[arg(long, value_name = "JSON", requires = "figures")]
    replot: Option<PathBuf>,
}

/// The figures of a stored sweep.
fn replot(json: &std::path::Path, dir: &std::path::Path) -> Result<()> {
    let text =
        std::fs::read_to_string(json).with_context(|| format!("cannot read {}", json.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text)?;
    let structures = value["structures"]
        .as_array()
        .context("no structures in the JSON")?;
    for s in structures {
        let r: StructureResult = serde_json::from_value(s["result"].clone())?;
        let curves = detectability::curves(&r.points, &r.labels);
        write_figures(dir, &r, &curves)?;
    }
    Ok(())
}

pub fn run(o: &Options) -> Result<()> {
    if let (Some(json), Some(dir)) = (&o.replot, &o.figures) {
        return replot(json, dir);
    }
    let file = if o.quick {
        "detectability-quick.toml"
    } else {
        "detectability.toml"
    };
    let path = o
        .config
        .clone()
        .unwrap_or_else(|| workspace_root().join("fixtures").join(file));
    let (mut config, matrix) = DetectabilityConfig::from_file(&path)?;
    if !o.structures.is_empty() {
        config.structures = o.structures.clone();
    }
    for name in &config.structures {
        if !matrix.structures.iter().any(|s| &s.name == name) {
            bail!("no structure '{name}' in the robustness matrix");
        }
    }
    let start = Instant::now();
    let mut results = Vec::new();
    for s in &matrix.structures {
        if !config.structures.is_empty() && !config.structures.contains(&s.name) {
            continue;
        }
        let t = Instant::now();
        let r = detectability::run_structure(&config, &matrix, s, &Silent)
            .with_context(|| format!("structure {}", s.name))?;
        eprintln!("{}: {:.1} s", s.name, t.elapsed().as_secs_f64());
        results.push(r);
    }
    let conditions = run_conditions(&config, &matrix)?;
    let mut failures = Vec::new();
    let mut all_curves = Vec::new();
    for r in &results {
        let curves = detectability::curves(&r.points, &r.labels);
        print!("{}", render(r, &curves));
        failures.extend(check(r, &curves, &config.false_alarm_rates));
        if let Some(dir) = &o.figures {
            write_figures(dir, r, &curves)?;
        }
        all_curves.push(curves);
    }
    if let Some(c) = &conditions {
        print!("{}", render_conditions(c));
    }
    let seconds = start.elapsed().as_secs_f64();
    println!("wall time {seconds:.1} s");
    if let Some(json_path) = &o.json {
        let value = json!({
            "config": config,
            "seconds": seconds,
            "structures": results.iter().zip(&all_curves).map(|(r, c)| json!({
                "result": r,
                "curves": c,
            })).collect::<Vec<_>>(),
            "conditions": conditions,
        });
        std::fs::write(json_path, serde_json::to_string_pretty(&value)?)
            .with_context(|| format!("cannot write {}", json_path.display()))?;
    }
    if !failures.is_empty() {
        bail!("{}", failures.join("\n"));
    }
    Ok(())
}

fn percent(x: usize, n: usize) -> String {
    format!("{:5.1} %", 100.0 * x as f64 / n.max(1) as f64)
}

fn interval(t: &Tally) -> String {
    let [lo, hi] = clopper_pearson(t.detected, t.trials);
    format!("[{:.1}, {:.1}] %", 100.0 * lo, 100.0 * hi)
}

/// A severity as a percentage; "<= x" when the curve starts at or above the level.
fn severity(v: Option<f64>, first: f64) -> String {
    match v {
        None => "beyond".into(),
        Some(s) if s <= first => format!("<= {:.1} %", 100.0 * s),
        Some(s) => format!("{:.1} %", 100.0 * s),
    }
}

/// The structure's false alarms, operational cases and curves as text.
fn render(r: &StructureResult, curves: &[Curve]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\n== {} ({}) ==", r.name, r.condition);
    let _ = writeln!(
        s,
        "false alarms on {} fresh healthy sets:",
        r.healthy[0].trials
    );
    for (k, (label, t)) in r.labels.iter().zip(&r.healthy).enumerate() {
        let estimated: Vec<String> = r
            .estimated_rate
            .iter()
            .map(|e| e[k].map_or("-".into(), |v| format!("{v:.3}")))
            .collect();
        let _ = writeln!(
            s,
            "  {label:<18} {} {}   (on each baseline's draws: {})",
            percent(t.detected, t.trials),
            interval(t),
            estimated.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "operational variability (healthy current data, and a drift outside the spread), \
         alarms:"
    );
    for pr in r.points.iter().filter(|p| !p.point.family.is_fault_sweep()) {
        let each: Vec<String> = r
            .labels
            .iter()
            .zip(&pr.tallies)
            .map(|(l, t)| format!("{l} {}", percent(t.detected, t.trials)))
            .collect();
        let _ = writeln!(s, "  {:<34} {}", pr.point.place, each.join(", "));
    }
    let _ = writeln!(
        s,
        "{:<14} {:<14} {:<16} {:>10} {:>10} {:>6}   POD at each severity (%)",
        "fault", "place", "thresholds", "a90", "a90/95", "right"
    );
    for c in curves {
        let pods: Vec<String> = c
            .severities
            .iter()
            .zip(&c.pod)
            .map(|(sv, p)| format!("{}:{:.2}", 100.0 * sv, p))
            .collect();
        let first = c.severities.first().copied().unwrap_or(0.0);
        let _ = writeln!(
            s,
            "{:<14} {:<14} {:<16} {:>10} {:>10} {:>6.2}   {}",
            family_name(c.family),
            c.place,
            c.thresholds,
            severity(c.a90, first),
            severity(c.a90_95, first),
            c.right.last().copied().unwrap_or(0.0),
            pods.join(" ")
        );
    }
    render_sites(&mut s, r);
    s
}

/// Each place's detection at each severity under the first calibrated thresholds: the POD
/// curves pool the places, and this shows which of them holds the curve back.
fn render_sites(s: &mut String, r: &StructureResult) {
    let Some(label) = r.labels.get(1) else {
        return;
    };
    let _ = writeln!(s, "detection by place ({label}), at each severity (%):");
    let mut families: Vec<Family> = Vec::new();
    for pr in r.points.iter().filter(|p| p.point.family.is_fault_sweep()) {
        if !families.contains(&pr.point.family) {
            families.push(pr.point.family);
        }
    }
    for family in families {
        let points: Vec<_> = r
            .points
            .iter()
            .filter(|p| p.point.family == family)
            .collect();
        for (k, site) in points[0].point.sites.iter().enumerate() {
            let each: Vec<String> = points
                .iter()
                .map(|pr| {
                    let t = pr.tallies[1].by_site.get(k).copied().unwrap_or_default();
                    format!("{}:{}/{}", 100.0 * pr.point.severity, t.detected, t.trials)
                })
                .collect();
            let _ = writeln!(
                s,
                "  {:<14} {:<14} {}",
                family_name(family),
                site.name,
                each.join(" ")
            );
        }
    }
}

pub(crate) fn family_name(f: Family) -> &'static str {
    match f {
        Family::Stiffness => "stiffness loss",
        Family::SensorGain => "sensor gain",
        Family::ActuatorGain => "actuator gain",
        Family::SensorBias => "sensor bias",
        Family::SensorDrift => "sensor drift",
        Family::Operational => "operational",
        Family::Spread => "spread baseline",
    }
}

/// What the sweep asserts: with every calibrated set of thresholds, detection rising with
/// severity to 90 % at the largest, healthy sets inside the spread baseline's spread alarming
/// no more than asked and a drift outside it found, and the interval of the false-alarm rate on
/// fresh healthy sets neither above the rate asked for nor below [`CONSERVATIVE_FLOOR`] of it.
fn check(r: &StructureResult, curves: &[Curve], rates: &[f64]) -> Vec<String> {
    let mut out = Vec::new();
    for c in curves.iter().filter(|c| c.thresholds != "paper") {
        let (first, last) = (c.pod[0], c.pod[c.pod.len() - 1]);
        if last < first || last < 0.9 {
            out.push(format!(
                "{}: {} at {} ({}): detection does not rise to 90 % with severity ({:?})",
                r.name,
                family_name(c.family),
                c.place,
                c.thresholds,
                c.pod
            ));
        }
    }
    // Against the spread baseline: healthy sets inside its spread alarm no more often than
    // the rate asked for (the interval of their alarm rate reaches down to it), and a drift
    // three times outside it is found.
    for pr in r.points.iter().filter(|p| p.point.family == Family::Spread) {
        for (p, t) in rates.iter().zip(&pr.tallies[1..]) {
            let [lo, _] = clopper_pearson(t.detected, t.trials);
            let fails = match pr.point.sites[0].truth {
                fdi_pipeline::robustness::Truth::Healthy => lo > *p,
                _ => (t.detected as f64) < 0.9 * t.trials as f64,
            };
            if fails {
                out.push(format!(
                    "{}: {} (calibrated to {p}): {}/{} sets alarmed",
                    r.name, pr.point.place, t.detected, t.trials
                ));
            }
        }
    }
    for (p, t) in rates.iter().zip(&r.healthy[1..]) {
        let [lo, hi] = clopper_pearson(t.detected, t.trials);
        let line = format!(
            "{}: false-alarm rate calibrated to {p}: {}/{} on fresh healthy sets, 95 % \
             interval [{lo:.3}, {hi:.3}]",
            r.name, t.detected, t.trials
        );
        if lo > *p {
            out.push(format!("{line}: above the rate asked for"));
        } else if hi < CONSERVATIVE_FLOOR * p {
            out.push(format!(
                "{line}: below {CONSERVATIVE_FLOOR} of the rate asked for"
            ));
        } else if *p > hi {
            eprintln!("warning: {line}, which lies below the rate asked for");
        }
    }
    out
}

/// A calibrated false-alarm rate fails the task when its 95 % interval lies above the rate
/// asked for (more alarms than promised), or below this fraction of it. The calibration errs
/// low by design (its pseudo-healthy sets are smaller than the baseline), and the full sweep's
/// 200 sets on 5 baselines hold every rate asked for within their interval
/// (docs/detectability.md); CI's 100 sets on 4 baselines can miss it low by chance, which
/// warns.
const CONSERVATIVE_FLOOR: f64 = 0.5;

/// The condition sweeps on their structure (the first swept unless named).
fn run_conditions(
    config: &DetectabilityConfig,
    matrix: &fdi_pipeline::robustness::RobustnessConfig,
) -> Result<Option<ConditionResult>> {
    let Some(sweep) = &config.conditions else {
        return Ok(None);
    };
    let name = sweep
        .structure
        .clone()
        .or_else(|| config.structures.first().cloned());
    let s = matrix
        .structures
        .iter()
        .find(|s| name.as_ref().is_none_or(|n| &s.name == n))
        .with_context(|| format!("no structure {name:?} for the condition sweeps"))?;
    let t = Instant::now();
    let r = detectability::run_conditions(config, matrix, s, &Silent)?;
    eprintln!(
        "conditions on {}: {:.1} s",
        s.name,
        t.elapsed().as_secs_f64()
    );
    Ok(r)
}

/// The condition sweeps as a table: per value and set of thresholds, the false-alarm rate and
/// each fault's POD ("*": the rate was not supported, the paper's thresholds stood in).
fn render_conditions(c: &ConditionResult) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\n== recording conditions on {} ==", c.structure);
    let _ = writeln!(
        s,
        "{:<14} {:>6}  {:<16} {:>8} {:>8} {:>8} {:>8}",
        "condition", "value", "thresholds", "FAR", "loss", "sensor", "actuator"
    );
    for v in &c.values {
        let head = format!("{:<14} {:>6}", v.condition.to_string(), v.value);
        if let Some(e) = &v.error {
            let _ = writeln!(s, "{head}  not run: {e}");
            continue;
        }
        for (k, label) in c.labels.iter().enumerate() {
            let supported = k == 0 || v.calibrated.get(k - 1).copied().unwrap_or(false);
            let mark = if supported { "" } else { "*" };
            let far = &v.healthy[k];
            let pods: Vec<String> = v
                .points
                .iter()
                .map(|p| format!("{:>8}", percent(p.tallies[k].detected, p.tallies[k].trials)))
                .collect();
            let first = if k == 0 { head.as_str() } else { "" };
            let _ = writeln!(
                s,
                "{first:<21}  {:<16} {:>8} {}",
                format!("{label}{mark}"),
                percent(far.detected, far.trials),
                pods.join(" ")
            );
        }
    }
    s
}

fn write_figures(dir: &std::path::Path, r: &StructureResult, curves: &[Curve]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let pod = fdi_report::pod_figure(&r.name, curves)?;
    let roc = fdi_report::roc_figure(&r.name, r)?;
    for (name, svg) in [("pod", pod), ("roc", roc)] {
        let path = dir.join(format!("{}-{name}.svg", r.name));
        std::fs::write(&path, svg).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}
