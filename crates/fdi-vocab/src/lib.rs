//! The shared vocabulary of `fdi`: what the statistics produce and the rules read.
//!
//! [`Coefficients`] are the six coefficients of the paper's Table 1 (with the two facts the
//! rules need besides); [`Coefficient`] names each one, once, for every table, JSON file and
//! report; [`Evidence`] is what the Markov parameters say without any alignment (the gains of
//! each output and input, the misfit). `fdi-outlier` produces the coefficients, the pipeline the
//! evidence, and `fdi-expert` reads both; neither side depends on the other, only on this
//! crate, which depends on nothing numerical.
//!
//! ```
//! use fdi_vocab::{Coefficient, Coefficients};
//!
//! let c = Coefficients {
//!     a_dis_chg: 1.94, b_dis_chg: 1.14, c_dis_chg: 58.2, n_cc: 11.3,
//!     c_disrow_peak: 111.0, f_chg: 1.14, c_disrow_peak_row: Some(0), n_cc_healthy: None,
//!     f_chg_median: None,
//! };
//! let names: Vec<&str> = c.named().iter().map(|(k, _)| k.symbol()).collect();
//! assert_eq!(names, ["A_dis_chg", "B_dis_chg", "C_dis_chg", "n_cc", "C_disrow_peak", "f_chg"]);
//! assert_eq!(c.get(Coefficient::CDisChg), 58.2);
//! assert!(c.check().is_ok());
//! # Ok::<(), fdi_vocab::VocabError>(())
//! ```

mod coefficients;
mod error;
mod number;
pub mod one_based;
pub mod text_form;
mod toml_error;

pub use coefficients::{Coefficient, Coefficients, Evidence};
pub use error::{Result, VocabError};
pub use number::Number;
pub use toml_error::TomlError;
