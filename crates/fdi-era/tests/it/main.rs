//! Integration tests of `fdi-era`, one binary with a module per topic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;
mod conditioning;
mod errors;
mod exact;
mod impulse;
mod okid;
mod order;
mod shapes;
