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

    /// The observation's slots of one matrix group: the rows of A, the columns of B or the
    /// rows of C.
    pub(crate) fn slots(&self, group: Group) -> Vec<Vec<f64>> {
        let rows = |m: &Mat<f64>| -> Vec<Vec<f64>> {
            (0..m.nrows())
                .map(|i| m.row(i).iter().copied().collect())
                .collect()
        };
        match group {
            Group::A => rows(&self.a),
            Group::B => (0..self.b.ncols())
                .map(|j| self.b.col(j).iter().copied().collect())
                .collect(),
            Group::C => rows(&self.c),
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

/// A group of observation slots of the realization's matrices (the modes are the fourth
/// group, handled apart: a mode may be missing in a realization).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The rows of A.
    A,
    /// The columns of B.
    B,
    /// The rows of C.
    C,
}

impl Group {
    /// The three, in the paper's order.
    pub const ALL: [Group; 3] = [Group::A, Group::B, Group::C];

    /// Where the group's slot models stand in [`crate::Baseline::slots`] (the modes' at 3).
    pub fn index(self) -> usize {
        self as usize
    }

    /// How messages name one of its slots.
    pub fn slot_name(self) -> &'static str {
        crate::GROUPS[self.index()]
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

    /// The discordances of one matrix group, `[slot][realization]`.
    pub fn group(&self, g: Group) -> &[Vec<f64>] {
        match g {
            Group::A => &self.a,
            Group::B => &self.b,
            Group::C => &self.c,
        }
    }

    pub(crate) fn group_mut(&mut self, g: Group) -> &mut Vec<Vec<f64>> {
        match g {
            Group::A => &mut self.a,
            Group::B => &mut self.b,
            Group::C => &mut self.c,
        }
    }

    /// Per realization, the sum over the slots of group `g`.
    pub fn sums(&self, g: Group) -> Vec<f64> {
        let group = self.group(g);
        (0..self.len())
            .map(|k| group.iter().map(|slot| slot[k]).sum())
            .collect()
    }
}
