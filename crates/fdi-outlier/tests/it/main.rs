//! Integration tests of `fdi-outlier`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod coefficients;
mod properties;
