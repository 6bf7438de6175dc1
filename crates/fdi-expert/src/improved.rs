//! The default rules: Fig. 6 with the frequencies in the failure test and coordinate-free
//! evidence (gains of each output and input, misfit of the Markov parameters) ahead of the
//! aligned matrices. See `docs/expert-system.md` for the decision diagram.

use crate::detail::{actuator_detail, sensor_detail};
use crate::paper::{after_failure, dead_only_actuator_or_structural};
use crate::{Class, Coefficients, Diagnosis, Evidence, RuleTest, RuleTests, Rules, Thresholds};

/// The improved rule tree, in the order of the decision diagram: the failure test, one collapsed
/// channel, one changed channel with the dynamics unchanged, changed dynamics, and else the
/// paper's rules 2-5. Each step that decides writes why to the trace.
pub(crate) fn diagnose(c: &Coefficients, e: &Evidence, t: &Thresholds) -> Diagnosis {
    let mut trace = e.notes.clone();
    let tests = RuleTests::new(c, e, t, Rules::Improved);
    let (failure, verdict) = failure_test(&tests);
    trace.push(verdict);
    if !failure {
        return Diagnosis::new(Class::Healthy, None, None, trace);
    }
    let (outs, ins) = (
        e.deviating_outputs(t.gain_deviation),
        e.deviating_inputs(t.gain_deviation),
    );
    let lone = lone_channel(&outs, &ins);
    if let Some((channel, why)) = lone.and_then(|ch| collapsed_channel(e, t, ch)) {
        trace.push(why);
        return channel_failed(e, t, channel, trace);
    }
    if gains_explain_change(&tests, t) {
        if let Some(channel) = lone {
            trace.push(changed_channel(e, t, &tests, channel));
            return channel_failed(e, t, channel, trace);
        }
        if tests.gain_deviation.is_some() {
            trace.push(format!(
                "gain test: {} outputs and {} inputs deviate: no single channel stands out",
                outs.len(),
                ins.len()
            ));
        }
    }
    if tests.f_chg.exceeded || fired(tests.misfit_chg.as_ref()) {
        return dynamics_changed(e, t, &tests, trace);
    }
    after_failure(c, e, t, &tests, trace)
}

/// Whether a test was run and its limit exceeded: the coordinate-free tests are absent when the
/// caller supplied no gains, and an absent test is no evidence.
fn fired(x: Option<&RuleTest>) -> bool {
    x.is_some_and(|x| x.exceeded)
}

/// Rule 1, whether a failure is present, with its trace line. With the coordinate-free tests at
/// hand the aligned matrices only corroborate: they are computed from the same Markov
/// parameters, through an alignment that amplifies noise in weakly controllable directions, so
/// when the Markov parameters agree with the healthy ones in gains, shape and frequencies, a
/// change of the aligned matrices alone is the alignment's.
fn failure_test(tests: &RuleTests) -> (bool, String) {
    let (ta, tb, tc, tf) = (
        &tests.a_dis_chg,
        &tests.b_dis_chg,
        &tests.c_dis_chg,
        &tests.f_chg,
    );
    let (gains, misfit) = (tests.gain_deviation.as_ref(), tests.misfit_chg.as_ref());
    let matrices = ta.exceeded || tb.exceeded || tc.exceeded;
    let failure = failure(tests);
    let mut listed = vec![
        ta.to_string(),
        tb.to_string(),
        tc.to_string(),
        tf.to_string(),
    ];
    listed.extend(gains.into_iter().chain(misfit).map(ToString::to_string));
    let line = format!(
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
    );
    (failure, line)
}

/// Whether rule 1 finds a failure: moved frequencies, a deviating gain or a misfit, or, without
/// the coordinate-free tests, a changed aligned matrix.
pub(crate) fn failure(tests: &RuleTests) -> bool {
    let (gains, misfit) = (tests.gain_deviation.as_ref(), tests.misfit_chg.as_ref());
    let matrices = tests.a_dis_chg.exceeded || tests.b_dis_chg.exceeded || tests.c_dis_chg.exceeded;
    let free = gains.is_some() && misfit.is_some();
    let evidence = tests.f_chg.exceeded || fired(gains) || fired(misfit);
    evidence || (matrices && !free)
}

/// A sensor (output) or actuator (input) the gain test singled out, 0-based.
#[derive(Clone, Copy)]
enum Channel {
    Output(usize),
    Input(usize),
}

/// The one channel whose gain deviates, when exactly one output and no input, or exactly one
/// input and no output, does: only then do the gains point at a single sensor or actuator.
fn lone_channel(outs: &[usize], ins: &[usize]) -> Option<Channel> {
    match (outs, ins) {
        ([i], []) => Some(Channel::Output(*i)),
        ([], [j]) => Some(Channel::Input(*j)),
        _ => None,
    }
}

/// Rule 2: the lone deviating channel, with its trace line, if its response collapsed (gain
/// below `dead_gain`). That channel is dead: the modes it alone drove or saw go, the estimates
/// of the others lose signal, and the misfit and frequencies may move with them; none of that
/// is the structure's.
fn collapsed_channel(e: &Evidence, t: &Thresholds, channel: Channel) -> Option<(Channel, String)> {
    let (gains, deviations, index, what, others, device) = match channel {
        Channel::Output(i) => (
            &e.output_gains,
            &e.output_deviations,
            i,
            "output",
            "no other output or input",
            "sensor",
        ),
        Channel::Input(j) => (
            &e.input_gains,
            &e.input_deviations,
            j,
            "input",
            "no output or other input",
            "actuator",
        ),
    };
    let gain = *gains.get(index).filter(|g| **g < t.dead_gain)?;
    let why = format!(
        "gain test: {what} {} collapsed (gain {gain:.3e}, {:.3e} standard errors) and {others} \
         left its range: one {device} is dead",
        index + 1,
        deviations[index]
    );
    Some((channel, why))
}

/// Whether the dynamics are unchanged enough for a lone deviating channel to be the failure
/// (rule 3): the gains explain the Markov parameters to within twice their noise (the Markov
/// parameters hold the frequencies, so moved modal estimates are then the identification's,
/// which a changed signal-to-noise ratio biases), or within the misfit limit with the
/// frequencies unmoved.
fn gains_explain_change(tests: &RuleTests, t: &Thresholds) -> bool {
    let misfit = tests.misfit_chg.as_ref();
    let clean = misfit.is_some_and(|m| m.value <= t.clean_misfit);
    clean || (!fired(misfit) && !tests.f_chg.exceeded)
}

/// Rule 3's trace line for the lone deviating channel: how far it is off, that every other
/// channel is within range and that the dynamics tests did not fire.
fn changed_channel(e: &Evidence, t: &Thresholds, tests: &RuleTests, channel: Channel) -> String {
    let within = format!("every other within {:.1e}", t.gain_deviation);
    let unchanged = format!(
        ", {}{}",
        tests.f_chg,
        tests
            .misfit_chg
            .as_ref()
            .map_or(String::new(), |m| format!(" and {m}"))
    );
    match channel {
        Channel::Output(i) if e.offset_dominates(i) => format!(
            "zero test: output {}'s mean or drift lies {:.3e} standard errors from healthy, \
             {within}{unchanged}: one sensor failed",
            i + 1,
            e.output_offsets[i]
        ),
        Channel::Output(i) => format!(
            "gain test: output {} deviates by {:.3e} standard errors, {within}{unchanged}: \
             one sensor failed",
            i + 1,
            e.output_deviations[i]
        ),
        Channel::Input(j) => format!(
            "gain test: input {} deviates by {:.3e} standard errors, {within}{unchanged}: \
             one actuator failed",
            j + 1,
            e.input_deviations[j]
        ),
    }
}

/// The diagnosis of a failed lone channel: a sensor names its output, an actuator its input.
fn channel_failed(e: &Evidence, t: &Thresholds, channel: Channel, trace: Vec<String>) -> Diagnosis {
    match channel {
        Channel::Output(i) => {
            let detail = sensor_detail(e, Some(i), t);
            Diagnosis::new(Class::Sensor, Some(i), detail, trace)
        }
        Channel::Input(j) => {
            let detail = actuator_detail(e, Some(j), t).map(|(_, d)| d);
            Diagnosis::actuator(Some(j), detail, trace)
        }
    }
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
