//! The warning about ill-conditioned current alignments: it counts the alignments above
//! `CONDITION_WARNING` (1e8, strictly) and quotes the worst.

use super::ill_conditioned_warning;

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
fn well_conditioned_alignments_do_not_warn() {
    assert_eq!(ill_conditioned_warning(&[]), None);
    assert_eq!(ill_conditioned_warning(&[1.0, 55.0, 1.0e8]), None);
}
