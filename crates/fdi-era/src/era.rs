//! The eigensystem realization algorithm (Juang and Pappa, 1985).

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{EraError, Result};
use crate::hankel::hankel_strided;
use crate::markov::MarkovParameters;
use crate::realization::{EmacBlocks, Realization};

/// How the model order is chosen from the Hankel singular values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum OrderSelection {
    /// Exactly this order (an error if the Hankel matrix cannot support it).
    Fixed(usize),
    /// The order n that maximises sigma_n / sigma_(n+1), the largest drop of the singular values
    /// (with `even`, only even orders: a structure's modes come in conjugate pairs). The order
    /// is at most the numerical rank and `max`, and less than the number of singular values.
    ///
    /// OKID Markov parameters of an order-p observer are exactly of rank at most p * outputs,
    /// so their drop to zero there is an artefact of the estimator: give `max` below it
    /// (see [`okid_order_limit`](crate::okid_order_limit)).
    LargestGap {
        /// Restrict to even orders.
        even: bool,
        /// Largest order considered.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max: Option<usize>,
    },
    /// The smallest order whose singular values carry this fraction of sum sigma_i^2.
    Energy {
        /// Fraction in (0, 1).
        fraction: f64,
    },
    /// The number of singular values above `level`: the directions that stand out of a noise
    /// whose own largest singular value is `level` (see the pipeline's reference order), at
    /// most `max`, rounded down to even with `even`, and at least 1 (2 with `even`).
    AboveNoise {
        /// Noise level, in the units of the singular values.
        level: f64,
        /// Restrict to even orders.
        even: bool,
        /// Largest order considered.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max: Option<usize>,
    },
}

impl Default for OrderSelection {
    fn default() -> Self {
        OrderSelection::LargestGap {
            even: false,
            max: None,
        }
    }
}

/// ERA settings as a caller states them; [`EraParams::check`] validates them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EraParams {
    /// Block rows of the Hankel matrix. `None`: min(20, (L - 1) / 2) for L Markov parameters.
    pub alpha: Option<usize>,
    /// Block columns of the Hankel matrix. `None`: as `alpha`.
    pub beta: Option<usize>,
    /// Samples between consecutive block rows and columns (1: the classical Hankel matrix;
    /// see [`hankel_strided`](crate::hankel_strided)).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub stride: usize,
    /// Order selection.
    pub order: OrderSelection,
}

/// Default number of block rows and columns when the caller gives none.
pub const DEFAULT_HANKEL_BLOCKS: usize = 20;

impl Default for EraParams {
    fn default() -> Self {
        Self {
            alpha: None,
            beta: None,
            stride: 1,
            order: OrderSelection::default(),
        }
    }
}

fn one() -> usize {
    1
}

fn is_one(v: &usize) -> bool {
    *v == 1
}

/// Markov parameters Y0..Y(count - 1) that an alpha x beta block Hankel pair with the given
/// stride reads: H(1)'s last block is Y((alpha + beta - 2) stride + 2).
pub fn hankel_markov_count(alpha: usize, beta: usize, stride: usize) -> usize {
    (alpha + beta).saturating_sub(2) * stride + 3
}

impl EraParams {
    /// Validates the settings.
    pub fn check(self) -> Result<Era> {
        if self.stride == 0 {
            return Err(EraError::CountSetting {
                name: "the Hankel stride",
                value: 0,
                rule: "be at least 1 sample",
            });
        }
        if self.alpha == Some(0) {
            return Err(EraError::CountSetting {
                name: "the Hankel block rows (alpha)",
                value: 0,
                rule: "be at least 1",
            });
        }
        if self.beta == Some(0) {
            return Err(EraError::CountSetting {
                name: "the Hankel block columns (beta)",
                value: 0,
                rule: "be at least 1",
            });
        }
        match self.order {
            OrderSelection::Fixed(0) => {
                return Err(EraError::CountSetting {
                    name: "the model order",
                    value: 0,
                    rule: "be at least 1",
                });
            }
            OrderSelection::Energy { fraction } if !(fraction > 0.0 && fraction < 1.0) => {
                return Err(EraError::Setting {
                    name: "the energy fraction",
                    value: fraction,
                    rule: "lie in (0, 1)",
                });
            }
            OrderSelection::AboveNoise { level, .. } if !(level.is_finite() && level >= 0.0) => {
                return Err(EraError::Setting {
                    name: "the noise level",
                    value: level,
                    rule: "be finite and non-negative",
                });
            }
            _ => {}
        }
        Ok(Era { params: self })
    }
}

/// Validated ERA settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Era {
    params: EraParams,
}

impl Era {
    /// The settings.
    pub fn params(&self) -> &EraParams {
        &self.params
    }

    /// The Hankel block sizes used for `markov`.
    pub fn hankel_size(&self, markov: &MarkovParameters) -> Result<(usize, usize)> {
        let available = markov.len().saturating_sub(1);
        let default = DEFAULT_HANKEL_BLOCKS.min(available / 2);
        let alpha = self.params.alpha.unwrap_or(default);
        let beta = self
            .params
            .beta
            .unwrap_or(self.params.alpha.unwrap_or(default));
        if alpha == 0 || beta == 0 {
            return Err(EraError::TooFewMarkov {
                count: markov.len(),
                needed: hankel_markov_count(1, 1, 1),
            });
        }
        let needed = hankel_markov_count(alpha, beta, self.params.stride);
        if needed > markov.len() {
            return Err(EraError::HankelTooLarge {
                alpha,
                beta,
                stride: self.params.stride,
                needed,
                available: markov.len(),
            });
        }
        Ok((alpha, beta))
    }

    /// Realizes `markov`: H(0) = U S V', truncated to order n, gives
    /// A = S^-1/2 U' H(1) V S^-1/2, B = first r columns of S^1/2 V', C = first m rows of
    /// U S^1/2, D = Y0.
    pub fn realize(&self, markov: &MarkovParameters) -> Result<Realization> {
        let hankel = self.decompose(markov)?;
        hankel.realize(self.order(&hankel)?)
    }

    /// The order these settings choose from a decomposition's singular values.
    pub fn order(&self, hankel: &HankelDecomposition) -> Result<usize> {
        select_order(&hankel.sigma, hankel.rank, self.params.order)
    }

    /// The thin SVD of H(0) and the shifted H(1) of `markov`, from which a realization of any
    /// order up to [`HankelDecomposition::max_order`] is read without another SVD.
    pub fn decompose(&self, markov: &MarkovParameters) -> Result<HankelDecomposition> {
        let (alpha, beta) = self.hankel_size(markov)?;
        let stride = self.params.stride;
        let mut h0 = hankel_strided(markov, alpha, beta, stride, 0);
        if !h0.is_all_finite() {
            return Err(EraError::NumericalFailure("the Markov parameters"));
        }
        // Scaling by a power of two is exact and keeps the SVD's sums of squares in range
        // whatever the units of the data; the singular values are scaled back.
        let scale = crate::binary_scale(h0.norm_max());
        h0 /= scale;
        let svd = h0
            .thin_svd()
            .map_err(|_| EraError::Decomposition("the Hankel singular value decomposition"))?;
        let sigma: Vec<f64> = svd.S().column_vector().iter().map(|s| s * scale).collect();
        let rank = numerical_rank(&sigma, h0.nrows(), h0.ncols());
        Ok(HankelDecomposition {
            u: svd.U().to_owned(),
            v: svd.V().to_owned(),
            sigma,
            rank,
            h1: hankel_strided(markov, alpha, beta, stride, 1),
            blocks: (alpha, beta, stride),
            d: markov.get(0).to_owned(),
            dt: markov.dt(),
        })
    }
}

/// H(0) = U S V' and H(1) of one set of Markov parameters (see [`Era::decompose`]).
#[derive(Debug, Clone)]
pub struct HankelDecomposition {
    u: Mat<f64>,
    v: Mat<f64>,
    sigma: Vec<f64>,
    rank: usize,
    h1: Mat<f64>,
    /// alpha, beta and the stride.
    blocks: (usize, usize, usize),
    d: Mat<f64>,
    dt: f64,
}

impl HankelDecomposition {
    /// All singular values of H(0), non-increasing.
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma
    }

    /// The largest order a realization can have: the numerical rank of H(0), and no more than
    /// its rows or columns.
    pub fn max_order(&self) -> usize {
        self.rank.min(self.u.ncols())
    }

    /// The realization of order `n`.
    pub fn realize(&self, n: usize) -> Result<Realization> {
        self.truncate(&self.core(n)?, n)
    }

    /// U_n' H(1) V_n, whose leading k x k block is the core of every order k <= n.
    pub(crate) fn core(&self, n: usize) -> Result<Mat<f64>> {
        let (rows, columns) = (self.u.nrows(), self.v.nrows());
        if n > rows || n > columns {
            return Err(EraError::OrderExceedsHankel {
                order: n,
                rows,
                columns,
            });
        }
        if n > self.rank {
            return Err(EraError::OrderTooHigh {
                requested: n,
                rank: self.rank,
            });
        }
        Ok(self.u.subcols(0, n).transpose() * &self.h1 * self.v.subcols(0, n))
    }

    /// The realization of order `n` from a core of order at least `n`.
    pub(crate) fn truncate(&self, core: &Mat<f64>, n: usize) -> Result<Realization> {
        let (alpha, beta, stride) = self.blocks;
        let (m, r) = (self.d.nrows(), self.d.ncols());
        let (u, v) = (self.u.subcols(0, n), self.v.subcols(0, n));
        let sqrt_s: Vec<f64> = self.sigma[..n].iter().map(|s| s.sqrt()).collect();
        let a = Mat::from_fn(n, n, |i, j| core[(i, j)] / (sqrt_s[i] * sqrt_s[j]));
        let b = Mat::from_fn(n, r, |i, j| sqrt_s[i] * v[(j, i)]);
        let c = Mat::from_fn(m, n, |i, j| u[(i, j)] * sqrt_s[j]);
        let emac_blocks = EmacBlocks {
            alpha,
            beta,
            stride,
            observability_last: Mat::from_fn(m, n, |i, j| u[((alpha - 1) * m + i, j)] * sqrt_s[j]),
            controllability_last: Mat::from_fn(n, r, |i, j| sqrt_s[i] * v[((beta - 1) * r + j, i)]),
        };
        let realization = Realization {
            a,
            b,
            c,
            d: self.d.clone(),
            dt: self.dt,
            hankel_singular_values: self.sigma.clone(),
            emac_blocks: Some(emac_blocks),
        };
        realization.check_finite()?;
        Ok(realization)
    }
}

/// Singular values above sigma_1 * max(rows, cols) * eps * 10 count towards the rank.
pub fn numerical_rank(sigma: &[f64], rows: usize, cols: usize) -> usize {
    let Some(&first) = sigma.first() else {
        return 0;
    };
    let tol = first * rows.max(cols) as f64 * f64::EPSILON * 10.0;
    sigma.iter().take_while(|s| **s > tol).count()
}

/// The order chosen by `selection` from non-increasing singular values of numerical rank `rank`.
pub fn select_order(sigma: &[f64], rank: usize, selection: OrderSelection) -> Result<usize> {
    if rank == 0 {
        return Err(EraError::OrderTooHigh {
            requested: 1,
            rank: 0,
        });
    }
    match selection {
        OrderSelection::Fixed(n) => Ok(n),
        OrderSelection::LargestGap { even, max } => {
            let step = if even { 2 } else { 1 };
            let limit = max.map_or(rank, |m| m.min(rank));
            let mut best: Option<(usize, f64)> = None;
            let mut n = step;
            // sigma_(n+1) must exist: the full size of the Hankel matrix cannot be judged.
            while n <= limit && n < sigma.len() {
                let next = sigma[n].max(f64::MIN_POSITIVE);
                let gap = sigma[n - 1] / next;
                if best.is_none_or(|(_, g)| gap > g) {
                    best = Some((n, gap));
                }
                n += step;
            }
            best.map(|(n, _)| n).ok_or(EraError::OrderTooHigh {
                requested: step,
                rank: limit,
            })
        }
        OrderSelection::AboveNoise { level, even, max } => {
            let step = if even { 2 } else { 1 };
            let limit = max.map_or(rank, |m| m.min(rank));
            let above = sigma.iter().take(limit).take_while(|s| **s > level).count();
            Ok((above - above % step).max(step).min(limit.max(step)))
        }
        OrderSelection::Energy { fraction } => {
            let total: f64 = sigma.iter().map(|s| s * s).sum();
            let mut acc = 0.0;
            for (i, s) in sigma.iter().enumerate().take(rank) {
                acc += s * s;
                if acc >= fraction * total {
                    return Ok(i + 1);
                }
            }
            Ok(rank)
        }
    }
}
