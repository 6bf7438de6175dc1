//! The stabilisation diagram: the poles of the realizations of increasing order read from one
//! Hankel decomposition, each marked by how little it moved from the order below.
//!
//! Physical modes reappear at every order above the one that first resolves them, at nearly the
//! same frequency, damping and shape; computational poles that fit the noise wander. A modal
//! analyst reads the order off the orders at which the physical columns have settled.

use faer::Mat;
use faer::c64;
use serde::{Deserialize, Serialize};

use crate::era::HankelDecomposition;
use crate::error::{EraError, Result};
use crate::modal::mac;

/// Default step between orders: structural modes come in conjugate pairs.
pub const DEFAULT_ORDER_STEP: usize = 2;

/// Orders the diagram spans above the chosen one by default (at least; see
/// [`StabilisationParams::max_order`]).
pub const DEFAULT_ORDERS_ABOVE: usize = 20;

/// How far a pole may move between consecutive orders and still count as the same pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StabilityCriteria {
    /// Largest relative change of damped frequency, |f - f'| / f'.
    pub frequency: f64,
    /// Largest relative change of damping ratio, |zeta - zeta'| / zeta'.
    pub damping: f64,
    /// Smallest MAC between the two mode shapes.
    pub mac: f64,
}

impl Default for StabilityCriteria {
    /// 1 % in frequency, 5 % in damping and a MAC of 0.98: the limits modal-analysis packages
    /// commonly apply.
    fn default() -> Self {
        Self {
            frequency: 0.01,
            damping: 0.05,
            mac: 0.98,
        }
    }
}

/// Stabilisation diagram settings as a caller states them; [`StabilisationParams::check`]
/// validates them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StabilisationParams {
    /// Highest order drawn. `None`: the larger of twice the chosen order and the chosen order
    /// plus [`DEFAULT_ORDERS_ABOVE`]. Never more than the Hankel matrix supports.
    pub max_order: Option<usize>,
    /// Step between orders (`None`: [`DEFAULT_ORDER_STEP`]); the orders are its multiples.
    pub step: Option<usize>,
    /// When a pole counts as stable.
    pub criteria: StabilityCriteria,
}

/// Validated stabilisation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stabilisation {
    params: StabilisationParams,
    step: usize,
}

impl StabilisationParams {
    /// Validates the settings.
    pub fn check(self) -> Result<Stabilisation> {
        let step = self.step.unwrap_or(DEFAULT_ORDER_STEP);
        if step == 0 {
            return Err(EraError::CountSetting {
                name: "the stabilisation order step",
                value: 0,
                rule: "be at least 1",
            });
        }
        if self.max_order.is_some_and(|m| m < step) {
            return Err(EraError::CountSetting {
                name: "the stabilisation diagram's highest order",
                value: self.max_order.unwrap_or(0),
                rule: "be at least the order step",
            });
        }
        let c = self.criteria;
        for (name, value) in [
            ("the stabilisation frequency tolerance", c.frequency),
            ("the stabilisation damping tolerance", c.damping),
            ("the stabilisation MAC limit", c.mac),
        ] {
            if !(value > 0.0 && value < 1.0) {
                return Err(EraError::Setting {
                    name,
                    value,
                    rule: "lie in (0, 1)",
                });
            }
        }
        Ok(Stabilisation { params: self, step })
    }
}

/// What a pole did between the order below and its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PoleStatus {
    /// Unstable (|lambda| >= 1, so damping not positive): not a structural mode.
    Unphysical,
    /// No pole of the order below within the frequency tolerance.
    New,
    /// Stable in frequency only.
    Frequency,
    /// Stable in frequency and damping.
    FrequencyDamping,
    /// Stable in frequency and mode shape.
    FrequencyShape,
    /// Stable in frequency, damping and mode shape.
    Stable,
}

/// One oscillatory pole of one order.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pole {
    /// Damped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Critical-damping ratio.
    pub damping_ratio: f64,
    /// Against the order below.
    pub status: PoleStatus,
}

/// The oscillatory poles of one order, by increasing frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderPoles {
    /// Model order.
    pub order: usize,
    /// Its poles (empty when `failed`).
    pub poles: Vec<Pole>,
    /// The realization or its eigen-decomposition failed at this order.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub failed: bool,
}

/// A stabilisation diagram.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilisationDiagram {
    /// The order the realization was given (marked on the diagram).
    pub chosen_order: usize,
    /// The criteria the statuses were judged by.
    pub criteria: StabilityCriteria,
    /// One row per order, increasing.
    pub rows: Vec<OrderPoles>,
}

impl StabilisationDiagram {
    /// The row of `order`, if drawn.
    pub fn row(&self, order: usize) -> Option<&OrderPoles> {
        self.rows.iter().find(|r| r.order == order)
    }

    /// What makes a diagram read from a file impossible: orders that do not increase, a failed
    /// row with poles, a frequency that is not positive or a damping ratio that is not finite.
    pub fn check(&self) -> std::result::Result<(), String> {
        if let Some(w) = self.rows.windows(2).find(|w| w[0].order >= w[1].order) {
            return Err(format!(
                "stabilisation orders {} then {} do not increase",
                w[0].order, w[1].order
            ));
        }
        for row in &self.rows {
            if row.failed && !row.poles.is_empty() {
                return Err(format!(
                    "stabilisation order {} failed but has poles",
                    row.order
                ));
            }
            if let Some(p) = row.poles.iter().find(|p| {
                !(p.frequency_hz > 0.0 && p.frequency_hz.is_finite() && p.damping_ratio.is_finite())
            }) {
                return Err(format!(
                    "stabilisation order {}: a pole at {} Hz with damping {}",
                    row.order, p.frequency_hz, p.damping_ratio
                ));
            }
        }
        Ok(())
    }
}

/// A pole with what the next order is compared with.
struct Candidate {
    pole: Pole,
    shape: Vec<c64>,
}

impl Stabilisation {
    /// The orders drawn around a chosen order, for a decomposition that supports `supported`.
    pub fn orders(&self, chosen: usize, supported: usize) -> Vec<usize> {
        let top = self
            .params
            .max_order
            .unwrap_or((2 * chosen).max(chosen + DEFAULT_ORDERS_ABOVE))
            .min(supported);
        (1..=top / self.step).map(|k| k * self.step).collect()
    }

    /// The diagram of `hankel`, marking `chosen` as the order given to the realization. One
    /// product U' H(1) V serves every order; an order whose realization or eigen-decomposition
    /// fails is kept as a failed row.
    pub fn diagram(&self, hankel: &HankelDecomposition, chosen: usize) -> StabilisationDiagram {
        let orders = self.orders(chosen, hankel.max_order());
        let core = orders
            .last()
            .and_then(|&top| hankel.core(top).ok())
            .unwrap_or_else(|| Mat::zeros(0, 0));
        let mut rows = Vec::with_capacity(orders.len());
        let mut below: Vec<Candidate> = Vec::new();
        for order in orders {
            let current = hankel
                .truncate(&core, order)
                .and_then(|r| r.modes())
                .map(|modes| {
                    modes
                        .into_iter()
                        .filter(|m| m.oscillatory)
                        .map(|m| {
                            // |lambda| < 1 is positive damping: one test decides both.
                            let physical = m.stable;
                            let pole = Pole {
                                frequency_hz: m.frequency_hz,
                                damping_ratio: m.damping_ratio,
                                status: PoleStatus::Unphysical,
                            };
                            let mut c = Candidate {
                                pole,
                                shape: m.shape,
                            };
                            if physical {
                                c.pole.status = self.status(&c, &below);
                            }
                            c
                        })
                        .collect::<Vec<_>>()
                });
            match current {
                Ok(poles) => {
                    rows.push(OrderPoles {
                        order,
                        poles: poles.iter().map(|c| c.pole).collect(),
                        failed: false,
                    });
                    below = poles;
                }
                Err(_) => {
                    rows.push(OrderPoles {
                        order,
                        poles: Vec::new(),
                        failed: true,
                    });
                    below.clear();
                }
            }
        }
        StabilisationDiagram {
            chosen_order: chosen,
            criteria: self.params.criteria,
            rows,
        }
    }

    /// The status of a physical pole against the physical poles of the order below: the one
    /// nearest in frequency, if within the frequency tolerance, decides.
    fn status(&self, pole: &Candidate, below: &[Candidate]) -> PoleStatus {
        let c = self.params.criteria;
        let f = pole.pole.frequency_hz;
        let nearest = below
            .iter()
            .filter(|b| b.pole.status != PoleStatus::Unphysical)
            .map(|b| ((f - b.pole.frequency_hz).abs() / b.pole.frequency_hz, b))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        let Some((df, b)) = nearest else {
            return PoleStatus::New;
        };
        // A NaN difference (a pole at 0 Hz below) is no match either.
        if df.is_nan() || df > c.frequency {
            return PoleStatus::New;
        }
        let zeta = b.pole.damping_ratio;
        let damping = (pole.pole.damping_ratio - zeta).abs() <= c.damping * zeta;
        let shape = mac(&pole.shape, &b.shape) >= c.mac;
        match (damping, shape) {
            (true, true) => PoleStatus::Stable,
            (true, false) => PoleStatus::FrequencyDamping,
            (false, true) => PoleStatus::FrequencyShape,
            (false, false) => PoleStatus::Frequency,
        }
    }
}

#[cfg(test)]
mod tests;
