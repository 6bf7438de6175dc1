//! NumPy test files: the single array of a `.npy`, read as a samples x channels matrix whose
//! columns `--inputs`/`--outputs` number, and the named arrays of a `.npz` archive, each read
//! only when the record asks for it; and [`to_npz`], which writes a record as `.npz`.
//!
//! Arrays of any integer or of a 32- or 64-bit float dtype, in either byte order and in C or
//! Fortran order, are read as `f64` in C order. Memory is bounded by the file: the header's
//! length is checked against the bytes the file (or the archive entry) holds before it is
//! read, and the values it declares against the bytes that follow before any is set aside.

use std::fs::File;
use std::io::{self, BufReader, Cursor, Read};
use std::path::Path;

use npyz::{DType, Endianness, NpyHeader, Order, TypeChar, TypeStr, WriterBuilder};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

use crate::arrays::{Array, fail, record_from_matrix, record_from_named};
use crate::error::DataError;
use crate::{ArrayProblem, Format, ReadOptions, Result, TestRecord};

/// The name messages give the one array of a `.npy`, which has none (as `arrays` shows it).
const UNNAMED: &str = "the array";

/// The most values set aside before they are read: an archive entry's declared size is a claim
/// of the file, so memory grows with the values actually read rather than with the claim.
const FIRST_CAPACITY: usize = 1 << 16;

/// The longest header read. NumPy's own limit (`numpy.load` refuses longer ones unless told
/// to trust the file), which keeps a corrupt header from costing memory or deep parsing.
const MAX_HEADER: u64 = 10_000;

/// The deepest nesting of brackets read: a structured dtype with a nested structured field of
/// subarrays needs 6 (dict, list, tuple, list, tuple, shape), and npyz's parser then takes
/// about 0.2 s at worst on a header of [`MAX_HEADER`] bytes (measured).
const MAX_DEPTH: usize = 6;

/// The signature every `.npy` starts with.
const MAGIC: &[u8] = b"\x93NUMPY";

/// Reads a test from the one array of a `.npy` file: a samples x channels matrix (or a vector)
/// whose columns `options` number from 1; the interval is the one given.
pub(crate) fn read_npy(path: &Path, options: &ReadOptions, index: u64) -> Result<TestRecord> {
    let unreadable = |error| DataError::Unreadable {
        path: path.to_path_buf(),
        error,
    };
    let file = File::open(path).map_err(unreadable)?;
    let size = file.metadata().map_err(unreadable)?.len();
    let array =
        read_array(BufReader::new(file), size, None).map_err(|p| fail(path, Format::Npy, p))?;
    record_from_matrix(path, Format::Npy, &array, options, index)
}

/// Reads a test from the arrays of a `.npz` archive, named by their entries without `.npy`:
/// `u`, `y` and `dt` or `t` unless `options` name others. Only the arrays the record needs are
/// read, and the names of the real numeric ones (from their headers) are kept for messages.
pub(crate) fn read_npz(path: &Path, options: &ReadOptions, index: u64) -> Result<TestRecord> {
    let at = |p| fail(path, Format::Npz, p);
    let file = File::open(path).map_err(|error| DataError::Unreadable {
        path: path.to_path_buf(),
        error,
    })?;
    let mut archive = ZipArchive::new(BufReader::new(file)).map_err(|e| {
        at(ArrayProblem::Malformed {
            reason: format!("not a readable zip archive: {e}"),
        })
    })?;
    let entries: Vec<(String, usize)> = archive
        .file_names()
        .enumerate()
        .filter_map(|(i, name)| {
            let name = name.ok()?;
            Some((npyz::npz::array_name_from_file_name(&name)?.to_string(), i))
        })
        .collect();
    let names: Vec<String> = entries
        .iter()
        .filter(|(_, i)| is_numeric(&mut archive, *i))
        .map(|(name, _)| name.clone())
        .collect();
    let mut fetch = |name: &str| -> Result<Option<Array>> {
        match entries.iter().find(|(n, _)| n == name) {
            Some(&(_, i)) => read_entry(&mut archive, i, name).map(Some).map_err(at),
            None => Ok(None),
        }
    };
    record_from_named(path, Format::Npz, &names, &mut fetch, options, index)
}

/// Whether entry `i` holds an array of a dtype read here (its header alone is read).
fn is_numeric<R: Read + io::Seek>(archive: &mut ZipArchive<R>, i: usize) -> bool {
    archive.by_index(i).is_ok_and(|entry| {
        let size = entry.size();
        read_header(&mut BufReader::new(entry), size)
            .is_ok_and(|(header, _)| numeric(&header.dtype()).is_ok())
    })
}

/// The array of entry `i`, named `name`, its checksum checked.
fn read_entry<R: Read + io::Seek>(
    archive: &mut ZipArchive<R>,
    i: usize,
    name: &str,
) -> Result<Array, ArrayProblem> {
    let entry = archive.by_index(i).map_err(|e| ArrayProblem::Malformed {
        reason: format!("cannot read `{name}.npy` in the archive: {e}"),
    })?;
    let size = entry.size();
    let mut reader = BufReader::new(entry);
    let array = read_array(&mut reader, size, Some(name))?;
    // The archive's checksum is checked at the end of the entry only: read on to it, so that a
    // damaged entry is refused rather than read as other values (as numpy.load refuses it).
    io::copy(&mut reader, &mut io::sink()).map_err(|e| ArrayProblem::Malformed {
        reason: format!("`{name}.npy` in the archive is damaged: {e}"),
    })?;
    Ok(array)
}

/// The array of a `.npy` stream of `size` bytes (a file, or an archive entry), named `name`.
fn read_array(mut reader: impl Read, size: u64, name: Option<&str>) -> Result<Array, ArrayProblem> {
    let shown = name.unwrap_or(UNNAMED);
    let (header, header_bytes) = read_header(&mut reader, size)?;
    let dtype = header.dtype();
    let kind = numeric(&dtype).map_err(|kind| ArrayProblem::NotNumeric {
        name: shown.into(),
        kind,
    })?;
    let count = header.len();
    let bytes = u128::from(count) * u128::from(kind.size());
    if bytes > u128::from(size.saturating_sub(header_bytes)) {
        return Err(ArrayProblem::TooLarge {
            name: shown.into(),
            values: count.into(),
        });
    }
    // Exactly the values declared are read, whatever the stream holds after them.
    let values = kind.read(reader, &dtype, count)?;
    let shape = header
        .shape()
        .iter()
        .map(|&d| usize::try_from(d))
        .collect::<Result<Vec<usize>, _>>()
        .map_err(|_| malformed("the shape does not fit this machine's memory"))?;
    let values = match header.order() {
        Order::C => values,
        Order::Fortran => c_order(&shape, &values),
    };
    Ok(Array {
        name: name.map(str::to_string),
        shape,
        values,
    })
}

/// Parses the header, its declared length checked against the `size` bytes of the stream
/// before it is read; returns it with its length in bytes (where the values start).
fn read_header(reader: &mut impl Read, size: u64) -> Result<(NpyHeader, u64), ArrayProblem> {
    let mut pre = [0u8; 12];
    read_exactly(reader, &mut pre[..8])?;
    if !pre.starts_with(MAGIC) {
        return Err(malformed("not a NumPy array (no \\x93NUMPY signature)"));
    }
    // Version 1 gives the header's length in two bytes, versions 2 and 3 in four.
    let width = match (pre[6], pre[7]) {
        (1, 0) => 2,
        (2 | 3, 0) => 4,
        (major, minor) => {
            return Err(malformed(&format!(
                "NumPy format version {major}.{minor}, which fdi does not read"
            )));
        }
    };
    let pre = &mut pre[..8 + width];
    read_exactly(reader, &mut pre[8..])?;
    let length = match width {
        4 => u64::from(u32::from_le_bytes([pre[8], pre[9], pre[10], pre[11]])),
        _ => u64::from(u16::from_le_bytes([pre[8], pre[9]])),
    };
    let header_bytes = pre.len() as u64 + length;
    if header_bytes > size {
        return Err(malformed(&format!(
            "the header declares {length} bytes, more than the file holds"
        )));
    }
    if length > MAX_HEADER {
        return Err(malformed(&format!(
            "a header of {length} bytes, more than NumPy's own limit of {MAX_HEADER}"
        )));
    }
    let mut text = vec![0u8; length as usize];
    read_exactly(reader, &mut text)?;
    check_header(&text)?;
    let header =
        NpyHeader::from_reader(Cursor::new(pre.to_vec()).chain(&text[..])).map_err(|e| {
            // npyz's syntax errors quote the whole header on the lines after the first.
            let e = e.to_string();
            malformed(&format!(
                "bad header: {}",
                e.lines().next().unwrap_or_default()
            ))
        })?;
    Ok((header, header_bytes))
}

/// Refuses a header that nests brackets deeper than [`MAX_DEPTH`], which npyz's parser takes
/// time exponential in the depth to read (20 levels: 10 s), or whose shape counts more than
/// 2^64 values, on which npyz's arithmetic would overflow; any other oddity of the header is
/// left for npyz to report.
fn check_header(text: &[u8]) -> Result<(), ArrayProblem> {
    let mut depth = 0usize;
    for &b in text {
        match b {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => continue,
        }
        if depth > MAX_DEPTH {
            return Err(malformed(&format!(
                "the header nests brackets more than {MAX_DEPTH} deep"
            )));
        }
    }
    let text = String::from_utf8_lossy(text);
    for key in ["'shape'", "\"shape\""] {
        for (at, _) in text.match_indices(key) {
            let Some(value) = text[at + key.len()..].trim_start().strip_prefix(':') else {
                continue;
            };
            let Some(dims) = value.trim_start().strip_prefix(['(', '[']) else {
                continue;
            };
            let fits = dims
                .split([')', ']'])
                .next()
                .unwrap_or_default()
                .split(',')
                .filter_map(|d| d.trim().parse::<u64>().ok())
                .filter(|&d| d != 0)
                .try_fold(1u64, u64::checked_mul)
                .is_some();
            if !fits {
                return Err(malformed(
                    "the header declares a shape of more than 2^64 values",
                ));
            }
        }
    }
    Ok(())
}

/// Fills `buf` from `reader`, a stream that ends first being a truncated file.
fn read_exactly(reader: &mut impl Read, buf: &mut [u8]) -> Result<(), ArrayProblem> {
    reader.read_exact(buf).map_err(|e| match e.kind() {
        io::ErrorKind::UnexpectedEof => malformed("the file ends inside the NumPy header"),
        _ => malformed(&format!("cannot read the NumPy header: {e}")),
    })
}

/// A malformed-file problem.
fn malformed(reason: &str) -> ArrayProblem {
    ArrayProblem::Malformed {
        reason: reason.to_string(),
    }
}

/// The dtypes read: every integer width, and 32- and 64-bit floats.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Numeric {
    I8,
    I16,
    I32,
    I64,
    U8,
    U16,
    U32,
    U64,
    F32,
    F64,
}

/// What `dtype` holds if it is read here, else what to call it (NumPy's name or type string).
fn numeric(dtype: &DType) -> Result<Numeric, String> {
    let DType::Plain(ts) = dtype else {
        return Err(dtype.descr());
    };
    let bits = |prefix: &str| {
        ts.size_field()
            .checked_mul(8)
            .map_or_else(|| ts.to_string(), |b| format!("{prefix}{b}"))
    };
    match (ts.type_char(), ts.size_field()) {
        (TypeChar::Int, 1) => Ok(Numeric::I8),
        (TypeChar::Int, 2) => Ok(Numeric::I16),
        (TypeChar::Int, 4) => Ok(Numeric::I32),
        (TypeChar::Int, 8) => Ok(Numeric::I64),
        (TypeChar::Uint, 1) => Ok(Numeric::U8),
        (TypeChar::Uint, 2) => Ok(Numeric::U16),
        (TypeChar::Uint, 4) => Ok(Numeric::U32),
        (TypeChar::Uint, 8) => Ok(Numeric::U64),
        (TypeChar::Float, 4) => Ok(Numeric::F32),
        (TypeChar::Float, 8) => Ok(Numeric::F64),
        (TypeChar::Bool, _) => Err("bool".into()),
        (TypeChar::Complex, _) => Err(bits("complex")),
        (TypeChar::Float, _) => Err(bits("float")),
        _ => Err(ts.to_string()),
    }
}

impl Numeric {
    /// Bytes per value.
    fn size(self) -> u64 {
        match self {
            Numeric::I8 | Numeric::U8 => 1,
            Numeric::I16 | Numeric::U16 => 2,
            Numeric::I32 | Numeric::U32 | Numeric::F32 => 4,
            Numeric::I64 | Numeric::U64 | Numeric::F64 => 8,
        }
    }

    /// `count` values of `dtype` (in its byte order) from `reader`, as `f64`.
    fn read(self, reader: impl Read, dtype: &DType, count: u64) -> Result<Vec<f64>, ArrayProblem> {
        let big = matches!(dtype, DType::Plain(ts) if ts.endianness() == Endianness::Big);
        read_values(reader, (count, self.size() as usize), |bytes| {
            self.decode(bytes, big)
        })
    }

    /// One value from its `size()` bytes, big-endian if `big`. i64 and u64 beyond 2^53 round
    /// to the nearest f64, as NumPy's astype(float) does.
    fn decode(self, bytes: &[u8], big: bool) -> f64 {
        fn take<const N: usize>(bytes: &[u8]) -> [u8; N] {
            let mut out = [0u8; N];
            out.copy_from_slice(&bytes[..N]);
            out
        }
        macro_rules! from {
            ($t:ty) => {{
                let b = take::<{ std::mem::size_of::<$t>() }>(bytes);
                if big {
                    <$t>::from_be_bytes(b)
                } else {
                    <$t>::from_le_bytes(b)
                }
            }};
        }
        match self {
            Numeric::I8 => f64::from(from!(i8)),
            Numeric::I16 => f64::from(from!(i16)),
            Numeric::I32 => f64::from(from!(i32)),
            Numeric::I64 => from!(i64) as f64,
            Numeric::U8 => f64::from(from!(u8)),
            Numeric::U16 => f64::from(from!(u16)),
            Numeric::U32 => f64::from(from!(u32)),
            Numeric::U64 => from!(u64) as f64,
            Numeric::F32 => f64::from(from!(f32)),
            Numeric::F64 => from!(f64),
        }
    }
}

/// Values decoded per read: the bytes are read in blocks and decoded from memory, a third of
/// the time reading each value from the stream takes.
const BLOCK_VALUES: usize = 8192;

/// `count` values of `item` bytes each, decoded by `decode`.
fn read_values(
    mut reader: impl Read,
    (count, item): (u64, usize),
    decode: impl Fn(&[u8]) -> f64,
) -> Result<Vec<f64>, ArrayProblem> {
    let capacity = usize::try_from(count).map_or(FIRST_CAPACITY, |c| c.min(FIRST_CAPACITY));
    let mut values = Vec::with_capacity(capacity);
    let mut block = vec![0u8; BLOCK_VALUES * item];
    let mut done: u64 = 0;
    while done < count {
        let want = usize::try_from(count - done).map_or(BLOCK_VALUES, |n| n.min(BLOCK_VALUES));
        let bytes = &mut block[..want * item];
        let filled = fill(&mut reader, bytes)
            .map_err(|e| malformed(&format!("cannot read value {} of {count}: {e}", done + 1)))?;
        if filled < bytes.len() {
            let read = done + (filled / item) as u64;
            return Err(malformed(&format!(
                "the file ends after {read} of the {count} values its header declares"
            )));
        }
        values.extend(bytes.chunks_exact(item).map(&decode));
        done += want as u64;
    }
    Ok(values)
}

/// Reads into `buf` until it is full or the stream ends: the bytes read.
fn fill(reader: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match reader.read(&mut buf[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// `values` of an array of `shape` stored in Fortran order (the first index fastest, as
/// MATLAB stores arrays too) rearranged in C order (the last index fastest).
pub(crate) fn c_order(shape: &[usize], values: &[f64]) -> Vec<f64> {
    let mut strides = Vec::with_capacity(shape.len());
    let mut stride = 1;
    for &d in shape {
        strides.push(stride);
        stride *= d;
    }
    let mut index = vec![0usize; shape.len()];
    let mut out = Vec::with_capacity(values.len());
    for _ in 0..values.len() {
        out.push(
            values[index
                .iter()
                .zip(&strides)
                .map(|(i, s)| i * s)
                .sum::<usize>()],
        );
        for axis in (0..shape.len()).rev() {
            index[axis] += 1;
            if index[axis] < shape[axis] {
                break;
            }
            index[axis] = 0;
        }
    }
    out
}

/// A record as the bytes of a `.npz` archive (deflated entries), as `numpy.load` reads it:
/// `u` (samples x inputs) and `y` (samples x outputs), float64 in C order, and `dt`, a 0-d
/// float64 (s). Read back, it gives the record again when it has at least as many samples as
/// channels (fewer would be read as channels x samples, the longer dimension being samples).
pub fn to_npz(record: &TestRecord) -> io::Result<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let rows = |m: &faer::Mat<f64>| -> Vec<f64> {
        (0..m.nrows())
            .flat_map(|k| (0..m.ncols()).map(move |j| m[(k, j)]))
            .collect()
    };
    let shape = |m: &faer::Mat<f64>| [m.nrows() as u64, m.ncols() as u64];
    write_array(&mut zip, "u", &shape(&record.inputs), &rows(&record.inputs))?;
    write_array(
        &mut zip,
        "y",
        &shape(&record.outputs),
        &rows(&record.outputs),
    )?;
    write_array(&mut zip, "dt", &[], &[record.dt])?;
    Ok(zip.finish()?.into_inner())
}

/// Writes an entry `name.npy` holding `values` of `shape` as little-endian float64.
fn write_array(
    zip: &mut ZipWriter<Cursor<Vec<u8>>>,
    name: &str,
    shape: &[u64],
    values: &[f64],
) -> io::Result<()> {
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    zip.start_file(npyz::npz::file_name_from_array_name(name), options)?;
    // Little endian whatever the machine, so that the bytes are the same everywhere.
    let dtype = DType::Plain("<f8".parse::<TypeStr>().map_err(io::Error::other)?);
    let mut writer = npyz::WriteOptions::new()
        .dtype(dtype)
        .shape(shape)
        .writer(&mut *zip)
        .begin_nd()?;
    writer.extend(values.iter().copied())?;
    writer.finish()
}

#[cfg(test)]
mod tests;
