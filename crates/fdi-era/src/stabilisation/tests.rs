use faer::c64;

use super::*;

fn candidate(
    frequency_hz: f64,
    damping_ratio: f64,
    shape: &[f64],
    status: PoleStatus,
) -> Candidate {
    Candidate {
        pole: Pole {
            frequency_hz,
            damping_ratio,
            status,
        },
        shape: shape.iter().map(|&v| c64::new(v, 0.0)).collect(),
    }
}

fn settings() -> Stabilisation {
    StabilisationParams::default()
        .check()
        .unwrap_or_else(|e| unreachable!("{e}"))
}

#[test]
fn each_criterion_decides_its_own_part_of_the_status() {
    let s = settings();
    let below = [
        candidate(5.0, 0.02, &[1.0, 0.5], PoleStatus::Stable),
        candidate(9.0, 0.01, &[0.2, 1.0], PoleStatus::New),
    ];
    let status = |f, z, shape: &[f64]| s.status(&candidate(f, z, shape, PoleStatus::New), &below);
    // Frequency within 1 % of 5 Hz (0.8 %), damping within 5 % (4 %), same shape.
    assert_eq!(status(5.04, 0.0208, &[1.0, 0.5]), PoleStatus::Stable);
    // Damping 6 % off.
    assert_eq!(
        status(5.04, 0.0212, &[1.0, 0.5]),
        PoleStatus::FrequencyShape
    );
    // Shape MAC 0.5 / (1.25 * 1) = 0.4.
    assert_eq!(
        status(5.04, 0.0208, &[0.0, 1.0]),
        PoleStatus::FrequencyDamping
    );
    assert_eq!(status(5.04, 0.03, &[0.0, 1.0]), PoleStatus::Frequency);
    // 1.2 % from 5 Hz and far from 9 Hz.
    assert_eq!(status(5.06, 0.02, &[1.0, 0.5]), PoleStatus::New);
    // The nearest pole decides: 8.95 Hz is compared with 9 Hz, not 5 Hz.
    assert_eq!(status(8.95, 0.0101, &[0.2, 1.0]), PoleStatus::Stable);
    // A lower damping by the same relative amount counts as well.
    assert_eq!(status(4.97, 0.0192, &[1.0, 0.5]), PoleStatus::Stable);
}

#[test]
fn unphysical_poles_below_and_an_empty_order_below_give_new_poles() {
    let s = settings();
    let pole = candidate(5.0, 0.02, &[1.0], PoleStatus::New);
    assert_eq!(s.status(&pole, &[]), PoleStatus::New);
    let below = [candidate(5.0, 0.02, &[1.0], PoleStatus::Unphysical)];
    assert_eq!(s.status(&pole, &below), PoleStatus::New);
}

#[test]
fn tighter_criteria_are_applied() {
    let s = StabilisationParams {
        criteria: StabilityCriteria {
            frequency: 0.001,
            damping: 0.5,
            mac: 0.5,
        },
        ..StabilisationParams::default()
    }
    .check()
    .unwrap_or_else(|e| unreachable!("{e}"));
    let below = [candidate(5.0, 0.02, &[1.0, 0.5], PoleStatus::Stable)];
    let status = |f, z, shape: &[f64]| s.status(&candidate(f, z, shape, PoleStatus::New), &below);
    assert_eq!(status(5.004, 0.02, &[1.0, 0.5]), PoleStatus::Stable);
    assert_eq!(status(5.006, 0.02, &[1.0, 0.5]), PoleStatus::New);
    // 40 % off in damping and a MAC of 0.4 pass and fail the loose limits.
    assert_eq!(status(5.0, 0.028, &[1.0, 0.5]), PoleStatus::Stable);
    assert_eq!(status(5.0, 0.02, &[0.0, 1.0]), PoleStatus::FrequencyDamping);
}

#[test]
fn orders_span_twice_the_chosen_or_twenty_above_it_within_what_the_hankel_supports() {
    let s = settings();
    let evens = |top: usize| (1..=top / 2).map(|k| 2 * k).collect::<Vec<_>>();
    assert_eq!(s.orders(10, 100), evens(30));
    assert_eq!(s.orders(30, 100), evens(60));
    assert_eq!(s.orders(30, 45), evens(44));
    assert_eq!(s.orders(5, 1), Vec::<usize>::new());
    let capped = StabilisationParams {
        max_order: Some(9),
        step: Some(1),
        ..StabilisationParams::default()
    }
    .check()
    .unwrap_or_else(|e| unreachable!("{e}"));
    assert_eq!(capped.orders(10, 100), (1..=9).collect::<Vec<_>>());
    assert_eq!(capped.orders(10, 4), vec![1, 2, 3, 4]);
}

#[test]
fn bad_settings_are_named() {
    let refused = |p: StabilisationParams| match p.check() {
        Err(e) => e.to_string(),
        Ok(_) => unreachable!("{p:?} was accepted"),
    };
    let step = StabilisationParams {
        step: Some(0),
        ..StabilisationParams::default()
    };
    assert!(refused(step).contains("the stabilisation order step"));
    let top = StabilisationParams {
        max_order: Some(1),
        ..StabilisationParams::default()
    };
    assert!(refused(top).contains("highest order"));
    for (k, value) in [(0, 0.0), (1, 1.0), (2, f64::NAN), (0, -0.1)] {
        let mut criteria = StabilityCriteria::default();
        let name = ["frequency tolerance", "damping tolerance", "MAC limit"][k];
        match k {
            0 => criteria.frequency = value,
            1 => criteria.damping = value,
            _ => criteria.mac = value,
        }
        let p = StabilisationParams {
            criteria,
            ..StabilisationParams::default()
        };
        let text = refused(p);
        assert!(text.contains(name) && text.contains("(0, 1)"), "{text}");
    }
}

#[test]
fn the_highest_order_may_be_the_step_itself() {
    let one_row = StabilisationParams {
        max_order: Some(2),
        ..StabilisationParams::default()
    }
    .check()
    .unwrap_or_else(|e| unreachable!("{e}"));
    assert_eq!(one_row.orders(10, 100), vec![2]);
}

fn stored() -> StabilisationDiagram {
    let pole = |frequency_hz, damping_ratio| Pole {
        frequency_hz,
        damping_ratio,
        status: PoleStatus::New,
    };
    StabilisationDiagram {
        chosen_order: 4,
        criteria: StabilityCriteria::default(),
        rows: vec![
            OrderPoles {
                order: 2,
                poles: vec![pole(3.0, 0.02)],
                failed: false,
            },
            OrderPoles {
                order: 4,
                poles: vec![pole(3.0, 0.02), pole(7.0, 0.01)],
                failed: false,
            },
            OrderPoles {
                order: 6,
                poles: Vec::new(),
                failed: true,
            },
        ],
    }
}

#[test]
fn a_row_is_found_by_its_order() {
    let d = stored();
    assert_eq!(d.row(4).map(|r| r.poles.len()), Some(2));
    assert_eq!(d.row(2).map(|r| r.order), Some(2));
    assert!(d.row(3).is_none());
}

#[test]
fn a_stored_diagram_is_checked_for_order_and_real_poles() {
    assert_eq!(stored().check(), Ok(()));
    let refused = |edit: fn(&mut StabilisationDiagram), says: &str| {
        let mut d = stored();
        edit(&mut d);
        match d.check() {
            Err(e) => assert!(e.contains(says), "{e}"),
            Ok(()) => unreachable!("accepted: {d:?}"),
        }
    };
    refused(|d| d.rows.swap(1, 2), "do not increase");
    refused(|d| d.rows[1].order = 2, "do not increase");
    refused(
        |d| d.rows[2].poles = d.rows[0].poles.clone(),
        "failed but has poles",
    );
    refused(|d| d.rows[1].poles[1].frequency_hz = 0.0, "at 0 Hz");
    refused(
        |d| d.rows[1].poles[1].frequency_hz = f64::INFINITY,
        "at inf Hz",
    );
    refused(
        |d| d.rows[0].poles[0].damping_ratio = f64::NAN,
        "damping NaN",
    );
}

#[test]
fn each_criterion_holds_at_its_limit() {
    // Limits and values exact in binary: 1/4 in frequency, 1/2 in damping, a MAC of 1/2.
    let s = StabilisationParams {
        criteria: StabilityCriteria {
            frequency: 0.25,
            damping: 0.5,
            mac: 0.5,
        },
        ..StabilisationParams::default()
    }
    .check()
    .unwrap_or_else(|e| unreachable!("{e}"));
    let below = [candidate(4.0, 0.5, &[1.0, 0.0], PoleStatus::New)];
    let at_limits = candidate(5.0, 0.75, &[1.0, 1.0], PoleStatus::New);
    assert_eq!(s.status(&at_limits, &below), PoleStatus::Stable);
    let past = candidate(5.0 + 1e-9, 0.75, &[1.0, 1.0], PoleStatus::New);
    assert_eq!(s.status(&past, &below), PoleStatus::New);
}

#[test]
fn a_growing_pole_is_unphysical() {
    use crate::MarkovParameters;
    use crate::era::EraParams;
    use crate::realization::Realization;
    use faer::Mat;
    // Two pairs in modal form: radius 0.9 at 0.5 rad/sample, radius 1.02 at 1.3 rad/sample.
    let mut a = Mat::<f64>::zeros(4, 4);
    for (k, (rho, theta)) in [(0.9f64, 0.5f64), (1.02, 1.3)].into_iter().enumerate() {
        let (sin, cos) = theta.sin_cos();
        a[(2 * k, 2 * k)] = rho * cos;
        a[(2 * k, 2 * k + 1)] = -rho * sin;
        a[(2 * k + 1, 2 * k)] = rho * sin;
        a[(2 * k + 1, 2 * k + 1)] = rho * cos;
    }
    let b = Mat::from_fn(4, 2, |i, j| {
        [[1.0, 0.3], [0.2, -0.5], [0.7, 0.1], [-0.4, 0.9]][i][j]
    });
    let c = Mat::from_fn(2, 4, |i, j| {
        [[0.8, -0.2, 0.5, 0.3], [0.1, 0.6, -0.7, 0.4]][i][j]
    });
    let truth =
        Realization::new(a, b, c, Mat::zeros(2, 2), 0.01).unwrap_or_else(|e| unreachable!("{e}"));
    let markov: MarkovParameters = truth
        .markov_parameters(14)
        .unwrap_or_else(|e| unreachable!("{e}"));
    let era = EraParams {
        alpha: Some(6),
        beta: Some(6),
        ..EraParams::default()
    }
    .check()
    .unwrap_or_else(|e| unreachable!("{e}"));
    let hankel = era
        .decompose(&markov)
        .unwrap_or_else(|e| unreachable!("{e}"));
    let diagram = StabilisationParams {
        max_order: Some(4),
        ..StabilisationParams::default()
    }
    .check()
    .unwrap_or_else(|e| unreachable!("{e}"))
    .diagram(&hankel, 4);
    let row = diagram.row(4).unwrap_or_else(|| unreachable!("no order 4"));
    let two_pi = 2.0 * std::f64::consts::PI;
    let status_at = |theta: f64| {
        let f = theta / (two_pi * 0.01);
        row.poles
            .iter()
            .find(|p| (p.frequency_hz - f).abs() < 1e-6 * f)
            .map(|p| p.status)
    };
    assert_eq!(status_at(1.3), Some(PoleStatus::Unphysical));
    assert_ne!(status_at(0.5), Some(PoleStatus::Unphysical));
    assert!(status_at(0.5).is_some());
}
