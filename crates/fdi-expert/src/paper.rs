//! The published logic of the paper's Fig. 6, exactly.

use crate::detail::{actuator_detail, sensor_detail};
use crate::{Class, Coefficients, Diagnosis, Evidence, RuleTests, Rules, Thresholds};

/// Fig. 6: a failure if A, B or C changed; then sensor, actuator, single-input dead actuator or
/// structural.
pub(crate) fn diagnose(c: &Coefficients, e: &Evidence, t: &Thresholds) -> Diagnosis {
    let mut trace = e.notes.clone();
    let tests = RuleTests::new(c, e, t, Rules::Paper);
    let (ta, tb, tc) = (&tests.a_dis_chg, &tests.b_dis_chg, &tests.c_dis_chg);
    let failure = failure(&tests);
    trace.push(format!(
        "failure test: {ta}, {tb}, {tc}: {}",
        if failure {
            "the realizations changed, a failure is present"
        } else {
            "no state-space matrix changed"
        }
    ));
    if !failure {
        return Diagnosis::new(Class::Healthy, None, None, trace);
    }
    after_failure(c, e, t, &tests, trace)
}

/// Rule 1 of Fig. 6: a failure if A, B or C changed.
pub(crate) fn failure(tests: &RuleTests) -> bool {
    tests.a_dis_chg.exceeded || tests.b_dis_chg.exceeded || tests.c_dis_chg.exceeded
}

/// The branches of Fig. 6 below the failure test: a peaking C row with unmoved frequencies is a
/// sensor, unmoved frequencies otherwise an actuator, and moved ones structural damage, unless
/// the only actuator's n_cc vanished.
pub(crate) fn after_failure(
    c: &Coefficients,
    e: &Evidence,
    t: &Thresholds,
    tests: &RuleTests,
    mut trace: Vec<String>,
) -> Diagnosis {
    let (tp, tf) = (&tests.c_disrow_peak, &tests.f_chg);
    let (peak, freq) = (tp.exceeded, tf.exceeded);
    let row = c
        .c_disrow_peak_row
        .map_or(String::new(), |r| format!(" at row {}", r + 1));
    if peak && !freq {
        trace.push(format!(
            "sensor test: {tp}{row} and {tf}: one output changed while the frequencies did not"
        ));
        let detail = sensor_detail(e, c.c_disrow_peak_row, t);
        return Diagnosis::new(Class::Sensor, c.c_disrow_peak_row, detail, trace);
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
        let (actuator, detail) = actuator_detail(e, None, t).unzip();
        return Diagnosis::actuator(actuator, detail, trace);
    }
    trace.push(format!(
        "actuator test: {tf}: the identified frequencies moved"
    ));
    dead_only_actuator_or_structural(e, tests, false, "", trace)
}

/// The last branch of Fig. 6, once the dynamics moved: in a single-input system whose only
/// actuator gives no response (a vanished n_cc, or `silent` by other evidence, named by
/// `why` in the trace) the actuator is dead, since the frequencies of noise mean nothing;
/// otherwise the structure changed.
pub(crate) fn dead_only_actuator_or_structural(
    e: &Evidence,
    tests: &RuleTests,
    silent: bool,
    why: &str,
    mut trace: Vec<String>,
) -> Diagnosis {
    if e.inputs == 1 {
        let tn = &tests.n_cc;
        if tn.exceeded || silent {
            trace.push(format!(
                "single-input test: {tn}{why}: the output carries no response to the only input"
            ));
            let detail = Some("dead (the only actuator applies no force)".to_string());
            return Diagnosis::actuator(Some(0), detail, trace);
        }
        trace.push(format!(
            "single-input test: {tn}: the actuator still drives the structure"
        ));
    }
    trace.push("structural: the dynamics themselves changed".into());
    Diagnosis::new(Class::Structural, None, None, trace)
}
