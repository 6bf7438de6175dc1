//! Integration tests of `fdi-data`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod corrupt;
mod limits;
mod mat;
mod npy;
mod read;
mod record;
mod roundtrip;
mod text;
mod uff;

/// The file names of a directory source's files, in its order.
fn file_names<'a>(files: impl Iterator<Item = &'a std::path::Path>) -> Vec<String> {
    files
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}
