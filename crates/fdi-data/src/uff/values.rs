//! The data values of a time response (dataset 58 record 12): fixed-width ASCII fields or raw
//! 58b binary, ordinates alone (even abscissa) or x-y pairs (uneven), and the `-1` after them.

use super::header::{cut, finite_real};
use super::reader::Reader;
use super::{UffPlace, UffPrecision, UffProblem};
use crate::error::Result;

/// How a function's values are laid out.
pub(super) struct Layout {
    /// The ordinates' precision.
    pub precision: UffPrecision,
    /// Even abscissa (ordinates alone) or uneven (x-y pairs).
    pub even: bool,
    /// The points.
    pub points: usize,
}

impl Layout {
    /// The numbers stored: the points, twice for x-y pairs.
    pub fn values(&self) -> usize {
        if self.even {
            self.points
        } else {
            2 * self.points
        }
    }

    /// The ASCII field of value `k` (0-based) of a line: its first column and its width. Single
    /// precision is 6E13.5 throughout; double precision 4E20.12 for ordinates alone and
    /// 2(E13.5,E20.12) for x-y pairs (the abscissa is always single precision).
    fn field(&self, k: usize) -> (usize, usize) {
        match (self.precision, self.even) {
            (UffPrecision::Single, _) => (13 * k, 13),
            (UffPrecision::Double, true) => (20 * k, 20),
            (UffPrecision::Double, false) => (33 * (k / 2) + 13 * (k % 2), 13 + 7 * (k % 2)),
        }
    }

    /// The ASCII bytes of one point, line ends left out: no valid file holds the points in
    /// fewer.
    pub fn ascii_bytes_per_point(&self) -> u64 {
        match (self.precision, self.even) {
            (UffPrecision::Single, true) => 13,
            (UffPrecision::Single, false) => 26,
            (UffPrecision::Double, true) => 20,
            (UffPrecision::Double, false) => 33,
        }
    }
}

/// The values of a function: the ordinates, and the abscissa values of x-y pairs.
pub(super) struct Samples {
    /// The ordinates.
    pub y: Vec<f64>,
    /// The abscissa values (uneven spacing), empty for even spacing.
    pub x: Vec<f64>,
}

impl Samples {
    /// Room for `layout`'s values, which the caller has checked the file can hold.
    fn with_room(layout: &Layout) -> Self {
        Self {
            y: Vec::with_capacity(layout.points),
            x: Vec::with_capacity(if layout.even { 0 } else { layout.points }),
        }
    }

    /// Stores value `k` (0-based) of the dataset.
    fn push(&mut self, layout: &Layout, k: usize, value: f64) {
        if layout.even || k % 2 == 1 {
            self.y.push(value);
        } else {
            self.x.push(value);
        }
    }
}

/// A value as text, which must be a finite number.
fn value(text: &[u8], index: usize) -> Result<f64, UffProblem> {
    finite_real(text, UffPlace::Value { index: index + 1 })
}

/// Reads the ASCII values of `layout` and the `-1` after them. Fields are cut by column, so
/// values that touch (`-1.23456E+01-2.34567E+01`) read apart; a line may hold fewer values
/// than the format's full line.
pub(super) fn read_ascii(reader: &mut Reader, layout: &Layout) -> Result<Samples> {
    let expected = layout.values();
    let mut samples = Samples::with_room(layout);
    let mut k = 0;
    while k < expected {
        if !reader.next_line()? {
            return Err(reader.fail(UffProblem::EndInData { read: k, expected }));
        }
        if reader.is_delimiter() {
            return Err(reader.fail(UffProblem::TooFewValues { read: k, expected }));
        }
        let line = reader.text().trim_ascii_end();
        let (mut field, mut end) = (0, 0);
        while k < expected {
            let (start, width) = layout.field(field);
            if start >= line.len() {
                break;
            }
            let x = value(cut(line, start, width), k).map_err(|p| reader.fail(p))?;
            samples.push(layout, k, x);
            (field, end, k) = (field + 1, start + width, k + 1);
        }
        if end < line.len() {
            let found = reader.text_lossy();
            return Err(reader.fail(UffProblem::ExtraData { found }));
        }
    }
    close(reader)?;
    Ok(samples)
}

/// Reads the 58b values of `layout` (which the caller has checked against the declared bytes;
/// x-y pairs hold their abscissa in `x_bytes` bytes each) and the `-1` after them.
pub(super) fn read_binary(
    reader: &mut Reader,
    layout: &Layout,
    little_endian: bool,
    x_bytes: usize,
) -> Result<Samples> {
    let y_bytes = match layout.precision {
        UffPrecision::Single => 4,
        UffPrecision::Double => 8,
    };
    let point_bytes = if layout.even {
        y_bytes
    } else {
        x_bytes + y_bytes
    };
    let mut samples = Samples::with_room(layout);
    let mut buf = vec![0u8; point_bytes * 1024];
    let mut point = 0;
    while point < layout.points {
        let chunk = (layout.points - point).min(1024);
        if !reader.read_block(&mut buf[..chunk * point_bytes])? {
            let read = point * (layout.values() / layout.points);
            let expected = layout.values();
            return Err(reader.fail(UffProblem::EndInData { read, expected }));
        }
        for bytes in buf[..chunk * point_bytes].chunks_exact(point_bytes) {
            let (x, y) = bytes.split_at(point_bytes - y_bytes);
            if !layout.even {
                let k = samples.x.len() + samples.y.len();
                let x = finite(decode(x, little_endian), k).map_err(|p| reader.fail(p))?;
                samples.x.push(x);
            }
            let k = samples.x.len() + samples.y.len();
            let y = finite(decode(y, little_endian), k).map_err(|p| reader.fail(p))?;
            samples.y.push(y);
        }
        point += chunk;
    }
    close(reader)?;
    Ok(samples)
}

/// An IEEE 754 number of 4 or 8 bytes (any other length, which the layouts never give, reads
/// as NaN and is refused as such).
fn decode(bytes: &[u8], little_endian: bool) -> f64 {
    match *bytes {
        [a, b, c, d] if little_endian => f64::from(f32::from_le_bytes([a, b, c, d])),
        [a, b, c, d] => f64::from(f32::from_be_bytes([a, b, c, d])),
        [a, b, c, d, e, f, g, h] if little_endian => f64::from_le_bytes([a, b, c, d, e, f, g, h]),
        [a, b, c, d, e, f, g, h] => f64::from_be_bytes([a, b, c, d, e, f, g, h]),
        _ => f64::NAN,
    }
}

/// A binary value, which must be finite.
fn finite(x: f64, index: usize) -> Result<f64, UffProblem> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(UffProblem::NonFinite {
            place: UffPlace::Value { index: index + 1 },
            text: x.to_string(),
        })
    }
}

/// Reads the `-1` that closes a dataset after its values. Blank lines before it are passed
/// over (some writers end 58b binary data with a line end, which the format leaves out).
pub(super) fn close(reader: &mut Reader) -> Result<()> {
    if !reader.next_nonblank()? {
        return Err(reader.fail(UffProblem::Unterminated));
    }
    if reader.is_delimiter() {
        Ok(())
    } else {
        let found = reader.text_lossy();
        Err(reader.fail(UffProblem::ExtraData { found }))
    }
}

/// Skips the rest of an ASCII dataset the reader does not use: its lines up to the closing
/// `-1`.
pub(super) fn skip_ascii(reader: &mut Reader) -> Result<()> {
    loop {
        if !reader.next_line()? {
            return Err(reader.fail(UffProblem::Unterminated));
        }
        if reader.is_delimiter() {
            return Ok(());
        }
    }
}

/// Skips the rest of a binary dataset the reader does not use: `lines` ASCII lines, the
/// declared `bytes`, and the closing `-1`.
pub(super) fn skip_binary(reader: &mut Reader, lines: i64, bytes: i64) -> Result<()> {
    for _ in 0..lines {
        if !reader.next_line()? {
            return Err(reader.fail(UffProblem::Unterminated));
        }
    }
    let room = reader.remaining();
    if bytes < 0 || bytes as u64 > room {
        return Err(reader.fail(UffProblem::BinaryBeyondFile { bytes, room }));
    }
    // The -1 follows the bytes at once. Some writers write more bytes than they declare
    // (pyuff, for complex 58b), so a dataset that is not read is skipped to its -1.
    if !reader.skip_bytes(bytes as u64)? || !reader.skip_past_delimiter()? {
        return Err(reader.fail(UffProblem::Unterminated));
    }
    Ok(())
}
