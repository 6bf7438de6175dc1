//! The discrete state-space model in modal coordinates: one 2 x 2 block per mode.
//!
//! A classically damped structure (modal or Rayleigh damping) decouples into independent
//! single-degree-of-freedom oscillators, so its exact zero-order-hold model is block diagonal
//! in the coordinates z = [eta_i, eta_i'] of the mass-normalised modes. Simulating it costs
//! O(n (2 + r) + m n) per sample instead of O(n^2) for the dense model, which matters for
//! finite-element models with hundreds of states.

use faer::{Mat, MatRef};

use crate::error::Result;
use crate::expm::expm;
use crate::model::{Model, Quantity};
use crate::state_space::simulate_outputs;

/// One mode's discrete dynamics: `z[k+1] = a z[k] + gamma (b . u[k])`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalBlock {
    /// 2 x 2 transition matrix (row-major).
    pub a: [f64; 4],
    /// Response of z to a unit modal force held over one sample.
    pub gamma: [f64; 2],
    /// Modal participation of each input: phi_i' F.
    pub b: Vec<f64>,
}

/// A structural model in modal coordinates, exactly equivalent to its dense discretisation.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalStateSpace {
    /// One block per mode, ascending frequency.
    pub blocks: Vec<ModalBlock>,
    /// Output matrix in modal coordinates (m x 2 modes).
    pub c: Mat<f64>,
    /// Feed-through (m x r).
    pub d: Mat<f64>,
    /// Sample interval (s).
    pub dt: f64,
}

impl Model {
    /// The exact zero-order-hold model in modal coordinates.
    pub fn modal_state_space(&self, dt: f64) -> Result<ModalStateSpace> {
        let modal = self.modal()?;
        let omegas = modal.circular_frequencies();
        let n = self.n_dof();
        let r = self.actuators.len();
        let phi = &modal.mode_shapes;
        let mut blocks = Vec::with_capacity(n);
        for i in 0..n {
            let (w, z) = (omegas[i], modal.damping_ratios[i]);
            let aug = Mat::from_fn(3, 3, |row, col| {
                dt * match (row, col) {
                    (0, 1) | (1, 2) => 1.0,
                    (1, 0) => -w * w,
                    (1, 1) => -2.0 * z * w,
                    _ => 0.0,
                }
            });
            let e = expm(aug.as_ref())?;
            let b = (0..r)
                .map(|j| {
                    (0..n)
                        .map(|k| phi[(k, i)] * self.actuators[j].weights[k])
                        .sum()
                })
                .collect();
            blocks.push(ModalBlock {
                a: [e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]],
                gamma: [e[(0, 2)], e[(1, 2)]],
                b,
            });
        }
        let m = self.sensors.len();
        let mut c = Mat::<f64>::zeros(m, 2 * n);
        let mut d = Mat::<f64>::zeros(m, r);
        for (row, s) in self.sensors.iter().enumerate() {
            for i in 0..n {
                let shape = s.read(|k| phi[(k, i)]);
                let (w, z) = (omegas[i], modal.damping_ratios[i]);
                match s.quantity {
                    Quantity::Displacement => c[(row, 2 * i)] = shape,
                    Quantity::Velocity => c[(row, 2 * i + 1)] = shape,
                    Quantity::Acceleration => {
                        c[(row, 2 * i)] = -w * w * shape;
                        c[(row, 2 * i + 1)] = -2.0 * z * w * shape;
                        for j in 0..r {
                            d[(row, j)] += shape * blocks[i].b[j];
                        }
                    }
                }
            }
        }
        Ok(ModalStateSpace { blocks, c, d, dt })
    }
}

impl ModalStateSpace {
    /// The response to `inputs` (samples x inputs) from rest, as samples x outputs.
    pub fn simulate(&self, inputs: MatRef<'_, f64>) -> Mat<f64> {
        let states = 2 * self.blocks.len();
        simulate_outputs(inputs, self.c.as_ref(), self.d.as_ref(), states, |z, u| {
            for (i, block) in self.blocks.iter().enumerate() {
                let force: f64 = block.b.iter().zip(u).map(|(b, u)| b * u).sum();
                let (z0, z1) = (z[2 * i], z[2 * i + 1]);
                z[2 * i] = block.a[0] * z0 + block.a[1] * z1 + block.gamma[0] * force;
                z[2 * i + 1] = block.a[2] * z0 + block.a[3] * z1 + block.gamma[1] * force;
            }
        })
    }
}
