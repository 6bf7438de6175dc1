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
    // Every block may be kept, and none may not.
    assert_eq!(a.truncated(3).unwrap().len(), 3);
    assert!(matches!(
        a.truncated(0),
        Err(EraError::CannotKeep {
            count: 0,
            available: 3
        })
    ));
    // Sets of the same length differing in one dimension only.
    let wider = MarkovParameters::new(0.02, vec![Mat::zeros(2, 2); 3]).unwrap();
    let taller = MarkovParameters::new(0.02, vec![Mat::zeros(3, 1); 3]).unwrap();
    for (other, shape) in [(wider, (2, 2)), (taller, (3, 1))] {
        assert!(matches!(
            MarkovParameters::average(&[a.clone(), other]),
            Err(EraError::SetsDiffer {
                set: 2,
                blocks: 3,
                shape: found,
                first_blocks: 3,
                first_shape: (2, 1)
            }) if found == shape
        ));
    }
}

#[test]
fn the_markov_norm_is_that_of_the_stacked_blocks_after_d() {
    // Y0 = D is left out: sqrt(1 + 4 + 9 + 16) from Y1 and Y2, whatever D is.
    let block = |v: [f64; 2]| Mat::from_fn(2, 1, |i, _| v[i]);
    let y = MarkovParameters::new(
        0.02,
        vec![block([7.0, 5.0]), block([1.0, 2.0]), block([3.0, 4.0])],
    )
    .unwrap();
    assert_eq!(y.norm(), 30f64.sqrt());
    let only_d = MarkovParameters::new(0.02, vec![block([7.0, 5.0])]).unwrap();
    assert_eq!(only_d.norm(), 0.0);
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

#[test]
fn the_relative_difference_is_the_largest_block_difference_over_the_largest_reference_block() {
    let blocks = |v: &[[f64; 2]]| v.iter().map(|b| Mat::from_fn(2, 1, |i, _| b[i])).collect();
    let y = MarkovParameters::new(0.02, blocks(&[[1.0, 0.0], [3.0, 4.0], [9.0, 9.0]])).unwrap();
    let r = MarkovParameters::new(0.02, blocks(&[[1.0, 1.0], [6.0, 8.0]])).unwrap();
    // Over the common two blocks: differences of norm 1 and 5, reference blocks of norm
    // sqrt(2) and 10.
    assert_eq!(y.relative_difference(&r), 0.5);
    assert_eq!(y.relative_difference(&y), 0.0);
}
