//! Reading test records from CSV files: a `time` column, inputs `u1..ur` and outputs `y1..ym`
//! (or named columns), one file per test, a directory per data set.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{CsvProblem, DataError, Result, Role};
use crate::limit::{LineLimited, MAX_HEADER_LINE, max_data_line};
use crate::{RecordSource, TestRecord};

/// Which columns hold the inputs and the outputs.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Columns {
    /// Input column names in input order; `None`: `u1`, `u2`, ... by number.
    pub inputs: Option<Vec<String>>,
    /// Output column names in output order; `None`: `y1`, `y2`, ... by number.
    pub outputs: Option<Vec<String>>,
}

impl std::fmt::Display for Columns {
    /// "inputs u1, u2, ... and outputs y1, y2, ..." or with the names given.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |names: &Option<Vec<String>>, prefix: &str| match names {
            Some(names) => names.join(", "),
            None => format!("{prefix}1, {prefix}2, ..."),
        };
        write!(
            f,
            "inputs {} and outputs {}",
            list(&self.inputs, "u"),
            list(&self.outputs, "y")
        )
    }
}

/// Rows read before the column vectors are sized for the whole file.
const SIZING_ROWS: usize = 256;

/// Relative tolerance on the spacing of the time column: every step within 0.1 % of the
/// median step.
pub const TIME_TOLERANCE: f64 = 1e-3;

/// A problem of `path`, at `line` when there is one.
fn problem(path: &Path, line: Option<u64>, problem: CsvProblem) -> DataError {
    DataError::Csv {
        path: path.to_path_buf(),
        line,
        problem,
    }
}

/// The positions of the time, input and output columns in a header.
struct Layout {
    time: usize,
    inputs: Vec<usize>,
    outputs: Vec<usize>,
}

/// Finds the time, input and output columns of a header (the header is line 1).
fn locate(headers: &csv::StringRecord, columns: &Columns) -> Result<Layout, CsvProblem> {
    let mut time = None;
    for (col, name) in headers.iter().enumerate() {
        let lower = name.to_ascii_lowercase();
        if (lower == "time" || lower == "t") && time.replace(col).is_some() {
            return Err(CsvProblem::TwoTimeColumns);
        }
    }
    let time = time.ok_or(CsvProblem::NoTimeColumn)?;
    let find = |role: Role, names: &Option<Vec<String>>| match names {
        Some(names) => named(headers, names, role),
        None => numbered(headers, role),
    };
    let inputs = find(Role::Input, &columns.inputs)?;
    let outputs = find(Role::Output, &columns.outputs)?;
    if let Some(c) = inputs.iter().chain(&outputs).find(|c| **c == time) {
        return Err(CsvProblem::TimeIsChannel {
            name: headers[*c].to_string(),
        });
    }
    let mut all: Vec<usize> = inputs.iter().chain(&outputs).copied().collect();
    all.sort();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(CsvProblem::InputAndOutput {
            name: headers[w[0]].to_string(),
        });
    }
    Ok(Layout {
        time,
        inputs,
        outputs,
    })
}

/// The columns named `names`, each of which must appear exactly once.
fn named(
    headers: &csv::StringRecord,
    names: &[String],
    role: Role,
) -> Result<Vec<usize>, CsvProblem> {
    if names.is_empty() {
        return Err(CsvProblem::NoneNamed { role });
    }
    if let Some((k, name)) = names
        .iter()
        .enumerate()
        .find(|(k, n)| names[..*k].contains(n))
    {
        let first = names.iter().position(|n| n == name).unwrap_or(0);
        return Err(CsvProblem::ListedTwice {
            name: name.clone(),
            role,
            positions: [first + 1, k + 1],
        });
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
                [] => Err(CsvProblem::NamedColumnAbsent {
                    name: n.clone(),
                    role,
                }),
                _ => Err(CsvProblem::NamedColumnRepeated {
                    name: n.clone(),
                    times: hits.len(),
                }),
            }
        })
        .collect()
}

/// The columns `u1, u2, ...` (or `y1, ...`), numbered from 1 without a gap, in number order.
fn numbered(headers: &csv::StringRecord, role: Role) -> Result<Vec<usize>, CsvProblem> {
    let prefix = role.prefix();
    let mut found: Vec<(usize, usize)> = headers
        .iter()
        .enumerate()
        .filter_map(|(col, name)| {
            let lower = name.to_ascii_lowercase();
            let k = lower.strip_prefix(prefix)?.parse::<usize>().ok()?;
            (k >= 1).then_some((k, col))
        })
        .collect();
    // `y５` (a full-width digit) reads as a channel to a person but not as a number.
    if let Some(name) = headers.iter().find(|name| {
        name.to_lowercase()
            .strip_prefix(prefix)
            .is_some_and(|rest| {
                !rest.is_empty()
                    && rest.chars().all(char::is_numeric)
                    && !rest.chars().all(|c| c.is_ascii_digit())
            })
    }) {
        return Err(CsvProblem::NumberNotAscii {
            name: name.to_string(),
        });
    }
    found.sort();
    if found.is_empty() {
        return Err(CsvProblem::NoNumberedColumns { role });
    }
    for (i, (k, _)) in found.iter().enumerate() {
        if *k != i + 1 {
            if i > 0 && found[i - 1].0 == *k {
                return Err(CsvProblem::NumberedColumnTwice { role, number: *k });
            }
            return Err(CsvProblem::NumberedColumnMissing {
                role,
                number: i + 1,
            });
        }
    }
    Ok(found.into_iter().map(|(_, c)| c).collect())
}

/// The CSV reader of one file, its lines bounded.
type Csv = csv::Reader<BufReader<LineLimited<File>>>;

/// Opens `path` for CSV reading after checking its first bytes: not empty, not binary, not
/// bare-CR line ends; a UTF-8 byte-order mark is skipped. Also returns the file's length.
fn open(path: &Path) -> Result<(Csv, u64)> {
    let unreadable = |error| DataError::Unreadable {
        path: path.to_path_buf(),
        error,
    };
    let file = File::open(path).map_err(unreadable)?;
    let file_len = file.metadata().map_or(0, |m| m.len());
    let mut buffered = BufReader::with_capacity(1 << 16, LineLimited::new(file, MAX_HEADER_LINE));
    let head = buffered.fill_buf().map_err(unreadable)?;
    let refuse = |p| Err(problem(path, None, p));
    if head.is_empty() {
        return refuse(CsvProblem::Empty);
    }
    if head.contains(&0) {
        return refuse(CsvProblem::Binary);
    }
    if head.contains(&b'\r') && !head.contains(&b'\n') {
        return refuse(CsvProblem::BareCr);
    }
    if head.starts_with(b"\xEF\xBB\xBF") {
        buffered.consume(3);
    }
    let reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .flexible(true)
        // Records end at LF only; the CR of a CRLF end is trimmed as whitespace. With the
        // default terminator the reader reports CRLF files' line numbers one line early.
        .terminator(csv::Terminator::Any(b'\n'))
        .from_reader(buffered);
    Ok((reader, file_len))
}

/// The line limit that was exceeded, if one was.
fn line_limit(reader: &Csv) -> Option<usize> {
    reader.get_ref().get_ref().exceeded()
}

/// The header's names, unquoted.
fn header(path: &Path, reader: &mut Csv) -> Result<csv::StringRecord> {
    let read = reader.headers().cloned();
    let headers = read.map_err(|e| {
        let p = match e.kind() {
            _ if line_limit(reader).is_some() => CsvProblem::LineTooLong {
                limit: MAX_HEADER_LINE,
            },
            csv::ErrorKind::Utf8 { .. } => CsvProblem::HeaderNotUtf8,
            _ => CsvProblem::Header {
                reason: e.to_string(),
            },
        };
        problem(path, Some(1), p)
    })?;
    reader
        .get_mut()
        .get_mut()
        .set_limit(max_data_line(headers.len()));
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
        return Err(problem(path, None, CsvProblem::Empty));
    }
    Ok(headers)
}

/// The columns read so far, and where blank lines shifted the rows against their lines.
struct Columnar {
    time: Vec<f64>,
    u: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    // Data row k sits on line k + 2 unless blank lines or quoted line breaks come before it;
    // each such shift is kept as (first row, extra lines) so the uniformity check, which needs
    // the whole time column, can still name a line without storing one per row.
    shifts: Vec<(usize, u64)>,
    /// The most decimal places a time stamp was printed with: the stamps are rounded to that.
    time_decimals: i32,
}

impl Columnar {
    /// The line of data row `k`.
    fn line_of(&self, k: usize) -> u64 {
        let extra = self
            .shifts
            .iter()
            .rev()
            .find(|s| s.0 <= k)
            .map_or(0, |s| s.1);
        k as u64 + 2 + extra
    }

    /// Reserves for the whole file from the bytes per row so far, so that the columns do not
    /// grow by doubling (which would need up to twice the record's memory).
    fn reserve(&mut self, bytes_so_far: u64, file_len: u64) {
        let per_row = bytes_so_far as f64 / self.time.len() as f64;
        let rows = (file_len as f64 / per_row * 1.02) as usize;
        let more = rows.saturating_sub(self.time.len());
        // A failed reservation (an absurd estimate) only means growing as usual.
        let _ = self.time.try_reserve_exact(more);
        for column in self.u.iter_mut().chain(self.y.iter_mut()) {
            let _ = column.try_reserve_exact(more);
        }
    }
}

/// The number in cell `col` of a row, which must be finite.
fn cell(
    record: &csv::ByteRecord,
    headers: &csv::StringRecord,
    col: usize,
) -> Result<f64, CsvProblem> {
    let column = || headers[col].to_string();
    let text =
        std::str::from_utf8(&record[col]).map_err(|_| CsvProblem::NotText { column: column() })?;
    let value: f64 = text.parse().map_err(|_| CsvProblem::NotANumber {
        column: column(),
        text: text.to_string(),
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CsvProblem::NonFinite {
            column: column(),
            text: text.to_string(),
        })
    }
}

/// Reads every data row into columns.
fn rows(
    path: &Path,
    reader: &mut Csv,
    headers: &csv::StringRecord,
    layout: &Layout,
    file_len: u64,
) -> Result<Columnar> {
    let mut data = Columnar {
        time: Vec::new(),
        u: vec![Vec::new(); layout.inputs.len()],
        y: vec![Vec::new(); layout.outputs.len()],
        shifts: Vec::new(),
        time_decimals: 0,
    };
    let mut record = csv::ByteRecord::new();
    let mut line: u64 = 1;
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                let p = match line_limit(reader) {
                    Some(limit) => CsvProblem::LineTooLong { limit },
                    None => csv_problem(&e),
                };
                return Err(problem(path, Some(line + 1), p));
            }
        }
        line = record.position().map_or(line + 1, |p| p.line());
        let at = |p| problem(path, Some(line), p);
        if record.len() == 1 && record[0].is_empty() {
            // A blank line.
            continue;
        }
        if record.len() != headers.len() {
            return Err(at(CsvProblem::FieldCount {
                expected: headers.len(),
                found: record.len(),
            }));
        }
        let t = cell(&record, headers, layout.time).map_err(at)?;
        data.time_decimals = data
            .time_decimals
            .max(printed_decimals(&record[layout.time]));
        if let Some(&previous) = data.time.last()
            && t <= previous
        {
            return Err(at(CsvProblem::TimeNotIncreasing { time: t, previous }));
        }
        if data.time.len() == SIZING_ROWS
            && let Some(pos) = record.position()
        {
            data.reserve(pos.byte(), file_len);
        }
        let extra = line.saturating_sub(data.time.len() as u64 + 2);
        if extra != data.shifts.last().map_or(0, |s| s.1) {
            data.shifts.push((data.time.len(), extra));
        }
        data.time.push(t);
        for (dst, &c) in data.u.iter_mut().zip(&layout.inputs) {
            dst.push(cell(&record, headers, c).map_err(at)?);
        }
        for (dst, &c) in data.y.iter_mut().zip(&layout.outputs) {
            dst.push(cell(&record, headers, c).map_err(at)?);
        }
    }
    Ok(data)
}

/// The decimal places a number was printed with (`0.000333` and `3.33e-4` both 6; `12` 0).
fn printed_decimals(text: &[u8]) -> i32 {
    let (mantissa, exponent) = match text.iter().position(|b| matches!(b, b'e' | b'E')) {
        Some(e) => (
            &text[..e],
            std::str::from_utf8(&text[e + 1..])
                .ok()
                .and_then(|x| x.parse::<i32>().ok())
                .unwrap_or(0),
        ),
        None => (text, 0),
    };
    let places = mantissa.iter().position(|&b| b == b'.').map_or(0, |dot| {
        mantissa[dot + 1..]
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .count()
    });
    (places as i32 - exponent).clamp(0, 400)
}

/// Time stamps rounded to a quantum coarser than this fraction of the step are not trusted to
/// show a uniform step within their rounding.
const COARSEST_QUANTUM: f64 = 0.01;

/// The step deviation a time column may show: [`TIME_TOLERANCE`] of the median step, or, for
/// stamps printed to a quantum q (one unit in their last place, at most 1 % of the step), q
/// itself: two stamps each rounded by up to q/2 differ from the true step by up to q. A 3 kHz
/// record printed to microseconds steps 333 and 334 us.
fn allowed_deviation(median: f64, decimals: i32) -> f64 {
    let quantum = 10f64.powi(-decimals);
    let relative = TIME_TOLERANCE * median;
    if quantum <= COARSEST_QUANTUM * median {
        relative.max(quantum * (1.0 + 1e-9))
    } else {
        relative
    }
}

/// The sample interval of a time column with at least two samples, which must step
/// uniformly: a row whose step is off the median by more than [`allowed_deviation`] is named.
fn interval(path: &Path, data: &Columnar) -> Result<f64> {
    let time = &data.time;
    let n = time.len();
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
    // Plus the rounding of the subtraction itself, which grows with the time stamps.
    let allowed = allowed_deviation(median, data.time_decimals)
        + 4.0 * f64::EPSILON * time[n - 1].abs().max(time[0].abs());
    for k in 1..n {
        let step = time[k] - time[k - 1];
        if (step - median).abs() > allowed {
            return Err(problem(
                path,
                Some(data.line_of(k)),
                CsvProblem::NotUniform { step, median },
            ));
        }
    }
    Ok((time[n - 1] - time[0]) / (n - 1) as f64)
}

/// Columns into a samples x columns matrix, each vector freed once copied: the peak stays one
/// column above the record's size.
pub(crate) fn to_matrix(n: usize, columns: Vec<Vec<f64>>) -> Mat<f64> {
    // Reserved, not zeroed: a column's pages are touched only when it is filled.
    let mut mat = Mat::<f64>::with_capacity(n, columns.len());
    mat.resize_with(n, 0, |_, _| 0.0);
    for (j, column) in columns.into_iter().enumerate() {
        mat.resize_with(n, j + 1, |k, _| column[k]);
    }
    mat
}

/// Reads one test. The sample interval comes from the time column, which must increase
/// uniformly (every step within 0.1 % of the median step, or within the rounding of the
/// printed time stamps when that is finer than 1 % of the step). A UTF-8 byte-order mark, CRLF line
/// ends, blank lines and quoted header names are accepted; every cell used must be a finite
/// number. Errors name the file, and the line where there is one.
///
/// The file is streamed: rows are parsed as they are read into one vector per column (sized
/// from the bytes per row of the first rows), and the vectors are moved into the matrices one
/// column at a time. Peak memory is the record plus its time column, about 1.14 times the
/// record for 8 channels (`cargo xtask bench-large-csv`), whatever the length of the file.
pub fn read_test(path: &Path, columns: &Columns, index: u64) -> Result<TestRecord> {
    let (mut reader, file_len) = open(path)?;
    let headers = header(path, &mut reader)?;
    let layout = locate(&headers, columns).map_err(|p| problem(path, Some(1), p))?;
    let data = rows(path, &mut reader, &headers, &layout, file_len)?;
    let n = data.time.len();
    if n < 2 {
        return Err(problem(path, None, CsvProblem::TooFewRows { rows: n }));
    }
    let dt = interval(path, &data)?;
    let Columnar { u, y, .. } = data;
    Ok(TestRecord {
        index,
        dt,
        inputs: to_matrix(n, u),
        outputs: to_matrix(n, y),
    })
}

/// The CSV reader's own complaint. The reader is flexible and reads bytes, so rows of another
/// length and non-UTF-8 cells reach [`rows`] and [`cell`], which name them; what is left is an
/// I/O failure in the middle of the file.
fn csv_problem(e: &csv::Error) -> CsvProblem {
    CsvProblem::Unparsable {
        reason: e.to_string(),
    }
}

/// The CSV files of a directory (sorted by name), read when asked for.
#[derive(Debug, Clone)]
pub struct CsvDirectory {
    files: Vec<PathBuf>,
    columns: Columns,
    hidden: usize,
}

impl CsvDirectory {
    /// Lists the `.csv` files of `dir`. Hidden files (a name starting with `.`, such as the
    /// `._test-001.csv` resource forks macOS leaves on shared drives) are skipped and counted.
    pub fn open(dir: &Path, columns: Columns) -> Result<Self> {
        let (files, hidden) = crate::listing::list_files(dir, &["csv"])?;
        if files.is_empty() {
            return Err(DataError::NoCsvFiles {
                path: dir.to_path_buf(),
            });
        }
        Ok(Self {
            files,
            columns,
            hidden,
        })
    }

    /// How many hidden `.csv` files were skipped.
    pub fn hidden_skipped(&self) -> usize {
        self.hidden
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

    fn load(&self, index: usize) -> Result<TestRecord> {
        let path = self.files.get(index).ok_or(DataError::NoTest {
            index,
            count: self.files.len(),
        })?;
        read_test(path, &self.columns, index as u64)
    }

    fn name(&self, index: usize) -> String {
        self.files.get(index).map_or_else(
            || format!("test {}", index + 1),
            |p| p.display().to_string(),
        )
    }
}
