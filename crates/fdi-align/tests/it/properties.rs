use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use fdi_align::{AlignError, AlignParams, Aligner, AlignmentMethod};
use fdi_era::Realization;
use fdi_era::internals::random_stable_system;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn runner(cases: u32) -> TestRunner {
    // A fixed seed keeps the suite deterministic.
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]);
    TestRunner::new_with_rng(Config::with_cases(cases), rng)
}

/// A random T = Q diag(s) with Q orthogonal (from a QR factor) and s in [0.5, 2]: condition
/// at most 4.
fn well_conditioned(n: usize, u: &[f64]) -> Mat<f64> {
    let g = Mat::from_fn(n, n, |i, j| u[(i * n + j) % u.len()] - 0.5);
    let q = g.qr().compute_Q();
    let s: Vec<f64> = (0..n)
        .map(|i| 0.5 + 1.5 * u[(7 * i + 3) % u.len()])
        .collect();
    Mat::from_fn(n, n, |i, j| q[(i, j)] * s[j])
}

fn close(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_max() / b.norm_max().max(1e-300)
}

fn assert_same(got: &Realization, want: &Realization, tol: f64) -> Result<(), TestCaseError> {
    for (name, g, w) in [
        ("A", &got.a, &want.a),
        ("B", &got.b, &want.b),
        ("C", &got.c, &want.c),
    ] {
        let err = close(g, w);
        prop_assert!(err < tol, "{name} off by {err:e}");
    }
    Ok(())
}

fn strategy() -> impl Strategy<Value = ((usize, usize, usize), Vec<f64>, Vec<f64>)> {
    (2usize..=12, 1usize..=3, 1usize..=4).prop_flat_map(|dims| {
        (
            Just(dims),
            proptest::collection::vec(0.0f64..1.0, 64),
            proptest::collection::vec(0.0f64..1.0, 150),
        )
    })
}

fn check_method(method: AlignmentMethod) {
    runner(64)
        .run(&strategy(), |((n, r, m), sys, tr)| {
            // Observability needs enough outputs for the blocks, controllability enough inputs;
            // n blocks always suffice.
            let reference = random_stable_system(n, r, m, &sys).unwrap();
            let t = well_conditioned(n, &tr);
            let t_inv = t.partial_piv_lu().inverse();
            let copy = reference.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
            let aligner = Aligner::new(
                &reference,
                AlignParams {
                    method,
                    ..AlignParams::default()
                },
            )
            .unwrap();
            let aligned = aligner.align(&copy).unwrap();
            assert_same(&aligned.realization, aligner.reference(), 1e-8)?;
            // T undoes the change of coordinates (for the two Gramian-free methods).
            if method != AlignmentMethod::Modal {
                prop_assert!(close(&aligned.transform, &t_inv) < 1e-8);
                prop_assert!(
                    (aligned.condition - fdi_align::condition(t.as_ref()).unwrap()).abs()
                        < 1e-6 * aligned.condition
                );
            }
            // The output map equals the aligned C for an exact alignment.
            prop_assert!(close(&aligned.output_map, &aligned.realization.c) < 1e-8);
            // Aligning the reference to itself gives the identity.
            let own = aligner.align(aligner.reference()).unwrap();
            prop_assert!(close(&own.transform, &Mat::identity(n, n)) < 1e-8);
            prop_assert!((own.condition - 1.0).abs() < 1e-8);
            Ok(())
        })
        .unwrap();
}

#[test]
fn controllability_alignment_recovers_the_reference() {
    check_method(AlignmentMethod::Controllability);
}

#[test]
fn observability_alignment_recovers_the_reference() {
    check_method(AlignmentMethod::Observability);
}

#[test]
fn modal_alignment_recovers_the_reference() {
    check_method(AlignmentMethod::Modal);
}

#[test]
fn modal_form_is_block_diagonal_with_unit_input_participation() {
    let reference =
        random_stable_system(6, 2, 3, &[0.21, 0.77, 0.43, 0.92, 0.15, 0.58, 0.36, 0.81]).unwrap();
    let aligner = Aligner::new(
        &reference,
        AlignParams {
            method: AlignmentMethod::Modal,
            ..AlignParams::default()
        },
    )
    .unwrap();
    let r = aligner.reference();
    for i in 0..6 {
        for j in 0..6 {
            if i / 2 != j / 2 {
                assert!(r.a[(i, j)].abs() < 1e-12, "A({i}, {j}) = {}", r.a[(i, j)]);
            }
        }
    }
    for p in 0..3 {
        // [[Re l, -Im l], [Im l, Re l]] with Im l > 0.
        let (re, im) = (r.a[(2 * p, 2 * p)], r.a[(2 * p + 1, 2 * p)]);
        assert!((r.a[(2 * p + 1, 2 * p + 1)] - re).abs() < 1e-12);
        assert!((r.a[(2 * p, 2 * p + 1)] + im).abs() < 1e-12 && im > 0.0);
        // Participation Re b + i Im b has unit norm.
        let norm: f64 = (0..2)
            .map(|j| r.b[(2 * p, j)].powi(2) + r.b[(2 * p + 1, j)].powi(2))
            .sum();
        assert!((norm - 1.0).abs() < 1e-12);
    }
    // Frequencies ascend along the blocks.
    let freqs: Vec<f64> = aligner
        .reference_modes()
        .iter()
        .map(|m| m.frequency_hz)
        .collect();
    assert!(freqs.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn mismatched_realizations_are_errors() {
    let reference = random_stable_system(6, 2, 3, &[0.3, 0.6, 0.9, 0.1, 0.4]).unwrap();
    let other = random_stable_system(4, 2, 3, &[0.3, 0.6, 0.9, 0.1, 0.4]).unwrap();
    let aligner = Aligner::new(&reference, AlignParams::default()).unwrap();
    let err = aligner.align(&other).unwrap_err();
    assert!(
        matches!(
            err,
            AlignError::ShapeMismatch {
                expected: (6, 2, 3),
                found: (4, 2, 3)
            }
        ),
        "{err}"
    );
    // A realization without input (B = 0) cannot be aligned by controllability.
    let mut dead = reference.clone();
    dead.b = Mat::zeros(6, 2);
    assert!(aligner.align(&dead).is_err());
    let with_blocks = |blocks| {
        Aligner::new(
            &reference,
            AlignParams {
                blocks: Some(blocks),
                ..AlignParams::default()
            },
        )
    };
    assert!(matches!(
        with_blocks(0),
        Err(AlignError::Setting {
            name: "blocks",
            value: 0,
            ..
        })
    ));
    assert!(matches!(
        with_blocks(2),
        Err(AlignError::TooFewBlocks {
            blocks: 2,
            channels: 2,
            what: "inputs",
            states: 6
        })
    ));
}

#[test]
fn modes_that_cannot_be_paired_are_named() {
    // One lightly damped pair against two real modes of the same order.
    let a = Mat::from_fn(2, 2, |i, j| [[0.9, 0.2], [-0.2, 0.9]][i][j]);
    let b = Mat::from_fn(2, 1, |i, _| [1.0, 0.5][i]);
    let c = Mat::from_fn(1, 2, |_, j| [1.0, 0.5][j]);
    let reference = Realization::new(a, b.clone(), c.clone(), Mat::zeros(1, 1), 0.01).unwrap();
    let real = Mat::from_fn(2, 2, |i, j| [[0.5, 0.0], [0.0, 0.3]][i][j]);
    let other = Realization::new(real, b, c, Mat::zeros(1, 1), 0.01).unwrap();
    let params = AlignParams {
        method: AlignmentMethod::Modal,
        ..AlignParams::default()
    };
    let err = Aligner::new(&reference, params)
        .unwrap()
        .align(&other)
        .unwrap_err();
    assert!(
        matches!(
            err,
            AlignError::ModeCounts {
                reference_oscillatory: 1,
                reference_real: 0,
                oscillatory: 0,
                real: 2
            }
        ),
        "{err}"
    );
}
