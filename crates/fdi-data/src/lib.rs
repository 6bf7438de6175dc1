//! Test records and where they come from: the ground level of `fdi`.
//!
//! A [`TestRecord`] is one vibration test: the recorded commands (samples x inputs), the
//! measured responses (samples x outputs) and the sample interval. A [`RecordSource`] hands
//! out the records of a data set one at a time, so that no command needs a whole data set in
//! memory: a directory of CSV files ([`CsvDirectory`]), records in memory, or (in
//! `fdi-pipeline`) a simulator. [`read_test`] reads one CSV file, streaming it, and
//! [`to_csv`] writes one in the same layout. Every error is a [`DataError`] that names the
//! file, the line when there is one, and what is wrong ([`CsvProblem`]). [`read_uff`] reads a
//! test from a Universal File (dataset 58, ASCII or binary 58b: one time response per channel,
//! excitation forces the inputs by default, [`UffChannels`] to name them by node and direction)
//! with its channels' units ([`UffInfo`]), and [`UffDirectory`] is a directory of them.
//!
//! The simulator (`fdi-structure`), the pipeline, the command line and xtask use this crate;
//! the analysis crates (`fdi-era` to `fdi-expert`) work on borrowed matrices and do not.
//!
//! ```
//! use fdi_data::{Columns, RecordSource, TestRecord, read_test, to_csv};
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
//! let back = read_test(&path, &Columns::default(), 0)?;
//! assert_eq!(back.outputs, record.outputs);
//! assert!((back.dt - 0.01).abs() < 1e-15);
//! assert_eq!(vec![record].load(0)?.samples(), 4);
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
