//! Coordinate alignment: bring every realization into the state coordinates of one reference.
//!
//! ERA gives each test's realization in its own coordinates, so the entries of two A matrices
//! cannot be compared until both are expressed in a common state basis. This crate sits between
//! `fdi-era` (which produces realizations) and `fdi-outlier` (which compares their entries).
//!
//! A realization [A2, B2, C2] of the same system as the reference [A1, B1, C1] satisfies
//! Q1 = T Q2 and P1 = P2 T^-1 for the controllability matrices Q = [B, AB, ..., A^(b-1) B] and
//! observability matrices P = [C; CA; ...; C A^(b-1)], so
//!
//! - [`AlignmentMethod::Controllability`] (default): T = Q1 Q2^+;
//! - [`AlignmentMethod::Observability`]: T = P1^+ P2;
//!
//! and the aligned realization is A = T A2 T^-1, B = T B2, C = C2 T^-1. The pseudo-inverses are
//! least-squares ones from faer's SVD, since Q and P are not square for several inputs or
//! outputs. With the controllability form a sensor fault (which changes only C) leaves T, A and B
//! alone, so its signature appears in C only.
//!
//! [`AlignmentMethod::Modal`] is an alternative: every realization (the reference included) is
//! put in real modal coordinates, its modes paired with the reference's by frequency and MAC,
//! each mode scaled so that its input participation has unit norm and a real, positive largest
//! entry.
//!
//! Every [`Alignment`] reports the condition number of T, so that an ill-conditioned alignment
//! (a realization of noise, say) is visible, and the *output map*: the C that, with the
//! reference's A and B, best reproduces the realization's first Markov parameters,
//! C^ = [C2 B2, ..., C2 A2^(b-1) B2] Q1^+. It equals the aligned C when the alignment is exact
//! and stays meaningful when it is not. Its norm in the reference's input-normal coordinates
//! (where the controllability Gramian Q1 Q1' is the identity), |C^ Q1|_F, is the coefficient
//! n_cc: the size of the response that C^ produces under the reference's excitation. The plain
//! Frobenius norm of C^ would weight the weakly controllable directions, where a realization of
//! noise puts as much as anywhere else, by 1 / sqrt of their Hankel singular value.
//!
//! # Example
//!
//! ```
//! use faer::Mat;
//! use fdi_align::{AlignParams, Aligner};
//! use fdi_era::Realization;
//!
//! let a = Mat::from_fn(2, 2, |i, j| [[0.9, 0.2], [-0.2, 0.9]][i][j]);
//! let b = Mat::from_fn(2, 1, |i, _| [1.0, 0.0][i]);
//! let c = Mat::from_fn(1, 2, |_, j| [1.0, 0.5][j]);
//! let reference = Realization::new(a, b, c, Mat::zeros(1, 1), 0.01)?;
//! // The same system in other coordinates.
//! let t = Mat::from_fn(2, 2, |i, j| [[2.0, 1.0], [0.0, 1.0]][i][j]);
//! let t_inv = Mat::from_fn(2, 2, |i, j| [[0.5, -0.5], [0.0, 1.0]][i][j]);
//! let other = reference.similarity(t.as_ref(), t_inv.as_ref())?;
//!
//! let aligner = Aligner::new(&reference, AlignParams::default())?;
//! let aligned = aligner.align(&other)?;
//! assert!((&aligned.realization.a - &reference.a).norm_max() < 1e-12);
//! # Ok::<(), fdi_align::AlignError>(())
//! ```

mod error;
mod solve;

use faer::{Mat, MatRef, c64};
use fdi_era::{ModeMatching, Realization};
use serde::{Deserialize, Serialize};

pub use error::{AlignError, Result};
pub use solve::condition;
use solve::{invert, pinv, right_divide};

/// How T is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlignmentMethod {
    /// T = Q1 Q2^+ from the controllability matrices.
    #[default]
    Controllability,
    /// T = P1^+ P2 from the observability matrices.
    Observability,
    /// Real modal coordinates with modes paired to the reference and normalised inputs.
    Modal,
}

/// Alignment settings.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AlignParams {
    /// Method.
    pub method: AlignmentMethod,
    /// Block columns of Q (rows of P). `None`: the fewest, at least n, that give Q (P) at least
    /// 2n columns (rows), see [`default_blocks`].
    pub blocks: Option<usize>,
    /// How modes are paired (modal method).
    pub matching: ModeMatching,
    /// Samples between the blocks of Q (P): `None` takes 1 (the pipeline takes the Hankel
    /// matrix's stride, so that heavily oversampled data give well-conditioned transforms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stride: Option<usize>,
}

/// Transforms above this condition number are treated as singular.
pub const MAX_CONDITION: f64 = 1e14;

/// A realization in reference coordinates, with what the transform looked like.
#[derive(Debug, Clone)]
pub struct Alignment {
    /// The aligned realization, A = T A2 T^-1, B = T B2, C = C2 T^-1.
    pub realization: Realization,
    /// T.
    pub transform: Mat<f64>,
    /// Condition number of T (2-norm).
    pub condition: f64,
    /// [C2 B2, ..., C2 A2^(b-1) B2] Q1^+: the realization's output matrix in reference
    /// coordinates, fitted to its Markov parameters.
    pub output_map: Mat<f64>,
    /// |output_map Q1|_F: the output map's Frobenius norm in the reference's input-normal
    /// coordinates.
    pub output_norm: f64,
}

/// A reference and everything about it that every alignment reuses.
#[derive(Debug, Clone)]
pub struct Aligner {
    /// The reference in the target coordinates (its own, or its modal form).
    reference: Realization,
    params: AlignParams,
    blocks: usize,
    stride: usize,
    q_ref: Mat<f64>,
    q_ref_pinv: Mat<f64>,
    p_ref_pinv: Option<Mat<f64>>,
    reference_modes: Vec<fdi_era::Mode>,
}

impl Aligner {
    /// Prepares alignments to `reference`.
    pub fn new(reference: &Realization, params: AlignParams) -> Result<Self> {
        let n = reference.order();
        if n == 0 {
            return Err(AlignError::NoStates);
        }
        let channels = match params.method {
            AlignmentMethod::Observability => reference.n_outputs(),
            _ => reference.n_inputs(),
        };
        let blocks = params.blocks.unwrap_or_else(|| default_blocks(n, channels));
        if blocks == 0 {
            return Err(AlignError::Setting {
                name: "blocks",
                value: blocks,
                rule: "be at least 1",
            });
        }
        enough_blocks(blocks, reference.n_inputs(), "inputs", n)?;
        params.matching.check()?;
        let (target, reference_modes) = match params.method {
            AlignmentMethod::Modal => {
                let decomposition = reference.modal_decomposition()?;
                let order: Vec<usize> = (0..decomposition.modes.len()).collect();
                let (t, t_inv) = modal_transform(reference, &decomposition, &order)?;
                let target = reference.similarity(t.as_ref(), t_inv.as_ref())?;
                let modes = target.modes()?;
                (target, modes)
            }
            _ => (reference.clone(), reference.modes()?),
        };
        let stride = params.stride.unwrap_or(1).max(1);
        let q_ref = target.controllability_strided(blocks, stride);
        let q_ref_pinv = conditioned_pinv(q_ref.as_ref())?;
        let p_ref_pinv = match params.method {
            AlignmentMethod::Observability => {
                enough_blocks(blocks, target.n_outputs(), "outputs", n)?;
                let p = target.observability_strided(blocks, stride);
                Some(conditioned_pinv(p.as_ref())?)
            }
            _ => None,
        };
        Ok(Self {
            reference: target,
            params,
            blocks,
            stride,
            q_ref,
            q_ref_pinv,
            p_ref_pinv,
            reference_modes,
        })
    }

    /// The reference in the target coordinates.
    pub fn reference(&self) -> &Realization {
        &self.reference
    }

    /// The reference's modes.
    pub fn reference_modes(&self) -> &[fdi_era::Mode] {
        &self.reference_modes
    }

    /// The settings.
    pub fn params(&self) -> &AlignParams {
        &self.params
    }

    /// Brings `realization` into the reference's coordinates.
    pub fn align(&self, realization: &Realization) -> Result<Alignment> {
        let n = self.reference.order();
        if realization.order() != n
            || realization.n_inputs() != self.reference.n_inputs()
            || realization.n_outputs() != self.reference.n_outputs()
        {
            return Err(AlignError::ShapeMismatch {
                expected: (n, self.reference.n_inputs(), self.reference.n_outputs()),
                found: (
                    realization.order(),
                    realization.n_inputs(),
                    realization.n_outputs(),
                ),
            });
        }
        let q2 = realization.controllability_strided(self.blocks, self.stride);
        let (t, t_inv) = match self.params.method {
            AlignmentMethod::Controllability => {
                let t = right_divide(self.q_ref.as_ref(), q2.as_ref())?;
                let t_inv = invert(t.as_ref())?;
                (t, t_inv)
            }
            AlignmentMethod::Observability => {
                let p2 = realization.observability_strided(self.blocks, self.stride);
                let p_pinv = self.p_ref_pinv.as_ref().ok_or(AlignError::Unprepared {
                    what: "observability pseudo-inverse",
                })?;
                let t = p_pinv * &p2;
                let t_inv = invert(t.as_ref())?;
                (t, t_inv)
            }
            AlignmentMethod::Modal => {
                let decomposition = realization.modal_decomposition()?;
                let order = self.pair_modes(&decomposition.modes)?;
                modal_transform(realization, &decomposition, &order)?
            }
        };
        let condition = condition(t.as_ref())?;
        if too_ill(condition) {
            return Err(AlignError::Singular { condition });
        }
        let aligned = realization.similarity(t.as_ref(), t_inv.as_ref())?;
        let output_map = &realization.c * &q2 * &self.q_ref_pinv;
        let output_norm = (&output_map * &self.q_ref).norm_l2();
        Ok(Alignment {
            realization: aligned,
            transform: t,
            condition,
            output_map,
            output_norm,
        })
    }

    /// For each reference mode (in order), the index of its partner among `modes`; every mode
    /// must find one.
    fn pair_modes(&self, modes: &[fdi_era::Mode]) -> Result<Vec<usize>> {
        let refs = &self.reference_modes;
        let count =
            |ms: &[fdi_era::Mode], osc: bool| ms.iter().filter(|m| m.oscillatory == osc).count();
        // Both have the same order (checked by `align`), so equal pairs mean equal real modes.
        if count(refs, true) != count(modes, true) {
            return Err(AlignError::ModeCounts {
                reference_oscillatory: count(refs, true),
                reference_real: count(refs, false),
                oscillatory: count(modes, true),
                real: count(modes, false),
            });
        }
        let relaxed = ModeMatching {
            min_consistency: 0.0,
            ..self.params.matching
        };
        let paired = relaxed.pair(refs, modes);
        // Real eigenvalues pair by value, in order.
        let mut real_ref: Vec<usize> = (0..refs.len()).filter(|&i| !refs[i].oscillatory).collect();
        let mut real_own: Vec<usize> = (0..modes.len())
            .filter(|&i| !modes[i].oscillatory)
            .collect();
        real_ref.sort_by(|&a, &b| refs[a].eigenvalue.re.total_cmp(&refs[b].eigenvalue.re));
        real_own.sort_by(|&a, &b| modes[a].eigenvalue.re.total_cmp(&modes[b].eigenvalue.re));
        let mut order = vec![usize::MAX; refs.len()];
        for (i, p) in paired.iter().enumerate() {
            if refs[i].oscillatory {
                order[i] = p.ok_or(AlignError::UnpairedMode {
                    mode: i + 1,
                    frequency_hz: refs[i].frequency_hz,
                })?;
            }
        }
        for (i, j) in real_ref.into_iter().zip(real_own) {
            order[i] = j;
        }
        Ok(order)
    }
}

/// The default number of blocks of Q (or P) for order n and `channels` inputs (outputs):
/// max(n, ceil(2n / channels)).
///
/// With a single input and n blocks Q is square, T = Q1 Q2^-1 interpolates exactly and every
/// aligned realization reproduces Q1 exactly: B is then the same in all of them and each row of
/// A varies along one direction only (A is similar to a companion matrix whose last column holds
/// all the variability), so the sample covariances of the slots are singular. Twice as many
/// columns as states make T a genuine least-squares fit.
pub fn default_blocks(n: usize, channels: usize) -> usize {
    n.max((2 * n).div_ceil(channels.max(1)))
}

fn too_ill(condition: f64) -> bool {
    condition.is_nan() || condition >= MAX_CONDITION
}

/// Fails unless `blocks` blocks of `channels` `what` ("inputs" of Q, "outputs" of P) have the
/// `states` columns (rows) a factor of full rank needs.
fn enough_blocks(blocks: usize, channels: usize, what: &'static str, states: usize) -> Result<()> {
    if blocks * channels < states {
        return Err(AlignError::TooFewBlocks {
            blocks,
            channels,
            what,
            states,
        });
    }
    Ok(())
}

/// The pseudo-inverse of a reference factor (Q or P), refused when it is too ill-conditioned
/// for the alignments to be meaningful.
fn conditioned_pinv(m: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let (p, condition) = pinv(m)?;
    if too_ill(condition) {
        return Err(AlignError::Singular { condition });
    }
    Ok(p)
}

/// A mode's input participation |w B| below this fraction of |w| |B|_F is rounding, not
/// excitation (a mode no input drives contributes nothing a test can measure), and likewise its
/// output shape |C psi| against |C|_F |psi|.
const NEGLIGIBLE_PARTICIPATION: f64 = 1e-10;

/// The scale kappa of a mode with left eigenvector `w` and right eigenvector `psi`, chosen so
/// that the mode's input participation w B / kappa has unit norm and a real, positive largest
/// entry (a real mode: real kappa, of that entry's sign). A mode no input drives is scaled by
/// its output shape instead: C psi kappa gets unit norm and a real, positive largest entry. Both
/// are unchanged when w and psi are rescaled (w / alpha, psi alpha), so the aligned realization
/// does not depend on the coordinates it came in. A mode neither driven nor seen has no scale a
/// similarity could match.
fn modal_scale(
    realization: &Realization,
    w: &[c64],
    psi: &[c64],
    oscillatory: bool,
) -> Result<c64> {
    let n = w.len();
    let input: Vec<c64> = (0..realization.n_inputs())
        .map(|col| (0..n).map(|j| w[j] * realization.b[(j, col)]).sum())
        .collect();
    let output: Vec<c64> = (0..realization.n_outputs())
        .map(|i| (0..n).map(|j| realization.c[(i, j)] * psi[j]).sum())
        .collect();
    let driven = norm(&input) > NEGLIGIBLE_PARTICIPATION * norm(w) * realization.b.norm_l2();
    let seen = norm(&output) > NEGLIGIBLE_PARTICIPATION * norm(psi) * realization.c.norm_l2();
    // The phase of the largest entry (a sign for a real mode) times the norm: dividing by it
    // normalises the vector.
    let normaliser = |v: &[c64]| {
        let big = v
            .iter()
            .copied()
            .max_by(|x, y| x.norm_sqr().total_cmp(&y.norm_sqr()))
            .unwrap_or(c64::new(1.0, 0.0));
        if oscillatory {
            big / big.norm() * norm(v)
        } else {
            c64::new(big.re.signum() * norm(v), 0.0)
        }
    };
    match (driven, seen) {
        (true, _) => Ok(normaliser(&input)),
        (false, true) => Ok(normaliser(&output).inv()),
        (false, false) => Err(AlignError::Singular {
            condition: f64::INFINITY,
        }),
    }
}

/// The Euclidean norm of a complex vector.
fn norm(v: &[c64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// T and T^-1 of the real modal form with the modes in `order` (indices into
/// `decomposition.modes`): a pair contributes rows Re(w), Im(w) of T (w its scaled left
/// eigenvector) and columns 2 Re(psi), -2 Im(psi) of T^-1; a real mode one row and one column.
/// Each mode is scaled by [`modal_scale`].
fn modal_transform(
    realization: &Realization,
    decomposition: &fdi_era::ModalDecomposition,
    order: &[usize],
) -> Result<(Mat<f64>, Mat<f64>)> {
    let n = realization.order();
    let mut t = Mat::<f64>::zeros(n, n);
    let mut t_inv = Mat::<f64>::zeros(n, n);
    let spanned: usize = order
        .iter()
        .map(|&k| 1 + usize::from(decomposition.modes[k].oscillatory))
        .sum();
    if spanned != n {
        return Err(AlignError::ModesSpan { spanned, states: n });
    }
    let mut row = 0;
    for &k in order {
        let mode = &decomposition.modes[k];
        let w: Vec<c64> = (0..n).map(|j| decomposition.left[(k, j)]).collect();
        let psi: Vec<c64> = (0..n).map(|i| decomposition.right[(i, k)]).collect();
        let kappa = modal_scale(realization, &w, &psi, mode.oscillatory)?;
        for j in 0..n {
            let wk = w[j] / kappa;
            let pk = psi[j] * kappa;
            if mode.oscillatory {
                t[(row, j)] = wk.re;
                t[(row + 1, j)] = wk.im;
                t_inv[(j, row)] = 2.0 * pk.re;
                t_inv[(j, row + 1)] = -2.0 * pk.im;
            } else {
                t[(row, j)] = wk.re;
                t_inv[(j, row)] = pk.re;
            }
        }
        row += if mode.oscillatory { 2 } else { 1 };
    }
    Ok((t, t_inv))
}
