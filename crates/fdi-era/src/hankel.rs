//! Block Hankel matrices of Markov parameters.

use faer::Mat;

use crate::markov::MarkovParameters;

/// The alpha x beta block Hankel matrix H(shift) whose block (i, j) is Y(i + j + 1 + shift).
///
/// H(0) and H(1) are the two matrices ERA needs; the caller guarantees that Y(alpha + beta - 1 +
/// shift) exists.
pub fn hankel(markov: &MarkovParameters, alpha: usize, beta: usize, shift: usize) -> Mat<f64> {
    let (m, r) = (markov.n_outputs(), markov.n_inputs());
    Mat::from_fn(alpha * m, beta * r, |row, col| {
        let (i, a) = (row / m, row % m);
        let (j, b) = (col / r, col % r);
        markov.get(i + j + 1 + shift)[(a, b)]
    })
}
