//! The ERA settings at the limits of their rules, as written to and read from a settings file,
//! and the Hankel sizes they give.

use faer::Mat;
use fdi_era::{EraError, EraParams, MarkovParameters, OrderSelection, numerical_rank};

use crate::common::*;

/// The outcome of checking the default settings with `order`.
fn check_order(order: OrderSelection) -> fdi_era::Result<fdi_era::Era> {
    EraParams {
        order,
        ..EraParams::default()
    }
    .check()
}

#[test]
fn the_energy_fraction_must_lie_strictly_between_0_and_1() {
    for fraction in [0.0, 1.0, -0.25, 1.5, f64::NAN, f64::INFINITY] {
        let err = check_order(OrderSelection::Energy { fraction }).unwrap_err();
        assert!(
            matches!(
                err,
                EraError::Setting { name: "the energy fraction", value, rule: "lie in (0, 1)" }
                    if value.to_bits() == fraction.to_bits()
            ),
            "{fraction}: {err}"
        );
    }
    // The open interval's ends, one double inside each.
    for fraction in [f64::MIN_POSITIVE, 0.5, 1.0 - f64::EPSILON / 2.0] {
        let era = check_order(OrderSelection::Energy { fraction }).unwrap();
        assert_eq!(era.params().order, OrderSelection::Energy { fraction });
    }
}

#[test]
fn the_noise_level_must_be_finite_and_non_negative() {
    let above = |level| OrderSelection::AboveNoise {
        level,
        even: true,
        max: None,
    };
    for level in [-1e-300, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = check_order(above(level)).unwrap_err();
        assert!(
            matches!(
                err,
                EraError::Setting { name: "the noise level", value, rule: "be finite and non-negative" }
                    if value.to_bits() == level.to_bits()
            ),
            "{level}: {err}"
        );
    }
    for level in [0.0, 3.5, f64::MAX] {
        assert_eq!(
            check_order(above(level)).unwrap().params().order,
            above(level)
        );
    }
}

#[test]
fn checked_settings_are_the_settings_given() {
    let params = EraParams {
        alpha: Some(7),
        beta: Some(5),
        stride: 3,
        order: OrderSelection::LargestGap {
            even: true,
            max: Some(12),
        },
    };
    assert_eq!(params.clone().check().unwrap().params(), &params);
}

#[test]
fn a_settings_file_without_a_stride_means_one_sample_and_one_sample_is_not_written() {
    let read: EraParams = toml::from_str("alpha = 12\n").unwrap();
    assert_eq!(read.stride, 1);
    assert_eq!(read.alpha, Some(12));
    let written = toml::to_string(&read).unwrap();
    assert!(!written.contains("stride"), "{written}");
    let strided = EraParams {
        stride: 4,
        ..read.clone()
    };
    let written = toml::to_string(&strided).unwrap();
    assert!(written.contains("stride = 4"), "{written}");
    assert_eq!(toml::from_str::<EraParams>(&written).unwrap(), strided);
    assert_eq!(
        toml::from_str::<EraParams>("stride = 1\n").unwrap().stride,
        1
    );
}

#[test]
fn a_strided_hankel_pair_needs_exactly_the_markov_parameters_it_reads() {
    // Block (i, j) of H(1) is Y(1 + (i + j) stride + 1): the last, i = alpha - 1 and
    // j = beta - 1, is Y((alpha + beta - 2) stride + 2), so Y0..Y(that) are needed.
    let (alpha, beta, stride) = (4, 3, 3);
    let needed = (alpha + beta - 2) * stride + 3;
    assert_eq!(fdi_era::hankel_markov_count(alpha, beta, stride), needed);
    let (_, markov) = true_markov(&five_dof(), needed);
    let era = EraParams {
        alpha: Some(alpha),
        beta: Some(beta),
        stride,
        order: OrderSelection::Fixed(4),
    }
    .check()
    .unwrap();
    assert_eq!(era.hankel_size(&markov).unwrap(), (alpha, beta));
    let short = markov.truncated(needed - 1).unwrap();
    let err = era.hankel_size(&short).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::HankelTooLarge { alpha: 4, beta: 3, stride: 3, needed: n, available: a }
                if n == needed && a == needed - 1
        ),
        "{err}"
    );
}

#[test]
fn block_columns_without_block_rows_still_need_room_for_one_block_row() {
    // Two Markov parameters leave no default block row (min(20, (2 - 1) / 2) = 0), whatever
    // the block columns given.
    let markov = MarkovParameters::new(0.01, vec![Mat::zeros(2, 1), Mat::ones(2, 1)]).unwrap();
    let era = EraParams {
        beta: Some(1),
        ..EraParams::default()
    }
    .check()
    .unwrap();
    let err = era.hankel_size(&markov).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::TooFewMarkov {
                count: 2,
                needed: 3
            }
        ),
        "{err}"
    );
}

#[test]
fn the_numerical_rank_counts_singular_values_above_ten_roundings_of_the_largest_per_dimension() {
    // 6 x 4: the limit is sigma_1 6 eps 10 = 60 eps sigma_1.
    let eps = f64::EPSILON;
    let limit = 2.0 * 60.0 * eps;
    assert_eq!(
        numerical_rank(&[2.0, 1.0, limit * 1.01, limit * 0.99], 6, 4),
        3
    );
    assert_eq!(
        numerical_rank(&[2.0, 1.0, limit * 1.01, limit * 0.99], 4, 6),
        3
    );
    assert_eq!(numerical_rank(&[2.0, 1.0, limit], 6, 4), 2);
    assert_eq!(numerical_rank(&[2.0, 1.0, limit * 0.5, 0.0], 6, 4), 2);
    assert_eq!(numerical_rank(&[], 6, 4), 0);
    assert_eq!(numerical_rank(&[0.0, 0.0], 6, 4), 0);
}
