//! Test records in Python: `fdi.Record`, `fdi.simulate` (the tests `fdi simulate` writes) and
//! `fdi.read` (one test file of any supported format).

use std::path::PathBuf;

use fdi_data::{ReadOptions, TestRecord};
use fdi_pipeline::SimulationRequest;
use fdi_structure::Model;
use numpy::PyArray2;
use numpy::prelude::*;
use pyo3::prelude::*;

use crate::arrays::{channels, matrix};
use crate::errors;
use crate::settings::{Reading, TextOrPath};

/// One test: the recorded commands ``u`` (samples x inputs), the measured outputs ``y``
/// (samples x outputs) and the sample interval ``dt`` (s).
///
/// ``fdi.simulate`` and ``fdi.read`` make them; ``Baseline.from_tests`` and
/// ``Baseline.diagnose`` take them as tests (with their own ``dt``).
#[pyclass(module = "fdi", frozen)]
pub struct Record {
    /// Recorded commands, samples x inputs.
    #[pyo3(get)]
    pub u: Py<PyArray2<f64>>,
    /// Measured outputs, samples x outputs.
    #[pyo3(get)]
    pub y: Py<PyArray2<f64>>,
    /// Sample interval (s).
    #[pyo3(get)]
    pub dt: f64,
}

impl Record {
    fn of(py: Python<'_>, record: &TestRecord) -> Self {
        Self {
            u: matrix(py, record.inputs.as_ref()).unbind(),
            y: matrix(py, record.outputs.as_ref()).unbind(),
            dt: record.dt,
        }
    }

    fn to_record(&self, py: Python<'_>) -> PyResult<TestRecord> {
        let u = channels(self.u.bind(py).as_any(), "u")?;
        let y = channels(self.y.bind(py).as_any(), "y")?;
        Ok(TestRecord {
            index: 0,
            dt: self.dt,
            inputs: u.view()?.to_owned(),
            outputs: y.view()?.to_owned(),
        })
    }
}

#[pymethods]
impl Record {
    /// A record of the arrays ``u`` and ``y`` (1-D for one channel) sampled every ``dt`` s.
    #[new]
    fn new(py: Python<'_>, u: &Bound<'_, PyAny>, y: &Bound<'_, PyAny>, dt: f64) -> PyResult<Self> {
        let (u, y) = (channels(u, "u")?, channels(y, "y")?);
        Ok(Self {
            u: matrix(py, u.view()?).unbind(),
            y: matrix(py, y.view()?).unbind(),
            dt,
        })
    }

    /// Number of samples.
    #[getter]
    fn samples(&self, py: Python<'_>) -> usize {
        self.y.bind(py).shape()[0]
    }

    /// The time of every sample, ``k * dt`` (s).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let n = self.samples(py);
        let times: Vec<f64> = (0..n).map(|k| k as f64 * self.dt).collect();
        numpy::PyArray1::from_vec(py, times)
    }

    /// The record as the CSV text ``fdi simulate`` writes (``time,u1..ur,y1..ym``, every
    /// value in shortest round-trip form, or with ``precision`` significant digits).
    #[pyo3(signature = (precision=None))]
    fn to_csv(&self, py: Python<'_>, precision: Option<usize>) -> PyResult<String> {
        let record = self.to_record(py)?;
        Ok(fdi_data::to_csv(&record, precision))
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let (u, y) = (self.u.bind(py).shape(), self.y.bind(py).shape());
        format!(
            "Record({} samples, {} inputs, {} outputs, dt={})",
            y[0], u[1], y[1], self.dt
        )
    }
}

/// The structural model of ``model``: TOML text, or the path of a model file.
fn read_model(model: &TextOrPath) -> PyResult<Model> {
    match model {
        TextOrPath::Text(text) => Model::from_toml_str(text),
        TextOrPath::Path(path) => Model::from_file(path),
    }
    .map_err(errors::model)
}

/// Simulates ``tests`` tests of a structural model, as ``fdi simulate`` does: the same
/// records, value for value, that it writes as ``test-001.csv``, ...
///
/// ``model`` is a model file's path or its TOML text. ``excitation`` is ``white``,
/// ``lowpass:F[:N]``, ``sweep:F0-F1``, ``impulse`` or ``impulse:J``; ``noise`` and
/// ``input_noise`` are fractions of each channel's healthy RMS; ``faults`` are
/// ``fdi simulate --fault`` specifications such as ``"sensor:2:gain=0.2"`` (1-based). Test k
/// draws from stream k of ``seed``. Runs without the GIL, in parallel.
#[pyfunction]
#[pyo3(signature = (model, *, duration, dt, excitation="white", noise=0.0, input_noise=0.0,
                    tests=1, seed=0, faults=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    model: &Bound<'_, PyAny>,
    duration: f64,
    dt: f64,
    excitation: &str,
    noise: f64,
    input_noise: f64,
    tests: usize,
    seed: u64,
    faults: Option<Vec<String>>,
) -> PyResult<Vec<Record>> {
    let model = read_model(&TextOrPath::parse(model, "model")?)?;
    let request = SimulationRequest {
        excitation: excitation.to_string(),
        duration,
        dt,
        noise,
        input_noise,
        tests,
        seed,
        faults: faults.unwrap_or_default(),
    };
    let name = |key: &str| key.to_string();
    let simulator = request.simulator(&model, &name).map_err(errors::pipeline)?;
    let records = py.detach(|| request.records(&simulator));
    Ok(records.iter().map(|r| Record::of(py, r)).collect())
}

/// Reads one test file (delimited text, a Universal File, ``.npy``/``.npz`` or ``.mat``) as
/// ``fdi`` reads it; the reading options are those of the command line (``inputs``,
/// ``outputs``, ``dt``, ``delimiter``, ``skip_rows``).
#[pyfunction]
#[pyo3(signature = (path, *, inputs=None, outputs=None, dt=None, delimiter=None, skip_rows=0))]
pub fn read(
    py: Python<'_>,
    path: PathBuf,
    inputs: Option<Vec<String>>,
    outputs: Option<Vec<String>>,
    dt: Option<f64>,
    delimiter: Option<String>,
    skip_rows: usize,
) -> PyResult<Record> {
    let reading: ReadOptions = Reading {
        inputs,
        outputs,
        dt,
        delimiter,
        skip_rows,
    }
    .options()?;
    let record = py
        .detach(|| fdi_data::read_file(&path, &reading, 0))
        .map_err(errors::data)?;
    Ok(Record::of(py, &record))
}
