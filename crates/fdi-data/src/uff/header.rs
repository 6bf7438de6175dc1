//! The ASCII header of a dataset: the dataset-number line (with the 58b fields) and records 1
//! to 11 of dataset 58, read by the fixed columns of their Fortran formats.

use super::{NodeDof, UffAxis, UffPlace, UffProblem};

/// The dataset-number line: `    58` (format I6), or `    58b` and the binary fields.
pub(super) struct IdLine {
    /// The dataset number.
    pub number: i64,
    /// The 58b fields, for a binary dataset.
    pub binary: Option<BinaryId>,
}

/// The fields of a binary dataset-number line, format (I6,1A1,I6,I6,I12,I12,I6,I6,I12,I12).
pub(super) struct BinaryId {
    /// 1 little endian, 2 big endian.
    pub byte_order: i64,
    /// 2 IEEE 754.
    pub float_format: i64,
    /// The ASCII header lines that follow (11 for dataset 58).
    pub ascii_lines: i64,
    /// The bytes of binary data after them.
    pub bytes: i64,
}

/// Columns `start..start + width` of `line`, clipped to its end: a short line's missing
/// fields are blank, as Fortran reads them.
pub(super) fn cut(line: &[u8], start: usize, width: usize) -> &[u8] {
    let end = (start + width).min(line.len());
    line.get(start..end).unwrap_or(&[])
}

/// A Fortran integer field: blank reads as 0.
fn int(line: &[u8], start: usize, width: usize, place: UffPlace) -> Result<i64, UffProblem> {
    let text = cut(line, start, width).trim_ascii();
    if text.is_empty() {
        return Ok(0);
    }
    std::str::from_utf8(text)
        .ok()
        .and_then(|t| t.parse().ok())
        .ok_or_else(|| UffProblem::NotANumber {
            place,
            text: String::from_utf8_lossy(text).into_owned(),
        })
}

/// A Fortran real (E or D exponent, or the exponent's sign alone: `1.5-3`), which must be
/// finite. `None` when the text is not a number.
pub(super) fn fortran_real(text: &[u8]) -> Option<f64> {
    let text = std::str::from_utf8(text.trim_ascii()).ok()?;
    if text.is_empty() || !text.is_ascii() {
        return None;
    }
    let mut normal: String = text.replace(['d', 'D'], "e");
    if !normal.contains(['e', 'E']) {
        // Fortran drops the E of a three-digit exponent: `1.23456-100`.
        let bytes = normal.as_bytes();
        if let Some(k) = (1..bytes.len()).find(|&k| {
            matches!(bytes[k], b'+' | b'-') && matches!(bytes[k - 1], b'0'..=b'9' | b'.')
        }) {
            normal.insert(k, 'e');
        }
    }
    normal.parse().ok()
}

/// A real field, which must be a finite number. A blank field reads as 0.
pub(super) fn real(
    line: &[u8],
    start: usize,
    width: usize,
    place: UffPlace,
) -> Result<f64, UffProblem> {
    let text = cut(line, start, width);
    if text.trim_ascii().is_empty() {
        return Ok(0.0);
    }
    finite_real(text, place)
}

/// A field's text as a finite number; the error names the field and shows its text.
pub(super) fn finite_real(text: &[u8], place: UffPlace) -> Result<f64, UffProblem> {
    let shown = || String::from_utf8_lossy(text.trim_ascii()).into_owned();
    match fortran_real(text) {
        Some(x) if x.is_finite() => Ok(x),
        Some(_) => Err(UffProblem::NonFinite {
            place,
            text: shown(),
        }),
        None => Err(UffProblem::NotANumber {
            place,
            text: shown(),
        }),
    }
}

/// A text field, trimmed; `None` when blank or `NONE`.
fn label(line: &[u8], start: usize, width: usize) -> Option<String> {
    let text = String::from_utf8_lossy(cut(line, start, width))
        .trim()
        .to_string();
    (!text.is_empty() && text != "NONE").then_some(text)
}

/// The dataset-number line, `None` when its first six columns are not a number.
pub(super) fn id_line(line: &[u8]) -> Result<Option<IdLine>, UffProblem> {
    let Ok(number) = int(line, 0, 6, UffPlace::IdLine { field: 1 }) else {
        return Ok(None);
    };
    if cut(line, 0, 6).trim_ascii().is_empty() {
        return Ok(None);
    }
    if !matches!(line.get(6), Some(b'b' | b'B')) {
        return Ok(Some(IdLine {
            number,
            binary: None,
        }));
    }
    let field = |start, width, field| int(line, start, width, UffPlace::IdLine { field });
    Ok(Some(IdLine {
        number,
        binary: Some(BinaryId {
            byte_order: field(7, 6, 3)?,
            float_format: field(13, 6, 4)?,
            ascii_lines: field(19, 12, 5)?,
            bytes: field(31, 12, 6)?,
        }),
    }))
}

/// Record 6 field 1, the function type (1: time response).
pub(super) fn function_type(record6: &[u8]) -> Result<i64, UffProblem> {
    int(
        record6,
        0,
        5,
        UffPlace::Record {
            record: 6,
            field: 1,
        },
    )
}

/// The header of a time response: what records 1 and 6 to 10 say that the reader uses.
pub(super) struct TimeHeader {
    /// ID line 1.
    pub description: Option<String>,
    /// Record 6 fields 6 and 7.
    pub dof: NodeDof,
    /// Record 7 field 1.
    pub data_type: i64,
    /// Record 7 field 2.
    pub points: i64,
    /// Record 7 field 3.
    pub spacing: i64,
    /// Record 7 field 4.
    pub minimum: f64,
    /// Record 7 field 5.
    pub increment: f64,
    /// Record 8.
    pub abscissa: UffAxis,
    /// Record 9.
    pub ordinate: UffAxis,
}

/// Reads a time response's header from records 1 to 11 (`records[0]` is record 1). An error
/// comes with the record it is in (1-based).
pub(super) fn time_header(records: &[Vec<u8>]) -> Result<TimeHeader, (u8, UffProblem)> {
    let [r1, _, _, _, _, r6, r7, r8, r9, ..] = records else {
        return Err((1, UffProblem::EndInHeader { record: 1 }));
    };
    let at = |record: u8| move |p| (record, p);
    let place = |record, field| UffPlace::Record { record, field };
    let node = int(r6, 41, 10, place(6, 6)).map_err(at(6))?;
    let code = int(r6, 51, 4, place(6, 7)).map_err(at(6))?;
    let dof = NodeDof::new(node, code).ok_or((6, UffProblem::Direction { code }))?;
    Ok(TimeHeader {
        description: label(r1, 0, 80),
        dof,
        data_type: int(r7, 0, 10, place(7, 1)).map_err(at(7))?,
        points: int(r7, 10, 10, place(7, 2)).map_err(at(7))?,
        spacing: int(r7, 20, 10, place(7, 3)).map_err(at(7))?,
        minimum: real(r7, 30, 13, place(7, 4)).map_err(at(7))?,
        increment: real(r7, 43, 13, place(7, 5)).map_err(at(7))?,
        abscissa: axis(r8, 8).map_err(at(8))?,
        ordinate: axis(r9, 9).map_err(at(9))?,
    })
}

/// Records 8 to 11, format (I10,3I5,2(1X,20A1)).
fn axis(line: &[u8], record: u8) -> Result<UffAxis, UffProblem> {
    let field = |start, width, field| int(line, start, width, UffPlace::Record { record, field });
    Ok(UffAxis {
        data_type: field(0, 10, 1)?,
        exponents: [field(10, 5, 2)?, field(15, 5, 3)?, field(20, 5, 4)?],
        label: label(line, 26, 20),
        units: label(line, 47, 20),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_reals_in_their_spellings() {
        let read = |t: &str| fortran_real(t.as_bytes());
        assert_eq!(read("  1.95312E-03"), Some(1.95312e-3));
        assert_eq!(read(" -1.5D+02"), Some(-150.0));
        assert_eq!(read("1.5d2"), Some(150.0));
        assert_eq!(read("  1.23456-100"), Some(1.23456e-100));
        assert_eq!(read("-2.5+3"), Some(-2500.0));
        assert_eq!(read("+.5"), Some(0.5));
        assert_eq!(read("12"), Some(12.0));
        assert!(read("NaN").is_some_and(f64::is_nan));
        assert_eq!(read("1.2.3"), None);
        assert_eq!(read("abc"), None);
        assert_eq!(read(""), None);
        assert_eq!(read("1,5"), None);
    }

    #[test]
    fn fields_are_cut_by_column_and_short_lines_read_blank() {
        assert_eq!(cut(b"abcdef", 2, 3), b"cde");
        assert_eq!(cut(b"abcdef", 4, 10), b"ef");
        assert_eq!(cut(b"abc", 5, 3), b"");
        let place = UffPlace::Record {
            record: 7,
            field: 2,
        };
        assert_eq!(int(b"         4       200", 10, 10, place), Ok(200));
        assert_eq!(int(b"         4", 10, 10, place), Ok(0));
        assert!(matches!(
            int(b"         4      2x0", 10, 10, place),
            Err(UffProblem::NotANumber { .. })
        ));
    }

    #[test]
    fn binary_id_lines_give_their_fields() {
        let line =
            b"    58b     2     2          11        4096     0     0           0           0";
        let id = id_line(line).unwrap().unwrap();
        assert_eq!(id.number, 58);
        let b = id.binary.unwrap();
        assert_eq!(
            (b.byte_order, b.float_format, b.ascii_lines, b.bytes),
            (2, 2, 11, 4096)
        );
        let ascii = id_line(b"  2411").unwrap().unwrap();
        assert!(ascii.number == 2411 && ascii.binary.is_none());
        assert!(id_line(b"hello").unwrap().is_none());
        assert!(id_line(b"").unwrap().is_none());
    }
}
