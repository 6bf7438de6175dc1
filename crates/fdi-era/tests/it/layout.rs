//! The block Hankel matrices laid out by hand from Markov parameters whose entries name their
//! own position.

use faer::Mat;
use fdi_era::{MarkovParameters, hankel, hankel_strided};

/// Y0..Y(count - 1) of 2 outputs and 3 inputs whose entry (a, b) of Yk is 100 k + 10 a + b.
fn labelled(count: usize) -> MarkovParameters {
    let blocks = (0..count)
        .map(|k| Mat::from_fn(2, 3, |a, b| (100 * k + 10 * a + b) as f64))
        .collect();
    MarkovParameters::new(0.01, blocks).unwrap()
}

/// Asserts that block (i, j) of `h`, alpha x beta blocks of 2 x 3, is Y(index(i, j)).
fn assert_blocks(h: &Mat<f64>, alpha: usize, beta: usize, index: impl Fn(usize, usize) -> usize) {
    assert_eq!((h.nrows(), h.ncols()), (2 * alpha, 3 * beta));
    for i in 0..alpha {
        for j in 0..beta {
            for a in 0..2 {
                for b in 0..3 {
                    let want = (100 * index(i, j) + 10 * a + b) as f64;
                    assert_eq!(
                        h[(2 * i + a, 3 * j + b)],
                        want,
                        "block ({i}, {j}), ({a}, {b})"
                    );
                }
            }
        }
    }
}

#[test]
fn block_i_j_of_the_hankel_matrix_is_y_of_1_plus_i_plus_j_plus_the_shift() {
    let markov = labelled(9);
    assert_blocks(&hankel(&markov, 3, 4, 0), 3, 4, |i, j| 1 + i + j);
    assert_blocks(&hankel(&markov, 4, 3, 1), 4, 3, |i, j| 2 + i + j);
    assert!(!markov.is_empty());
    assert_eq!(markov.len(), 9);
}

#[test]
fn strided_blocks_are_stride_samples_apart() {
    // Stride 3, alpha 3, beta 2: H(1)'s last block is Y((3 + 2 - 2) 3 + 2) = Y11.
    let markov = labelled(12);
    assert_blocks(&hankel_strided(&markov, 3, 2, 3, 0), 3, 2, |i, j| {
        1 + 3 * (i + j)
    });
    assert_blocks(&hankel_strided(&markov, 3, 2, 3, 1), 3, 2, |i, j| {
        2 + 3 * (i + j)
    });
    assert_eq!(fdi_era::hankel_markov_count(3, 2, 3), markov.len());
}
