//! Integration tests of `fdi-expert`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod boundaries;
mod common;
mod edges;
mod improved;
mod naming;
mod surface;
mod tables;
