//! Decision limits, with the paper's Table 3 as defaults.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::Coefficient;
use crate::error::{ExpertError, Result};
use fdi_vocab::TomlError;

/// Decision limits. The defaults are the paper's Table 3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Thresholds {
    /// A failure if A_dis_chg exceeds this.
    pub a_dis_chg: f64,
    /// A failure if B_dis_chg exceeds this.
    pub b_dis_chg: f64,
    /// A failure if C_dis_chg exceeds this.
    pub c_dis_chg: f64,
    /// A sensor failure needs C_disrow_peak above this.
    pub c_disrow_peak: f64,
    /// Frequencies changed (structural damage) above this; sensor and actuator failures need
    /// f_chg at or below it.
    pub f_chg: f64,
    /// Single-input "actuator dead" if n_cc is below this (absolute, data units), when the
    /// healthy n_cc is unknown.
    pub n_cc: f64,
    /// Single-input "actuator dead" if n_cc / n_cc_healthy is below this.
    pub n_cc_relative: f64,
    /// A sensor or actuator whose response gain is below this is called dead, else damaged.
    pub dead_gain: f64,
    /// Improved rules: a gain (or an output's zero) deviating from the healthy one by more than
    /// this many standard errors singles out its sensor or actuator (not in the paper).
    pub gain_deviation: f64,
    /// Improved rules: a misfit change above this means the dynamics changed (not in the
    /// paper).
    pub misfit_chg: f64,
    /// Improved rules: a misfit change at most this says the gains explain the Markov
    /// parameters to within their noise, so a single changed gain is a sensor or actuator
    /// fault even when the modal estimates moved (not in the paper).
    pub clean_misfit: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            a_dis_chg: 10.0,
            b_dis_chg: 10.0,
            c_dis_chg: 10.0,
            c_disrow_peak: 10.0,
            f_chg: 10.0,
            n_cc: 1e-2,
            n_cc_relative: 1e-2,
            dead_gain: 0.1,
            gain_deviation: 10.0,
            misfit_chg: 10.0,
            clean_misfit: 2.0,
        }
    }
}

impl Thresholds {
    /// Reads thresholds from TOML (missing keys keep the Table 3 defaults; unknown keys are
    /// errors) and validates them.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let t: Thresholds =
            toml::from_str(text).map_err(|e| ExpertError::Parse(TomlError::new(text, &e)))?;
        t.check()
    }

    /// Reads a thresholds file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| ExpertError::Unreadable {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_toml_str(&text).map_err(|e| ExpertError::InFile {
            path: path.to_path_buf(),
            error: Box::new(e),
        })
    }

    /// The limit of one of the six coefficients (n_cc: the absolute one).
    pub fn limit(&self, which: Coefficient) -> f64 {
        fdi_vocab::coefficient_field!(self, which)
    }

    /// The limit named by its key in the thresholds file (`f_chg`, `gain_deviation`, ...).
    pub fn get(&self, key: &str) -> Option<f64> {
        self.clone()
            .fields()
            .into_iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
    }

    /// Sets the limit named `key`; `false` for a key there is not.
    pub fn set(&mut self, key: &str, value: f64) -> bool {
        match self.fields().into_iter().find(|(k, _)| *k == key) {
            Some((_, slot)) => {
                *slot = value;
                true
            }
            None => false,
        }
    }

    /// Every limit with its key, in the order of the file.
    fn fields(&mut self) -> [(&'static str, &mut f64); 11] {
        [
            ("a_dis_chg", &mut self.a_dis_chg),
            ("b_dis_chg", &mut self.b_dis_chg),
            ("c_dis_chg", &mut self.c_dis_chg),
            ("c_disrow_peak", &mut self.c_disrow_peak),
            ("f_chg", &mut self.f_chg),
            ("n_cc", &mut self.n_cc),
            ("n_cc_relative", &mut self.n_cc_relative),
            ("dead_gain", &mut self.dead_gain),
            ("gain_deviation", &mut self.gain_deviation),
            ("misfit_chg", &mut self.misfit_chg),
            ("clean_misfit", &mut self.clean_misfit),
        ]
    }

    /// Checks that every limit is finite and positive.
    pub fn check(self) -> Result<Self> {
        let six = Coefficient::ALL.map(|c| (c.key(), self.limit(c)));
        let others = [
            ("n_cc_relative", self.n_cc_relative),
            ("dead_gain", self.dead_gain),
            ("gain_deviation", self.gain_deviation),
            ("misfit_chg", self.misfit_chg),
            ("clean_misfit", self.clean_misfit),
        ];
        for (name, v) in six.into_iter().chain(others) {
            if !(v.is_finite() && v > 0.0) {
                return Err(ExpertError::Threshold { name, value: v });
            }
        }
        Ok(self)
    }
}
