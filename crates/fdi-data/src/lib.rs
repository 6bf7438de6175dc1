//! Test records and where they come from: the ground level of `fdi`.
//!
//! A [`TestRecord`] is one vibration test: the recorded commands (samples x inputs), the
//! measured responses (samples x outputs) and the sample interval. A [`RecordSource`] hands
//! out the records of a data set one at a time, so that no command needs a whole data set in
//! memory: a directory of test files ([`DataDirectory`]), records in memory, or (in
//! `fdi-pipeline`) a simulator.
//!
//! [`read_file`] reads one test in any supported [`Format`], found from the file's first bytes
//! or its extension, so one directory may mix them:
//! - delimited text (comma, semicolon with a decimal comma, tab or whitespace), with a time
//!   column or a sample interval given, streamed row by row;
//! - Universal Files, dataset 58 and binary 58b ([`read_uff`] also returns the channels' nodes,
//!   directions and units, [`UffInfo`]);
//! - NumPy `.npy` and `.npz`, and MATLAB level 5 `.mat` (v6 and v7).
//!
//! [`ReadOptions`] name the channels in each format's words and give what a file may lack.
//! [`to_csv`] and [`to_npz`] write a record back. Every error is a [`DataError`] that names the
//! file, the line or dataset when there is one, and what is wrong ([`CsvProblem`],
//! [`UffProblem`], [`ArrayProblem`]).
//!
//! The simulator (`fdi-structure`), the pipeline, the command line and xtask use this crate;
//! the analysis crates (`fdi-era` to `fdi-expert`) work on borrowed matrices and do not.
//!
//! ```
//! use fdi_data::{Delimiter, ReadOptions, RecordSource, TestRecord, read_file, to_csv};
//! use faer::Mat;
//!
//! let record = TestRecord {
//!     index: 0,
//!     dt: 0.01,
//!     inputs: Mat::from_fn(4, 1, |k, _| k as f64),
//!     outputs: Mat::from_fn(4, 2, |k, i| (k * (i + 1)) as f64 * 0.5),
//! };
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("test-001.csv");
//! std::fs::write(&path, to_csv(&record, None))?;
//! let back = read_file(&path, &ReadOptions::default(), 0)?;
//! assert_eq!(back.outputs, record.outputs);
//! assert!((back.dt - 0.01).abs() < 1e-15);
//! assert_eq!(vec![record].load(0)?.samples(), 4);
//!
//! // A logger's file: semicolons, decimal commas, no time column, 100 Hz.
//! let log = dir.path().join("log.txt");
//! std::fs::write(&log, "force;acc\n0,5;1,25\n1,5;-2,0\n")?;
//! let options = ReadOptions {
//!     columns: fdi_data::Columns {
//!         inputs: Some(vec!["force".into()]),
//!         outputs: Some(vec!["acc".into()]),
//!     },
//!     dt: Some(0.01),
//!     ..ReadOptions::default()
//! };
//! let logged = read_file(&log, &options, 0)?;
//! assert_eq!((logged.inputs[(1, 0)], logged.outputs[(0, 0)]), (1.5, 1.25));
//! assert_eq!(Delimiter::detect("force;acc"), Some(Delimiter::Semicolon));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod arrays;
mod directory;
mod error;
mod format;
mod glitch;
mod limit;
mod listing;
mod mat;
mod npy;
mod options;
mod read;
mod record;
mod source;
mod uff;
mod write;

pub use directory::{DataDirectory, read_file};
pub use error::{ArrayProblem, CsvProblem, DataError, Result, Role};
pub use format::{Format, Unsupported};
pub use glitch::{GLITCH_Z, Glitch};
pub use npy::to_npz;
pub use options::{Delimiter, OptionsProblem, ParseDelimiterError, ReadOptions};
pub use read::{Columns, TIME_TOLERANCE};
pub use record::TestRecord;
pub use source::RecordSource;
pub use uff::{
    NodeDof, ParseNodeDofError, UffAbscissaPart, UffAxis, UffChannel, UffChannels, UffInfo,
    UffPlace, UffPrecision, UffProblem, read_uff,
};
pub use write::to_csv;
