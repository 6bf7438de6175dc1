//! numpy arrays in and out.
//!
//! An input array of float64 that is C- or F-contiguous is borrowed as it is (a readonly view,
//! read by the pipeline without a copy until a worker loads its test); any other float array
//! is converted to float64 and made contiguous first; an array of anything but floats is a
//! `TypeError`. A 1-D array is one channel; a 2-D array is samples x channels.

use faer::MatRef;
use numpy::ndarray::Array2;
use numpy::prelude::*;
use numpy::{Complex64, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArray};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::errors;

/// The array behind a borrowed view.
enum Held<'py> {
    One(PyReadonlyArray1<'py, f64>),
    Two(PyReadonlyArray2<'py, f64>),
}

/// A float64 array (1-D or 2-D) borrowed read-only from Python, contiguous in one order.
pub struct ArrayIn<'py> {
    held: Held<'py>,
    rows: usize,
    cols: usize,
    row_major: bool,
}

impl ArrayIn<'_> {
    /// The array as a samples x channels matrix, without a copy.
    pub fn view(&self) -> PyResult<MatRef<'_, f64>> {
        let slice = match &self.held {
            Held::One(a) => a.as_slice(),
            Held::Two(a) => a.as_slice(),
        }
        .map_err(|e| errors::data_message(format!("cannot view the array: {e}")))?;
        Ok(if self.row_major {
            MatRef::from_row_major_slice(slice, self.rows, self.cols)
        } else {
            MatRef::from_column_major_slice(slice, self.rows, self.cols)
        })
    }
}

/// Shape of a numpy array as Python prints it: `(500, 3)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// `obj` (an array or anything `numpy.asarray` takes) as a float64 array of one or two
/// dimensions, borrowed when its layout allows; `name` names it in errors (`u`, `y`).
pub fn channels<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<ArrayIn<'py>> {
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let mut array: Bound<'py, PyUntypedArray> = match obj.cast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => numpy
            .call_method1("asarray", (obj,))?
            .cast_into::<PyUntypedArray>()?,
    };
    let dtype = array.dtype();
    if dtype.kind() != b'f' {
        return Err(PyTypeError::new_err(format!(
            "{name} must hold floating-point numbers (float64), not {}",
            dtype.str()?
        )));
    }
    let ndim = array.ndim();
    if !(1..=2).contains(&ndim) {
        return Err(errors::data_message(format!(
            "{name} must be a 1-D array (one channel) or a 2-D array of samples x channels, \
             not an array of shape {}",
            shape_text(array.shape())
        )));
    }
    if !dtype.is_equiv_to(&numpy::dtype::<f64>(py)) || !array.is_contiguous() {
        // Another float type or a strided view: one converted, contiguous copy.
        array = numpy
            .call_method1("ascontiguousarray", (&array, "float64"))?
            .cast_into::<PyUntypedArray>()?;
    }
    let shape = array.shape().to_vec();
    let row_major = array.is_c_contiguous();
    let borrow = |e: numpy::BorrowError| errors::data_message(format!("{name}: {e}"));
    let (held, rows, cols) = if ndim == 1 {
        let a = array
            .cast::<PyArray1<f64>>()?
            .try_readonly()
            .map_err(borrow)?;
        (Held::One(a), shape[0], 1)
    } else {
        let a = array
            .cast::<PyArray2<f64>>()?
            .try_readonly()
            .map_err(borrow)?;
        (Held::Two(a), shape[0], shape[1])
    };
    Ok(ArrayIn {
        held,
        rows,
        cols,
        // A single column is contiguous in both orders; a 1-D array is one.
        row_major: row_major && ndim == 2,
    })
}

/// A matrix as a new numpy array (rows x columns).
pub fn matrix<'py>(py: Python<'py>, m: MatRef<'_, f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A vector as a new numpy array.
pub fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// Optional values as a numpy array, NaN where a value is missing.
pub fn vector_or_nan<'py>(py: Python<'py>, v: &[Option<f64>]) -> Bound<'py, PyArray1<f64>> {
    let values: Vec<f64> = v.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
    PyArray1::from_vec(py, values)
}

/// Complex values as a numpy array.
pub fn complex_vector<'py>(py: Python<'py>, v: &[Complex64]) -> Bound<'py, PyArray1<Complex64>> {
    PyArray1::from_slice(py, v)
}
