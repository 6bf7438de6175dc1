//! A discrete state-space realization [A, B, C, D] identified from data.

use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

use crate::error::{EraError, Result};
use crate::markov::MarkovParameters;
use crate::serde_mat;

/// `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]`, in the state coordinates of whoever made
/// it (ERA gives balanced-like coordinates; `fdi-align` moves it into a reference's).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Realization {
    /// State matrix (n x n).
    #[serde(with = "serde_mat")]
    pub a: Mat<f64>,
    /// Input matrix (n x r).
    #[serde(with = "serde_mat")]
    pub b: Mat<f64>,
    /// Output matrix (m x n).
    #[serde(with = "serde_mat")]
    pub c: Mat<f64>,
    /// Feed-through (m x r).
    #[serde(with = "serde_mat")]
    pub d: Mat<f64>,
    /// Sample interval (s).
    pub dt: f64,
    /// Singular values of H(0), all of them, non-increasing (empty if not from ERA).
    #[serde(default)]
    pub hankel_singular_values: Vec<f64>,
    /// What the consistency indicators need from the Hankel factorisation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub emac_blocks: Option<EmacBlocks>,
}

/// The last block row of the identified observability matrix and the last block column of the
/// identified controllability matrix, in the realization's coordinates: EMAC compares them with
/// what A, B and C predict.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EmacBlocks {
    /// Block rows of the observability factor (alpha).
    pub alpha: usize,
    /// Block columns of the controllability factor (beta).
    pub beta: usize,
    /// Samples between consecutive blocks: the last block row is C A^((alpha - 1) stride).
    #[serde(default = "one")]
    pub stride: usize,
    /// Rows (alpha-1)m..alpha m of U_n S_n^(1/2) (m x n).
    #[serde(with = "serde_mat")]
    pub observability_last: Mat<f64>,
    /// Columns (beta-1)r..beta r of S_n^(1/2) V_n' (n x r).
    #[serde(with = "serde_mat")]
    pub controllability_last: Mat<f64>,
}

fn one() -> usize {
    1
}

impl Realization {
    /// A realization from its matrices, after checking shapes and finiteness.
    pub fn new(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>, dt: f64) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n || b.nrows() != n || c.ncols() != n {
            return Err(EraError::InconsistentRealization {
                a: (a.nrows(), a.ncols()),
                b: (b.nrows(), b.ncols()),
                c: (c.nrows(), c.ncols()),
            });
        }
        if d.nrows() != c.nrows() || d.ncols() != b.ncols() {
            return Err(EraError::ShapeMismatch {
                what: "D",
                expected: (c.nrows(), b.ncols()),
                found: (d.nrows(), d.ncols()),
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(EraError::Setting {
                name: "the sample interval",
                value: dt,
                rule: "be positive",
            });
        }
        let r = Self {
            a,
            b,
            c,
            d,
            dt,
            hankel_singular_values: Vec::new(),
            emac_blocks: None,
        };
        r.check_finite()?;
        Ok(r)
    }

    pub(crate) fn check_finite(&self) -> Result<()> {
        if self.a.is_all_finite()
            && self.b.is_all_finite()
            && self.c.is_all_finite()
            && self.d.is_all_finite()
        {
            Ok(())
        } else {
            Err(EraError::NumericalFailure("the realization"))
        }
    }

    /// Number of states n.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs r.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs m.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Y0 = D, Yk = C A^(k-1) B for k < count.
    pub fn markov_parameters(&self, count: usize) -> Result<MarkovParameters> {
        let mut blocks = Vec::with_capacity(count.max(1));
        blocks.push(self.d.clone());
        let mut ab = self.b.clone();
        for _ in 1..count {
            blocks.push(&self.c * &ab);
            ab = &self.a * &ab;
        }
        MarkovParameters::new(self.dt, blocks)
    }

    /// The controllability matrix [B, AB, ..., A^(blocks-1) B] (n x blocks r).
    pub fn controllability(&self, blocks: usize) -> Mat<f64> {
        self.controllability_strided(blocks, 1)
    }

    /// [B, A^s B, A^(2s) B, ...] with `blocks` blocks `stride` = s samples apart: in heavily
    /// oversampled data consecutive powers of A are nearly equal, and the blocks of Q need to
    /// be as far apart as the Hankel matrix's to span the dynamics.
    pub fn controllability_strided(&self, blocks: usize, stride: usize) -> Mat<f64> {
        let (n, r) = (self.order(), self.n_inputs());
        let step = self.a_power(stride);
        let mut q = Mat::<f64>::zeros(n, blocks * r);
        let mut ab = self.b.clone();
        for k in 0..blocks {
            q.as_mut().submatrix_mut(0, k * r, n, r).copy_from(&ab);
            if k + 1 < blocks {
                ab = &step * &ab;
            }
        }
        q
    }

    /// The observability matrix [C; CA; ...; C A^(blocks-1)] (blocks m x n).
    pub fn observability(&self, blocks: usize) -> Mat<f64> {
        self.observability_strided(blocks, 1)
    }

    /// [C; C A^s; C A^(2s); ...], the dual of [`Realization::controllability_strided`].
    pub fn observability_strided(&self, blocks: usize, stride: usize) -> Mat<f64> {
        let (n, m) = (self.order(), self.n_outputs());
        let step = self.a_power(stride);
        let mut p = Mat::<f64>::zeros(blocks * m, n);
        let mut ca = self.c.clone();
        for k in 0..blocks {
            p.as_mut().submatrix_mut(k * m, 0, m, n).copy_from(&ca);
            if k + 1 < blocks {
                ca = &ca * &step;
            }
        }
        p
    }

    /// A^k by repeated squaring (A^0 = I).
    fn a_power(&self, k: usize) -> Mat<f64> {
        let n = self.order();
        let mut result = Mat::<f64>::identity(n, n);
        let mut base = self.a.clone();
        let mut e = k;
        while e > 0 {
            if e & 1 == 1 {
                result = &result * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        result
    }

    /// The same system in new coordinates z = T x: A' = T A T^-1, B' = T B, C' = C T^-1.
    ///
    /// `t_inv` must be the inverse of `t`; the caller has usually computed both already.
    pub fn similarity(&self, t: MatRef<'_, f64>, t_inv: MatRef<'_, f64>) -> Result<Self> {
        let n = self.order();
        for (what, m) in [
            ("the similarity transform", t),
            ("the inverse similarity transform", t_inv),
        ] {
            if (m.nrows(), m.ncols()) != (n, n) {
                return Err(EraError::ShapeMismatch {
                    what,
                    expected: (n, n),
                    found: (m.nrows(), m.ncols()),
                });
            }
        }
        let out = Self {
            a: t * &self.a * t_inv,
            b: t * &self.b,
            c: &self.c * t_inv,
            d: self.d.clone(),
            dt: self.dt,
            hankel_singular_values: self.hankel_singular_values.clone(),
            emac_blocks: self.emac_blocks.as_ref().map(|e| EmacBlocks {
                alpha: e.alpha,
                beta: e.beta,
                stride: e.stride,
                observability_last: &e.observability_last * t_inv,
                controllability_last: t * &e.controllability_last,
            }),
        };
        out.check_finite()?;
        Ok(out)
    }
}
