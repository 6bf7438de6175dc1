//! Reading test records from delimited text: comma, semicolon, tab or whitespace separated,
//! a `time` column (or a sample interval given), inputs `u1..ur` and outputs `y1..ym` (or named
//! columns), one file per test.

mod columns;
mod rows;
mod time;

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{CsvProblem, DataError, Result};
use crate::limit::{LineLimited, MAX_HEADER_LINE, max_data_line};
use crate::{Delimiter, ReadOptions, TestRecord};

pub use time::TIME_TOLERANCE;
pub(crate) use time::{same_step, uniform_step};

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

/// A text file being read: its path, and the lines skipped before the header, which every
/// line a problem names is counted after.
#[derive(Clone, Copy)]
pub(super) struct Place<'a> {
    pub path: &'a Path,
    pub skipped: u64,
}

impl Place<'_> {
    /// A problem of the file, at `line` (counted from the header as line 1) when there is one.
    pub fn fail(&self, line: Option<u64>, problem: CsvProblem) -> DataError {
        DataError::Csv {
            path: self.path.to_path_buf(),
            line: line.map(|l| l + self.skipped),
            problem,
        }
    }
}

/// The lines of one file, bounded in length.
pub(super) type Lines = BufReader<LineLimited<File>>;

/// A text file opened for reading: the reader (at the header), the delimiter, the file's
/// length and where it is.
struct Opened<'a> {
    reader: Lines,
    delimiter: Delimiter,
    file_len: u64,
    place: Place<'a>,
}

/// Opens `path` after checking its first bytes (not empty, not binary, not bare-CR line ends;
/// a UTF-8 byte-order mark is skipped), skips `options.skip_rows` lines and finds the
/// delimiter from the header line unless one is given.
fn open<'a>(path: &'a Path, options: &ReadOptions) -> Result<Opened<'a>> {
    let unreadable = |error| DataError::Unreadable {
        path: path.to_path_buf(),
        error,
    };
    let mut place = Place { path, skipped: 0 };
    let file = File::open(path).map_err(unreadable)?;
    let file_len = file.metadata().map_or(0, |m| m.len());
    let mut buffered = BufReader::with_capacity(1 << 16, LineLimited::new(file, MAX_HEADER_LINE));
    let head = buffered.fill_buf().map_err(unreadable)?;
    let refuse = |p| Err(place.fail(None, p));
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
    let mut line = Vec::new();
    for _ in 0..options.skip_rows {
        line.clear();
        let read = buffered.read_until(b'\n', &mut line).map_err(|error| {
            match buffered.get_ref().exceeded() {
                Some(limit) => {
                    place.fail(Some(place.skipped + 1), CsvProblem::LineTooLong { limit })
                }
                None => unreadable(error),
            }
        })?;
        if read == 0 {
            return Err(place.fail(
                None,
                CsvProblem::SkippedEverything {
                    skipped: place.skipped,
                },
            ));
        }
        place.skipped += 1;
    }
    let head = buffered.fill_buf().map_err(unreadable)?;
    let first = &head[..memchr::memchr(b'\n', head).unwrap_or(head.len())];
    let delimiter = options
        .delimiter
        .or_else(|| Delimiter::detect(&String::from_utf8_lossy(first)))
        .unwrap_or(Delimiter::Comma);
    Ok(Opened {
        reader: buffered,
        delimiter,
        file_len,
        place,
    })
}

/// The line limit that was exceeded, if one was.
pub(super) fn line_limit(reader: &Lines) -> Option<usize> {
    reader.get_ref().exceeded()
}

/// Reads the next line into `line` (cleared first): its length, 0 at the end of the file.
/// `at` is the line's number, which a problem names.
pub(super) fn next_line(
    reader: &mut Lines,
    line: &mut Vec<u8>,
    place: Place,
    at: u64,
) -> Result<usize> {
    line.clear();
    reader.read_until(b'\n', line).map_err(|e| {
        let p = match line_limit(reader) {
            Some(limit) => CsvProblem::LineTooLong { limit },
            None => CsvProblem::Unparsable {
                reason: e.to_string(),
            },
        };
        place.fail(Some(at), p)
    })
}

/// The header's names, unquoted (runs of the delimiter collapsed when it is whitespace), and
/// its line: the first line that is not blank.
fn header(opened: &mut Opened) -> Result<(csv::StringRecord, u64)> {
    let place = opened.place;
    let mut line = Vec::new();
    let mut number = 0;
    loop {
        number += 1;
        if next_line(&mut opened.reader, &mut line, place, number)? == 0 {
            return Err(place.fail(None, CsvProblem::Empty));
        }
        if !line.trim_ascii().is_empty() {
            break;
        }
    }
    let mut names = csv::StringRecord::new();
    csv::ReaderBuilder::new()
        .has_headers(false)
        .delimiter(opened.delimiter.byte())
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(line.trim_ascii_end())
        .read_record(&mut names)
        .map_err(|e| {
            let p = match e.kind() {
                csv::ErrorKind::Utf8 { .. } => CsvProblem::HeaderNotUtf8,
                _ => CsvProblem::Header {
                    reason: e.to_string(),
                },
            };
            place.fail(Some(number), p)
        })?;
    opened
        .reader
        .get_mut()
        .set_limit(max_data_line(names.len()));
    let collapse = opened.delimiter == Delimiter::Whitespace;
    // `"u1"` stays quoted when a space precedes the quote; such names are meant unquoted.
    let headers: csv::StringRecord = names
        .iter()
        .flat_map(|h| rows::split_whitespace_field(h.as_bytes(), collapse))
        .map(|h| {
            let h = std::str::from_utf8(h).unwrap_or_default();
            h.strip_prefix('"')
                .and_then(|h| h.strip_suffix('"'))
                .map_or(h, str::trim)
        })
        .collect();
    if headers.iter().all(|h| h.is_empty()) {
        return Err(place.fail(None, CsvProblem::Empty));
    }
    Ok((headers, number))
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

/// Reads one test of delimited text. The delimiter is the one given or the one that splits
/// the header line into the most fields; with any delimiter but the comma, a comma inside a
/// number is its decimal separator. The sample interval comes from the time column, which must
/// increase uniformly (every step within 0.1 % of the median step, or within the rounding of
/// the printed time stamps when that is finer than 1 % of the step), or from `options.dt`
/// when the file has no time column; given both, they must agree. A UTF-8 byte-order mark,
/// CRLF line ends, blank lines and quoted header names are accepted; every cell used must be a
/// finite number. Errors name the file, and the line where there is one (counting the lines
/// skipped before the header).
///
/// The file is streamed: rows are parsed as they are read into one vector per column (sized
/// from the bytes per row of the first rows), and the vectors are moved into the matrices one
/// column at a time. Peak memory is the record plus its time column, about 1.14 times the
/// record for 8 channels (`cargo xtask bench-large-csv`), whatever the length of the file.
pub(crate) fn read_text(path: &Path, options: &ReadOptions, index: u64) -> Result<TestRecord> {
    let mut opened = open(path, options)?;
    let (headers, header_line) = header(&mut opened)?;
    let place = opened.place;
    let layout = columns::locate(&headers, &options.columns, options.dt.is_some())
        .map_err(|p| place.fail(Some(header_line), p))?;
    let format = rows::Cells {
        delimiter: opened.delimiter,
        decimal_comma: opened.delimiter != Delimiter::Comma,
    };
    let data = rows::rows(
        &mut opened.reader,
        place,
        (&headers, header_line),
        &layout,
        format,
        opened.file_len,
    )?;
    let n = data.samples();
    if n < 2 {
        return Err(place.fail(None, CsvProblem::TooFewRows { rows: n }));
    }
    let dt = match (layout.time, options.dt) {
        (Some(_), given) => {
            let found = uniform_step(&data.time, data.time_decimals)
                .map_err(|(k, p)| place.fail(Some(data.line_of(k)), p))?;
            match given {
                Some(given) if !same_step(found, given) => {
                    return Err(
                        place.fail(None, CsvProblem::IntervalDisagrees { file: found, given })
                    );
                }
                _ => found,
            }
        }
        (None, Some(dt)) => dt,
        (None, None) => return Err(place.fail(Some(header_line), CsvProblem::NoTimeColumn)),
    };
    let rows::Columnar { u, y, .. } = data;
    Ok(TestRecord {
        index,
        dt,
        inputs: to_matrix(n, u),
        outputs: to_matrix(n, y),
    })
}
