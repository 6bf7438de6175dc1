//! The small linear-algebra steps of an alignment: right division by Q, the pseudo-inverse with
//! its condition number, the condition and the inverse of T.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};

use crate::error::{AlignError, Result};

/// X = Y Q^+: the least-squares solution of X Q = Y. For a wide Q of full row rank it comes
/// from the Householder QR factorisation of Q' (a few times cheaper than an SVD); otherwise,
/// and when Q is numerically rank deficient (see [`qr_suffices`]), from the SVD
/// pseudo-inverse, without which the least-squares solution is not defined.
pub(crate) fn right_divide(y: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let (n, cols) = (q.nrows(), q.ncols());
    if cols >= n {
        let qr = q.transpose().qr();
        let r = qr.R();
        let diagonal: Vec<f64> = (0..n).map(|i| r[(i, i)].abs()).collect();
        if qr_suffices(&diagonal) {
            let x = faer::linalg::solvers::SolveLstsq::solve_lstsq(&qr, y.transpose());
            return Ok(x.transpose().to_owned());
        }
    }
    let (q_pinv, _) = pinv(q)?;
    Ok(y * &q_pinv)
}

/// The span of R's diagonal (|r_ii|) below which the QR solution is trusted.
const QR_SPAN: f64 = 1e12;

/// Whether a QR factor whose diagonal magnitudes are `diagonal` solves the least-squares
/// problem reliably: they span less than [`QR_SPAN`] (a zero pivot spans infinitely).
fn qr_suffices(diagonal: &[f64]) -> bool {
    let (big, small) = diagonal
        .iter()
        .fold((0.0f64, f64::INFINITY), |(b, s), d| (b.max(*d), s.min(*d)));
    // A zero pivot gives inf (or NaN when all are zero), neither below the span.
    big / small < QR_SPAN
}

/// Moore-Penrose pseudo-inverse from faer's thin SVD, and the condition number (largest over
/// smallest singular value).
pub(crate) fn pinv(m: MatRef<'_, f64>) -> Result<(Mat<f64>, f64)> {
    let svd = m
        .thin_svd()
        .map_err(|_| AlignError::Decomposition("the SVD for a pseudo-inverse"))?;
    let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let largest = s.first().copied().unwrap_or(0.0);
    let tol = largest * m.nrows().max(m.ncols()) as f64 * f64::EPSILON;
    let k = s.len();
    let u = svd.U();
    let v = svd.V();
    let scaled = Mat::from_fn(v.nrows(), k, |i, j| {
        if s[j] > tol { v[(i, j)] / s[j] } else { 0.0 }
    });
    let p = &scaled * u.transpose();
    let smallest = s.last().copied().unwrap_or(0.0);
    let cond = if smallest > 0.0 {
        largest / smallest
    } else {
        f64::INFINITY
    };
    if !p.is_all_finite() {
        return Err(AlignError::Singular { condition: cond });
    }
    Ok((p, cond))
}

/// The 2-norm condition number of a square matrix.
pub fn condition(t: MatRef<'_, f64>) -> Result<f64> {
    let s = t
        .singular_values()
        .map_err(|_| AlignError::Decomposition("the SVD of T"))?;
    let (largest, smallest) = (
        s.first().copied().unwrap_or(0.0),
        s.last().copied().unwrap_or(0.0),
    );
    Ok(if smallest > 0.0 && largest.is_finite() {
        largest / smallest
    } else {
        f64::INFINITY
    })
}

pub(crate) fn invert(t: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let inv = t.partial_piv_lu().inverse();
    if inv.is_all_finite() {
        Ok(inv)
    } else {
        Err(AlignError::Singular {
            condition: f64::INFINITY,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diagonal(entries: &[f64]) -> Mat<f64> {
        Mat::from_fn(entries.len(), entries.len(), |i, j| {
            if i == j { entries[i] } else { 0.0 }
        })
    }

    #[test]
    fn the_qr_solution_is_trusted_below_a_span_of_1e12() {
        assert!(qr_suffices(&[1.0, 1.0]));
        assert!(qr_suffices(&[1e12f64.next_down(), 1.0]));
        assert!(!qr_suffices(&[1e12, 1.0]));
        // A large span of small values: the ratio decides, not the product or the remainder.
        assert!(!qr_suffices(&[1e6, 1e-7]));
        assert!(!qr_suffices(&[1.0, 0.0]));
        assert!(!qr_suffices(&[0.0, 0.0]));
    }

    #[test]
    fn right_division_is_the_least_squares_solution_for_any_shape_and_rank() {
        // Wide, full row rank: X Q = Y solved exactly when Y = X0 Q.
        let q = Mat::from_fn(2, 3, |i, j| [[1.0, 2.0, 0.0], [0.0, 1.0, 3.0]][i][j]);
        let x0 = Mat::from_fn(1, 2, |_, j| [2.0, -1.0][j]);
        let x = right_divide((&x0 * &q).as_ref(), q.as_ref()).unwrap();
        // Measured 4.4e-16.
        assert!((&x - &x0).norm_max() < 1e-14, "{x:?}");
        // Rank deficient: Q = [1 0 0; 1 0 0], Y = [2 0 0] has the minimum-norm solution [1 1].
        let q = Mat::from_fn(2, 3, |_, j| if j == 0 { 1.0 } else { 0.0 });
        let y = Mat::from_fn(1, 3, |_, j| if j == 0 { 2.0 } else { 0.0 });
        let x = right_divide(y.as_ref(), q.as_ref()).unwrap();
        assert!(
            (x[(0, 0)] - 1.0).abs() < 1e-14 && (x[(0, 1)] - 1.0).abs() < 1e-14,
            "{x:?}"
        );
        // Tall (fewer columns than rows): Q = [1; 1], Y = [2] gives [1 1].
        let q = Mat::from_fn(2, 1, |_, _| 1.0);
        let y = Mat::from_fn(1, 1, |_, _| 2.0);
        let x = right_divide(y.as_ref(), q.as_ref()).unwrap();
        assert!(
            (x[(0, 0)] - 1.0).abs() < 1e-14 && (x[(0, 1)] - 1.0).abs() < 1e-14,
            "{x:?}"
        );
    }

    #[test]
    fn the_pseudo_inverse_drops_singular_values_up_to_size_times_epsilon() {
        // 8 x 8: the cut is 8 eps of the largest, a power of two; a diagonal matrix's singular
        // values are its entries, exactly.
        let eps = f64::EPSILON;
        for (last, kept) in [(8.0 * eps, false), (3.0 * eps, false), (16.0 * eps, true)] {
            let mut entries = [1.0; 8];
            entries[7] = last;
            let (p, cond) = pinv(diagonal(&entries).as_ref()).unwrap();
            let want = if kept { 1.0 / last } else { 0.0 };
            assert_eq!(p[(7, 7)], want, "last singular value {last:e}");
            assert_eq!(p[(0, 0)], 1.0);
            assert_eq!(cond, 1.0 / last);
        }
        // The condition is the largest over the smallest singular value.
        let (_, cond) = pinv(diagonal(&[4.0, 2.0]).as_ref()).unwrap();
        assert_eq!(cond, 2.0);
        // Nothing to invert: the pseudo-inverse is zero and the condition infinite, not NaN.
        let (p, cond) = pinv(Mat::<f64>::zeros(3, 2).as_ref()).unwrap();
        assert_eq!(p.norm_max(), 0.0);
        assert_eq!(cond, f64::INFINITY);
    }

    #[test]
    fn a_zero_transform_is_infinitely_ill_conditioned() {
        assert_eq!(
            condition(Mat::<f64>::zeros(2, 2).as_ref()).unwrap(),
            f64::INFINITY
        );
        assert_eq!(condition(diagonal(&[4.0, 2.0]).as_ref()).unwrap(), 2.0);
    }
}
