//! The result of `Baseline.diagnose`: the verdict, the coefficients, the frequencies and the
//! JSON and HTML reports of `fdi diagnose --json` and `--report`.

use std::path::PathBuf;

use fdi_expert::Diagnosis as Verdict;
use fdi_pipeline::Report;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{vector, vector_or_nan};
use crate::baseline::Baseline;
use crate::errors;

/// The verdict of the expert system. ``sensor`` and ``actuator`` are 1-based, as everywhere a
/// user reads them.
#[pyclass(module = "fdi", frozen)]
pub struct Diagnosis {
    inner: Verdict,
}

#[pymethods]
impl Diagnosis {
    /// ``"healthy"``, ``"sensor"``, ``"actuator"`` or ``"structural"``.
    #[getter]
    fn cls(&self) -> String {
        self.inner.class.to_string()
    }
    /// The failed sensor (1-based), for a sensor failure.
    #[getter]
    fn sensor(&self) -> Option<usize> {
        self.inner.sensor.map(|s| s + 1)
    }
    /// The failed actuator (1-based), when the evidence singles one out.
    #[getter]
    fn actuator(&self) -> Option<usize> {
        self.inner.actuator.map(|j| j + 1)
    }
    /// ``dead`` or ``damaged`` with what is known (gain, which actuator), when known.
    #[getter]
    fn detail(&self) -> Option<String> {
        self.inner.detail.clone()
    }
    /// Every rule evaluated, with its values and limits, in order.
    #[getter]
    fn trace(&self) -> Vec<String> {
        self.inner.trace.clone()
    }
    /// Whether a failure was diagnosed.
    #[getter]
    fn faulty(&self) -> bool {
        self.inner.class != fdi_expert::Class::Healthy
    }
    /// The verdict as ``fdi diagnose`` prints it (``sensor (sensor 2): damaged (gain 0.20)``).
    fn __str__(&self) -> String {
        self.inner.to_string()
    }
    fn __repr__(&self) -> String {
        format!("Diagnosis('{}')", self.inner)
    }
}

/// A diagnosis of current tests against a baseline, with everything behind it.
#[pyclass(module = "fdi", frozen)]
pub struct DiagnosisResult {
    report: Report,
    baseline: Py<Baseline>,
    data: fdi_report::DataSet,
    /// The verdict.
    #[pyo3(get)]
    diagnosis: Py<Diagnosis>,
    /// The JSON of `fdi diagnose --json`.
    json: String,
}

impl DiagnosisResult {
    /// The result of `report`, against `baseline`, of the data sets `data`.
    pub fn new(
        py: Python<'_>,
        report: Report,
        baseline: Py<Baseline>,
        data: fdi_report::DataSet,
    ) -> PyResult<Self> {
        let json = fdi_report::report_json_text(&report, &baseline.get().file.baseline, &data);
        let diagnosis = Py::new(
            py,
            Diagnosis {
                inner: report.diagnosis.clone(),
            },
        )?;
        Ok(Self {
            report,
            baseline,
            data,
            diagnosis,
            json,
        })
    }

    /// The key `key` of the JSON report, as Python objects.
    fn json_part<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item(key)
    }
}

#[pymethods]
impl DiagnosisResult {
    /// The six coefficients of the paper's Table 1 and the others the rules read, by their
    /// JSON names (``a_dis_chg``, ``b_dis_chg``, ``c_dis_chg``, ``n_cc``, ``c_disrow_peak``,
    /// ``f_chg``, ...), as ``fdi diagnose --json`` writes them.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.json_part(py, "coefficients")
    }
    /// The identified frequencies per reference mode (Hz): ``{"healthy": mean,
    /// "current": mean}``, NaN where the current tests lost a mode.
    #[getter]
    fn frequencies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let modes = &self.report.comparison.modes;
        let healthy: Vec<f64> = modes.iter().map(|m| m.healthy_mean_hz).collect();
        let current: Vec<Option<f64>> = modes.iter().map(|m| m.current_mean_hz).collect();
        let dict = PyDict::new(py);
        dict.set_item("healthy", vector(py, &healthy))?;
        dict.set_item("current", vector_or_nan(py, &current))?;
        Ok(dict)
    }
    /// The current realizations' frequencies per mode and test (Hz, NaN where not found):
    /// modes x tests.
    #[getter]
    fn current_frequencies<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray1<f64>>> {
        let f = &self.report.current_frequencies;
        f.iter().map(|mode| vector_or_nan(py, mode)).collect()
    }
    /// What to know about the result (fallbacks taken, modes left out, a high false-alarm
    /// rate), as the JSON report lists them.
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.json_part(py, "warnings")
    }
    /// How often the thresholds alarm on healthy data sets of this size (the JSON report's
    /// ``false_alarm``).
    #[getter]
    fn false_alarm<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.json_part(py, "false_alarm")
    }
    /// The JSON report, the text ``fdi diagnose --json`` writes.
    fn to_json(&self) -> String {
        self.json.clone()
    }
    /// The JSON report as dicts and lists.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json_loads(py, &self.json)
    }
    /// The self-contained HTML report of ``fdi diagnose --report``: written to ``path`` if
    /// given (to a temporary file renamed into place), else returned.
    #[pyo3(signature = (path=None))]
    fn report_html(&self, py: Python<'_>, path: Option<PathBuf>) -> PyResult<Option<String>> {
        let baseline = &self.baseline.get().file.baseline;
        let html = py
            .detach(|| {
                let figures = fdi_report::figures(&self.report)?;
                Ok::<_, fdi_report::ReportError>(fdi_report::diagnosis_html(
                    &self.report,
                    baseline,
                    &self.data,
                    figures,
                ))
            })
            .map_err(|e| errors::FdiError::new_err(e.to_string()))?;
        match path {
            Some(path) => crate::write_file(&path, html.as_bytes()).map(|()| None),
            None => Ok(Some(html)),
        }
    }
    /// The text report ``fdi diagnose`` prints.
    fn __str__(&self) -> String {
        let baseline = &self.baseline.get().file.baseline;
        fdi_report::render_text(&self.report, baseline, fdi_report::Width::Narrow)
    }
    fn __repr__(&self) -> String {
        format!("DiagnosisResult('{}')", self.report.diagnosis)
    }
}
