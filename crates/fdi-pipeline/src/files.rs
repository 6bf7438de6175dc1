//! Test records in CSV files: a `time` column, inputs `u1..ur` and outputs `y1..ym` (or named
//! columns), one file per test, a directory per data set.

use std::path::{Path, PathBuf};

use faer::Mat;
use fdi_structure::TestRecord;
use serde::{Deserialize, Serialize};

use crate::RecordSource;
use crate::error::{PipelineError, Result};

/// Which columns hold the inputs and the outputs.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Columns {
    /// Input column names in input order; `None`: `u1`, `u2`, ... by number.
    pub inputs: Option<Vec<String>>,
    /// Output column names in output order; `None`: `y1`, `y2`, ... by number.
    pub outputs: Option<Vec<String>>,
}

/// Relative tolerance on the spacing of the time column.
pub const TIME_TOLERANCE: f64 = 1e-3;

fn data_error(path: &Path, line: Option<u64>, message: impl Into<String>) -> PipelineError {
    PipelineError::Data(match line {
        Some(l) => format!("{}:{l}: {}", path.display(), message.into()),
        None => format!("{}: {}", path.display(), message.into()),
    })
}

/// Finds the time, input and output columns of a header.
fn locate(
    path: &Path,
    headers: &csv::StringRecord,
    columns: &Columns,
) -> Result<(usize, Vec<usize>, Vec<usize>)> {
    let err = |m: String| data_error(path, Some(1), m);
    let mut time = None;
    for (col, name) in headers.iter().enumerate() {
        let lower = name.to_ascii_lowercase();
        if (lower == "time" || lower == "t") && time.replace(col).is_some() {
            return Err(err("the header has two time columns".into()));
        }
    }
    let time = time.ok_or_else(|| err("no `time` column in the header".into()))?;
    let named = |names: &[String], what: &str| -> Result<Vec<usize>> {
        if names.is_empty() {
            return Err(err(format!("no {what} columns were named")));
        }
        names
            .iter()
            .map(|n| {
                let hits: Vec<usize> = headers
                    .iter()
                    .enumerate()
                    .filter(|(_, h)| h == n)
                    .map(|(i, _)| i)
                    .collect();
                match hits[..] {
                    [i] => Ok(i),
                    [] => Err(err(format!("no column `{n}` (named as an {what})"))),
                    _ => Err(err(format!("column `{n}` appears {} times", hits.len()))),
                }
            })
            .collect()
    };
    let numbered = |prefix: char, what: &str| -> Result<Vec<usize>> {
        let mut found: Vec<(usize, usize)> = headers
            .iter()
            .enumerate()
            .filter_map(|(col, name)| {
                let lower = name.to_ascii_lowercase();
                let k = lower.strip_prefix(prefix)?.parse::<usize>().ok()?;
                (k >= 1).then_some((k, col))
            })
            .collect();
        found.sort();
        if found.is_empty() {
            return Err(err(format!(
                "no {what} columns ({prefix}1, {prefix}2, ...) in the header"
            )));
        }
        for (i, (k, _)) in found.iter().enumerate() {
            if *k != i + 1 {
                if i > 0 && found[i - 1].0 == *k {
                    return Err(err(format!("column {prefix}{k} appears twice")));
                }
                return Err(err(format!("column {prefix}{} is missing", i + 1)));
            }
        }
        Ok(found.into_iter().map(|(_, c)| c).collect())
    };
    let inputs = match &columns.inputs {
        Some(names) => named(names, "input")?,
        None => numbered('u', "input")?,
    };
    let outputs = match &columns.outputs {
        Some(names) => named(names, "output")?,
        None => numbered('y', "output")?,
    };
    if let Some(c) = inputs.iter().chain(&outputs).find(|c| **c == time) {
        return Err(err(format!(
            "column `{}` cannot be both time and a channel",
            &headers[*c]
        )));
    }
    let mut all: Vec<usize> = inputs.iter().chain(&outputs).copied().collect();
    all.sort();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(err(format!(
            "column `{}` is both an input and an output",
            &headers[w[0]]
        )));
    }
    Ok((time, inputs, outputs))
}

/// Reads one test. The sample interval comes from the time column, which must increase
/// uniformly (within 0.1 % of the mean step). A UTF-8 byte-order mark and CRLF line ends are
/// accepted; every cell used must be a finite number.
pub fn read_test(path: &Path, columns: &Columns, index: u64) -> Result<TestRecord> {
    let bytes =
        std::fs::read(path).map_err(|e| data_error(path, None, format!("cannot read: {e}")))?;
    let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    let text = std::str::from_utf8(body).map_err(|e| {
        data_error(
            path,
            None,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.valid_up_to()
            ),
        )
    })?;
    if text.trim().is_empty() {
        return Err(data_error(path, None, "the file is empty"));
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| data_error(path, Some(1), format!("cannot read the header: {e}")))?
        .clone();
    let (time_col, inputs, outputs) = locate(path, &headers, columns)?;
    let (r, m) = (inputs.len(), outputs.len());
    let mut time = Vec::new();
    let mut u = Vec::new();
    let mut y = Vec::new();
    let mut record = csv::StringRecord::new();
    let mut row: u64 = 0;
    loop {
        let line = row + 2;
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(data_error(path, Some(line), csv_reason(&e))),
        }
        row += 1;
        if record.len() != headers.len() {
            return Err(data_error(
                path,
                Some(line),
                format!(
                    "{} fields where the header has {}",
                    record.len(),
                    headers.len()
                ),
            ));
        }
        let cell = |col: usize| -> Result<f64> {
            let text = &record[col];
            let value: f64 = text.parse().map_err(|_| {
                data_error(
                    path,
                    Some(line),
                    format!("column `{}` holds '{text}', not a number", &headers[col]),
                )
            })?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(data_error(
                    path,
                    Some(line),
                    format!("column `{}` holds {text}", &headers[col]),
                ))
            }
        };
        time.push(cell(time_col)?);
        for &c in &inputs {
            u.push(cell(c)?);
        }
        for &c in &outputs {
            y.push(cell(c)?);
        }
    }
    let n = time.len();
    if n < 2 {
        return Err(data_error(
            path,
            None,
            format!("{n} data rows; a test needs at least 2 samples"),
        ));
    }
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err(data_error(path, None, "the time column does not increase"));
    }
    for k in 1..n {
        let step = time[k] - time[k - 1];
        if (step - dt).abs() > TIME_TOLERANCE * dt {
            let what = if step <= 0.0 {
                "does not increase"
            } else {
                "is not uniform"
            };
            return Err(data_error(
                path,
                Some(k as u64 + 2),
                format!("the time column {what}: step {step} s to this row, {dt} s on average"),
            ));
        }
    }
    Ok(TestRecord {
        index,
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

/// The CSV files of a directory (sorted by name), read when asked for.
#[derive(Debug, Clone)]
pub struct CsvDirectory {
    dir: PathBuf,
    files: Vec<PathBuf>,
    columns: Columns,
}

impl CsvDirectory {
    /// Lists the `.csv` files of `dir`.
    pub fn open(dir: &Path, columns: Columns) -> Result<Self> {
        let entries = std::fs::read_dir(dir).map_err(|e| {
            PipelineError::Data(format!("{}: cannot read the directory: {e}", dir.display()))
        })?;
        let mut files = Vec::new();
        for entry in entries {
            let entry =
                entry.map_err(|e| PipelineError::Data(format!("{}: {e}", dir.display())))?;
            let path = entry.path();
            let is_csv = path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
            if is_csv && path.is_file() {
                files.push(path);
            }
        }
        files.sort();
        if files.is_empty() {
            return Err(PipelineError::Data(format!(
                "{}: no .csv files in the directory",
                dir.display()
            )));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            files,
            columns,
        })
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The files, in test order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }
}

impl RecordSource for CsvDirectory {
    fn len(&self) -> usize {
        self.files.len()
    }

    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
        let path = self
            .files
            .get(index)
            .ok_or_else(|| format!("no test {}", index + 1))?;
        read_test(path, &self.columns, index as u64).map_err(|e| e.to_string())
    }

    fn name(&self, index: usize) -> String {
        self.files.get(index).map_or_else(
            || format!("test {}", index + 1),
            |p| p.display().to_string(),
        )
    }
}
