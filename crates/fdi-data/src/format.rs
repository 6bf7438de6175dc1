//! Which format a test file is in: by its first bytes when they say (NumPy, zip, MATLAB, HDF5),
//! else by its extension, so that one directory may mix formats.

use std::fmt;
use std::io::Read;
use std::path::Path;

use crate::error::{DataError, Result};

/// A test file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Delimited text (`.csv`, `.txt`, `.tsv`, `.dat`): comma, semicolon, tab or whitespace.
    Text,
    /// Universal File, dataset 58 or 58b (`.uff`, `.unv`).
    Uff,
    /// A NumPy array (`.npy`).
    Npy,
    /// NumPy arrays in a zip archive (`.npz`).
    Npz,
    /// A MATLAB level 5 MAT-file (`.mat`, v6 and v7).
    Mat,
}

impl Format {
    /// Every format, in the order messages list them.
    pub const ALL: [Format; 5] = [
        Format::Text,
        Format::Uff,
        Format::Npy,
        Format::Npz,
        Format::Mat,
    ];

    /// The extensions of the format (lower case, without the dot).
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            Format::Text => &["csv", "txt", "tsv", "dat"],
            Format::Uff => &["uff", "unv"],
            Format::Npy => &["npy"],
            Format::Npz => &["npz"],
            Format::Mat => &["mat"],
        }
    }

    /// The format of an extension (either case), if it is one of ours.
    pub fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?;
        Format::ALL
            .into_iter()
            .find(|f| f.extensions().iter().any(|x| ext.eq_ignore_ascii_case(x)))
    }

    /// The format of a file: its magic bytes when they name a binary format (a `.dat` that is
    /// a NumPy array is read as one), else its extension. A MATLAB v7.3 file (HDF5) and a file
    /// of no known extension or signature are refused, naming the file.
    pub fn of_file(path: &Path) -> Result<Format> {
        let mut head = [0u8; 128];
        let read = std::fs::File::open(path)
            .and_then(|mut f| read_up_to(&mut f, &mut head))
            .map_err(|error| DataError::Unreadable {
                path: path.to_path_buf(),
                error,
            })?;
        let head = &head[..read];
        match sniff(head) {
            Some(Sniffed::Format(format)) => Ok(format),
            Some(Sniffed::MatV73) => Err(DataError::Unsupported {
                path: path.to_path_buf(),
                what: Unsupported::MatV73,
            }),
            None => Format::from_extension(path).ok_or_else(|| DataError::Unsupported {
                path: path.to_path_buf(),
                what: Unsupported::Extension,
            }),
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Text => "delimited text",
            Format::Uff => "Universal File (dataset 58)",
            Format::Npy => "NumPy .npy",
            Format::Npz => "NumPy .npz",
            Format::Mat => "MATLAB .mat",
        })
    }
}

/// What a file's first bytes say.
enum Sniffed {
    Format(Format),
    MatV73,
}

/// The signature of the file's first bytes, if it has one we know.
fn sniff(head: &[u8]) -> Option<Sniffed> {
    if head.starts_with(b"\x93NUMPY") {
        return Some(Sniffed::Format(Format::Npy));
    }
    if head.starts_with(b"PK\x03\x04") || head.starts_with(b"PK\x05\x06") {
        return Some(Sniffed::Format(Format::Npz));
    }
    if head.starts_with(b"MATLAB 7.3") || head.starts_with(b"\x89HDF\r\n\x1a\n") {
        return Some(Sniffed::MatV73);
    }
    // Level 5: 116 bytes of text, 8 of subsystem offset, the version 0x0100 and "IM" or "MI".
    if head.starts_with(b"MATLAB 5.0 MAT-file")
        || (head.len() >= 128 && matches!(&head[124..128], b"\x00\x01IM" | b"\x01\x00MI"))
    {
        return Some(Sniffed::Format(Format::Mat));
    }
    None
}

/// Reads up to `buf.len()` bytes, fewer only at the end of the file.
fn read_up_to(file: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match file.read(&mut buf[filled..])? {
            0 => break,
            n => filled += n,
        }
    }
    Ok(filled)
}

/// A file `fdi` recognises but cannot read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unsupported {
    /// A MATLAB v7.3 MAT-file, which is HDF5.
    MatV73,
    /// An extension and first bytes of no supported format.
    Extension,
}

impl fmt::Display for Unsupported {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unsupported::MatV73 => f.write_str(
                "a MATLAB v7.3 MAT-file (HDF5), which fdi does not read; save it with \
                 `save(name, '-v7')` or as .npz",
            ),
            Unsupported::Extension => write!(
                f,
                "not a test file of a known format ({})",
                crate::listing::known_extensions()
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signatures_name_the_binary_formats() {
        let fmt = |head: &[u8]| match sniff(head) {
            Some(Sniffed::Format(f)) => Some(f),
            _ => None,
        };
        assert_eq!(fmt(b"\x93NUMPY\x01\x00"), Some(Format::Npy));
        assert_eq!(fmt(b"PK\x03\x04rest"), Some(Format::Npz));
        assert_eq!(fmt(b"MATLAB 5.0 MAT-file, Platform"), Some(Format::Mat));
        let mut level5 = [b' '; 128];
        level5[124..].copy_from_slice(b"\x00\x01IM");
        assert_eq!(fmt(&level5), Some(Format::Mat));
        assert!(matches!(
            sniff(b"MATLAB 7.3 MAT-file"),
            Some(Sniffed::MatV73)
        ));
        assert!(matches!(
            sniff(b"\x89HDF\r\n\x1a\nxx"),
            Some(Sniffed::MatV73)
        ));
        assert_eq!(fmt(b"time,u1,y1\n"), None);
        assert_eq!(fmt(b"    -1\n    58\n"), None);
    }

    #[test]
    fn extensions_name_formats_in_either_case() {
        for (name, format) in [
            ("a.CSV", Some(Format::Text)),
            ("a.tsv", Some(Format::Text)),
            ("b.Unv", Some(Format::Uff)),
            ("c.npy", Some(Format::Npy)),
            ("d.NPZ", Some(Format::Npz)),
            ("e.mat", Some(Format::Mat)),
            ("f.xlsx", None),
            ("g", None),
        ] {
            assert_eq!(Format::from_extension(Path::new(name)), format, "{name}");
        }
    }
}
