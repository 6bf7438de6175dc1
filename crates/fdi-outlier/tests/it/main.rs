//! Integration tests of `fdi-outlier`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod coefficients;
mod modes;
mod properties;
mod settings;
mod shrinkage;
