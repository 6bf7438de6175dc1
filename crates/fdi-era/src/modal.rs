//! Modal parameters of a realization and the indicators that tell physical modes from
//! computational ones.

use faer::prelude::*;
use faer::{Mat, c64};

use crate::error::{EraError, Result};
use crate::realization::Realization;

/// One mode of a realization: a conjugate pair of eigenvalues (reported once, with positive
/// frequency) or a single real eigenvalue.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Discrete eigenvalue lambda (the one with non-negative imaginary part).
    pub eigenvalue: c64,
    /// Continuous pole s = ln(lambda) / dt (rad/s).
    pub pole: c64,
    /// Damped natural frequency |Im s| / 2 pi (Hz).
    pub frequency_hz: f64,
    /// Undamped natural frequency |s| / 2 pi (Hz).
    pub natural_frequency_hz: f64,
    /// Critical-damping ratio -Re s / |s|.
    pub damping_ratio: f64,
    /// A complex pair (false: a real eigenvalue, no oscillation).
    pub oscillatory: bool,
    /// |lambda| < 1.
    pub stable: bool,
    /// Mode shape at the sensors, C psi, scaled so its largest component is 1.
    pub shape: Vec<c64>,
    /// Modal participation of the inputs: the mode's row of Psi^-1 B, in the same scaling as
    /// `shape`.
    pub participation: Vec<c64>,
    /// Modal phase collinearity in [0, 1]: 1 for a real (monophase) shape.
    pub mpc: f64,
    /// Output extended modal amplitude coherence in [0, 1] (`None` without Hankel data).
    pub emac_output: Option<f64>,
    /// Input extended modal amplitude coherence in [0, 1].
    pub emac_input: Option<f64>,
    /// emac_output * emac_input.
    pub emac: Option<f64>,
    /// The mode's share of the impulse response, sum_k |c_i lambda_i^k b_i| over the Hankel
    /// horizon (twice that for a pair): a mode the data barely excite has a small contribution.
    pub contribution: f64,
}

impl Mode {
    /// Loose test of a physical structural mode: oscillatory, stable, EMAC and MPC at least the
    /// given limits (EMAC is ignored when unavailable).
    pub fn is_consistent(&self, min_emac: f64, min_mpc: f64) -> bool {
        self.oscillatory
            && self.stable
            && self.mpc >= min_mpc
            && self.emac.is_none_or(|e| e >= min_emac)
    }
}

/// Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2), in [0, 1]; 0 if either vector is zero.
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let mut cross = c64::new(0.0, 0.0);
    let (mut na, mut nb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        cross += x.conj() * y;
        na += x.norm_sqr();
        nb += y.norm_sqr();
    }
    if na == 0.0 || nb == 0.0 {
        0.0
    } else {
        (cross.norm_sqr() / (na * nb)).min(1.0)
    }
}

/// Modal phase collinearity ((l1 - l2) / (l1 + l2))^2, with l1, l2 the eigenvalues of the
/// real/imaginary scatter [[x.x, x.y], [x.y, y.y]] of the shape x + i y.
pub fn mpc(shape: &[c64]) -> f64 {
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for z in shape {
        sxx += z.re * z.re;
        syy += z.im * z.im;
        sxy += z.re * z.im;
    }
    let total = sxx + syy;
    if total == 0.0 {
        return 0.0;
    }
    (((sxx - syy).powi(2) + 4.0 * sxy * sxy) / (total * total)).min(1.0)
}

/// Amplitude-and-phase coherence of an identified vector with its prediction: for each entry,
/// min(|a|/|p|, |p|/|a|) times a phase weight falling linearly from 1 at 0 to 0 at 45 degrees,
/// averaged with weights |p|^2.
fn coherence(identified: &[c64], predicted: &[c64]) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for (a, p) in identified.iter().zip(predicted) {
        let (na, np) = (a.norm(), p.norm());
        den += np * np;
        if na == 0.0 || np == 0.0 {
            continue;
        }
        let ratio = (na / np).min(np / na);
        let phase = (a / p).arg().abs();
        let weight = (1.0 - phase / std::f64::consts::FRAC_PI_4).max(0.0);
        num += ratio * weight * np * np;
    }
    if den == 0.0 { 0.0 } else { num / den }
}

fn complex(m: &Mat<f64>) -> Mat<c64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// The modes of a realization together with their eigenvectors.
#[derive(Debug, Clone)]
pub struct ModalDecomposition {
    /// The modes, sorted by damped frequency.
    pub modes: Vec<Mode>,
    /// Right eigenvector psi of each mode (column k belongs to `modes[k]`; for a pair, the
    /// eigenvector of the eigenvalue with positive imaginary part), unscaled.
    pub right: Mat<c64>,
    /// The matching rows of Psi^-1 (row k belongs to `modes[k]`), so that q_k = left_k x.
    pub left: Mat<c64>,
}

/// The eigen-decomposition of A and the products every mode is read from.
struct ModalBasis {
    /// Eigenvalues of A, in the order of the columns of `psi`.
    lambdas: Vec<c64>,
    /// Right eigenvectors.
    psi: Mat<c64>,
    /// Psi^-1.
    psi_inv: Mat<c64>,
    /// Psi^-1 [B, Q_last]: the participations, then (with Hankel data) the input EMAC block.
    left: Mat<c64>,
    /// C Psi: the unscaled mode shapes.
    shapes: Mat<c64>,
    /// O_last Psi, with Hankel data: the output EMAC block.
    observed_last: Option<Mat<c64>>,
}

impl Realization {
    /// The modes, sorted by damped frequency. Real and unstable eigenvalues are kept and
    /// flagged, never dropped.
    pub fn modes(&self) -> Result<Vec<Mode>> {
        Ok(self.modal_decomposition()?.modes)
    }

    /// The modes with their right and left eigenvectors.
    pub fn modal_decomposition(&self) -> Result<ModalDecomposition> {
        let n = self.order();
        if n == 0 {
            return Ok(ModalDecomposition {
                modes: Vec::new(),
                right: Mat::zeros(0, 0),
                left: Mat::zeros(0, 0),
            });
        }
        let basis = self.modal_basis()?;
        let horizon = self
            .emac_blocks
            .as_ref()
            .map_or(1000, |e| (e.alpha + e.beta) * e.stride);
        let mut modes = Vec::new();
        let mut columns = Vec::new();
        for (i, &lambda) in basis.lambdas.iter().enumerate() {
            let scale = lambda.norm().max(1e-300);
            let oscillatory = lambda.im.abs() > 1e-12 * scale;
            // A pair is reported once, by its eigenvalue of positive imaginary part.
            if oscillatory && lambda.im < 0.0 {
                continue;
            }
            let pole = c64::new(scale.ln(), lambda.arg()) / self.dt;
            columns.push(i);
            modes.push(self.mode(&basis, i, pole, oscillatory, horizon));
        }
        Ok(sorted_by_frequency(modes, &columns, &basis))
    }

    /// Eigen-decomposes A and brings B, C and (with Hankel data) the last block row and column
    /// of the Hankel factors into modal coordinates.
    fn modal_basis(&self) -> Result<ModalBasis> {
        let n = self.order();
        let eig = self
            .a
            .eigen()
            .map_err(|_| EraError::Decomposition("the eigenvalue decomposition of A"))?;
        let psi = eig.U().to_owned();
        let lambdas: Vec<c64> = eig.S().column_vector().iter().copied().collect();
        // Psi^-1, then [B, Q_last] in modal coordinates.
        let r = self.n_inputs();
        let psi_inv = psi.partial_piv_lu().solve(Mat::<c64>::identity(n, n));
        let mut rhs = complex(&self.b);
        if let Some(e) = &self.emac_blocks {
            let q = complex(&e.controllability_last);
            let mut both = Mat::<c64>::zeros(n, 2 * r);
            both.as_mut().submatrix_mut(0, 0, n, r).copy_from(&rhs);
            both.as_mut().submatrix_mut(0, r, n, r).copy_from(&q);
            rhs = both;
        }
        let left = &psi_inv * &rhs;
        let shapes = complex(&self.c) * &psi;
        let observed_last = self
            .emac_blocks
            .as_ref()
            .map(|e| complex(&e.observability_last) * &psi);
        if !(left.is_all_finite() && shapes.is_all_finite() && psi_inv.is_all_finite()) {
            return Err(EraError::NumericalFailure("the modal decomposition"));
        }
        Ok(ModalBasis {
            lambdas,
            psi,
            psi_inv,
            left,
            shapes,
            observed_last,
        })
    }

    /// The mode of eigenvalue `i` of `basis`, with continuous pole `pole`.
    fn mode(
        &self,
        basis: &ModalBasis,
        i: usize,
        pole: c64,
        oscillatory: bool,
        horizon: usize,
    ) -> Mode {
        let (m, r) = (self.n_outputs(), self.n_inputs());
        let lambda = basis.lambdas[i];
        let two_pi = 2.0 * std::f64::consts::PI;
        let wn = pole.norm();
        let mut shape: Vec<c64> = (0..m).map(|k| basis.shapes[(k, i)]).collect();
        let mut participation: Vec<c64> = (0..r).map(|j| basis.left[(i, j)]).collect();
        let contribution = contribution(&shape, &participation, lambda, horizon, oscillatory);
        let (emac_output, emac_input) = self.emac(basis, i, &shape, &participation);
        unit_shape(&mut shape, &mut participation);
        Mode {
            eigenvalue: lambda,
            pole,
            frequency_hz: pole.im.abs() / two_pi,
            natural_frequency_hz: wn / two_pi,
            damping_ratio: if wn > 0.0 { -pole.re / wn } else { 0.0 },
            oscillatory,
            stable: lambda.norm() < 1.0,
            mpc: mpc(&shape),
            shape,
            participation,
            emac_output,
            emac_input,
            emac: emac_output.zip(emac_input).map(|(a, b)| a * b),
            contribution,
        }
    }

    /// Output and input EMAC of mode `i`: how well its shape and participation, grown over the
    /// Hankel horizon, predict the last block row and column (`None` without Hankel data).
    fn emac(
        &self,
        basis: &ModalBasis,
        i: usize,
        shape: &[c64],
        participation: &[c64],
    ) -> (Option<f64>, Option<f64>) {
        let (m, r) = (self.n_outputs(), self.n_inputs());
        let lambda = basis.lambdas[i];
        match (&self.emac_blocks, &basis.observed_last) {
            (Some(e), Some(obs)) => {
                let out_id: Vec<c64> = (0..m).map(|k| obs[(k, i)]).collect();
                let grow_a = lambda.powu(((e.alpha - 1) * e.stride) as u32);
                let out_pred: Vec<c64> = shape.iter().map(|z| z * grow_a).collect();
                let in_id: Vec<c64> = (0..r).map(|j| basis.left[(i, r + j)]).collect();
                let grow_b = lambda.powu(((e.beta - 1) * e.stride) as u32);
                let in_pred: Vec<c64> = participation.iter().map(|z| z * grow_b).collect();
                (
                    Some(coherence(&out_id, &out_pred)),
                    Some(coherence(&in_id, &in_pred)),
                )
            }
            _ => (None, None),
        }
    }
}

/// A mode's share of the impulse response, |c| |b| sum_{k < horizon} |lambda|^k (twice that
/// for a pair), from its unscaled shape c and participation b.
fn contribution(
    shape: &[c64],
    participation: &[c64],
    lambda: c64,
    horizon: usize,
    oscillatory: bool,
) -> f64 {
    let norm_c: f64 = shape.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    let norm_b: f64 = participation
        .iter()
        .map(|z| z.norm_sqr())
        .sum::<f64>()
        .sqrt();
    let radius = lambda.norm();
    let geometric: f64 = if (radius - 1.0).abs() < 1e-12 {
        horizon as f64
    } else {
        (1.0 - radius.powi(horizon as i32)) / (1.0 - radius)
    };
    // An unstable pole's geometric sum can overflow: saturate, so that a report never
    // shows inf (f64::min also maps a NaN to the bound).
    (norm_c * norm_b * geometric * if oscillatory { 2.0 } else { 1.0 }).min(f64::MAX)
}

/// Scales the shape so that its largest component is 1; the participation takes the inverse
/// factor so that shape * participation (the residue) is unchanged.
fn unit_shape(shape: &mut [c64], participation: &mut [c64]) {
    if let Some(big) = shape
        .iter()
        .copied()
        .max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr()))
        && big.norm() > 0.0
    {
        for z in shape.iter_mut() {
            *z /= big;
        }
        for z in participation.iter_mut() {
            *z *= big;
        }
    }
}

/// Sorts the modes by damped frequency, taking along the eigenvectors of their eigenvalues
/// (`columns[k]` is the eigenvalue of `modes[k]`).
fn sorted_by_frequency(
    modes: Vec<Mode>,
    columns: &[usize],
    basis: &ModalBasis,
) -> ModalDecomposition {
    let n = basis.psi.nrows();
    let mut order: Vec<usize> = (0..modes.len()).collect();
    order.sort_by(|&a, &b| modes[a].frequency_hz.total_cmp(&modes[b].frequency_hz));
    let right = Mat::from_fn(n, order.len(), |i, k| basis.psi[(i, columns[order[k]])]);
    let left_rows = Mat::from_fn(order.len(), n, |k, j| basis.psi_inv[(columns[order[k]], j)]);
    let mut slots: Vec<Option<Mode>> = modes.into_iter().map(Some).collect();
    let modes = order.iter().filter_map(|&k| slots[k].take()).collect();
    ModalDecomposition {
        modes,
        right,
        left: left_rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mac_and_mpc_of_simple_vectors() {
        let a = [c64::new(1.0, 0.0), c64::new(2.0, 0.0)];
        let b = [c64::new(0.0, 3.0), c64::new(0.0, 6.0)];
        assert!((mac(&a, &b) - 1.0).abs() < 1e-15);
        let c = [c64::new(2.0, 0.0), c64::new(-1.0, 0.0)];
        assert!(mac(&a, &c).abs() < 1e-15);
        // A zero vector correlates with nothing (0, not 0/0 taken as 1).
        let zero = [c64::new(0.0, 0.0); 2];
        assert_eq!((mac(&zero, &a), mac(&a, &zero)), (0.0, 0.0));
        // A real shape rotated by any phase is still monophase.
        let rot = c64::new(0.6, 0.8);
        let rotated: Vec<c64> = a.iter().map(|z| z * rot).collect();
        assert!((mpc(&rotated) - 1.0).abs() < 1e-15);
        // Components 90 degrees apart with equal size: no collinearity at all.
        assert!(mpc(&[c64::new(1.0, 0.0), c64::new(0.0, 1.0)]).abs() < 1e-15);
        // Between the two: 2 + i and 1 scatter as [[5, 2], [2, 1]], eigenvalues 3 -+ 2 sqrt 2,
        // so ((l1 - l2) / (l1 + l2))^2 = (4 sqrt 2 / 6)^2 = 8/9, at any phase.
        let between = [c64::new(2.0, 1.0), c64::new(1.0, 0.0)];
        assert!((mpc(&between) - 8.0 / 9.0).abs() < 1e-15);
        let turned: Vec<c64> = between.iter().map(|z| z * rot).collect();
        assert!((mpc(&turned) - 8.0 / 9.0).abs() < 1e-15);
    }
}
