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

/// Rows read before the column vectors are sized for the whole file.
const SIZING_ROWS: usize = 256;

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
                    [] => Err(err(format!(
                        "no column `{}` (named as an {what})",
                        shown(n)
                    ))),
                    _ => Err(err(format!(
                        "column `{}` appears {} times",
                        shown(n),
                        hits.len()
                    ))),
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
            shown(&headers[*c])
        )));
    }
    let mut all: Vec<usize> = inputs.iter().chain(&outputs).copied().collect();
    all.sort();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(err(format!(
            "column `{}` is both an input and an output",
            shown(&headers[w[0]])
        )));
    }
    Ok((time, inputs, outputs))
}

/// Reads one test. The sample interval comes from the time column, which must increase
/// uniformly (every step within 0.1 % of the median step). A UTF-8 byte-order mark, CRLF line
/// ends, blank lines and quoted header names are accepted; every cell used must be a finite
/// number. Errors name the file, and the line where there is one.
///
/// The file is streamed: rows are parsed as they are read into one vector per column (sized
/// from the bytes per row of the first rows), and the vectors are moved into the matrices one
/// column at a time. Peak memory is the record plus its time column, about 1.14 times the
/// record for 8 channels (`cargo xtask bench-large-csv`), whatever the length of the file.
pub fn read_test(path: &Path, columns: &Columns, index: u64) -> Result<TestRecord> {
    use std::io::{BufRead, BufReader};
    let file = std::fs::File::open(path)
        .map_err(|e| data_error(path, None, format!("cannot read: {e}")))?;
    let file_len = file.metadata().map_or(0, |m| m.len());
    let mut buffered = BufReader::with_capacity(1 << 16, file);
    let head = buffered
        .fill_buf()
        .map_err(|e| data_error(path, None, format!("cannot read: {e}")))?;
    if head.is_empty() {
        return Err(data_error(path, None, "the file is empty"));
    }
    if head.contains(&0) {
        return Err(data_error(
            path,
            None,
            "the file holds binary data (NUL bytes), not CSV text",
        ));
    }
    if head.contains(&b'\r') && !head.contains(&b'\n') {
        return Err(data_error(
            path,
            None,
            "lines end in a bare CR (old Mac style); convert them to LF or CRLF",
        ));
    }
    if head.starts_with(b"\xEF\xBB\xBF") {
        buffered.consume(3);
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .flexible(true)
        // Records end at LF only; the CR of a CRLF end is trimmed as whitespace. With the
        // default terminator the reader reports CRLF files' line numbers one line early.
        .terminator(csv::Terminator::Any(b'\n'))
        .from_reader(buffered);
    let headers = match reader.headers() {
        Ok(h) => h.clone(),
        Err(e) => {
            let reason = match e.kind() {
                csv::ErrorKind::Utf8 { .. } => {
                    "the header is not UTF-8 text (is this a CSV file?)".to_string()
                }
                _ => format!("cannot read the header: {e}"),
            };
            return Err(data_error(path, Some(1), reason));
        }
    };
    // `"u1"` stays quoted when a space precedes the quote; such names are meant unquoted.
    let headers: csv::StringRecord = headers
        .iter()
        .map(|h| {
            h.strip_prefix('"')
                .and_then(|h| h.strip_suffix('"'))
                .map_or(h, str::trim)
        })
        .collect();
    if headers.iter().all(|h| h.is_empty()) {
        return Err(data_error(path, None, "the file is empty"));
    }
    let (time_col, inputs, outputs) = locate(path, &headers, columns)?;
    let mut time = Vec::new();
    let mut u: Vec<Vec<f64>> = vec![Vec::new(); inputs.len()];
    let mut y: Vec<Vec<f64>> = vec![Vec::new(); outputs.len()];
    let mut record = csv::ByteRecord::new();
    let mut line: u64 = 1;
    // Data row k sits on line k + 2 unless blank lines or quoted line breaks come before it;
    // each such shift is kept as (first row, extra lines) so the uniformity check, which needs
    // the whole time column, can still name a line without storing one per row.
    let mut shifts: Vec<(usize, u64)> = Vec::new();
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(data_error(path, Some(line + 1), csv_reason(&e))),
        }
        line = record.position().map_or(line + 1, |p| p.line());
        if record.len() == 1 && record[0].is_empty() {
            // A blank line.
            continue;
        }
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
            let bytes = &record[col];
            let text = std::str::from_utf8(bytes).map_err(|_| {
                data_error(
                    path,
                    Some(line),
                    format!(
                        "column `{}` holds bytes that are not text",
                        shown(&headers[col])
                    ),
                )
            })?;
            let value: f64 = text.parse().map_err(|_| {
                data_error(
                    path,
                    Some(line),
                    format!(
                        "column `{}` holds '{}', not a number",
                        shown(&headers[col]),
                        shown(text)
                    ),
                )
            })?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(data_error(
                    path,
                    Some(line),
                    format!("column `{}` holds {}", shown(&headers[col]), shown(text)),
                ))
            }
        };
        let t = cell(time_col)?;
        if let Some(&previous) = time.last()
            && t <= previous
        {
            return Err(data_error(
                path,
                Some(line),
                format!("the time column does not increase: {t} s after {previous} s"),
            ));
        }
        if time.len() == SIZING_ROWS {
            // Reserve for the whole file from the bytes per row so far, so that the columns do
            // not grow by doubling (which would need up to twice the record's memory).
            if let Some(pos) = record.position() {
                let per_row = pos.byte() as f64 / SIZING_ROWS as f64;
                let rows = (file_len as f64 / per_row * 1.02) as usize;
                let more = rows.saturating_sub(time.len());
                // A failed reservation (an absurd estimate) only means growing as usual.
                let _ = time.try_reserve_exact(more);
                for column in u.iter_mut().chain(y.iter_mut()) {
                    let _ = column.try_reserve_exact(more);
                }
            }
        }
        let extra = line.saturating_sub(time.len() as u64 + 2);
        if extra != shifts.last().map_or(0, |s| s.1) {
            shifts.push((time.len(), extra));
        }
        time.push(t);
        for (dst, &c) in u.iter_mut().zip(&inputs) {
            dst.push(cell(c)?);
        }
        for (dst, &c) in y.iter_mut().zip(&outputs) {
            dst.push(cell(c)?);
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
    // The median step is the reference, so one gap or doubled sample is reported where it
    // is rather than shifting the mean and condemning every row. Up to 65,536 evenly spread
    // steps give the median without another column's worth of memory on long files.
    let stride = (n - 1).div_ceil(1 << 16);
    let mut steps: Vec<f64> = (1..n)
        .step_by(stride)
        .map(|k| time[k] - time[k - 1])
        .collect();
    let middle = steps.len() / 2;
    let median = *steps.select_nth_unstable_by(middle, f64::total_cmp).1;
    drop(steps);
    for k in 1..n {
        let step = time[k] - time[k - 1];
        if (step - median).abs() > TIME_TOLERANCE * median {
            let extra = shifts.iter().rev().find(|s| s.0 <= k).map_or(0, |s| s.1);
            return Err(data_error(
                path,
                Some(k as u64 + 2 + extra),
                format!(
                    "the time column is not uniform: a step of {step} s where the median step is {median} s"
                ),
            ));
        }
    }
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    drop(time);
    // Column by column, each vector freed once copied: the peak stays one column above the
    // record's size.
    let to_matrix = |columns: Vec<Vec<f64>>| {
        // Reserved, not zeroed: a column's pages are touched only when it is filled.
        let mut mat = Mat::<f64>::with_capacity(n, columns.len());
        mat.resize_with(n, 0, |_, _| 0.0);
        for (j, column) in columns.into_iter().enumerate() {
            mat.resize_with(n, j + 1, |k, _| column[k]);
        }
        mat
    };
    let inputs = to_matrix(u);
    let outputs = to_matrix(y);
    Ok(TestRecord {
        index,
        dt,
        inputs,
        outputs,
    })
}

/// A cell as an error message shows it: on one line, at most 40 characters.
fn shown(text: &str) -> String {
    let mut out: String = text.chars().take(40).flat_map(char::escape_debug).collect();
    if text.chars().count() > 40 {
        out.push_str("...");
    }
    out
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
