//! The default rules: Fig. 6 with the frequencies in the failure test and coordinate-free
//! evidence (gains of each output and input, misfit of the Markov parameters) ahead of the
//! aligned matrices. See `docs/expert-system.md` for the decision diagram.

use crate::detail::{actuator_detail, sensor_detail};
use crate::paper::{after_failure, dead_only_actuator_or_structural};
use crate::{Class, Coefficients, Diagnosis, Evidence, RuleTest, RuleTests, Rules, Thresholds};

pub(crate) fn diagnose(c: &Coefficients, e: &Evidence, t: &Thresholds) -> Diagnosis {
    let mut trace = e.notes.clone();
    let tests = RuleTests::new(c, e, t, Rules::Improved);
    let (ta, tb, tc, tf) = (
        &tests.a_dis_chg,
        &tests.b_dis_chg,
        &tests.c_dis_chg,
        &tests.f_chg,
    );
    let fired = |x: Option<&RuleTest>| x.is_some_and(|x| x.exceeded);
    let (gains, misfit) = (tests.gain_deviation.as_ref(), tests.misfit_chg.as_ref());
    let matrices = ta.exceeded || tb.exceeded || tc.exceeded;
    // With the coordinate-free tests at hand, the aligned matrices only corroborate: they are
    // computed from the same Markov parameters, through an alignment that amplifies noise in
    // weakly controllable directions, so when the Markov parameters agree with the healthy
    // ones in gains, shape and frequencies, a change of the aligned matrices alone is the
    // alignment's.
    let free = gains.is_some() && misfit.is_some();
    let evidence = tf.exceeded || fired(gains) || fired(misfit);
    let failure = evidence || (matrices && !free);
    let mut listed = vec![
        ta.to_string(),
        tb.to_string(),
        tc.to_string(),
        tf.to_string(),
    ];
    listed.extend(gains.into_iter().chain(misfit).map(ToString::to_string));
    trace.push(format!(
        "failure test: {}: {}",
        listed.join(", "),
        match (failure, matrices) {
            (true, _) => "a failure is present",
            (false, true) => {
                "only the aligned matrices changed; the frequencies, the gains and the shape of \
                 the Markov parameters are as healthy, so the difference is the alignment's: \
                 no failure"
            }
            (false, false) => "neither the realizations, the frequencies nor the gains changed",
        }
    ));
    if !failure {
        return Diagnosis::new(Class::Healthy, None, None, trace);
    }
    let (outs, ins) = (
        e.deviating_outputs(t.gain_deviation),
        e.deviating_inputs(t.gain_deviation),
    );
    // One channel's response collapsed and no other left its range: that channel is dead. The
    // modes it alone drove or saw go, the estimates of the others lose signal, and the misfit
    // and frequencies may move with them; none of that is the structure's.
    let dead_output = |i: &usize| e.output_gains.get(*i).is_some_and(|g| *g < t.dead_gain);
    let dead_input = |j: &usize| e.input_gains.get(*j).is_some_and(|g| *g < t.dead_gain);
    match (outs.as_slice(), ins.as_slice()) {
        ([i], []) if dead_output(i) => {
            trace.push(format!(
                "gain test: output {} collapsed (gain {:.3e}, {:.3e} standard errors) and no other \
                 output or input left its range: one sensor is dead",
                i + 1,
                e.output_gains[*i],
                e.output_deviations[*i]
            ));
            let detail = sensor_detail(e, Some(*i), t);
            return Diagnosis::new(Class::Sensor, Some(*i), detail, trace);
        }
        ([], [j]) if dead_input(j) => {
            trace.push(format!(
                "gain test: input {} collapsed (gain {:.3e}, {:.3e} standard errors) and no output \
                 or other input left its range: one actuator is dead",
                j + 1,
                e.input_gains[*j],
                e.input_deviations[*j]
            ));
            let detail = actuator_detail(e, Some(*j), t);
            return Diagnosis::new(Class::Actuator, None, detail, trace);
        }
        _ => {}
    }
    // One channel's gain changed while the dynamics did not: the gains explain the Markov
    // parameters to within twice their noise (the Markov parameters hold the frequencies, so
    // moved modal estimates are then the identification's, which a changed signal-to-noise
    // ratio biases), or within the misfit limit with the frequencies unmoved.
    let clean = misfit.is_some_and(|m| m.value <= t.clean_misfit);
    if clean || (!fired(misfit) && !tf.exceeded) {
        let within = format!("every other within {:.1e}", t.gain_deviation);
        let unchanged = format!(
            ", {tf}{}",
            misfit.map_or(String::new(), |m| format!(" and {m}"))
        );
        match (outs.as_slice(), ins.as_slice()) {
            ([i], []) => {
                trace.push(format!(
                    "gain test: output {} deviates by {:.3e} standard errors, {within}{unchanged}: \
                     one sensor failed",
                    i + 1,
                    e.output_deviations[*i]
                ));
                let detail = sensor_detail(e, Some(*i), t);
                return Diagnosis::new(Class::Sensor, Some(*i), detail, trace);
            }
            ([], [j]) => {
                trace.push(format!(
                    "gain test: input {} deviates by {:.3e} standard errors, {within}{unchanged}: \
                     one actuator failed",
                    j + 1,
                    e.input_deviations[*j]
                ));
                let detail = actuator_detail(e, Some(*j), t);
                return Diagnosis::new(Class::Actuator, None, detail, trace);
            }
            _ => {
                if gains.is_some() {
                    trace.push(format!(
                        "gain test: {} outputs and {} inputs deviate: no single channel stands \
                         out",
                        outs.len(),
                        ins.len()
                    ));
                }
            }
        }
    }
    if tf.exceeded || fired(misfit) {
        return dynamics_changed(e, t, &tests, trace);
    }
    after_failure(c, e, t, &tests, trace)
}

/// The frequencies moved or the gains cannot explain the Markov parameters: structural, unless
/// the only actuator stopped (its data are then noise, whose frequencies mean nothing).
fn dynamics_changed(
    e: &Evidence,
    t: &Thresholds,
    tests: &RuleTests,
    mut trace: Vec<String>,
) -> Diagnosis {
    let why: Vec<String> = [Some(&tests.f_chg), tests.misfit_chg.as_ref()]
        .into_iter()
        .flatten()
        .filter(|x| x.exceeded)
        .map(ToString::to_string)
        .collect();
    trace.push(format!(
        "dynamics test: {}: the dynamics changed",
        why.join(", ")
    ));
    let silent = e.input_gains.first().is_some_and(|g| *g < t.dead_gain)
        && e.deviating_inputs(t.gain_deviation) == [0];
    let why = e
        .input_gains
        .first()
        .map_or(String::new(), |g| format!(", input gain {g:.3e}"));
    dead_only_actuator_or_structural(e, tests, silent, &why, trace)
}
