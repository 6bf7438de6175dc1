//! The coefficients of Table 1, their names, and the further evidence the rules may use.

use serde::{Deserialize, Serialize};

use crate::error::{Result, VocabError};
use crate::one_based;

/// One of the six coefficients of the paper's Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Coefficient {
    /// A_dis_chg (Eq. 5).
    ADisChg,
    /// B_dis_chg (Eq. 6).
    BDisChg,
    /// C_dis_chg (Eq. 7).
    CDisChg,
    /// n_cc.
    NCc,
    /// C_disrow_peak (Eqs. 8-10).
    CDisrowPeak,
    /// f_chg (Eq. 11).
    FChg,
}

impl Coefficient {
    /// The six, in the order of the paper's tables.
    pub const ALL: [Coefficient; 6] = [
        Coefficient::ADisChg,
        Coefficient::BDisChg,
        Coefficient::CDisChg,
        Coefficient::NCc,
        Coefficient::CDisrowPeak,
        Coefficient::FChg,
    ];

    /// The key in JSON, TOML and field names: `a_dis_chg`, ...
    pub fn key(self) -> &'static str {
        match self {
            Coefficient::ADisChg => "a_dis_chg",
            Coefficient::BDisChg => "b_dis_chg",
            Coefficient::CDisChg => "c_dis_chg",
            Coefficient::NCc => "n_cc",
            Coefficient::CDisrowPeak => "c_disrow_peak",
            Coefficient::FChg => "f_chg",
        }
    }

    /// The paper's symbol, as tables and traces print it: `A_dis_chg`, ...
    pub fn symbol(self) -> &'static str {
        match self {
            Coefficient::ADisChg => "A_dis_chg",
            Coefficient::BDisChg => "B_dis_chg",
            Coefficient::CDisChg => "C_dis_chg",
            Coefficient::NCc => "n_cc",
            Coefficient::CDisrowPeak => "C_disrow_peak",
            Coefficient::FChg => "f_chg",
        }
    }
}

/// The field of `$values` that holds coefficient `$which`, named by its key: for the structs
/// that keep one number per coefficient under its key (the coefficients themselves, their
/// decision limits), so that the six are matched to their fields once.
#[macro_export]
macro_rules! coefficient_field {
    ($values:expr, $which:expr) => {
        match $which {
            $crate::Coefficient::ADisChg => $values.a_dis_chg,
            $crate::Coefficient::BDisChg => $values.b_dis_chg,
            $crate::Coefficient::CDisChg => $values.c_dis_chg,
            $crate::Coefficient::NCc => $values.n_cc,
            $crate::Coefficient::CDisrowPeak => $values.c_disrow_peak,
            $crate::Coefficient::FChg => $values.f_chg,
        }
    };
}

impl std::fmt::Display for Coefficient {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}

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
        serde_json::from_str(text).map_err(|e| VocabError::Parse {
            reason: e.to_string(),
        })
    }

    /// The value of one coefficient.
    pub fn get(&self, which: Coefficient) -> f64 {
        crate::coefficient_field!(self, which)
    }

    /// The six with their values, in table order: what every table, JSON and report lists.
    pub fn named(&self) -> [(Coefficient, f64); 6] {
        Coefficient::ALL.map(|c| (c, self.get(c)))
    }

    /// The six as a JSON object with their keys: `{"a_dis_chg": ..., ...}`.
    pub fn to_json(&self) -> serde_json::Value {
        let map: serde_json::Map<String, serde_json::Value> = self
            .named()
            .into_iter()
            .map(|(k, v)| (k.key().to_string(), serde_json::Value::from(v)))
            .collect();
        serde_json::Value::Object(map)
    }

    /// Checks that every coefficient is finite and non-negative, and a healthy n_cc positive.
    pub fn check(&self) -> Result<()> {
        let named = self.named().map(|(c, v)| (c.key(), v));
        for (name, value) in named
            .into_iter()
            .chain(self.n_cc_healthy.map(|v| ("n_cc_healthy", v)))
            .chain(self.f_chg_median.map(|v| ("f_chg_median", v)))
        {
            if !(value.is_finite() && value >= 0.0) {
                return Err(VocabError::Coefficient { name, value });
            }
        }
        if self.n_cc_healthy == Some(0.0) {
            return Err(VocabError::ZeroHealthyNcc);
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
    /// Per output, how far its zero (the record's mean, or its drift over the record, in
    /// units of its dynamic RMS, whichever lies farther) is from the healthy tests' in standard
    /// errors: a bias or a drift, which the Markov parameters do not show.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub output_offsets: Vec<f64>,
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

    /// The largest |deviation| of any output or input gain or output zero, when deviations
    /// are known.
    pub fn largest_deviation(&self) -> Option<f64> {
        self.output_deviations
            .iter()
            .chain(&self.input_deviations)
            .chain(&self.output_offsets)
            .map(|d| d.abs())
            .reduce(f64::max)
    }

    /// Outputs (0-based) whose gain or zero deviates by more than `limit`.
    pub fn deviating_outputs(&self, limit: f64) -> Vec<usize> {
        let offset = |i: usize| self.output_offsets.get(i).is_some_and(|o| o.abs() > limit);
        (0..self.output_deviations.len().max(self.output_offsets.len()))
            .filter(|&i| {
                self.output_deviations
                    .get(i)
                    .is_some_and(|d| d.abs() > limit)
                    || offset(i)
            })
            .collect()
    }

    /// True when output `i`'s zero, rather than its gain, deviates the more.
    pub fn offset_dominates(&self, i: usize) -> bool {
        let abs = |v: &[f64]| v.get(i).map_or(0.0, |x| x.abs());
        abs(&self.output_offsets) > abs(&self.output_deviations)
    }

    /// Inputs (0-based) whose gain deviates by more than `limit`.
    pub fn deviating_inputs(&self, limit: f64) -> Vec<usize> {
        beyond(&self.input_deviations, limit)
    }

    /// Checks that there is an input and that every gain, deviation and misfit is finite (the
    /// misfit also non-negative).
    pub fn check(&self) -> Result<()> {
        if self.inputs == 0 {
            return Err(VocabError::NoInputs);
        }
        let values = self
            .output_gains
            .iter()
            .chain(&self.input_gains)
            .chain(&self.output_deviations)
            .chain(&self.input_deviations)
            .chain(&self.output_offsets)
            .chain(&self.misfit_chg);
        for &value in values {
            if !value.is_finite() {
                return Err(VocabError::Evidence { value });
            }
        }
        if self.misfit_chg.is_some_and(|m| m < 0.0) {
            return Err(VocabError::NegativeMisfit);
        }
        Ok(())
    }
}

fn beyond(values: &[f64], limit: f64) -> Vec<usize> {
    (0..values.len())
        .filter(|&i| values[i].abs() > limit)
        .collect()
}
