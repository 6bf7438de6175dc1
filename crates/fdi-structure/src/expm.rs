//! The matrix exponential by scaling and squaring with Padé approximants.
//!
//! This is the algorithm of Higham, "The scaling and squaring method for the matrix
//! exponential revisited" (SIAM J. Matrix Anal. Appl. 26, 2005): the degree m of the diagonal
//! Padé approximant r_m is the smallest of 3, 5, 7, 9 whose backward-error bound theta_m covers
//! the 1-norm of the matrix; above theta_9 the matrix is scaled by 2^-s into the range of r_13,
//! and the result is squared s times. faer has no matrix exponential, and exact zero-order-hold
//! discretisation needs one.

use faer::prelude::*;
use faer::{Mat, MatRef};

use crate::error::{Result, StructureError};

/// Backward-error bounds theta_m for m = 3, 5, 7, 9, 13 (Higham 2005, Table 2.3).
const THETA: [(usize, f64); 5] = [
    (3, 1.495_585_217_958_292e-2),
    (5, 2.539_398_330_063_23e-1),
    (7, 9.504_178_996_162_932e-1),
    (9, 2.097_847_961_257_068),
    (13, 5.371_920_351_148_152),
];

const PADE_3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const PADE_5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const PADE_7: [f64; 8] = [
    17_297_280.0,
    8_648_640.0,
    1_995_840.0,
    277_200.0,
    25_200.0,
    1_512.0,
    56.0,
    1.0,
];
const PADE_9: [f64; 10] = [
    17_643_225_600.0,
    8_821_612_800.0,
    2_075_673_600.0,
    302_702_400.0,
    30_270_240.0,
    2_162_160.0,
    110_880.0,
    3_960.0,
    90.0,
    1.0,
];
const PADE_13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// Maximum absolute column sum.
fn norm_1(a: MatRef<'_, f64>) -> f64 {
    (0..a.ncols())
        .map(|j| a.col(j).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// exp(a) for a square matrix.
///
/// Returns an error if `a` is not square or holds non-finite values.
pub fn expm(a: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(StructureError::NotSquare {
            rows: n,
            cols: a.ncols(),
        });
    }
    if !a.is_all_finite() {
        return Err(StructureError::NonFinite(
            "the matrix exponential's argument",
        ));
    }
    let norm = norm_1(a);
    let identity = Mat::<f64>::identity(n, n);
    for &(m, theta) in &THETA[..4] {
        if norm <= theta {
            let coeffs: &[f64] = match m {
                3 => &PADE_3,
                5 => &PADE_5,
                7 => &PADE_7,
                _ => &PADE_9,
            };
            let a2 = a * a;
            let mut power = identity.clone();
            let mut u_even = Mat::<f64>::zeros(n, n);
            let mut v = Mat::<f64>::zeros(n, n);
            for k in 0..=m / 2 {
                v += coeffs[2 * k] * &power;
                u_even += coeffs[2 * k + 1] * &power;
                if k < m / 2 {
                    power = &power * &a2;
                }
            }
            let u = a * &u_even;
            return pade_quotient(&u, &v);
        }
    }
    // Degree 13 on a / 2^s.
    let s = (norm / THETA[4].1).log2().ceil().max(0.0) as i32;
    let scaled = 0.5f64.powi(s) * a;
    let a2 = &scaled * &scaled;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let powers = [&identity, &a2, &a4, &a6];
    let u = &scaled * &pade_13_half(1, powers);
    let v = pade_13_half(0, powers);
    let mut r = pade_quotient(&u, &v)?;
    for _ in 0..s {
        r = &r * &r;
    }
    if !r.is_all_finite() {
        return Err(StructureError::NonFinite("the matrix exponential"));
    }
    Ok(r)
}

/// Half of the degree-13 Padé approximant, from `[I, A2, A4, A6]`: with c_k = PADE_13[2 k +
/// parity], A6 (c6 A6 + c5 A4 + c4 A2) + c3 A6 + c2 A4 + c1 A2 + c0 I. The odd coefficients
/// (parity 1) give U before its factor A, the even ones (parity 0) V.
fn pade_13_half(parity: usize, [identity, a2, a4, a6]: [&Mat<f64>; 4]) -> Mat<f64> {
    let c = |k: usize| PADE_13[2 * k + parity];
    a6 * (c(6) * a6 + c(5) * a4 + c(4) * a2) + c(3) * a6 + c(2) * a4 + c(1) * a2 + c(0) * identity
}

/// r = (V - U)^-1 (V + U).
fn pade_quotient(u: &Mat<f64>, v: &Mat<f64>) -> Result<Mat<f64>> {
    let q = v - u;
    let p = v + u;
    let r = q.partial_piv_lu().solve(&p);
    if !r.is_all_finite() {
        return Err(StructureError::NonFinite("the matrix exponential"));
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: MatRef<'_, f64>, b: MatRef<'_, f64>, tol: f64) {
        let scale = b.norm_max().max(1.0);
        let err = (a - b).norm_max();
        assert!(
            err <= tol * scale,
            "error {err:e} > {tol:e} (scale {scale})"
        );
    }

    #[test]
    fn diagonal_matches_scalar_exponentials() {
        let d = [-3.0, -0.1, 0.0, 0.7, 2.5, 9.0];
        let a = Mat::from_fn(6, 6, |i, j| if i == j { d[i] } else { 0.0 });
        let e = expm(a.as_ref()).unwrap();
        let expected = Mat::from_fn(6, 6, |i, j| if i == j { d[i].exp() } else { 0.0 });
        close(e.as_ref(), expected.as_ref(), 1e-14);
    }

    #[test]
    fn nilpotent_is_a_finite_series() {
        // N^3 = 0, so exp(tN) = I + tN + t^2 N^2 / 2 exactly.
        for t in [0.01, 1.0, 30.0] {
            let n = Mat::from_fn(3, 3, |i, j| if j == i + 1 { t } else { 0.0 });
            let e = expm(n.as_ref()).unwrap();
            let expected = Mat::from_fn(3, 3, |i, j| match j as i64 - i as i64 {
                0 => 1.0,
                1 => t,
                2 => t * t / 2.0,
                _ => 0.0,
            });
            close(e.as_ref(), expected.as_ref(), 1e-13);
        }
    }

    #[test]
    fn rotation_generator_gives_a_rotation() {
        // Small angles use the low-degree approximants, large ones scaling and squaring.
        for theta in [1e-3, 0.2, 0.9, 2.0, 5.0, 40.0] {
            let g = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => -theta,
                (1, 0) => theta,
                _ => 0.0,
            });
            let e = expm(g.as_ref()).unwrap();
            let (s, c) = f64::sin_cos(theta);
            let expected = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 0) | (1, 1) => c,
                (0, 1) => -s,
                _ => s,
            });
            close(e.as_ref(), expected.as_ref(), 1e-13);
        }
    }

    #[test]
    fn non_finite_and_non_square_are_errors() {
        let mut a = Mat::<f64>::zeros(2, 2);
        a[(0, 1)] = f64::NAN;
        assert!(expm(a.as_ref()).is_err());
        assert!(expm(Mat::<f64>::zeros(2, 3).as_ref()).is_err());
    }
}
