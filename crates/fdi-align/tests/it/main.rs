//! Integration tests of `fdi-align`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod properties;
