//! Markov parameters and realizations of inconsistent shapes are rejected, by name.

use faer::Mat;
use fdi_era::{EraError, MarkovParameters, Realization};

#[test]
fn markov_parameters_reject_inconsistent_blocks() {
    assert!(matches!(
        MarkovParameters::new(0.02, vec![]),
        Err(EraError::Empty {
            what: "Markov parameters given"
        })
    ));
    assert!(matches!(
        MarkovParameters::new(0.02, vec![Mat::zeros(2, 1), Mat::zeros(1, 2)]),
        Err(EraError::BlockShape {
            block: 1,
            expected: (2, 1),
            found: (1, 2)
        })
    ));
    assert!(matches!(
        MarkovParameters::new(0.02, vec![Mat::zeros(0, 2)]),
        Err(EraError::NoChannels {
            inputs: 2,
            outputs: 0,
            ..
        })
    ));
    let mut nan = Mat::<f64>::zeros(2, 1);
    nan[(0, 0)] = f64::NAN;
    assert!(matches!(
        MarkovParameters::new(0.02, vec![nan]),
        Err(EraError::NumericalFailure(_))
    ));
    let a = MarkovParameters::new(0.02, vec![Mat::zeros(2, 1); 3]).unwrap();
    let b = MarkovParameters::new(0.02, vec![Mat::zeros(2, 1); 4]).unwrap();
    assert!(matches!(
        MarkovParameters::average(&[a.clone(), b]),
        Err(EraError::SetsDiffer {
            set: 2,
            blocks: 4,
            shape: (2, 1),
            first_blocks: 3,
            first_shape: (2, 1)
        })
    ));
    let slower = MarkovParameters::new(0.04, vec![Mat::zeros(2, 1); 3]).unwrap();
    assert!(matches!(
        MarkovParameters::average(&[a.clone(), slower]),
        Err(EraError::IntervalsDiffer { set: 2, dt, first }) if dt == 0.04 && first == 0.02
    ));
    assert!(matches!(
        a.truncated(4),
        Err(EraError::CannotKeep {
            count: 4,
            available: 3
        })
    ));
}

#[test]
fn realizations_of_inconsistent_shapes_are_rejected() {
    let new = |a: (usize, usize), d: (usize, usize), dt: f64| {
        Realization::new(
            Mat::zeros(a.0, a.1),
            Mat::zeros(2, 1),
            Mat::zeros(3, 2),
            Mat::zeros(d.0, d.1),
            dt,
        )
    };
    assert!(matches!(
        new((2, 3), (3, 1), 0.1),
        Err(EraError::InconsistentRealization {
            a: (2, 3),
            b: (2, 1),
            c: (3, 2)
        })
    ));
    assert!(matches!(
        new((2, 2), (1, 3), 0.1),
        Err(EraError::ShapeMismatch {
            what: "D",
            expected: (3, 1),
            found: (1, 3)
        })
    ));
    assert!(matches!(
        new((2, 2), (3, 1), -0.1),
        Err(EraError::Setting { value: -0.1, .. })
    ));
    let ok = new((2, 2), (3, 1), 0.1).unwrap();
    let (eye, wide) = (Mat::<f64>::identity(2, 2), Mat::<f64>::zeros(2, 3));
    assert!(matches!(
        ok.similarity(eye.as_ref(), wide.as_ref()),
        Err(EraError::ShapeMismatch {
            what: "the inverse similarity transform",
            expected: (2, 2),
            found: (2, 3)
        })
    ));
}
