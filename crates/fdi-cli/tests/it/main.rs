//! Integration tests of the `fdi` binary, one test binary with a module per command.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod classify;
mod cli;
mod common;
mod determinism;
mod diagnose;
mod diagnose_errors;
mod formats;
mod identify;
mod outputs;
mod reliability;
mod simulate;
mod sizes;
