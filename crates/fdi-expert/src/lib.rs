//! The expert system of `fdi`: from six discordance coefficients to a diagnosis.
//!
//! This is the last stage of the pipeline. `fdi-outlier` reduces the discordances of the healthy
//! and current realizations to the coefficients of the paper's Table 1 ([`Coefficients`]); this
//! crate applies the decision logic of its Fig. 6 with the benchmarks of its Table 3 as default
//! [`Thresholds`]:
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
//! use fdi_expert::{Class, Coefficients, Evidence, Thresholds, diagnose};
//!
//! // The paper's multi-input "sensor damaged" row of Table 2.
//! let c = Coefficients {
//!     a_dis_chg: 1.94, b_dis_chg: 1.14, c_dis_chg: 58.2, n_cc: 11.3,
//!     c_disrow_peak: 111.0, f_chg: 1.14, c_disrow_peak_row: Some(0), n_cc_healthy: None,
//! };
//! let d = diagnose(&c, &Evidence::inputs(3), &Thresholds::default())?;
//! assert_eq!((d.class, d.sensor), (Class::Sensor, Some(0)));
//! # Ok::<(), fdi_expert::ExpertError>(())
//! ```

mod error;
pub mod one_based;

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

pub use error::{ExpertError, Result};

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
}

impl Coefficients {
    /// Reads coefficients from JSON text (keys as the field names).
    pub fn from_json_str(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| ExpertError::Parse(e.to_string()))
    }

    fn check(&self) -> Result<()> {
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
}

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
        }
    }
}

impl Thresholds {
    /// Reads thresholds from TOML (missing keys keep the Table 3 defaults; unknown keys are
    /// errors) and validates them.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let t: Thresholds =
            toml::from_str(text).map_err(|e| ExpertError::Parse(toml_error(text, &e)))?;
        t.validate()
    }

    /// Reads a thresholds file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ExpertError::Parse(format!("cannot read {}: {e}", path.display())))?;
        Self::from_toml_str(&text)
            .map_err(|e| ExpertError::Parse(format!("{}: {e}", path.display())))
    }

    /// Checks that every limit is finite and positive.
    pub fn validate(self) -> Result<Self> {
        let named = [
            ("a_dis_chg", self.a_dis_chg),
            ("b_dis_chg", self.b_dis_chg),
            ("c_dis_chg", self.c_dis_chg),
            ("c_disrow_peak", self.c_disrow_peak),
            ("f_chg", self.f_chg),
            ("n_cc", self.n_cc),
            ("n_cc_relative", self.n_cc_relative),
            ("dead_gain", self.dead_gain),
        ];
        for (name, v) in named {
            if !(v.is_finite() && v > 0.0) {
                return Err(ExpertError::Invalid(format!(
                    "threshold {name} is {v}; it must be finite and positive"
                )));
            }
        }
        Ok(self)
    }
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
    /// `dead` or `damaged` with what is known (gain, which actuator), when known.
    pub detail: Option<String>,
    /// Each rule that was evaluated, with its values and limits, in order.
    pub trace: Vec<String>,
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

/// One coefficient tested against its threshold, as the rules of [`diagnose`] test it.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleTest {
    /// The coefficient's name as the paper writes it (`A_dis_chg`, `n_cc / n_cc_healthy`, ...).
    pub name: &'static str,
    /// The value tested.
    pub value: f64,
    /// The threshold.
    pub limit: f64,
    /// `true` when the test fires above the limit, `false` when it fires below (n_cc).
    pub above: bool,
    /// Whether the test fired.
    pub exceeded: bool,
    /// What the rules use the test for, in a few words.
    pub role: &'static str,
}

impl RuleTest {
    fn new(name: &'static str, value: f64, limit: f64, above: bool, role: &'static str) -> Self {
        let exceeded = if above { value > limit } else { value < limit };
        Self {
            name,
            value,
            limit,
            above,
            exceeded,
            role,
        }
    }
}

/// `A_dis_chg = 4.517e4 > 1.000e1`: the value, the comparison that held, the limit.
impl fmt::Display for RuleTest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = match (self.above, self.exceeded) {
            (true, true) => ">",
            (true, false) => "<=",
            (false, true) => "<",
            (false, false) => ">=",
        };
        write!(
            f,
            "{} = {:.3e} {sign} {:.3e}",
            self.name, self.value, self.limit
        )
    }
}

/// The six threshold tests of Fig. 6 for one set of coefficients. Reports show them all; the
/// rules of [`diagnose`] consult them in order.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleTests {
    /// A_dis_chg above its limit: a failure is present.
    pub a_dis_chg: RuleTest,
    /// B_dis_chg above its limit: a failure is present.
    pub b_dis_chg: RuleTest,
    /// C_dis_chg above its limit: a failure is present.
    pub c_dis_chg: RuleTest,
    /// C_disrow_peak above its limit (with f_chg below): a sensor failure.
    pub c_disrow_peak: RuleTest,
    /// f_chg above its limit: structural damage; below: an actuator failure.
    pub f_chg: RuleTest,
    /// n_cc (relative to the healthy value when known) below its limit: in a single-input
    /// system the only actuator is dead.
    pub n_cc: RuleTest,
}

impl RuleTests {
    /// Tests `c` against `t`.
    pub fn new(c: &Coefficients, t: &Thresholds) -> Self {
        let failure = "failure present";
        Self {
            a_dis_chg: RuleTest::new("A_dis_chg", c.a_dis_chg, t.a_dis_chg, true, failure),
            b_dis_chg: RuleTest::new("B_dis_chg", c.b_dis_chg, t.b_dis_chg, true, failure),
            c_dis_chg: RuleTest::new("C_dis_chg", c.c_dis_chg, t.c_dis_chg, true, failure),
            c_disrow_peak: RuleTest::new(
                "C_disrow_peak",
                c.c_disrow_peak,
                t.c_disrow_peak,
                true,
                "sensor failure",
            ),
            f_chg: RuleTest::new(
                "f_chg",
                c.f_chg,
                t.f_chg,
                true,
                "structural if exceeded, else actuator",
            ),
            n_cc: match c.n_cc_healthy {
                Some(h) => RuleTest::new(
                    "n_cc / n_cc_healthy",
                    c.n_cc / h,
                    t.n_cc_relative,
                    false,
                    "single-input actuator dead",
                ),
                None => RuleTest::new("n_cc", c.n_cc, t.n_cc, false, "single-input actuator dead"),
            },
        }
    }

    /// The six tests in the order of Table 1.
    pub fn all(&self) -> [&RuleTest; 6] {
        [
            &self.a_dis_chg,
            &self.b_dis_chg,
            &self.c_dis_chg,
            &self.c_disrow_peak,
            &self.f_chg,
            &self.n_cc,
        ]
    }
}

/// Applies the Fig. 6 logic.
pub fn diagnose(c: &Coefficients, evidence: &Evidence, t: &Thresholds) -> Result<Diagnosis> {
    c.check()?;
    if evidence.inputs == 0 {
        return Err(ExpertError::Invalid(
            "the system must have at least one input".into(),
        ));
    }
    let mut trace = evidence.notes.clone();
    let tests = RuleTests::new(c, t);
    let (ta, tb, tc) = (&tests.a_dis_chg, &tests.b_dis_chg, &tests.c_dis_chg);
    let failure = ta.exceeded || tb.exceeded || tc.exceeded;
    trace.push(format!(
        "failure test: {ta}, {tb}, {tc}: {}",
        if failure {
            "the realizations changed, a failure is present"
        } else {
            "no state-space matrix changed"
        }
    ));
    if !failure {
        return Ok(Diagnosis {
            class: Class::Healthy,
            sensor: None,
            detail: None,
            trace,
        });
    }
    let (tp, tf) = (&tests.c_disrow_peak, &tests.f_chg);
    let (peak, freq) = (tp.exceeded, tf.exceeded);
    let row = c
        .c_disrow_peak_row
        .map_or(String::new(), |r| format!(" at row {}", r + 1));
    if peak && !freq {
        trace.push(format!(
            "sensor test: {tp}{row} and {tf}: one output changed while the frequencies did not"
        ));
        let detail = c
            .c_disrow_peak_row
            .and_then(|r| evidence.output_gains.get(r))
            .map(|g| {
                if *g < t.dead_gain {
                    format!("dead (response {:.1} % of healthy)", 100.0 * g)
                } else {
                    format!("damaged (gain {})", gain_text(*g))
                }
            });
        return Ok(Diagnosis {
            class: Class::Sensor,
            sensor: c.c_disrow_peak_row,
            detail,
            trace,
        });
    }
    trace.push(format!(
        "sensor test: {tp}{row}, {tf}: {}",
        if peak {
            "a C row peaks, but the frequencies changed too"
        } else {
            "no single C row stands out"
        }
    ));
    if !freq {
        trace.push(format!(
            "actuator test: {tf}: the identified frequencies are those of the healthy structure"
        ));
        return Ok(Diagnosis {
            class: Class::Actuator,
            sensor: None,
            detail: actuator_detail(evidence, t),
            trace,
        });
    }
    trace.push(format!(
        "actuator test: {tf}: the identified frequencies moved"
    ));
    if evidence.inputs == 1 {
        let tn = &tests.n_cc;
        if tn.exceeded {
            trace.push(format!(
                "single-input test: {tn}: the output carries no response to the only input"
            ));
            return Ok(Diagnosis {
                class: Class::Actuator,
                sensor: None,
                detail: Some("dead (the only actuator applies no force)".into()),
                trace,
            });
        }
        trace.push(format!(
            "single-input test: {tn}: the actuator still drives the structure"
        ));
    }
    trace.push("structural: the dynamics themselves changed".into());
    Ok(Diagnosis {
        class: Class::Structural,
        sensor: None,
        detail: None,
        trace,
    })
}

/// "actuator J dead/damaged" from the input gains, when they single one out.
fn actuator_detail(evidence: &Evidence, t: &Thresholds) -> Option<String> {
    let gains = &evidence.input_gains;
    // The input whose gain is farthest from 1 on a log scale.
    let (j, g) = gains
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, g)| g.is_finite() && *g >= 0.0)
        .max_by(|a, b| dev(a.1).total_cmp(&dev(b.1)))?;
    if dev(g) < 2f64.ln() / 4.0 {
        return None;
    }
    let which = if evidence.inputs > 1 {
        format!("actuator {}", j + 1)
    } else {
        "the actuator".to_string()
    };
    Some(if g < t.dead_gain {
        format!("{which} dead (response {:.1} % of healthy)", 100.0 * g)
    } else {
        format!("{which} damaged (gain {})", gain_text(g))
    })
}

/// The TOML reader's error on one line, "line L, column C: what" (as `fdi-structure` reports
/// model files; this crate does not depend on it).
fn toml_error(text: &str, error: &toml::de::Error) -> String {
    match error.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!(
                "line {line}, column {column}: {}",
                error.message().trim_end()
            )
        }
        None => error.message().trim_end().replace('\n', " "),
    }
}

/// Two decimals for ordinary gains, scientific notation once they stop being readable.
fn gain_text(g: f64) -> String {
    if g < 1e4 {
        format!("{g:.2}")
    } else {
        format!("{g:.2e}")
    }
}

fn dev(g: f64) -> f64 {
    if g <= 0.0 {
        f64::INFINITY
    } else {
        g.ln().abs()
    }
}
