//! Symmetric matrices made exactly so: sums and products of symmetric matrices come out a
//! little unsymmetric by rounding, and the self-adjoint solvers read one triangle only.

use faer::{Mat, MatRef};

/// The symmetric part (A + A') / 2 of the square matrix `a`.
pub(crate) fn symmetric_part(a: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}
