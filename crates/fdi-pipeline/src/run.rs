//! The stages run over the tests after their realizations and alignment (`observe`): the
//! reference, the statistics, the baseline and the diagnosis.

use faer::Mat;
use fdi_align::Aligner;
use fdi_era::{MarkovParameters, Mode, OrderSelection};
use fdi_expert::Evidence;
use fdi_outlier::Observation;

use crate::error::{PipelineError, Result};
use crate::evidence::{input_psd, mode_excitation, spectrum_lags};
use crate::gains::{Band, GainBaseline, GainComparison};
use crate::noise::OrderRule;
use crate::observe::Observed;
use crate::reduce::{Reduced, Side, deficient_warning, dropped_channel_warnings, glitch_warnings};
use crate::sizes::Sizes;
use crate::zeros::{Zero, ZeroBaseline};
use crate::{
    BASELINE_FORMAT_VERSION, Baseline, Pipeline, PipelineConfig, Progress, RecordSource,
    ReferenceChoice, Report, SequentialFaer,
};

/// The reference realization and how it was reached (see [`Pipeline::reference`]).
struct Reference {
    realization: fdi_era::Realization,
    rule: OrderRule,
    warnings: Vec<String>,
    stabilisation: fdi_era::StabilisationDiagram,
}

/// Alignments above this condition number are reported.
const CONDITION_WARNING: f64 = 1e8;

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

    /// The reference realization of `markov` (the averaged or chosen healthy Markov parameters),
    /// how its order was chosen, a warning when the order reached the observer's limit, and the
    /// stabilisation diagram around that order.
    fn reference(
        &self,
        sizes: &Sizes,
        reduced: &[Reduced],
        markov: &MarkovParameters,
    ) -> Result<Reference> {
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
        let era = sizes.hankel.era(selection).check()?;
        let hankel = era.decompose(markov)?;
        let reference = hankel.realize(era.order(&hankel)?)?;
        let order = reference.order();
        let stabilisation = self.stabilisation.diagram(&hankel, order);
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
        Ok(Reference {
            realization: reference,
            rule,
            warnings,
            stabilisation,
        })
    }

    /// The healthy Markov parameters the reference is realized from: the average of all tests,
    /// or the one test the settings choose.
    fn reference_markov(&self, reduced: &[Reduced]) -> Result<MarkovParameters> {
        Ok(match self.config.reference {
            ReferenceChoice::Averaged => {
                let all: Vec<MarkovParameters> = reduced.iter().map(|r| r.markov.clone()).collect();
                MarkovParameters::average(&all)?
            }
            ReferenceChoice::Test(k) => reduced
                .get(k - 1)
                .ok_or(PipelineError::NoReferenceTest {
                    test: k,
                    tests: reduced.len(),
                })?
                .markov
                .clone(),
        })
    }

    /// The sizes chosen from the healthy tests and every healthy test reduced with them; at
    /// least 3 realizations, which the statistics need.
    fn reduce_healthy(
        &self,
        healthy: &dyn RecordSource,
        progress: &dyn Progress,
    ) -> Result<(Sizes, Vec<Reduced>)> {
        progress.start("healthy tests: observer order and Hankel size", 1);
        let sizes = self.choose_sizes(healthy);
        progress.advance();
        progress.finish();
        let sizes = sizes?;
        let lags = spectrum_lags(sizes.hankel.span());
        let reduced = self.reduce(healthy, Side::Healthy, &sizes, None, lags, progress)?;
        if reduced.len() < fdi_outlier::MIN_HEALTHY {
            return Err(PipelineError::TooFewRealizations {
                found: reduced.len(),
            });
        }
        Ok((sizes, reduced))
    }

    /// The per-slot statistics of the aligned healthy observations and the condition of each
    /// alignment; at least [`fdi_outlier::MIN_HEALTHY`] must have been aligned.
    fn healthy_statistics(
        &self,
        observed: Vec<(Observation, f64)>,
        progress: &dyn Progress,
    ) -> Result<(fdi_outlier::Baseline, Vec<f64>)> {
        if observed.len() < fdi_outlier::MIN_HEALTHY {
            return Err(PipelineError::TooFewAligned {
                found: observed.len(),
            });
        }
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        progress.start("healthy statistics", 1);
        let statistics = fdi_outlier::Baseline::fit(&observations, &self.config.statistics);
        progress.advance();
        progress.finish();
        Ok((statistics?, conditions))
    }

    /// Builds the baseline from the healthy tests.
    pub fn baseline(
        &self,
        healthy: &dyn RecordSource,
        progress: &dyn Progress,
    ) -> Result<Baseline> {
        let _seq = SequentialFaer::new();
        if healthy.is_empty() {
            return Err(PipelineError::NoTests {
                side: Side::Healthy,
            });
        }
        let (sizes, reduced) = self.reduce_healthy(healthy, progress)?;
        let first = &reduced[0].markov;
        // The Markov parameters are at the decimated interval; the baseline keeps the records'.
        let (inputs, outputs, step) = (first.n_inputs(), first.n_outputs(), first.dt());
        let dt = step / sizes.decimation as f64;
        let reference_markov = self.reference_markov(&reduced)?;
        let Reference {
            realization: reference,
            rule: order_rule,
            mut warnings,
            stabilisation,
        } = self.reference(&sizes, &reduced, &reference_markov)?;
        let order = reference.order();
        warnings.extend(deficient_warning(&reduced, Side::Healthy));
        let aligner = Aligner::new(&reference, self.alignment(sizes.hankel.stride))?;
        let observed = self.observe(
            &reduced,
            order,
            sizes.hankel,
            &aligner,
            Side::Healthy,
            progress,
        )?;
        warnings.extend(observed.warnings);
        let observations: Vec<Observation> =
            observed.observed.iter().map(|(o, _)| o.clone()).collect();
        let (statistics, conditions) = self.healthy_statistics(observed.observed, progress)?;
        let inputs_seen = self.healthy_inputs(&reduced, step, &aligner)?;
        progress.start(crate::calibration::STAGE, 1);
        let excitation = crate::calibration::Excitation {
            modes: self.slot_modes(&aligner),
            frequencies_hz: &inputs_seen.reference_frequencies_hz,
            step,
        };
        let calibration = self.calibration(
            &reduced,
            &observations,
            &observed.indices,
            &inputs_seen.gains.band,
            excitation,
        );
        progress.advance();
        progress.finish();
        if let Some(why) = &calibration.not_calibrated {
            warnings.push(format!(
                "the thresholds were not calibrated to the false-alarm rate asked for: {why}; \
                 the configured thresholds are kept"
            ));
        }
        let baseline = Baseline {
            format_version: BASELINE_FORMAT_VERSION,
            config: self.config.clone(),
            dt,
            inputs,
            outputs,
            order,
            order_rule,
            reference,
            reference_frequencies_hz: inputs_seen.reference_frequencies_hz,
            statistics,
            sizes,
            gains: inputs_seen.gains,
            zeros: ZeroBaseline::fit(&zeros_of_all(&reduced)),
            input_autocorrelation: inputs_seen.input_autocorrelation,
            input_psd: inputs_seen.input_psd,
            warnings,
            conditions,
            tests: reduced.len(),
            calibration,
            stabilisation: Some(stabilisation),
        };
        // What a stored baseline is checked for on reading holds for a new one too: this
        // catches a non-finite statistic before it is written anywhere.
        baseline.check()?;
        Ok(baseline)
    }

    /// The healthy gains and what the inputs gave each compared reference mode, from the
    /// Markov parameters at interval `step` (the decimated one).
    fn healthy_inputs(
        &self,
        reduced: &[Reduced],
        step: f64,
        aligner: &Aligner,
    ) -> Result<HealthyInputs> {
        let markovs: Vec<&MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
        let input_autocorrelation = mean_autocorrelation(reduced);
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
        Ok(HealthyInputs {
            gains,
            input_autocorrelation,
            reference_frequencies_hz,
            input_psd,
        })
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
            return Err(PipelineError::NoTests {
                side: Side::Current,
            });
        }
        let reduced = self.reduce_current(baseline, current, progress)?;
        let aligner = Aligner::new(
            &baseline.reference,
            self.alignment(baseline.sizes.hankel.stride),
        )?;
        let Observed {
            observed,
            warnings: unaligned,
            ..
        } = self.observe(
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
        let offsets = baseline.zeros.compare(&zeros_of_all(&reduced));
        let excitation = self.current_excitation(baseline, &reduced, &aligner, &gains);
        progress.start("current statistics", 1);
        let comparison = baseline
            .statistics
            .compare_with_excitation(&observations, &excitation);
        progress.advance();
        progress.finish();
        let comparison = comparison?;
        let mut warnings = baseline.warnings.clone();
        warnings.extend(unaligned);
        warnings.extend(current_warnings(&reduced, current, &conditions));
        let evidence = capped_evidence(baseline.inputs, &gains, offsets, comparison.notes.clone());
        let (thresholds, false_alarm) = self.thresholds_in_use(baseline, reduced.len());
        let diagnosis =
            self.config
                .rules
                .diagnose(&comparison.coefficients, &evidence, &thresholds)?;
        warnings.extend(false_alarm.warning(baseline.tests));
        let report = Report {
            diagnosis,
            false_alarm,
            config: PipelineConfig {
                thresholds,
                ..self.config.clone()
            },
            healthy: baseline.statistics.healthy.clone(),
            current_frequencies: frequencies_by_mode(
                baseline.reference_frequencies_hz.len(),
                &observations,
            ),
            healthy_frequencies: baseline.statistics.healthy_frequencies.clone(),
            reference_frequencies_hz: baseline.reference_frequencies_hz.clone(),
            comparison,
            conditions,
            evidence,
            gains,
            warnings,
            order: baseline.order,
            hankel_singular_values: baseline.reference.hankel_singular_values.clone(),
            stabilisation: baseline.stabilisation.clone(),
        };
        match report.first_non_finite() {
            Some(field) => Err(PipelineError::NonFinite { field }),
            None => Ok(report),
        }
    }

    /// The thresholds a diagnosis of `current` realizations applies (the baseline's calibrated
    /// ones unless others are configured) and the false-alarm rate they imply.
    fn thresholds_in_use(
        &self,
        baseline: &Baseline,
        current: usize,
    ) -> (fdi_expert::Thresholds, crate::FalseAlarm) {
        let rules = self.config.rules;
        let (thresholds, source) = baseline
            .calibration
            .thresholds_for(&self.config.thresholds, rules);
        let false_alarm = baseline.calibration.false_alarm(
            rules,
            &thresholds,
            source,
            current,
            self.config.calibration.level(),
        );
        (thresholds, false_alarm)
    }

    /// The current tests reduced with the baseline's sizes, each checked against the
    /// baseline's channels and sample interval.
    fn reduce_current(
        &self,
        baseline: &Baseline,
        current: &dyn RecordSource,
        progress: &dyn Progress,
    ) -> Result<Vec<Reduced>> {
        let lags = baseline.input_autocorrelation.nrows() - 1;
        let expected = crate::reduce::Shape {
            inputs: baseline.inputs,
            outputs: baseline.outputs,
            dt: baseline.dt,
        };
        self.reduce(
            current,
            Side::Current,
            &baseline.sizes,
            Some(expected),
            lags,
            progress,
        )
    }

    /// The fraction of each compared reference mode's healthy excitation that the current
    /// tests' inputs and gains still give it.
    fn current_excitation(
        &self,
        baseline: &Baseline,
        reduced: &[Reduced],
        aligner: &Aligner,
        gains: &GainComparison,
    ) -> Vec<Option<f64>> {
        let now = mean_autocorrelation(reduced);
        let current_psd: Vec<Vec<f64>> = baseline
            .reference_frequencies_hz
            .iter()
            .map(|f| input_psd(&now, baseline.reference.dt, *f))
            .collect();
        mode_excitation(
            &self.slot_modes(aligner),
            &baseline.input_psd,
            &current_psd,
            gains,
        )
    }

    /// The reference modes compared (the frequency slots), in slot order.
    fn slot_modes<'a>(&self, aligner: &'a Aligner) -> Vec<&'a Mode> {
        self.config
            .matching
            .slots(aligner.reference_modes())
            .into_iter()
            .map(|i| &aligner.reference_modes()[i])
            .collect()
    }
}

/// What the healthy tests' inputs and gains give a baseline.
struct HealthyInputs {
    gains: GainBaseline,
    input_autocorrelation: Mat<f64>,
    reference_frequencies_hz: Vec<f64>,
    input_psd: Vec<Vec<f64>>,
}

/// A warning when some current alignments are ill-conditioned: their discordances then say
/// more about the transform than about the structure.
fn ill_conditioned_warning(conditions: &[f64]) -> Option<String> {
    let ill = conditions
        .iter()
        .filter(|c| **c > CONDITION_WARNING)
        .count();
    if ill == 0 {
        return None;
    }
    let worst = conditions.iter().fold(0.0f64, |a, b| a.max(*b));
    Some(format!(
        "{ill} of {} current alignments are ill-conditioned (condition up to {worst:.1e}): \
         their realizations do not resemble the reference",
        conditions.len()
    ))
}

/// The coordinate-free evidence for the rules, capped like the discordances: beyond 1e100 a
/// gain only says "orders of magnitude".
pub(crate) fn capped_evidence(
    inputs: usize,
    gains: &GainComparison,
    offsets: Vec<f64>,
    notes: Vec<String>,
) -> Evidence {
    let cap = |v: Vec<f64>| -> Vec<f64> {
        v.into_iter()
            .map(|x| x.clamp(-fdi_outlier::DISCORDANCE_CAP, fdi_outlier::DISCORDANCE_CAP))
            .collect()
    };
    Evidence {
        inputs,
        output_gains: cap(gains.output_gains.clone()),
        input_gains: cap(gains.input_gains.clone()),
        output_deviations: cap(gains.output_deviations.clone()),
        input_deviations: cap(gains.input_deviations.clone()),
        output_offsets: cap(offsets),
        misfit_chg: Some(gains.misfit_chg.min(fdi_outlier::DISCORDANCE_CAP)),
        notes,
    }
}

/// The output zeros of every reduced test, in order.
pub(crate) fn zeros_of_all(reduced: &[Reduced]) -> Vec<&[Zero]> {
    reduced.iter().map(|r| r.zeros.as_slice()).collect()
}

/// The frequency of each of the `modes` compared modes in every observation:
/// `[mode][observation]`, as the report plots them.
fn frequencies_by_mode(modes: usize, observations: &[Observation]) -> Vec<Vec<Option<f64>>> {
    (0..modes)
        .map(|i| observations.iter().map(|o| o.frequencies[i]).collect())
        .collect()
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

/// What the current tests themselves warn of: glitches, dropped channels, rank-deficient
/// regressions and ill-conditioned alignments.
fn current_warnings(
    reduced: &[Reduced],
    current: &dyn RecordSource,
    conditions: &[f64],
) -> Vec<String> {
    let mut warnings = glitch_warnings(reduced, current);
    warnings.extend(dropped_channel_warnings(reduced));
    warnings.extend(deficient_warning(reduced, Side::Current));
    warnings.extend(ill_conditioned_warning(conditions));
    warnings
}

#[cfg(test)]
#[path = "run_tests.rs"]
mod tests;
