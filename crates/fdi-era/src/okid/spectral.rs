//! Ill-conditioned regressions, solved direction by direction.
//!
//! When some combinations of the lagged channels carry almost no signal (inputs band-limited
//! far below the Nyquist frequency, a swept sine that never reaches the top of the band,
//! noise-free data with more lags than states), least squares still fits them: their
//! coefficients are then noise amplified by the inverse of a tiny singular value, and the
//! system Markov parameters fill the unexcited band with it (thousands of times the energy of
//! the real response, measured on a swept sine to a quarter of the sample rate). In the
//! singular directions of the scaled regressor, each output's coefficient along direction i is
//! c_ij = u_i' y_j / s_i with a standard error sigma_j / s_i; a direction is kept for output j
//! only where |u_i' y_j| exceeds [`SIGNIFICANCE`] times the residual sigma_j, and dropped
//! directions get a zero coefficient, which is what the data say about them. Directions whose
//! singular value is below the numerical floor are dropped for every output (the minimum-norm
//! solution of a rank-deficient regression). Noise-free data have sigma_j at the rounding
//! level, so every direction the data determine is kept and the solution stays exact.

use faer::{Mat, MatRef};

/// A direction is kept for an output when its coefficient is at least this many standard
/// errors from zero.
pub(super) const SIGNIFICANCE: f64 = 3.0;

/// The input lags are solved direction by direction only when their own (Jacobi-scaled)
/// normal equations are at least this ill-conditioned. The whole regression is often as
/// ill-conditioned without any input to blame: oversampled, lightly damped outputs make their
/// lags nearly collinear. A white input decimated with its anti-alias filter leaves its
/// weakest lag combination at about 1e-4 to 1e-5 of the strongest in these terms (1.4e4 to
/// 6e4 measured), and the data still determine every coefficient (hundreds of standard errors
/// clear); setting some aside there moved the first Markov parameters of a 6-storey frame by
/// 14 % on most records and by 10 to 50 % on 1 in 40 (`tests/it/conditioning.rs`): the
/// heavy tail of the healthy scatter that made calibrated false-alarm rates miss. Band-limited
/// and swept inputs put theirs at 2e7 to 1e16.
pub(super) const INPUT_CONDITION: f64 = 1e6;

/// lambda_max / lambda_min of normal equations whose singular values (non-increasing) are
/// `sigma`.
fn input_condition(sigma: &[f64]) -> f64 {
    match (sigma.first(), sigma.last()) {
        (Some(&largest), Some(&smallest)) if smallest > 0.0 => (largest / smallest).powi(2),
        _ => f64::INFINITY,
    }
}

/// The solution and what was set aside.
pub(super) struct Spectral {
    /// Coefficients in the coordinates of the regressor given (q x m).
    pub(super) x: Mat<f64>,
    /// Directions above the numerical floor.
    pub(super) rank: usize,
    /// The most directions any output set aside as insignificant.
    pub(super) insignificant: usize,
    /// Largest over smallest singular value above the floor.
    pub(super) condition: f64,
}

/// What a spectral solve is given: the singular values `sigma` (non-increasing) of the
/// regressor, its right singular vectors `v` (q x k), `projection[(i, j)] = u_i' y_j`, the sums
/// of squares `square[j]` those directions can explain and `total[j] = y_j' y_j`, the degrees
/// of freedom of the residual, and the numerical floor of the singular values relative to the
/// largest.
pub(super) struct Directions<'a> {
    pub(super) sigma: &'a [f64],
    pub(super) v: MatRef<'a, f64>,
    pub(super) projection: MatRef<'a, f64>,
    pub(super) square: &'a [f64],
    pub(super) total: &'a [f64],
    pub(super) dof: usize,
    pub(super) floor: f64,
}

/// Solves direction by direction. A direction is kept for output j if its singular value,
/// relative to the largest, is at least that output's relative residual (an input combination
/// excited less, relative to the strongest, than the noise is relative to the output cannot be
/// told from that noise, and its coefficient would be noise over a tiny singular value), and
/// its coefficient is [`SIGNIFICANCE`] standard errors from zero.
pub(super) fn solve(d: &Directions<'_>) -> Spectral {
    let (sigma, v, projection) = (d.sigma, d.v, d.projection);
    let (q, m) = (v.nrows(), projection.ncols());
    let largest = sigma.first().copied().unwrap_or(0.0);
    let rank = sigma.iter().take_while(|s| **s > d.floor * largest).count();
    let mut coefficient = Mat::<f64>::zeros(rank, m);
    let mut insignificant = 0;
    for j in 0..m {
        let explained: f64 = (0..rank).map(|i| projection[(i, j)].powi(2)).sum();
        let residual = (d.square[j] - explained).max(0.0);
        let noise = (residual / d.dof.max(1) as f64).sqrt();
        let relative = if d.total[j] > 0.0 {
            (residual / d.total[j]).sqrt()
        } else {
            0.0
        };
        let mut dropped = 0;
        for i in 0..rank {
            let c = projection[(i, j)];
            if sigma[i] >= relative * largest && c.abs() > SIGNIFICANCE * noise {
                coefficient[(i, j)] = c / sigma[i];
            } else {
                dropped += 1;
            }
        }
        insignificant = insignificant.max(dropped);
    }
    let x = if rank > 0 {
        v.subcols(0, rank) * &coefficient
    } else {
        Mat::zeros(q, m)
    };
    Spectral {
        x,
        rank,
        insignificant,
        condition: if rank > 0 {
            largest / sigma[rank - 1]
        } else {
            f64::INFINITY
        },
    }
}

/// The regression on the scaled normal equations `gs` x = `rhs` whose least-squares solution
/// is `full`, with the input-lag coefficients (u(k) and u(k - i): the first `r` of every `w`
/// regressors after the first `r`) solved again in their own singular directions, given the
/// output-lag coefficients of `full`. An input spectrum that leaves some lag combinations
/// unexcited makes the input block ill-conditioned and fills those combinations with noise:
/// only they are set aside, and only when the input block is ill-conditioned beyond
/// [`INPUT_CONDITION`] (otherwise `full` is returned as it is). The output-lag coefficients,
/// which alone set the poles of the system Markov parameters' recursion, stay those of least
/// squares (setting directions of theirs aside can leave that recursion unstable, and its
/// Markov parameters growing; refitting them with the input directions set aside lost 5 of
/// the robustness matrix's 408 cases, on swept and band-limited inputs).
pub(super) fn resolve_inputs(
    gs: &Mat<f64>,
    rhs: &Mat<f64>,
    full: &Mat<f64>,
    square: &[f64],
    rows: usize,
    r: usize,
    w: usize,
) -> Option<Spectral> {
    let q = gs.nrows();
    let m = rhs.ncols();
    let is_input = |c: usize| c < r || (c - r) % w < r;
    let inputs: Vec<usize> = (0..q).filter(|&c| is_input(c)).collect();
    let outputs: Vec<usize> = (0..q).filter(|&c| !is_input(c)).collect();
    let qu = inputs.len();
    let g_uu = Mat::from_fn(qu, qu, |i, j| gs[(inputs[i], inputs[j])]);
    // What remains for the inputs to explain once the output lags have theirs: U'(y - Z x_y).
    let remaining = Mat::from_fn(qu, m, |i, j| {
        rhs[(inputs[i], j)]
            - outputs
                .iter()
                .map(|&c| gs[(inputs[i], c)] * full[(c, j)])
                .sum::<f64>()
    });
    let eig = g_uu.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let order: Vec<usize> = (0..qu).rev().collect();
    let sigma: Vec<f64> = order.iter().map(|&i| eig.S()[i].max(0.0).sqrt()).collect();
    if input_condition(&sigma) < INPUT_CONDITION {
        return Some(Spectral {
            x: full.clone(),
            rank: qu,
            insignificant: 0,
            condition: input_condition(&sigma).sqrt(),
        });
    }
    let vecs = Mat::from_fn(qu, qu, |i, k| eig.U()[(i, order[k])]);
    let mut projection = vecs.transpose() * &remaining;
    for (k, s) in sigma.iter().enumerate() {
        for j in 0..m {
            projection[(k, j)] = if *s > 0.0 {
                projection[(k, j)] / s
            } else {
                0.0
            };
        }
    }
    // Each output's noise is the full fit's residual, y'y - x'r; the input directions share
    // it with what they explain.
    let budget: Vec<f64> = (0..m)
        .map(|j| {
            let fitted: f64 = (0..q).map(|c| full[(c, j)] * rhs[(c, j)]).sum();
            let residual = (square[j] - fitted).max(0.0);
            residual + (0..qu).map(|k| projection[(k, j)].powi(2)).sum::<f64>()
        })
        .collect();
    // Eigenvalues of normal equations are squares: their floor is the square root of double
    // precision in singular-value terms.
    let part = solve(&Directions {
        sigma: &sigma,
        v: vecs.as_ref(),
        projection: projection.as_ref(),
        square: &budget,
        total: square,
        dof: rows.saturating_sub(q),
        floor: 1e-7,
    });
    // No input direction drives any output (the only actuator dead, the force recorded but
    // not applied): the data are noise, and least squares says so better than zero does.
    if part.insignificant >= part.rank && part.x.norm_max() == 0.0 {
        return Some(Spectral {
            x: full.clone(),
            insignificant: 0,
            ..part
        });
    }
    let mut x = full.clone();
    for j in 0..m {
        for (i, &c) in inputs.iter().enumerate() {
            x[(c, j)] = part.x[(i, j)];
        }
    }
    Some(Spectral { x, ..part })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_direction_at_the_floor_is_dropped_and_the_rest_judged_against_the_noise() {
        // Singular values 4, 1 and 0.25 with a floor of 1/16 of the largest: 0.25 is at the
        // floor (exact in binary), so two directions count. Each output leaves a residual of
        // 27 over 3 degrees of freedom: noise 3, and a coefficient is significant above 9.
        // Output 1 (projections 12 and 10, y'y = 271): relative residual sqrt(27/271) = 0.316;
        // the first direction is kept (12/4), the second, significant as it is, is weaker
        // than the relative residual (1 < 0.316 x 4). Output 2 (projections 9 and 0.5,
        // y'y = 108.25): 9 is not above 9, and the second is neither strong nor significant.
        let v = Mat::<f64>::identity(3, 3);
        let projection = Mat::from_fn(3, 2, |i, j| [[12.0, 9.0], [10.0, 0.5], [1.0, 1.0]][i][j]);
        let s = solve(&Directions {
            sigma: &[4.0, 1.0, 0.25],
            v: v.as_ref(),
            projection: projection.as_ref(),
            square: &[271.0, 108.25],
            total: &[271.0, 108.25],
            dof: 3,
            floor: 0.0625,
        });
        assert_eq!((s.rank, s.insignificant, s.condition), (2, 2, 4.0));
        let x: Vec<[f64; 2]> = (0..3).map(|i| [s.x[(i, 0)], s.x[(i, 1)]]).collect();
        assert_eq!(x, [[3.0, 0.0], [0.0, 0.0], [0.0, 0.0]]);
    }

    #[test]
    fn no_direction_above_the_floor_solves_to_zero() {
        let v = Mat::<f64>::identity(2, 2);
        let projection = Mat::<f64>::zeros(2, 1);
        let s = solve(&Directions {
            sigma: &[0.0, 0.0],
            v: v.as_ref(),
            projection: projection.as_ref(),
            square: &[1.0],
            total: &[1.0],
            dof: 3,
            floor: 0.0625,
        });
        assert_eq!(
            (s.rank, s.insignificant, s.condition),
            (0, 0, f64::INFINITY)
        );
        assert_eq!((s.x.nrows(), s.x.ncols(), s.x.norm_max()), (2, 1, 0.0));
    }
}
