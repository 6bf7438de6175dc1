//! MATLAB level 5 MAT-files (`save -v6` uncompressed, `save -v7` compressed): their real
//! numeric variables (double, single and integer classes) are the named arrays of a test,
//! converted from MATLAB's column-major storage to row-major with `shape = [rows, cols]`.
//!
//! The file is parsed by `matfile`, which reads it whole into memory and expands every
//! variable (the compressed ones decompressed) before any is looked at: memory is the file
//! plus all of its numeric arrays, whatever the record uses. Char, cell, struct, object and
//! sparse variables are skipped by the parser and so are not arrays of the test.

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;

use matfile::{MatFile, NumericData};

use crate::arrays::{Array, fail, record_from_named};
use crate::error::DataError;
use crate::npy::c_order;
use crate::{ArrayProblem, Format, ReadOptions, Result, TestRecord};

/// Reads a test from the variables of a MAT-file: `u`, `y` and `dt` or `t` unless `options`
/// name others. A file that does not parse is refused in `matfile`'s words; a complex variable
/// is refused when the record asks for it.
pub(crate) fn read_mat(path: &Path, options: &ReadOptions, index: u64) -> Result<TestRecord> {
    let at = |p| fail(path, Format::Mat, p);
    let unreadable = |error| DataError::Unreadable {
        path: path.to_path_buf(),
        error,
    };
    let mut file = File::open(path).map_err(unreadable)?;
    if let Some(reason) = truncation(&mut file).map_err(unreadable)? {
        return Err(at(ArrayProblem::Malformed { reason }));
    }
    file.rewind().map_err(unreadable)?;
    let mat = MatFile::parse(BufReader::new(file)).map_err(|e| match e {
        matfile::Error::IOError(error) => unreadable(error),
        other => at(ArrayProblem::Malformed {
            reason: format!("{other} (not a level 5 MAT-file, or a damaged one)"),
        }),
    })?;
    let names: Vec<String> = mat
        .arrays()
        .iter()
        .filter(|a| is_real(a.data()))
        .map(|a| a.name().to_string())
        .collect();
    let mut fetch = |name: &str| -> Result<Option<Array>> {
        mat.find_by_name(name)
            .map(|a| to_array(a.name(), a.size(), a.data()).map_err(at))
            .transpose()
    };
    record_from_named(path, Format::Mat, &names, &mut fetch, options, index)
}

/// The data type of a compressed top-level element (`miCOMPRESSED`), which is not padded.
const COMPRESSED: u32 = 15;

/// Why the file is cut short inside a variable, if it is: `matfile`'s parser stops quietly at
/// the first incomplete variable, which would make a truncated file one without its last
/// variables. Only the top-level tags (type and byte count) are read, seeking past the data.
fn truncation(file: &mut File) -> std::io::Result<Option<String>> {
    let size = file.metadata()?.len();
    let mut head = [0u8; 128];
    if file.read_exact(&mut head).is_err() {
        // Shorter than a header: matfile refuses it.
        return Ok(None);
    }
    let little = &head[126..] == b"IM";
    let word = |b: [u8; 4]| {
        if little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        }
    };
    let mut at = 128;
    let mut variable = 1;
    while at < size {
        let mut tag = [0u8; 8];
        file.seek(SeekFrom::Start(at))?;
        if file.read_exact(&mut tag).is_err() {
            return Ok(Some(format!(
                "the file ends inside the tag of variable {variable}"
            )));
        }
        let kind = word([tag[0], tag[1], tag[2], tag[3]]);
        let bytes = u64::from(word([tag[4], tag[5], tag[6], tag[7]]));
        if kind >> 16 != 0 {
            // A small element is no variable; matfile judges it.
            return Ok(None);
        }
        let end = at + 8 + bytes;
        if end > size {
            return Ok(Some(format!(
                "the file ends inside variable {variable}, which declares {bytes} bytes where \
                 {} remain",
                size - at - 8
            )));
        }
        // Uncompressed data is padded to 8 bytes, as matfile skips it.
        at = match kind {
            COMPRESSED => end,
            _ => end + (bytes.next_multiple_of(8) - bytes),
        };
        variable += 1;
    }
    Ok(None)
}

/// A variable as an array: its values in row-major order, refused if complex or if its
/// dimensions do not count its values (a corrupt file).
fn to_array(name: &str, size: &[usize], data: &NumericData) -> Result<Array, ArrayProblem> {
    let values = real(data).map_err(|kind| ArrayProblem::NotNumeric {
        name: name.to_string(),
        kind,
    })?;
    let count = size.iter().try_fold(1usize, |n, &d| n.checked_mul(d));
    if count != Some(values.len()) {
        return Err(ArrayProblem::Malformed {
            reason: format!(
                "variable `{}` has dimensions {size:?} but {} values",
                crate::error::shown(name),
                values.len()
            ),
        });
    }
    Ok(Array {
        name: Some(name.to_string()),
        shape: size.to_vec(),
        values: c_order(size, &values),
    })
}

/// The values of a real variable as `f64` in MATLAB's (column-major) order, or, for a
/// complex one, what MATLAB calls it (`complex double`).
fn real(data: &NumericData) -> Result<Vec<f64>, String> {
    match data {
        NumericData::Double { real, imag } => widen(real, imag, "double", |x| x),
        NumericData::Single { real, imag } => widen(real, imag, "single", f64::from),
        NumericData::Int8 { real, imag } => widen(real, imag, "int8", f64::from),
        NumericData::UInt8 { real, imag } => widen(real, imag, "uint8", f64::from),
        NumericData::Int16 { real, imag } => widen(real, imag, "int16", f64::from),
        NumericData::UInt16 { real, imag } => widen(real, imag, "uint16", f64::from),
        NumericData::Int32 { real, imag } => widen(real, imag, "int32", f64::from),
        NumericData::UInt32 { real, imag } => widen(real, imag, "uint32", f64::from),
        // Beyond 2^53 they round to the nearest double, as MATLAB's double() does.
        NumericData::Int64 { real, imag } => widen(real, imag, "int64", |x| x as f64),
        NumericData::UInt64 { real, imag } => widen(real, imag, "uint64", |x| x as f64),
    }
}

/// Whether a variable is real (has no imaginary part).
fn is_real(data: &NumericData) -> bool {
    use NumericData as D;
    matches!(
        data,
        D::Double { imag: None, .. }
            | D::Single { imag: None, .. }
            | D::Int8 { imag: None, .. }
            | D::UInt8 { imag: None, .. }
            | D::Int16 { imag: None, .. }
            | D::UInt16 { imag: None, .. }
            | D::Int32 { imag: None, .. }
            | D::UInt32 { imag: None, .. }
            | D::Int64 { imag: None, .. }
            | D::UInt64 { imag: None, .. }
    )
}

/// `real` as `f64`, or `complex <class>` when there is an imaginary part.
fn widen<T: Copy>(
    real: &[T],
    imag: &Option<Vec<T>>,
    class: &str,
    to_f64: fn(T) -> f64,
) -> Result<Vec<f64>, String> {
    match imag {
        Some(_) => Err(format!("complex {class}")),
        None => Ok(real.iter().map(|&x| to_f64(x)).collect()),
    }
}
