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
    if let Some(reason) = layout_problem(&mut file).map_err(unreadable)? {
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

/// The data types of a variable at the top level of a MAT-file: `miMATRIX`, padded to 8 bytes,
/// and `miCOMPRESSED`, not padded.
const MATRIX: u32 = 14;
const COMPRESSED: u32 = 15;

/// Why the file's top level is not a sequence of whole variables, if it is not. `matfile`
/// stops quietly at the first incomplete variable, which would make a truncated file one
/// without its last variables, and prints to stdout on an element that is not a variable.
/// Only the top-level tags (data type and byte count) are read, seeking past the data.
fn layout_problem(file: &mut File) -> std::io::Result<Option<String>> {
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
        let end = at + 8 + bytes;
        let padding = match kind {
            MATRIX => bytes.next_multiple_of(8) - bytes,
            COMPRESSED => 0,
            _ => {
                return Ok(Some(format!(
                    "element {variable} at byte {at} is of data type {kind}, not a variable"
                )));
            }
        };
        if end > size {
            return Ok(Some(format!(
                "the file ends inside variable {variable}, which declares {bytes} bytes where \
                 {} remain",
                size - at - 8
            )));
        }
        at = end + padding;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_major_values_become_row_major() {
        // A 2 x 3 variable stored by columns: element (i, j) at i + 2 j.
        let data = NumericData::Double {
            real: (0..6).map(f64::from).collect(),
            imag: None,
        };
        let array = to_array("m", &[2, 3], &data).unwrap();
        assert_eq!(array.name.as_deref(), Some("m"));
        assert_eq!(array.shape, [2, 3]);
        assert_eq!(array.values, [0.0, 2.0, 4.0, 1.0, 3.0, 5.0]);
    }

    #[test]
    fn dimensions_that_do_not_count_the_values_are_malformed() {
        let data = NumericData::UInt8 {
            real: vec![1; 5],
            imag: None,
        };
        for size in [&[2, 3][..], &[usize::MAX, 2][..]] {
            let error = to_array("m", size, &data).unwrap_err();
            assert!(matches!(error, ArrayProblem::Malformed { .. }), "{size:?}");
        }
    }

    #[test]
    fn every_class_is_widened_and_complex_ones_are_named() {
        use NumericData as D;
        let classes = [
            (
                D::Double {
                    real: vec![-1.5],
                    imag: None,
                },
                "double",
            ),
            (
                D::Single {
                    real: vec![-1.5],
                    imag: None,
                },
                "single",
            ),
            (
                D::Int8 {
                    real: vec![-2],
                    imag: None,
                },
                "int8",
            ),
            (
                D::UInt8 {
                    real: vec![200],
                    imag: None,
                },
                "uint8",
            ),
            (
                D::Int16 {
                    real: vec![-300],
                    imag: None,
                },
                "int16",
            ),
            (
                D::UInt16 {
                    real: vec![60000],
                    imag: None,
                },
                "uint16",
            ),
            (
                D::Int32 {
                    real: vec![-70000],
                    imag: None,
                },
                "int32",
            ),
            (
                D::UInt32 {
                    real: vec![4_000_000_000],
                    imag: None,
                },
                "uint32",
            ),
            (
                D::Int64 {
                    real: vec![-(1 << 40)],
                    imag: None,
                },
                "int64",
            ),
            (
                D::UInt64 {
                    real: vec![1 << 60],
                    imag: None,
                },
                "uint64",
            ),
        ];
        let expected = [
            -1.5,
            -1.5,
            -2.0,
            200.0,
            -300.0,
            60000.0,
            -70000.0,
            4e9,
            -1_099_511_627_776.0,
            1_152_921_504_606_846_976.0,
        ];
        for ((data, class), value) in classes.iter().zip(expected) {
            assert!(is_real(data), "{class}");
            assert_eq!(real(data), Ok(vec![value]), "{class}");
        }
        let complex = [
            (
                D::Double {
                    real: vec![1.0],
                    imag: Some(vec![1.0]),
                },
                "double",
            ),
            (
                D::Single {
                    real: vec![1.0],
                    imag: Some(vec![1.0]),
                },
                "single",
            ),
            (
                D::Int8 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "int8",
            ),
            (
                D::UInt8 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "uint8",
            ),
            (
                D::Int16 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "int16",
            ),
            (
                D::UInt16 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "uint16",
            ),
            (
                D::Int32 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "int32",
            ),
            (
                D::UInt32 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "uint32",
            ),
            (
                D::Int64 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "int64",
            ),
            (
                D::UInt64 {
                    real: vec![1],
                    imag: Some(vec![1]),
                },
                "uint64",
            ),
        ];
        for (data, class) in &complex {
            assert!(!is_real(data), "{class}");
            assert_eq!(real(data), Err(format!("complex {class}")));
        }
    }

    /// The layout problem of a file of a level 5 header (little endian) and `body`.
    fn layout_of(body: &[u8]) -> Option<String> {
        let mut bytes = b"MATLAB 5.0 MAT-file".to_vec();
        bytes.resize(124, b' ');
        bytes.extend(b"\x00\x01IM");
        bytes.extend(body);
        let mut file = tempfile::tempfile().unwrap();
        std::io::Write::write_all(&mut file, &bytes).unwrap();
        file.rewind().unwrap();
        layout_problem(&mut file).unwrap()
    }

    /// A top-level tag of type `kind` and `bytes` bytes.
    fn tag(kind: u32, bytes: u32) -> Vec<u8> {
        [kind.to_le_bytes(), bytes.to_le_bytes()].concat()
    }

    #[test]
    fn padding_is_skipped_after_uncompressed_variables_only() {
        // 12 bytes padded to 16 (a misread of the padding would declare 4096 bytes), 8, and a
        // third variable cut short: only a walk past exactly the padding finds it.
        let padded = [
            tag(14, 12),
            vec![0; 12],
            vec![0, 16, 0, 0],
            tag(14, 8),
            vec![0; 8],
            tag(14, 16),
            vec![0; 4],
        ];
        assert_eq!(
            layout_of(&padded.concat()).as_deref(),
            Some("the file ends inside variable 3, which declares 16 bytes where 4 remain")
        );
        // A compressed variable of 12 bytes is followed at once by the next.
        let compressed = [
            tag(15, 12),
            vec![0; 12],
            tag(15, 8),
            vec![0; 8],
            tag(15, 20),
            vec![0; 3],
        ];
        assert_eq!(
            layout_of(&compressed.concat()).as_deref(),
            Some("the file ends inside variable 3, which declares 20 bytes where 3 remain")
        );
        let whole = [tag(14, 12), vec![0; 16], tag(15, 4), vec![0; 4]];
        assert_eq!(layout_of(&whole.concat()), None);
        assert_eq!(layout_of(&[]), None);
    }

    #[test]
    fn a_file_cut_inside_a_variable_or_tag_says_where() {
        let cut = [tag(14, 16), vec![0; 16], tag(14, 16), vec![0; 10]].concat();
        assert_eq!(
            layout_of(&cut).as_deref(),
            Some("the file ends inside variable 2, which declares 16 bytes where 10 remain")
        );
        let cut = [tag(15, 4), vec![0; 4], vec![15, 0, 0]].concat();
        assert_eq!(
            layout_of(&cut).as_deref(),
            Some("the file ends inside the tag of variable 2")
        );
    }

    #[test]
    fn an_element_that_is_no_variable_is_refused() {
        // Small (its size in the first word's upper half) or not; matfile would print to
        // stdout about it.
        assert_eq!(
            layout_of(&[tag(14, 0), tag(0x0004_0001, 0)].concat()).as_deref(),
            Some("element 2 at byte 136 is of data type 262145, not a variable")
        );
        assert_eq!(
            layout_of(&tag(9, 0)).as_deref(),
            Some("element 1 at byte 128 is of data type 9, not a variable")
        );
    }
}
