//! `fdi.Baseline`: the healthy side of a diagnosis, built from tests, saved and loaded in the
//! file format of `fdi baseline --json` (the command line reads what Python writes and the
//! other way round).

use std::path::PathBuf;

use fdi_data::ReadOptions;
use fdi_pipeline::{BaselineFile, Silent};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::vector;
use crate::errors;
use crate::result::DiagnosisResult;
use crate::settings::{self, Analysis, Reading};
use crate::sources::Tests;

/// How a baseline pickles: `Baseline.from_json` and its arguments.
type Reduced<'py> = (Bound<'py, PyAny>, (String, Option<String>));

/// What a baseline file written from Python says wrote it.
const CREATED_BY: &str = concat!("fdi ", env!("CARGO_PKG_VERSION"), " (Python)");

/// The healthy side of a diagnosis: the reference realization, the statistics of the healthy
/// realizations, their gains, and the settings every current test is identified with.
///
/// Build one with ``Baseline.from_tests`` or read one with ``Baseline.load`` (a file
/// ``fdi baseline --json`` wrote, or ``save``); diagnose current tests with ``diagnose``.
#[pyclass(module = "fdi", frozen)]
pub struct Baseline {
    pub(crate) file: BaselineFile,
    /// The file it was loaded from, if it was.
    pub(crate) path: Option<String>,
}

#[pymethods]
impl Baseline {
    /// Builds a baseline from healthy tests, as ``fdi baseline`` does.
    ///
    /// ``tests`` is a directory of test files, or a list of tests: ``(u, y)`` array pairs
    /// sampled every ``dt`` s, ``fdi.Record``s, or paths of files in any supported format (the
    /// reading options ``inputs``, ``outputs``, ``delimiter``, ``skip_rows`` and, for files
    /// without a time column, ``dt`` are those of the command line). The settings are those
    /// of ``fdi baseline``: ``order``, ``observer_order``, ``hankel=(alpha, beta)``,
    /// ``segments``, ``stats`` (``"robust"`` or ``"paper"``), ``false_alarm_rate``,
    /// ``augment=(copies, noise)`` with ``seed``, and ``config`` (a settings file's path or
    /// TOML text, which the others override). Runs without the GIL.
    #[staticmethod]
    #[pyo3(signature = (tests, dt=None, *, order=None, observer_order=None, hankel=None,
                        segments=None, stats=None, false_alarm_rate=None, augment=None, seed=0,
                        config=None, inputs=None, outputs=None, delimiter=None, skip_rows=0))]
    #[allow(clippy::too_many_arguments)]
    fn from_tests<'py>(
        py: Python<'py>,
        tests: &Bound<'py, PyAny>,
        dt: Option<f64>,
        order: Option<usize>,
        observer_order: Option<usize>,
        hankel: Option<(usize, usize)>,
        segments: Option<usize>,
        stats: Option<String>,
        false_alarm_rate: Option<f64>,
        augment: Option<(usize, f64)>,
        seed: u64,
        config: Option<Bound<'py, PyAny>>,
        inputs: Option<Vec<String>>,
        outputs: Option<Vec<String>>,
        delimiter: Option<String>,
        skip_rows: usize,
    ) -> PyResult<Self> {
        let config = Analysis {
            order,
            observer_order,
            hankel,
            segments,
            stats,
            false_alarm_rate,
            augment,
            seed,
            config,
        }
        .config()?;
        let pipeline = fdi_pipeline::Pipeline::new(config).map_err(errors::pipeline)?;
        let reading = Reading {
            inputs,
            outputs,
            dt,
            delimiter,
            skip_rows,
        }
        .options()?;
        let tests = Tests::parse(tests, dt)?;
        let label = tests.label();
        let source = tests.source(&reading)?;
        let records = source.records();
        let file = py
            .detach(|| {
                let baseline = pipeline.baseline(records, &Silent)?;
                Ok(BaselineFile::new(
                    CREATED_BY, &label, records, &reading, baseline,
                ))
            })
            .map_err(errors::pipeline)?;
        Ok(Self { file, path: None })
    }

    /// Reads a baseline file (written by ``fdi baseline --json`` or ``save``) and checks it.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let file = py
            .detach(|| BaselineFile::read(&path))
            .map_err(errors::pipeline)?;
        Ok(Self {
            file,
            path: Some(path.display().to_string()),
        })
    }

    /// A baseline from the text of a baseline file (``to_json()``), checked as ``load`` checks
    /// a file; ``path`` is the file the report names as the baseline's, if any.
    #[staticmethod]
    #[pyo3(signature = (text, path=None))]
    fn from_json(py: Python<'_>, text: &str, path: Option<String>) -> PyResult<Self> {
        let name = path.as_deref().unwrap_or("the baseline text");
        let file = py
            .detach(|| BaselineFile::from_json(text, name))
            .map_err(errors::pipeline)?;
        Ok(Self { file, path })
    }

    /// Pickles as the text of the baseline file (a baseline crosses to another process so).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        let text = this.file.to_json().map_err(errors::pipeline)?;
        Ok((slf.getattr("from_json")?, (text, this.path.clone())))
    }

    /// Writes the baseline file (``fdi diagnose --baseline`` reads it): to a temporary file
    /// beside ``path``, renamed into place.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let text = self.file.to_json().map_err(errors::pipeline)?;
        crate::write_file(&path, text.as_bytes())
    }

    /// The text of the baseline file.
    fn to_json(&self) -> PyResult<String> {
        self.file.to_json().map_err(errors::pipeline)
    }

    /// Diagnoses current tests against this baseline, as ``fdi diagnose --baseline`` does.
    ///
    /// ``current`` takes the forms of ``from_tests``; array pairs are sampled every ``dt`` s
    /// (default: the baseline's interval) and files are read as the healthy ones were (``dt``
    /// then stands for a missing time column). ``thresholds`` (a thresholds file's path or its
    /// TOML text) and ``rules`` (``"improved"`` or ``"paper"``) replace the baseline's. Runs
    /// without the GIL.
    #[pyo3(signature = (current, dt=None, *, thresholds=None, rules=None))]
    fn diagnose(
        slf: &Bound<'_, Self>,
        current: &Bound<'_, PyAny>,
        dt: Option<f64>,
        thresholds: Option<&Bound<'_, PyAny>>,
        rules: Option<&str>,
    ) -> PyResult<DiagnosisResult> {
        let py = slf.py();
        let this = slf.get();
        let baseline = &this.file.baseline;
        let pipeline = baseline
            .diagnosis_pipeline(settings::thresholds(thresholds)?, settings::rules(rules)?)
            .map_err(errors::pipeline)?;
        let mut reading: ReadOptions = this.file.reading.clone();
        if dt.is_some() {
            reading.dt = dt;
        }
        let tests = Tests::parse(current, dt.or(Some(baseline.dt)))?;
        let source = tests.source(&reading)?;
        let records = source.records();
        let report = py
            .detach(|| pipeline.diagnose(baseline, records, &Silent))
            .map_err(errors::pipeline)?;
        let data = fdi_report::DataSet {
            healthy: this.file.healthy_directory.clone(),
            baseline: this.path.clone(),
            healthy_files: this.file.healthy_files.len(),
            current: tests.label(),
            current_files: records.len(),
        };
        DiagnosisResult::new(py, report, slf.clone().unbind(), data)
    }

    /// Model order.
    #[getter]
    fn order(&self) -> usize {
        self.file.baseline.order
    }
    /// Number of inputs (actuators).
    #[getter]
    fn inputs(&self) -> usize {
        self.file.baseline.inputs
    }
    /// Number of outputs (sensors).
    #[getter]
    fn outputs(&self) -> usize {
        self.file.baseline.outputs
    }
    /// Sample interval of the healthy tests (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.file.baseline.dt
    }
    /// Number of healthy realizations (tests x segments x copies).
    #[getter]
    fn realizations(&self) -> usize {
        self.file.baseline.tests
    }
    /// Damped frequencies of the reference's modes (Hz).
    #[getter]
    fn frequencies<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.file.baseline.reference_frequencies_hz)
    }
    /// What to know about the baseline (an order at the observer's limit, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.file.baseline.warnings.clone()
    }
    /// The healthy tests' files (or names), in test order.
    #[getter]
    fn healthy_files(&self) -> Vec<String> {
        self.file.healthy_files.clone()
    }
    /// The settings as TOML, as ``config=`` (and ``fdi baseline --config``) take them.
    #[getter]
    fn settings(&self) -> String {
        fdi_report::settings_toml(&self.file.baseline.config)
    }
    fn __str__(&self) -> String {
        fdi_report::render_baseline(
            &self.file.baseline,
            self.file.healthy_files.len(),
            &self.file.healthy_directory,
            fdi_report::Width::Narrow,
        )
    }
    fn __repr__(&self) -> String {
        let b = &self.file.baseline;
        format!(
            "Baseline({} realizations, {} inputs, {} outputs, order {}, dt={})",
            b.tests, b.inputs, b.outputs, b.order, b.dt
        )
    }
}
