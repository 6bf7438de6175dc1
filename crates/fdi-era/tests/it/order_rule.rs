//! The automatic order rules on singular values whose answer is read off by hand: the largest
//! ratio sigma_n / sigma_(n+1) among the allowed orders, and the count above a noise level.

use fdi_era::{EraError, OrderSelection, select_order};

fn gap(sigma: &[f64], rank: usize, even: bool, max: Option<usize>) -> Result<usize, EraError> {
    select_order(sigma, rank, OrderSelection::LargestGap { even, max })
}

fn above(sigma: &[f64], rank: usize, level: f64, even: bool, max: Option<usize>) -> usize {
    select_order(sigma, rank, OrderSelection::AboveNoise { level, even, max }).unwrap()
}

#[test]
fn the_largest_gap_respects_the_cap_and_the_parity() {
    // Ratios: n=1 1.11, n=2 9, n=3 1.11, n=4 900, n=5 10.
    let sigma = [10.0, 9.0, 1.0, 0.9, 1e-3, 1e-4];
    assert_eq!(gap(&sigma, 6, false, None).unwrap(), 4);
    assert_eq!(gap(&sigma, 6, true, None).unwrap(), 4);
    // Capped below the largest drop: the best allowed one.
    assert_eq!(gap(&sigma, 6, false, Some(3)).unwrap(), 2);
    assert_eq!(gap(&sigma, 6, true, Some(3)).unwrap(), 2);
    assert_eq!(gap(&sigma, 6, false, Some(1)).unwrap(), 1);
    // The numerical rank caps like max does, and the smaller of the two wins.
    assert_eq!(gap(&sigma, 3, false, Some(5)).unwrap(), 2);
    assert_eq!(gap(&sigma, 6, false, Some(5)).unwrap(), 4);
    // A cap above every order changes nothing; n = 6 has no sigma_7 to be judged by.
    assert_eq!(gap(&sigma, 6, false, Some(50)).unwrap(), 4);
    // An even rule with room for no even order fails, naming the cap.
    let err = gap(&sigma, 6, true, Some(1)).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::OrderTooHigh {
                requested: 2,
                rank: 1
            }
        ),
        "{err}"
    );
}

#[test]
fn an_odd_largest_gap_is_kept_unless_even_orders_are_asked_for() {
    // Ratios: 1.25, 1.333, 600, 1.25: the drop is after three values (a real pole).
    let sigma = [10.0, 8.0, 6.0, 0.01, 0.008];
    assert_eq!(gap(&sigma, 5, false, None).unwrap(), 3);
    // Even orders: 2 (1.333) beats 4 (1.25).
    assert_eq!(gap(&sigma, 5, true, None).unwrap(), 2);
    // A tie keeps the lower order: ratios 2, 2, 2.
    let flat = [8.0, 4.0, 2.0, 1.0];
    assert_eq!(gap(&flat, 4, false, None).unwrap(), 1);
    // Exactly zero singular values past the rank do not divide by zero.
    let zero = [3.0, 1.0, 0.0, 0.0];
    assert_eq!(gap(&zero, 4, false, None).unwrap(), 2);
    assert_eq!(gap(&zero, 4, false, Some(1)).unwrap(), 1);
}

#[test]
fn the_noise_rule_counts_the_values_above_the_level_within_the_cap() {
    let sigma = [10.0, 5.0, 2.0, 0.5, 0.1];
    // Three stand above 1.
    assert_eq!(above(&sigma, 5, 1.0, false, None), 3);
    assert_eq!(above(&sigma, 5, 1.0, true, None), 2);
    assert_eq!(above(&sigma, 5, 0.2, false, None), 4);
    assert_eq!(above(&sigma, 5, 0.2, true, None), 4);
    // The cap and the rank bound the count.
    assert_eq!(above(&sigma, 5, 0.2, false, Some(3)), 3);
    assert_eq!(above(&sigma, 5, 0.2, true, Some(3)), 2);
    assert_eq!(above(&sigma, 2, 0.2, false, None), 2);
    // A value at the level does not stand above it.
    assert_eq!(above(&sigma, 5, 2.0, false, None), 2);
    assert_eq!(above(&sigma, 5, 0.5, false, None), 3);
    // Nothing above the level: the least order of the rule.
    assert_eq!(above(&sigma, 5, 20.0, false, None), 1);
    assert_eq!(above(&sigma, 5, 20.0, true, None), 2);
}
