//! Tests held as numeric arrays (NumPy `.npy`/`.npz`, MATLAB `.mat`): the rules that turn
//! arrays into a record, shared by every binary format so that they orient, select and check
//! channels alike.
//!
//! A matrix is read with its samples along the longer dimension (a record has far more samples
//! than channels, and MATLAB's `t = 0:dt:T` and `u = sin(t)` are row vectors); a vector is one
//! channel. Named arrays (`.npz`, `.mat`) give the inputs `u` and the outputs `y` by default,
//! or the arrays `--inputs`/`--outputs` name, their columns in order; a single matrix (`.npy`)
//! gives the columns `--inputs`/`--outputs` number from 1. The sample interval is the scalar
//! `dt`, or the step of the vector `t` (uniform as a CSV time column must be), or the one given
//! (`--dt`/`--sample-rate`); two of them must agree.

use std::path::Path;

use crate::error::{DataError, Result, Role};
use crate::format::Format;
use crate::options::ReadOptions;
use crate::read::{self, to_matrix};
use crate::{ArrayProblem, TestRecord};

/// A numeric array of a file, converted to `f64`: its name (`None` for `.npy`), its shape
/// (outermost first, as NumPy and MATLAB give it) and its values in row-major (C) order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Array {
    pub name: Option<String>,
    pub shape: Vec<usize>,
    pub values: Vec<f64>,
}

/// An array's channels: samples x channels, column-major (one vector per channel).
#[derive(Debug)]
struct Channels {
    samples: usize,
    columns: Vec<Vec<f64>>,
}

impl Array {
    /// The array's name as messages give it.
    fn shown_name(&self) -> String {
        self.name.clone().unwrap_or_else(|| "the array".into())
    }

    /// Samples x channels, samples along the longer dimension; a vector is one channel.
    fn channels(&self) -> Result<Channels, ArrayProblem> {
        let dims: Vec<usize> = self.shape.iter().copied().filter(|&d| d != 1).collect();
        let (rows, cols) = match (dims.as_slice(), self.shape.as_slice()) {
            (_, []) | ([], _) => (self.values.len(), 1),
            ([n], _) => (*n, 1),
            (_, [r, c]) => (*r, *c),
            _ => {
                return Err(ArrayProblem::NotAMatrix {
                    name: self.shown_name(),
                    shape: self.shape.clone(),
                });
            }
        };
        // Row-major storage: element (r, c) at r * cols + c.
        let transposed = cols > rows;
        let (samples, channels) = if transposed {
            (cols, rows)
        } else {
            (rows, cols)
        };
        let at = |k: usize, j: usize| {
            if transposed {
                j * cols + k
            } else {
                k * cols + j
            }
        };
        // The first non-finite value in sample order, then channel order, is the one named.
        if self.values.iter().any(|v| !v.is_finite()) {
            let (k, j) = (0..self.values.len())
                .filter(|&i| !self.values[i].is_finite())
                .map(|i| {
                    let (r, c) = (i / cols, i % cols);
                    if transposed { (c, r) } else { (r, c) }
                })
                .min()
                .unwrap_or((0, 0));
            return Err(ArrayProblem::NonFinite {
                name: self.shown_name(),
                sample: k + 1,
                channel: j + 1,
                value: self.values[at(k, j)],
            });
        }
        // Copied in storage order, which for row-major samples x channels is one pass over the
        // rows rather than one strided pass per channel.
        let columns: Vec<Vec<f64>> = if transposed || channels <= 1 {
            (0..channels)
                .map(|j| (0..samples).map(|k| self.values[at(k, j)]).collect())
                .collect()
        } else {
            let mut columns = vec![Vec::with_capacity(samples); channels];
            for row in self.values.chunks_exact(cols) {
                for (column, &v) in columns.iter_mut().zip(row) {
                    column.push(v);
                }
            }
            columns
        };
        Ok(Channels { samples, columns })
    }
}

/// A problem of array file `path`.
pub(crate) fn fail(path: &Path, format: Format, problem: ArrayProblem) -> DataError {
    DataError::Array {
        path: path.to_path_buf(),
        format,
        problem,
    }
}

/// The record of a file of named arrays (`.npz`, `.mat`). `fetch` gives the array of a name
/// (`None` when the file has none of that name) and `names` the file's array names, for
/// messages.
pub(crate) fn record_from_named(
    path: &Path,
    format: Format,
    names: &[String],
    fetch: &mut dyn FnMut(&str) -> Result<Option<Array>>,
    options: &ReadOptions,
    index: u64,
) -> Result<TestRecord> {
    let at = |p| fail(path, format, p);
    let mut take = |role: Role, given: &Option<Vec<String>>| -> Result<(usize, Vec<Vec<f64>>)> {
        let default = [role.prefix().to_string()];
        let wanted: &[String] = given.as_deref().unwrap_or(&default);
        if wanted.is_empty() {
            return Err(at(ArrayProblem::NoneNamed { role }));
        }
        let mut samples = None;
        let mut columns = Vec::new();
        for name in wanted {
            let array = fetch(name)?.ok_or_else(|| {
                at(ArrayProblem::Absent {
                    name: name.clone(),
                    role,
                    available: names.to_vec(),
                })
            })?;
            let channels = array.channels().map_err(at)?;
            same_samples(&mut samples, name, channels.samples).map_err(at)?;
            columns.extend(channels.columns);
        }
        Ok((samples.unwrap_or(0), columns))
    };
    let (n_u, u) = take(Role::Input, &options.columns.inputs)?;
    let (n_y, y) = take(Role::Output, &options.columns.outputs)?;
    let mut samples = Some(n_u);
    same_samples(&mut samples, "y", n_y).map_err(at)?;
    // Before the time vector is read: its step needs two samples.
    if n_y < 2 {
        return Err(at(ArrayProblem::TooFewSamples { samples: n_y }));
    }
    let from_file = match (fetch("dt")?, fetch("t")?) {
        (Some(dt), _) => Some(scalar_interval(&dt).map_err(at)?),
        (None, Some(t)) => Some(time_interval(path, format, &t, n_y)?),
        (None, None) => None,
    };
    let dt = interval(from_file, options.dt).map_err(at)?;
    finish(path, format, n_y, u, y, dt, index)
}

/// The record of a single matrix (`.npy`): `--inputs` (required) and `--outputs` (default: the
/// other columns) number its columns from 1, and the interval is the one given.
pub(crate) fn record_from_matrix(
    path: &Path,
    format: Format,
    array: &Array,
    options: &ReadOptions,
    index: u64,
) -> Result<TestRecord> {
    let at = |p| fail(path, format, p);
    let channels = array.channels().map_err(at)?;
    let count = channels.columns.len();
    let inputs = options
        .columns
        .inputs
        .as_ref()
        .ok_or(ArrayProblem::InputsNotNumbered { columns: count })
        .and_then(|l| numbers(l, Role::Input, count))
        .map_err(at)?;
    let outputs = match &options.columns.outputs {
        Some(list) => numbers(list, Role::Output, count).map_err(at)?,
        None => (0..count).filter(|c| !inputs.contains(c)).collect(),
    };
    if let Some(c) = inputs.iter().find(|c| outputs.contains(c)) {
        return Err(at(ArrayProblem::InputAndOutput { column: c + 1 }));
    }
    if outputs.is_empty() {
        return Err(at(ArrayProblem::NoneNamed { role: Role::Output }));
    }
    let dt = interval(None, options.dt).map_err(at)?;
    let pick = |list: &[usize]| list.iter().map(|&c| channels.columns[c].clone()).collect();
    finish(
        path,
        format,
        channels.samples,
        pick(&inputs),
        pick(&outputs),
        dt,
        index,
    )
}

/// 1-based column numbers, checked against the matrix's `count` columns.
fn numbers(list: &[String], role: Role, count: usize) -> Result<Vec<usize>, ArrayProblem> {
    if list.is_empty() {
        return Err(ArrayProblem::NoneNamed { role });
    }
    let mut out: Vec<usize> = Vec::with_capacity(list.len());
    for text in list {
        let column = text
            .trim()
            .parse::<usize>()
            .ok()
            .filter(|c| (1..=count).contains(c))
            .ok_or_else(|| ArrayProblem::BadColumn {
                text: text.clone(),
                role,
                columns: count,
            })?;
        if out.contains(&(column - 1)) {
            return Err(ArrayProblem::ColumnTwice { column, role });
        }
        out.push(column - 1);
    }
    Ok(out)
}

/// Checks that `name`'s `samples` match the samples seen so far, if any.
fn same_samples(seen: &mut Option<usize>, name: &str, samples: usize) -> Result<(), ArrayProblem> {
    match *seen {
        Some(expected) if expected != samples => Err(ArrayProblem::SamplesDiffer {
            name: name.to_string(),
            samples,
            expected,
        }),
        _ => {
            *seen = Some(samples);
            Ok(())
        }
    }
}

/// The value of a scalar `dt` array (s), positive and finite.
fn scalar_interval(array: &Array) -> Result<f64, ArrayProblem> {
    match array.values[..] {
        [dt] if dt.is_finite() && dt > 0.0 => Ok(dt),
        [dt] => Err(ArrayProblem::BadInterval { value: dt }),
        _ => Err(ArrayProblem::IntervalNotScalar {
            shape: array.shape.clone(),
        }),
    }
}

/// The step of a time vector `t` of `samples` values, which must be uniform as a CSV time
/// column must.
fn time_interval(path: &Path, format: Format, t: &Array, samples: usize) -> Result<f64> {
    let at = |p| fail(path, format, p);
    let channels = t.channels().map_err(at)?;
    if channels.columns.len() != 1 {
        return Err(at(ArrayProblem::TimeNotVector {
            shape: t.shape.clone(),
        }));
    }
    if channels.samples != samples {
        return Err(at(ArrayProblem::SamplesDiffer {
            name: "t".into(),
            samples: channels.samples,
            expected: samples,
        }));
    }
    let time = &channels.columns[0];
    read::uniform_step(time, 0).map_err(|(k, p)| {
        at(ArrayProblem::Time {
            sample: k + 1,
            problem: p,
        })
    })
}

/// The interval from the file, the one given, or both when they agree.
fn interval(from_file: Option<f64>, given: Option<f64>) -> Result<f64, ArrayProblem> {
    match (from_file, given) {
        (Some(file), Some(given)) if !read::same_step(file, given) => {
            Err(ArrayProblem::IntervalsDisagree { file, given })
        }
        (Some(dt), _) | (None, Some(dt)) => Ok(dt),
        (None, None) => Err(ArrayProblem::NoInterval),
    }
}

/// The record, refusing fewer than two samples.
fn finish(
    path: &Path,
    format: Format,
    samples: usize,
    u: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    dt: f64,
    index: u64,
) -> Result<TestRecord> {
    if samples < 2 {
        return Err(fail(path, format, ArrayProblem::TooFewSamples { samples }));
    }
    Ok(TestRecord {
        index,
        dt,
        inputs: to_matrix(samples, u),
        outputs: to_matrix(samples, y),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn array(shape: &[usize]) -> Array {
        let n = shape.iter().product();
        Array {
            name: Some("a".into()),
            shape: shape.to_vec(),
            values: (0..n).map(|k| k as f64).collect(),
        }
    }

    #[test]
    fn samples_run_along_the_longer_dimension_and_vectors_are_one_channel() {
        // Row-major [3, 2]: samples are rows.
        let c = array(&[3, 2]).channels().unwrap();
        assert_eq!(
            (c.samples, c.columns.clone()),
            (3, vec![vec![0.0, 2.0, 4.0], vec![1.0, 3.0, 5.0]])
        );
        // [2, 5]: channels x samples, read transposed.
        let c = array(&[2, 5]).channels().unwrap();
        assert_eq!(c.samples, 5);
        assert_eq!(c.columns[1], vec![5.0, 6.0, 7.0, 8.0, 9.0]);
        for shape in [&[4][..], &[1, 4], &[4, 1], &[1, 4, 1]] {
            let c = array(shape).channels().unwrap();
            assert_eq!((c.samples, c.columns.len()), (4, 1), "{shape:?}");
        }
        // A scalar, or any shape of ones, is one sample of one channel.
        for shape in [&[][..], &[1], &[1, 1]] {
            let c = array(shape).channels().unwrap();
            assert_eq!((c.samples, c.columns.len()), (1, 1), "{shape:?}");
        }
        // A square matrix is ambiguous: its rows are the samples, as NumPy's layout has them.
        let c = array(&[3, 3]).channels().unwrap();
        assert_eq!(c.columns[0], vec![0.0, 3.0, 6.0]);
        // An empty second dimension is no channel, not a fault.
        let c = array(&[5, 0]).channels().unwrap();
        assert_eq!((c.samples, c.columns.len()), (5, 0));
        assert!(matches!(
            array(&[2, 2, 2]).channels(),
            Err(ArrayProblem::NotAMatrix { shape, .. }) if shape == [2, 2, 2]
        ));
    }

    #[test]
    fn a_non_finite_value_is_named_by_sample_and_channel_from_one() {
        let mut a = array(&[2, 4]);
        a.values[6] = f64::NAN; // row 1, column 2: channel 2, sample 3 (transposed)
        assert!(matches!(
            a.channels(),
            Err(ArrayProblem::NonFinite {
                sample: 3,
                channel: 2,
                ..
            })
        ));
    }

    #[test]
    fn one_sample_is_too_few_before_its_time_vector_is_read() {
        let one = |name: &str| Array {
            name: Some(name.into()),
            shape: vec![1, 1],
            values: vec![0.5],
        };
        let names: Vec<String> = ["u", "y", "t"].map(String::from).to_vec();
        let mut fetch = |name: &str| -> Result<Option<Array>> {
            Ok(["u", "y", "t"].contains(&name).then(|| one(name)))
        };
        let err = record_from_named(
            Path::new("x.npz"),
            Format::Npz,
            &names,
            &mut fetch,
            &ReadOptions::default(),
            0,
        )
        .unwrap_err();
        assert!(matches!(
            err,
            DataError::Array {
                problem: ArrayProblem::TooFewSamples { samples: 1 },
                ..
            }
        ));
        // Two samples are enough, and their time vector steps once.
        let two = |name: &str| Array {
            name: Some(name.into()),
            shape: vec![2],
            values: vec![0.25, 0.5],
        };
        let mut fetch = |name: &str| -> Result<Option<Array>> {
            Ok(["u", "y", "t"].contains(&name).then(|| two(name)))
        };
        let record = record_from_named(
            Path::new("x.npz"),
            Format::Npz,
            &names,
            &mut fetch,
            &ReadOptions::default(),
            0,
        )
        .unwrap();
        assert_eq!((record.samples(), record.dt), (2, 0.25));
        assert_eq!(
            crate::read::uniform_step(&[1.0], 0),
            Err((0, crate::CsvProblem::TooFewRows { rows: 1 }))
        );
    }
}
