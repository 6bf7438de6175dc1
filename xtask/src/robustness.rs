//! `cargo xtask robustness`: the robustness matrix of `fixtures/robustness.toml`, confusion
//! matrices per structure and overall, every miss listed. Exits with an error when fewer than
//! 98 % of the cases are right or a healthy set raises an alarm.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fdi_pipeline::Silent;
use fdi_pipeline::robustness::{self, CaseOutcome, Confusion, RobustnessConfig};
use serde_json::json;

use crate::workspace_root;

/// The goal: this fraction of the cases right, and no false alarm.
const GOAL: f64 = 0.98;

/// Options of the task.
#[derive(Debug, clap::Args)]
pub(crate) struct Options {
    /// The matrix file (default: fixtures/robustness.toml).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Seed of every simulation (default: the file's).
    #[arg(long)]
    seed: Option<u64>,
    /// Only this structure (repeatable).
    #[arg(long = "structure", value_name = "NAME")]
    structures: Vec<String>,
    /// Write the results as JSON.
    #[arg(long, value_name = "OUT")]
    json: Option<PathBuf>,
}

pub fn run(o: &Options) -> Result<()> {
    let path = o
        .config
        .clone()
        .unwrap_or_else(|| workspace_root().join("fixtures/robustness.toml"));
    let mut config = RobustnessConfig::from_file(&path)?;
    if let Some(seed) = o.seed {
        config.seed = seed;
    }
    for name in &o.structures {
        if !config.structures.iter().any(|s| &s.name == name) {
            bail!("no structure '{name}' in {}", path.display());
        }
    }
    let keep = |s: &robustness::StructureSettings, _: &robustness::CaseSpec| {
        o.structures.is_empty() || o.structures.contains(&s.name)
    };
    let start = Instant::now();
    let outcomes = robustness::run(&config, &keep, &Silent)?;
    let seconds = start.elapsed().as_secs_f64();
    print!("{}", render(&outcomes));
    println!("wall time {seconds:.1} s for {} cases", outcomes.len());
    let overall = Confusion::of(&outcomes);
    if let Some(json_path) = &o.json {
        let value = json!({
            "seed": config.seed,
            "seconds": seconds,
            "overall": overall,
            "structures": structure_names(&outcomes).iter().map(|name| json!({
                "name": name,
                "confusion": Confusion::of(outcomes.iter().filter(|c| &c.structure == name)),
            })).collect::<Vec<_>>(),
            "cases": outcomes,
        });
        std::fs::write(json_path, serde_json::to_string_pretty(&value)?)
            .with_context(|| format!("cannot write {}", json_path.display()))?;
    }
    let share = overall.correct() as f64 / overall.total().max(1) as f64;
    if share < GOAL || overall.false_alarms() > 0 {
        bail!(
            "the goal is {:.0} % right and no false alarm: {:.1} % right, {} false alarms",
            100.0 * GOAL,
            100.0 * share,
            overall.false_alarms()
        );
    }
    Ok(())
}

fn structure_names(outcomes: &[CaseOutcome]) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for o in outcomes {
        if !names.contains(&o.structure) {
            names.push(o.structure.clone());
        }
    }
    names
}

const CLASSES: [&str; 5] = ["healthy", "sensor", "actuator", "structural", "error"];

fn confusion_table(title: &str, c: &Confusion) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{title}: {} of {} right ({:.1} %), {} false alarms, {} sensor faults at the wrong sensor",
        c.correct(),
        c.total(),
        100.0 * c.correct() as f64 / c.total().max(1) as f64,
        c.false_alarms(),
        c.wrong_sensor
    );
    let _ = writeln!(
        s,
        "  true \\ diagnosed {:>10} {:>10} {:>10} {:>10} {:>10}",
        CLASSES[0], CLASSES[1], CLASSES[2], CLASSES[3], CLASSES[4]
    );
    for (i, name) in CLASSES.iter().take(4).enumerate() {
        let _ = writeln!(
            s,
            "  {name:<16} {:>10} {:>10} {:>10} {:>10} {:>10}",
            c.counts[i][0], c.counts[i][1], c.counts[i][2], c.counts[i][3], c.counts[i][4]
        );
    }
    s
}

fn render(outcomes: &[CaseOutcome]) -> String {
    let mut s = String::new();
    for name in structure_names(outcomes) {
        let mine: Vec<&CaseOutcome> = outcomes.iter().filter(|o| o.structure == name).collect();
        s.push_str(&confusion_table(
            &name,
            &Confusion::of(mine.iter().copied()),
        ));
        let mut conditions: Vec<&str> = Vec::new();
        for o in &mine {
            if !conditions.contains(&o.condition.as_str()) {
                conditions.push(&o.condition);
            }
        }
        for cond in conditions {
            let c = Confusion::of(mine.iter().copied().filter(|o| o.condition == cond));
            let _ = writeln!(s, "    {cond}: {} of {} right", c.correct(), c.total());
        }
        s.push('\n');
    }
    s.push_str(&confusion_table("overall", &Confusion::of(outcomes)));
    let misses: Vec<&CaseOutcome> = outcomes.iter().filter(|o| !o.correct).collect();
    if !misses.is_empty() {
        let _ = writeln!(s, "\nmisses:");
        for o in misses {
            let what = match &o.diagnosis {
                Ok(d) => format!("diagnosed {d} ({})", o.summary),
                Err(e) => format!("error: {e}"),
            };
            let _ = writeln!(
                s,
                "  {} / {} / {}: {what}",
                o.structure, o.condition, o.case.name
            );
        }
    }
    s
}
