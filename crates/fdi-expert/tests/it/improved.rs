//! Each branch of the improved rules (docs/expert-system.md), reached with evidence built for
//! it, and each of its limits tested on both sides.

use fdi_expert::{Class, Coefficients, Diagnosis, Evidence, Rules, Thresholds};

use crate::common::{evidence, frequencies_moved, healthy};

const BELOW: f64 = 10.0;
const ABOVE: f64 = 10.0 * (1.0 + 1e-12);

fn improved(c: &Coefficients, e: &Evidence) -> Diagnosis {
    Rules::Improved
        .diagnose(c, e, &Thresholds::default())
        .unwrap()
}

fn paper(c: &Coefficients, e: &Evidence) -> Diagnosis {
    Rules::Paper.diagnose(c, e, &Thresholds::default()).unwrap()
}

#[test]
fn the_aligned_matrices_alone_are_the_alignments_when_the_markov_parameters_agree() {
    let mut c = healthy();
    c.a_dis_chg = 1e4;
    c.c_dis_chg = 50.0;
    let e = evidence(3);
    let d = improved(&c, &e);
    assert_eq!(d.class, Class::Healthy);
    assert!(
        d.trace
            .join("\n")
            .contains("the difference is the alignment's")
    );
    // The paper's rules call it a failure (and, with f_chg unmoved, an actuator).
    assert_eq!(paper(&c, &e).class, Class::Actuator);
    // Without coordinate-free evidence the matrices decide as in the paper.
    assert_eq!(improved(&c, &Evidence::inputs(3)).class, Class::Actuator);
}

#[test]
fn a_frequency_shift_alone_is_a_failure_and_structural() {
    // The aligned matrices within their limits, the frequencies moved: the paper says healthy.
    let mut c = frequencies_moved(98.0, ABOVE);
    let e = evidence(3);
    assert_eq!(paper(&c, &e).class, Class::Healthy);
    assert_eq!(improved(&c, &e).class, Class::Structural);
    // The median form decides, not the mean.
    c.f_chg_median = Some(BELOW);
    assert_eq!(improved(&c, &e).class, Class::Healthy);
}

#[test]
fn misfit_beyond_its_limit_is_a_change_of_the_dynamics() {
    let c = healthy();
    let mut e = evidence(3);
    e.misfit_chg = Some(ABOVE);
    assert_eq!(improved(&c, &e).class, Class::Structural);
    e.misfit_chg = Some(BELOW);
    assert_eq!(improved(&c, &e).class, Class::Healthy);
}

#[test]
fn one_collapsed_output_is_a_dead_sensor_whatever_else_moved() {
    // The dead sensor took a mode with it: frequencies and misfit moved, C spoiled everywhere.
    let mut c = frequencies_moved(200.0, 50.0);
    c.c_dis_chg = 1e3;
    c.c_disrow_peak = 1.02;
    let mut e = evidence(3);
    e.misfit_chg = Some(80.0);
    e.output_gains[1] = 0.099;
    e.output_deviations[1] = -40.0;
    let d = improved(&c, &e);
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(1)));
    assert_eq!(
        d.detail.as_deref(),
        Some("dead (response 9.9 % of healthy)")
    );
    // At the dead-gain limit it is no longer "collapsed", and with the dynamics moved the
    // frequencies win.
    e.output_gains[1] = 0.1;
    assert_eq!(improved(&c, &e).class, Class::Structural);
    // A second deviating channel: no single channel stands out.
    e.output_gains[1] = 0.05;
    e.output_deviations[3] = ABOVE;
    assert_eq!(improved(&c, &e).class, Class::Structural);
    e.output_deviations[3] = BELOW;
    assert_eq!(improved(&c, &e).class, Class::Sensor);
}

#[test]
fn one_collapsed_input_is_a_dead_actuator_whatever_else_moved() {
    let c = frequencies_moved(30.0, 16.9);
    let mut e = evidence(3);
    e.input_gains[2] = 0.01;
    e.input_deviations[2] = -60.0;
    e.misfit_chg = Some(25.0);
    let d = improved(&c, &e);
    assert_eq!((d.class, d.sensor), (Class::Actuator, None));
    assert_eq!(
        d.detail.as_deref(),
        Some("actuator 3 dead (response 1.0 % of healthy)")
    );
    // The deviation limit: at it, the input is not singled out.
    e.input_deviations[2] = -BELOW;
    assert_eq!(improved(&c, &e).class, Class::Structural);
}

#[test]
fn one_damaged_channel_is_a_sensor_or_actuator_while_the_gains_explain_the_data() {
    let c = healthy();
    let mut e = evidence(3);
    e.output_gains[0] = 0.5;
    e.output_deviations[0] = -30.0;
    e.misfit_chg = Some(1.5);
    let d = improved(&c, &e);
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(0)));
    assert_eq!(d.detail.as_deref(), Some("damaged (gain 0.50)"));
    // The modal estimates moved, but the gains explain the Markov parameters to within twice
    // their noise: still the sensor.
    let mut moved = c.clone();
    moved.f_chg_median = Some(40.0);
    e.misfit_chg = Some(2.0);
    assert_eq!(improved(&moved, &e).class, Class::Sensor);
    // Just above clean_misfit with the frequencies moved: the dynamics changed.
    e.misfit_chg = Some(2.0 * (1.0 + 1e-12));
    assert_eq!(improved(&moved, &e).class, Class::Structural);
    // With the frequencies unmoved a misfit up to its limit is still a gain change.
    e.misfit_chg = Some(BELOW);
    assert_eq!(improved(&c, &e).class, Class::Sensor);
    e.misfit_chg = Some(ABOVE);
    assert_eq!(improved(&c, &e).class, Class::Structural);
    // The same on the input side.
    let mut e = evidence(2);
    e.input_gains[1] = 0.5;
    e.input_deviations[1] = 25.0;
    let d = improved(&c, &e);
    assert_eq!(d.class, Class::Actuator);
    assert_eq!(d.detail.as_deref(), Some("actuator 2 damaged (gain 0.50)"));
}

#[test]
fn a_single_input_that_stopped_is_no_structural_change() {
    // One input: its data are noise, their frequencies mean nothing, and the gains cannot
    // single it out against outputs that all fell with it.
    let mut c = healthy();
    c.f_chg_median = Some(60.0);
    c.n_cc = 12.0 * 0.009;
    let e = evidence(1);
    let d = improved(&c, &e);
    assert_eq!(d.class, Class::Actuator);
    assert_eq!(
        d.detail.as_deref(),
        Some("dead (the only actuator applies no force)")
    );
    c.n_cc = 12.0 * 0.011;
    assert_eq!(improved(&c, &e).class, Class::Structural);
    // Its gain collapsed and it alone deviates: dead too (it is the collapsed channel).
    let mut e = evidence(1);
    e.input_gains[0] = 0.02;
    e.input_deviations[0] = -50.0;
    assert_eq!(improved(&c, &e).class, Class::Actuator);
}

#[test]
fn several_deviating_channels_with_unmoved_dynamics_go_to_the_papers_branches() {
    let mut c = healthy();
    c.c_dis_chg = 500.0;
    c.c_disrow_peak = 40.0;
    c.c_disrow_peak_row = Some(2);
    let mut e = evidence(3);
    e.output_deviations = vec![30.0, 20.0, 0.0, 0.0];
    let d = improved(&c, &e);
    // Rule 2 of the paper: the peaking row of C.
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(2)));
    c.c_disrow_peak = BELOW;
    assert_eq!(improved(&c, &e).class, Class::Actuator);
}

#[test]
fn one_output_whose_zero_moved_is_an_offset_sensor() {
    // Sensor 3 reads a bias: its gain and the dynamics are as healthy, its zero is not.
    let c = healthy();
    let mut e = evidence(2);
    e.output_offsets = vec![0.4, -1.0, ABOVE, 0.2];
    let d = improved(&c, &e);
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(2)));
    let detail = d.detail.as_deref().unwrap();
    assert!(detail.starts_with("offset (its zero"), "{detail}");
    assert!(
        d.trace.iter().any(|l| l.starts_with("zero test: output 3")),
        "{:?}",
        d.trace
    );
    // At the limit it is healthy again.
    e.output_offsets[2] = BELOW;
    assert_eq!(improved(&c, &e).class, Class::Healthy);
    // A gain beyond the limit on the same output names the gain when it is the larger.
    e.output_offsets[2] = ABOVE;
    e.output_deviations[2] = 2.0 * ABOVE;
    let d = improved(&c, &e);
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(2)));
    assert!(
        d.detail.as_deref().unwrap().starts_with("damaged"),
        "{:?}",
        d.detail
    );
    // Zeros of two outputs off: no single channel stands out.
    e.output_deviations[2] = 0.2;
    e.output_offsets[0] = -ABOVE;
    assert_ne!(improved(&c, &e).class, Class::Sensor);
}
