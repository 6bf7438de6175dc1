//! The first stages run over the tests: every test realized at the reference's order and
//! aligned to the reference, in parallel and in test order, and the realizations that cannot
//! be compared set aside with a warning.

use fdi_align::Aligner;
use fdi_era::{Era, HankelSize, OrderSelection, Realization};
use fdi_outlier::Observation;
use rayon::prelude::*;

use crate::error::{PipelineError, RecordProblem, Result};
use crate::reduce::{Reduced, Side, in_order};
use crate::{Pipeline, Progress};

/// A realization whose alignment condition exceeds this multiple of the median of its set is
/// set aside. The transform's errors enter its aligned matrices through the condition, and
/// their discordances through its square: at 30 times its peers' condition one realization can
/// carry a thousand times their discordance from the alignment alone, enough to move a set's
/// mean past any threshold. Among healthy realizations the ratio stays within about 25 (the
/// Table 4 truss, seeds 1-8), while the outliers reach 50 to 500. The median of the realization's
/// own set is the measure, so that a fault, which moves the whole set, sets nothing aside.
pub const OUTLYING_CONDITION: f64 = 30.0;

/// The aligned observations with each similarity transform's condition number, in test order;
/// the index (in the reduced list) of each; and the warnings naming the realizations that could
/// not be aligned or were set aside.
pub(crate) struct Observed {
    pub(crate) observed: Vec<(Observation, f64)>,
    pub(crate) indices: Vec<usize>,
    pub(crate) warnings: Vec<String>,
}

impl Pipeline {
    /// Realizes every test at the given order, then aligns it and reads its modes (two stages);
    /// the realizations that cannot be aligned are left out, with a warning.
    pub(crate) fn observe(
        &self,
        reduced: &[Reduced],
        order: usize,
        hankel: HankelSize,
        aligner: &Aligner,
        which: Side,
        progress: &dyn Progress,
    ) -> Result<Observed> {
        let era = hankel.era(OrderSelection::Fixed(order)).check()?;
        let realizations = realize_all(&era, reduced, which, progress)?;
        let out = self.align_all(&realizations, reduced, aligner, which, progress)?;
        without_unaligned(out, reduced, which)
    }

    /// The second stage of [`Pipeline::observe`]: every realization aligned, its modes read and
    /// made an observation, in test order; `None` where no similarity reaches the reference.
    fn align_all(
        &self,
        realizations: &[Realization],
        reduced: &[Reduced],
        aligner: &Aligner,
        which: Side,
        progress: &dyn Progress,
    ) -> Result<Vec<Option<(Observation, f64)>>> {
        progress.start(
            &format!("{} tests: alignment and modes", which),
            reduced.len(),
        );
        let out = realizations
            .par_iter()
            .enumerate()
            .map(|(k, realization)| {
                // A realization no similarity brings to the reference's coordinates (it lacks
                // a state the reference has) is set aside: its matrices cannot be compared,
                // while its Markov parameters still enter the gains and the misfit.
                let aligned = match aligner.align(realization) {
                    Ok(a) => a,
                    Err(fdi_align::AlignError::Singular { .. }) => {
                        progress.advance();
                        return Ok(None);
                    }
                    Err(e) => return Err(record_error(which, &reduced[k], e)),
                };
                let modes = aligned
                    .realization
                    .modes()
                    .map_err(|e| record_error(which, &reduced[k], e))?;
                let observation = Observation::from_realization(
                    &aligned.realization,
                    &modes,
                    aligner.reference_modes(),
                    &self.config.matching,
                    aligned.output_norm,
                );
                progress.advance();
                Ok(Some((observation, aligned.condition)))
            })
            .collect::<Vec<_>>();
        progress.finish();
        in_order(out)
    }
}

/// The first stage of [`Pipeline::observe`]: the ERA realization of every test, in test order.
fn realize_all(
    era: &Era,
    reduced: &[Reduced],
    which: Side,
    progress: &dyn Progress,
) -> Result<Vec<Realization>> {
    progress.start(&format!("{} tests: ERA", which), reduced.len());
    let realizations = reduced
        .par_iter()
        .map(|r| {
            let realization = era
                .realize(&r.markov)
                .map_err(|e| record_error(which, r, e));
            progress.advance();
            realization
        })
        .collect::<Vec<_>>();
    progress.finish();
    in_order(realizations)
}

/// The error of one test, named by its label so that the user can find it.
fn record_error(which: Side, test: &Reduced, problem: impl Into<RecordProblem>) -> PipelineError {
    PipelineError::Record {
        side: which,
        name: test.label.clone(),
        problem: problem.into(),
    }
}

/// The aligned observations, without the realizations no similarity reached and those whose
/// alignment is outlying, with a warning naming each kind; an error if none could be aligned.
fn without_unaligned(
    out: Vec<Option<(Observation, f64)>>,
    reduced: &[Reduced],
    which: Side,
) -> Result<Observed> {
    // The labels of the aligned tests and of those no similarity reached, each in order.
    let (mut labels, mut unaligned) = (Vec::new(), Vec::new());
    for (o, r) in out.iter().zip(reduced) {
        match o {
            Some(_) => labels.push(r.label.as_str()),
            None => unaligned.push(r.label.as_str()),
        }
    }
    if unaligned.len() == out.len() {
        return Err(PipelineError::NoneAligned { side: which });
    }
    let mut warnings: Vec<String> = (!unaligned.is_empty())
        .then(|| {
            format!(
                "{} of {} {} realizations could not be aligned to the reference (a singular \
                 similarity transform) and were left out of the matrix statistics: {}",
                unaligned.len(),
                out.len(),
                which,
                crate::reduce::listed(&unaligned)
            )
        })
        .into_iter()
        .collect();
    let aligned: Vec<Indexed> = out
        .into_iter()
        .enumerate()
        .filter_map(|(k, o)| o.map(|o| (k, o)))
        .collect();
    let (kept, outlying) = set_aside_outlying(aligned, &labels, which);
    warnings.extend(outlying);
    let (indices, observed) = kept.into_iter().unzip();
    Ok(Observed {
        observed,
        indices,
        warnings,
    })
}

/// An aligned observation and its condition, with the index of its realization.
type Indexed = (usize, (Observation, f64));

/// Sets aside the realizations whose alignment condition exceeds [`OUTLYING_CONDITION`] times
/// the median of the set, with a warning naming them.
fn set_aside_outlying(
    aligned: Vec<Indexed>,
    labels: &[&str],
    which: Side,
) -> (Vec<Indexed>, Option<String>) {
    let conditions: Vec<f64> = aligned.iter().map(|(_, (_, c))| *c).collect();
    let outlying = outlying(&conditions);
    if outlying.is_empty() {
        return (aligned, None);
    }
    let names: Vec<&str> = outlying.iter().map(|&k| labels[k]).collect();
    let worst = outlying.iter().map(|&k| conditions[k]).fold(0.0, f64::max);
    let warning = format!(
        "{} of {} {} realizations were left out of the statistics: their alignment is \
         conditioned more than {OUTLYING_CONDITION} times worse than the set's median \
         ({:.1e}; up to {worst:.1e}), so their aligned matrices mostly measure the \
         transform's error: {}",
        outlying.len(),
        aligned.len(),
        which,
        crate::gains::median(&conditions),
        crate::reduce::listed(&names)
    );
    let kept = aligned
        .into_iter()
        .enumerate()
        .filter(|(k, _)| !outlying.contains(k))
        .map(|(_, o)| o)
        .collect();
    (kept, Some(warning))
}

/// The realizations (0-based) whose condition exceeds [`OUTLYING_CONDITION`] times the median.
fn outlying(conditions: &[f64]) -> Vec<usize> {
    let limit = OUTLYING_CONDITION * crate::gains::median(conditions);
    (0..conditions.len())
        .filter(|&k| conditions[k] > limit)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_conditions_far_above_the_median_are_outlying() {
        let conditions = [100.0, 250.0, 90.0, 2900.0, 3100.0, 180.0, 150.0];
        // The median is 180, the limit 5400: the largest, 3100, stays.
        assert!(outlying(&conditions).is_empty());
        let conditions = [100.0, 250.0, 90.0, 5500.0, 2.6e5, 180.0, 150.0];
        assert_eq!(outlying(&conditions), vec![3, 4]);
        // Exactly at the limit is kept.
        assert!(outlying(&[1.0, 1.0, 30.0]).is_empty());
        assert_eq!(outlying(&[1.0, 1.0, 30.000001]), vec![2]);
    }

    #[test]
    fn a_change_of_the_whole_set_sets_nothing_aside() {
        // A fault raises every realization's condition together: the rule is scale-free.
        let conditions = [120.0, 80.0, 9000.0, 200.0, 150.0];
        for scale in [1e-3, 1.0, 37.0, 1e6] {
            let scaled: Vec<f64> = conditions.iter().map(|c| c * scale).collect();
            assert_eq!(outlying(&scaled), vec![2], "scale {scale}");
        }
        // Two realizations: the median lies between them, so neither is ever 30 x above it.
        assert!(outlying(&[1.0, 1e12]).is_empty());
    }
}
