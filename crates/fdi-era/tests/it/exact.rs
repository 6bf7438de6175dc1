use faer::{Mat, c64};
use fdi_era::internals::random_stable_system;
use fdi_era::{EraParams, MarkovParameters, OrderSelection};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn runner(cases: u32) -> TestRunner {
    // A fixed seed keeps the suite deterministic.
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[3; 32]);
    TestRunner::new_with_rng(Config::with_cases(cases), rng)
}

fn sorted_eigenvalues(a: &Mat<f64>) -> Vec<c64> {
    let mut e = a.eigenvalues().unwrap();
    e.sort_by(|x, y| {
        x.arg()
            .total_cmp(&y.arg())
            .then(x.norm().total_cmp(&y.norm()))
    });
    e
}

#[test]
fn era_reproduces_random_mimo_systems() {
    let strategy = (2usize..=20, 1usize..=4, 1usize..=6)
        .prop_flat_map(|(n, r, m)| (Just((n, r, m)), proptest::collection::vec(0.0f64..1.0, 64)));
    runner(96)
        .run(&strategy, |((n, r, m), u)| {
            let truth = random_stable_system(n, r, m, &u).unwrap();
            let alpha = n.div_ceil(m) + 4;
            let beta = n.div_ceil(r) + 4;
            let count = alpha + beta + 1;
            let markov = truth.markov_parameters(count).unwrap();
            let era = EraParams {
                stride: 1,
                alpha: Some(alpha),
                beta: Some(beta),
                order: OrderSelection::Fixed(n),
            }
            .check()
            .unwrap();
            let realized = era.realize(&markov).unwrap();
            let err = realized
                .markov_parameters(count + 20)
                .unwrap()
                .relative_difference(&truth.markov_parameters(count + 20).unwrap());
            prop_assert!(err < 1e-8, "n={n} r={r} m={m}: Markov error {err:e}");
            let (want, got) = (
                sorted_eigenvalues(&truth.a),
                sorted_eigenvalues(&realized.a),
            );
            for w in &want {
                let nearest = got
                    .iter()
                    .map(|g| (g - w).norm())
                    .fold(f64::INFINITY, f64::min);
                prop_assert!(
                    nearest < 1e-8,
                    "n={n} r={r} m={m}: pole {w} off by {nearest:e}"
                );
            }
            // The automatic rule finds the exact order of exact data.
            let auto = EraParams {
                stride: 1,
                alpha: Some(alpha),
                beta: Some(beta),
                order: OrderSelection::LargestGap {
                    even: false,
                    max: None,
                },
            }
            .check()
            .unwrap()
            .realize(&markov)
            .unwrap();
            prop_assert_eq!(auto.order(), n);
            Ok(())
        })
        .unwrap();
}

#[test]
fn hankel_singular_values_are_returned_in_full() {
    let truth = random_stable_system(6, 2, 3, &[0.2, 0.7, 0.4, 0.9, 0.1, 0.5, 0.3, 0.8]).unwrap();
    let markov = truth.markov_parameters(21).unwrap();
    let realized = EraParams {
        stride: 1,
        alpha: Some(10),
        beta: Some(10),
        order: OrderSelection::Fixed(6),
    }
    .check()
    .unwrap()
    .realize(&markov)
    .unwrap();
    let sv = &realized.hankel_singular_values;
    assert_eq!(sv.len(), 20); // min(10 * 3, 10 * 2)
    assert!(sv.windows(2).all(|w| w[0] >= w[1]));
    assert!(sv[6] < 1e-12 * sv[0] && sv[5] > 1e-6 * sv[0]);
}

#[test]
fn energy_rule_keeps_the_requested_fraction() {
    let sigma = [10.0, 5.0, 1.0, 0.1];
    let total: f64 = sigma.iter().map(|s| s * s).sum();
    let n = fdi_era::select_order(&sigma, 4, OrderSelection::Energy { fraction: 0.99 }).unwrap();
    assert_eq!(n, 2);
    assert!((100.0 + 25.0) / total >= 0.99 && 100.0 / total < 0.99);
    let n = fdi_era::select_order(
        &sigma,
        4,
        OrderSelection::LargestGap {
            even: true,
            max: None,
        },
    )
    .unwrap();
    assert_eq!(n, 2);
    let n = fdi_era::select_order(
        &sigma,
        4,
        OrderSelection::LargestGap {
            even: false,
            max: None,
        },
    )
    .unwrap();
    assert_eq!(n, 3);
}

#[test]
fn similarity_preserves_markov_parameters_and_modes() {
    let truth = random_stable_system(
        8,
        2,
        3,
        &[0.15, 0.62, 0.48, 0.91, 0.05, 0.37, 0.73, 0.29, 0.84],
    )
    .unwrap();
    let t = Mat::from_fn(8, 8, |i, j| {
        if i == j {
            2.0
        } else {
            0.1 * ((i * 7 + j * 3) % 5) as f64
        }
    });
    let t_inv = faer::linalg::solvers::DenseSolveCore::inverse(&t.partial_piv_lu());
    let moved = truth.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
    let (a, b): (MarkovParameters, MarkovParameters) = (
        truth.markov_parameters(30).unwrap(),
        moved.markov_parameters(30).unwrap(),
    );
    assert!(b.relative_difference(&a) < 1e-12);
    let (ma, mb) = (truth.modes().unwrap(), moved.modes().unwrap());
    for (x, y) in ma.iter().zip(&mb) {
        assert!((x.frequency_hz - y.frequency_hz).abs() < 1e-9);
        assert!(fdi_era::mac(&x.shape, &y.shape) > 1.0 - 1e-12);
    }
}
