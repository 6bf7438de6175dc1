//! The parts of an alignment that the recovery properties do not reach: the accessors, each
//! shape refused on its own, the block counts, the mode pairing's settings and errors, and
//! the modal scale of a mode no input drives.

use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use fdi_align::{AlignError, AlignParams, Aligner, AlignmentMethod, default_blocks};
use fdi_era::internals::random_stable_system;
use fdi_era::{ModeMatching, Realization};

const SYSTEM: [f64; 9] = [0.3, 0.6, 0.9, 0.1, 0.4, 0.75, 0.2, 0.55, 0.85];

fn modal() -> AlignParams {
    AlignParams {
        method: AlignmentMethod::Modal,
        ..AlignParams::default()
    }
}

/// A well-conditioned change of coordinates of order n.
fn coordinates(n: usize) -> (Mat<f64>, Mat<f64>) {
    let t = Mat::from_fn(n, n, |i, j| {
        if i == j {
            2.0 + 0.1 * i as f64
        } else {
            0.3 * ((i * 7 + j * 3) % 5) as f64 / 5.0
        }
    });
    let t_inv = t.partial_piv_lu().inverse();
    (t, t_inv)
}

#[test]
fn the_aligner_reports_its_reference_modes_and_settings() {
    let reference = random_stable_system(6, 2, 3, &SYSTEM).unwrap();
    let params = AlignParams {
        blocks: Some(7),
        ..AlignParams::default()
    };
    let aligner = Aligner::new(&reference, params).unwrap();
    assert_eq!(aligner.params(), &params);
    let want = reference.modes().unwrap();
    let got = aligner.reference_modes();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g.eigenvalue, w.eigenvalue);
    }
}

#[test]
fn each_dimension_that_differs_is_refused_alone() {
    let reference = random_stable_system(4, 2, 3, &SYSTEM).unwrap();
    let aligner = Aligner::new(&reference, AlignParams::default()).unwrap();
    for (inputs, outputs) in [(1, 3), (3, 3), (2, 2), (2, 4)] {
        let other = random_stable_system(4, inputs, outputs, &SYSTEM).unwrap();
        let err = aligner.align(&other).unwrap_err();
        assert!(
            matches!(err, AlignError::ShapeMismatch { expected: (4, 2, 3), found }
                if found == (4, inputs, outputs)),
            "{inputs} inputs, {outputs} outputs: {err}"
        );
    }
}

#[test]
fn the_default_blocks_give_twice_as_many_columns_as_states() {
    // max(n, ceil(2n / channels)), by hand.
    for (n, channels, blocks) in [
        (2, 1, 4),
        (3, 1, 6),
        (5, 2, 5),
        (6, 4, 6),
        (4, 3, 4),
        (1, 5, 1),
    ] {
        assert_eq!(
            default_blocks(n, channels),
            blocks,
            "n {n}, {channels} channels"
        );
    }
    // No channel counts as one.
    assert_eq!(default_blocks(3, 0), 6);
}

#[test]
fn too_few_blocks_for_the_states_are_refused_for_either_factor() {
    // One block of two channels spans two of three states: two inputs for Q, two outputs
    // (with three inputs) for P.
    let one_block = |method| AlignParams {
        method,
        blocks: Some(1),
        ..AlignParams::default()
    };
    for (method, what, inputs, outputs) in [
        (AlignmentMethod::Controllability, "inputs", 2, 3),
        (AlignmentMethod::Observability, "outputs", 3, 2),
    ] {
        let reference = random_stable_system(3, inputs, outputs, &SYSTEM).unwrap();
        let err = Aligner::new(&reference, one_block(method)).unwrap_err();
        assert!(
            matches!(
                err,
                AlignError::TooFewBlocks { blocks: 1, channels: 2, what: w, states: 3 } if w == what
            ),
            "{method:?}: {err}"
        );
    }
    // Two blocks suffice.
    let reference = random_stable_system(3, 2, 2, &SYSTEM).unwrap();
    let two = AlignParams {
        blocks: Some(2),
        ..AlignParams::default()
    };
    assert!(Aligner::new(&reference, two).is_ok());
}

#[test]
fn modal_pairing_takes_every_mode_whatever_its_consistency_setting() {
    // The consistency filter is for comparing modes, not for pairing them in an alignment:
    // with it at 0.999 the modes of this three-output system (MPC below that) still pair.
    let reference = random_stable_system(6, 2, 3, &SYSTEM).unwrap();
    let modes = reference.modes().unwrap();
    assert!(
        modes.iter().any(|m| m.mpc < 0.999),
        "the premise: a mode of MPC below 0.999"
    );
    let params = AlignParams {
        matching: ModeMatching {
            min_consistency: 0.999,
            ..ModeMatching::default()
        },
        ..modal()
    };
    let (t, t_inv) = coordinates(6);
    let moved = reference.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
    let aligner = Aligner::new(&reference, params).unwrap();
    let aligned = aligner.align(&moved).unwrap();
    // Measured 1.0e-15; allowed 1e-13.
    let err = (&aligned.realization.a - &aligner.reference().a).norm_max();
    assert!(err < 1e-13, "{err:e}");
}

/// Two lightly damped pairs at `f1` and `f2` (Hz, dt 0.01), B and C given.
fn two_pairs(f1: f64, f2: f64, b: [f64; 4], c: [[f64; 4]; 2]) -> Realization {
    let rotation = |f: f64| {
        let (s, co) = (2.0 * std::f64::consts::PI * f * 0.01).sin_cos();
        [[0.99 * co, 0.99 * s], [-0.99 * s, 0.99 * co]]
    };
    let (r1, r2) = (rotation(f1), rotation(f2));
    let a = Mat::from_fn(4, 4, |i, j| match (i / 2, j / 2) {
        (0, 0) => r1[i][j],
        (1, 1) => r2[i - 2][j - 2],
        _ => 0.0,
    });
    let b = Mat::from_fn(4, 1, |i, _| b[i]);
    let c = Mat::from_fn(2, 4, |i, j| c[i][j]);
    Realization::new(a, b, c, Mat::zeros(2, 1), 0.01).unwrap()
}

const C: [[f64; 4]; 2] = [[1.0, 0.5, -0.4, 0.8], [0.3, -1.0, 0.9, 0.2]];

#[test]
fn a_reference_mode_without_a_partner_is_named_one_based() {
    let reference = two_pairs(5.0, 12.0, [1.0, 0.5, 0.3, 0.7], C);
    // The 12 Hz mode has moved to 30 Hz: too far to pair (cost about 9 > 3.5).
    let other = two_pairs(5.0, 30.0, [1.0, 0.5, 0.3, 0.7], C);
    let err = Aligner::new(&reference, modal())
        .unwrap()
        .align(&other)
        .unwrap_err();
    assert!(
        matches!(err, AlignError::UnpairedMode { mode: 2, frequency_hz }
            if (frequency_hz - 12.0).abs() < 1e-9),
        "{err}"
    );
}

#[test]
fn a_mode_no_input_drives_is_scaled_by_its_shape_in_any_coordinates() {
    let reference = two_pairs(5.0, 12.0, [1.0, 0.5, 0.3, 0.7], C);
    let aligner = Aligner::new(&reference, modal()).unwrap();
    // The actuator no longer drives the 12 Hz mode: its input participation is zero exactly in
    // these coordinates and rounding in others. Either way its scale comes from C psi, so the
    // aligned realization does not depend on the coordinates it was given in; nor on the
    // units of B, since negligible is relative to the sizes of w and B. With B a million times
    // larger T's rows span a factor 1e6, and the agreement with it.
    let (t, t_inv) = coordinates(4);
    for (units, tol, tol_b) in [(1.0, 1e-13, 5e-15), (1e6, 1e-8, 5e-9)] {
        let mut undriven = two_pairs(5.0, 12.0, [1.0, 0.5, 0.0, 0.0], C);
        undriven.b = units * &undriven.b;
        let moved = undriven.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
        let first = aligner.align(&undriven).unwrap().realization;
        let second = aligner.align(&moved).unwrap().realization;
        for (name, x, y) in [("A", &first.a, &second.a), ("C", &first.c, &second.c)] {
            // Measured 1.2e-15 (A) and 7.7e-16 (C) in the first units, 7.7e-11 and 5.6e-16 in
            // the second. Scaled by conj(C psi), as it once was, C differed by 1.55.
            let err = (x - y).norm_max() / y.norm_max();
            assert!(err < tol, "B x {units:e}, {name}: {err:e}");
        }
        // Its aligned input column is zero, to the rounding of the coordinates (measured 5e-17
        // and 4.5e-11 of the largest entry).
        let b = &second.b;
        assert!(
            (b[(2, 0)].abs() + b[(3, 0)].abs()) / b.norm_max() < tol_b,
            "{b:?}"
        );
    }
    // A mode neither driven nor seen has no scale: no similarity reaches the reference.
    let invisible = two_pairs(
        5.0,
        12.0,
        [1.0, 0.5, 0.0, 0.0],
        [[1.0, 0.5, 0.0, 0.0], [0.3, -1.0, 0.0, 0.0]],
    );
    let err = aligner.align(&invisible).unwrap_err();
    assert!(
        matches!(err, AlignError::Singular { condition } if condition.is_infinite()),
        "{err}"
    );
    // So it is in other coordinates and units, where its shape is rounding (about 1e-11 of a
    // C of size 1e6) rather than zero: negligible is relative to the sizes of C and psi.
    let mut loud = invisible.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
    loud.c = 1e6 * &loud.c;
    let mut loud_reference = two_pairs(5.0, 12.0, [1.0, 0.5, 0.3, 0.7], C);
    loud_reference.c = 1e6 * &loud_reference.c;
    let aligner = Aligner::new(&loud_reference, modal()).unwrap();
    let err = aligner.align(&loud).unwrap_err();
    assert!(
        matches!(err, AlignError::Singular { condition } if condition.is_infinite()),
        "{err}"
    );
}
