//! `cargo xtask reproduce-table2`: the paper's simulation study.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use fdi_expert::{Class, Coefficient};
use fdi_pipeline::Silent;
use fdi_pipeline::study::{self, StudyConfig, StudyResult};
use fdi_report::{Width, count};
use serde_json::{Value, json};

use crate::claims::{self, Expected, Miss};
use crate::workspace_root;

/// The options of both study tasks (reproduce-table2 and reproduce-table4).
#[derive(Debug, Default, clap::Args)]
pub(crate) struct StudyOptions {
    /// Seed of every simulation (default: the study file's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// The study file (default: the task's file in fixtures/).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Write the results as JSON.
    #[arg(long, value_name = "OUT")]
    pub json: Option<PathBuf>,
    /// Write the figures into this directory.
    #[arg(long, value_name = "DIR")]
    pub figures: Option<PathBuf>,
    /// Decision rules: improved or paper (default: the study file's).
    #[arg(long, value_name = "improved|paper")]
    pub rules: Option<fdi_expert::Rules>,
    /// One line per case, each cell "measured / paper" (about 200 columns; default: three
    /// lines per case within 100 columns).
    #[arg(long)]
    pub wide: bool,
    /// Realizations of each healthy and current set (default: the study file's).
    #[arg(long, value_name = "N")]
    pub realizations: Option<usize>,
    /// Exit with an error naming every scenario not classified as in the paper's table (and
    /// say so when all are).
    #[arg(long)]
    pub check: bool,
}

impl StudyOptions {
    /// The task's own study file run with `seed` and `rules`, nothing written.
    pub(crate) fn fixed(seed: u64, rules: fdi_expert::Rules) -> Self {
        StudyOptions {
            seed: Some(seed),
            rules: Some(rules),
            ..StudyOptions::default()
        }
    }

    /// The study file (`--config`, or `default` in the workspace) with `--rules` and
    /// `--realizations` applied, and the seed (`--seed`, or the file's).
    pub(crate) fn load(&self, default: &str) -> Result<(StudyConfig, u64)> {
        let path = self
            .config
            .clone()
            .unwrap_or_else(|| workspace_root().join(default));
        let mut config = StudyConfig::from_file(&path)?;
        if let Some(rules) = self.rules {
            config.set_rules(rules);
        }
        if let Some(n) = self.realizations {
            config.realizations = n;
        }
        let seed = self.seed.unwrap_or(config.seed);
        Ok((config, seed))
    }

    /// The layout `--wide` asks for.
    pub(crate) fn width(&self) -> Width {
        Width::wide_if(self.wide)
    }

    /// Writes the figures of `result` where `--figures` says, if it says.
    pub(crate) fn write_figures(&self, result: &StudyResult) -> Result<()> {
        if let Some(dir) = &self.figures {
            crate::figures::write_all(result, dir)?;
        }
        Ok(())
    }
}

/// Options of the task.
#[derive(Debug, clap::Args)]
pub(crate) struct Options {
    #[command(flatten)]
    pub common: StudyOptions,
    /// Statistics: robust or paper (default: the study file's).
    #[arg(long, value_name = "robust|paper")]
    pub stats: Option<fdi_outlier::StatsPreset>,
}

/// A row of a paper table (Table 2 or 4): the six coefficients and the diagnosis.
#[derive(Debug, Clone)]
pub(crate) struct PaperRow {
    pub values: [f64; 6],
    pub diagnosis: String,
}

/// Table 2 by system and case (the healthy row under "none").
type Table = BTreeMap<(String, String), PaperRow>;

fn paper_table() -> Result<Table> {
    Ok(paper_rows("table2.csv", 2)?
        .into_iter()
        .map(|(key, row)| ((key[0].clone(), key[1].clone()), row))
        .collect())
}

/// The rows of a paper table in `fixtures/reference/`, each after its `keys` leading columns.
pub(crate) fn paper_rows(file: &str, keys: usize) -> Result<Vec<(Vec<String>, PaperRow)>> {
    let path = workspace_root().join("fixtures/reference").join(file);
    let mut reader = csv::Reader::from_path(&path).with_context(|| path.display().to_string())?;
    let mut out = Vec::new();
    for row in reader.records() {
        let row = row?;
        let mut values = [0.0; 6];
        for (i, v) in values.iter_mut().enumerate() {
            *v = row[keys + i].parse()?;
        }
        let key = (0..keys).map(|i| row[i].to_string()).collect();
        let diagnosis = row[keys + 6].to_string();
        out.push((key, PaperRow { values, diagnosis }));
    }
    Ok(out)
}

fn paper_row<'a>(table: &'a Table, system: &str, case: &str) -> Option<&'a PaperRow> {
    if case == "healthy" {
        table.get(&("none".to_string(), "healthy".to_string()))
    } else {
        table.get(&(system.to_string(), case.to_string()))
    }
}

/// A run of the study as the options set it, with the paper's table to judge it by.
pub(crate) struct Run {
    pub config: StudyConfig,
    pub seed: u64,
    pub result: StudyResult,
    table: Table,
}

impl Run {
    /// The scenarios not classified as in the paper.
    pub(crate) fn misses(&self) -> Vec<Miss> {
        claims::misses(&self.result, |c| expected(&self.table, c))
    }

    /// "Table 2, seed 1, sample covariance, ..., improved rules, 100 + 100 realizations".
    fn describe(&self) -> String {
        format!(
            "Table 2, seed {}, {}, {} rules, {n} + {n} realizations",
            self.seed,
            describe_statistics(&self.config.pipeline.statistics),
            self.config.pipeline.rules,
            n = self.config.realizations
        )
    }
}

/// Runs the study of `fixtures/table2.toml` (or `--config`) as the options set it.
pub(crate) fn evaluate(o: &Options) -> Result<Run> {
    let (mut config, seed) = o.common.load("fixtures/table2.toml")?;
    if let Some(preset) = o.stats {
        config.pipeline.statistics = preset.params();
    }
    let result = study::run(&config, seed, &Silent)?;
    let table = paper_table()?;
    Ok(Run {
        config,
        seed,
        result,
        table,
    })
}

pub fn run(o: &Options) -> Result<()> {
    let run = evaluate(o)?;
    let (config, seed, result, table) = (&run.config, run.seed, &run.result, &run.table);
    print!("{}", render(result, table, config, o.common.width()));
    let disagree = result.cases.iter().filter(|c| !agrees(c, table)).count();
    if let Some(json_path) = &o.common.json {
        let rows: Vec<_> = result
            .cases
            .iter()
            .map(|c| {
                let k = &c.report.comparison.coefficients;
                let paper = paper_row(table, &c.system, &c.case);
                json!({
                    "system": c.system,
                    "case": c.case,
                    "coefficients": k.to_json(),
                    "n_cc_relative": k.n_cc_healthy.map(|h| k.n_cc / h),
                    "diagnosis": diagnosis_json(&c.report.diagnosis),
                    "evidence": c.report.gains,
                    "trace": c.report.diagnosis.trace,
                    "paper": paper.map(|p| paper_json(&p.values, &p.diagnosis)),
                })
            })
            .collect();
        let value = json!({"seed": seed, "seconds": result.seconds, "rows": rows});
        std::fs::write(json_path, serde_json::to_string_pretty(&value)?)
            .with_context(|| format!("cannot write {}", json_path.display()))?;
    }
    o.common.write_figures(result)?;
    if o.common.check {
        return claims::enforce(&run.describe(), result.cases.len(), &run.misses());
    }
    if disagree > 0 {
        bail!(
            "{disagree} of {} scenarios are not classified as in the paper",
            result.cases.len()
        );
    }
    Ok(())
}

/// A diagnosis as JSON: class, 1-based sensor and detail.
pub(crate) fn diagnosis_json(d: &fdi_expert::Diagnosis) -> Value {
    json!({"class": d.class, "sensor": d.sensor.map(|s| s + 1), "detail": d.detail})
}

/// A paper row as JSON: each coefficient by key, then the diagnosis.
pub(crate) fn paper_json(values: &[f64; 6], diagnosis: &str) -> serde_json::Map<String, Value> {
    let mut m = serde_json::Map::new();
    for (key, v) in Coefficient::ALL.iter().map(|c| c.key()).zip(values) {
        m.insert(key.to_string(), json!(v));
    }
    m.insert("diagnosis".into(), json!(diagnosis));
    m
}

/// What the paper's table says of the case: its diagnosis, a sensor fault at sensor 1.
fn expected(table: &Table, c: &study::CaseResult) -> Option<Expected> {
    paper_row(table, &c.system, &c.case).map(|p| Expected {
        class: p.diagnosis.clone(),
        sensor: (p.diagnosis == Class::Sensor.to_string()).then_some(1),
    })
}

/// The case is classified as the paper classifies it, a sensor fault at sensor 1.
fn agrees(c: &study::CaseResult, table: &Table) -> bool {
    expected(table, c).is_some_and(|e| e.matches(&c.report.diagnosis))
}

/// The six coefficients of a report, n_cc relative to the healthy baseline.
pub(crate) fn coefficient_values(report: &fdi_pipeline::Report) -> [f64; 6] {
    let k = &report.comparison.coefficients;
    k.named().map(|(c, v)| match (c, k.n_cc_healthy) {
        (Coefficient::NCc, Some(h)) => v / h,
        _ => v,
    })
}

/// The header of a table of the six: system, case, then each coefficient's symbol (n_cc as
/// `n_cc_label`) right-aligned in `width` columns.
fn coefficient_header(case_width: usize, width: usize, n_cc_label: &str) -> String {
    let mut s = format!("{:<7} {:<case_width$}", "system", "case");
    for c in Coefficient::ALL {
        let name = if c == Coefficient::NCc {
            n_cc_label
        } else {
            c.symbol()
        };
        let _ = write!(s, " {name:>width$}");
    }
    s.push_str("  diagnosis");
    s
}

/// The statistics in words: "sample covariance, in-sample healthy discordances".
fn describe_statistics(p: &fdi_outlier::StatsParams) -> String {
    use fdi_outlier::{CovarianceEstimator, HealthyScoring};
    let covariance = match p.covariance {
        CovarianceEstimator::Sample => "sample covariance",
        CovarianceEstimator::LedoitWolf => "Ledoit-Wolf shrinkage covariance",
    };
    let healthy = match p.healthy {
        HealthyScoring::InSample => "in-sample healthy discordances",
        HealthyScoring::LeaveOneOut => "leave-one-out healthy discordances",
    };
    format!("{covariance}, {healthy}")
}

fn render(result: &StudyResult, table: &Table, config: &StudyConfig, width: Width) -> String {
    let mut s = String::new();
    let head = format!(
        "Table 2 reproduction: {} + {} per scenario, seed {}, statistics: {}",
        count(config.realizations, "healthy realization"),
        count(config.realizations, "current realization"),
        result.seed,
        describe_statistics(&config.pipeline.statistics)
    );
    s.push_str(&width.paragraph(&head, "  "));
    let agree = write_cases(
        &mut s,
        width,
        result,
        "n_cc is relative to the healthy baseline (paper: n_cc / 11.8)",
        (17, 19, "n_cc (rel.)"),
        |c| {
            paper_row(table, &c.system, &c.case).map(|p| {
                let mut v = p.values;
                v[3] /= 11.8;
                v
            })
        },
        |c| agrees(c, table),
    );
    let _ = writeln!(
        s,
        "{agree} of {} scenarios classified as in the paper",
        result.cases.len()
    );
    let _ = writeln!(
        s,
        "wall time {:.2} s for {} realizations ({:.0} realizations/s)",
        result.seconds,
        result.realizations,
        result.realizations as f64 / result.seconds
    );
    s
}

/// The table of every case after a line on its cells that ends in `n_cc_note` and a blank
/// line, then the notes and a blank line; returns how many cases agree. Each case gives the six
/// coefficients over the paper's values where `paper` has the case, and the diagnosis marked by
/// `agrees`. `Width::Wide`: one line per case, columns as [`coefficient_header`]'s
/// `(case_width, width, n_cc_label)`; `Width::Narrow`: the diagnosis, the measured values and
/// the paper's on three lines.
pub(crate) fn write_cases(
    s: &mut String,
    layout: Width,
    result: &StudyResult,
    n_cc_note: &str,
    (case_width, width, n_cc_label): (usize, usize, &str),
    paper: impl Fn(&study::CaseResult) -> Option<[f64; 6]>,
    agrees: impl Fn(&study::CaseResult) -> bool,
) -> usize {
    let mut agree = 0;
    if layout == Width::Narrow {
        let note =
            format!("each case: its diagnosis, the measured values, the paper's; {n_cc_note}");
        s.push_str(&layout.paragraph(&note, "  "));
        let _ = writeln!(s);
        let _ = writeln!(s, "{}", narrow_header(n_cc_label));
        for c in &result.cases {
            let ok = agrees(c);
            agree += usize::from(ok);
            let verdict = format!("{} {}: {}", c.system, c.case, verdict(c, ok));
            s.push_str(&layout.paragraph(&verdict, "    "));
            let row = |label: &str, values: &[f64; 6]| {
                let cells: String = values.iter().map(|v| format!(" {:>13}", sci(*v))).collect();
                format!("  {label:<10}{cells}")
            };
            let _ = writeln!(s, "{}", row("measured", &coefficient_values(&c.report)));
            if let Some(p) = paper(c) {
                let _ = writeln!(s, "{}", row("paper", &p));
            }
        }
        write_notes(s, result, layout);
        let _ = writeln!(s);
        return agree;
    }
    let _ = writeln!(s, "each cell: measured / paper; {n_cc_note}");
    let _ = writeln!(s);
    let _ = writeln!(s, "{}", coefficient_header(case_width, width, n_cc_label));
    for c in &result.cases {
        let measured = coefficient_values(&c.report);
        let paper = paper(c);
        let _ = write!(s, "{:<7} {:<case_width$}", c.system, c.case);
        for (i, v) in measured.iter().enumerate() {
            let cell = match paper {
                Some(p) => format!("{} / {}", sci(*v), sci(p[i])),
                None => sci(*v),
            };
            let _ = write!(s, " {cell:>width$}");
        }
        let ok = agrees(c);
        agree += usize::from(ok);
        let _ = writeln!(s, "  {}", verdict(c, ok));
    }
    write_notes(s, result, layout);
    let _ = writeln!(s);
    agree
}

/// The narrow table's header: the six symbols over 13-column cells.
fn narrow_header(n_cc_label: &str) -> String {
    let mut s = format!("  {:<10}", "");
    for c in Coefficient::ALL {
        let name = if c == Coefficient::NCc {
            n_cc_label
        } else {
            c.symbol()
        };
        let _ = write!(s, " {name:>13}");
    }
    s
}

/// "ok  sensor 1 (damaged (gain 0.20))": whether the case `agrees`, its class and detail.
fn verdict(c: &study::CaseResult, agrees: bool) -> String {
    let d = &c.report.diagnosis;
    format!(
        "{} {}{}",
        if agrees { "ok " } else { "XX " },
        claims::class_label(d),
        d.detail
            .as_ref()
            .map_or(String::new(), |x| format!(" ({x})"))
    )
}

pub(crate) fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

/// The statistics' remarks and the pipeline's warnings of every case, under "notes:".
fn write_notes(s: &mut String, result: &StudyResult, layout: Width) {
    let notes: Vec<String> = result
        .cases
        .iter()
        .flat_map(|c| {
            c.report
                .comparison
                .notes
                .iter()
                .chain(&c.report.warnings)
                .map(move |n| format!("{} {}: {n}", c.system, c.case))
        })
        .collect();
    if !notes.is_empty() {
        let _ = writeln!(s);
        let _ = writeln!(s, "notes:");
        for n in notes {
            let _ = writeln!(s, "{}", layout.wrap("  ", &n, "    "));
        }
    }
}
