use faer::Mat;
use fdi_era::{EraError, EraParams, MarkovParameters, OkidParams, OrderSelection, Record};
use fdi_structure::TestRecord;

use crate::common::*;

#[test]
fn records_with_bad_values_or_shapes_are_rejected() {
    let mut y = Mat::<f64>::zeros(50, 2);
    let u = Mat::<f64>::ones(50, 1);
    y[(7, 1)] = f64::NAN;
    let err = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::NonFinite {
                what: "outputs",
                sample: 7,
                column: 2
            }
        ),
        "{err}"
    );
    y[(7, 1)] = f64::INFINITY;
    assert!(Record::new(0.01, u.as_ref(), y.as_ref()).is_err());
    let short = Mat::<f64>::zeros(49, 2);
    assert!(matches!(
        Record::new(0.01, u.as_ref(), short.as_ref()),
        Err(EraError::LengthMismatch {
            inputs: 50,
            outputs: 49
        })
    ));
    assert!(matches!(
        Record::new(0.0, u.as_ref(), short.as_ref()),
        Err(EraError::Setting {
            name: "the sample interval",
            value: 0.0,
            ..
        })
    ));
    assert!(matches!(
        Record::new(0.01, Mat::<f64>::zeros(50, 0).as_ref(), y.as_ref()),
        Err(EraError::NoChannels {
            what: "a record",
            inputs: 0,
            outputs: 2
        })
    ));
    let none = Mat::<f64>::zeros(0, 1);
    assert!(matches!(
        Record::new(0.01, none.as_ref(), Mat::<f64>::zeros(0, 2).as_ref()),
        Err(EraError::Empty {
            what: "samples in the record"
        })
    ));
}

#[test]
fn okid_needs_enough_samples_and_excitation() {
    let err = okid_error(&simulate(&five_dof(), 80, 0.05, 1, 0));
    // 3 inputs + 10 lags of (3 inputs + 5 outputs): 83 unknowns, 93 samples needed.
    assert!(
        matches!(
            err,
            EraError::ObserverTooShort {
                samples: 80,
                observer_order: 10,
                unknowns: 83,
                needed: 93
            }
        ),
        "{err}"
    );
    // The count the error gives is the least that is accepted: 92 samples are one short, 93
    // leave exactly one equation per unknown.
    let err = okid_error(&simulate(&five_dof(), 92, 0.05, 1, 0));
    assert!(
        matches!(
            err,
            EraError::ObserverTooShort {
                samples: 92,
                needed: 93,
                ..
            }
        ),
        "{err}"
    );
    let exact = simulate(&five_dof(), 93, 0.05, 1, 0);
    assert!(observer_order_10().estimate(&record(&exact)).is_ok());
    // The error of the standard record after `edit` at every sample.
    let spoilt = |edit: Edit| okid_error(&edit_samples(standard(), edit));
    // An input that is never driven.
    let err = spoilt(|t, k| t.inputs[(k, 1)] = 0.0);
    assert!(
        matches!(
            err,
            EraError::SilentChannel {
                what: "input",
                column: 2
            }
        ),
        "{err}"
    );
    // Two identical input channels make the regression singular, and so does an output that
    // copies an input with a gain.
    let copies: [(Edit, _); 2] = [
        (
            |t, k| t.inputs[(k, 2)] = t.inputs[(k, 0)],
            ["input 1", "input 3"],
        ),
        (
            |t, k| t.outputs[(k, 3)] = -2.0 * t.inputs[(k, 1)],
            ["input 2", "output 4"],
        ),
    ];
    for (edit, pair) in copies {
        let err = spoilt(edit);
        assert!(
            matches!(&err, EraError::ProportionalChannels { first, second } if [first, second] == pair),
            "{err}"
        );
    }
    // So does a constant input.
    let err = spoilt(|t, k| t.inputs[(k, 0)] = 1.5);
    assert!(
        matches!(err, EraError::ConstantChannel { what: "input", column: 1, value } if value == 1.5),
        "{err}"
    );
}

#[test]
fn okid_names_a_spike_or_an_underflow() {
    // A glitch that dwarfs the rest of its channel, and a channel lost to underflow.
    let mut glitch = standard();
    glitch.outputs[(700, 1)] = 1e308;
    let err = okid_error(&glitch);
    let EraError::SpikeChannel {
        what,
        column,
        sample,
        value,
    } = err
    else {
        panic!("{err}");
    };
    assert_eq!((what, column, sample, value), ("output", 2, 701, 1e308));
    let err = okid_error(&edit_samples(standard(), |t, k| {
        t.outputs[(k, 4)] *= 1e-312
    }));
    let EraError::UnderflowChannel { what, column, peak } = err else {
        panic!("{err}");
    };
    assert_eq!((what, column), ("output", 5));
    assert!(peak > 0.0 && peak < 1e-290, "{peak:e}");
    // A peak of exactly 1e-290 still holds its precision (the smallest normal number is
    // 2.2e-308): the channel is estimated, not refused.
    let mut faint = standard();
    let peak = faint.outputs.col(4).norm_max();
    for k in 0..faint.samples() {
        let v = faint.outputs[(k, 4)] / peak * 1e-290;
        faint.outputs[(k, 4)] = v.clamp(-1e-290, 1e-290);
    }
    let top = (0..faint.samples())
        .max_by(|a, b| {
            faint.outputs[(*a, 4)]
                .abs()
                .total_cmp(&faint.outputs[(*b, 4)].abs())
        })
        .unwrap();
    faint.outputs[(top, 4)] = 1e-290_f64.copysign(faint.outputs[(top, 4)]);
    assert_eq!(faint.outputs.col(4).norm_max(), 1e-290);
    assert!(observer_order_10().estimate(&record(&faint)).is_ok());
}

#[test]
fn okid_is_unit_free_and_exact_on_noise_free_data() {
    let model = five_dof();
    let okid = observer_order_10();
    // Units do not matter: channels scaled by 1e-120 and 1e120 give the same estimate, scaled.
    let plain = okid.estimate(&record(&twins_free(&model))).unwrap();
    let units = edit_samples(twins_free(&model), |t, k| {
        t.inputs[(k, 0)] *= 1e-120;
        t.outputs[(k, 2)] *= 1e120;
    });
    let scaled = okid.estimate(&record(&units)).unwrap();
    for (a, b) in plain.markov.blocks().iter().zip(scaled.markov.blocks()) {
        for i in 0..5 {
            for j in 0..3 {
                let factor = if i == 2 { 1e120 } else { 1.0 } / if j == 0 { 1e-120 } else { 1.0 };
                let want = a[(i, j)] * factor;
                assert!(
                    (b[(i, j)] - want).abs() <= 1e-9 * want.abs().max(1e-300 * factor),
                    "{i},{j}: {} vs {want}",
                    b[(i, j)]
                );
            }
        }
    }
    // Noise-free data with more observer lags than states: the regression has no unique
    // solution; the truncated solve says so and still gives the exact Markov parameters.
    let clean = simulate(&model, 2000, 0.0, 1, 0);
    let (_, truth) = true_markov(&model, 41);
    let exact = okid.estimate(&record(&clean)).unwrap();
    // 3 inputs + 10 lags of (3 inputs + 5 outputs): 83 unknowns, of which the 10 states, the
    // 3 current and 30 lagged inputs are determined: rank 43.
    assert_eq!((exact.deficient_rank, exact.unknowns), (Some(43), 83));
    let err = exact.markov.relative_difference(&truth);
    assert!(err < 1e-12, "{err:e}");
    let ridge = OkidParams {
        observer_order: Some(10),
        regularization: 1e-9,
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    let est = ridge.estimate(&record(&clean)).unwrap();
    assert_eq!(est.deficient_rank, None);
    let err = est.markov.relative_difference(&truth);
    assert!(err < 1e-7, "{err:e}");
}

#[test]
fn invalid_okid_settings_are_rejected_on_construction() {
    let zero_order = refused(OkidParams::check, |p| p.observer_order = Some(0));
    assert_zero_count(zero_order, "the observer order");
    let no_markov = refused(OkidParams::check, |p| p.markov_count = 0);
    assert_zero_count(no_markov, "the number of Markov parameters");
    for regularization in [-1.0, f64::NAN] {
        let err = OkidParams {
            regularization,
            ..OkidParams::default()
        }
        .check()
        .unwrap_err();
        assert!(
            matches!(
                err,
                EraError::Setting {
                    name: "the regularisation",
                    value,
                    ..
                } if value.to_bits() == regularization.to_bits()
            ),
            "{err}"
        );
    }
}

#[test]
fn invalid_era_settings_are_rejected_on_construction() {
    let zero_order = refused(EraParams::check, |p| p.order = OrderSelection::Fixed(0));
    assert_zero_count(zero_order, "the model order");
    let zero_alpha = refused(EraParams::check, |p| p.alpha = Some(0));
    assert_zero_count(zero_alpha, "the Hankel block rows (alpha)");
    let energy = |p: &mut EraParams| p.order = OrderSelection::Energy { fraction: 1.5 };
    let err = refused(EraParams::check, energy);
    assert!(
        matches!(
            err,
            EraError::Setting {
                name: "the energy fraction",
                value: 1.5,
                ..
            }
        ),
        "{err}"
    );
}

/// The error of checking the default settings after `change`, with `check` (the OKID or the
/// ERA settings' own).
fn refused<P: Default, T: std::fmt::Debug>(
    check: fn(P) -> fdi_era::Result<T>,
    change: fn(&mut P),
) -> EraError {
    let mut params = P::default();
    change(&mut params);
    check(params).unwrap_err()
}

/// Asserts that `err` refuses a count `setting` of 0 for not being at least 1.
fn assert_zero_count(err: EraError, setting: &str) {
    assert!(
        matches!(err, EraError::CountSetting { name, value: 0, rule: "be at least 1" } if name == setting),
        "{err}"
    );
}

#[test]
fn hankel_size_and_order_are_checked_against_the_data() {
    let (_, markov) = true_markov(&five_dof(), 41);
    // The error of realizing a fixed order from alpha x beta blocks at stride 1.
    let realize = |alpha, beta, order| {
        let params = EraParams {
            stride: 1,
            alpha: Some(alpha),
            beta: Some(beta),
            order: OrderSelection::Fixed(order),
        };
        params.check().unwrap().realize(&markov).unwrap_err()
    };
    let err = realize(30, 20, 10);
    let EraError::HankelTooLarge {
        alpha,
        beta,
        stride,
        needed,
        available,
    } = err
    else {
        panic!("{err}");
    };
    assert_eq!(
        (alpha, beta, stride, needed, available),
        (30, 20, 1, 51, 41)
    );
    let err = realize(20, 20, 14);
    let EraError::OrderTooHigh { requested, rank } = err else {
        panic!("{err}");
    };
    assert_eq!((requested, rank), (14, 10));
    // One block row of 5 outputs and one block column of 3 inputs.
    let err = realize(1, 1, 4);
    let EraError::OrderExceedsHankel {
        order,
        rows,
        columns,
    } = err
    else {
        panic!("{err}");
    };
    assert_eq!((order, rows, columns), (4, 5, 3));
    let two = MarkovParameters::new(0.02, vec![Mat::zeros(2, 1), Mat::ones(2, 1)]).unwrap();
    assert!(matches!(
        EraParams::default().check().unwrap().realize(&two),
        Err(EraError::TooFewMarkov {
            count: 2,
            needed: 3
        })
    ));
}

/// A record with independent inputs (another seed than the tests above edit).
fn twins_free(model: &fdi_structure::Model) -> fdi_structure::TestRecord {
    simulate(model, 2000, 0.05, 4, 0)
}

/// The 2000-sample record of the 5-DOF chain that the OKID error tests spoil.
fn standard() -> TestRecord {
    simulate(&five_dof(), 2000, 0.05, 1, 0)
}

/// The error OKID at observer order 10 finds in `test`.
fn okid_error(test: &TestRecord) -> EraError {
    observer_order_10().estimate(&record(test)).unwrap_err()
}

fn observer_order_10() -> fdi_era::Okid {
    OkidParams {
        observer_order: Some(10),
        ..OkidParams::default()
    }
    .check()
    .unwrap()
}

#[test]
fn constant_channels_can_be_dropped_with_zero_response() {
    let model = five_dof();
    let okid = observer_order_10();
    let (_, truth) = true_markov(&model, 41);
    let clean = simulate(&model, 4000, 0.01, 3, 0);
    let (reference, none) = okid.estimate_dropping_constant(&record(&clean)).unwrap();
    assert!(none.is_empty());
    let full_error = reference.markov.relative_difference(&truth);
    // A sensor stuck at 2.5 and another reading exactly zero: both rows come out zero and the
    // others keep the accuracy of the full estimate (the remaining three sensors still observe
    // all five modes at observer order 10).
    let broken = edit_samples(clean.clone(), |t, k| {
        t.outputs[(k, 1)] = 2.5;
        t.outputs[(k, 4)] = 0.0;
    });
    assert!(okid.estimate(&record(&broken)).is_err());
    let (est, dropped) = okid.estimate_dropping_constant(&record(&broken)).unwrap();
    assert_eq!(dropped.outputs, vec![1, 4]);
    assert!(dropped.inputs.is_empty());
    assert_eq!(est.observer_order, 10);
    let mut worst = 0.0f64;
    for (k, (y, t)) in est.markov.blocks().iter().zip(truth.blocks()).enumerate() {
        for j in 0..3 {
            assert_eq!(y[(1, j)], 0.0, "block {k}");
            assert_eq!(y[(4, j)], 0.0, "block {k}");
            for i in [0, 2, 3] {
                worst = worst.max((y[(i, j)] - t[(i, j)]).abs());
            }
        }
    }
    let scale = truth
        .blocks()
        .iter()
        .map(|b| b.norm_max())
        .fold(0.0f64, f64::max);
    assert!(
        worst / scale < 3.0 * full_error.max(1e-3),
        "kept rows: max error {:.2e} of the peak {scale:.2e} (full estimate {full_error:.2e})",
        worst
    );
    assert_eq!(est.residual_rms[1], 0.0);
    // A dead actuator whose measured force is zero: its column is zero.
    let dead = edit_samples(clean.clone(), |t, k| t.inputs[(k, 2)] = 0.0);
    let (est, dropped) = okid.estimate_dropping_constant(&record(&dead)).unwrap();
    assert_eq!(dropped.inputs, vec![2]);
    assert!(
        est.markov
            .blocks()
            .iter()
            .all(|y| (0..5).all(|i| y[(i, 2)] == 0.0))
    );
    // Nothing left to regress on is still an error.
    let silent = edit_samples(clean.clone(), |t, k| {
        for i in 0..5 {
            t.outputs[(k, i)] = 0.0;
        }
    });
    let err = okid
        .estimate_dropping_constant(&record(&silent))
        .unwrap_err();
    assert!(matches!(err, EraError::NothingMeasured), "{err}");
}

#[test]
fn a_bad_matching_setting_is_named_with_its_value_and_range() {
    let cases = [
        (
            "max_cost",
            f64::NAN,
            "max_cost must be finite and positive, got NaN",
        ),
        (
            "frequency_scale",
            0.0,
            "frequency_scale must be finite and positive, got 0",
        ),
        (
            "mac_weight",
            -1.0,
            "mac_weight must be finite and non-negative, got -1",
        ),
        (
            "min_consistency",
            1.5,
            "min_consistency must lie between 0 and 1, got 1.5",
        ),
        (
            "min_reference_consistency",
            -0.1,
            "min_reference_consistency must lie between 0 and 1, got -0.1",
        ),
    ];
    for (field, value, message) in cases {
        let mut m = fdi_era::ModeMatching::default();
        match field {
            "max_cost" => m.max_cost = value,
            "frequency_scale" => m.frequency_scale = value,
            "mac_weight" => m.mac_weight = value,
            "min_consistency" => m.min_consistency = value,
            _ => m.min_reference_consistency = value,
        }
        // The test is about the wording: the message names the setting, its value and range.
        let err = m.check().unwrap_err();
        assert!(
            matches!(
                err,
                EraError::Setting { name, value: v, .. }
                    if name.strip_prefix("mode matching: ") == Some(field)
                        && v.to_bits() == value.to_bits()
            ),
            "{field}: {err}"
        );
        assert_eq!(
            err.to_string(),
            format!("invalid setting: mode matching: {message}"),
            "{field}"
        );
    }
    assert!(fdi_era::ModeMatching::default().check().is_ok());
}
