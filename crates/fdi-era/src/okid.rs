//! Observer/Kalman filter identification (OKID): Markov parameters from arbitrary input/output
//! records.
//!
//! A lightly damped structure rings far longer than any practical FIR model, so the outputs are
//! instead regressed on a short window of past inputs *and outputs*:
//!
//! y(k) = D u(k) + sum_{i=1..p} [Ybar_i^u  Ybar_i^y] [u(k-i); y(k-i)]
//!
//! which is the input/output map of an asymptotically stable observer of order p (Juang, Phan,
//! Horta and Longman, 1993). The observer Markov parameters Ybar_i are found by least squares over
//! samples p..N-1 (so no assumption on the initial state), and the system Markov parameters follow
//! exactly from
//!
//! Y0 = D,   Yk = Ybar_k^u + sum_{i=1..min(k,p)} Ybar_i^y Y(k-i)     (Ybar_k^u = 0 for k > p).
//!
//! The sum includes i = k, the term Ybar_k^y D: public implementations that stop at i = k - 1
//! are wrong whenever D is nonzero (accelerometers).

use faer::prelude::*;
use faer::{Mat, MatRef, Side};

use crate::error::{EraError, Result};
use crate::markov::MarkovParameters;
use crate::record::Record;

/// How the least-squares problem is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OkidSolver {
    /// Cholesky factor of the (Jacobi-scaled) normal equations, whose blocks are lagged
    /// correlations updated recursively: O((p + 1) w^2 N) work for w = inputs + outputs, an order
    /// of magnitude less than forming the regressor. Loses accuracy when the regression is close
    /// to singular (condition estimates above about 1e8).
    #[default]
    NormalEquations,
    /// Householder QR of the explicit (column-scaled) regressor: slower, accurate to the
    /// condition of the regression rather than its square.
    Qr,
}

/// OKID settings as a caller states them; [`OkidParams::check`] validates them.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OkidParams {
    /// Observer order p. `None` picks [`default_observer_order`].
    pub observer_order: Option<usize>,
    /// Number of system Markov parameters to return (Y0 included).
    pub markov_count: usize,
    /// Tikhonov regularisation added to the unit diagonal of the scaled normal equations.
    pub regularization: f64,
    /// Least-squares solver.
    pub solver: OkidSolver,
    /// The model order the Markov parameters must support, when known: the default observer
    /// order is raised to ceil(2 n / outputs), since OKID estimates have rank at most
    /// p * outputs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_order: Option<usize>,
}

impl Default for OkidParams {
    fn default() -> Self {
        Self {
            observer_order: None,
            markov_count: 41,
            regularization: 0.0,
            solver: OkidSolver::NormalEquations,
            target_order: None,
        }
    }
}

impl OkidParams {
    /// Validates the settings.
    pub fn check(self) -> Result<Okid> {
        if self.observer_order == Some(0) {
            return Err(EraError::InvalidSetting(
                "the observer order must be at least 1".into(),
            ));
        }
        if self.markov_count == 0 {
            return Err(EraError::InvalidSetting(
                "at least one Markov parameter must be requested".into(),
            ));
        }
        if !(self.regularization.is_finite() && self.regularization >= 0.0) {
            return Err(EraError::InvalidSetting(format!(
                "the regularisation must be finite and non-negative, got {}",
                self.regularization
            )));
        }
        Ok(Okid { params: self })
    }
}

/// Validated OKID settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Okid {
    params: OkidParams,
}

/// Markov parameters estimated by OKID, with what the regression said about itself.
#[derive(Debug, Clone)]
pub struct OkidEstimate {
    /// System Markov parameters Y0..
    pub markov: MarkovParameters,
    /// Observer order used.
    pub observer_order: usize,
    /// Condition estimate of the scaled regression (normal equations: squared).
    pub condition: f64,
    /// RMS of the one-step prediction residual, per output.
    pub residual_rms: Vec<f64>,
}

/// Condition estimates above this are reported as rank deficiency (normal equations).
const MAX_CONDITION_NORMAL: f64 = 1e12;
/// Same for the QR solver, whose estimate is not squared.
const MAX_CONDITION_QR: f64 = 1e10;

/// The default observer order for `inputs` x `outputs` data of `samples` samples.
///
/// p = ceil(50 / outputs), clamped to 4..=50: p outputs must span at least the system order
/// (up to 50 states), and a few extra lags let the observer approach a Kalman filter when the
/// outputs are noisy. Capped so that the regression keeps four samples per unknown.
pub fn default_observer_order(inputs: usize, outputs: usize, samples: usize) -> usize {
    let wanted = 50usize.div_ceil(outputs.max(1)).clamp(4, 50);
    let w = inputs + outputs;
    // q = r + p w unknowns per output, from N - p equations: keep N - p >= 4 q.
    let mut p = wanted;
    while p > 1 && samples < p + 4 * (inputs + p * w) {
        p -= 1;
    }
    p
}

/// The largest meaningful automatic order for Markov parameters from an order-p observer
/// with `outputs` outputs: p * outputs - 1 (their Hankel matrix has exact rank p * outputs).
pub fn okid_order_limit(observer_order: usize, outputs: usize) -> usize {
    (observer_order * outputs).saturating_sub(1).max(1)
}

impl Okid {
    /// The settings.
    pub fn params(&self) -> &OkidParams {
        &self.params
    }

    /// Estimates the system Markov parameters of one record.
    pub fn estimate(&self, record: &Record<'_>) -> Result<OkidEstimate> {
        let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
        let p = self.params.observer_order.unwrap_or_else(|| {
            let base = default_observer_order(r, m, n);
            let needed = self
                .params
                .target_order
                .map_or(0, |order| (2 * order).div_ceil(m));
            base.max(needed)
        });
        let w = r + m;
        let q = r + p * w;
        if n < p + q {
            return Err(EraError::TooShort(format!(
                "{n} samples cannot determine an observer of order {p}: the regression has {q} \
                 unknowns per output and needs at least {} samples",
                p + q
            )));
        }
        for j in 0..r {
            if record.inputs.col(j).iter().all(|x| *x == 0.0) {
                return Err(EraError::SilentChannel {
                    what: "input",
                    column: j + 1,
                });
            }
        }
        for i in 0..m {
            if record.outputs.col(i).iter().all(|x| *x == 0.0) {
                return Err(EraError::SilentChannel {
                    what: "output",
                    column: i + 1,
                });
            }
        }
        let (coeffs, condition, residual_rms) = match self.params.solver {
            OkidSolver::NormalEquations => solve_normal(record, p, self.params.regularization)?,
            OkidSolver::Qr => {
                let (x, condition) = solve_qr(record, p, self.params.regularization)?;
                let rms = residuals(record, p, &x);
                (x, condition, rms)
            }
        };
        // coeffs is q x m: row blocks [D'; Ybar_1'; ...; Ybar_p'].
        let d = coeffs.as_ref().submatrix(0, 0, r, m).transpose().to_owned();
        let observer: Vec<(Mat<f64>, Mat<f64>)> = (0..p)
            .map(|i| {
                let base = r + i * w;
                let yu = coeffs
                    .as_ref()
                    .submatrix(base, 0, r, m)
                    .transpose()
                    .to_owned();
                let yy = coeffs
                    .as_ref()
                    .submatrix(base + r, 0, m, m)
                    .transpose()
                    .to_owned();
                (yu, yy)
            })
            .collect();
        let blocks = system_markov_from_observer(&d, &observer, self.params.markov_count);
        Ok(OkidEstimate {
            markov: MarkovParameters::new(record.dt, blocks)?,
            observer_order: p,
            condition,
            residual_rms,
        })
    }
}

/// System Markov parameters from observer Markov parameters.
///
/// `observer[i-1] = (Ybar_i^u, Ybar_i^y)`, the coefficients of u(k-i) and y(k-i). Returns
/// Y0..Y(count-1), with Yk = Ybar_k^u + sum_{i=1..min(k,p)} Ybar_i^y Y(k-i).
pub fn system_markov_from_observer(
    d: &Mat<f64>,
    observer: &[(Mat<f64>, Mat<f64>)],
    count: usize,
) -> Vec<Mat<f64>> {
    let p = observer.len();
    let mut y: Vec<Mat<f64>> = Vec::with_capacity(count);
    if count == 0 {
        return y;
    }
    y.push(d.clone());
    for k in 1..count {
        let mut yk = if k <= p {
            observer[k - 1].0.clone()
        } else {
            Mat::zeros(d.nrows(), d.ncols())
        };
        for i in 1..=k.min(p) {
            yk += &observer[i - 1].1 * &y[k - i];
        }
        y.push(yk);
    }
    y
}

/// Samples as columns: v(k) = [u(k); y(k)], a w x N matrix with contiguous columns.
fn stacked(record: &Record<'_>) -> Mat<f64> {
    let (r, m) = (record.n_inputs(), record.n_outputs());
    Mat::from_fn(r + m, record.samples(), |i, k| {
        if i < r {
            record.inputs[(k, i)]
        } else {
            record.outputs[(k, i - r)]
        }
    })
}

/// The normal equations G X = R of the regression, with G (q x q) and R (q x m).
///
/// With S(s, l) = sum_{k=p}^{N-1} v(k-s) v(k-s-l)', the blocks are G[u,u] = S(0,0)[u,u],
/// G[u, v_j] = S(0,j)[u,:], G[v_i, v_j] = S(i, j-i) for i <= j, R[u] = S(0,0)[u,y],
/// R[v_j] = S(0,j)[y,:]'. Only S(0, .) is summed over the record; S(s, l) follows from
/// S(s-1, l) by adding the term that enters the window and removing the one that leaves.
pub fn normal_equations(record: &Record<'_>, p: usize) -> (Mat<f64>, Mat<f64>) {
    let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
    let w = r + m;
    let q = r + p * w;
    let v = stacked(record);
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
fn solve_normal(record: &Record<'_>, p: usize, lambda: f64) -> Result<(Mat<f64>, f64, Vec<f64>)> {
    let (g, rhs) = normal_equations(record, p);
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
    let diag: Vec<f64> = (0..q).map(|i| llt.L()[(i, i)]).collect();
    let condition = ratio_squared(&diag);
    if condition.is_nan() || condition >= MAX_CONDITION_NORMAL {
        return Err(EraError::RankDeficient {
            observer_order: p,
            condition,
        });
    }
    let z = llt.solve(&rhs_s);
    let x = Mat::from_fn(q, z.ncols(), |i, j| z[(i, j)] * scale[i]);
    if !x.is_all_finite() {
        return Err(EraError::NumericalFailure("the OKID regression"));
    }
    let rows = record.samples() - p;
    let gx = &g * &x;
    let rms = (0..x.ncols())
        .map(|j| {
            let yy: f64 = record.outputs.col(j).iter().skip(p).map(|v| v * v).sum();
            let xr: f64 = (0..q).map(|i| x[(i, j)] * rhs[(i, j)]).sum();
            let xgx: f64 = (0..q).map(|i| x[(i, j)] * gx[(i, j)]).sum();
            ((yy - 2.0 * xr + xgx).max(0.0) / rows as f64).sqrt()
        })
        .collect();
    Ok((x, condition, rms))
}

fn solve_qr(record: &Record<'_>, p: usize, lambda: f64) -> Result<(Mat<f64>, f64)> {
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
    if condition.is_nan() || condition >= MAX_CONDITION_QR {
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
fn residuals(record: &Record<'_>, p: usize, coeffs: &Mat<f64>) -> Vec<f64> {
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
