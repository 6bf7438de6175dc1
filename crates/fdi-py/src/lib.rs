//! The Python package `fdi`: fault detection and classification of vibrating structures on
//! numpy arrays, with the crates of the `fdi` workspace underneath.
//!
//! Every rule lives in those crates; this one only converts: numpy arrays in (borrowed where
//! their layout allows, see [`arrays`]) and out, keyword arguments into settings, library
//! errors into the exceptions of [`errors`]. The GIL is released for every computation.
//!
//! - `fdi.identify(u, y, dt, ...)`: [`identify`], the realization and modes of one test;
//! - `fdi.Baseline.from_tests / load / save / diagnose`: [`baseline`], in the file format of
//!   `fdi baseline --json`;
//! - the diagnosis with its JSON and HTML reports: [`result`];
//! - `fdi.simulate`, `fdi.read` and `fdi.Record`: [`records`].

use std::io::Write as _;
use std::path::Path;

use pyo3::prelude::*;

mod arrays;
mod baseline;
mod errors;
mod identify;
mod records;
mod result;
mod settings;
mod sources;

/// `json.loads(text)`.
fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// Writes `contents` to a temporary file beside `path` and renames it into place, so that an
/// error or an interrupt never leaves a half-written file.
fn write_file(path: &Path, contents: &[u8]) -> PyResult<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(
        ".{}.fdi-tmp-{}",
        name.unwrap_or_default(),
        std::process::id()
    ));
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(contents).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        pyo3::exceptions::PyOSError::new_err(format!("cannot write {}: {e}", path.display()))
    })
}

/// Fault detection and classification of vibrating structures from vibration test records:
/// ERA/OKID realizations, alignment, Mahalanobis discordances and an expert system.
#[pymodule]
fn _fdi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<identify::Realization>()?;
    m.add_class::<identify::Mode>()?;
    m.add_class::<baseline::Baseline>()?;
    m.add_class::<result::DiagnosisResult>()?;
    m.add_class::<result::Diagnosis>()?;
    m.add_class::<records::Record>()?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(records::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(records::read, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
