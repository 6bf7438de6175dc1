use faer::Mat;
use fdi_structure::{Excitation, Simulator, expm};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use crate::common::*;

fn runner(cases: u32) -> TestRunner {
    // A fixed seed keeps the suite deterministic.
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    TestRunner::new_with_rng(Config::with_cases(cases), rng)
}

/// A random matrix shifted so that its spectral abscissa is at most -margin.
fn stable(n: usize, entries: &[f64], margin: f64) -> Mat<f64> {
    let mut a = Mat::from_fn(n, n, |i, j| entries[i * n + j]);
    let abscissa = a
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    for i in 0..n {
        a[(i, i)] -= abscissa + margin;
    }
    a
}

#[test]
fn expm_is_a_semigroup_for_stable_matrices() {
    let strategy = (2usize..9).prop_flat_map(|n| {
        (
            Just(n),
            proptest::collection::vec(-3.0f64..3.0, n * n),
            0.05f64..2.0,
            0.0f64..4.0,
            0.0f64..4.0,
        )
    });
    runner(64)
        .run(&strategy, |(n, entries, margin, s, t)| {
            let a = stable(n, &entries, margin);
            let es = expm((s * &a).as_ref()).unwrap();
            let et = expm((t * &a).as_ref()).unwrap();
            let est = expm(((s + t) * &a).as_ref()).unwrap();
            let err = (&es * &et - &est).norm_max();
            let scale = es.norm_max() * et.norm_max();
            prop_assert!(
                err <= 1e-11 * scale.max(1.0),
                "error {err:e}, scale {scale:e}"
            );
            Ok(())
        })
        .unwrap();
}

#[test]
fn expm_of_negated_matrix_is_the_inverse() {
    let strategy =
        (2usize..7).prop_flat_map(|n| (Just(n), proptest::collection::vec(-2.0f64..2.0, n * n)));
    runner(64)
        .run(&strategy, |(n, entries)| {
            let a = Mat::from_fn(n, n, |i, j| entries[i * n + j]);
            let e = expm(a.as_ref()).unwrap();
            let f = expm((-1.0 * &a).as_ref()).unwrap();
            let err = (&e * &f - Mat::<f64>::identity(n, n)).norm_max();
            prop_assert!(err <= 1e-12 * e.norm_max() * f.norm_max());
            Ok(())
        })
        .unwrap();
}

#[test]
fn records_depend_only_on_seed_and_index() {
    let model = five_dof();
    let params = sim_params(Excitation::WhiteNoise, 0.02, 300, 0.05, 9);
    let sim = Simulator::new(&model, &["sensor:1:dead".parse().unwrap()], params).unwrap();
    let batch = sim.simulate_batch(0, 16);
    let sequential = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| sim.simulate_batch(0, 16));
    for (k, (a, b)) in batch.iter().zip(&sequential).enumerate() {
        assert_eq!(a.outputs, b.outputs);
        assert_eq!(a.inputs, sim.simulate(k as u64).inputs);
    }
    // A later slice of the batch is the same as simulating those indices alone.
    assert_eq!(sim.simulate_batch(10, 2)[1].outputs, batch[11].outputs);
    assert_ne!(batch[0].outputs, batch[1].outputs);
}

/// Any frequency a text can hold: every finite value, the infinities, not NaN.
fn any_hz() -> impl Strategy<Value = f64> {
    use proptest::num::f64::{INFINITE, NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    POSITIVE | NEGATIVE | ZERO | SUBNORMAL | NORMAL | INFINITE
}

/// Every excitation with a text form (all but a supplied command), valid or not.
fn parseable_excitation() -> impl Strategy<Value = Excitation> {
    prop_oneof![
        Just(Excitation::WhiteNoise),
        (any_hz(), any::<usize>())
            .prop_map(|(cutoff_hz, order)| Excitation::LowPass { cutoff_hz, order }),
        (any_hz(), any_hz()).prop_map(|(f0_hz, f1_hz)| Excitation::Sweep { f0_hz, f1_hz }),
        // The last usize has no 1-based number that fits one.
        proptest::option::of(0..usize::MAX).prop_map(|actuator| Excitation::Impulse { actuator }),
    ]
}

#[test]
fn excitation_text_reads_back_exactly() {
    runner(1024)
        .run(&parseable_excitation(), |excitation| {
            let text = excitation.to_string();
            let read: Excitation = text
                .parse()
                .map_err(|e| TestCaseError::fail(format!("'{text}': {e}")))?;
            prop_assert_eq!(&read, &excitation, "'{}'", text);
            // Bit for bit: -0 stays -0.
            prop_assert_eq!(read.to_string(), text);
            Ok(())
        })
        .unwrap();
}
