//! A reader that refuses a line longer than the file can validly hold, before the CSV reader
//! buffers it: a single 200 MB line would otherwise take 2 GB to report.

use std::io::{self, Read};

/// The longest header line read (1 MiB: tens of thousands of named columns).
pub const MAX_HEADER_LINE: usize = 1 << 20;

/// Bytes a data cell may take, quotes and padding included: a 17-digit number with sign and
/// exponent takes 24.
pub const MAX_CELL_BYTES: usize = 64;

/// The longest valid data line of a file with `columns` columns.
pub fn max_data_line(columns: usize) -> usize {
    columns
        .saturating_mul(MAX_CELL_BYTES + 1)
        .saturating_add(256)
}

/// Passes bytes through, failing once a line grows beyond `limit` bytes.
pub struct LineLimited<R> {
    inner: R,
    limit: usize,
    since_newline: usize,
    /// The limit that was exceeded, once it was.
    exceeded: Option<usize>,
}

impl<R: Read> LineLimited<R> {
    /// `inner` with lines of at most `limit` bytes.
    pub fn new(inner: R, limit: usize) -> Self {
        Self {
            inner,
            limit,
            since_newline: 0,
            exceeded: None,
        }
    }

    /// Changes the limit for the lines still to come (the current line included).
    pub fn set_limit(&mut self, limit: usize) {
        self.limit = limit;
    }

    /// The limit a line exceeded, if one did.
    pub fn exceeded(&self) -> Option<usize> {
        self.exceeded
    }
}

impl<R: Read> Read for LineLimited<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if let Some(limit) = self.exceeded {
            return Err(too_long(limit));
        }
        let n = self.inner.read(buf)?;
        let mut start = 0;
        let mut carried = self.since_newline;
        // memchr: this runs over every byte of every record, ahead of the CSV parser.
        for end in memchr::memchr_iter(b'\n', &buf[..n]).chain(std::iter::once(n)) {
            let length = carried + (end - start);
            if length > self.limit {
                self.exceeded = Some(self.limit);
                return Err(too_long(self.limit));
            }
            self.since_newline = length;
            carried = 0;
            start = end + 1;
        }
        Ok(n)
    }
}

fn too_long(limit: usize) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("a line longer than {limit} bytes"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(text: &[u8], limit: usize, chunk: usize) -> Result<Vec<u8>, usize> {
        // Reads in chunks of `chunk` bytes, so a line can span reads.
        struct Chunks<'a>(&'a [u8], usize);
        impl Read for Chunks<'_> {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let n = self.0.len().min(self.1).min(buf.len());
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let mut reader = LineLimited::new(Chunks(text, chunk), limit);
        let mut out = Vec::new();
        match reader.read_to_end(&mut out) {
            Ok(_) => Ok(out),
            Err(_) => Err(reader.exceeded().unwrap_or(0)),
        }
    }

    #[test]
    fn lines_up_to_the_limit_pass_whole_and_a_longer_one_fails() {
        let text = b"abcd\nefgh\n\nij";
        for chunk in [1, 3, 64] {
            assert_eq!(read_all(text, 4, chunk).unwrap(), text, "chunk {chunk}");
            assert_eq!(
                read_all(b"abcd\nefghi\n", 4, chunk),
                Err(4),
                "chunk {chunk}"
            );
            // The last line, without a newline, counts too.
            assert_eq!(read_all(b"ab\nabcde", 4, chunk), Err(4), "chunk {chunk}");
        }
    }

    #[test]
    fn the_longest_valid_data_line_grows_with_the_columns() {
        assert_eq!(max_data_line(0), 256);
        assert_eq!(max_data_line(10), 10 * 65 + 256);
        assert_eq!(max_data_line(usize::MAX), usize::MAX);
    }
}
