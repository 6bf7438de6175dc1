//! The stages run over the tests: realizations, alignment, statistics and the diagnosis.

use faer::Mat;
use fdi_align::Aligner;
use fdi_era::{HankelSize, MarkovParameters, Mode, OrderSelection};
use fdi_expert::Evidence;
use fdi_outlier::Observation;
use rayon::prelude::*;

use crate::error::{PipelineError, Result};
use crate::evidence::{GainBaseline, input_psd, mode_excitation, spectrum_lags};
use crate::reduce::{Reduced, Which, deficient_warning, dropped_channel_warnings, in_order};
use crate::{
    BASELINE_FORMAT_VERSION, Baseline, Pipeline, PipelineConfig, Progress, RecordSource,
    ReferenceChoice, Report, SequentialFaer,
};

/// Alignments above this condition number are reported.
const CONDITION_WARNING: f64 = 1e8;

impl Pipeline {
    /// The settings.
    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    /// Realizes every test at the given order, then aligns it and reads its modes (two stages).
    fn observe(
        &self,
        reduced: &[Reduced],
        order: usize,
        hankel: HankelSize,
        aligner: &Aligner,
        which: Which,
        progress: &dyn Progress,
    ) -> Result<Vec<(Observation, f64)>> {
        let era = hankel.era(OrderSelection::Fixed(order)).check()?;
        let fail = |k: usize, e: &dyn std::fmt::Display| PipelineError::Record {
            which: which.name(),
            name: reduced[k].label.clone(),
            message: e.to_string(),
        };
        progress.start(&format!("{} tests: ERA", which.name()), reduced.len());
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
            &format!("{} tests: alignment and modes", which.name()),
            reduced.len(),
        );
        let out = realizations
            .par_iter()
            .enumerate()
            .map(|(k, realization)| {
                let aligned = aligner.align(realization).map_err(|e| fail(k, &e))?;
                let modes = aligned.realization.modes().map_err(|e| fail(k, &e))?;
                let observation = Observation::from_realization(
                    &aligned.realization,
                    &modes,
                    aligner.reference_modes(),
                    &self.config.matching,
                    aligned.output_norm,
                );
                progress.advance();
                Ok((observation, aligned.condition))
            })
            .collect::<Vec<_>>();
        progress.finish();
        in_order(out)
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
        let reduced = self.reduce(healthy, Which::Healthy, &sizes, lags, progress)?;
        if reduced.len() < 3 {
            return Err(PipelineError::Mismatch(format!(
                "{} healthy realizations; at least 3 are needed for statistics (more tests, \
                 --segments or --augment)",
                reduced.len()
            )));
        }
        let first = &reduced[0].markov;
        let (inputs, outputs, dt) = (first.n_inputs(), first.n_outputs(), first.dt());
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
        let selection = self.config.reference_order(sizes.observer_order, outputs);
        let reference = sizes
            .hankel
            .era(selection)
            .check()?
            .realize(&reference_markov)?;
        let order = reference.order();
        let mut warnings: Vec<String> = Vec::new();
        if let OrderSelection::LargestGap {
            max: Some(limit), ..
        } = selection
            && order + 2 > limit
            && let Some(p) = sizes.observer_order
        {
            warnings.push(format!(
                "the model order {order} is at the limit {limit} that observer order {p} allows \
                 ({p} x {outputs} outputs - 1): the structure may have more modes; give a larger \
                 --observer-order or the --order"
            ));
        }
        warnings.extend(deficient_warning(&reduced, Which::Healthy));
        let order_rule = match selection {
            OrderSelection::Fixed(_) => "as configured".to_string(),
            _ => "automatic: even order at the largest drop of the reference's Hankel singular values".to_string(),
        };
        let aligner = Aligner::new(&reference, self.config.alignment)?;
        let observed = self.observe(
            &reduced,
            order,
            sizes.hankel,
            &aligner,
            Which::Healthy,
            progress,
        )?;
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        progress.start("healthy statistics", 1);
        let statistics = fdi_outlier::Baseline::fit(&observations, &self.config.statistics);
        progress.advance();
        progress.finish();
        let statistics = statistics?;
        let markovs: Vec<&MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
        let gains = GainBaseline::fit(&markovs)?;
        let slots = self.config.matching.slots(aligner.reference_modes());
        let reference_frequencies_hz: Vec<f64> = slots
            .iter()
            .map(|&i| aligner.reference_modes()[i].frequency_hz)
            .collect();
        let input_autocorrelation = mean_autocorrelation(&reduced);
        let input_psd = reference_frequencies_hz
            .iter()
            .map(|f| input_psd(&input_autocorrelation, dt, *f))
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
        baseline.validate()?;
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
        baseline.validate()?;
        if current.is_empty() {
            return Err(PipelineError::Mismatch("no current tests".into()));
        }
        let lags = baseline.input_autocorrelation.nrows() - 1;
        let reduced = self.reduce(current, Which::Current, &baseline.sizes, lags, progress)?;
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
        if !crate::same_interval(first.dt(), baseline.dt) {
            return Err(PipelineError::Mismatch(format!(
                "the current tests have sample interval {} s, the baseline {} s",
                first.dt(),
                baseline.dt
            )));
        }
        let aligner = Aligner::new(&baseline.reference, self.config.alignment)?;
        let observed = self.observe(
            &reduced,
            baseline.order,
            baseline.sizes.hankel,
            &aligner,
            Which::Current,
            progress,
        )?;
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        let markovs: Vec<&MarkovParameters> = reduced.iter().map(|r| &r.markov).collect();
        let gains = baseline.gains.compare(&markovs);
        let now = mean_autocorrelation(&reduced);
        let current_psd: Vec<Vec<f64>> = baseline
            .reference_frequencies_hz
            .iter()
            .map(|f| input_psd(&now, baseline.dt, *f))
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
        warnings.extend(dropped_channel_warnings(&reduced));
        warnings.extend(deficient_warning(&reduced, Which::Current));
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
            rules: self.config.rules,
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
