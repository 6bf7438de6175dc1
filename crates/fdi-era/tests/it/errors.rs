use faer::Mat;
use fdi_era::{EraError, EraParams, MarkovParameters, OkidParams, OrderSelection, Record};

use crate::common::*;

#[test]
fn records_with_bad_values_or_shapes_are_rejected() {
    let mut y = Mat::<f64>::zeros(50, 2);
    let u = Mat::<f64>::ones(50, 1);
    y[(7, 1)] = f64::NAN;
    let err = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "outputs holds a non-finite value at sample 7 (column 2)"
    );
    y[(7, 1)] = f64::INFINITY;
    assert!(Record::new(0.01, u.as_ref(), y.as_ref()).is_err());
    let short = Mat::<f64>::zeros(49, 2);
    assert!(matches!(
        Record::new(0.01, u.as_ref(), short.as_ref()),
        Err(EraError::Shape(_))
    ));
    assert!(Record::new(0.0, u.as_ref(), short.as_ref()).is_err());
    assert!(Record::new(0.01, Mat::<f64>::zeros(50, 0).as_ref(), y.as_ref()).is_err());
}

#[test]
fn okid_needs_enough_samples_and_excitation() {
    let model = five_dof();
    let okid = OkidParams {
        observer_order: Some(10),
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    let test = simulate(&model, 80, 0.05, 1, 0);
    let err = okid.estimate(&record(&test)).unwrap_err();
    assert!(matches!(err, EraError::TooShort(_)), "{err}");
    // An input that is never driven.
    let mut silent = simulate(&model, 2000, 0.05, 1, 0);
    for k in 0..2000 {
        silent.inputs[(k, 1)] = 0.0;
    }
    let err = okid.estimate(&record(&silent)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "input 2 is identically zero; its response cannot be estimated"
    );
    // Two identical input channels make the regression singular.
    let mut twins = simulate(&model, 2000, 0.05, 1, 0);
    for k in 0..2000 {
        twins.inputs[(k, 2)] = twins.inputs[(k, 0)];
    }
    let err = okid.estimate(&record(&twins)).unwrap_err();
    assert!(matches!(err, EraError::RankDeficient { .. }), "{err}");
    // Noise-free data with more observer lags than states: singular too, unless regularised.
    let clean = simulate(&model, 2000, 0.0, 1, 0);
    let err = okid.estimate(&record(&clean)).unwrap_err();
    assert!(matches!(err, EraError::RankDeficient { .. }), "{err}");
    let ridge = OkidParams {
        observer_order: Some(10),
        regularization: 1e-9,
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    let (_, truth) = true_markov(&model, 41);
    let est = ridge.estimate(&record(&clean)).unwrap();
    assert!(est.markov.relative_difference(&truth) < 1e-2);
}

#[test]
fn invalid_settings_are_rejected_on_construction() {
    assert!(
        OkidParams {
            observer_order: Some(0),
            ..OkidParams::default()
        }
        .check()
        .is_err()
    );
    assert!(
        OkidParams {
            markov_count: 0,
            ..OkidParams::default()
        }
        .check()
        .is_err()
    );
    assert!(
        OkidParams {
            regularization: -1.0,
            ..OkidParams::default()
        }
        .check()
        .is_err()
    );
    assert!(
        OkidParams {
            regularization: f64::NAN,
            ..OkidParams::default()
        }
        .check()
        .is_err()
    );
    let e = EraParams {
        order: OrderSelection::Fixed(0),
        ..EraParams::default()
    }
    .check();
    assert!(e.unwrap_err().to_string().contains("at least 1"));
    assert!(
        EraParams {
            alpha: Some(0),
            ..EraParams::default()
        }
        .check()
        .is_err()
    );
    assert!(
        EraParams {
            order: OrderSelection::Energy { fraction: 1.5 },
            ..EraParams::default()
        }
        .check()
        .is_err()
    );
}

#[test]
fn hankel_size_and_order_are_checked_against_the_data() {
    let (_, markov) = true_markov(&five_dof(), 41);
    let too_big = EraParams {
        alpha: Some(30),
        beta: Some(20),
        order: OrderSelection::Fixed(10),
    };
    let err = too_big.check().unwrap().realize(&markov).unwrap_err();
    assert!(err.to_string().contains("Y0..Y50"), "{err}");
    let too_high = EraParams {
        alpha: Some(20),
        beta: Some(20),
        order: OrderSelection::Fixed(14),
    };
    let err = too_high.check().unwrap().realize(&markov).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::OrderTooHigh {
                requested: 14,
                rank: 10
            }
        ),
        "{err}"
    );
    let small = EraParams {
        alpha: Some(1),
        beta: Some(1),
        order: OrderSelection::Fixed(4),
    };
    let err = small.check().unwrap().realize(&markov).unwrap_err();
    assert!(err.to_string().contains("alpha * outputs"), "{err}");
    let two = MarkovParameters::new(0.02, vec![Mat::zeros(2, 1), Mat::ones(2, 1)]).unwrap();
    assert!(matches!(
        EraParams::default().check().unwrap().realize(&two),
        Err(EraError::TooShort(_))
    ));
}

#[test]
fn markov_parameters_reject_inconsistent_blocks() {
    assert!(MarkovParameters::new(0.02, vec![]).is_err());
    assert!(MarkovParameters::new(0.02, vec![Mat::zeros(2, 1), Mat::zeros(1, 2)]).is_err());
    let mut nan = Mat::<f64>::zeros(2, 1);
    nan[(0, 0)] = f64::NAN;
    assert!(MarkovParameters::new(0.02, vec![nan]).is_err());
    let a = MarkovParameters::new(0.02, vec![Mat::zeros(2, 1); 3]).unwrap();
    let b = MarkovParameters::new(0.02, vec![Mat::zeros(2, 1); 4]).unwrap();
    assert!(MarkovParameters::average(&[a, b]).is_err());
}
