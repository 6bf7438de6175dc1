//! `cargo xtask reproduce-table2`: the paper's simulation study.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use fdi_expert::{Class, Coefficient};
use fdi_pipeline::Silent;
use fdi_pipeline::study::{self, StudyConfig, StudyResult};
use serde_json::json;

use crate::workspace_root;

/// Options of the task.
pub struct Options {
    pub seed: Option<u64>,
    pub config: Option<PathBuf>,
    pub json: Option<PathBuf>,
    pub figures: Option<PathBuf>,
    pub stats: Option<fdi_outlier::StatsPreset>,
    pub realizations: Option<usize>,
    pub rules: Option<fdi_expert::Rules>,
}

impl Options {
    pub fn parse(args: &[String]) -> Result<Self> {
        let mut o = Options {
            seed: None,
            config: None,
            json: None,
            figures: None,
            stats: None,
            realizations: None,
            rules: None,
        };
        let mut it = args.iter();
        while let Some(flag) = it.next() {
            let mut value = || it.next().with_context(|| format!("{flag} needs a value"));
            match flag.as_str() {
                "--seed" => o.seed = Some(value()?.parse().context("--seed")?),
                "--config" => o.config = Some(PathBuf::from(value()?)),
                "--json" => o.json = Some(PathBuf::from(value()?)),
                "--figures" => o.figures = Some(PathBuf::from(value()?)),
                "--stats" => o.stats = Some(value()?.parse().context("--stats")?),
                "--rules" => o.rules = Some(value()?.parse().context("--rules")?),
                "--realizations" => {
                    o.realizations = Some(value()?.parse().context("--realizations")?)
                }
                other => bail!("unknown option '{other}' for reproduce-table2"),
            }
        }
        Ok(o)
    }
}

/// A row of the paper's Table 2.
#[derive(Debug, Clone)]
struct PaperRow {
    values: [f64; 6],
    diagnosis: String,
}

fn paper_table(root: &Path) -> Result<BTreeMap<(String, String), PaperRow>> {
    let path = root.join("fixtures/reference/table2.csv");
    let mut reader = csv::Reader::from_path(&path).with_context(|| path.display().to_string())?;
    let mut out = BTreeMap::new();
    for row in reader.records() {
        let row = row?;
        let mut values = [0.0; 6];
        for (i, v) in values.iter_mut().enumerate() {
            *v = row[2 + i].parse()?;
        }
        out.insert(
            (row[0].to_string(), row[1].to_string()),
            PaperRow {
                values,
                diagnosis: row[8].to_string(),
            },
        );
    }
    Ok(out)
}

fn paper_row<'a>(
    table: &'a BTreeMap<(String, String), PaperRow>,
    system: &str,
    case: &str,
) -> Option<&'a PaperRow> {
    if case == "healthy" {
        table.get(&("none".to_string(), "healthy".to_string()))
    } else {
        table.get(&(system.to_string(), case.to_string()))
    }
}

pub fn run(args: &[String]) -> Result<()> {
    let o = Options::parse(args)?;
    let root = workspace_root();
    let path = o
        .config
        .clone()
        .unwrap_or_else(|| root.join("fixtures/table2.toml"));
    let mut config = StudyConfig::from_file(&path)?;
    if let Some(n) = o.realizations {
        config.realizations = n;
    }
    if let Some(preset) = o.stats {
        config.pipeline.statistics = preset.params();
    }
    if let Some(rules) = o.rules {
        config.set_rules(rules);
    }
    let seed = o.seed.unwrap_or(config.seed);
    let result = study::run(&config, seed, &Silent)?;
    let table = paper_table(&root)?;
    print!("{}", render(&result, &table, &config));
    let disagree = result
        .cases
        .iter()
        .filter(|c| !agrees(c, paper_row(&table, &c.system, &c.case)))
        .count();
    if let Some(json_path) = &o.json {
        let rows: Vec<_> = result
            .cases
            .iter()
            .map(|c| {
                let k = &c.report.comparison.coefficients;
                let d = &c.report.diagnosis;
                let paper = paper_row(&table, &c.system, &c.case);
                json!({
                    "system": c.system,
                    "case": c.case,
                    "coefficients": k.to_json(),
                    "n_cc_relative": k.n_cc_healthy.map(|h| k.n_cc / h),
                    "diagnosis": {"class": d.class, "sensor": d.sensor.map(|s| s + 1), "detail": d.detail},
                    "evidence": c.report.gains,
                    "trace": d.trace,
                    "paper": paper.map(|p| {
                        let mut m = serde_json::Map::new();
                        for (key, v) in Coefficient::ALL.iter().map(|c| c.key()).zip(p.values) {
                            m.insert(key.to_string(), json!(v));
                        }
                        m.insert("diagnosis".into(), json!(p.diagnosis));
                        m
                    }),
                })
            })
            .collect();
        let value = json!({"seed": seed, "seconds": result.seconds, "rows": rows});
        std::fs::write(json_path, serde_json::to_string_pretty(&value)?)
            .with_context(|| format!("cannot write {}", json_path.display()))?;
    }
    if let Some(dir) = &o.figures {
        crate::figures::write_all(&result, dir)?;
    }
    if disagree > 0 {
        bail!(
            "{disagree} of {} scenarios are not classified as in the paper",
            result.cases.len()
        );
    }
    Ok(())
}

/// The case is classified as the paper classifies it, a sensor fault at sensor 1.
fn agrees(c: &study::CaseResult, paper: Option<&PaperRow>) -> bool {
    let d = &c.report.diagnosis;
    let located = d.class != Class::Sensor || d.sensor == Some(0);
    paper.map(|p| p.diagnosis.as_str()) == Some(d.class.to_string().as_str()) && located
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
pub(crate) fn coefficient_header(case_width: usize, width: usize, n_cc_label: &str) -> String {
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

fn render(
    result: &StudyResult,
    table: &BTreeMap<(String, String), PaperRow>,
    config: &StudyConfig,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table 2 reproduction: {} healthy + {} current realizations per scenario, seed {}, statistics {:?}/{:?}",
        config.realizations,
        config.realizations,
        result.seed,
        config.pipeline.statistics.covariance,
        config.pipeline.statistics.healthy
    );
    let _ = writeln!(
        s,
        "each cell: measured / paper; n_cc is relative to the healthy baseline (paper: n_cc / 11.8)"
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "{}", coefficient_header(17, 19, "n_cc (rel.)"));
    let mut agree = 0;
    for c in &result.cases {
        let measured = coefficient_values(&c.report);
        let paper = paper_row(table, &c.system, &c.case);
        let _ = write!(s, "{:<7} {:<17}", c.system, c.case);
        for (i, v) in measured.iter().enumerate() {
            let p = paper.map(|p| {
                if i == 3 {
                    p.values[3] / 11.8
                } else {
                    p.values[i]
                }
            });
            let cell = match p {
                Some(p) => format!("{} / {}", sci(*v), sci(p)),
                None => sci(*v),
            };
            let _ = write!(s, " {cell:>19}");
        }
        let d = &c.report.diagnosis;
        let class = match d.class {
            Class::Sensor => format!(
                "sensor {}",
                d.sensor.map_or("?".into(), |s| (s + 1).to_string())
            ),
            other => other.to_string(),
        };
        let ok = agrees(c, paper);
        if ok {
            agree += 1;
        }
        let _ = writeln!(
            s,
            "  {} {class}{}",
            if ok { "ok " } else { "XX " },
            d.detail
                .as_ref()
                .map_or(String::new(), |x| format!(" ({x})"))
        );
    }
    write_notes(&mut s, result);
    let _ = writeln!(s);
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

pub(crate) fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

/// The statistics' remarks and the pipeline's warnings of every case, under "notes:".
pub(crate) fn write_notes(s: &mut String, result: &StudyResult) {
    let notes: Vec<String> = result
        .cases
        .iter()
        .flat_map(|c| {
            c.report
                .comparison
                .notes
                .iter()
                .chain(&c.report.warnings)
                .map(move |n| format!("  {} {}: {n}", c.system, c.case))
        })
        .collect();
    if !notes.is_empty() {
        let _ = writeln!(s);
        let _ = writeln!(s, "notes:");
        for n in notes {
            let _ = writeln!(s, "{n}");
        }
    }
}
