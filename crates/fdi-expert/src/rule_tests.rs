//! Each coefficient against its threshold, in one value that the rules and every report read.

use std::fmt;

use crate::{Coefficient, Coefficients, Evidence, Rules, Thresholds};

/// One coefficient tested against its threshold, as the rules test it.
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
    pub(crate) fn new(
        name: &'static str,
        value: f64,
        limit: f64,
        above: bool,
        role: &'static str,
    ) -> Self {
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

/// The threshold tests of one diagnosis: the six of Fig. 6 and, when the evidence holds
/// them, the two coordinate-free ones of the improved rules. Reports show them all; the rules
/// consult them.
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
    /// The largest output or input gain deviation above its limit: a sensor or actuator left
    /// the healthy range (improved rules; `None` without gain deviations).
    pub gain_deviation: Option<RuleTest>,
    /// The misfit change above its limit: the dynamics changed (improved rules; `None` without
    /// it).
    pub misfit_chg: Option<RuleTest>,
}

impl RuleTests {
    /// Tests `c` and the evidence `e` against `t` as `rules` read them.
    pub fn new(c: &Coefficients, e: &Evidence, t: &Thresholds, rules: Rules) -> Self {
        let failure = "failure present";
        let improved = rules == Rules::Improved;
        let above = |k: Coefficient, role: &'static str| {
            RuleTest::new(k.symbol(), c.get(k), t.limit(k), true, role)
        };
        let f_role = if improved {
            "failure present; structural if exceeded"
        } else {
            "structural if exceeded, else actuator"
        };
        Self {
            a_dis_chg: above(Coefficient::ADisChg, failure),
            b_dis_chg: above(Coefficient::BDisChg, failure),
            c_dis_chg: above(Coefficient::CDisChg, failure),
            c_disrow_peak: above(Coefficient::CDisrowPeak, "sensor failure"),
            f_chg: match c.f_chg_median.filter(|_| improved) {
                Some(v) => RuleTest::new("f_chg (medians)", v, t.f_chg, true, f_role),
                None => above(Coefficient::FChg, f_role),
            },
            n_cc: match c.n_cc_healthy {
                Some(h) => RuleTest::new(
                    "n_cc / n_cc_healthy",
                    c.n_cc / h,
                    t.n_cc_relative,
                    false,
                    "single-input actuator dead",
                ),
                None => RuleTest::new(
                    Coefficient::NCc.symbol(),
                    c.n_cc,
                    t.n_cc,
                    false,
                    "single-input actuator dead",
                ),
            },
            gain_deviation: e.largest_deviation().filter(|_| improved).map(|d| {
                RuleTest::new(
                    "gain deviation",
                    d,
                    t.gain_deviation,
                    true,
                    "failure present; one channel: sensor or actuator",
                )
            }),
            misfit_chg: e.misfit_chg.filter(|_| improved).map(|m| {
                RuleTest::new(
                    "misfit_chg",
                    m,
                    t.misfit_chg,
                    true,
                    "failure present; structural if exceeded",
                )
            }),
        }
    }

    /// The tests in the order of Table 1, then the improved rules' two.
    pub fn all(&self) -> Vec<&RuleTest> {
        let mut all = vec![
            &self.a_dis_chg,
            &self.b_dis_chg,
            &self.c_dis_chg,
            &self.c_disrow_peak,
            &self.f_chg,
            &self.n_cc,
        ];
        all.extend(self.gain_deviation.as_ref());
        all.extend(self.misfit_chg.as_ref());
        all
    }
}
