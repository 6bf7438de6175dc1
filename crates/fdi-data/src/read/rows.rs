//! The data rows of a text file, parsed into one vector per column as they stream by.

use super::columns::Layout;
use super::time::printed_decimals;
use super::{Lines, Place, next_line};
use crate::Delimiter;
use crate::error::{CsvProblem, Result};

/// Rows read before the column vectors are sized for the whole file.
const SIZING_ROWS: usize = 256;

/// The longest cell whose decimal comma is replaced in a copy on the stack (longer ones, which
/// only a writer of every digit of a subnormal prints, go through the heap).
const DECIMAL_COMMA_CELL: usize = 64;

/// How cells are split and read.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cells {
    /// The delimiter (`Whitespace`: runs of spaces and tabs are one delimiter).
    pub delimiter: Delimiter,
    /// A comma inside a number is its decimal separator (any delimiter but the comma).
    pub decimal_comma: bool,
}

/// The columns read so far, and where blank lines shifted the rows against their lines.
pub(super) struct Columnar {
    /// The time column (empty when the file has none).
    pub time: Vec<f64>,
    pub u: Vec<Vec<f64>>,
    pub y: Vec<Vec<f64>>,
    /// Data rows read.
    rows: usize,
    // Data row k sits on line k + 2 unless blank lines or quoted line breaks come before it;
    // each such shift is kept as (first row, extra lines) so the uniformity check, which needs
    // the whole time column, can still name a line without storing one per row.
    shifts: Vec<(usize, u64)>,
    /// The most decimal places a time stamp was printed with: the stamps are rounded to that.
    pub time_decimals: i32,
}

impl Columnar {
    /// The data rows read.
    pub fn samples(&self) -> usize {
        self.rows
    }

    /// The line of data row `k`.
    pub fn line_of(&self, k: usize) -> u64 {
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
    fn reserve(&mut self, bytes_so_far: u64, file_len: u64, timed: bool) {
        let per_row = bytes_so_far as f64 / self.rows as f64;
        let rows = (file_len as f64 / per_row * 1.02) as usize;
        let more = rows.saturating_sub(self.rows);
        // A failed reservation (an absurd estimate) only means growing as usual.
        if timed {
            let _ = self.time.try_reserve_exact(more);
        }
        for column in self.u.iter_mut().chain(self.y.iter_mut()) {
            let _ = column.try_reserve_exact(more);
        }
    }
}

/// The fields of one delimited field: itself, or, when runs of whitespace delimit, its
/// non-empty tab-separated parts (a space-split field of a run is empty).
pub(super) fn split_whitespace_field(field: &[u8], collapse: bool) -> Vec<&[u8]> {
    if collapse {
        field
            .split(|&b| b == b'\t')
            .map(<[u8]>::trim_ascii)
            .filter(|f| !f.is_empty())
            .collect()
    } else {
        vec![field]
    }
}

/// The number in `bytes`, which must be finite; `column` names it in a complaint.
fn number_in(bytes: &[u8], decimal_comma: bool, column: &str) -> Result<f64, CsvProblem> {
    let bytes = bytes.trim_ascii();
    let parsed = if decimal_comma && bytes.contains(&b',') {
        let point = |b: &u8| if *b == b',' { b'.' } else { *b };
        if bytes.len() <= DECIMAL_COMMA_CELL {
            let mut copy = [0u8; DECIMAL_COMMA_CELL];
            for (dst, src) in copy.iter_mut().zip(bytes) {
                *dst = point(src);
            }
            fast_float2::parse::<f64, _>(&copy[..bytes.len()])
        } else {
            fast_float2::parse::<f64, _>(bytes.iter().map(point).collect::<Vec<u8>>())
        }
    } else {
        fast_float2::parse::<f64, _>(bytes)
    };
    let text = || std::str::from_utf8(bytes).map(str::to_string);
    match parsed {
        Ok(value) if value.is_finite() => Ok(value),
        Ok(_) => Err(CsvProblem::NonFinite {
            column: column.to_string(),
            text: text().unwrap_or_default(),
        }),
        Err(_) => Err(match text() {
            Ok(text) => CsvProblem::NotANumber {
                column: column.to_string(),
                text,
            },
            Err(_) => CsvProblem::NotText {
                column: column.to_string(),
            },
        }),
    }
}

/// The cells of a line as byte ranges into `text` (the line, or for a line with quotes its
/// fields unquoted by the CSV parser into `unquoted`).
struct Row {
    /// The cells' text.
    unquoted: Vec<u8>,
    /// Whether the cells are ranges of `unquoted` rather than of the line.
    quoted: bool,
    ranges: Vec<(usize, usize)>,
}

impl Row {
    fn new(columns: usize) -> Self {
        Self {
            unquoted: Vec::new(),
            quoted: false,
            ranges: Vec::with_capacity(columns),
        }
    }

    /// Splits `line` at `delimiter`. Data rows rarely hold a quote; one that does goes through
    /// the CSV parser, so that quoted cells may hold the delimiter.
    fn split(&mut self, line: &[u8], delimiter: Delimiter) {
        self.ranges.clear();
        self.quoted = false;
        if delimiter == Delimiter::Whitespace {
            self.quoted = memchr::memchr(b'"', line).is_some();
            if self.quoted {
                self.unquote(line, delimiter);
                return;
            }
            let mut start = 0;
            for field in line.split(|&b| b == b' ' || b == b'\t') {
                if !field.trim_ascii().is_empty() {
                    self.ranges.push((start, start + field.len()));
                }
                start += field.len() + 1;
            }
            return;
        }
        // One vectorised pass finds the delimiters and any quote.
        let mut start = 0;
        for at in memchr::memchr2_iter(delimiter.byte(), b'"', line) {
            if line[at] == b'"' {
                self.quoted = true;
                self.unquote(line, delimiter);
                return;
            }
            self.ranges.push((start, at));
            start = at + 1;
        }
        self.ranges.push((start, line.len()));
    }

    /// Splits a line with quotes through the CSV parser into `unquoted`.
    fn unquote(&mut self, line: &[u8], delimiter: Delimiter) {
        self.unquoted.clear();
        self.ranges.clear();
        let mut record = csv::ByteRecord::new();
        let parsed = csv::ReaderBuilder::new()
            .has_headers(false)
            .delimiter(delimiter.byte())
            .flexible(true)
            .from_reader(line)
            .read_byte_record(&mut record);
        if !matches!(parsed, Ok(true)) {
            return;
        }
        let collapse = delimiter == Delimiter::Whitespace;
        for field in record
            .iter()
            .flat_map(|f| split_whitespace_field(f, collapse))
        {
            let start = self.unquoted.len();
            self.unquoted.extend_from_slice(field);
            self.ranges.push((start, self.unquoted.len()));
        }
    }

    /// Cell `c` of the row whose line is `line`.
    fn cell<'a>(&'a self, line: &'a [u8], c: usize) -> &'a [u8] {
        let (a, b) = self.ranges[c];
        if self.quoted {
            &self.unquoted[a..b]
        } else {
            &line[a..b]
        }
    }

    /// True for a blank line: no cells, or one of white space only.
    fn is_blank(&self, line: &[u8]) -> bool {
        match self.ranges.len() {
            0 => true,
            1 => self.cell(line, 0).trim_ascii().is_empty(),
            _ => false,
        }
    }
}

/// Reads every data row (the lines after the header's) into columns.
pub(super) fn rows(
    reader: &mut Lines,
    place: Place,
    (headers, header_line): (&csv::StringRecord, u64),
    layout: &Layout,
    cells: Cells,
    file_len: u64,
) -> Result<Columnar> {
    let mut data = Columnar {
        time: Vec::new(),
        u: vec![Vec::new(); layout.inputs.len()],
        y: vec![Vec::new(); layout.outputs.len()],
        rows: 0,
        shifts: Vec::new(),
        time_decimals: 0,
    };
    let mut line = Vec::new();
    let mut row = Row::new(headers.len());
    let mut number = header_line;
    let mut bytes_read: u64 = 0;
    loop {
        let read = next_line(reader, &mut line, place, number + 1)?;
        if read == 0 {
            break;
        }
        number += 1;
        bytes_read += read as u64;
        let at = |p| place.fail(Some(number), p);
        row.split(&line, cells.delimiter);
        if row.is_blank(&line) {
            continue;
        }
        if row.ranges.len() != headers.len() {
            return Err(at(CsvProblem::FieldCount {
                expected: headers.len(),
                found: row.ranges.len(),
            }));
        }
        let cell = |c: usize| number_in(row.cell(&line, c), cells.decimal_comma, &headers[c]);
        if let Some(tc) = layout.time {
            let t = cell(tc).map_err(at)?;
            let printed = row.cell(&line, tc).trim_ascii();
            data.time_decimals = data.time_decimals.max(printed_decimals(printed));
            if let Some(&previous) = data.time.last()
                && t <= previous
            {
                return Err(at(CsvProblem::TimeNotIncreasing { time: t, previous }));
            }
            data.time.push(t);
        }
        if data.rows == SIZING_ROWS {
            data.reserve(bytes_read, file_len, layout.time.is_some());
        }
        let extra = number.saturating_sub(data.rows as u64 + 2);
        if extra != data.shifts.last().map_or(0, |s| s.1) {
            data.shifts.push((data.rows, extra));
        }
        data.rows += 1;
        for (dst, &c) in data.u.iter_mut().zip(&layout.inputs) {
            dst.push(cell(c).map_err(at)?);
        }
        for (dst, &c) in data.y.iter_mut().zip(&layout.outputs) {
            dst.push(cell(c).map_err(at)?);
        }
    }
    Ok(data)
}
