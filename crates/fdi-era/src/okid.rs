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
    ///
    /// Every channel must carry information: an input or output that is constant over the
    /// record (zero included) is an error, and when the regression turns out singular because
    /// two channels are proportional, the error names them.
    pub fn estimate(&self, record: &Record<'_>) -> Result<OkidEstimate> {
        let p = self.observer_order_for(record);
        let stats = ChannelStats::of(record);
        self.check_record(record, &stats, p)?;
        stats.check_constant(record)?;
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
        let p = self.observer_order_for(record);
        let stats = ChannelStats::of(record);
        self.check_record(record, &stats, p)?;
        let constant = |list: &[Stat]| -> Vec<usize> {
            (0..list.len()).filter(|&j| list[j].is_constant()).collect()
        };
        let dropped = DroppedChannels {
            inputs: constant(&stats.inputs),
            outputs: constant(&stats.outputs),
        };
        if dropped.is_empty() {
            let estimate = self
                .solve(record, &stats, p)
                .map_err(|e| explain_failure(e, record))?;
            return Ok((estimate, dropped));
        }
        if dropped.inputs.len() == record.n_inputs() {
            return Err(EraError::Shape(
                "every input is constant over the record: nothing excites the structure".into(),
            ));
        }
        if dropped.outputs.len() == record.n_outputs() {
            return Err(EraError::Shape(
                "every output is constant over the record: nothing was measured".into(),
            ));
        }
        let keep_u: Vec<usize> = (0..record.n_inputs())
            .filter(|j| !dropped.inputs.contains(j))
            .collect();
        let keep_y: Vec<usize> = (0..record.n_outputs())
            .filter(|i| !dropped.outputs.contains(i))
            .collect();
        let n = record.samples();
        let u = Mat::from_fn(n, keep_u.len(), |k, j| record.inputs[(k, keep_u[j])]);
        let y = Mat::from_fn(n, keep_y.len(), |k, i| record.outputs[(k, keep_y[i])]);
        let sub = Record::new(record.dt, u.as_ref(), y.as_ref())?;
        let sub_stats = ChannelStats {
            inputs: keep_u.iter().map(|&j| stats.inputs[j]).collect(),
            outputs: keep_y.iter().map(|&i| stats.outputs[i]).collect(),
        };
        let estimate = self
            .solve(&sub, &sub_stats, p)
            .map_err(|e| explain_failure(e, &sub))?;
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
        Ok((
            OkidEstimate {
                markov: MarkovParameters::new(record.dt, blocks)?,
                observer_order: p,
                condition: estimate.condition,
                residual_rms,
            },
            dropped,
        ))
    }

    fn observer_order_for(&self, record: &Record<'_>) -> usize {
        let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
        self.params.observer_order.unwrap_or_else(|| {
            let base = default_observer_order(r, m, n);
            let needed = self
                .params
                .target_order
                .map_or(0, |order| (2 * order).div_ceil(m));
            base.max(needed)
        })
    }

    /// Values lost to underflow, or too few samples for the observer.
    fn check_record(&self, record: &Record<'_>, stats: &ChannelStats, p: usize) -> Result<()> {
        for (what, list) in [("input", &stats.inputs), ("output", &stats.outputs)] {
            for (j, st) in list.iter().enumerate() {
                if st.peak > 0.0 && st.peak < 1e-290 {
                    return Err(EraError::Degenerate(format!(
                        "{what} {} peaks at {:.1e}: values this small lose their precision; \
                         record it in other units",
                        j + 1,
                        st.peak
                    )));
                }
            }
        }
        let n = record.samples();
        let q = record.n_inputs() + p * (record.n_inputs() + record.n_outputs());
        if n < p + q {
            return Err(EraError::TooShort(format!(
                "{n} samples cannot determine an observer of order {p}: the regression has {q} \
                 unknowns per output and needs at least {} samples",
                p + q
            )));
        }
        Ok(())
    }

    fn solve(&self, record: &Record<'_>, stats: &ChannelStats, p: usize) -> Result<OkidEstimate> {
        let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
        let w = r + m;
        // Every channel is scaled by a power of two to a peak magnitude in [1, 2): exact in
        // floating point, so the estimate is unchanged, but sums of squares can no longer
        // overflow (forces in kN and accelerations in micro-g alike).
        let su: Vec<f64> = stats.inputs.iter().map(Stat::scale).collect();
        let sy: Vec<f64> = stats.outputs.iter().map(Stat::scale).collect();
        let scales: Vec<f64> = su.iter().chain(&sy).copied().collect();
        let (mut coeffs, condition, mut residual_rms) = match self.params.solver {
            OkidSolver::NormalEquations => {
                solve_normal(record, &scales, p, self.params.regularization)?
            }
            OkidSolver::Qr => {
                let u = Mat::from_fn(n, r, |k, j| record.inputs[(k, j)] / su[j]);
                let y = Mat::from_fn(n, m, |k, i| record.outputs[(k, i)] / sy[i]);
                let scaled = Record {
                    dt: record.dt,
                    inputs: u.as_ref(),
                    outputs: y.as_ref(),
                };
                let (x, condition) = solve_qr(&scaled, p, self.params.regularization)?;
                let rms = residuals(&scaled, p, &x);
                (x, condition, rms)
            }
        };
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
        for i in 0..m {
            for c in 0..coeffs.nrows() {
                coeffs[(c, i)] *= sy[i] / regressor_scale(c);
            }
            residual_rms[i] *= sy[i];
        }
        if !coeffs.is_all_finite() {
            return Err(EraError::NumericalFailure("the OKID regression"));
        }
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

/// Channels [`Okid::estimate_dropping_constant`] left out (0-based indices).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct DroppedChannels {
    /// Constant inputs.
    pub inputs: Vec<usize>,
    /// Constant outputs.
    pub outputs: Vec<usize>,
}

impl DroppedChannels {
    /// No channel was left out.
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty() && self.outputs.is_empty()
    }
}

/// Fails with [`EraError::SilentChannel`] or [`EraError::ConstantChannel`] for the first input
/// or output of `record` that is constant over the record.
pub fn check_channels(record: &Record<'_>) -> Result<()> {
    ChannelStats::of(record).check_constant(record)
}

/// Like [`check_channels`] for the outputs only (an impulse record's inputs are zero but for
/// their pulses).
pub fn check_outputs(record: &Record<'_>) -> Result<()> {
    match (0..record.n_outputs()).find(|&i| Stat::of(record.outputs, i).is_constant()) {
        Some(i) => Err(constant_error("output", record.outputs, i)),
        None => Ok(()),
    }
}

/// The outputs of `record` that are constant over it (0-based): what a stuck or disconnected
/// sensor looks like.
pub fn constant_outputs(record: &Record<'_>) -> Vec<usize> {
    (0..record.n_outputs())
        .filter(|&i| Stat::of(record.outputs, i).is_constant())
        .collect()
}

/// Range of one channel, from a single pass over it.
#[derive(Debug, Clone, Copy)]
struct Stat {
    lo: f64,
    hi: f64,
    peak: f64,
}

impl Stat {
    fn of(m: MatRef<'_, f64>, j: usize) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut visit = |x: f64| {
            if x < lo {
                lo = x;
            }
            if x > hi {
                hi = x;
            }
        };
        match m.col(j).try_as_col_major() {
            Some(col) => col.as_slice().iter().for_each(|&x| visit(x)),
            None => m.col(j).iter().for_each(|&x| visit(x)),
        }
        Self {
            lo,
            hi,
            peak: lo.abs().max(hi.abs()),
        }
    }

    /// All samples agree to 1e-12 of the largest magnitude: a constant carries no dynamic
    /// information and makes every lag of it the same regressor.
    fn is_constant(&self) -> bool {
        self.hi - self.lo <= 1e-12 * self.peak
    }

    /// The power of two at or below the peak (1 for a silent channel).
    fn scale(&self) -> f64 {
        crate::binary_scale(self.peak)
    }
}

/// [`Stat`] of every input and output.
struct ChannelStats {
    inputs: Vec<Stat>,
    outputs: Vec<Stat>,
}

impl ChannelStats {
    fn of(record: &Record<'_>) -> Self {
        Self {
            inputs: (0..record.n_inputs())
                .map(|j| Stat::of(record.inputs, j))
                .collect(),
            outputs: (0..record.n_outputs())
                .map(|i| Stat::of(record.outputs, i))
                .collect(),
        }
    }

    fn check_constant(&self, record: &Record<'_>) -> Result<()> {
        for (what, list, m) in [
            ("input", &self.inputs, record.inputs),
            ("output", &self.outputs, record.outputs),
        ] {
            if let Some(j) = list.iter().position(Stat::is_constant) {
                return Err(constant_error(what, m, j));
            }
        }
        Ok(())
    }
}

fn constant_error(what: &'static str, m: MatRef<'_, f64>, j: usize) -> EraError {
    let value = m.col(j).iter().next().copied().unwrap_or(0.0);
    if value == 0.0 {
        EraError::SilentChannel {
            what,
            column: j + 1,
        }
    } else {
        EraError::ConstantChannel {
            what,
            column: j + 1,
            value,
        }
    }
}

/// Replaces a rank-deficiency or overflow error by a more specific one when a channel is to
/// blame: values lost to underflow, a single spike that dwarfs the rest of the channel, or two
/// proportional channels (cosine within 1e-9 of one). No observer order fixes those.
fn explain_failure(err: EraError, record: &Record<'_>) -> EraError {
    if !matches!(
        err,
        EraError::RankDeficient { .. } | EraError::NumericalFailure(_)
    ) {
        return err;
    }
    let (r, m) = (record.n_inputs(), record.n_outputs());
    for (what, mat) in [("input", record.inputs), ("output", record.outputs)] {
        for j in 0..mat.ncols() {
            let col = mat.col(j);
            let (at, peak) = col.iter().enumerate().fold((0, 0.0f64), |(i, p), (k, x)| {
                if x.abs() > p { (k, x.abs()) } else { (i, p) }
            });
            let energy: f64 = col.iter().map(|x| (x / peak).powi(2)).sum();
            if peak > 0.0 && energy < 1.0 / 0.999 {
                return EraError::Degenerate(format!(
                    "{what} {} is one spike: sample {} ({:e}) holds over 99.9 % of its energy \
                     (a glitch or an overflow marker in the recording?)",
                    j + 1,
                    at + 1,
                    col[at]
                ));
            }
        }
    }
    let channel = |c: usize| {
        if c < r {
            ("input", c + 1, record.inputs.col(c))
        } else {
            ("output", c - r + 1, record.outputs.col(c - r))
        }
    };
    for a in 0..r + m {
        for b in a + 1..r + m {
            let (wa, ia, ca) = channel(a);
            let (wb, ib, cb) = channel(b);
            let dot: f64 = ca.iter().zip(cb.iter()).map(|(x, y)| x * y).sum();
            let cosine = dot / (ca.norm_l2() * cb.norm_l2());
            if cosine.abs() > 1.0 - 1e-9 {
                return EraError::ProportionalChannels {
                    first: format!("{wa} {ia}"),
                    second: format!("{wb} {ib}"),
                };
            }
        }
    }
    err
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

/// Samples as columns: v(k) = [u(k); y(k)] / scale, a w x N matrix with contiguous columns.
fn stacked(record: &Record<'_>, scales: &[f64]) -> Mat<f64> {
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
fn normal_equations_of(v: &Mat<f64>, r: usize, p: usize) -> (Mat<f64>, Mat<f64>) {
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
fn solve_normal(
    record: &Record<'_>,
    scales: &[f64],
    p: usize,
    lambda: f64,
) -> Result<(Mat<f64>, f64, Vec<f64>)> {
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
            let yy: f64 = (p..v.ncols()).map(|k| v[(r + j, k)].powi(2)).sum();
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
