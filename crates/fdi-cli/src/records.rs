//! Reading test records from CSV files: a `time` column, inputs `u1..ur`, outputs `y1..ym`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use faer::Mat;

/// One test read from a CSV file.
#[derive(Debug, Clone)]
pub struct TestData {
    /// Where it came from.
    pub path: PathBuf,
    /// Sample interval (s), from the time column.
    pub dt: f64,
    /// Commands, samples x inputs (columns u1..ur in order).
    pub inputs: Mat<f64>,
    /// Measurements, samples x outputs (columns y1..ym in order).
    pub outputs: Mat<f64>,
}

/// Relative tolerance on the spacing of the time column.
const TIME_TOLERANCE: f64 = 1e-3;

/// Reads a record. Columns are found by header name: `time`, `u<k>` and `y<k>` (numbered from 1,
/// in any column order); other columns are ignored.
pub fn read_test(path: &Path) -> Result<TestData> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = std::str::from_utf8(bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes)).map_err(
        |e| {
            anyhow!(
                "{}: not UTF-8 text (byte {})",
                path.display(),
                e.valid_up_to()
            )
        },
    )?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .with_context(|| format!("{}: cannot read the header line", path.display()))?
        .clone();
    let where_ = |line: u64| format!("{}:{line}", path.display());
    let mut time_col = None;
    let mut inputs: Vec<(usize, usize)> = Vec::new();
    let mut outputs: Vec<(usize, usize)> = Vec::new();
    for (col, name) in headers.iter().enumerate() {
        let lower = name.to_ascii_lowercase();
        let numbered = |prefix: char| -> Option<usize> {
            lower
                .strip_prefix(prefix)?
                .parse::<usize>()
                .ok()
                .filter(|k| *k >= 1)
        };
        if lower == "time" || lower == "t" {
            if time_col.replace(col).is_some() {
                bail!("{}: the header has two time columns", where_(1));
            }
        } else if let Some(k) = numbered('u') {
            inputs.push((k, col));
        } else if let Some(k) = numbered('y') {
            outputs.push((k, col));
        }
    }
    let Some(time_col) = time_col else {
        bail!("{}: no `time` column in the header", where_(1));
    };
    for (what, list) in [("input", &mut inputs), ("output", &mut outputs)] {
        list.sort();
        let prefix = if what == "input" { 'u' } else { 'y' };
        if list.is_empty() {
            bail!(
                "{}: no {what} columns ({prefix}1, {prefix}2, ...) in the header",
                where_(1)
            );
        }
        for (i, (k, _)) in list.iter().enumerate() {
            if *k != i + 1 {
                if i > 0 && list[i - 1].0 == *k {
                    bail!("{}: column {prefix}{k} appears twice", where_(1));
                }
                bail!("{}: column {prefix}{} is missing", where_(1), i + 1);
            }
        }
    }
    let (r, m) = (inputs.len(), outputs.len());
    let mut time = Vec::new();
    let mut u = Vec::new();
    let mut y = Vec::new();
    for (row, result) in reader.records().enumerate() {
        let line = row as u64 + 2;
        let record = result.map_err(|e| anyhow!("{}: {}", where_(line), csv_reason(&e)))?;
        let cell = |col: usize| -> Result<f64> {
            let text = record.get(col).unwrap_or("");
            let value: f64 = text.parse().map_err(|_| {
                anyhow!(
                    "{}: column `{}` holds '{text}', not a number",
                    where_(line),
                    &headers[col]
                )
            })?;
            if !value.is_finite() {
                bail!("{}: column `{}` holds {text}", where_(line), &headers[col]);
            }
            Ok(value)
        };
        time.push(cell(time_col)?);
        for &(_, col) in &inputs {
            u.push(cell(col)?);
        }
        for &(_, col) in &outputs {
            y.push(cell(col)?);
        }
    }
    let n = time.len();
    if n < 2 {
        bail!(
            "{}: {n} data rows; a test needs at least 2 samples",
            path.display()
        );
    }
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        bail!("{}: the time column does not increase", path.display());
    }
    for k in 1..n {
        let step = time[k] - time[k - 1];
        if (step - dt).abs() > TIME_TOLERANCE * dt {
            bail!(
                "{}: the time column is not uniform: step {step} s to this row, {dt} s on average",
                where_(k as u64 + 2)
            );
        }
    }
    Ok(TestData {
        path: path.to_path_buf(),
        dt,
        inputs: Mat::from_fn(n, r, |k, j| u[k * r + j]),
        outputs: Mat::from_fn(n, m, |k, i| y[k * m + i]),
    })
}

fn csv_reason(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields where the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
        _ => e.to_string(),
    }
}
