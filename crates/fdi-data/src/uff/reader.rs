//! The bytes of a Universal File: lines, bounded in length, and raw binary blocks, counted so
//! that an error names the line, and the bytes left known before values are set aside.

use std::fs::File;
use std::io::{BufRead, BufReader, ErrorKind, Read};
use std::path::{Path, PathBuf};

use super::UffProblem;
use crate::error::{DataError, Result};

/// The longest line read. Universal File records have 80 characters; a longer line is not
/// part of one, and is refused before it is held in memory.
pub(super) const MAX_LINE: usize = 4096;

/// A Universal File being read.
pub(super) struct Reader {
    inner: BufReader<File>,
    path: PathBuf,
    /// The line last read (1-based; 0 before the first).
    line: u64,
    /// Bytes read so far.
    consumed: u64,
    /// The file's length.
    len: u64,
    /// The line last read, without its line end.
    text: Vec<u8>,
    /// The dataset being read (1-based), once there is one.
    dataset: Option<usize>,
}

impl Reader {
    /// Opens `path`; an empty file is refused.
    pub(super) fn open(path: &Path) -> Result<Self> {
        let unreadable = |error| DataError::Unreadable {
            path: path.to_path_buf(),
            error,
        };
        let file = File::open(path).map_err(unreadable)?;
        let len = file.metadata().map_err(unreadable)?.len();
        let reader = Self {
            inner: BufReader::with_capacity(1 << 16, file),
            path: path.to_path_buf(),
            line: 0,
            consumed: 0,
            len,
            text: Vec::with_capacity(128),
            dataset: None,
        };
        if len == 0 {
            return Err(reader.fail_at(None, UffProblem::Empty));
        }
        Ok(reader)
    }

    /// The file.
    pub(super) fn path(&self) -> &Path {
        &self.path
    }

    /// The line last read (1-based).
    pub(super) fn line(&self) -> u64 {
        self.line
    }

    /// The bytes of the file not yet read.
    pub(super) fn remaining(&self) -> u64 {
        self.len.saturating_sub(self.consumed)
    }

    /// Names `dataset` (1-based) in the errors that follow.
    pub(super) fn set_dataset(&mut self, dataset: usize) {
        self.dataset = Some(dataset);
    }

    /// The dataset being read, if any.
    pub(super) fn dataset(&self) -> Option<usize> {
        self.dataset
    }

    /// The line last read, without its LF or CRLF.
    pub(super) fn text(&self) -> &[u8] {
        &self.text
    }

    /// The line last read, as error messages show it.
    pub(super) fn text_lossy(&self) -> String {
        String::from_utf8_lossy(&self.text).trim().to_string()
    }

    /// True when the line last read is blank.
    pub(super) fn is_blank(&self) -> bool {
        self.text.trim_ascii().is_empty()
    }

    /// True when the line last read is a `-1` delimiter (which opens and closes datasets).
    pub(super) fn is_delimiter(&self) -> bool {
        self.text.trim_ascii() == b"-1"
    }

    /// Reads the next line; `false` at the end of the file.
    pub(super) fn next_line(&mut self) -> Result<bool> {
        self.text.clear();
        let limit = MAX_LINE as u64 + 2;
        let n = (&mut self.inner)
            .take(limit)
            .read_until(b'\n', &mut self.text)
            .map_err(|e| self.unreadable(e))?;
        if n == 0 {
            return Ok(false);
        }
        self.consumed += n as u64;
        self.line += 1;
        if self.text.last() == Some(&b'\n') {
            self.text.pop();
            if self.text.last() == Some(&b'\r') {
                self.text.pop();
            }
        } else if n as u64 == limit {
            return Err(self.fail(UffProblem::LineTooLong { limit: MAX_LINE }));
        }
        if self.text.len() > MAX_LINE {
            return Err(self.fail(UffProblem::LineTooLong { limit: MAX_LINE }));
        }
        Ok(true)
    }

    /// Reads the next non-blank line; `false` at the end of the file.
    pub(super) fn next_nonblank(&mut self) -> Result<bool> {
        while self.next_line()? {
            if !self.is_blank() {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Fills `buf` with raw bytes; `false` when the file ends first.
    pub(super) fn read_block(&mut self, buf: &mut [u8]) -> Result<bool> {
        match self.inner.read_exact(buf) {
            Ok(()) => {
                self.consumed += buf.len() as u64;
                // An editor counts the line ends among binary bytes as lines too.
                self.line += memchr::memchr_iter(b'\n', buf).count() as u64;
                Ok(true)
            }
            Err(e) if e.kind() == ErrorKind::UnexpectedEof => Ok(false),
            Err(e) => Err(self.unreadable(e)),
        }
    }

    /// Skips `n` raw bytes; `false` when the file ends first.
    pub(super) fn skip_bytes(&mut self, mut n: u64) -> Result<bool> {
        let mut buf = [0u8; 8192];
        while n > 0 {
            let chunk = n.min(buf.len() as u64) as usize;
            if !self.read_block(&mut buf[..chunk])? {
                return Ok(false);
            }
            n -= chunk as u64;
        }
        Ok(true)
    }

    /// Skips raw bytes, binary or not and however long their lines, past the next line end
    /// that follows `    -1` (or past `    -1` at the end of the file); `false` when the file
    /// ends without one.
    pub(super) fn skip_past_delimiter(&mut self) -> Result<bool> {
        const DELIMITER: &[u8] = b"    -1";
        const KEEP: usize = DELIMITER.len() + 1;
        let ends = |line: &[u8]| {
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            line.ends_with(DELIMITER)
        };
        // The last bytes of the line so far, from buffers before this one.
        let mut carry: Vec<u8> = Vec::with_capacity(2 * KEEP);
        loop {
            let buf = match self.inner.fill_buf() {
                Ok(buf) => buf,
                Err(e) => return Err(unreadable(&self.path, e)),
            };
            if buf.is_empty() {
                return Ok(carry.trim_ascii_end().ends_with(DELIMITER));
            }
            let mut from = 0;
            for p in memchr::memchr_iter(b'\n', buf) {
                let found = if from == 0 {
                    carry.extend_from_slice(&buf[..p]);
                    ends(&carry)
                } else {
                    ends(&buf[from..p])
                };
                self.line += 1;
                from = p + 1;
                carry.clear();
                if found {
                    self.consumed += from as u64;
                    self.inner.consume(from);
                    self.text.clear();
                    return Ok(true);
                }
            }
            let rest = &buf[from..];
            carry.extend_from_slice(&rest[rest.len().saturating_sub(KEEP)..]);
            carry.drain(..carry.len().saturating_sub(KEEP));
            let n = buf.len();
            self.consumed += n as u64;
            self.inner.consume(n);
        }
    }

    /// `problem` at the line last read, in the dataset being read.
    pub(super) fn fail(&self, problem: UffProblem) -> DataError {
        self.fail_at(Some(self.line).filter(|&l| l > 0), problem)
    }

    /// `problem` at `line`, in the dataset being read.
    pub(super) fn fail_at(&self, line: Option<u64>, problem: UffProblem) -> DataError {
        DataError::Uff {
            path: self.path.clone(),
            line,
            dataset: self.dataset,
            problem,
        }
    }

    fn unreadable(&self, error: std::io::Error) -> DataError {
        unreadable(&self.path, error)
    }
}

fn unreadable(path: &Path, error: std::io::Error) -> DataError {
    DataError::Unreadable {
        path: path.to_path_buf(),
        error,
    }
}
