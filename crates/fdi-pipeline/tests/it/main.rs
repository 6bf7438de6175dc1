//! Integration tests of `fdi-pipeline`: the Table 2 study at reduced size.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod baseline;
mod calibration;
mod common;
mod identify;
mod inputs;
mod properties;
mod robustness;
mod study;
mod sweep_config;
mod variability;
mod zeros;
