//! Continuous and discrete state-space forms and exact zero-order-hold discretisation.

use faer::prelude::*;
use faer::{Mat, MatRef, Side};

use crate::error::{Result, StructureError};
use crate::expm::expm;
use crate::model::{Model, Quantity};

/// A continuous-time model x' = A x + B u, y = C x + D u.
///
/// For a structural model the state is x = [q; q'] (displacements then velocities, m and m/s).
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// State matrix (n x n).
    pub a: Mat<f64>,
    /// Input matrix (n x r).
    pub b: Mat<f64>,
    /// Output matrix (m x n).
    pub c: Mat<f64>,
    /// Feed-through (m x r); nonzero only for accelerometers.
    pub d: Mat<f64>,
}

/// A discrete-time model `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]`.
#[derive(Debug, Clone)]
pub struct DiscreteStateSpace {
    /// State matrix.
    pub a: Mat<f64>,
    /// Input matrix.
    pub b: Mat<f64>,
    /// Output matrix.
    pub c: Mat<f64>,
    /// Feed-through.
    pub d: Mat<f64>,
    /// Sample interval (s).
    pub dt: f64,
}

impl Model {
    /// The continuous state-space model of the structure with its actuators and sensors.
    pub fn state_space(&self) -> Result<StateSpace> {
        let n = self.n_dof();
        let m = self.mass_matrix();
        let k = self.stiffness_matrix();
        let c_damp = self.damping_matrix()?;
        let llt = m
            .llt(Side::Lower)
            .map_err(|_| StructureError::MassNotPositiveDefinite)?;
        let r = self.actuators.len();
        let forces = Mat::from_fn(n, r, |i, j| self.actuators[j].weights[i]);
        let minv_k = llt.solve(&k);
        let minv_c = llt.solve(&c_damp);
        let minv_f = llt.solve(&forces);
        let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
        let mut b = Mat::<f64>::zeros(2 * n, r);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -minv_k[(i, j)];
                a[(n + i, n + j)] = -minv_c[(i, j)];
            }
            for j in 0..r {
                b[(n + i, j)] = minv_f[(i, j)];
            }
        }
        let p = self.sensors.len();
        let mut c = Mat::<f64>::zeros(p, 2 * n);
        let mut d = Mat::<f64>::zeros(p, r);
        for (row, s) in self.sensors.iter().enumerate() {
            match s.quantity {
                Quantity::Displacement => {
                    for (j, w) in s.weights.iter().enumerate() {
                        c[(row, j)] = *w;
                    }
                }
                Quantity::Velocity => {
                    for (j, w) in s.weights.iter().enumerate() {
                        c[(row, n + j)] = *w;
                    }
                }
                // The weighted sum of the rows of q'' = A_vel x + B_vel u.
                Quantity::Acceleration => {
                    for j in 0..2 * n {
                        c[(row, j)] = s.read(|i| a[(n + i, j)]);
                    }
                    for j in 0..r {
                        d[(row, j)] = s.read(|i| b[(n + i, j)]);
                    }
                }
            }
        }
        let ss = StateSpace { a, b, c, d };
        if !(ss.a.is_all_finite() && ss.b.is_all_finite() && ss.c.is_all_finite()) {
            return Err(StructureError::NonFinite("the state-space model"));
        }
        Ok(ss)
    }
}

impl StateSpace {
    /// Exact discretisation for inputs held constant over each sample interval.
    ///
    /// exp([[A, B], [0, 0]] dt) = [[Ad, Bd], [0, I]], so one matrix exponential gives both
    /// Ad = exp(A dt) and Bd = int_0^dt exp(A s) ds B, with no inverse of A (which is singular
    /// for free-free structures).
    pub fn discretize(&self, dt: f64) -> Result<DiscreteStateSpace> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StructureError::SettingOutOfRange {
                what: "the sample interval",
                value: dt,
                expected: "positive",
            });
        }
        let n = self.a.nrows();
        let r = self.b.ncols();
        let mut aug = Mat::<f64>::zeros(n + r, n + r);
        aug.as_mut()
            .submatrix_mut(0, 0, n, n)
            .copy_from(dt * &self.a);
        aug.as_mut()
            .submatrix_mut(0, n, n, r)
            .copy_from(dt * &self.b);
        let e = expm(aug.as_ref())?;
        Ok(DiscreteStateSpace {
            a: e.as_ref().submatrix(0, 0, n, n).to_owned(),
            b: e.as_ref().submatrix(0, n, n, r).to_owned(),
            c: self.c.clone(),
            d: self.d.clone(),
            dt,
        })
    }
}

impl DiscreteStateSpace {
    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// The Markov parameters Y0 = D, Yk = C A^(k-1) B for k < `count`.
    pub fn markov_parameters(&self, count: usize) -> Vec<Mat<f64>> {
        let mut out = Vec::with_capacity(count);
        if count == 0 {
            return out;
        }
        out.push(self.d.clone());
        let mut ab = self.b.clone();
        for _ in 1..count {
            out.push(&self.c * &ab);
            ab = &self.a * &ab;
        }
        out
    }

    /// The response to `inputs` (samples x inputs) from `x[0] = 0`, as samples x outputs.
    pub fn simulate(&self, inputs: MatRef<'_, f64>) -> Mat<f64> {
        let n = self.order();
        let (a, b) = (row_major(self.a.as_ref()), row_major(self.b.as_ref()));
        let mut next = vec![0.0; n];
        simulate_outputs(inputs, self.c.as_ref(), self.d.as_ref(), n, |x, u| {
            for (i, ni) in next.iter_mut().enumerate() {
                *ni = affine_row(i, &a, x, &b, u);
            }
            std::mem::swap(x, &mut next);
        })
    }
}

/// The entries of `a` row by row.
fn row_major(a: MatRef<'_, f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(a.nrows() * a.ncols());
    for i in 0..a.nrows() {
        v.extend(a.row(i).iter().copied());
    }
    v
}

/// The response y[k] = C s[k] + D u[k] to `inputs` (samples x inputs) from s[0] = 0, as
/// samples x outputs, where `step(s, u)` moves the state s (`states` long) on by one sample:
/// the loop shared by the full and the modal recurrences, on plain slices (with tens of states,
/// a library matrix-vector call per sample costs more in dispatch than in arithmetic).
pub(crate) fn simulate_outputs(
    inputs: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    states: usize,
    mut step: impl FnMut(&mut Vec<f64>, &[f64]),
) -> Mat<f64> {
    let (m, r) = (c.nrows(), d.ncols());
    let (c, d) = (row_major(c), row_major(d));
    let mut s = vec![0.0; states];
    let mut u = vec![0.0; r];
    let mut y = Mat::<f64>::zeros(inputs.nrows(), m);
    for k in 0..inputs.nrows() {
        for (j, uj) in u.iter_mut().enumerate() {
            *uj = inputs[(k, j)];
        }
        for i in 0..m {
            y[(k, i)] = affine_row(i, &c, &s, &d, &u);
        }
        step(&mut s, &u);
    }
    y
}

/// Row `i` of P x + Q u, for P and Q stored row-major with `x.len()` and `u.len()` columns: the
/// output or state equation of one sample on plain slices, the x terms summed first.
fn affine_row(i: usize, p: &[f64], x: &[f64], q: &[f64], u: &[f64]) -> f64 {
    let (nx, nu) = (x.len(), u.len());
    let mut acc = 0.0;
    for (pij, xj) in p[i * nx..(i + 1) * nx].iter().zip(x) {
        acc += pij * xj;
    }
    for (qij, uj) in q[i * nu..(i + 1) * nu].iter().zip(u) {
        acc += qij * uj;
    }
    acc
}
