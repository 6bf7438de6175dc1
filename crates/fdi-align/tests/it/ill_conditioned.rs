//! Alignment through ill-conditioned similarity transforms T = diag(1, 2^-k): the recovered
//! transform is T^-1, of condition 2^k, which the alignment reports; at 1e14
//! ([`MAX_CONDITION`]) and above it is refused as singular. T is diagonal with a power of two
//! so that the transformed realization is exact in floating point: a rotated ill-conditioned T
//! (R diag(1, 10^-k) R') already corrupts T A T^-1 by eps 10^k, and the recovered condition
//! then saturates near 1e8 whatever k is, so such a realization never reaches the cap.

use faer::Mat;
use fdi_align::{AlignError, AlignParams, Aligner, AlignmentMethod, MAX_CONDITION, condition};
use fdi_era::Realization;

fn reference() -> Realization {
    let a = Mat::from_fn(2, 2, |i, j| [[0.9, 0.2], [-0.2, 0.9]][i][j]);
    let b = Mat::from_fn(2, 1, |i, _| [1.0, 0.3][i]);
    let c = Mat::from_fn(2, 2, |i, j| [[1.0, 0.5], [-0.4, 1.0]][i][j]);
    Realization::new(a, b, c, Mat::zeros(2, 1), 0.01).unwrap()
}

/// The reference in coordinates z = T x with T = diag(1, 1 / cond), `cond` a power of two.
fn through(cond: f64) -> Realization {
    let scale = |v: f64| Mat::from_fn(2, 2, |i, j| if i == j { [1.0, v][i] } else { 0.0 });
    reference()
        .similarity(scale(1.0 / cond).as_ref(), scale(cond).as_ref())
        .unwrap()
}

#[test]
fn the_condition_of_the_transform_is_reported() {
    let aligner = Aligner::new(&reference(), AlignParams::default()).unwrap();
    // Measured: the reported condition is exact (relative error 0) and the aligned A within
    // 2.2e-16 of the reference's for every k; allowed 1e-14.
    for k in [7, 20, 33, 46] {
        let cond = 2f64.powi(k);
        let aligned = aligner.align(&through(cond)).unwrap();
        let error = (aligned.condition / cond - 1.0).abs();
        assert!(error < 1e-14, "{cond:e}: {}", aligned.condition);
        let again = condition(aligned.transform.as_ref()).unwrap();
        assert_eq!(again, aligned.condition);
        // The aligned system is the reference to within the transform's amplification.
        let diff = (&aligned.realization.a - &reference().a).norm_max();
        assert!(diff < 1e-14, "{cond:e}: {diff}");
    }
}

#[test]
fn transforms_at_the_condition_cap_are_refused() {
    for method in [
        AlignmentMethod::Controllability,
        AlignmentMethod::Observability,
    ] {
        let params = AlignParams {
            method,
            ..AlignParams::default()
        };
        let aligner = Aligner::new(&reference(), params).unwrap();
        for cond in [2f64.powi(47), 2f64.powi(52)] {
            let err = aligner.align(&through(cond)).unwrap_err();
            match err {
                AlignError::Singular { condition } => {
                    assert!(
                        condition >= MAX_CONDITION,
                        "{method:?} {cond:e}: {condition:e}"
                    );
                }
                other => panic!("{method:?} {cond:e}: {other}"),
            }
        }
        // Just below the cap (7.0e13) it is still made.
        let below = aligner.align(&through(2f64.powi(46))).unwrap();
        assert!(below.condition < MAX_CONDITION, "{method:?}");
    }
}
