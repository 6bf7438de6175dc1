//! `fdi classify`: the expert system on coefficients computed elsewhere.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_expert::{Coefficients, Diagnosis, Evidence, Rules, Thresholds};
use serde_json::{Value, json};

use crate::output::{Inputs, any_std, read_text, report, write_atomic};

/// Arguments of `fdi classify`.
#[derive(Debug, Args)]
pub struct ClassifyArgs {
    /// JSON with a_dis_chg, b_dis_chg, c_dis_chg, n_cc, c_disrow_peak, f_chg (optionally
    /// c_disrow_peak_row, 1-based, n_cc_healthy and f_chg_median), or a `fdi diagnose` JSON
    /// report, which is classified with its own evidence, rules and thresholds and so gets
    /// the verdict `diagnose` gave. - reads standard input.
    #[arg(long, value_name = "FILE.json")]
    coefficients: PathBuf,
    /// Number of inputs (actuators) of the system (default: the report's). `--inputs` is an
    /// old name: elsewhere `--inputs` lists channels.
    #[arg(long = "input-count", alias = "inputs", value_name = "N")]
    input_count: Option<usize>,
    /// Decision thresholds (TOML; missing keys keep the paper's Table 3 values; - reads
    /// standard input). Default: the report's, or Table 3.
    #[arg(long, value_name = "FILE.toml")]
    thresholds: Option<PathBuf>,
    /// Write the diagnosis as JSON (- for standard output).
    #[arg(long, value_name = "FILE.json")]
    json: Option<PathBuf>,
}

/// What a coefficients file or a diagnose report gives the rules.
struct Case {
    coefficients: Coefficients,
    evidence: Evidence,
    rules: Rules,
    thresholds: Thresholds,
}

pub fn run(args: ClassifyArgs) -> Result<ExitCode> {
    if args.input_count == Some(0) {
        bail!("--input-count must be at least 1");
    }
    let path = &args.coefficients;
    crate::settings::one_stdin(&[
        ("--coefficients", Some(path.as_path())),
        ("--thresholds", args.thresholds.as_deref()),
    ])?;
    if let Some(out) = &args.json {
        let inputs = Inputs::default().file(path);
        let inputs = match &args.thresholds {
            Some(t) => inputs.file(t),
            None => inputs,
        };
        inputs.check(&[("--json", out)])?;
    }
    let text = read_text(path)?;
    let value: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", path.display()))?;
    let mut case = read_case(value, args.input_count)
        .with_context(|| format!("{}: not a coefficients object", path.display()))?;
    if let Some(p) = &args.thresholds {
        case.thresholds = crate::settings::thresholds(p)?;
    }
    let diagnosis = case
        .rules
        .diagnose(&case.coefficients, &case.evidence, &case.thresholds)?;
    if let Some(out) = &args.json {
        let value = json!({ "diagnosis": diagnosis });
        write_atomic(out, serde_json::to_string_pretty(&value)?.as_bytes())?;
    }
    report(&render(&diagnosis), any_std([&args.json]));
    Ok(ExitCode::SUCCESS)
}

/// A coefficients object alone (the default rules, Table 3, `inputs` required), or a diagnose
/// report: its coefficients with the facts beside them, its evidence, rules, thresholds and
/// number of inputs.
fn read_case(value: Value, inputs: Option<usize>) -> Result<Case> {
    let Some(object) = value.get("coefficients").cloned() else {
        let coefficients: Coefficients = serde_json::from_value(value)?;
        let inputs = inputs.context("give --input-count (the file holds no report settings)")?;
        return Ok(Case {
            coefficients,
            evidence: Evidence::inputs(inputs),
            rules: Rules::default(),
            thresholds: Thresholds::default(),
        });
    };
    let mut object = object;
    if let Value::Object(map) = &mut object {
        for key in ["c_disrow_peak_row", "n_cc_healthy", "f_chg_median"] {
            if let Some(v) = value.get(key).filter(|v| !v.is_null()) {
                map.entry(key).or_insert_with(|| v.clone());
            }
        }
    }
    let coefficients: Coefficients = serde_json::from_value(object)?;
    let settings = value.get("settings");
    let inputs = match (inputs, settings.and_then(|s| s.get("inputs"))) {
        (Some(n), _) => n,
        (None, Some(n)) => serde_json::from_value(n.clone()).context("settings.inputs")?,
        (None, None) => bail!("give --input-count (the report has no settings.inputs)"),
    };
    let mut evidence = match value.get("evidence") {
        Some(e) => {
            let mut e = e.clone();
            if let Value::Object(map) = &mut e {
                map.insert("inputs".into(), json!(inputs));
            }
            serde_json::from_value::<Evidence>(e).context("evidence")?
        }
        None => Evidence::inputs(inputs),
    };
    evidence.inputs = inputs;
    let rules = match value.get("rules") {
        Some(r) => serde_json::from_value(r.clone()).context("rules")?,
        None => Rules::default(),
    };
    let thresholds = match settings.and_then(|s| s.pointer("/pipeline/thresholds")) {
        Some(t) => serde_json::from_value::<Thresholds>(t.clone())
            .context("settings.pipeline.thresholds")?
            .check()?,
        None => Thresholds::default(),
    };
    Ok(Case {
        coefficients,
        evidence,
        rules,
        thresholds,
    })
}

/// The verdict on one line, then the trace.
pub fn render(diagnosis: &Diagnosis) -> String {
    let mut s = format!("diagnosis: {diagnosis}\n");
    for line in &diagnosis.trace {
        s.push_str("  - ");
        s.push_str(line);
        s.push('\n');
    }
    s
}
