//! The warning about ill-conditioned current alignments (it counts the alignments above
//! `CONDITION_WARNING`, 1e8 strictly, and quotes the worst) and its place among the current
//! set's warnings, and the evidence handed to the expert system (every channel in its place,
//! the extremes capped).

use super::{capped_evidence, current_warnings, ill_conditioned_warning};
use crate::gains::GainComparison;

#[test]
fn ill_conditioned_alignments_are_counted_and_the_worst_quoted() {
    let Some(w) = ill_conditioned_warning(&[12.0, 3.4e9, 1.0e8, 2.5e11, 40.0]) else {
        unreachable!("two alignments above 1e8 warn");
    };
    assert!(
        w.starts_with("2 of 5 current alignments are ill-conditioned"),
        "{w}"
    );
    assert!(w.contains("condition up to 2.5e11"), "{w}");
    let Some(w) = ill_conditioned_warning(&[1.0000001e8]) else {
        unreachable!("just above the limit warns");
    };
    assert!(w.starts_with("1 of 1 "), "{w}");
}

#[test]
fn the_current_sets_warnings_carry_the_ill_conditioned_alignments() {
    // What a diagnosis reports is `current_warnings`: the warning must reach it, not only be
    // formed (issue 19's planted mistake 9 disconnected it and every other test passed).
    let records: Vec<fdi_data::TestRecord> = Vec::new();
    let warnings = current_warnings(&[], &records, &[12.0, 3.4e9]);
    assert_eq!(
        warnings,
        vec![ill_conditioned_warning(&[12.0, 3.4e9]).unwrap_or_default()]
    );
    assert!(
        warnings[0].starts_with("1 of 2 current alignments"),
        "{warnings:?}"
    );
    assert!(current_warnings(&[], &records, &[12.0, 40.0]).is_empty());
}

#[test]
fn well_conditioned_alignments_do_not_warn() {
    assert_eq!(ill_conditioned_warning(&[]), None);
    assert_eq!(ill_conditioned_warning(&[1.0, 55.0, 1.0e8]), None);
}

#[test]
fn the_evidence_keeps_every_channel_in_its_place_and_caps_the_extremes() {
    let cap = fdi_outlier::DISCORDANCE_CAP;
    let gains = GainComparison {
        output_gains: vec![1.0, 0.02, 1.1],
        input_gains: vec![0.9, 2.0, f64::INFINITY],
        output_deviations: vec![-0.5, -1e120, 0.3],
        input_deviations: vec![0.2, 40.0, 1e200],
        misfit: 0.4,
        misfit_noise: 0.01,
        misfit_chg: 1e300,
    };
    let e = capped_evidence(3, &gains, vec![0.1, -2.0, 7.0], vec!["note".into()]);
    assert_eq!(e.inputs, 3);
    assert_eq!(e.output_gains, [1.0, 0.02, 1.1]);
    assert_eq!(e.input_gains, [0.9, 2.0, cap]);
    assert_eq!(e.output_deviations, [-0.5, -cap, 0.3]);
    assert_eq!(e.input_deviations, [0.2, 40.0, cap]);
    assert_eq!(e.output_offsets, [0.1, -2.0, 7.0]);
    assert_eq!(e.misfit_chg, Some(cap));
    assert_eq!(e.notes, ["note"]);
}
