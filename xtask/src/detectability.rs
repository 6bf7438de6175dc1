//! `cargo xtask detectability`: probability-of-detection curves, a90 and a90/95 per fault
//! type, false-alarm rates with the paper's and with calibrated thresholds, and operational
//! variability, on the structures of the robustness matrix (`fixtures/detectability.toml`).
//! Exits with an error when detection does not rise with severity, or the calibrated
//! false-alarm rate on fresh healthy sets lies outside the 95 % interval of the rate asked for.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fdi_pipeline::Silent;
use fdi_pipeline::detectability::{
    self, Curve, DetectabilityConfig, Family, StructureResult, Tally, clopper_pearson,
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
    quick: bool,
    /// Only this structure (repeatable).
    #[arg(long = "structure", value_name = "NAME")]
    structures: Vec<String>,
    /// Write every point and curve as JSON.
    #[arg(long, value_name = "OUT")]
    json: Option<PathBuf>,
    /// Write POD and ROC curves as SVG into this directory.
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
}

pub fn run(o: &Options) -> Result<()> {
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
    let seconds = start.elapsed().as_secs_f64();
    let mut failures = Vec::new();
    let mut all_curves = Vec::new();
    for r in &results {
        let curves = detectability::curves(&r.points);
        print!("{}", render(r, &curves, config.false_alarm_rate));
        failures.extend(check(r, &curves, config.false_alarm_rate));
        if let Some(dir) = &o.figures {
            write_figures(dir, r, &curves)?;
        }
        all_curves.push(curves);
    }
    println!("wall time {seconds:.1} s");
    if let Some(json_path) = &o.json {
        let value = json!({
            "config": config,
            "seconds": seconds,
            "structures": results.iter().zip(&all_curves).map(|(r, c)| json!({
                "result": r,
                "curves": c,
            })).collect::<Vec<_>>(),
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

fn severity(v: Option<f64>) -> String {
    v.map_or("beyond the sweep".into(), |s| format!("{:.3}", s))
}

/// The structure's false alarms, operational cases and curves as text.
fn render(r: &StructureResult, curves: &[Curve], p: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\n== {} ({}) ==", r.name, r.condition);
    let estimated: Vec<String> = r
        .estimated_rate
        .iter()
        .map(|e| e.map_or("-".into(), |v| format!("{:.3}", v)))
        .collect();
    let _ = writeln!(
        s,
        "false alarms on {} fresh healthy sets: paper's thresholds {} {}, calibrated to {p} {} {} \
         (rate on each baseline's draws: {})",
        r.healthy.trials,
        percent(r.healthy.detected, r.healthy.trials),
        interval(&r.healthy),
        percent(r.healthy_calibrated.detected, r.healthy_calibrated.trials),
        interval(&r.healthy_calibrated),
        estimated.join(", ")
    );
    let _ = writeln!(s, "operational variability (healthy current data), alarms:");
    for pr in r
        .points
        .iter()
        .filter(|p| p.point.family == Family::Operational)
    {
        let _ = writeln!(
            s,
            "  {:<28} paper {} calibrated {} of {}",
            pr.point.place,
            percent(pr.paper.detected, pr.paper.trials),
            percent(pr.calibrated.detected, pr.calibrated.trials),
            pr.paper.trials
        );
    }
    let _ = writeln!(
        s,
        "{:<14} {:<12} {:<10} {:>10} {:>10}   POD by severity",
        "fault", "place", "thresholds", "a90", "a90/95"
    );
    for c in curves {
        let pods: Vec<String> = c
            .severities
            .iter()
            .zip(&c.pod)
            .map(|(sv, p)| format!("{sv}:{:.2}", p))
            .collect();
        let _ = writeln!(
            s,
            "{:<14} {:<12} {:<10} {:>10} {:>10}   {}",
            family_name(c.family),
            c.place,
            c.thresholds,
            severity(c.a90),
            severity(c.a90_95),
            pods.join(" ")
        );
    }
    s
}

pub(crate) fn family_name(f: Family) -> &'static str {
    match f {
        Family::Stiffness => "stiffness loss",
        Family::SensorGain => "sensor gain",
        Family::ActuatorGain => "actuator gain",
        Family::Operational => "operational",
    }
}

/// What the sweep asserts: detection at the largest severity at least that at the smallest,
/// and reaching 90 % by the largest; the calibrated rate on fresh sets inside the 95 %
/// interval of the rate asked for.
fn check(r: &StructureResult, curves: &[Curve], p: f64) -> Vec<String> {
    let mut out = Vec::new();
    for c in curves.iter().filter(|c| c.thresholds == "calibrated") {
        let (first, last) = (c.pod[0], c.pod[c.pod.len() - 1]);
        if last < first || last < 0.9 {
            out.push(format!(
                "{}: {} at {}: detection does not rise to 90 % with severity ({:?})",
                r.name,
                family_name(c.family),
                c.place,
                c.pod
            ));
        }
    }
    let t = &r.healthy_calibrated;
    let [lo, hi] = clopper_pearson(t.detected, t.trials);
    if !(lo <= p && p <= hi) {
        out.push(format!(
            "{}: calibrated false-alarm rate {}/{} on fresh healthy sets, 95 % interval [{lo:.3}, \
             {hi:.3}], does not hold the {p} asked for",
            r.name, t.detected, t.trials
        ));
    }
    out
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
