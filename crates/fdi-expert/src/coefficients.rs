//! The coefficients of Table 1 and the further evidence the rules may use.

use serde::{Deserialize, Serialize};

use crate::error::{ExpertError, Result};
use crate::one_based;

/// The coefficients of the paper's Table 1, with the two facts the rules need besides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coefficients {
    /// A_dis_chg: mean summed discordance of the rows of A, current over healthy (Eq. 5).
    pub a_dis_chg: f64,
    /// B_dis_chg: the same for the columns of B (Eq. 6).
    pub b_dis_chg: f64,
    /// C_dis_chg: the same for the rows of C (Eq. 7).
    pub c_dis_chg: f64,
    /// n_cc: mean norm of the current system's C in reference coordinates (data units).
    pub n_cc: f64,
    /// C_disrow_peak: largest over second-largest mean current discordance of a C row
    /// (Eqs. 8-10).
    pub c_disrow_peak: f64,
    /// f_chg: summed frequency discordance, current over healthy (Eq. 11).
    pub f_chg: f64,
    /// Row of C (0-based; 1-based in files) where C_disrow peaks: the suspect sensor.
    #[serde(default, with = "one_based", skip_serializing_if = "Option::is_none")]
    pub c_disrow_peak_row: Option<usize>,
    /// n_cc of the healthy realizations, for the relative n_cc test.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_cc_healthy: Option<f64>,
    /// f_chg with medians over the realizations in place of means: the improved rules' test
    /// of moved frequencies, which a few outlying estimates of a mode (a close pair merged in
    /// some tests) cannot raise. Not in the paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_chg_median: Option<f64>,
}

impl Coefficients {
    /// Reads coefficients from JSON text (keys as the field names).
    pub fn from_json_str(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| ExpertError::Parse(e.to_string()))
    }

    pub(crate) fn check(&self) -> Result<()> {
        let named = [
            ("a_dis_chg", self.a_dis_chg),
            ("b_dis_chg", self.b_dis_chg),
            ("c_dis_chg", self.c_dis_chg),
            ("n_cc", self.n_cc),
            ("c_disrow_peak", self.c_disrow_peak),
            ("f_chg", self.f_chg),
        ];
        for (name, v) in named
            .into_iter()
            .chain(self.n_cc_healthy.map(|v| ("n_cc_healthy", v)))
            .chain(self.f_chg_median.map(|v| ("f_chg_median", v)))
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ExpertError::Invalid(format!(
                    "coefficient {name} is {v}; it must be finite and non-negative"
                )));
            }
        }
        if self.n_cc_healthy == Some(0.0) {
            return Err(ExpertError::Invalid("n_cc_healthy must be positive".into()));
        }
        Ok(())
    }
}

/// What else the rules may use, beyond the coefficients.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    /// Number of inputs (actuators) of the system.
    pub inputs: usize,
    /// Per output, the size of its response relative to the healthy one (1 = unchanged, 0 =
    /// no response): tells a dead sensor from a damaged one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub output_gains: Vec<f64>,
    /// Per input, the size of the response to it relative to the healthy one: points at the
    /// failed actuator.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub input_gains: Vec<f64>,
    /// Per output, how far its gain lies from the healthy one in standard errors of the
    /// test-to-test scatter (healthy and current): the coordinate-free sign of a sensor fault.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub output_deviations: Vec<f64>,
    /// Per input, the same for its gain: the coordinate-free sign of an actuator fault.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub input_deviations: Vec<f64>,
    /// The part of the current Markov parameters that no output and input gains explain, over
    /// the same for the healthy tests (1 = as healthy): a change of the dynamics themselves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub misfit_chg: Option<f64>,
    /// Remarks of earlier stages to carry into the trace (modes excluded from f_chg, ...).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl Evidence {
    /// Evidence of the input count alone.
    pub fn inputs(inputs: usize) -> Self {
        Self {
            inputs,
            ..Self::default()
        }
    }

    /// The largest |deviation| of any output or input gain, when deviations are known.
    pub fn largest_deviation(&self) -> Option<f64> {
        self.output_deviations
            .iter()
            .chain(&self.input_deviations)
            .map(|d| d.abs())
            .reduce(f64::max)
    }

    /// Outputs (0-based) whose gain deviates by more than `limit`.
    pub fn deviating_outputs(&self, limit: f64) -> Vec<usize> {
        beyond(&self.output_deviations, limit)
    }

    /// Inputs (0-based) whose gain deviates by more than `limit`.
    pub fn deviating_inputs(&self, limit: f64) -> Vec<usize> {
        beyond(&self.input_deviations, limit)
    }

    pub(crate) fn check(&self) -> Result<()> {
        if self.inputs == 0 {
            return Err(ExpertError::Invalid(
                "the system must have at least one input".into(),
            ));
        }
        let values = self
            .output_gains
            .iter()
            .chain(&self.input_gains)
            .chain(&self.output_deviations)
            .chain(&self.input_deviations)
            .chain(&self.misfit_chg);
        for v in values {
            if !v.is_finite() {
                return Err(ExpertError::Invalid(format!(
                    "evidence value {v}; gains, deviations and misfit must be finite"
                )));
            }
        }
        if self.misfit_chg.is_some_and(|m| m < 0.0) {
            return Err(ExpertError::Invalid(
                "misfit_chg must be non-negative".into(),
            ));
        }
        Ok(())
    }
}

fn beyond(values: &[f64], limit: f64) -> Vec<usize> {
    (0..values.len())
        .filter(|&i| values[i].abs() > limit)
        .collect()
}
