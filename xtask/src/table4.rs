//! `cargo xtask reproduce-table4`: analogues of the paper's experiments.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use anyhow::{Context, Result, bail};
use fdi_expert::Class;
use fdi_outlier::{CovarianceEstimator, HealthyScoring, StatsParams};
use fdi_pipeline::Silent;
use fdi_pipeline::study::{self, StudyConfig, StudyResult};
use fdi_report::Width;
use serde_json::json;

use crate::claims::{self, Expected, Miss};
use crate::table2::{
    PaperRow, StudyOptions, coefficient_values, diagnosis_json, paper_json, paper_rows, sci,
    write_cases,
};

/// Options of the task.
#[derive(Debug, clap::Args)]
pub(crate) struct Options {
    #[command(flatten)]
    common: StudyOptions,
    /// Also run each case with the paper's statistics and compare.
    #[arg(long)]
    compare_stats: bool,
    /// Print every case's coefficients.
    #[arg(long)]
    verbose: bool,
}

/// Table 4 by case.
type Table = BTreeMap<String, PaperRow>;

/// Paper values of Table 4 by case: six coefficients and the diagnosis.
fn paper() -> Result<Table> {
    Ok(paper_rows("table4.csv", 1)?
        .into_iter()
        .map(|(key, row)| (key[0].clone(), row))
        .collect())
}

/// What is expected of the case: the paper's diagnosis, healthy for the healthy checks, a
/// sensor fault at the sensor it is on.
fn expected(table: &Table, c: &study::CaseResult) -> Expected {
    let class = table
        .get(&c.case)
        .map_or(Class::Healthy.to_string(), |p| p.diagnosis.clone());
    Expected {
        class,
        sensor: expected_sensor(&c.case),
    }
}

/// The case is classified as expected.
fn agrees(c: &study::CaseResult, table: &Table) -> bool {
    expected(table, c).matches(&c.report.diagnosis)
}

/// The sensor each case's fault is on (1-based), for the agreement check.
fn expected_sensor(case: &str) -> Option<usize> {
    (case == "sensor_damaged").then_some(20)
}

/// A run of the study as the options set it, with the paper's table to judge it by.
pub(crate) struct Run {
    pub config: StudyConfig,
    pub seed: u64,
    pub result: StudyResult,
    table: Table,
}

impl Run {
    /// The cases not classified as expected.
    pub(crate) fn misses(&self) -> Vec<Miss> {
        claims::misses(&self.result, |c| Some(expected(&self.table, c)))
    }

    /// "Table 4, seed 1, improved rules, 50 + 50 realizations".
    fn describe(&self) -> String {
        format!(
            "Table 4, seed {}, {} rules, {n} + {n} realizations",
            self.seed,
            self.config.pipeline.rules,
            n = self.config.realizations
        )
    }
}

/// Runs the study of `fixtures/table4.toml` (or `--config`) as the options set it.
pub(crate) fn evaluate(o: &StudyOptions) -> Result<Run> {
    let (config, seed) = o.load("fixtures/table4.toml")?;
    let result = study::run(&config, seed, &Silent)?;
    let table = paper()?;
    Ok(Run {
        config,
        seed,
        result,
        table,
    })
}

pub fn run(o: &Options) -> Result<()> {
    let run = evaluate(&o.common)?;
    let (config, seed, result, table) = (&run.config, run.seed, &run.result, &run.table);
    print!("{}", render(result, table, o.common.width()));
    let disagree = result.cases.iter().filter(|c| !agrees(c, table)).count();
    if o.verbose {
        let mut seen = std::collections::BTreeSet::new();
        for c in &result.cases {
            if seen.insert(c.system.clone()) {
                println!(
                    "{}: {}; {}",
                    c.system,
                    c.sizes.describe_observer(),
                    c.sizes.describe_hankel(c.dt)
                );
            }
        }
        print!("{}", modes(result));
    }
    if let Some(path) = &o.common.json {
        let rows: Vec<_> = result
            .cases
            .iter()
            .filter(|c| table.contains_key(&c.case))
            .map(|c| {
                let paper = &table[&c.case];
                json!({
                    "case": c.case,
                    "coefficients": c.report.comparison.coefficients.to_json(),
                    "diagnosis": diagnosis_json(&c.report.diagnosis),
                    "paper": paper_json(&paper.values, &paper.diagnosis),
                })
            })
            .collect();
        let healthy: Vec<_> = result
            .cases
            .iter()
            .filter(|c| c.case == "healthy")
            .map(|c| json!({"system": c.system, "diagnosis": c.report.diagnosis.class}))
            .collect();
        let value = json!({"seed": seed, "seconds": result.seconds, "rows": rows, "healthy_checks": healthy});
        std::fs::write(path, serde_json::to_string_pretty(&value)?)
            .with_context(|| path.display().to_string())?;
    }
    o.common.write_figures(result)?;
    if o.compare_stats {
        print!("{}", compare_stats(config, seed)?);
    }
    if o.common.check {
        return claims::enforce(&run.describe(), result.cases.len(), &run.misses());
    }
    if disagree > 0 {
        bail!(
            "{disagree} of {} cases are not classified as expected",
            result.cases.len()
        );
    }
    Ok(())
}

fn render(result: &StudyResult, table: &Table, width: Width) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table 4 analogues: {} healthy + {} current realizations, seed {}",
        result.cases.first().map_or(0, |c| c.report.healthy.len()),
        result
            .cases
            .first()
            .map_or(0, |c| c.report.conditions.len()),
        result.seed
    );
    let agree = write_cases(
        &mut s,
        width,
        result,
        "n_cc here relative to the healthy baseline, the paper's absolute",
        (21, 21, "n_cc"),
        |c| table.get(&c.case).map(|p| p.values),
        |c| agrees(c, table),
    );
    let total = result.cases.len();
    let _ = writeln!(
        s,
        "{agree} of {total} cases classified as expected (the paper's three, and healthy for the healthy checks)"
    );
    let _ = writeln!(
        s,
        "wall time {:.2} s for {} realizations",
        result.seconds, result.realizations
    );
    s
}

/// Per case, the frequency comparison of every reference mode.
fn modes(result: &StudyResult) -> String {
    let mut s = String::new();
    for c in &result.cases {
        let _ = writeln!(
            s,
            "\n{} {}: mode, healthy mean (Hz) and sd, current mean and sd, found, discordance ratio, status",
            c.system, c.case
        );
        for (i, m) in c.report.comparison.modes.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:>3} {:>11.4} {:>9.2e} {:>11.4} {:>9.2e} {:>5.0}% {:>10} {}",
                i + 1,
                m.healthy_mean_hz,
                m.healthy_std_hz,
                m.current_mean_hz.unwrap_or(0.0),
                m.current_std_hz.unwrap_or(0.0),
                100.0 * m.present_fraction,
                m.discordance_ratio.map_or("-".into(), sci),
                m.status.label()
            );
        }
    }
    s
}

/// The four estimator combinations on the frame at order 40 and 60: the healthy check and the
/// two faults, as decision and the largest healthy coefficient.
fn compare_stats(config: &StudyConfig, seed: u64) -> Result<String> {
    let mut s = String::new();
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "statistics options on the 32-sensor frame (50 + 50 realizations):"
    );
    let _ = writeln!(
        s,
        "{:<6} {:<13} {:<15} {:<34} {:<22} {:<22}",
        "order",
        "covariance",
        "healthy",
        "healthy vs healthy",
        "structurally damaged",
        "sensor 20 damaged"
    );
    for order in [40usize, 60] {
        for covariance in [CovarianceEstimator::Sample, CovarianceEstimator::LedoitWolf] {
            for healthy in [HealthyScoring::InSample, HealthyScoring::LeaveOneOut] {
                let mut c = config.clone();
                c.cases.retain(|k| k.system == "frame");
                let frame = c.systems.get_mut("frame").context("no frame system")?;
                let mut pipeline = frame.pipeline.clone().unwrap_or_default();
                pipeline.identification.order = Some(order);
                pipeline.statistics = StatsParams {
                    covariance,
                    healthy,
                    ..StatsParams::robust()
                };
                frame.pipeline = Some(pipeline);
                let cells: Vec<String> = match study::run(&c, seed, &Silent) {
                    Ok(r) => r
                        .cases
                        .iter()
                        .map(|k| {
                            let d = &k.report.diagnosis;
                            let v = coefficient_values(&k.report);
                            let worst = [v[0], v[1], v[2]].into_iter().fold(0.0f64, f64::max);
                            format!("{} (max ABC {worst:.1e})", claims::class_label(d))
                        })
                        .collect(),
                    Err(e) => {
                        let short = if e.to_string().contains("singular") {
                            "error: singular covariance".to_string()
                        } else {
                            format!("error: {e}")
                        };
                        vec![short; 3]
                    }
                };
                let _ = writeln!(
                    s,
                    "{:<6} {:<13} {:<15} {:<34} {:<22} {:<22}",
                    order,
                    format!("{covariance:?}"),
                    format!("{healthy:?}"),
                    cells.first().cloned().unwrap_or_default(),
                    cells.get(1).cloned().unwrap_or_default(),
                    cells.get(2).cloned().unwrap_or_default()
                );
            }
        }
    }
    Ok(s)
}
