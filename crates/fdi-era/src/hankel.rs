//! Block Hankel matrices of Markov parameters.

use faer::Mat;

use crate::markov::MarkovParameters;

/// The alpha x beta block Hankel matrix H(shift) whose block (i, j) is Y(i + j + 1 + shift).
///
/// H(0) and H(1) are the two matrices ERA needs; the caller guarantees that Y(alpha + beta - 1 +
/// shift) exists.
pub fn hankel(markov: &MarkovParameters, alpha: usize, beta: usize, shift: usize) -> Mat<f64> {
    hankel_strided(markov, alpha, beta, 1, shift)
}

/// The block Hankel matrix whose block (i, j) is Y(1 + (i + j) stride + shift): block rows and
/// columns `stride` samples apart. H(0) = P Q factors into the observability and
/// controllability matrices of A^stride, while H(1) = P A Q keeps the one-sample shift, so ERA
/// still finds A itself; a stride lets a Hankel matrix of a given size span many periods of a
/// slow mode in heavily oversampled data. The caller guarantees that
/// Y((alpha + beta - 2) stride + 1 + shift) exists.
pub fn hankel_strided(
    markov: &MarkovParameters,
    alpha: usize,
    beta: usize,
    stride: usize,
    shift: usize,
) -> Mat<f64> {
    let (m, r) = (markov.n_outputs(), markov.n_inputs());
    Mat::from_fn(alpha * m, beta * r, |row, col| {
        let (i, a) = (row / m, row % m);
        let (j, b) = (col / r, col % r);
        markov.get(1 + (i + j) * stride + shift)[(a, b)]
    })
}
