//! The stages run over the tests: realizations, alignment, statistics and the diagnosis.

use faer::Mat;
use fdi_align::Aligner;
use fdi_era::{HankelSize, MarkovParameters, Mode, OrderSelection};
use fdi_expert::Evidence;
use fdi_outlier::Observation;
use rayon::prelude::*;

use crate::error::{PipelineError, Result};
use crate::evidence::{input_psd, mode_excitation, spectrum_lags};
use crate::gains::{Band, GainBaseline};
use crate::noise::OrderRule;
use crate::reduce::{Reduced, Side, deficient_warning, dropped_channel_warnings, in_order};
use crate::sizes::Sizes;
use crate::{
    BASELINE_FORMAT_VERSION, Baseline, Pipeline, PipelineConfig, Progress, RecordSource,
    ReferenceChoice, Report, SequentialFaer,
};

/// Alignments above this condition number are reported.
const CONDITION_WARNING: f64 = 1e8;

/// A realization whose alignment condition exceeds this multiple of the median of its set is
/// set aside. The transform's errors enter its aligned matrices through the condition, and
/// their discordances through its square: at 30 times its peers' condition one realization can
/// carry a thousand times their discordance from the alignment alone, enough to move a set's
/// mean past any threshold. Among healthy realizations the ratio stays within about 25 (the
/// Table 4 truss, seeds 1-8), while the outliers reach 50 to 500. The median of the realization's
/// own set is the measure, so that a fault, which moves the whole set, sets nothing aside.
pub const OUTLYING_CONDITION: f64 = 30.0;

/// The aligned observations with each similarity transform's condition number, and the
/// warnings naming the realizations that could not be aligned or were set aside.
type Observed = (Vec<(Observation, f64)>, Vec<String>);
impl Pipeline {
    /// The settings.
    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    /// The alignment settings, the blocks of Q as far apart as the Hankel matrix's unless set.
    fn alignment(&self, hankel_stride: usize) -> fdi_align::AlignParams {
        let mut params = self.config.alignment;
        params.stride = Some(params.stride.unwrap_or(hankel_stride));
        params
    }

    /// Realizes every test at the given order, then aligns it and reads its modes (two stages);
    /// the realizations that cannot be aligned are left out, with a warning.
    fn observe(
        &self,
        reduced: &[Reduced],
        order: usize,
        hankel: HankelSize,
        aligner: &Aligner,
        which: Side,
        progress: &dyn Progress,
    ) -> Result<Observed> {
        let era = hankel.era(OrderSelection::Fixed(order)).check()?;
        let fail = |k: usize, e: &dyn std::fmt::Display| PipelineError::Record {
            side: which,
            name: reduced[k].label.clone(),
            message: e.to_string(),
        };
        progress.start(&format!("{} tests: ERA", which), reduced.len());
        let realizations = reduced
            .par_iter()
            .enumerate()
            .map(|(k, r)| {
                let realization = era.realize(&r.markov).map_err(|e| fail(k, &e));
                progress.advance();
                realization
            })
            .collect::<Vec<_>>();
        progress.finish();
        let realizations = in_order(realizations)?;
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
                    Err(e) => return Err(fail(k, &e)),
                };
                let modes = aligned.realization.modes().map_err(|e| fail(k, &e))?;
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
        let out = in_order(out)?;
        let unaligned: Vec<&str> = out
            .iter()
            .zip(reduced)
            .filter(|(o, _)| o.is_none())
            .map(|(_, r)| r.label.as_str())
            .collect();
        if unaligned.len() == out.len() {
            return Err(PipelineError::Mismatch(format!(
                "no {} realization can be brought into the reference's coordinates (every \
                 similarity transform is singular)",
                which
            )));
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
        let labels: Vec<&str> = out
            .iter()
            .zip(reduced)
            .filter(|(o, _)| o.is_some())
            .map(|(_, r)| r.label.as_str())
            .collect();
        let aligned: Vec<(Observation, f64)> = out.into_iter().flatten().collect();
        let (kept, outlying) = set_aside_outlying(aligned, &labels, which);
        warnings.extend(outlying);
        Ok((kept, warnings))
    }

    /// The reference realization of `markov` (the averaged or chosen healthy Markov parameters),
    /// how its order was chosen, and a warning when the order reached the observer's limit.
    fn reference(
        &self,
        sizes: &Sizes,
        reduced: &[Reduced],
        markov: &MarkovParameters,
    ) -> Result<(fdi_era::Realization, OrderRule, Vec<String>)> {
        let outputs = markov.n_outputs();
        let (selection, rule) = match self.config.reference_order(sizes.observer_order, outputs) {
            OrderSelection::LargestGap { max, .. } => {
                let limit = sizes.order_limit(max, outputs, markov.n_inputs());
                let markovs: Vec<&MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
                let order = crate::noise::noise_order(&markovs, markov, sizes.hankel, limit, 1.0)?;
                (OrderSelection::Fixed(order), OrderRule::NoiseMargin)
            }
            other => (other, OrderRule::Configured),
        };
        let reference = sizes.hankel.era(selection).check()?.realize(markov)?;
        let order = reference.order();
        let mut warnings = Vec::new();
        let limit = sizes
            .observer_order
            .map(|p| fdi_era::okid_order_limit(p, outputs));
        if self.config.identification.order.is_none()
            && let Some(limit) = limit
            && order + 2 > limit
            && let Some(p) = sizes.observer_order
        {
            warnings.push(format!(
                "the model order {order} is at the limit {limit} that observer order {p} allows \
                 ({p} x {outputs} outputs - 1): the structure may have more modes; give a larger \
                 --observer-order or the --order"
            ));
        }
        Ok((reference, rule, warnings))
    }

    /// Builds the baseline from the healthy tests.
    pub fn baseline(
        &self,
        healthy: &dyn RecordSource,
        progress: &dyn Progress,
    ) -> Result<Baseline> {
        let _seq = SequentialFaer::new();
        if healthy.is_empty() {
            return Err(PipelineError::Mismatch("no healthy tests".into()));
        }
        progress.start("healthy tests: observer order and Hankel size", 1);
        let sizes = self.choose_sizes(healthy);
        progress.advance();
        progress.finish();
        let sizes = sizes?;
        let lags = spectrum_lags(sizes.hankel.span());
        let reduced = self.reduce(healthy, Side::Healthy, &sizes, lags, progress)?;
        if reduced.len() < 3 {
            return Err(PipelineError::Mismatch(format!(
                "{} healthy realizations; at least 3 are needed for statistics (more tests, \
                 --segments or --augment)",
                reduced.len()
            )));
        }
        let first = &reduced[0].markov;
        // The Markov parameters are at the decimated interval; the baseline keeps the records'.
        let (inputs, outputs, step) = (first.n_inputs(), first.n_outputs(), first.dt());
        let dt = step / sizes.decimation as f64;
        let reference_markov = match self.config.reference {
            ReferenceChoice::Averaged => {
                let all: Vec<MarkovParameters> = reduced.iter().map(|r| r.markov.clone()).collect();
                MarkovParameters::average(&all)?
            }
            ReferenceChoice::Test(k) => reduced
                .get(k - 1)
                .ok_or_else(|| {
                    PipelineError::Config(format!(
                        "reference test {k} does not exist ({} healthy tests)",
                        reduced.len()
                    ))
                })?
                .markov
                .clone(),
        };
        let (reference, order_rule, mut warnings) =
            self.reference(&sizes, &reduced, &reference_markov)?;
        let order = reference.order();
        warnings.extend(deficient_warning(&reduced, Side::Healthy));
        let aligner = Aligner::new(&reference, self.alignment(sizes.hankel.stride))?;
        let (observed, unaligned) = self.observe(
            &reduced,
            order,
            sizes.hankel,
            &aligner,
            Side::Healthy,
            progress,
        )?;
        warnings.extend(unaligned);
        if observed.len() < 3 {
            return Err(PipelineError::Mismatch(format!(
                "only {} healthy realizations could be aligned to the reference; at least 3 are \
                 needed for statistics",
                observed.len()
            )));
        }
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        progress.start("healthy statistics", 1);
        let statistics = fdi_outlier::Baseline::fit(&observations, &self.config.statistics);
        progress.advance();
        progress.finish();
        let statistics = statistics?;
        let markovs: Vec<&MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
        let input_autocorrelation = mean_autocorrelation(&reduced);
        let band = Band::from_autocorrelation(&input_autocorrelation, step);
        let gains = GainBaseline::fit(&markovs, band)?;
        let slots = self.config.matching.slots(aligner.reference_modes());
        let reference_frequencies_hz: Vec<f64> = slots
            .iter()
            .map(|&i| aligner.reference_modes()[i].frequency_hz)
            .collect();
        let input_psd = reference_frequencies_hz
            .iter()
            .map(|f| input_psd(&input_autocorrelation, step, *f))
            .collect();
        let baseline = Baseline {
            format_version: BASELINE_FORMAT_VERSION,
            config: self.config.clone(),
            dt,
            inputs,
            outputs,
            order,
            order_rule,
            reference,
            reference_frequencies_hz,
            statistics,
            sizes,
            gains,
            input_autocorrelation,
            input_psd,
            warnings,
            conditions,
            tests: reduced.len(),
        };
        // What a stored baseline is checked for on reading holds for a new one too: this
        // catches a non-finite statistic before it is written anywhere.
        baseline.check()?;
        Ok(baseline)
    }

    /// Diagnoses the current tests against a baseline; they are identified with the
    /// baseline's observer order and Hankel size.
    pub fn diagnose(
        &self,
        baseline: &Baseline,
        current: &dyn RecordSource,
        progress: &dyn Progress,
    ) -> Result<Report> {
        let _seq = SequentialFaer::new();
        baseline.check()?;
        if current.is_empty() {
            return Err(PipelineError::Mismatch("no current tests".into()));
        }
        let lags = baseline.input_autocorrelation.nrows() - 1;
        let reduced = self.reduce(current, Side::Current, &baseline.sizes, lags, progress)?;
        let first = &reduced[0].markov;
        if first.n_inputs() != baseline.inputs || first.n_outputs() != baseline.outputs {
            return Err(PipelineError::Mismatch(format!(
                "the current tests have {} inputs and {} outputs, the baseline {} and {}",
                first.n_inputs(),
                first.n_outputs(),
                baseline.inputs,
                baseline.outputs
            )));
        }
        let decimation = baseline.sizes.decimation as f64;
        if !crate::same_interval(first.dt() / decimation, baseline.dt) {
            return Err(PipelineError::Mismatch(format!(
                "the current tests have sample interval {} s, the baseline {} s",
                first.dt() / decimation,
                baseline.dt
            )));
        }
        let aligner = Aligner::new(
            &baseline.reference,
            self.alignment(baseline.sizes.hankel.stride),
        )?;
        let (observed, unaligned) = self.observe(
            &reduced,
            baseline.order,
            baseline.sizes.hankel,
            &aligner,
            Side::Current,
            progress,
        )?;
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        let markovs: Vec<&MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
        let gains = baseline.gains.compare(&markovs);
        let now = mean_autocorrelation(&reduced);
        let current_psd: Vec<Vec<f64>> = baseline
            .reference_frequencies_hz
            .iter()
            .map(|f| input_psd(&now, baseline.reference.dt, *f))
            .collect();
        let slot_modes: Vec<&Mode> = self
            .config
            .matching
            .slots(aligner.reference_modes())
            .into_iter()
            .map(|i| &aligner.reference_modes()[i])
            .collect();
        let excitation = mode_excitation(&slot_modes, &baseline.input_psd, &current_psd, &gains);
        progress.start("current statistics", 1);
        let comparison = baseline
            .statistics
            .compare_with_excitation(&observations, &excitation);
        progress.advance();
        progress.finish();
        let comparison = comparison?;
        let mut warnings = baseline.warnings.clone();
        warnings.extend(unaligned);
        warnings.extend(dropped_channel_warnings(&reduced));
        warnings.extend(deficient_warning(&reduced, Side::Current));
        let ill = conditions
            .iter()
            .filter(|c| **c > CONDITION_WARNING)
            .count();
        if ill > 0 {
            let worst = conditions.iter().fold(0.0f64, |a, b| a.max(*b));
            warnings.push(format!(
                "{ill} of {} current alignments are ill-conditioned (condition up to {worst:.1e}): \
                 their realizations do not resemble the reference",
                conditions.len()
            ));
        }
        // Capped like the discordances: beyond 1e100 a gain only says "orders of magnitude".
        let cap = |v: Vec<f64>| -> Vec<f64> {
            v.into_iter()
                .map(|x| x.clamp(-fdi_outlier::DISCORDANCE_CAP, fdi_outlier::DISCORDANCE_CAP))
                .collect()
        };
        let evidence = Evidence {
            inputs: baseline.inputs,
            output_gains: cap(gains.output_gains.clone()),
            input_gains: cap(gains.input_gains.clone()),
            output_deviations: cap(gains.output_deviations.clone()),
            input_deviations: cap(gains.input_deviations.clone()),
            misfit_chg: Some(gains.misfit_chg.min(fdi_outlier::DISCORDANCE_CAP)),
            notes: comparison.notes.clone(),
        };
        let diagnosis = self.config.rules.diagnose(
            &comparison.coefficients,
            &evidence,
            &self.config.thresholds,
        )?;
        let frequencies = |obs: &[Observation]| -> Vec<Vec<Option<f64>>> {
            (0..baseline.reference_frequencies_hz.len())
                .map(|i| obs.iter().map(|o| o.frequencies[i]).collect())
                .collect()
        };
        let report = Report {
            diagnosis,
            config: self.config.clone(),
            healthy: baseline.statistics.healthy.clone(),
            current_frequencies: frequencies(&observations),
            healthy_frequencies: baseline.statistics.healthy_frequencies.clone(),
            reference_frequencies_hz: baseline.reference_frequencies_hz.clone(),
            comparison,
            conditions,
            evidence,
            gains,
            warnings,
            order: baseline.order,
            hankel_singular_values: baseline.reference.hankel_singular_values.clone(),
        };
        match report.first_non_finite() {
            Some(field) => Err(PipelineError::NonFinite(field)),
            None => Ok(report),
        }
    }
}

/// The mean input autocorrelation over the tests.
fn mean_autocorrelation(reduced: &[Reduced]) -> Mat<f64> {
    let Some(first) = reduced.first() else {
        return Mat::zeros(1, 0);
    };
    let (rows, cols) = (
        first.input_autocorrelation.nrows(),
        first.input_autocorrelation.ncols(),
    );
    let n = reduced.len() as f64;
    Mat::from_fn(rows, cols, |i, j| {
        reduced
            .iter()
            .map(|r| r.input_autocorrelation[(i, j)])
            .sum::<f64>()
            / n
    })
}

/// Sets aside the realizations whose alignment condition exceeds [`OUTLYING_CONDITION`] times
/// the median of the set, with a warning naming them.
fn set_aside_outlying(
    aligned: Vec<(Observation, f64)>,
    labels: &[&str],
    which: Side,
) -> (Vec<(Observation, f64)>, Option<String>) {
    let conditions: Vec<f64> = aligned.iter().map(|(_, c)| *c).collect();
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
