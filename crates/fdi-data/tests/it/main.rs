//! Integration tests of `fdi-data`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod limits;
mod read;
mod record;
mod roundtrip;
