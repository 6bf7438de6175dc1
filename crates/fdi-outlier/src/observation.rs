//! What one aligned realization contributes, and the discordances of a set of them.

use faer::Mat;
use fdi_era::{Mode, ModeMatching};
use serde::{Deserialize, Serialize};

/// What one aligned realization contributes to the statistics.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Observation {
    /// Aligned A (its rows are slots).
    #[serde(with = "fdi_era::serde_mat")]
    pub a: Mat<f64>,
    /// Aligned B (its columns are slots).
    #[serde(with = "fdi_era::serde_mat")]
    pub b: Mat<f64>,
    /// Aligned C (its rows are slots).
    #[serde(with = "fdi_era::serde_mat")]
    pub c: Mat<f64>,
    /// Damped frequency (Hz) of the mode paired with each compared reference mode
    /// ([`ModeMatching::slots`]), `None` when no mode pairs with it.
    pub frequencies: Vec<Option<f64>>,
    /// Frobenius norm of the realization's output map in reference coordinates (n_cc input).
    pub c_norm: f64,
}

impl Observation {
    /// An observation from its parts.
    pub fn new(
        a: Mat<f64>,
        b: Mat<f64>,
        c: Mat<f64>,
        frequencies: Vec<Option<f64>>,
        c_norm: f64,
    ) -> Self {
        Self {
            a,
            b,
            c,
            frequencies,
            c_norm,
        }
    }

    /// The observation of an aligned realization: `modes` are its modes, `reference` the
    /// reference's, paired by `matching`; `c_norm` the norm of its output map.
    pub fn from_realization(
        aligned: &fdi_era::Realization,
        modes: &[Mode],
        reference: &[Mode],
        matching: &ModeMatching,
        c_norm: f64,
    ) -> Self {
        let slots = matching.slots(reference);
        let frequencies = matching
            .pair_subset(reference, &slots, modes)
            .into_iter()
            .map(|p| p.map(|j| modes[j].frequency_hz))
            .collect();
        Self {
            a: aligned.a.clone(),
            b: aligned.b.clone(),
            c: aligned.c.clone(),
            frequencies,
            c_norm,
        }
    }

    pub(crate) fn slots(&self, group: usize) -> Vec<Vec<f64>> {
        match group {
            0 => (0..self.a.nrows())
                .map(|i| self.a.row(i).iter().copied().collect())
                .collect(),
            1 => (0..self.b.ncols())
                .map(|j| self.b.col(j).iter().copied().collect())
                .collect(),
            2 => (0..self.c.nrows())
                .map(|i| self.c.row(i).iter().copied().collect())
                .collect(),
            _ => Vec::new(),
        }
    }

    pub(crate) fn shape(&self) -> (usize, usize, usize, usize) {
        (
            self.a.nrows(),
            self.b.ncols(),
            self.c.nrows(),
            self.frequencies.len(),
        )
    }
}

/// Discordances of a set of realizations: `group[slot][realization]`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Discordances {
    /// Rows of A.
    pub a: Vec<Vec<f64>>,
    /// Columns of B.
    pub b: Vec<Vec<f64>>,
    /// Rows of C.
    pub c: Vec<Vec<f64>>,
    /// Modes (`None` where the mode is missing in that realization).
    pub f: Vec<Vec<Option<f64>>>,
}

impl Discordances {
    /// Number of realizations scored.
    pub fn len(&self) -> usize {
        self.a.first().map_or(0, Vec::len)
    }

    /// True when no realization was scored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Per realization, the sum over the slots of group `g` (0 = A, 1 = B, 2 = C).
    pub fn sums(&self, g: usize) -> Vec<f64> {
        let group = match g {
            0 => &self.a,
            1 => &self.b,
            _ => &self.c,
        };
        (0..self.len())
            .map(|k| group.iter().map(|slot| slot[k]).sum())
            .collect()
    }
}
