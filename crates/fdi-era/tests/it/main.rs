//! Integration tests of `fdi-era`, one binary with a module per topic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;
mod conditioning;
mod emac_known;
mod errors;
mod exact;
mod impulse;
mod layout;
mod matching_close;
mod okid;
mod okid_api;
mod order;
mod order_rule;
mod realization;
mod settings;
mod shapes;
mod sizing;
mod spectrum;
mod stabilisation;
