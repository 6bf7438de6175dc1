//! Integration tests of `fdi-align`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod ill_conditioned;
mod output_norm;
mod properties;
mod surface;
