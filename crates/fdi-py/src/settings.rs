//! Keyword arguments into the library's settings: the reading options, the analysis settings
//! and the settings files (a model, pipeline settings, thresholds) given as a path or as TOML
//! text.

use std::path::PathBuf;

use fdi_data::{Columns, Delimiter, ReadOptions};
use fdi_expert::{Rules, Thresholds};
use fdi_outlier::StatsPreset;
use fdi_pipeline::{AnalysisSettings, Copies, PipelineConfig};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::errors;

/// A settings file's contents given as its path or as TOML text.
pub enum TextOrPath {
    /// TOML text.
    Text(String),
    /// A file.
    Path(PathBuf),
}

impl TextOrPath {
    /// A `str` holding a line break or an `=` is TOML text; any other `str`, or an
    /// `os.PathLike`, is a path. `name` names the argument in errors.
    pub fn parse(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        if obj.is_instance_of::<PyString>() {
            let text: String = obj.extract()?;
            if text.contains('\n') || text.contains('=') {
                return Ok(TextOrPath::Text(text));
            }
            return Ok(TextOrPath::Path(PathBuf::from(text)));
        }
        obj.extract::<PathBuf>()
            .map(TextOrPath::Path)
            .map_err(|_| PyTypeError::new_err(format!("{name} must be a path or TOML text")))
    }
}

/// How test files are read: the command line's reading options.
pub struct Reading {
    /// Input channels (column names, `1+Z`, array names, column numbers).
    pub inputs: Option<Vec<String>>,
    /// Output channels.
    pub outputs: Option<Vec<String>>,
    /// Sample interval of files without one (s).
    pub dt: Option<f64>,
    /// Delimiter of text files: comma, semicolon, tab or whitespace.
    pub delimiter: Option<String>,
    /// Lines of text files skipped before the header.
    pub skip_rows: usize,
}

impl Reading {
    /// The checked read options.
    pub fn options(self) -> PyResult<ReadOptions> {
        let delimiter = match self.delimiter {
            Some(text) => Some(text.parse::<Delimiter>().map_err(errors::config)?),
            None => None,
        };
        let options = ReadOptions {
            columns: Columns {
                inputs: self.inputs,
                outputs: self.outputs,
            },
            dt: self.dt,
            delimiter,
            skip_rows: self.skip_rows,
        };
        options.check().map_err(errors::config)?;
        Ok(options)
    }
}

/// The analysis keyword arguments of `Baseline.from_tests`.
pub struct Analysis<'py> {
    /// Model order.
    pub order: Option<usize>,
    /// OKID observer order.
    pub observer_order: Option<usize>,
    /// Hankel block rows and columns.
    pub hankel: Option<(usize, usize)>,
    /// Blocks per test.
    pub segments: Option<usize>,
    /// `robust` or `paper`.
    pub stats: Option<String>,
    /// Calibrated false-alarm rate.
    pub false_alarm_rate: Option<f64>,
    /// Noisy copies: how many, and their noise level.
    pub augment: Option<(usize, f64)>,
    /// The seed of their noise.
    pub seed: u64,
    /// A settings file (path or TOML text).
    pub config: Option<Bound<'py, PyAny>>,
}

impl Analysis<'_> {
    /// The settings file's configuration (or the defaults) with the arguments on top.
    pub fn config(&self) -> PyResult<PipelineConfig> {
        let base = match &self.config {
            Some(obj) => match TextOrPath::parse(obj, "config")? {
                TextOrPath::Text(text) => PipelineConfig::from_toml_str(&text),
                TextOrPath::Path(path) => PipelineConfig::from_file(&path),
            }
            .map_err(errors::pipeline)?,
            None => PipelineConfig::default(),
        };
        let stats = match &self.stats {
            Some(text) => Some(text.parse::<StatsPreset>().map_err(errors::config)?),
            None => None,
        };
        let settings = AnalysisSettings {
            order: self.order,
            segments: self.segments,
            observer_order: self.observer_order,
            hankel: self.hankel,
            stats,
            false_alarm_rate: self.false_alarm_rate,
            copies: self.augment.map(|(count, noise)| Copies {
                count,
                noise,
                seed: self.seed,
            }),
        };
        Ok(settings.apply(base))
    }
}

/// Decision thresholds from a path or TOML text.
pub fn thresholds(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Thresholds>> {
    let Some(obj) = obj else { return Ok(None) };
    let thresholds = match TextOrPath::parse(obj, "thresholds")? {
        TextOrPath::Text(text) => Thresholds::from_toml_str(&text),
        TextOrPath::Path(path) => Thresholds::from_file(&path),
    };
    thresholds.map(Some).map_err(errors::config)
}

/// The decision rules by name (`improved` or `paper`).
pub fn rules(name: Option<&str>) -> PyResult<Option<Rules>> {
    name.map(|n| n.parse::<Rules>().map_err(errors::config))
        .transpose()
}
