//! `fdi.identify`: the state-space realization and modes of one test, as `fdi identify` finds
//! them, and the `Realization` and `Mode` classes.

use fdi_data::TestRecord;
use fdi_era::Mode as EraMode;
use fdi_pipeline::{MarkovSource, Pipeline, PipelineConfig};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{channels, complex_vector, matrix, vector};
use crate::errors;

/// One mode of a realization. Frequencies are in Hz; damping is the critical-damping ratio.
#[pyclass(module = "fdi", frozen)]
pub struct Mode {
    inner: EraMode,
}

#[pymethods]
impl Mode {
    /// Damped natural frequency (Hz).
    #[getter]
    fn frequency_hz(&self) -> f64 {
        self.inner.frequency_hz
    }
    /// Undamped natural frequency (Hz).
    #[getter]
    fn natural_frequency_hz(&self) -> f64 {
        self.inner.natural_frequency_hz
    }
    /// Critical-damping ratio (0.02 is 2 %).
    #[getter]
    fn damping_ratio(&self) -> f64 {
        self.inner.damping_ratio
    }
    /// Modal phase collinearity in [0, 1] (1: a real, monophase shape).
    #[getter]
    fn mpc(&self) -> f64 {
        self.inner.mpc
    }
    /// Extended modal amplitude coherence in [0, 1] (output EMAC times input EMAC).
    #[getter]
    fn emac(&self) -> Option<f64> {
        self.inner.emac
    }
    /// Output EMAC in [0, 1].
    #[getter]
    fn emac_output(&self) -> Option<f64> {
        self.inner.emac_output
    }
    /// Input EMAC in [0, 1].
    #[getter]
    fn emac_input(&self) -> Option<f64> {
        self.inner.emac_input
    }
    /// The mode's share of the impulse response over the Hankel horizon.
    #[getter]
    fn contribution(&self) -> f64 {
        self.inner.contribution
    }
    /// A complex pair (False: a real eigenvalue, no oscillation).
    #[getter]
    fn oscillatory(&self) -> bool {
        self.inner.oscillatory
    }
    /// Whether the mode decays.
    #[getter]
    fn stable(&self) -> bool {
        self.inner.stable
    }
    /// Mode shape at the sensors (complex, largest component 1), one entry per output.
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<numpy::Complex64>> {
        complex_vector(py, &self.inner.shape)
    }
    /// Modal participation of the inputs (complex), one entry per input.
    #[getter]
    fn participation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<numpy::Complex64>> {
        complex_vector(py, &self.inner.participation)
    }
    /// The modal assurance criterion of this mode's shape against ``other``'s, in [0, 1].
    fn mac(&self, other: &Mode) -> f64 {
        fdi_era::mac(&self.inner.shape, &other.inner.shape)
    }
    fn __repr__(&self) -> String {
        format!(
            "Mode(frequency_hz={:.5}, damping_ratio={:.5}, mpc={:.3}, emac={})",
            self.inner.frequency_hz,
            self.inner.damping_ratio,
            self.inner.mpc,
            self.inner.emac.map_or("None".into(), |e| format!("{e:.3}"))
        )
    }
}

/// A discrete-time state-space realization ``x[k+1] = A x[k] + B u[k]``,
/// ``y[k] = C x[k] + D u[k]`` at the interval ``dt``, its modes and how it was found.
#[pyclass(module = "fdi", frozen)]
pub struct Realization {
    /// State matrix (order x order).
    #[pyo3(get, name = "A")]
    a: Py<PyArray2<f64>>,
    /// Input matrix (order x inputs).
    #[pyo3(get, name = "B")]
    b: Py<PyArray2<f64>>,
    /// Output matrix (outputs x order).
    #[pyo3(get, name = "C")]
    c: Py<PyArray2<f64>>,
    /// Feedthrough (outputs x inputs).
    #[pyo3(get, name = "D")]
    d: Py<PyArray2<f64>>,
    /// Sample interval of the realization (s): the record's, times any decimation.
    #[pyo3(get)]
    dt: f64,
    /// Hankel singular values, largest first.
    #[pyo3(get)]
    hankel_singular_values: Py<PyArray1<f64>>,
    /// The modes, by frequency.
    #[pyo3(get)]
    modes: Vec<Py<Mode>>,
    /// How the order was chosen.
    #[pyo3(get)]
    order_rule: String,
    /// The OKID observer order (None: Markov parameters read from an impulse response).
    #[pyo3(get)]
    observer_order: Option<usize>,
    /// Hankel block rows and columns.
    #[pyo3(get)]
    hankel: (usize, usize),
    /// What could make the result wrong (a growing mode).
    #[pyo3(get)]
    warnings: Vec<String>,
    /// The JSON of `fdi identify --json`.
    json: String,
    /// The text report of `fdi identify`.
    text: String,
}

#[pymethods]
impl Realization {
    /// Model order (number of states).
    #[getter]
    fn order(&self, py: Python<'_>) -> usize {
        use numpy::PyUntypedArrayMethods;
        self.a.bind(py).shape()[0]
    }
    /// The realization as ``fdi identify --json`` writes it (``order``, ``order_rule``,
    /// ``dt``, ``modes``, ``hankel_singular_values``, ``a``, ``b``, ``c``, ``d``).
    fn to_json(&self) -> String {
        self.json.clone()
    }
    /// ``to_json()`` parsed into dicts and lists.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json_loads(py, &self.json)
    }
    fn __str__(&self) -> String {
        self.text.clone()
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Realization(order={}, dt={}, modes={})",
            self.order(py),
            self.dt,
            self.modes.len()
        )
    }
}

/// Identifies a state-space realization of one test, as ``fdi identify`` does: OKID Markov
/// parameters (read directly from an impulse response), ERA, and the modes.
///
/// ``u`` (samples x inputs) and ``y`` (samples x outputs) are float arrays, 1-D for one
/// channel, sampled every ``dt`` s. ``order``, ``observer_order`` and ``hankel`` (block rows,
/// columns) default to what the record supports, chosen as ``fdi baseline`` chooses them.
/// Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (u, y, dt, order=None, observer_order=None, *, hankel=None))]
pub fn identify(
    py: Python<'_>,
    u: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    dt: f64,
    order: Option<usize>,
    observer_order: Option<usize>,
    hankel: Option<(usize, usize)>,
) -> PyResult<Realization> {
    let (u, y) = (channels(u, "u")?, channels(y, "y")?);
    let (u, y) = (u.view()?, y.view()?);
    let (id, json, text) = py
        .detach(|| {
            let record = TestRecord {
                index: 0,
                dt,
                inputs: u.to_owned(),
                outputs: y.to_owned(),
            };
            let config = PipelineConfig::for_record(&record, order, observer_order, hankel);
            let id = Pipeline::new(config)?.identify(&record)?;
            let json = format!("{:#}", fdi_report::identification_json(&id));
            let width = fdi_report::Width::Narrow;
            let text = fdi_report::render_identification("the record", &record, &id, width);
            Ok((id, json, text))
        })
        .map_err(errors::pipeline)?;
    let r = &id.realization;
    let modes = id
        .modes
        .into_iter()
        .map(|inner| Py::new(py, Mode { inner }))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(Realization {
        a: matrix(py, r.a.as_ref()).unbind(),
        b: matrix(py, r.b.as_ref()).unbind(),
        c: matrix(py, r.c.as_ref()).unbind(),
        d: matrix(py, r.d.as_ref()).unbind(),
        dt: r.dt,
        hankel_singular_values: vector(py, &r.hankel_singular_values).unbind(),
        modes,
        order_rule: id.order_rule.to_string(),
        observer_order: match id.source {
            MarkovSource::Impulse => None,
            MarkovSource::Okid { .. } => id.sizes.observer_order,
        },
        hankel: (id.sizes.hankel.alpha, id.sizes.hankel.beta),
        warnings: id.warnings,
        json,
        text,
    })
}
