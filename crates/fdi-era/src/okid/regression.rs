//! The OKID least-squares regression: normal equations from lagged correlations, the QR
//! and truncated-SVD solvers, and residuals.

use faer::prelude::*;
use faer::{Mat, MatRef, Side};

use crate::error::{EraError, Result};
use crate::record::Record;

/// Condition estimates above this are reported as rank deficiency (normal equations).
const MAX_CONDITION_NORMAL: f64 = 1e12;
/// Same for the QR solver, whose estimate is not squared.
const MAX_CONDITION_QR: f64 = 1e10;
/// Scaled normal equations above this condition are solved direction by direction, with the
/// directions no output can tell from noise set aside (see [`super::spectral`]); white-noise
/// records stay far below it, band-limited and swept inputs can go far above it.
const SIGNIFICANCE_CONDITION: f64 = 1e8;
/// Power and inverse iterations of the condition estimate.
const CONDITION_ITERATIONS: usize = 16;
/// The truncated solve keeps singular values of the column-scaled regressor above this fraction
/// of the largest. Noise-free records put their null directions at about 1e-15 and their
/// weakest genuine ones far above 1e-9 (tests/it/exact.rs measures both); anything the
/// Cholesky solve accepts (ratio below 1e6) is kept, so the two solvers agree where both work.
const TRUNCATION: f64 = 1e-10;

/// Samples as columns: v(k) = [u(k); y(k)] / scale, a w x N matrix with contiguous columns.
pub(super) fn stacked(record: &Record<'_>, scales: &[f64]) -> Mat<f64> {
    let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
    let channel = |c: usize| {
        if c < r {
            record.inputs.col(c)
        } else {
            record.outputs.col(c - r)
        }
    };
    // Records are column-major in practice: read the channels as slices.
    let owned: Vec<Vec<f64>> = (0..r + m)
        .map(|c| match channel(c).try_as_col_major() {
            Some(_) => Vec::new(),
            None => channel(c).iter().copied().collect(),
        })
        .collect();
    let slices: Vec<&[f64]> = (0..r + m)
        .map(|c| match channel(c).try_as_col_major() {
            Some(col) => col.as_slice(),
            None => owned[c].as_slice(),
        })
        .collect();
    let inv: Vec<f64> = scales.iter().map(|s| 1.0 / s).collect();
    Mat::from_fn(r + m, n, |c, k| slices[c][k] * inv[c])
}

/// The normal equations G X = R of the regression, with G (q x q) and R (q x m).
///
/// With `S(s, l) = sum_{k=p}^{N-1} v(k-s) v(k-s-l)'`, the blocks are `G[u,u] = S(0,0)[u,u]`,
/// `G[u, v_j] = S(0,j)[u,:]`, `G[v_i, v_j] = S(i, j-i)` for i <= j, `R[u] = S(0,0)[u,y]`,
/// `R[v_j] = S(0,j)[y,:]'`. Only S(0, .) is summed over the record; S(s, l) follows from
/// S(s-1, l) by adding the term that enters the window and removing the one that leaves.
pub fn normal_equations(record: &Record<'_>, p: usize) -> (Mat<f64>, Mat<f64>) {
    let ones = vec![1.0; record.n_inputs() + record.n_outputs()];
    normal_equations_of(&stacked(record, &ones), record.n_inputs(), p)
}

/// [`normal_equations`] from the stacked samples of `r` inputs and the outputs.
pub(super) fn normal_equations_of(v: &Mat<f64>, r: usize, p: usize) -> (Mat<f64>, Mat<f64>) {
    let (w, n) = (v.nrows(), v.ncols());
    let m = w - r;
    let q = r + p * w;
    let head = v.as_ref().subcols(p, n - p);
    // s_table[s][l] = S(s, l) for l <= p - s (s >= 1), l <= p (s = 0).
    let mut s_table: Vec<Vec<Mat<f64>>> = Vec::with_capacity(p + 1);
    s_table.push(
        (0..=p)
            .map(|l| head * v.as_ref().subcols(p - l, n - p).transpose())
            .collect(),
    );
    for s in 1..=p {
        let prev = &s_table[s - 1];
        let row: Vec<Mat<f64>> = (0..=p - s)
            .map(|l| {
                let mut blk = prev[l].clone();
                let (enter, leave) = (p - s, n - s);
                for a in 0..w {
                    for b in 0..w {
                        blk[(a, b)] +=
                            v[(a, enter)] * v[(b, enter - l)] - v[(a, leave)] * v[(b, leave - l)];
                    }
                }
                blk
            })
            .collect();
        s_table.push(row);
    }
    let mut g = Mat::<f64>::zeros(q, q);
    let mut rhs = Mat::<f64>::zeros(q, m);
    let s00 = &s_table[0][0];
    g.as_mut()
        .submatrix_mut(0, 0, r, r)
        .copy_from(s00.as_ref().submatrix(0, 0, r, r));
    rhs.as_mut()
        .submatrix_mut(0, 0, r, m)
        .copy_from(s00.as_ref().submatrix(0, r, r, m));
    for j in 1..=p {
        let cj = r + (j - 1) * w;
        let s0j = &s_table[0][j];
        let uv = s0j.as_ref().submatrix(0, 0, r, w);
        g.as_mut().submatrix_mut(0, cj, r, w).copy_from(uv);
        g.as_mut()
            .submatrix_mut(cj, 0, w, r)
            .copy_from(uv.transpose());
        rhs.as_mut()
            .submatrix_mut(cj, 0, w, m)
            .copy_from(s0j.as_ref().submatrix(r, 0, m, w).transpose());
        for i in 1..=j {
            let ci = r + (i - 1) * w;
            let blk = &s_table[i][j - i];
            g.as_mut().submatrix_mut(ci, cj, w, w).copy_from(blk);
            if i != j {
                g.as_mut()
                    .submatrix_mut(cj, ci, w, w)
                    .copy_from(blk.transpose());
            }
        }
    }
    (g, rhs)
}

/// Explicit regressor Phi' ((N - p) x q), rows phi(k)' = [u(k)', v(k-1)', ..., v(k-p)'].
pub fn regressor(record: &Record<'_>, p: usize) -> Mat<f64> {
    let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
    let w = r + m;
    Mat::from_fn(n - p, r + p * w, |row, col| {
        let k = row + p;
        if col < r {
            record.inputs[(k, col)]
        } else {
            let lag = (col - r) / w + 1;
            let c = (col - r) % w;
            if c < r {
                record.inputs[(k - lag, c)]
            } else {
                record.outputs[(k - lag, c - r)]
            }
        }
    })
}

/// Solves the normal equations; also returns the residual RMS per output, which follows from
/// them without another pass over the record: RSS_j = y_j'y_j - 2 x_j'r_j + x_j'G x_j.
/// `scales` divide the channels (inputs, then outputs) before anything is summed; the
/// coefficients and residuals returned are those of the scaled channels.
pub(super) fn solve_normal(
    record: &Record<'_>,
    scales: &[f64],
    p: usize,
    lambda: f64,
) -> Result<Normal> {
    let r = record.n_inputs();
    let v = stacked(record, scales);
    let (g, rhs) = normal_equations_of(&v, r, p);
    let q = g.nrows();
    let scale = jacobi_scale(&g, p)?;
    let mut gs = Mat::from_fn(q, q, |i, j| g[(i, j)] * scale[i] * scale[j]);
    for i in 0..q {
        gs[(i, i)] += lambda;
    }
    let rhs_s = Mat::from_fn(q, rhs.ncols(), |i, j| rhs[(i, j)] * scale[i]);
    let llt = gs.llt(Side::Lower).map_err(|_| EraError::RankDeficient {
        observer_order: p,
        condition: f64::INFINITY,
    })?;
    let condition = condition_estimate(&gs, &llt);
    if condition.is_nan() || condition >= MAX_CONDITION_NORMAL {
        return Err(EraError::RankDeficient {
            observer_order: p,
            condition,
        });
    }
    let rows = record.samples() - p;
    let square: Vec<f64> = (0..rhs.ncols())
        .map(|j| (p..v.ncols()).map(|k| v[(r + j, k)].powi(2)).sum())
        .collect();
    let plain = llt.solve(&rhs_s);
    let (z, insignificant) = if condition >= SIGNIFICANCE_CONDITION {
        let w = record.n_inputs() + record.n_outputs();
        let part = super::spectral::resolve_inputs(&gs, &rhs_s, &plain, &square, rows, r, w)
            .ok_or(EraError::Decomposition(
                "the eigendecomposition of the OKID input lags",
            ))?;
        (part.x, part.insignificant)
    } else {
        (plain, 0)
    };
    let x = Mat::from_fn(q, z.ncols(), |i, j| z[(i, j)] * scale[i]);
    if !x.is_all_finite() {
        return Err(EraError::NumericalFailure("the OKID regression"));
    }
    let gx = &g * &x;
    let rms = (0..x.ncols())
        .map(|j| {
            let xr: f64 = (0..q).map(|i| x[(i, j)] * rhs[(i, j)]).sum();
            let xgx: f64 = (0..q).map(|i| x[(i, j)] * gx[(i, j)]).sum();
            ((square[j] - 2.0 * xr + xgx).max(0.0) / rows as f64).sqrt()
        })
        .collect();
    Ok(Normal {
        x,
        condition,
        residual_rms: rms,
        insignificant,
    })
}

/// The normal-equation solution of [`solve_normal`].
pub(super) struct Normal {
    /// Coefficients of the scaled channels.
    pub(super) x: Mat<f64>,
    /// Condition estimate of the scaled normal equations.
    pub(super) condition: f64,
    /// One-step residual RMS per output (scaled channels).
    pub(super) residual_rms: Vec<f64>,
    /// The most directions an output set aside as insignificant (0 for the plain solve).
    pub(super) insignificant: usize,
}

/// lambda_max / lambda_min of the (positive definite) scaled normal equations, by power
/// iteration and inverse iteration with their Cholesky factor: a few matrix-vector products
/// where the diagonal of the factor alone can understate the condition by orders of magnitude.
fn condition_estimate(gs: &Mat<f64>, llt: &faer::linalg::solvers::Llt<f64>) -> f64 {
    let q = gs.nrows();
    let start = Mat::from_fn(q, 1, |i, _| 1.0 + 0.37 * ((i * 7919) % 13) as f64);
    let normalised = |m: Mat<f64>| {
        let n = m.norm_l2();
        if n > 0.0 { m / n } else { m }
    };
    let mut v = normalised(start.clone());
    for _ in 0..CONDITION_ITERATIONS {
        v = normalised(gs * &v);
    }
    let largest = (gs * &v).norm_l2();
    let mut w = normalised(start);
    for _ in 0..CONDITION_ITERATIONS {
        w = normalised(llt.solve(&w));
    }
    let inverse = llt.solve(&w).norm_l2();
    if inverse > 0.0 && inverse.is_finite() {
        largest * inverse
    } else {
        f64::INFINITY
    }
}

pub(super) fn solve_qr(record: &Record<'_>, p: usize, lambda: f64) -> Result<(Mat<f64>, f64)> {
    let mut phi = regressor(record, p);
    let (rows, q) = (phi.nrows(), phi.ncols());
    let m = record.n_outputs();
    let norms: Vec<f64> = (0..q).map(|j| phi.col(j).norm_l2()).collect();
    if norms.contains(&0.0) {
        return Err(EraError::RankDeficient {
            observer_order: p,
            condition: f64::INFINITY,
        });
    }
    for (j, nj) in norms.iter().enumerate() {
        for i in 0..rows {
            phi[(i, j)] /= nj;
        }
    }
    let mut target = Mat::from_fn(rows, m, |i, j| record.outputs[(i + p, j)]);
    if lambda > 0.0 {
        // Ridge regression as an augmented least-squares problem.
        let extra = lambda.sqrt();
        let mut aug = Mat::<f64>::zeros(rows + q, q);
        aug.as_mut().submatrix_mut(0, 0, rows, q).copy_from(&phi);
        for i in 0..q {
            aug[(rows + i, i)] = extra;
        }
        phi = aug;
        let mut t = Mat::<f64>::zeros(rows + q, m);
        t.as_mut().submatrix_mut(0, 0, rows, m).copy_from(&target);
        target = t;
    }
    let qr = phi.qr();
    let rdiag: Vec<f64> = (0..q).map(|i| qr.R()[(i, i)].abs()).collect();
    let condition = ratio_squared(&rdiag).sqrt();
    // Beyond the square root of the normal equations' limit, the QR solve too would fit noise
    // along the weak directions: the truncated solve sets them aside.
    if condition.is_nan() || condition >= MAX_CONDITION_QR.min(SIGNIFICANCE_CONDITION.sqrt()) {
        return Err(EraError::RankDeficient {
            observer_order: p,
            condition,
        });
    }
    let z = qr.solve_lstsq(&target);
    let x = Mat::from_fn(q, m, |i, j| z[(i, j)] / norms[i]);
    if !x.is_all_finite() {
        return Err(EraError::NumericalFailure("the OKID regression"));
    }
    Ok((x, condition))
}

/// A minimum-norm solution of a regression without a unique one.
pub(super) struct Truncated {
    /// Coefficients of the scaled channels (q x m).
    pub(super) x: Mat<f64>,
    /// Singular values kept.
    pub(super) rank: usize,
    /// Largest over smallest singular value kept.
    pub(super) condition: f64,
    /// The most directions an output set aside as insignificant.
    pub(super) insignificant: usize,
}

/// The minimum-norm least-squares solution of the (column-scaled) regression, with the
/// singular values below [`TRUNCATION`] of the largest set aside: the regression of noise-free
/// data with more lagged outputs than states, or of inputs that leave some lag combinations
/// unexcited, has no unique solution, and every solution gives the same system Markov
/// parameters (a null direction is a relation a(z) y = b(z) u that the data satisfy, which adds
/// nothing to (I - Ybar^y(z)) G(z) = D + Ybar^u(z)).
pub(super) fn solve_truncated(record: &Record<'_>, p: usize) -> Result<Truncated> {
    let mut phi = regressor(record, p);
    let (rows, q) = (phi.nrows(), phi.ncols());
    let m = record.n_outputs();
    // A column of zeros has no direction: leave it unscaled, the SVD sets it aside.
    let norms: Vec<f64> = (0..q)
        .map(|j| {
            let n = phi.col(j).norm_l2();
            if n > 0.0 { n } else { 1.0 }
        })
        .collect();
    for (j, nj) in norms.iter().enumerate() {
        for i in 0..rows {
            phi[(i, j)] /= nj;
        }
    }
    let target = Mat::from_fn(rows, m, |i, j| record.outputs[(i + p, j)]);
    let svd = phi
        .thin_svd()
        .map_err(|_| EraError::Decomposition("the SVD of the OKID regressor"))?;
    let sigma: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let projection = svd.U().transpose() * &target;
    let square: Vec<f64> = (0..m).map(|j| target.col(j).squared_norm_l2()).collect();
    let spectral = super::spectral::solve(&super::spectral::Directions {
        sigma: &sigma,
        v: svd.V(),
        projection: projection.as_ref(),
        square: &square,
        total: &square,
        dof: rows.saturating_sub(q),
        floor: TRUNCATION,
    });
    if spectral.rank == 0 {
        return Err(EraError::RankDeficient {
            observer_order: p,
            condition: f64::INFINITY,
        });
    }
    let x = Mat::from_fn(q, m, |i, j| spectral.x[(i, j)] / norms[i]);
    if !x.is_all_finite() {
        return Err(EraError::NumericalFailure("the OKID regression"));
    }
    Ok(Truncated {
        x,
        rank: spectral.rank,
        condition: spectral.condition,
        insignificant: spectral.insignificant,
    })
}

/// 1 / sqrt(G_ii); a zero diagonal means a regressor that is identically zero.
fn jacobi_scale(g: &Mat<f64>, p: usize) -> Result<Vec<f64>> {
    (0..g.nrows())
        .map(|i| {
            let d = g[(i, i)];
            if d > 0.0 && d.is_finite() {
                Ok(1.0 / d.sqrt())
            } else {
                Err(EraError::RankDeficient {
                    observer_order: p,
                    condition: f64::INFINITY,
                })
            }
        })
        .collect()
}

/// (max |d| / min |d|)^2, a cheap condition estimate from a triangular factor's diagonal.
fn ratio_squared(d: &[f64]) -> f64 {
    let max = d.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let min = d.iter().fold(f64::INFINITY, |a, b| a.min(b.abs()));
    if min > 0.0 {
        (max / min).powi(2)
    } else {
        f64::INFINITY
    }
}

/// RMS of the one-step prediction residual per output, from the explicit regressor.
pub(super) fn residuals(record: &Record<'_>, p: usize, coeffs: &Mat<f64>) -> Vec<f64> {
    let (m, n) = (record.n_outputs(), record.samples());
    let outputs: MatRef<'_, f64> = record.outputs;
    let rows = n - p;
    let pred = regressor(record, p) * coeffs;
    (0..m)
        .map(|j| {
            let ss: f64 = (0..rows)
                .map(|k| (outputs[(k + p, j)] - pred[(k, j)]).powi(2))
                .sum();
            (ss / rows as f64).sqrt()
        })
        .collect()
}
