//! A realization's matrices: finiteness, the strided controllability and observability
//! matrices by closed form, and its serialised form.

use faer::Mat;
use fdi_era::{EraError, Realization};

/// A diagonal A (poles 0.9, -0.5 and 0.3) with 2 inputs and 2 outputs: A^k B and C A^k are
/// the rows and columns of B and C times the poles' powers.
const POLES: [f64; 3] = [0.9, -0.5, 0.3];

fn diagonal_system() -> Realization {
    let a = Mat::from_fn(3, 3, |i, j| if i == j { POLES[i] } else { 0.0 });
    let b = Mat::from_fn(3, 2, |i, j| [[1.0, 2.0], [0.0, 1.0], [3.0, -1.0]][i][j]);
    let c = Mat::from_fn(2, 3, |i, j| [[1.0, -2.0, 0.5], [0.0, 4.0, 1.0]][i][j]);
    Realization::new(a, b, c, Mat::zeros(2, 2), 0.01).unwrap()
}

#[test]
fn any_non_finite_matrix_is_refused() {
    let s = diagonal_system();
    for which in 0..4 {
        let mut m = [s.a.clone(), s.b.clone(), s.c.clone(), s.d.clone()];
        m[which][(0, 0)] = f64::NAN;
        let [a, b, c, d] = m;
        let err = Realization::new(a, b, c, d, 0.01).unwrap_err();
        assert!(
            matches!(err, EraError::NumericalFailure("the realization")),
            "matrix {which}: {err}"
        );
    }
}

#[test]
fn strided_controllability_and_observability_are_powers_of_the_poles() {
    let s = diagonal_system();
    for (blocks, stride) in [(3, 1), (4, 2), (2, 5)] {
        let q = if stride == 1 {
            s.controllability(blocks)
        } else {
            s.controllability_strided(blocks, stride)
        };
        assert_eq!((q.nrows(), q.ncols()), (3, 2 * blocks));
        let p = if stride == 1 {
            s.observability(blocks)
        } else {
            s.observability_strided(blocks, stride)
        };
        assert_eq!((p.nrows(), p.ncols()), (2 * blocks, 3));
        for k in 0..blocks {
            let power = |i: usize| POLES[i].powi((k * stride) as i32);
            for i in 0..3 {
                for j in 0..2 {
                    let want = power(i) * s.b[(i, j)];
                    assert!((q[(i, 2 * k + j)] - want).abs() < 1e-15, "Q {k} ({i}, {j})");
                    let want = s.c[(j, i)] * power(i);
                    assert!((p[(2 * k + j, i)] - want).abs() < 1e-15, "P {k} ({j}, {i})");
                }
            }
        }
    }
}

#[test]
fn a_realization_reads_back_as_written_and_an_old_file_has_stride_one() {
    let mut s = diagonal_system();
    s.hankel_singular_values = vec![3.0, 2.0, 0.5];
    s.emac_blocks = Some(fdi_era::EmacBlocks {
        alpha: 4,
        beta: 5,
        stride: 3,
        observability_last: Mat::from_fn(2, 3, |i, j| (i + 2 * j) as f64 - 1.5),
        controllability_last: Mat::from_fn(3, 2, |i, j| 0.25 * (i * j) as f64),
    });
    let text = toml::to_string(&s).unwrap();
    // Row-major nested arrays.
    assert!(
        text.contains("c = [[1.0, -2.0, 0.5], [0.0, 4.0, 1.0]]"),
        "{text}"
    );
    let back: Realization = toml::from_str(&text).unwrap();
    assert_eq!(back.a, s.a);
    assert_eq!(back.b, s.b);
    assert_eq!(back.c, s.c);
    assert_eq!((&back.d, back.dt), (&s.d, s.dt));
    assert_eq!(back.hankel_singular_values, s.hankel_singular_values);
    let (e, want) = (back.emac_blocks.unwrap(), s.emac_blocks.as_ref().unwrap());
    assert_eq!((e.alpha, e.beta, e.stride), (4, 5, 3));
    assert_eq!(e.observability_last, want.observability_last);
    assert_eq!(e.controllability_last, want.controllability_last);
    // Files written before the stride existed took consecutive blocks.
    let old = text.replace("stride = 3\n", "");
    assert_ne!(old, text);
    let back: Realization = toml::from_str(&old).unwrap();
    assert_eq!(back.emac_blocks.unwrap().stride, 1);
    // A ragged matrix is refused, naming its row (1-based) and the lengths.
    let ragged = text.replace(
        "c = [[1.0, -2.0, 0.5], [0.0, 4.0, 1.0]]",
        "c = [[1.0, -2.0, 0.5], [0.0, 4.0]]",
    );
    let err = toml::from_str::<Realization>(&ragged)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("matrix row 2 has 2 entries, expected 3"),
        "{err}"
    );
}

#[test]
fn a_similarity_transform_moves_every_factor_and_keeps_the_markov_parameters() {
    let mut s = diagonal_system();
    s.emac_blocks = Some(fdi_era::EmacBlocks {
        alpha: 4,
        beta: 5,
        stride: 2,
        observability_last: Mat::from_fn(2, 3, |i, j| (i + 2 * j) as f64 - 1.5),
        controllability_last: Mat::from_fn(3, 2, |i, j| 0.25 * (i + j) as f64 + 0.5),
    });
    // T and its inverse by hand.
    let t = Mat::from_fn(3, 3, |i, j| {
        [[2.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 4.0]][i][j]
    });
    let t_inv = Mat::from_fn(3, 3, |i, j| {
        [[0.5, -0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.25]][i][j]
    });
    let moved = s.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
    // B' = T B: row 0 is 2 B0 + B1.
    assert_eq!(moved.b[(0, 0)], 2.0 * s.b[(0, 0)] + s.b[(1, 0)]);
    assert_eq!(moved.b[(2, 1)], 4.0 * s.b[(2, 1)]);
    // C' = C T^-1: column 1 is -0.5 C0 + C1.
    assert_eq!(moved.c[(1, 1)], -0.5 * s.c[(1, 0)] + s.c[(1, 1)]);
    let (e, e0) = (
        moved.emac_blocks.as_ref().unwrap(),
        s.emac_blocks.as_ref().unwrap(),
    );
    assert_eq!(
        e.controllability_last[(0, 1)],
        2.0 * e0.controllability_last[(0, 1)] + e0.controllability_last[(1, 1)]
    );
    assert_eq!(
        e.observability_last[(1, 2)],
        0.25 * e0.observability_last[(1, 2)]
    );
    assert_eq!((e.alpha, e.beta, e.stride), (4, 5, 2));
    // What does not depend on coordinates does not change.
    let (before, after) = (
        s.markov_parameters(8).unwrap(),
        moved.markov_parameters(8).unwrap(),
    );
    assert!(after.relative_difference(&before) < 1e-15);
    let product = |e: &fdi_era::EmacBlocks| &e.observability_last * &e.controllability_last;
    assert!((product(e) - product(e0)).norm_max() < 1e-14);
    // A transform of the wrong size is refused, naming which.
    let wrong = Mat::<f64>::identity(2, 2);
    let err = s.similarity(t.as_ref(), wrong.as_ref()).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::ShapeMismatch {
                what: "the inverse similarity transform",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn sample_intervals_agree_to_a_millionth_of_their_size() {
    use fdi_era::same_interval;
    for dt in [1.0, 1e-3, 50.0] {
        assert!(same_interval(dt * (1.0 + 5e-7), dt), "{dt}");
        assert!(!same_interval(dt * (1.0 + 2e-6), dt), "{dt}");
        assert!(!same_interval(dt * (1.0 - 2e-6), dt), "{dt}");
    }
}

#[test]
fn markov_parameters_read_back_as_written() {
    let markov = diagonal_system().markov_parameters(4).unwrap();
    let text = toml::to_string(&markov).unwrap();
    let back: fdi_era::MarkovParameters = toml::from_str(&text).unwrap();
    assert_eq!((back.len(), back.dt()), (4, 0.01));
    for k in 0..4 {
        assert_eq!(back.get(k), markov.get(k), "Y{k}");
    }
    // Y1 = C B, written row-major.
    let first = markov.get(1);
    let row = format!("[{:?}, {:?}]", first[(0, 0)], first[(0, 1)]);
    assert!(text.contains(&row), "{row} in {text}");
    let ragged = text.replacen(&row, &format!("[{:?}]", first[(0, 0)]), 1);
    let err = toml::from_str::<fdi_era::MarkovParameters>(&ragged)
        .unwrap_err()
        .to_string();
    // The first row sets the length the others must have.
    assert!(
        err.contains("matrix row 2 has 2 entries, expected 1"),
        "{err}"
    );
}

#[test]
fn a_modes_shape_peaks_at_one_and_keeps_its_residue() {
    // Real poles, so each mode's residue is C's column times B's row for its pole: its shape
    // is that column over its largest entry, its participation the row times that entry.
    let s = diagonal_system();
    let modes = s.modes().unwrap();
    assert_eq!(modes.len(), 3);
    for mode in &modes {
        let p = POLES
            .iter()
            .position(|q| (mode.eigenvalue.re - q).abs() < 1e-14)
            .unwrap();
        let peak = mode.shape.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!(
            (peak - 1.0).abs() < 1e-15,
            "pole {}: {:?}",
            POLES[p],
            mode.shape
        );
        for i in 0..2 {
            for j in 0..2 {
                let residue = mode.shape[i] * mode.participation[j];
                let want = s.c[(i, p)] * s.b[(p, j)];
                assert!((residue.re - want).abs() < 1e-14 && residue.im.abs() < 1e-14);
            }
        }
    }
    // The pole -0.5's column of C is (-2, 4): the shape is (-0.5, 1), B's row (0, 1) times 4.
    let m = modes.iter().find(|m| m.eigenvalue.re < 0.0).unwrap();
    assert!((m.shape[0].re + 0.5).abs() < 1e-14 && (m.shape[1].re - 1.0).abs() < 1e-14);
    assert!((m.participation[1].re - 4.0).abs() < 1e-14);
    // A mode no sensor sees has a zero shape, not 0/0.
    let mut blind = diagonal_system();
    blind.c[(0, 2)] = 0.0;
    blind.c[(1, 2)] = 0.0;
    let modes = blind.modes().unwrap();
    let unseen = modes
        .iter()
        .find(|m| (m.eigenvalue.re - 0.3).abs() < 1e-14)
        .unwrap();
    assert_eq!(unseen.shape, vec![faer::c64::new(0.0, 0.0); 2]);
}
