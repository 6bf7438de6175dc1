//! A borrowed view of one test's input/output record, checked before any estimate is made.

use faer::MatRef;

/// Two sample intervals are the same if they agree to this relative tolerance: what a CSV time
/// column written with six significant digits still resolves.
pub const SAME_INTERVAL: f64 = 1e-6;

/// Whether sample intervals `a` and `b` (s) are the same, to [`SAME_INTERVAL`].
pub fn same_interval(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_INTERVAL * b.abs()
}

use crate::error::{EraError, Result};

/// One test: commands (samples x inputs) and measured outputs (samples x outputs) at a fixed
/// sample interval.
#[derive(Debug, Clone, Copy)]
pub struct Record<'a> {
    /// Sample interval (s).
    pub dt: f64,
    /// Commands, one column per input.
    pub inputs: MatRef<'a, f64>,
    /// Measurements, one column per output.
    pub outputs: MatRef<'a, f64>,
}

impl<'a> Record<'a> {
    /// Wraps a record after checking shapes, the sample interval and that every value is finite.
    pub fn new(dt: f64, inputs: MatRef<'a, f64>, outputs: MatRef<'a, f64>) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(EraError::Setting {
                name: "the sample interval",
                value: dt,
                rule: "be positive",
            });
        }
        if inputs.nrows() != outputs.nrows() {
            return Err(EraError::LengthMismatch {
                inputs: inputs.nrows(),
                outputs: outputs.nrows(),
            });
        }
        if inputs.ncols() == 0 || outputs.ncols() == 0 {
            return Err(EraError::NoChannels {
                what: "a record",
                inputs: inputs.ncols(),
                outputs: outputs.ncols(),
            });
        }
        if inputs.nrows() == 0 {
            return Err(EraError::Empty {
                what: "samples in the record",
            });
        }
        check_finite("inputs", inputs)?;
        check_finite("outputs", outputs)?;
        Ok(Self {
            dt,
            inputs,
            outputs,
        })
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.inputs.nrows()
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.ncols()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.ncols()
    }
}

fn check_finite(what: &'static str, m: MatRef<'_, f64>) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(EraError::NonFinite {
                    what,
                    sample: i,
                    column: j + 1,
                });
            }
        }
    }
    Ok(())
}
