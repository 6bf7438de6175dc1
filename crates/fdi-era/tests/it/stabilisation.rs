//! The stabilisation diagram against the exact modes of the 5-DOF model.

use faer::Mat;
use fdi_era::{EraParams, MarkovParameters, OrderSelection, PoleStatus, StabilisationParams};

use crate::common::{damped_frequencies, five_dof, true_markov};

fn era(order: usize) -> fdi_era::Era {
    EraParams {
        alpha: Some(40),
        beta: Some(40),
        stride: 1,
        order: OrderSelection::Fixed(order),
    }
    .check()
    .unwrap()
}

/// The exact Markov parameters of the 5-DOF model, each entry perturbed by `level` times the
/// largest entry times a deterministic sequence in [-1, 1).
fn perturbed_markov(level: f64) -> MarkovParameters {
    let (_, exact) = true_markov(&five_dof(), 120);
    let peak = (0..exact.len())
        .map(|k| exact.get(k).norm_max())
        .fold(0.0, f64::max);
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let blocks: Vec<Mat<f64>> = (0..exact.len())
        .map(|k| {
            let y = exact.get(k);
            Mat::from_fn(y.nrows(), y.ncols(), |i, j| {
                y[(i, j)] + level * peak * next()
            })
        })
        .collect();
    MarkovParameters::new(exact.dt(), blocks).unwrap()
}

#[test]
fn every_mode_is_stable_from_the_order_that_resolves_it_and_few_noise_poles_are() {
    let markov = perturbed_markov(1e-4);
    let truth = damped_frequencies(&five_dof());
    let hankel = era(10).decompose(&markov).unwrap();
    let diagram = StabilisationParams::default()
        .check()
        .unwrap()
        .diagram(&hankel, 10);
    // 2..=30 in steps of 2: twice the chosen order is below it plus 20.
    let orders: Vec<usize> = diagram.rows.iter().map(|r| r.order).collect();
    assert_eq!(orders, (1..=15).map(|k| 2 * k).collect::<Vec<_>>());
    assert_eq!(diagram.chosen_order, 10);
    for row in diagram.rows.iter().filter(|r| r.order >= 12) {
        assert!(!row.failed, "order {}", row.order);
        for f in &truth {
            let found = row
                .poles
                .iter()
                .filter(|p| p.status == PoleStatus::Stable)
                .map(|p| (p.frequency_hz - f).abs() / f)
                .fold(f64::INFINITY, f64::min);
            assert!(
                found < 1e-3,
                "order {}: {f} Hz off by {found:.1e}",
                row.order
            );
        }
        // Noise poles are new, or settle in one or two respects, and seldom in all three:
        // measured, at most 2 beside the 5 modes at orders 12-30.
        let stable = row
            .poles
            .iter()
            .filter(|p| p.status == PoleStatus::Stable)
            .count();
        assert!(
            stable < 2 * truth.len() - 1,
            "order {}: {:?}",
            row.order,
            row.poles
        );
    }
}

#[test]
fn each_row_has_the_poles_of_a_realization_made_at_its_order() {
    let markov = perturbed_markov(1e-4);
    let hankel = era(10).decompose(&markov).unwrap();
    let diagram = StabilisationParams {
        max_order: Some(17),
        step: Some(3),
        ..StabilisationParams::default()
    }
    .check()
    .unwrap()
    .diagram(&hankel, 10);
    let orders: Vec<usize> = diagram.rows.iter().map(|r| r.order).collect();
    assert_eq!(orders, [3, 6, 9, 12, 15]);
    for row in &diagram.rows {
        let direct = era(row.order).realize(&markov).unwrap().modes().unwrap();
        let direct: Vec<(f64, f64)> = direct
            .iter()
            .filter(|m| m.oscillatory)
            .map(|m| (m.frequency_hz, m.damping_ratio))
            .collect();
        assert_eq!(row.poles.len(), direct.len(), "order {}", row.order);
        for (p, (f, z)) in row.poles.iter().zip(&direct) {
            assert!((p.frequency_hz - f).abs() < 1e-9 * f, "order {}", row.order);
            assert!((p.damping_ratio - z).abs() < 1e-9, "order {}", row.order);
        }
    }
}

#[test]
fn on_exact_data_the_diagram_ends_at_the_true_order_with_the_exact_modes() {
    let markov = perturbed_markov(0.0);
    let hankel = era(10).decompose(&markov).unwrap();
    assert_eq!(hankel.max_order(), 10);
    // All min(40 x 5, 40 x 3) singular values, as a realization keeps them.
    let sigma = hankel.singular_values();
    assert_eq!(sigma.len(), 120);
    assert_eq!(
        sigma,
        era(10).realize(&markov).unwrap().hankel_singular_values
    );
    let diagram = StabilisationParams::default()
        .check()
        .unwrap()
        .diagram(&hankel, 10);
    let last = diagram.rows.last().unwrap();
    assert_eq!(last.order, 10);
    let found: Vec<f64> = last.poles.iter().map(|p| p.frequency_hz).collect();
    let truth = damped_frequencies(&five_dof());
    assert_eq!(found.len(), truth.len());
    for (f, t) in found.iter().zip(&truth) {
        assert!((f - t).abs() < 1e-8 * t, "{f} against {t}");
    }
}

#[test]
fn a_decomposition_realizes_up_to_its_rank_and_names_what_stops_it() {
    use fdi_era::EraError;
    use fdi_era::internals::random_stable_system;
    let u = [0.2, 0.7, 0.4, 0.9, 0.1, 0.5, 0.3, 0.8];
    // Order 6 with 3 x 3 blocks: a 9 x 6 and a 6 x 9 Hankel matrix, each of full rank 6.
    for (inputs, outputs) in [(2, 3), (3, 2)] {
        let truth = random_stable_system(6, inputs, outputs, &u).unwrap();
        let markov = truth.markov_parameters(10).unwrap();
        let hankel = three_blocks().decompose(&markov).unwrap();
        assert_eq!(hankel.max_order(), 6);
        let full = hankel.realize(6).unwrap();
        let back = full.markov_parameters(10).unwrap();
        assert!(back.relative_difference(&markov) < 1e-10, "{inputs} inputs");
        let (rows, columns) = (3 * outputs, 3 * inputs);
        match hankel.realize(10) {
            Err(EraError::OrderExceedsHankel {
                order: 10,
                rows: r,
                columns: c,
            }) => assert_eq!((r, c), (rows, columns)),
            other => panic!("{other:?}"),
        }
    }
    // Order 4 in a 9 x 6 Hankel matrix: 5 and 6 fit the matrix but not its rank.
    let truth = random_stable_system(4, 2, 3, &u).unwrap();
    let markov = truth.markov_parameters(10).unwrap();
    let hankel = three_blocks().decompose(&markov).unwrap();
    assert_eq!(hankel.max_order(), 4);
    assert!(matches!(
        hankel.realize(5),
        Err(EraError::OrderTooHigh {
            requested: 5,
            rank: 4
        })
    ));
}

/// ERA with 3 x 3 blocks (the order is the decomposition's caller's).
fn three_blocks() -> fdi_era::Era {
    EraParams {
        alpha: Some(3),
        beta: Some(3),
        stride: 1,
        order: OrderSelection::Fixed(1),
    }
    .check()
    .unwrap()
}
