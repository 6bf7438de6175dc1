//! Modal analysis: the generalised symmetric eigenproblem K phi = omega^2 M phi.

use faer::{Mat, MatRef, Side};

use crate::error::{Result, StructureError};
use crate::model::{Damping, Model};
use crate::symmetric::symmetric_part;

/// Natural frequencies, damping and mass-normalised mode shapes of a model.
#[derive(Debug, Clone)]
pub struct ModalAnalysis {
    /// Undamped natural frequencies (Hz), ascending.
    pub natural_frequencies_hz: Vec<f64>,
    /// Critical-damping ratio of each mode.
    pub damping_ratios: Vec<f64>,
    /// Damped natural frequencies f_n sqrt(1 - zeta^2) (Hz).
    pub damped_frequencies_hz: Vec<f64>,
    /// Mode shapes as columns, normalised so that Phi' M Phi = I; the largest component of each
    /// column is positive.
    pub mode_shapes: Mat<f64>,
}

impl ModalAnalysis {
    /// Undamped circular frequencies (rad/s).
    pub fn circular_frequencies(&self) -> Vec<f64> {
        self.natural_frequencies_hz
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect()
    }
}

/// L^-1 K L^-T for the Cholesky factor L of the mass matrix: a symmetric matrix whose
/// eigenvalues are those of K phi = omega^2 M phi. Formed by two triangular solves (K is
/// symmetric), then made exactly symmetric.
pub(crate) fn reduced_stiffness(l: MatRef<'_, f64>, k: &Mat<f64>) -> Mat<f64> {
    let mut x = k.clone();
    l.solve_lower_triangular_in_place(&mut x);
    let mut kt = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(&mut kt);
    symmetric_part(kt.as_ref())
}

impl Model {
    /// Solves K phi = omega^2 M phi through the Cholesky factor of M.
    pub fn modal(&self) -> Result<ModalAnalysis> {
        let m = self.mass_matrix();
        let k = self.stiffness_matrix();
        let n = m.nrows();
        let llt = m
            .llt(Side::Lower)
            .map_err(|_| StructureError::MassNotPositiveDefinite)?;
        let l = llt.L();
        let kt = reduced_stiffness(l, &k);
        let evd =
            kt.self_adjoint_eigen(Side::Lower)
                .map_err(|_| StructureError::Decomposition {
                    operation: "the stiffness eigenvalue decomposition",
                })?;
        let eig: Vec<f64> = evd.S().column_vector().iter().copied().collect();
        let largest = eig.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        if let Some(&most_negative) = eig.first()
            && most_negative < -1e-10 * largest.max(f64::MIN_POSITIVE)
        {
            return Err(StructureError::StiffnessIndefinite {
                eigenvalue: most_negative,
            });
        }
        let mut shapes = evd.U().to_owned();
        l.transpose().solve_upper_triangular_in_place(&mut shapes);
        for j in 0..n {
            let (mut big, mut sign) = (0.0f64, 1.0);
            for i in 0..n {
                if shapes[(i, j)].abs() > big {
                    big = shapes[(i, j)].abs();
                    sign = shapes[(i, j)].signum();
                }
            }
            for i in 0..n {
                shapes[(i, j)] *= sign;
            }
        }
        let omegas: Vec<f64> = eig.iter().map(|&l| l.max(0.0).sqrt()).collect();
        let damping_ratios: Vec<f64> = match &self.damping {
            Damping::Modal(ratios) => ratios.clone(),
            Damping::Rayleigh { mass, stiffness } => omegas
                .iter()
                .map(|&w| {
                    if w > 0.0 {
                        mass / (2.0 * w) + stiffness * w / 2.0
                    } else if *mass > 0.0 {
                        f64::INFINITY
                    } else {
                        0.0
                    }
                })
                .collect(),
        };
        if let Some(i) = damping_ratios.iter().position(|z| z.is_nan() || *z >= 1.0) {
            return Err(StructureError::Overdamped {
                mode: i + 1,
                ratio: damping_ratios[i],
            });
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        Ok(ModalAnalysis {
            natural_frequencies_hz: omegas.iter().map(|w| w / two_pi).collect(),
            damped_frequencies_hz: omegas
                .iter()
                .zip(&damping_ratios)
                .map(|(w, z)| w * (1.0 - z * z).sqrt() / two_pi)
                .collect(),
            damping_ratios,
            mode_shapes: shapes,
        })
    }

    /// The viscous damping matrix C (N s/m) implied by the damping model.
    ///
    /// Modal ratios give C = M Phi diag(2 zeta_i omega_i) Phi' M, which has exactly the requested
    /// ratio on every (mass-normalised) mode.
    pub fn damping_matrix(&self) -> Result<Mat<f64>> {
        let m = self.mass_matrix();
        match &self.damping {
            Damping::Rayleigh { mass, stiffness } => {
                Ok(*mass * &m + *stiffness * self.stiffness_matrix())
            }
            Damping::Modal(_) => {
                let modal = self.modal()?;
                let omegas = modal.circular_frequencies();
                let n = m.nrows();
                let mphi = &m * &modal.mode_shapes;
                let weighted = Mat::from_fn(n, n, |i, j| {
                    mphi[(i, j)] * 2.0 * modal.damping_ratios[j] * omegas[j]
                });
                Ok(&weighted * mphi.transpose())
            }
        }
    }
}
