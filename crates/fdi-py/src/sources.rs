//! The tests a baseline or a diagnosis reads: a directory of test files, or a list whose items
//! are `(u, y)` array pairs, `fdi.Record`s or paths of test files in any supported format.

use std::path::{Path, PathBuf};

use faer::MatRef;
use fdi_data::{DataDirectory, DataError, ReadOptions, RecordSource, TestRecord};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use crate::arrays::{ArrayIn, channels};
use crate::errors;
use crate::records::Record;

/// How the reports name the data of tests given as a list rather than a directory.
pub const LISTED: &str = "(tests given in Python)";

/// One test as given.
pub enum Given<'py> {
    Arrays {
        u: ArrayIn<'py>,
        y: ArrayIn<'py>,
        dt: f64,
    },
    File(PathBuf),
}

/// The tests of one call, held (arrays borrowed) while it runs.
pub enum Tests<'py> {
    /// A directory of test files.
    Directory(PathBuf),
    /// A list of tests.
    List(Vec<Given<'py>>),
}

/// A path given as `str` or `os.PathLike`, if `obj` is one.
fn as_path(obj: &Bound<'_, PyAny>) -> Option<PathBuf> {
    if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__").unwrap_or(false) {
        obj.extract::<PathBuf>().ok()
    } else {
        None
    }
}

impl<'py> Tests<'py> {
    /// Parses `tests`: a directory, one file, or a list (or tuple of more than two items) of
    /// tests. `dt` is the sample interval of array pairs.
    pub fn parse(tests: &Bound<'py, PyAny>, dt: Option<f64>) -> PyResult<Self> {
        if let Some(path) = as_path(tests) {
            return Ok(if path.is_dir() {
                Tests::Directory(path)
            } else {
                Tests::List(vec![Given::File(path)])
            });
        }
        if !(tests.is_instance_of::<PyList>() || tests.is_instance_of::<PyTuple>()) {
            return Err(PyTypeError::new_err(format!(
                "tests must be a directory, a file or a list of tests, not {}",
                tests.get_type().name()?
            )));
        }
        let mut items = Vec::new();
        for (k, item) in tests.try_iter()?.enumerate() {
            items.push(given(&item?, dt, k)?);
        }
        Ok(Tests::List(items))
    }

    /// Where the tests came from, as the reports say it: the directory, or [`LISTED`].
    pub fn label(&self) -> String {
        match self {
            Tests::Directory(dir) => dir.display().to_string(),
            Tests::List(_) => LISTED.to_string(),
        }
    }

    /// The tests as a record source that reads files with `reading`.
    pub fn source<'a>(&'a self, reading: &'a ReadOptions) -> PyResult<Source<'a>> {
        match self {
            Tests::Directory(dir) => DataDirectory::open(dir, reading.clone())
                .map(Source::Directory)
                .map_err(errors::data),
            Tests::List(items) => {
                let mut views = Vec::with_capacity(items.len());
                for item in items {
                    views.push(match item {
                        Given::Arrays { u, y, dt } => View::Arrays {
                            u: u.view()?,
                            y: y.view()?,
                            dt: *dt,
                        },
                        Given::File(path) => View::File(path),
                    });
                }
                Ok(Source::List(ListSource { views, reading }))
            }
        }
    }
}

/// Test `k` of a list: a `Record`, a `(u, y)` pair or a path.
fn given<'py>(item: &Bound<'py, PyAny>, dt: Option<f64>, k: usize) -> PyResult<Given<'py>> {
    if let Ok(record) = item.cast::<Record>() {
        let record = record.get();
        let py = item.py();
        return Ok(Given::Arrays {
            u: channels(record.u.bind(py).as_any(), "u")?,
            y: channels(record.y.bind(py).as_any(), "y")?,
            dt: record.dt,
        });
    }
    if let Some(path) = as_path(item) {
        return Ok(Given::File(path));
    }
    let pair = item
        .cast::<PyTuple>()
        .ok()
        .filter(|t| t.len() == 2)
        .map(|t| (t.get_item(0), t.get_item(1)));
    let Some((Ok(u), Ok(y))) = pair else {
        return Err(PyTypeError::new_err(format!(
            "test {}: expected a (u, y) tuple of arrays, an fdi.Record or a path, not {}",
            k + 1,
            item.get_type().name()?
        )));
    };
    let Some(dt) = dt else {
        return Err(errors::data_message(format!(
            "test {}: (u, y) arrays need the sample interval: give dt",
            k + 1
        )));
    };
    Ok(Given::Arrays {
        u: channels(&u, "u")?,
        y: channels(&y, "y")?,
        dt,
    })
}

/// One test of a list, borrowed.
enum View<'a> {
    Arrays {
        u: MatRef<'a, f64>,
        y: MatRef<'a, f64>,
        dt: f64,
    },
    File(&'a Path),
}

/// A list of tests as a record source: arrays are copied into a record when a worker loads
/// them, files read then.
pub struct ListSource<'a> {
    views: Vec<View<'a>>,
    reading: &'a ReadOptions,
}

impl RecordSource for ListSource<'_> {
    fn len(&self) -> usize {
        self.views.len()
    }

    fn load(&self, index: usize) -> fdi_data::Result<TestRecord> {
        match self.views.get(index) {
            Some(View::Arrays { u, y, dt }) => Ok(TestRecord {
                index: index as u64,
                dt: *dt,
                inputs: u.to_owned(),
                outputs: y.to_owned(),
            }),
            Some(View::File(path)) => fdi_data::read_file(path, self.reading, index as u64),
            None => Err(DataError::NoTest {
                index,
                count: self.views.len(),
            }),
        }
    }

    fn name(&self, index: usize) -> String {
        match self.views.get(index) {
            Some(View::File(path)) => path.display().to_string(),
            _ => format!("test {}", index + 1),
        }
    }
}

/// The tests of a call as the pipeline reads them.
pub enum Source<'a> {
    /// A directory's files, in its order.
    Directory(DataDirectory),
    /// A list.
    List(ListSource<'a>),
}

impl Source<'_> {
    /// The source as the pipeline takes it.
    pub fn records(&self) -> &dyn RecordSource {
        match self {
            Source::Directory(d) => d,
            Source::List(l) => l,
        }
    }
}
