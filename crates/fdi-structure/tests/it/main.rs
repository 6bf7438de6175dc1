//! Integration tests of `fdi-structure`, one binary with a module per topic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod actuators;
mod common;
mod elements;
mod faults;
mod frames;
mod modal;
mod models;
mod offsets;
mod properties;
mod response;
mod robustness;
mod sensors;
mod springs;
mod sweep;
mod text;
