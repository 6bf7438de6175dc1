//! Any test file, and a directory of them: each file read in its own format, found from its
//! first bytes or its extension, so that one directory may mix formats.

use std::path::{Path, PathBuf};

use crate::error::{DataError, Result};
use crate::uff::{UffChannels, UffInfo};
use crate::{Format, ReadOptions, RecordSource, TestRecord};

/// Reads one test in whatever supported format `path` holds (see [`Format::of_file`]), with
/// `options` naming its channels in that format's words; `index` is the record's index.
/// Errors name the file and, for a binary format, the format.
pub fn read_file(path: &Path, options: &ReadOptions, index: u64) -> Result<TestRecord> {
    let reading = Reading::check(options)?;
    reading.read(path, Format::of_file(path)?, index)
}

/// Read options checked once: the interval, and the channels as node and direction when a
/// Universal File is to be read.
#[derive(Debug, Clone)]
struct Reading {
    options: ReadOptions,
    /// The channels as a Universal File names them; `Err` (the text that is no node and
    /// direction) only matters when a Universal File is read.
    uff: std::result::Result<UffChannels, crate::ParseNodeDofError>,
}

impl Reading {
    fn check(options: &ReadOptions) -> Result<Self> {
        options
            .check()
            .map_err(|problem| DataError::Options { problem })?;
        Ok(Self {
            options: options.clone(),
            uff: UffChannels::from_columns(&options.columns),
        })
    }

    fn uff_channels(&self, path: &Path) -> Result<&UffChannels> {
        self.uff.as_ref().map_err(|e| DataError::Uff {
            path: path.to_path_buf(),
            line: None,
            dataset: None,
            problem: crate::UffProblem::NotNodeDof {
                text: e.text.clone(),
            },
        })
    }

    fn read(&self, path: &Path, format: Format, index: u64) -> Result<TestRecord> {
        self.read_with_info(path, format, index).map(|(r, _)| r)
    }

    fn read_with_info(
        &self,
        path: &Path,
        format: Format,
        index: u64,
    ) -> Result<(TestRecord, Option<UffInfo>)> {
        let options = &self.options;
        match format {
            Format::Text => crate::read::read_text(path, options, index).map(|r| (r, None)),
            Format::Uff => {
                let (record, info) = crate::read_uff(path, self.uff_channels(path)?, index)?;
                check_uff_interval(path, &record, options)?;
                Ok((record, Some(info)))
            }
            Format::Npy => crate::npy::read_npy(path, options, index).map(|r| (r, None)),
            Format::Npz => crate::npy::read_npz(path, options, index).map(|r| (r, None)),
            Format::Mat => crate::mat::read_mat(path, options, index).map(|r| (r, None)),
        }
    }
}

/// A Universal File's abscissa increment must agree with an interval given.
fn check_uff_interval(path: &Path, record: &TestRecord, options: &ReadOptions) -> Result<()> {
    match options.dt {
        Some(given) if !crate::read::same_step(record.dt, given) => Err(DataError::Uff {
            path: path.to_path_buf(),
            line: None,
            dataset: None,
            problem: crate::UffProblem::IntervalDisagrees {
                file: record.dt,
                given,
            },
        }),
        _ => Ok(()),
    }
}

/// The test files of a directory (sorted by name, of every supported format), read when asked
/// for, each in its own format.
#[derive(Debug, Clone)]
pub struct DataDirectory {
    files: Vec<(PathBuf, Format)>,
    reading: Reading,
    hidden: usize,
}

impl DataDirectory {
    /// Lists the test files of `dir`: every file whose extension is one of a supported format
    /// ([`Format::extensions`]), its format then confirmed by its first bytes. Hidden files (a
    /// name starting with `.`, such as the `._test-001.csv` resource forks macOS leaves on
    /// shared drives) are skipped and counted. The options are checked here, once.
    pub fn open(dir: &Path, options: ReadOptions) -> Result<Self> {
        let reading = Reading::check(&options)?;
        let extensions: Vec<&str> = Format::ALL
            .iter()
            .flat_map(|f| f.extensions().iter().copied())
            .collect();
        let (paths, hidden) = crate::listing::list_files(dir, &extensions)?;
        if paths.is_empty() {
            return Err(DataError::NoTestFiles {
                path: dir.to_path_buf(),
            });
        }
        let files = paths
            .into_iter()
            .map(|p| Format::of_file(&p).map(|f| (p, f)))
            .collect::<Result<Vec<_>>>()?;
        for (path, format) in &files {
            if *format == Format::Uff {
                reading.uff_channels(path)?;
            }
        }
        Ok(Self {
            files,
            reading,
            hidden,
        })
    }

    /// How many hidden test files were skipped.
    pub fn hidden_skipped(&self) -> usize {
        self.hidden
    }

    /// The files, in test order.
    pub fn files(&self) -> impl ExactSizeIterator<Item = &Path> {
        self.files.iter().map(|(p, _)| p.as_path())
    }

    /// The format of file `index` (0-based).
    pub fn format(&self, index: usize) -> Option<Format> {
        self.files.get(index).map(|(_, f)| *f)
    }

    /// The formats of the files, each once, in [`Format::ALL`] order.
    pub fn formats(&self) -> Vec<Format> {
        Format::ALL
            .into_iter()
            .filter(|f| self.files.iter().any(|(_, g)| g == f))
            .collect()
    }

    /// Test `index` (0-based) and, for a Universal File, what it says about its channels.
    pub fn load_with_info(&self, index: usize) -> Result<(TestRecord, Option<UffInfo>)> {
        let (path, format) = self.files.get(index).ok_or(DataError::NoTest {
            index,
            count: self.files.len(),
        })?;
        self.reading.read_with_info(path, *format, index as u64)
    }
}

impl RecordSource for DataDirectory {
    fn len(&self) -> usize {
        self.files.len()
    }

    fn load(&self, index: usize) -> Result<TestRecord> {
        self.load_with_info(index).map(|(record, _)| record)
    }

    fn name(&self, index: usize) -> String {
        self.files.get(index).map_or_else(
            || format!("test {}", index + 1),
            |(p, _)| p.display().to_string(),
        )
    }
}
