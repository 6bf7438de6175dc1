//! The expert system of `fdi`: from the discordance coefficients, and coordinate-free evidence,
//! to a diagnosis.
//!
//! This is the last stage of the pipeline. `fdi-outlier` reduces the discordances of the healthy
//! and current realizations to the coefficients of the paper's Table 1 ([`Coefficients`]), and
//! the pipeline adds what the Markov parameters say without any alignment ([`Evidence`]); this
//! crate applies one of two rule sets ([`Rules`]) with the benchmarks of the paper's Table 3 as
//! default [`Thresholds`].
//!
//! [`Rules::Paper`], the published Fig. 6:
//!
//! 1. a failure is present if any of `a_dis_chg`, `b_dis_chg`, `c_dis_chg` exceeds its limit;
//! 2. it is a **sensor** failure, located at the peaking row of C, if `c_disrow_peak` is high and
//!    `f_chg` is low;
//! 3. otherwise an **actuator** failure if `f_chg` stays low (the remaining inputs still excite
//!    the same, healthy structure);
//! 4. otherwise **structural** damage, except that in a single-input system a vanishing `n_cc`
//!    means the only actuator is dead (its "response" is noise, whose identified frequencies are
//!    meaningless).
//!
//! [`Rules::Improved`] (the default) also counts moved frequencies, a gain that left its healthy
//! range and a misfit of the Markov parameters as failures; moved frequencies or a misfit mean
//! structural damage; otherwise a single output (input) whose gain deviates singles out a
//! sensor (actuator), whatever the aligned matrices say; only then do steps 2-3 decide.
//!
//! `n_cc` is in the units of the data, so the absolute benchmark of Table 3 only suits data
//! scaled like the paper's. When the healthy value is known ([`Coefficients::n_cc_healthy`]) the
//! test uses the ratio n_cc / n_cc_healthy against [`Thresholds::n_cc_relative`] instead; the
//! pipeline always supplies it.
//!
//! The crate depends on nothing numerical, so coefficients computed elsewhere can be classified
//! on their own (`fdi classify`).
//!
//! # Example
//!
//! ```
//! use fdi_expert::{Class, Coefficients, Evidence, Rules, Thresholds, diagnose};
//!
//! // The paper's multi-input "sensor damaged" row of Table 2.
//! let c = Coefficients {
//!     a_dis_chg: 1.94, b_dis_chg: 1.14, c_dis_chg: 58.2, n_cc: 11.3,
//!     c_disrow_peak: 111.0, f_chg: 1.14, c_disrow_peak_row: Some(0), n_cc_healthy: None, f_chg_median: None,
//! };
//! let d = diagnose(&c, &Evidence::inputs(3), &Thresholds::default())?;
//! assert_eq!((d.class, d.sensor), (Class::Sensor, Some(0)));
//! // The published rules agree on it.
//! let p = Rules::Paper.diagnose(&c, &Evidence::inputs(3), &Thresholds::default())?;
//! assert_eq!(p.class, Class::Sensor);
//! # Ok::<(), fdi_expert::ExpertError>(())
//! ```

mod detail;
mod error;
mod improved;
mod paper;
mod rule_tests;
mod thresholds;

use std::fmt;

use serde::{Deserialize, Serialize};

pub use error::{ExpertError, Result};
pub use fdi_vocab::{Coefficient, Coefficients, Evidence, one_based};
pub use rule_tests::{RuleTest, RuleTests};
pub use thresholds::Thresholds;

/// Which decision logic classifies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rules {
    /// The published Fig. 6, exactly.
    Paper,
    /// Fig. 6 with the frequencies in the failure test and coordinate-free evidence first.
    #[default]
    Improved,
}

impl Rules {
    /// Classifies `c` with `evidence` against `t`.
    pub fn diagnose(
        self,
        c: &Coefficients,
        evidence: &Evidence,
        t: &Thresholds,
    ) -> Result<Diagnosis> {
        c.check()?;
        evidence.check()?;
        Ok(match self {
            Rules::Paper => paper::diagnose(c, evidence, t),
            Rules::Improved => improved::diagnose(c, evidence, t),
        })
    }
}

impl Rules {
    /// Whether the first rule, the failure test, fires: a diagnosis is healthy exactly when it
    /// does not, so a healthy data set that makes it fire is a false alarm. The false-alarm
    /// calibration evaluates this alone, over many resampled healthy sets.
    pub fn failure_present(self, c: &Coefficients, evidence: &Evidence, t: &Thresholds) -> bool {
        let tests = RuleTests::new(c, evidence, t, self);
        match self {
            Rules::Paper => paper::failure(&tests),
            Rules::Improved => improved::failure(&tests),
        }
    }
}

impl std::str::FromStr for Rules {
    type Err = ExpertError;

    fn from_str(s: &str) -> Result<Self> {
        fdi_vocab::text_form::named(&[Rules::Paper, Rules::Improved], s)
            .ok_or_else(|| ExpertError::UnknownRules { name: s.into() })
    }
}

impl fmt::Display for Rules {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Rules::Paper => "paper",
            Rules::Improved => "improved",
        })
    }
}

/// Classifies with the default rules ([`Rules::Improved`]).
pub fn diagnose(c: &Coefficients, evidence: &Evidence, t: &Thresholds) -> Result<Diagnosis> {
    Rules::default().diagnose(c, evidence, t)
}

/// The class of a diagnosis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Class {
    /// No failure detected.
    Healthy,
    /// A sensor failed (see `sensor`).
    Sensor,
    /// An actuator failed.
    Actuator,
    /// The structure changed.
    Structural,
}

impl fmt::Display for Class {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Class::Healthy => "healthy",
            Class::Sensor => "sensor",
            Class::Actuator => "actuator",
            Class::Structural => "structural",
        })
    }
}

/// The verdict, with the reasoning that led to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnosis {
    /// What failed.
    pub class: Class,
    /// The failed sensor (0-based; 1-based in JSON) for a sensor failure.
    #[serde(with = "one_based")]
    pub sensor: Option<usize>,
    /// The failed actuator (0-based; 1-based in JSON) for an actuator failure, when the
    /// evidence singles one out (the only one of a single-input system always is).
    #[serde(default, with = "one_based")]
    pub actuator: Option<usize>,
    /// `dead` or `damaged` with what is known (gain, which actuator), when known.
    pub detail: Option<String>,
    /// Each rule that was evaluated, with its values and limits, in order.
    pub trace: Vec<String>,
}

impl Diagnosis {
    pub(crate) fn new(
        class: Class,
        sensor: Option<usize>,
        detail: Option<String>,
        trace: Vec<String>,
    ) -> Self {
        Self {
            class,
            sensor,
            actuator: None,
            detail,
            trace,
        }
    }

    /// An actuator failure of input `actuator` (0-based, when known).
    pub(crate) fn actuator(
        actuator: Option<usize>,
        detail: Option<String>,
        trace: Vec<String>,
    ) -> Self {
        Self {
            actuator,
            ..Self::new(Class::Actuator, None, detail, trace)
        }
    }
}

impl fmt::Display for Diagnosis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.class)?;
        if let Some(s) = self.sensor {
            write!(f, " (sensor {})", s + 1)?;
        }
        if let Some(d) = &self.detail {
            write!(f, ": {d}")?;
        }
        Ok(())
    }
}
