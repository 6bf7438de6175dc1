//! The `fdi` pipeline: healthy and current test records in, a diagnosis out.
//!
//! This crate composes the stages of the method (section III of the paper):
//!
//! 1. **Markov parameters** of every test (OKID or impulse records, `fdi-era`);
//! 2. a **reference** realization from the averaged healthy Markov parameters (or one chosen
//!    healthy test), which also fixes the model order;
//! 3. an **ERA realization** of every test at that order, **aligned** to the reference
//!    (`fdi-align`), and its modes paired with the reference's;
//! 4. **discordances** of every realization against the healthy population and the six
//!    **coefficients** (`fdi-outlier`);
//! 5. the **diagnosis** of the expert system (`fdi-expert`).
//!
//! Tests are processed in parallel with rayon; faer is switched to sequential for the duration
//! of a call so that the two levels of parallelism do not compete for the cores. Every result is
//! collected in test order, so the output is bit-identical for any number of threads.
//!
//! The healthy side is computed once into a [`Baseline`], which serialises with serde: a
//! current data set can later be diagnosed against a stored baseline without the healthy
//! records. Records are read through a [`RecordSource`] one at a time and reduced to Markov
//! parameters at once, so no more than a few records are held in memory.
//!
//! # Example
//!
//! ```no_run
//! use fdi_pipeline::{PipelineConfig, Silent, SimulatedSource};
//! use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};
//!
//! let model = Model::from_file("fixtures/models/five-dof.toml")?;
//! let params = SimulationParams {
//!     dt: 0.02, samples: 2000, excitation: Excitation::WhiteNoise, noise_level: 0.05, seed: 1,
//! };
//! let healthy = Simulator::new(&model, &[], params.clone())?;
//! let faulty = Simulator::new(&model, &["sensor:1:gain=0.2".parse::<Fault>()?], params)?;
//!
//! let pipeline = PipelineConfig::default().check()?;
//! let baseline = pipeline.baseline(&SimulatedSource::new(&healthy, 0, 100), &Silent)?;
//! let report = pipeline.diagnose(&baseline, &SimulatedSource::new(&faulty, 100, 100), &Silent)?;
//! println!("{}", report.diagnosis); // sensor (sensor 1): damaged (gain 0.20)
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod config;
mod error;
pub mod files;
mod prepare;
pub mod study;

use fdi_align::Aligner;
use fdi_era::{MarkovParameters, Realization, Record};
use fdi_expert::{Diagnosis, Evidence};
use fdi_outlier::{Comparison, Discordances, Observation};
use fdi_structure::{Simulator, TestRecord};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use config::{
    IdentificationConfig, MarkovMethod, PipelineConfig, Preparation, ReferenceChoice,
};
pub use error::{PipelineError, Result};
pub use files::{Columns, CsvDirectory, read_test};

/// Version of the [`Baseline`] file format.
pub const BASELINE_FORMAT_VERSION: u32 = 1;

/// Where test records come from: loaded one at a time, by index.
pub trait RecordSource: Sync {
    /// Number of tests.
    fn len(&self) -> usize;
    /// True when there are no tests.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Test `index` (0-based); an error message names what went wrong (and the file).
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String>;
    /// How test `index` is named in messages.
    fn name(&self, index: usize) -> String {
        format!("test {}", index + 1)
    }
}

impl RecordSource for [TestRecord] {
    fn len(&self) -> usize {
        <[TestRecord]>::len(self)
    }
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
        self.get(index)
            .cloned()
            .ok_or_else(|| format!("no test {}", index + 1))
    }
}

impl RecordSource for Vec<TestRecord> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
        self.as_slice().load(index)
    }
}

/// Tests `first..first + count` of a simulator, generated when asked for.
#[derive(Debug, Clone, Copy)]
pub struct SimulatedSource<'a> {
    simulator: &'a Simulator,
    first: u64,
    count: usize,
}

impl<'a> SimulatedSource<'a> {
    /// Tests with random streams `first..first + count`.
    pub fn new(simulator: &'a Simulator, first: u64, count: usize) -> Self {
        Self {
            simulator,
            first,
            count,
        }
    }
}

impl RecordSource for SimulatedSource<'_> {
    fn len(&self) -> usize {
        self.count
    }
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
        Ok(self.simulator.simulate(self.first + index as u64))
    }
}

/// Progress notifications; the library itself prints nothing.
pub trait Progress: Sync {
    /// A stage with `total` steps begins.
    fn start(&self, _stage: &str, _total: usize) {}
    /// One step of the current stage is done (called from worker threads).
    fn advance(&self) {}
    /// The current stage is done.
    fn finish(&self) {}
}

/// No progress reporting.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

/// Validated settings: the entry point of the pipeline.
#[derive(Debug, Clone)]
pub struct Pipeline {
    pub(crate) config: PipelineConfig,
    pub(crate) okid: fdi_era::Okid,
}

/// Everything the healthy tests determine, reusable for any number of diagnoses.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Baseline {
    /// File format version ([`BASELINE_FORMAT_VERSION`]).
    pub format_version: u32,
    /// Settings that produced it.
    pub config: PipelineConfig,
    /// Sample interval of the healthy tests (s).
    pub dt: f64,
    /// Inputs.
    pub inputs: usize,
    /// Outputs.
    pub outputs: usize,
    /// Model order.
    pub order: usize,
    /// How the order was chosen.
    pub order_rule: String,
    /// The reference realization (ERA coordinates).
    pub reference: Realization,
    /// Damped frequencies of the reference's oscillatory modes (Hz).
    pub reference_frequencies_hz: Vec<f64>,
    /// Per-slot statistics and healthy discordances.
    pub statistics: fdi_outlier::Baseline,
    /// Mean norm of each output's row of the healthy Markov parameters.
    pub output_response: Vec<f64>,
    /// Mean norm of each input's column of the healthy Markov parameters.
    pub input_response: Vec<f64>,
    /// Condition number of each healthy alignment.
    pub conditions: Vec<f64>,
    /// Number of healthy realizations (tests times segments times copies).
    pub tests: usize,
}

/// The outcome of a diagnosis, with everything a report or plot needs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    /// The verdict.
    pub diagnosis: Diagnosis,
    /// Coefficients, per-row and per-mode details and the current discordances.
    pub comparison: Comparison,
    /// Healthy discordances (from the baseline).
    pub healthy: Discordances,
    /// Current frequencies per reference mode per test (Hz).
    pub current_frequencies: Vec<Vec<Option<f64>>>,
    /// Healthy frequencies per reference mode per test (Hz).
    pub healthy_frequencies: Vec<Vec<Option<f64>>>,
    /// Reference frequencies (Hz).
    pub reference_frequencies_hz: Vec<f64>,
    /// Condition number of each current alignment.
    pub conditions: Vec<f64>,
    /// What the expert system was told besides the coefficients.
    pub evidence: Evidence,
    /// Things the user should know (fallbacks taken, ill-conditioned alignments, ...).
    pub warnings: Vec<String>,
    /// Model order.
    pub order: usize,
    /// Reference Hankel singular values.
    pub hankel_singular_values: Vec<f64>,
}

/// Sets faer to sequential for the lifetime of the guard.
struct SequentialFaer(faer::Par);

impl SequentialFaer {
    fn new() -> Self {
        let previous = faer::get_global_parallelism();
        faer::set_global_parallelism(faer::Par::Seq);
        Self(previous)
    }
}

impl Drop for SequentialFaer {
    fn drop(&mut self) {
        faer::set_global_parallelism(self.0);
    }
}

/// Appended to a constant-channel error in healthy data, where no fallback applies.
const HEALTHY_CHANNELS: &str = "; a baseline needs every channel working";

/// Alignments above this condition number are reported.
const CONDITION_WARNING: f64 = 1e8;

/// One test (or segment, or noisy copy) reduced to what the rest of the pipeline needs.
struct Reduced {
    markov: MarkovParameters,
    samples: usize,
    /// Index of the source test it came from.
    test: usize,
    /// The test's name, with the segment or copy when there are several.
    label: String,
    /// Constant channels given zero response (current tests only).
    dropped: fdi_era::DroppedChannels,
}

impl Baseline {
    /// Checks that a baseline read from a file is consistent with itself, so that a truncated
    /// or hand-edited file gives an error here rather than nonsense later.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| {
            Err(PipelineError::Mismatch(format!(
                "inconsistent baseline: {m}"
            )))
        };
        if self.format_version != BASELINE_FORMAT_VERSION {
            return bad(format!(
                "format version {}, this program reads version {}",
                self.format_version, BASELINE_FORMAT_VERSION
            ));
        }
        let r = &self.reference;
        if (r.order(), r.n_inputs(), r.n_outputs()) != (self.order, self.inputs, self.outputs)
            || r.a.ncols() != self.order
            || r.d.nrows() != self.outputs
            || r.d.ncols() != self.inputs
        {
            return bad(
                "the reference realization does not match the stated order and channels".into(),
            );
        }
        if !(self.dt.is_finite() && self.dt > 0.0) || (r.dt - self.dt).abs() > 1e-9 * self.dt {
            return bad(format!("sample interval {}", self.dt));
        }
        if !(r.a.is_all_finite()
            && r.b.is_all_finite()
            && r.c.is_all_finite()
            && r.d.is_all_finite())
        {
            return bad("the reference realization holds non-finite values".into());
        }
        let modes = self.reference_frequencies_hz.len();
        let st = &self.statistics;
        if st.shape != (self.order, self.inputs, self.outputs, modes) {
            return bad(format!("statistics of shape {:?}", st.shape));
        }
        let slots = [self.order, self.inputs, self.outputs, modes];
        let variables = [self.order, self.order, self.order, 1];
        for g in 0..4 {
            if st.slots[g].len() != slots[g] {
                return bad(format!(
                    "{} slot models for {} slots",
                    st.slots[g].len(),
                    slots[g]
                ));
            }
            for m in st.slots[g].iter().flatten() {
                let p = m.kept.len();
                let ok = m.mean.len() == p
                    && m.factor.nrows() == p
                    && m.factor.ncols() == p
                    && m.kept.iter().all(|&j| j < variables[g])
                    && m.mean.iter().all(|v| v.is_finite())
                    && m.factor.is_all_finite()
                    && (0..p).all(|i| m.factor[(i, i)] > 0.0);
                if !ok {
                    return bad("a slot model is malformed".into());
                }
            }
        }
        let n = st.healthy.len();
        let groups = [&st.healthy.a, &st.healthy.b, &st.healthy.c];
        for (g, group) in groups.iter().enumerate() {
            if group.len() != slots[g]
                || group
                    .iter()
                    .any(|v| v.len() != n || v.iter().any(|x| !x.is_finite()))
            {
                return bad("healthy discordances of the wrong shape".into());
            }
        }
        if st.healthy.f.len() != modes
            || st.healthy.f.iter().any(|v| v.len() != n)
            || st.healthy_frequencies.len() != modes
            || st.healthy_frequencies.iter().any(|v| v.len() != n)
            || st.healthy_c_norms.len() != n
            || self.output_response.len() != self.outputs
            || self.input_response.len() != self.inputs
        {
            return bad("healthy summaries of the wrong length".into());
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&self.reference_frequencies_hz)
            && finite(&self.output_response)
            && finite(&self.input_response)
            && finite(&self.conditions)
            && finite(&st.healthy_c_norms)
            && finite(&self.reference.hankel_singular_values)
            && st
                .healthy_frequencies
                .iter()
                .flatten()
                .flatten()
                .all(|x| x.is_finite())
            && st
                .healthy
                .f
                .iter()
                .flatten()
                .flatten()
                .all(|x| x.is_finite()))
        {
            return bad("non-finite healthy summaries".into());
        }
        st.params.validate()?;
        Ok(())
    }
}

impl Pipeline {
    /// The settings.
    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    /// Markov parameters of every test of `source` (each cut into segments, and for the
    /// healthy set replaced by noisy copies when asked), in order.
    fn reduce(
        &self,
        source: &dyn RecordSource,
        which: &'static str,
        progress: &dyn Progress,
    ) -> Result<Vec<Reduced>> {
        progress.start(&format!("{which} tests: Markov parameters"), source.len());
        let count = self.config.markov_count();
        let prep = &self.config.preparation;
        let augment = if which == "healthy" { prep.augment } else { 0 };
        let out = (0..source.len())
            .into_par_iter()
            .map(|k| {
                let fail = |message: String| PipelineError::Record {
                    which,
                    name: source.name(k),
                    message,
                };
                let test = source.load(k).map_err(PipelineError::Data)?;
                let okid = self.config.identification.markov == MarkovMethod::Okid;
                if which == "healthy" && (augment > 0 || !okid) {
                    // Noisy copies would hide a stuck channel, and impulse records are not
                    // checked by OKID: check the test itself.
                    let raw = Record::new(test.dt, test.inputs.as_ref(), test.outputs.as_ref())
                        .map_err(|e| fail(e.to_string()))?;
                    let checked = if okid {
                        fdi_era::check_channels(&raw)
                    } else {
                        fdi_era::check_outputs(&raw)
                    };
                    checked.map_err(|e| fail(format!("{e}{HEALTHY_CHANNELS}")))?;
                }
                let pieces = prepare::expand(
                    &test,
                    k,
                    prep.segments,
                    augment,
                    prep.augment_noise,
                    prep.seed,
                )
                .map_err(fail)?;
                let several = pieces.len() > 1;
                let reduced = pieces
                    .iter()
                    .enumerate()
                    .map(|(i, piece)| {
                        let label = if several {
                            format!("{} (part {} of {})", source.name(k), i + 1, pieces.len())
                        } else {
                            source.name(k)
                        };
                        let fail = |message: String| PipelineError::Record {
                            which,
                            name: label.clone(),
                            message,
                        };
                        let record =
                            Record::new(piece.dt, piece.inputs.as_ref(), piece.outputs.as_ref())
                                .map_err(|e| fail(e.to_string()))?;
                        let (markov, dropped) = match self.config.identification.markov {
                            MarkovMethod::Okid if which == "current" => self
                                .okid
                                .estimate_dropping_constant(&record)
                                .map(|(e, d)| (e.markov, d)),
                            MarkovMethod::Okid => match self.okid.estimate(&record) {
                                Ok(e) => Ok((e.markov, Default::default())),
                                Err(
                                    e @ (fdi_era::EraError::SilentChannel { .. }
                                    | fdi_era::EraError::ConstantChannel { .. }),
                                ) => return Err(fail(format!("{e}{HEALTHY_CHANNELS}"))),
                                Err(e) => Err(e),
                            },
                            MarkovMethod::Impulse => MarkovParameters::from_impulse_records(
                                std::slice::from_ref(&record),
                                count,
                            )
                            .and_then(|m| {
                                // As with OKID, a stuck sensor of the current data has no
                                // response (its constant reading would pass for one).
                                let stuck = if which == "current" {
                                    fdi_era::constant_outputs(&record)
                                } else {
                                    Vec::new()
                                };
                                let m = zero_outputs(m, &stuck)?;
                                let dropped = fdi_era::DroppedChannels {
                                    inputs: Vec::new(),
                                    outputs: stuck,
                                };
                                Ok((m, dropped))
                            }),
                        }
                        .map_err(|e| fail(e.to_string()))?;
                        Ok(Reduced {
                            markov,
                            samples: piece.inputs.nrows(),
                            test: k,
                            label,
                            dropped,
                        })
                    })
                    .collect::<Result<Vec<_>>>();
                progress.advance();
                reduced
            })
            .collect::<Vec<Result<Vec<Reduced>>>>();
        progress.finish();
        let out: Vec<Reduced> = in_order(out)?.into_iter().flatten().collect();
        if let Some(first) = out.first() {
            for r in &out {
                let (a, b) = (&r.markov, &first.markov);
                let name = source.name(r.test);
                if a.n_inputs() != b.n_inputs() || a.n_outputs() != b.n_outputs() {
                    return Err(PipelineError::Mismatch(format!(
                        "{which} {name} has {} inputs and {} outputs, {} has {} and {}",
                        a.n_inputs(),
                        a.n_outputs(),
                        source.name(first.test),
                        b.n_inputs(),
                        b.n_outputs()
                    )));
                }
                if (a.dt() - b.dt()).abs() > 1e-6 * b.dt() {
                    return Err(PipelineError::Mismatch(format!(
                        "{which} {name} has sample interval {} s, {} has {} s",
                        a.dt(),
                        source.name(first.test),
                        b.dt()
                    )));
                }
            }
        }
        Ok(out)
    }

    /// Realizes every test at the given order, then aligns it and reads its modes (two stages).
    fn observe(
        &self,
        reduced: &[Reduced],
        order: usize,
        aligner: &Aligner,
        which: &'static str,
        progress: &dyn Progress,
    ) -> Result<Vec<(Observation, f64)>> {
        let era = self.config.era(fdi_era::OrderSelection::Fixed(order))?;
        let fail = |k: usize, e: &dyn std::fmt::Display| PipelineError::Record {
            which,
            name: reduced[k].label.clone(),
            message: e.to_string(),
        };
        progress.start(&format!("{which} tests: ERA"), reduced.len());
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
            &format!("{which} tests: alignment and modes"),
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
        let reduced = self.reduce(healthy, "healthy", progress)?;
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
        let selection =
            self.config
                .reference_order(&self.okid, outputs, reduced[0].samples, inputs);
        let reference = self.config.era(selection)?.realize(&reference_markov)?;
        let order = reference.order();
        let order_rule = match selection {
            fdi_era::OrderSelection::Fixed(_) => "as configured".to_string(),
            _ => "automatic: even order at the largest drop of the reference's Hankel singular values".to_string(),
        };
        let aligner = Aligner::new(&reference, self.config.alignment)?;
        let observed = self.observe(&reduced, order, &aligner, "healthy", progress)?;
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        progress.start("healthy statistics", 1);
        let statistics = fdi_outlier::Baseline::fit(&observations, &self.config.statistics);
        progress.advance();
        progress.finish();
        let statistics = statistics?;
        let reference_frequencies_hz = self
            .config
            .matching
            .slots(aligner.reference_modes())
            .into_iter()
            .map(|i| aligner.reference_modes()[i].frequency_hz)
            .collect();
        let (output_response, input_response) = responses(&reduced);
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
            output_response,
            input_response,
            conditions,
            tests: reduced.len(),
        };
        // What a stored baseline is checked for on reading holds for a new one too: this
        // catches a non-finite statistic before it is written anywhere.
        baseline.validate()?;
        Ok(baseline)
    }

    /// Diagnoses the current tests against a baseline.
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
        let reduced = self.reduce(current, "current", progress)?;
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
        if (first.dt() - baseline.dt).abs() > 1e-6 * baseline.dt {
            return Err(PipelineError::Mismatch(format!(
                "the current tests have sample interval {} s, the baseline {} s",
                first.dt(),
                baseline.dt
            )));
        }
        let aligner = Aligner::new(&baseline.reference, self.config.alignment)?;
        let observed = self.observe(&reduced, baseline.order, &aligner, "current", progress)?;
        let (observations, conditions): (Vec<Observation>, Vec<f64>) = observed.into_iter().unzip();
        progress.start("current statistics", 1);
        let comparison = baseline.statistics.compare(&observations);
        progress.advance();
        progress.finish();
        let comparison = comparison?;
        let (out_now, in_now) = responses(&reduced);
        // Capped like the discordances: beyond 1e100 a gain only says "orders of magnitude".
        let ratio = |now: &[f64], then: &[f64]| -> Vec<f64> {
            now.iter()
                .zip(then)
                .map(|(a, b)| {
                    if *b > 0.0 {
                        (a / b).min(fdi_outlier::DISCORDANCE_CAP)
                    } else {
                        1.0
                    }
                })
                .collect()
        };
        let mut warnings = dropped_channel_warnings(&reduced);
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
        let evidence = Evidence {
            inputs: baseline.inputs,
            output_gains: ratio(&out_now, &baseline.output_response),
            input_gains: ratio(&in_now, &baseline.input_response),
            notes: comparison.notes.clone(),
        };
        let diagnosis =
            fdi_expert::diagnose(&comparison.coefficients, &evidence, &self.config.thresholds)?;
        let frequencies = |obs: &[Observation]| -> Vec<Vec<Option<f64>>> {
            (0..baseline.reference_frequencies_hz.len())
                .map(|i| obs.iter().map(|o| o.frequencies[i]).collect())
                .collect()
        };
        let report = Report {
            diagnosis,
            healthy: baseline.statistics.healthy.clone(),
            current_frequencies: frequencies(&observations),
            healthy_frequencies: baseline.statistics.healthy_frequencies.clone(),
            reference_frequencies_hz: baseline.reference_frequencies_hz.clone(),
            comparison,
            conditions,
            evidence,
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

impl Report {
    /// The first number of the report that is NaN or infinite, by name; `None` when every
    /// number is finite (the pipeline never returns a report for which this is `Some`).
    pub fn first_non_finite(&self) -> Option<String> {
        fn scan<'a>(name: &str, values: impl IntoIterator<Item = &'a f64>) -> Option<String> {
            values
                .into_iter()
                .position(|v| !v.is_finite())
                .map(|i| format!("{name} [{}]", i + 1))
        }
        fn scan_opt<'a>(
            name: &str,
            values: impl IntoIterator<Item = &'a Option<f64>>,
        ) -> Option<String> {
            scan(name, values.into_iter().flatten())
        }
        let c = &self.comparison.coefficients;
        let named = [
            ("A_dis_chg", c.a_dis_chg),
            ("B_dis_chg", c.b_dis_chg),
            ("C_dis_chg", c.c_dis_chg),
            ("n_cc", c.n_cc),
            ("C_disrow_peak", c.c_disrow_peak),
            ("f_chg", c.f_chg),
            ("healthy n_cc", c.n_cc_healthy.unwrap_or(0.0)),
        ];
        if let Some((name, _)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Some((*name).to_string());
        }
        let discordances = |which: &str, d: &Discordances| {
            scan(&format!("{which} A discordances"), d.a.iter().flatten())
                .or_else(|| scan(&format!("{which} B discordances"), d.b.iter().flatten()))
                .or_else(|| scan(&format!("{which} C discordances"), d.c.iter().flatten()))
                .or_else(|| scan_opt(&format!("{which} mode discordances"), d.f.iter().flatten()))
        };
        let modes = self.comparison.modes.iter().flat_map(|m| {
            [
                Some(m.healthy_mean_hz),
                Some(m.healthy_std_hz),
                m.current_mean_hz,
                m.current_std_hz,
                Some(m.present_fraction),
                m.variance_ratio,
                m.discordance_ratio,
            ]
        });
        let modes: Vec<Option<f64>> = modes.collect();
        scan("C_disrow", &self.comparison.c_disrow)
            .or_else(|| scan_opt("mode comparison", &modes))
            .or_else(|| discordances("current", &self.comparison.current))
            .or_else(|| discordances("healthy", &self.healthy))
            .or_else(|| {
                scan_opt(
                    "current frequencies",
                    self.current_frequencies.iter().flatten(),
                )
            })
            .or_else(|| {
                scan_opt(
                    "healthy frequencies",
                    self.healthy_frequencies.iter().flatten(),
                )
            })
            .or_else(|| scan("reference frequencies", &self.reference_frequencies_hz))
            .or_else(|| scan("alignment conditions", &self.conditions))
            .or_else(|| scan("output gains", &self.evidence.output_gains))
            .or_else(|| scan("input gains", &self.evidence.input_gains))
            .or_else(|| scan("Hankel singular values", &self.hankel_singular_values))
    }
}

/// `markov` with the rows of `outputs` set to zero.
fn zero_outputs(
    markov: MarkovParameters,
    outputs: &[usize],
) -> std::result::Result<MarkovParameters, fdi_era::EraError> {
    if outputs.is_empty() {
        return Ok(markov);
    }
    let blocks = markov
        .blocks()
        .iter()
        .map(|b| {
            let mut b = b.clone();
            for &i in outputs {
                b.row_mut(i).fill(0.0);
            }
            b
        })
        .collect();
    MarkovParameters::new(markov.dt(), blocks)
}

/// The values, or the error of the first test that failed: a parallel `collect` into a
/// `Result` reports whichever failure a thread met first, which would make the message depend
/// on the thread count.
fn in_order<T>(results: Vec<Result<T>>) -> Result<Vec<T>> {
    results.into_iter().collect()
}

/// One warning per constant channel of the current tests, listing where it was constant.
fn dropped_channel_warnings(reduced: &[Reduced]) -> Vec<String> {
    let Some(first) = reduced.first() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let channels = [
        ("input", first.markov.n_inputs()),
        ("output", first.markov.n_outputs()),
    ];
    for (what, count) in channels {
        for channel in 0..count {
            let hits: Vec<&str> = reduced
                .iter()
                .filter(|r| {
                    let list = if what == "input" {
                        &r.dropped.inputs
                    } else {
                        &r.dropped.outputs
                    };
                    list.contains(&channel)
                })
                .map(|r| r.label.as_str())
                .collect();
            if hits.is_empty() {
                continue;
            }
            let cause = if what == "output" {
                "a stuck or disconnected sensor"
            } else {
                "an actuator that does not act, or a channel that is not recorded"
            };
            let shown = if hits.len() > 3 {
                format!("{}, ... ({} in all)", hits[..3].join(", "), hits.len())
            } else {
                hits.join(", ")
            };
            out.push(format!(
                "current {what} {} is constant in {shown} ({cause}?); its response was taken \
                 as zero",
                channel + 1
            ));
        }
    }
    out
}

/// Mean over tests of each output's and each input's Markov-parameter norm (Y1.. only).
/// Norms are accumulated relative to the largest entry, so data in any units stay finite.
fn responses(reduced: &[Reduced]) -> (Vec<f64>, Vec<f64>) {
    let Some(first) = reduced.first() else {
        return (Vec::new(), Vec::new());
    };
    let (m, r) = (first.markov.n_outputs(), first.markov.n_inputs());
    let mut rows = vec![0.0; m];
    let mut cols = vec![0.0; r];
    for red in reduced {
        let blocks = &red.markov.blocks()[1..];
        let peak = blocks.iter().fold(0.0f64, |a, y| a.max(y.norm_max()));
        if peak == 0.0 {
            continue;
        }
        let mut row_sq = vec![0.0; m];
        let mut col_sq = vec![0.0; r];
        for y in blocks {
            for i in 0..m {
                for j in 0..r {
                    let v = (y[(i, j)] / peak).powi(2);
                    row_sq[i] += v;
                    col_sq[j] += v;
                }
            }
        }
        let share = peak / reduced.len() as f64;
        for i in 0..m {
            rows[i] += row_sq[i].sqrt() * share;
        }
        for j in 0..r {
            cols[j] += col_sq[j].sqrt() * share;
        }
    }
    (rows, cols)
}
