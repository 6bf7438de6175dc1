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

mod channels;
mod order;
mod regression;
mod spectral;

use faer::Mat;

use crate::error::{EraError, Result};
use crate::markov::MarkovParameters;
use crate::record::Record;

use channels::{ChannelStats, Stat, explain_failure};
pub use channels::{DroppedChannels, check_channels, check_outputs, constant_outputs};
pub use order::{MAX_OBSERVER_ORDER, ObserverOrderScan, max_observer_order, scan_observer_order};
pub use regression::{normal_equations, regressor};
use regression::{residuals, solve_normal, solve_qr, solve_truncated};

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
    /// Observer order p. `None` chooses it from the record: the minimum of BIC of the one-step
    /// prediction residual, raised so the observer can do without any one output
    /// ([`scan_observer_order`]).
    pub observer_order: Option<usize>,
    /// Number of system Markov parameters to return (Y0 included).
    pub markov_count: usize,
    /// Tikhonov regularisation added to the unit diagonal of the scaled normal equations.
    pub regularization: f64,
    /// Least-squares solver.
    pub solver: OkidSolver,
    /// The model order the Markov parameters must support, when known: the observer order
    /// chosen from the record is at least ceil(2 n / outputs), since OKID estimates have rank
    /// at most p * outputs.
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
            return Err(EraError::CountSetting {
                name: "the observer order",
                value: 0,
                rule: "be at least 1",
            });
        }
        if self.markov_count == 0 {
            return Err(EraError::CountSetting {
                name: "the number of Markov parameters",
                value: self.markov_count,
                rule: "be at least 1",
            });
        }
        if !(self.regularization.is_finite() && self.regularization >= 0.0) {
            return Err(EraError::Setting {
                name: "the regularisation",
                value: self.regularization,
                rule: "be finite and non-negative",
            });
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
    /// `Some(rank)` when the regression had no unique solution (noise-free data, or more
    /// lagged outputs than the data can tell apart) and the minimum-norm solution of its
    /// truncated SVD was taken instead: `rank` of [`OkidEstimate::unknowns`] directions were
    /// determined. The system Markov parameters do not depend on the null directions.
    pub deficient_rank: Option<usize>,
    /// Unknowns of the regression per output, r + p (r + m).
    pub unknowns: usize,
    /// Directions of the regression (for the output that set aside most) whose coefficient
    /// could not be told from noise and was taken as zero: the regression was ill-conditioned
    /// (band-limited or swept inputs), 0 when it was solved plainly.
    pub insignificant: usize,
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
    ///
    /// Every channel must carry information: an input or output that is constant over the
    /// record (zero included) is an error, and when the regression turns out singular because
    /// two channels are proportional, the error names them.
    pub fn estimate(&self, record: &Record<'_>) -> Result<OkidEstimate> {
        let stats = ChannelStats::of(record);
        check_underflow(&stats)?;
        stats.check_constant(record)?;
        let p = self.observer_order_for(record)?;
        check_length(record, p)?;
        self.solve(record, &stats, p)
            .map_err(|e| explain_failure(e, record))
    }

    /// Like [`Okid::estimate`], but a channel that is constant over the record (a stuck or
    /// disconnected sensor, a dead actuator whose force is measured) is left out of the
    /// regression and given zero Markov parameters, so that the failure shows up downstream
    /// instead of stopping the estimate. The channels left out are returned (0-based). The
    /// observer order is the one the full record would get, so estimates stay comparable.
    pub fn estimate_dropping_constant(
        &self,
        record: &Record<'_>,
    ) -> Result<(OkidEstimate, DroppedChannels)> {
        let stats = ChannelStats::of(record);
        check_underflow(&stats)?;
        let dropped = constant_channels(&stats);
        if dropped.is_empty() {
            let p = self.observer_order_for(record)?;
            check_length(record, p)?;
            let estimate = self
                .solve(record, &stats, p)
                .map_err(|e| explain_failure(e, record))?;
            return Ok((estimate, dropped));
        }
        check_something_left(record, &dropped)?;
        let keep_u = complement(record.n_inputs(), &dropped.inputs);
        let keep_y = complement(record.n_outputs(), &dropped.outputs);
        let n = record.samples();
        let u = Mat::from_fn(n, keep_u.len(), |k, j| record.inputs[(k, keep_u[j])]);
        let y = Mat::from_fn(n, keep_y.len(), |k, i| record.outputs[(k, keep_y[i])]);
        let sub = Record::new(record.dt, u.as_ref(), y.as_ref())?;
        let sub_stats = ChannelStats {
            inputs: keep_u.iter().map(|&j| stats.inputs[j]).collect(),
            outputs: keep_y.iter().map(|&i| stats.outputs[i]).collect(),
        };
        // Without a configured observer order, the channels that carry information choose it.
        let p = self.observer_order_for(&sub)?;
        check_length(record, p)?;
        let estimate = self
            .solve(&sub, &sub_stats, p)
            .map_err(|e| explain_failure(e, &sub))?;
        Ok((widen(estimate, record, &keep_u, &keep_y)?, dropped))
    }

    /// The observer order for `record`: as configured, or chosen from the record itself by
    /// [`scan_observer_order`], at least ceil(2 n / m) when a target order n is given.
    fn observer_order_for(&self, record: &Record<'_>) -> Result<usize> {
        if let Some(p) = self.params.observer_order {
            return Ok(p);
        }
        Ok(scan_observer_order(std::slice::from_ref(record), self.minimum_order(record))?.chosen)
    }

    /// The least observer order the target model order needs (OKID estimates have rank at
    /// most p * outputs), 1 without a target.
    pub fn minimum_order(&self, record: &Record<'_>) -> usize {
        self.params
            .target_order
            .map_or(1, |order| (2 * order).div_ceil(record.n_outputs().max(1)))
    }

    /// The estimate at observer order `p` from a record whose channels all carry information.
    fn solve(&self, record: &Record<'_>, stats: &ChannelStats, p: usize) -> Result<OkidEstimate> {
        let (r, m) = (record.n_inputs(), record.n_outputs());
        // Every channel is scaled by a power of two to a peak magnitude in [1, 2): exact in
        // floating point, so the estimate is unchanged, but sums of squares can no longer
        // overflow (forces in kN and accelerations in micro-g alike).
        let su: Vec<f64> = stats.inputs.iter().map(Stat::scale).collect();
        let sy: Vec<f64> = stats.outputs.iter().map(Stat::scale).collect();
        let mut fit = self.fit_scaled(record, &su, &sy, p)?;
        unscale(&mut fit, &su, &sy);
        if !fit.coeffs.is_all_finite() {
            return Err(EraError::NumericalFailure("the OKID regression"));
        }
        // coeffs is q x m: row blocks [D'; Ybar_1'; ...; Ybar_p'].
        let d = fit
            .coeffs
            .as_ref()
            .submatrix(0, 0, r, m)
            .transpose()
            .to_owned();
        let observer = observer_markov(&fit.coeffs, r, m, p);
        let blocks = system_markov_from_observer(&d, &observer, self.params.markov_count);
        Ok(OkidEstimate {
            markov: MarkovParameters::new(record.dt, blocks)?,
            observer_order: p,
            condition: fit.condition,
            residual_rms: fit.residual_rms,
            deficient_rank: fit.deficient_rank,
            unknowns: r + p * (r + m),
            insignificant: fit.insignificant,
        })
    }

    /// Solves the regression of the channels scaled by `su` and `sy` with the configured
    /// solver, or by truncated SVD when it has no unique solution and no channel is to blame.
    fn fit_scaled(
        &self,
        record: &Record<'_>,
        su: &[f64],
        sy: &[f64],
        p: usize,
    ) -> Result<ScaledFit> {
        let scales: Vec<f64> = su.iter().chain(sy).copied().collect();
        let solved = match self.params.solver {
            OkidSolver::NormalEquations => {
                solve_normal(record, &scales, p, self.params.regularization)
                    .map(|n| (n.x, n.condition, n.residual_rms, n.insignificant))
            }
            OkidSolver::Qr => {
                let (u, y) = scaled_channels(record, su, sy);
                let scaled = Record {
                    dt: record.dt,
                    inputs: u.as_ref(),
                    outputs: y.as_ref(),
                };
                solve_qr(&scaled, p, self.params.regularization).map(|(x, condition)| {
                    let rms = residuals(&scaled, p, &x);
                    (x, condition, rms, 0)
                })
            }
        };
        match solved {
            Ok((coeffs, condition, residual_rms, insignificant)) => Ok(ScaledFit {
                coeffs,
                condition,
                residual_rms,
                deficient_rank: None,
                insignificant,
            }),
            Err(e @ EraError::RankDeficient { .. }) => {
                // A channel to blame (two proportional inputs, a spike) is an error no solver
                // fixes; otherwise the regression merely has no unique solution.
                let e = explain_failure(e, record);
                if !matches!(e, EraError::RankDeficient { .. }) {
                    return Err(e);
                }
                minimum_norm_fit(record, su, sy, p)
            }
            Err(e) => Err(e),
        }
    }
}

/// The regression of the scaled channels, solved.
struct ScaledFit {
    /// q x m coefficients: row c multiplies regressor c, column i predicts output i.
    coeffs: Mat<f64>,
    /// Condition estimate of the scaled regression.
    condition: f64,
    /// One-step residual RMS per output.
    residual_rms: Vec<f64>,
    /// The rank of a truncated-SVD solution short of full.
    deficient_rank: Option<usize>,
    /// Directions set aside as insignificant.
    insignificant: usize,
}

/// The inputs and outputs of `record` divided by their scales `su` and `sy`.
fn scaled_channels(record: &Record<'_>, su: &[f64], sy: &[f64]) -> (Mat<f64>, Mat<f64>) {
    let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
    (
        Mat::from_fn(n, r, |k, j| record.inputs[(k, j)] / su[j]),
        Mat::from_fn(n, m, |k, i| record.outputs[(k, i)] / sy[i]),
    )
}

/// The minimum-norm solution of the truncated SVD, for a regression without a unique one.
fn minimum_norm_fit(record: &Record<'_>, su: &[f64], sy: &[f64], p: usize) -> Result<ScaledFit> {
    let (u, y) = scaled_channels(record, su, sy);
    let scaled = Record {
        dt: record.dt,
        inputs: u.as_ref(),
        outputs: y.as_ref(),
    };
    let t = solve_truncated(&scaled, p)?;
    let rms = residuals(&scaled, p, &t.x);
    let q = t.x.nrows();
    let deficient = (t.rank < q).then_some(t.rank);
    Ok(ScaledFit {
        coeffs: t.x,
        condition: t.condition,
        residual_rms: rms,
        deficient_rank: deficient,
        insignificant: t.insignificant,
    })
}

/// Undoes the channel scaling of a fit: its coefficients and residuals in the record's units.
fn unscale(fit: &mut ScaledFit, su: &[f64], sy: &[f64]) {
    let (r, m) = (su.len(), sy.len());
    let w = r + m;
    // Row c of coeffs multiplies regressor c (an input or output at some lag), column i
    // predicts output i: undo both scalings.
    let regressor_scale = |c: usize| {
        if c < r {
            su[c]
        } else {
            let within = (c - r) % w;
            if within < r {
                su[within]
            } else {
                sy[within - r]
            }
        }
    };
    for (i, &scale) in sy.iter().enumerate() {
        for c in 0..fit.coeffs.nrows() {
            fit.coeffs[(c, i)] *= scale / regressor_scale(c);
        }
        fit.residual_rms[i] *= scale;
    }
}

/// The observer Markov parameters (Ybar_i^u, Ybar_i^y), i = 1..p, from the q x m
/// coefficients, whose row blocks are [D'; Ybar_1'; ...; Ybar_p'].
fn observer_markov(coeffs: &Mat<f64>, r: usize, m: usize, p: usize) -> Vec<(Mat<f64>, Mat<f64>)> {
    let w = r + m;
    (0..p)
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
        .collect()
}

/// The channels of `stats` that are constant over the record.
fn constant_channels(stats: &ChannelStats) -> DroppedChannels {
    let constant = |list: &[Stat]| -> Vec<usize> {
        (0..list.len()).filter(|&j| list[j].is_constant()).collect()
    };
    DroppedChannels {
        inputs: constant(&stats.inputs),
        outputs: constant(&stats.outputs),
    }
}

/// Dropping every input or every output leaves nothing to identify: an error.
fn check_something_left(record: &Record<'_>, dropped: &DroppedChannels) -> Result<()> {
    if dropped.inputs.len() == record.n_inputs() {
        return Err(EraError::NoExcitation);
    }
    if dropped.outputs.len() == record.n_outputs() {
        return Err(EraError::NothingMeasured);
    }
    Ok(())
}

/// The indices 0..count not in `dropped`, in order.
fn complement(count: usize, dropped: &[usize]) -> Vec<usize> {
    (0..count).filter(|j| !dropped.contains(j)).collect()
}

/// An estimate of the kept channels `keep_u`, `keep_y` of `record`, widened to all of them:
/// dropped channels get zero Markov parameters and residuals.
fn widen(
    estimate: OkidEstimate,
    record: &Record<'_>,
    keep_u: &[usize],
    keep_y: &[usize],
) -> Result<OkidEstimate> {
    let (m, r) = (record.n_outputs(), record.n_inputs());
    let blocks = estimate
        .markov
        .blocks()
        .iter()
        .map(|b| {
            let mut full = Mat::<f64>::zeros(m, r);
            for (bi, &i) in keep_y.iter().enumerate() {
                for (bj, &j) in keep_u.iter().enumerate() {
                    full[(i, j)] = b[(bi, bj)];
                }
            }
            full
        })
        .collect();
    let mut residual_rms = vec![0.0; m];
    for (bi, &i) in keep_y.iter().enumerate() {
        residual_rms[i] = estimate.residual_rms[bi];
    }
    Ok(OkidEstimate {
        markov: MarkovParameters::new(record.dt, blocks)?,
        observer_order: estimate.observer_order,
        condition: estimate.condition,
        residual_rms,
        deficient_rank: estimate.deficient_rank,
        unknowns: estimate.unknowns,
        insignificant: estimate.insignificant,
    })
}

/// Values lost to underflow are an error: their precision is gone.
fn check_underflow(stats: &ChannelStats) -> Result<()> {
    for (what, list) in [("input", &stats.inputs), ("output", &stats.outputs)] {
        for (j, st) in list.iter().enumerate() {
            if st.peak > 0.0 && st.peak < 1e-290 {
                return Err(EraError::UnderflowChannel {
                    what,
                    column: j + 1,
                    peak: st.peak,
                });
            }
        }
    }
    Ok(())
}

/// Too few samples for an observer of order `p` are an error.
fn check_length(record: &Record<'_>, p: usize) -> Result<()> {
    let n = record.samples();
    let q = record.n_inputs() + p * (record.n_inputs() + record.n_outputs());
    if n < p + q {
        return Err(EraError::ObserverTooShort {
            samples: n,
            observer_order: p,
            unknowns: q,
            needed: p + q,
        });
    }
    Ok(())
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
    let (m, r) = (d.nrows(), d.ncols());
    // All Y stacked in one tall matrix, and the coefficients in reverse lag order
    // [Ybar_q^y ... Ybar_1^y], so that each step is one product with the q blocks above it
    // and allocates nothing: the recursion runs to thousands of steps when sizing the Hankel
    // matrix.
    let mut tall = Mat::<f64>::zeros(count * m, r);
    tall.as_mut().submatrix_mut(0, 0, m, r).copy_from(d);
    let reversed = Mat::from_fn(m, p * m, |a, c| observer[p - 1 - c / m].1[(a, c % m)]);
    for k in 1..count {
        let q = k.min(p);
        let (above, mut below) = tall.as_mut().split_at_row_mut(k * m);
        let mut yk = below.as_mut().submatrix_mut(0, 0, m, r);
        if k <= p {
            yk.copy_from(&observer[k - 1].0);
        }
        faer::linalg::matmul::matmul(
            yk,
            faer::Accum::Add,
            reversed.as_ref().subcols((p - q) * m, q * m),
            above.as_ref().subrows((k - q) * m, q * m),
            1.0,
            faer::Par::Seq,
        );
    }
    y.extend((0..count).map(|k| tall.as_ref().subrows(k * m, m).to_owned()));
    y
}
