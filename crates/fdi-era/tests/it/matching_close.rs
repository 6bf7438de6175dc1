//! Mode pairing on close modes, against pairings known by construction: each current mode is
//! built from one reference mode (its shape), so the right partner is known whatever the
//! frequencies do. The costs quoted are hand computations of |ln(f / f_ref)| / 0.1 + (1 - MAC)
//! with the default settings (frequency_scale 0.1, mac_weight 1, max_cost 3.5).

use faer::c64;
use fdi_era::{Mode, ModeMatching};

/// A stable, oscillatory mode at `f` Hz with a real `shape` and the given EMAC and MPC.
fn mode(f: f64, shape: &[f64], emac: Option<f64>, mpc: f64) -> Mode {
    let dt = 0.01;
    let (zeta, two_pi) = (0.02f64, 2.0 * std::f64::consts::PI);
    let wn = two_pi * f / (1.0 - zeta * zeta).sqrt();
    let pole = c64::new(-zeta * wn, two_pi * f);
    let eigenvalue = (pole * dt).exp();
    Mode {
        eigenvalue,
        pole,
        frequency_hz: f,
        natural_frequency_hz: wn / two_pi,
        damping_ratio: zeta,
        oscillatory: true,
        stable: true,
        shape: shape.iter().map(|x| c64::new(*x, 0.0)).collect(),
        participation: vec![c64::new(1.0, 0.0)],
        mpc,
        emac_output: emac.map(f64::sqrt),
        emac_input: emac.map(f64::sqrt),
        emac,
        contribution: 1.0,
    }
}

fn clean(f: f64, shape: &[f64]) -> Mode {
    mode(f, shape, Some(0.95), 0.99)
}

/// Three mutually orthogonal shapes (MAC 0 between any two).
const S1: [f64; 3] = [1.0, 1.0, 0.0];
const S2: [f64; 3] = [1.0, -1.0, 0.0];
const S3: [f64; 3] = [0.0, 0.0, 1.0];

#[test]
fn close_modes_that_cross_are_paired_by_shape() {
    let m = ModeMatching::default();
    // Reference pairs 2 % and 3 % apart; the current modes moved towards each other and
    // crossed, and are listed in descending frequency.
    for (f_a, f_b, x, y) in [
        (10.0, 10.2, 10.15, 10.05),
        (10.0, 10.3, 10.25, 10.05),
        (20.0, 20.2, 20.12, 20.04),
    ] {
        let reference = [clean(f_a, &S1), clean(f_b, &S2)];
        // x carries shape S1 (so it is mode A), y carries S2 (mode B), x above y.
        let current = [clean(x, &S1), clean(y, &S2)];
        assert_eq!(
            m.pair(&reference, &current),
            vec![Some(0), Some(1)],
            "{f_a} / {f_b}"
        );
        // Listed the other way round, the indices follow.
        let swapped = [clean(y, &S2), clean(x, &S1)];
        assert_eq!(m.pair(&reference, &swapped), vec![Some(1), Some(0)]);
    }
    // The hand-computed costs of the first case: the right pairs cost only their frequency
    // distance, the crossed ones theirs plus 1 for MAC 0; by frequency alone the crossed
    // pairing (0.0499 + 0.0491 = 0.099) would beat the right one (0.1489 + 0.1482 = 0.297).
    let (a, b) = (clean(10.0, &S1), clean(10.2, &S2));
    let (x, y) = (clean(10.15, &S1), clean(10.05, &S2));
    for (r, c, want) in [
        (&a, &x, 0.148_886_124_937_507_77),
        (&b, &y, 0.148_150_857_851_404_64),
        (&a, &y, 1.049_875_415_110_392),
        (&b, &x, 1.049_140_148_024_289_5),
    ] {
        let got = m.cost(r, c);
        // Measured: at most 2.2e-16.
        assert!((got - want).abs() < 1e-14, "{got} vs {want}");
    }
}

#[test]
fn partial_similarity_of_shapes_is_weighed_against_frequency() {
    // MAC 0.5 between [1, 0] and [1, 1]: the shape term is 0.5.
    let m = ModeMatching::default();
    let r = clean(10.0, &[1.0, 0.0]);
    let c = clean(10.0, &[1.0, 1.0]);
    // Measured exact; allowed 1e-14 (about 50 eps).
    assert!((m.cost(&r, &c) - 0.5).abs() < 1e-14);
    // A mode 1 % off in frequency with the reference's shape (cost 0.0995) beats one on the
    // frequency with MAC 0.5 (cost 0.5).
    let reference = [r];
    let current = [c, clean(10.1, &[1.0, 0.0])];
    assert_eq!(m.pair(&reference, &current), vec![Some(1)]);
}

#[test]
fn a_missing_mode_is_not_paired_with_a_distant_spurious_one() {
    let m = ModeMatching::default();
    let reference = [clean(5.0, &S3), clean(10.0, &S1), clean(10.2, &S2)];
    // Mode A (10 Hz) is gone; a spurious mode at 14 Hz has half its shape: cost
    // ln(1.4) / 0.1 + 0.5 = 3.865 > 3.5, so it is not made.
    let spurious = [1.0, 1.0, 2.0f64.sqrt()];
    let current = [clean(14.0, &spurious), clean(10.21, &S2), clean(5.01, &S3)];
    let c = m.cost(&reference[1], &current[0]);
    // Measured 4.4e-16 off the hand value; allowed 2e-14.
    assert!((c - 3.864_722_366_212_129).abs() < 2e-14, "{c}");
    assert_eq!(m.pair(&reference, &current), vec![Some(2), None, Some(1)]);
    // With the limit raised above that cost the pair is made.
    let loose = ModeMatching {
        max_cost: 4.0,
        ..ModeMatching::default()
    };
    assert_eq!(
        loose.pair(&reference, &current),
        vec![Some(2), Some(0), Some(1)]
    );
    // Nothing left to pair with: the closest-frequency candidate of another mode is taken
    // only when it is cheaper than a miss (S2 at 10.21 for A: 0.21 + 1 < 3.5, but B takes it).
    let only_b = [clean(10.21, &S2)];
    assert_eq!(m.pair(&reference, &only_b), vec![None, None, Some(0)]);
}

#[test]
fn inconsistent_candidates_are_skipped_and_indices_still_point_into_the_list() {
    let m = ModeMatching {
        min_consistency: 0.8,
        ..ModeMatching::default()
    };
    let reference = [clean(10.0, &S1)];
    // The exact partner has MPC 0.5 and is skipped; the next one (1 % off, same shape) is
    // taken, at index 2.
    let current = [
        clean(30.0, &S3),
        mode(10.0, &S1, Some(0.95), 0.5),
        clean(10.1, &S1),
    ];
    assert_eq!(m.pair(&reference, &current), vec![Some(2)]);
    assert_eq!(
        ModeMatching::default().pair(&reference, &current),
        vec![Some(1)]
    );
}

#[test]
fn only_consistent_oscillatory_stable_reference_modes_are_compared() {
    let m = ModeMatching::default();
    let mut real = clean(3.0, &S1);
    real.oscillatory = false;
    let mut unstable = clean(4.0, &S1);
    unstable.stable = false;
    let reference = [
        clean(1.0, &S1),                  // 0: kept
        mode(2.0, &S1, Some(0.3), 0.99),  // 1: EMAC 0.3 < 0.5
        mode(2.5, &S1, None, 0.4),        // 2: MPC 0.4 < 0.5
        real,                             // 3: not oscillatory
        unstable,                         // 4: unstable
        mode(5.0, &S1, Some(0.5), 0.5),   // 5: on the limits: kept
        mode(6.0, &S1, None, 0.9),        // 6: no EMAC, MPC fine: kept
        mode(7.0, &S1, Some(0.49), 0.99), // 7: just below
    ];
    assert_eq!(m.slots(&reference), vec![0, 5, 6]);
    let strict = ModeMatching {
        min_reference_consistency: 0.9,
        ..m
    };
    assert_eq!(strict.slots(&reference), vec![0, 6]);
    let open = ModeMatching {
        min_reference_consistency: 0.0,
        ..m
    };
    assert_eq!(open.slots(&reference), vec![0, 1, 2, 5, 6, 7]);
}
