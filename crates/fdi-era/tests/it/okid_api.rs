//! The OKID entry points' bookkeeping, by closed form: the order limit, the settings kept, the
//! estimate's counts and the channels it drops.

use fdi_era::{OkidParams, OkidSolver, okid_order_limit};

#[test]
fn the_order_limit_is_one_less_than_the_observer_rank_and_at_least_one() {
    // p * m is the rank of an order-p observer's Hankel matrix with m outputs.
    assert_eq!(okid_order_limit(4, 3), 11);
    assert_eq!(okid_order_limit(7, 2), 13);
    assert_eq!(okid_order_limit(1, 1), 1);
    assert_eq!(okid_order_limit(0, 5), 1);
}

#[test]
fn checked_settings_are_the_settings_given() {
    let params = OkidParams {
        observer_order: Some(6),
        markov_count: 17,
        regularization: 0.25,
        solver: OkidSolver::Qr,
        target_order: Some(4),
    };
    assert_eq!(params.clone().check().unwrap().params(), &params);
}
