//! The observer order from the data: the Schwarz (Bayesian) information criterion of the
//! one-step prediction residual.
//!
//! OKID regresses y(k) on u(k) and p past samples of u and y. Too few lags leave the observer
//! far from the Kalman predictor, and the Markov parameters biased (lightly damped modes go
//! missing first); too many fit noise and cost time. The residual of the regression tells
//! which: it falls steeply while the lags still carry dynamics, then flattens towards the
//! innovation variance. For each p the criterion
//!
//! BIC(p) = sum over records of [ N' sum_i ln sigma_i^2(p) + ln(N') m q(p) ]
//!
//! (N' regression rows of the record, sigma_i^2 the residual variance of output i, m outputs,
//! q(p) = r + p (r + m) unknowns per output) weighs the fit against the parameters spent, and
//! the observer order is its minimiser. Noise-free data fit exactly from the observability
//! index on: their residual reaches the numerical floor, and the order is one lag more than
//! the first that does, so that the observer's p m states exceed the model order ERA must find.

use faer::{Mat, Side};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::regression::{normal_equations_of, stacked};
use crate::error::{EraError, Result};
use crate::record::Record;

/// Residual variances below this fraction of an output's mean square count as an exact fit:
/// the residual of the normal equations, y'y - |L^-1 r|^2, cancels to far less than this, and
/// data this clean (noise below 3e-5 of the RMS) identify as well as noise-free ones.
const RESIDUAL_FLOOR: f64 = 1e-9;

/// The search starts with observer orders up to this and doubles the range while the
/// criterion's minimum lies in its upper half.
const FIRST_SCAN: usize = 8;

/// Largest observer order the search considers.
pub const MAX_OBSERVER_ORDER: usize = 60;

/// Largest number of unknowns per output the search considers (the normal equations are
/// q x q).
const MAX_UNKNOWNS: usize = 600;

/// What the observer-order search found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObserverOrderScan {
    /// The observer order chosen.
    pub chosen: usize,
    /// The orders evaluated, 1, 2, ...
    pub orders: Vec<usize>,
    /// BIC of each order (summed over the records).
    pub criterion: Vec<f64>,
    /// RMS one-step residual of each order relative to the outputs' RMS, averaged over outputs
    /// and records.
    pub relative_residual: Vec<f64>,
    /// The residual reached the numerical floor: the records are noise-free.
    pub exact: bool,
    /// The output (0-based) whose loss needs the most lags, when that raised the order above
    /// the minimum of the full regression's criterion.
    #[serde(default)]
    pub sensor_loss: Option<usize>,
    /// The order the criterion chooses with each output left out (empty for one output or
    /// noise-free data).
    #[serde(default)]
    pub loss_orders: Vec<usize>,
    /// Records the criterion was computed on.
    pub records: usize,
}

impl ObserverOrderScan {
    /// One line for reports: "observer order 8 (BIC minimum over p = 1..16 on 4 records)".
    pub fn describe(&self) -> String {
        let last = self.orders.last().copied().unwrap_or(0);
        let records = if self.records == 1 {
            "the record".to_string()
        } else {
            format!("{} records", self.records)
        };
        if self.exact {
            format!(
                "observer order {} (noise-free data: one lag above the first exact fit, over \
                 p = 1..{last} on {records})",
                self.chosen
            )
        } else {
            let raised = self.sensor_loss.map_or(String::new(), |i| {
                format!(", enough for the observer to do without output {}", i + 1)
            });
            format!(
                "observer order {} (minimum of the information criterion BIC of the one-step \
                 prediction residual over p = 1..{last} on {records}{raised})",
                self.chosen
            )
        }
    }
}

/// The largest observer order a record of `samples` samples supports with four samples per
/// unknown, within [`MAX_OBSERVER_ORDER`] and the unknowns the search is willing to solve for.
pub fn max_observer_order(inputs: usize, outputs: usize, samples: usize) -> usize {
    let w = inputs + outputs;
    let mut p = MAX_OBSERVER_ORDER.min((MAX_UNKNOWNS.saturating_sub(inputs) / w.max(1)).max(1));
    // q = r + p w unknowns per output, from N - p equations: keep N - p >= 4 q.
    while p > 1 && samples < p + 4 * (inputs + p * w) {
        p -= 1;
    }
    p
}

/// Chooses the observer order of `records` (same channels; each scaled as OKID scales it) by
/// the information criterion, searching p = `min`.. up to what every record supports.
pub fn scan_observer_order(records: &[Record<'_>], min: usize) -> Result<ObserverOrderScan> {
    let Some(first) = records.first() else {
        return Err(EraError::Empty {
            what: "records to choose an observer order on",
        });
    };
    let (r, m) = (first.n_inputs(), first.n_outputs());
    if let Some(k) = records
        .iter()
        .position(|rec| rec.n_inputs() != r || rec.n_outputs() != m)
    {
        return Err(EraError::RecordsDiffer {
            record: k + 1,
            channels: (records[k].n_inputs(), records[k].n_outputs()),
            first: (r, m),
        });
    }
    let supported = records
        .iter()
        .map(|rec| max_observer_order(r, m, rec.samples()))
        .min()
        .unwrap_or(1);
    let min = min.clamp(1, supported);
    let mut cap = FIRST_SCAN.max(min).min(supported);
    loop {
        let bounds = Bounds {
            cap,
            min,
            supported,
        };
        // Records, and below the outputs left out, are independent: they run in parallel
        // (collected in order, so the result does not depend on the threads).
        // A parallel collect into one Result keeps whichever error came first in time: collect
        // every result, then take the first error in record order.
        let equations = records
            .par_iter()
            .map(|rec| Equations::of(rec, cap))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Result<Vec<_>>>()?;
        let curves = equations
            .par_iter()
            .map(|e| e.curve(None))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Result<Vec<_>>>()?;
        let mut scan = choose(&curves, r, m, &bounds);
        let wider = !scan.exact && !interior(scan.chosen, cap) && cap < supported;
        if !wider && !scan.exact && m > 1 {
            raise_for_sensor_loss(&mut scan, &equations, r, &bounds)?;
        }
        if scan.exact || interior(scan.chosen, cap) || cap >= supported {
            return Ok(scan);
        }
        cap = (2 * cap).min(supported);
    }
}

/// A sensor that fails leaves the observer fewer outputs to estimate the state from, and a
/// lightly damped structure then needs more lags for the same bias: the order becomes the one
/// the worst single loss needs (noise-free data fit exactly either way).
fn raise_for_sensor_loss(
    scan: &mut ObserverOrderScan,
    equations: &[Equations],
    r: usize,
    bounds: &Bounds,
) -> Result<()> {
    let m = equations.first().map_or(0, |e| e.m);
    let needs = (0..m)
        .into_par_iter()
        .map(|lost| {
            let curves = equations
                .iter()
                .map(|e| e.curve(Some(lost)))
                .collect::<Result<Vec<_>>>()?;
            Ok(choose(&curves, r, m - 1, bounds).chosen)
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<usize>>>()?;
    for (lost, needed) in needs.into_iter().enumerate() {
        scan.loss_orders.push(needed);
        if needed > scan.chosen {
            scan.chosen = needed;
            scan.sensor_loss = Some(lost);
        }
    }
    Ok(())
}

/// Whether a minimum at `chosen` lies clear of the top of the range 1..=`cap` (by a quarter of
/// it, at least 2): beyond its minimum the criterion rises by about ln(N') m (r + m) per lag,
/// so a minimum that clear of the edge is the minimum of the wider range too.
fn interior(chosen: usize, cap: usize) -> bool {
    chosen + (cap / 4).max(2) <= cap
}

/// One record's residual variances for p = 1..=cap, all on the rows k = cap..N-1 so that every
/// order is judged on the same samples.
struct Curve {
    /// Rows of the regression.
    rows: usize,
    /// variance[p - 1][i]: residual variance of output i with p lags over the output's mean
    /// square, at least [`RESIDUAL_FLOOR`].
    variance: Vec<Vec<f64>>,
}

/// Ridge added to the unit diagonal of the scaled normal equations: it keeps the Cholesky
/// factor of noise-free (singular) regressions finite while changing a residual by far less
/// than [`RESIDUAL_FLOOR`].
const SCAN_RIDGE: f64 = 1e-12;

/// One record's scaled normal equations at the largest order of a scan, from which the
/// residual curve of every order, with every output or without one, follows.
struct Equations {
    r: usize,
    m: usize,
    cap: usize,
    rows: usize,
    g: Mat<f64>,
    rhs: Mat<f64>,
    /// Sum of squares of each output over the regression rows.
    square: Vec<f64>,
}

impl Equations {
    fn of(record: &Record<'_>, cap: usize) -> Result<Self> {
        let (r, m, n) = (record.n_inputs(), record.n_outputs(), record.samples());
        let scales: Vec<f64> = (0..r)
            .map(|j| crate::binary_scale(record.inputs.col(j).norm_max()))
            .chain((0..m).map(|i| crate::binary_scale(record.outputs.col(i).norm_max())))
            .collect();
        let v = stacked(record, &scales);
        let (g, rhs) = normal_equations_of(&v, r, cap);
        let square = (0..m)
            .map(|i| (cap..n).map(|k| v[(r + i, k)].powi(2)).sum::<f64>())
            .collect();
        Ok(Self {
            r,
            m,
            cap,
            rows: n - cap,
            g,
            rhs,
            square,
        })
    }

    /// The residual curve; with `without`, of the regression that a dead output i leaves:
    /// none of its lags among the regressors, the other outputs as targets.
    fn curve(&self, without: Option<usize>) -> Result<Curve> {
        let (r, m, cap) = (self.r, self.m, self.cap);
        let w = r + m;
        // Regressors in lag order (u(k), then u and y at each lag), so that a prefix is an
        // order.
        let keep: Vec<usize> = (0..self.g.nrows())
            .filter(|&c| c < r || without.is_none_or(|i| (c - r) % w != r + i))
            .collect();
        let targets: Vec<usize> = (0..m).filter(|&i| Some(i) != without).collect();
        let per_lag = w - usize::from(without.is_some());
        let q = keep.len();
        let square: Vec<f64> = targets.iter().map(|&i| self.square[i]).collect();
        let d: Vec<f64> = keep.iter().map(|&c| self.g[(c, c)].sqrt()).collect();
        if let Some((what, column)) = zero_channel(&targets, &square, &keep, &d, r, w) {
            return Err(EraError::ScanSilentChannel { what, column });
        }
        let mut scaled = Mat::from_fn(q, q, |a, b| self.g[(keep[a], keep[b])] / (d[a] * d[b]));
        for i in 0..q {
            scaled[(i, i)] += SCAN_RIDGE;
        }
        let llt = scaled
            .llt(Side::Lower)
            .map_err(|_| EraError::Decomposition("the observer-order scan"))?;
        // The leading block of a Cholesky factor is the factor of the leading block, so one
        // forward substitution gives the explained sum of squares of every order: the first
        // q(p) entries of L^-1 D^-1 r.
        let mut z = Mat::from_fn(q, targets.len(), |a, t| {
            self.rhs[(keep[a], targets[t])] / d[a]
        });
        llt.L().solve_lower_triangular_in_place(&mut z);
        let variance = (1..=cap)
            .map(|p| {
                let qp = r + p * per_lag;
                (0..targets.len())
                    .map(|i| {
                        let explained: f64 = (0..qp).map(|c| z[(c, i)].powi(2)).sum();
                        ((square[i] - explained) / square[i]).max(RESIDUAL_FLOOR)
                    })
                    .collect()
            })
            .collect();
        Ok(Curve {
            rows: self.rows,
            variance,
        })
    }
}

/// The first channel ("input" or "output", 1-based) that is zero or overflows over the rows of
/// the regression: a target output whose sum of squares `square`, or a regressor (index into
/// the lag-ordered columns, `keep`) whose norm `d` is not positive and finite.
fn zero_channel(
    targets: &[usize],
    square: &[f64],
    keep: &[usize],
    d: &[f64],
    r: usize,
    w: usize,
) -> Option<(&'static str, usize)> {
    let bad = |s: &f64| !(*s > 0.0 && s.is_finite());
    if let Some(t) = square.iter().position(bad) {
        return Some(("output", targets[t] + 1));
    }
    let c = keep[d.iter().position(bad)?];
    // u(k) first, then each lag's inputs and outputs.
    let within = if c < r { c } else { (c - r) % w };
    Some(if within < r {
        ("input", within + 1)
    } else {
        ("output", within - r + 1)
    })
}

/// The orders a scan over `curves` covers, and the bounds of the choice.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    cap: usize,
    min: usize,
    supported: usize,
}

fn choose(curves: &[Curve], r: usize, m: usize, bounds: &Bounds) -> ObserverOrderScan {
    let Bounds {
        cap,
        min,
        supported,
    } = *bounds;
    let w = r + m;
    let mut criterion = vec![f64::INFINITY; cap];
    let mut relative_residual = vec![0.0; cap];
    let mut floor_at: Option<usize> = None;
    for p in 1..=cap {
        let q = (r + p * w) as f64;
        let mut total = 0.0;
        let mut residual = 0.0;
        let mut at_floor = true;
        for c in curves {
            let var = &c.variance[p - 1];
            let rows = c.rows as f64;
            total += rows * var.iter().map(|s| s.ln()).sum::<f64>() + rows.ln() * m as f64 * q;
            residual += var.iter().map(|s| s.sqrt()).sum::<f64>() / m as f64;
            at_floor &= var.iter().all(|s| *s <= RESIDUAL_FLOOR * 10.0);
        }
        criterion[p - 1] = total;
        relative_residual[p - 1] = residual / curves.len() as f64;
        if at_floor && floor_at.is_none() {
            floor_at = Some(p);
        }
    }
    let (chosen, exact) = match floor_at {
        Some(p) => ((p + 1).max(min).min(supported), true),
        None => {
            let best = (min..=cap)
                .min_by(|a, b| criterion[a - 1].total_cmp(&criterion[b - 1]))
                .unwrap_or(min);
            (best, false)
        }
    };
    ObserverOrderScan {
        chosen,
        orders: (1..=cap).collect(),
        criterion,
        relative_residual,
        exact,
        sensor_loss: None,
        loss_orders: Vec::new(),
        records: curves.len(),
    }
}
