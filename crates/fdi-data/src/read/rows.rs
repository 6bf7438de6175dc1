//! The data rows of a text file, parsed into one vector per column as they stream by.

use super::columns::Layout;
use super::time::printed_decimals;
use super::{Csv, Place, line_limit};
use crate::error::{CsvProblem, Result};

/// Rows read before the column vectors are sized for the whole file.
const SIZING_ROWS: usize = 256;

/// The longest cell whose decimal comma is replaced in a copy on the stack (longer ones, which
/// only a writer of every digit of a subnormal prints, go through the heap).
const DECIMAL_COMMA_CELL: usize = 64;

/// How cells are split and read.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cells {
    /// Whitespace-delimited: runs of spaces (and tabs) are one delimiter.
    pub collapse: bool,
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
fn number(bytes: &[u8], decimal_comma: bool, column: &str) -> Result<f64, CsvProblem> {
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

/// `record`'s non-empty whitespace-separated cells, into `out`.
fn collapse(record: &csv::ByteRecord, out: &mut csv::ByteRecord) {
    out.clear();
    for field in record.iter().flat_map(|f| split_whitespace_field(f, true)) {
        out.push_field(field);
    }
}

/// Reads every data row into columns.
pub(super) fn rows(
    reader: &mut Csv,
    place: Place,
    headers: &csv::StringRecord,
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
    let mut record = csv::ByteRecord::new();
    let mut collapsed = csv::ByteRecord::new();
    let mut line: u64 = 1;
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                let p = match line_limit(reader) {
                    Some(limit) => CsvProblem::LineTooLong { limit },
                    None => CsvProblem::Unparsable {
                        reason: e.to_string(),
                    },
                };
                return Err(place.fail(Some(line + 1), p));
            }
        }
        line = record.position().map_or(line + 1, |p| p.line());
        let at = |p| place.fail(Some(line), p);
        let row = if cells.collapse {
            collapse(&record, &mut collapsed);
            &collapsed
        } else {
            &record
        };
        if row.is_empty() || (row.len() == 1 && row[0].trim_ascii().is_empty()) {
            // A blank line.
            continue;
        }
        if row.len() != headers.len() {
            return Err(at(CsvProblem::FieldCount {
                expected: headers.len(),
                found: row.len(),
            }));
        }
        let cell = |c: usize| number(&row[c], cells.decimal_comma, &headers[c]);
        if let Some(tc) = layout.time {
            let t = cell(tc).map_err(at)?;
            data.time_decimals = data.time_decimals.max(printed_decimals(row[tc].trim_ascii()));
            if let Some(&previous) = data.time.last()
                && t <= previous
            {
                return Err(at(CsvProblem::TimeNotIncreasing { time: t, previous }));
            }
            data.time.push(t);
        }
        if data.rows == SIZING_ROWS
            && let Some(pos) = record.position()
        {
            data.reserve(pos.byte(), file_len, layout.time.is_some());
        }
        let extra = line.saturating_sub(data.rows as u64 + 2);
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
