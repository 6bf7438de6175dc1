//! Pairing the modes of a realization with those of a reference.
//!
//! Comparing frequencies by sorted position breaks as soon as one realization has a spurious
//! (computational) mode or lacks one the data no longer excite. Instead each reference mode is
//! paired with at most one mode of the realization by a minimum-cost assignment, the cost of a
//! pair combining the frequency distance and the shape (MAC) distance; pairs that cost more than
//! a limit are not made, and the reference mode is reported missing.

use serde::{Deserialize, Serialize};

use crate::error::{EraError, Result};
use crate::modal::{Mode, mac};

/// Mode pairing settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModeMatching {
    /// Relative frequency distance counted as one unit of cost: |ln(f / f_ref)| / scale.
    pub frequency_scale: f64,
    /// Weight of the shape distance 1 - MAC.
    pub mac_weight: f64,
    /// Pairs costing more are not made.
    pub max_cost: f64,
    /// Candidates must be oscillatory and stable with at least this EMAC and MPC
    /// (0 accepts every oscillatory, stable mode).
    pub min_consistency: f64,
    /// Reference modes need at least this EMAC and MPC to be compared at all: below it a
    /// reference mode is computational (it fits noise, and its frequency scatters widely from
    /// test to test), and averaging its discordance with those of the physical modes only
    /// dilutes a real frequency shift.
    #[serde(default = "default_reference_consistency")]
    pub min_reference_consistency: f64,
}

fn default_reference_consistency() -> f64 {
    0.5
}

impl Default for ModeMatching {
    fn default() -> Self {
        // With these weights a pair 20 % apart in frequency with MAC 0.5 still matches (cost
        // about 2.3), which a structural change can do to a mode; a pair 35 % apart cannot.
        Self {
            frequency_scale: 0.1,
            mac_weight: 1.0,
            max_cost: 3.5,
            min_consistency: 0.0,
            min_reference_consistency: default_reference_consistency(),
        }
    }
}

impl ModeMatching {
    /// Checks the settings.
    pub fn check(self) -> Result<Self> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let fraction = |v: f64| (0.0..=1.0).contains(&v);
        let rules: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "mode matching: frequency_scale",
                self.frequency_scale,
                positive(self.frequency_scale),
                "be finite and positive",
            ),
            (
                "mode matching: mac_weight",
                self.mac_weight,
                self.mac_weight.is_finite() && self.mac_weight >= 0.0,
                "be finite and non-negative",
            ),
            (
                "mode matching: max_cost",
                self.max_cost,
                positive(self.max_cost),
                "be finite and positive",
            ),
            (
                "mode matching: min_consistency",
                self.min_consistency,
                fraction(self.min_consistency),
                "lie between 0 and 1",
            ),
            (
                "mode matching: min_reference_consistency",
                self.min_reference_consistency,
                fraction(self.min_reference_consistency),
                "lie between 0 and 1",
            ),
        ];
        match rules.into_iter().find(|r| !r.2) {
            None => Ok(self),
            Some((name, value, _, rule)) => Err(EraError::Setting { name, value, rule }),
        }
    }

    /// The cost of pairing reference mode `r` with mode `m`.
    pub fn cost(&self, r: &Mode, m: &Mode) -> f64 {
        let ratio = (m.frequency_hz.max(1e-12) / r.frequency_hz.max(1e-12))
            .ln()
            .abs();
        let shape = if r.shape.len() == m.shape.len() {
            1.0 - mac(&r.shape, &m.shape)
        } else {
            1.0
        };
        ratio / self.frequency_scale + self.mac_weight * shape
    }

    /// The reference modes that are compared: oscillatory, stable, and at least
    /// `min_reference_consistency` in EMAC and MPC.
    pub fn slots(&self, reference: &[Mode]) -> Vec<usize> {
        (0..reference.len())
            .filter(|&i| {
                reference[i].is_consistent(
                    self.min_reference_consistency,
                    self.min_reference_consistency,
                )
            })
            .collect()
    }

    /// For each of the reference modes `subset` (indices into `reference`), the index of its
    /// partner in `modes`, or `None`; the assignment is made among those reference modes only.
    pub fn pair_subset(
        &self,
        reference: &[Mode],
        subset: &[usize],
        modes: &[Mode],
    ) -> Vec<Option<usize>> {
        let candidates: Vec<usize> = (0..modes.len())
            .filter(|&j| modes[j].is_consistent(self.min_consistency, self.min_consistency))
            .collect();
        let cost: Vec<Vec<f64>> = subset
            .iter()
            .map(|&i| {
                candidates
                    .iter()
                    .map(|&j| self.cost(&reference[i], &modes[j]))
                    .collect()
            })
            .collect();
        assign(&cost, self.max_cost)
            .into_iter()
            .map(|a| a.map(|c| candidates[c]))
            .collect()
    }

    /// For each reference mode, the index of its partner in `modes`, or `None` if it has none.
    ///
    /// Only oscillatory reference modes are paired; real reference modes get `None`.
    pub fn pair(&self, reference: &[Mode], modes: &[Mode]) -> Vec<Option<usize>> {
        let refs: Vec<usize> = (0..reference.len())
            .filter(|&i| reference[i].oscillatory)
            .collect();
        let mut out = vec![None; reference.len()];
        for (&i, partner) in refs.iter().zip(self.pair_subset(reference, &refs, modes)) {
            out[i] = partner;
        }
        out
    }
}

/// Minimum-cost assignment of rows to columns where leaving a row unassigned costs `miss` and a
/// pair costing more than `miss` is never made (Hungarian method on the square matrix padded
/// with "missing" slots).
pub fn assign(cost: &[Vec<f64>], miss: f64) -> Vec<Option<usize>> {
    let rows = cost.len();
    let cols = cost.first().map_or(0, Vec::len);
    if rows == 0 {
        return Vec::new();
    }
    let size = rows + cols;
    let big = miss * 1e6 + 1e6;
    // Rows 0..rows: reference modes; rows..size: placeholders for unused candidates.
    // Cols 0..cols: candidates; cols..size: "missing" slot of each reference row.
    let entry = |i: usize, j: usize| -> f64 {
        match (i < rows, j < cols) {
            (true, true) => {
                let c = cost[i][j];
                if c.is_finite() && c <= miss { c } else { big }
            }
            (true, false) => {
                if j - cols == i {
                    miss
                } else {
                    big
                }
            }
            (false, true) => {
                if i - rows == j {
                    0.0
                } else {
                    big
                }
            }
            (false, false) => 0.0,
        }
    };
    let matching = hungarian(size, entry);
    (0..rows)
        .map(|i| {
            let j = matching[i];
            (j < cols && cost[i][j].is_finite() && cost[i][j] <= miss).then_some(j)
        })
        .collect()
}

/// The O(n^3) Hungarian algorithm (Kuhn-Munkres with potentials) on an n x n cost given by
/// `c(i, j)`; returns the column assigned to each row.
fn hungarian(n: usize, c: impl Fn(usize, usize) -> f64) -> Vec<usize> {
    // 1-based arrays with a sentinel at 0, after the classic e-maxx formulation.
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![f64::INFINITY; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = f64::INFINITY;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = c(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut row_to_col = vec![0usize; n];
    for j in 1..=n {
        if p[j] > 0 {
            row_to_col[p[j] - 1] = j - 1;
        }
    }
    row_to_col
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignment_is_optimal_and_respects_the_miss_cost() {
        // Greedy would pair row 0 with column 0 (cost 1) and leave row 1 with cost 10.
        let cost = vec![vec![1.0, 2.0], vec![2.0, 10.0]];
        assert_eq!(assign(&cost, 100.0), vec![Some(1), Some(0)]);
        // Too expensive pairs are left unmade.
        let cost = vec![vec![5.0, 9.0], vec![0.5, 9.0]];
        assert_eq!(assign(&cost, 3.0), vec![None, Some(0)]);
        // More rows than columns.
        let cost = vec![vec![1.0], vec![0.2], vec![3.0]];
        assert_eq!(assign(&cost, 2.0), vec![None, Some(0), None]);
        assert!(assign(&[], 1.0).is_empty());
    }

    #[test]
    fn assignment_matches_brute_force_on_small_problems() {
        // Deterministic pseudo-random 4x5 costs in [0, 4 scale), missing at 2.5 scale: the
        // optimum does not depend on the unit, nor may the padding's cost of a forbidden
        // pair, which must stay above the missing cost at every scale.
        for scale in [0.2, 1.0, 1e7] {
            brute_force_agrees(scale);
        }
    }

    fn brute_force_agrees(scale: f64) {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as f64 / (1u64 << 31) as f64 * 4.0 * scale
        };
        for _ in 0..200 {
            let cost: Vec<Vec<f64>> = (0..4).map(|_| (0..5).map(|_| next()).collect()).collect();
            let miss = 2.5 * scale;
            let got = assign(&cost, miss);
            let total = |a: &[Option<usize>]| -> f64 {
                a.iter()
                    .enumerate()
                    .map(|(i, j)| j.map_or(miss, |j| cost[i][j]))
                    .sum()
            };
            // Brute force over all partial injections rows -> cols.
            let mut best = f64::INFINITY;
            let mut choice = [0usize; 4];
            loop {
                let a: Vec<Option<usize>> = choice
                    .iter()
                    .map(|&c| if c == 5 { None } else { Some(c) })
                    .collect();
                let used: Vec<usize> = a.iter().flatten().copied().collect();
                let mut dedup = used.clone();
                dedup.sort();
                dedup.dedup();
                if dedup.len() == used.len()
                    && a.iter()
                        .enumerate()
                        .all(|(i, j)| j.is_none_or(|j| cost[i][j] <= miss))
                {
                    best = best.min(total(&a));
                }
                let mut k = 0;
                while k < 4 {
                    choice[k] += 1;
                    if choice[k] <= 5 {
                        break;
                    }
                    choice[k] = 0;
                    k += 1;
                }
                if k == 4 {
                    break;
                }
            }
            assert!(
                (total(&got) - best).abs() < 1e-9 * scale,
                "scale {scale}: {} vs {best}",
                total(&got)
            );
        }
    }
}
