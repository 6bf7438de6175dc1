//! The identification sizes a baseline fixes for every test: the OKID observer order and the
//! Hankel matrix, as configured or chosen from a few healthy tests.

use fdi_data::TestRecord;
use fdi_era::{
    HankelChoice, HankelSize, MarkovParameters, ObserverOrderScan, Record, choose_hankel,
    scan_observer_order, sizing_markov_count,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, RecordProblem, Result};
use crate::reduce::{Shape, Side};
use crate::{MarkovMethod, Pipeline, RecordSource, prepare};

/// The sizes are chosen on at most this many healthy tests, spread over the set: enough to
/// average the criterion and to see the test-to-test scatter, few enough to cost little.
pub const SIZING_TESTS: usize = 4;

/// How the observer order and the Hankel size were found, and what they are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sizes {
    /// OKID observer order (`None` for impulse records).
    pub observer_order: Option<usize>,
    /// The information-criterion search, when the order was chosen from the data.
    pub observer_scan: Option<ObserverOrderScan>,
    /// The Hankel matrix.
    pub hankel: HankelSize,
    /// How the Hankel size was chosen from the data (`None`: as configured).
    pub hankel_choice: Option<HankelChoice>,
    /// Every D-th sample is kept, after an anti-alias filter (1: none).
    pub decimation: usize,
    /// Where the healthy inputs put `BAND_POWER` (95 %) of their power (Hz), when measured.
    pub band_top_hz: Option<f64>,
}

/// The largest Hankel matrix identified, in f64 entries (2 GiB): its SVD needs about three
/// times as much again, which a workstation still has.
pub const MAX_HANKEL_ENTRIES: usize = 1 << 28;

/// Fails unless a Hankel matrix of `size` for `outputs` x `inputs` fits in memory.
pub(crate) fn check_hankel_memory(size: HankelSize, outputs: usize, inputs: usize) -> Result<()> {
    let rows = size.alpha.saturating_mul(outputs);
    let cols = size.beta.saturating_mul(inputs);
    let entries = rows.saturating_mul(cols);
    if entries > MAX_HANKEL_ENTRIES {
        let gib = |n: usize| n as f64 * 8.0 / (1u64 << 30) as f64;
        return Err(PipelineError::HankelTooLarge {
            alpha: size.alpha,
            beta: size.beta,
            rows,
            cols,
            gib: gib(entries),
            limit_gib: gib(MAX_HANKEL_ENTRIES),
        });
    }
    Ok(())
}

impl Sizes {
    /// Fails unless a record of `samples` samples (after decimation) with `outputs` and
    /// `inputs` can give the Markov parameters the Hankel matrix needs, and the matrix fits in
    /// memory. Checked before anything is allocated: OKID can extrapolate any number of Markov
    /// parameters, but beyond the record they describe nothing the data hold.
    pub(crate) fn check_record(
        &self,
        samples: usize,
        outputs: usize,
        inputs: usize,
        name: &str,
    ) -> Result<()> {
        let h = self.hankel;
        if h.markov_count() > samples {
            return Err(PipelineError::HankelTooLong {
                alpha: h.alpha,
                beta: h.beta,
                stride: h.stride,
                needed: h.markov_count(),
                samples,
                name: name.to_string(),
                hint: if self.hankel_choice.is_some() {
                    "the records are too short for the slowest mode (record longer tests, or give \
                     a smaller --hankel)"
                } else {
                    "give a smaller --hankel (alpha + beta well below the record length)"
                },
            });
        }
        check_hankel_memory(h, outputs, inputs)
    }

    /// Markov parameters each test needs.
    pub fn markov_count(&self) -> usize {
        self.hankel.markov_count()
    }

    /// How many Hankel singular directions an automatic order may keep: those of the Hankel
    /// matrix (`alpha` x outputs by `beta` x inputs), below the observer's limit `max`.
    pub(crate) fn order_limit(&self, max: Option<usize>, outputs: usize, inputs: usize) -> usize {
        max.unwrap_or(usize::MAX)
            .min(self.hankel.alpha * outputs)
            .min(self.hankel.beta * inputs)
    }

    /// `test` as the pipeline identifies it: filtered and decimated by [`Sizes::decimation`].
    pub fn decimated(&self, test: &TestRecord) -> TestRecord {
        crate::decimation::decimate(test, self.decimation)
    }

    /// "decimated by 7 to 65.7 Hz (inputs below 13.1 Hz)", or `None` without decimation.
    pub fn describe_decimation(&self, dt: f64) -> Option<String> {
        (self.decimation > 1).then(|| {
            format!(
                "decimated by {} to {:.4} Hz{}",
                self.decimation,
                1.0 / (dt * self.decimation as f64),
                self.band_top_hz.map_or(String::new(), |f| {
                    format!(
                        " ({:.0} % of the input power below {f:.4} Hz)",
                        100.0 * BAND_POWER
                    )
                })
            )
        })
    }

    /// "observer order 8 (...)", for reports.
    pub fn describe_observer(&self) -> String {
        match (self.observer_order, &self.observer_scan) {
            (None, _) => "Markov parameters read from the impulse records".to_string(),
            (Some(_), Some(scan)) => scan.describe(),
            (Some(p), None) => format!("observer order {p} (as configured)"),
        }
    }

    /// "12 x 38 block Hankel, stride 1, span 0.94 s (...)", for reports.
    pub fn describe_hankel(&self, dt: f64) -> String {
        match &self.hankel_choice {
            Some(choice) => choice.describe(dt),
            None => {
                let h = self.hankel;
                format!(
                    "{} x {} block Hankel, stride {}, span {:.4} s (as configured)",
                    h.alpha,
                    h.beta,
                    h.stride,
                    h.span() as f64 * dt
                )
            }
        }
    }
}

/// The records of the sizing tests at one decimation, with their observer order and Markov
/// parameters.
struct Trial {
    observer_order: Option<usize>,
    observer_scan: Option<ObserverOrderScan>,
    markovs: Vec<MarkovParameters>,
}

impl Pipeline {
    /// The observer order, the decimation and the Hankel size for the healthy tests of
    /// `source`: as configured, or chosen on up to [`SIZING_TESTS`] of them (the first piece of
    /// each, after segmenting). The decimation follows the inputs' band; when the structure's
    /// resonances all lie well below it (white noise on a structure sampled far above its
    /// modes), it follows the resonances instead.
    pub fn choose_sizes(&self, source: &dyn RecordSource) -> Result<Sizes> {
        let _seq = crate::SequentialFaer::new();
        let id = &self.config.identification;
        let okid = id.markov == MarkovMethod::Okid;
        let configured = self.config.configured_hankel();
        let fixed_decimation = if okid {
            self.config.preparation.decimation
        } else {
            // A pulse does not survive a low-pass filter: impulse records stay as they are.
            Some(1)
        };
        if let Some(hankel) = configured
            && (!okid || id.observer_order.is_some())
            && let Some(decimation) = fixed_decimation
        {
            return Ok(Sizes {
                observer_order: id.observer_order.filter(|_| okid),
                observer_scan: None,
                hankel,
                hankel_choice: None,
                decimation,
                band_top_hz: None,
            });
        }
        let raw = self.sizing_tests(source)?;
        check_alike(&raw)?;
        let band = excited_band(&raw);
        let dt = raw[0].1.dt;
        let mut decimation = fixed_decimation.unwrap_or_else(|| crate::decimation(dt, band));
        let mut trial = self.trial(&raw, decimation)?;
        if fixed_decimation.is_none()
            && let Some(&top) = fdi_era::resonances(&mean(&trial.markovs)?).last()
        {
            let finer = crate::decimation(dt, band.min(RESONANCE_MARGIN * top));
            if finer > decimation {
                decimation = finer;
                trial = self.trial(&raw, decimation)?;
            }
        }
        let (hankel, hankel_choice) = match configured {
            Some(h) => (h, None),
            None => {
                let choice = choose_hankel(&trial.markovs, Some(band)).map_err(|e| {
                    PipelineError::Record {
                        side: Side::Healthy,
                        name: raw[0].0.clone(),
                        problem: e.into(),
                    }
                })?;
                (choice.size, Some(choice))
            }
        };
        Ok(Sizes {
            observer_order: trial.observer_order,
            observer_scan: trial.observer_scan,
            hankel,
            hankel_choice,
            decimation,
            band_top_hz: Some(band),
        })
    }

    /// The sizing tests decimated by `decimation`: their channels checked, the observer order
    /// chosen on them and their Markov parameters at the sizing length.
    fn trial(&self, raw: &[(String, TestRecord)], decimation: usize) -> Result<Trial> {
        let id = &self.config.identification;
        let okid = id.markov == MarkovMethod::Okid;
        let tests: Vec<(String, TestRecord)> = raw
            .iter()
            .map(|(name, t)| (name.clone(), crate::decimation::decimate(t, decimation)))
            .collect();
        let fail = |k: usize, problem: RecordProblem| PipelineError::Record {
            side: Side::Healthy,
            name: tests[k].0.clone(),
            problem,
        };
        let records = tests
            .iter()
            .enumerate()
            .map(|(k, (_, t))| {
                // A dead channel is named as such before any size is chosen on it.
                crate::reduce::check_healthy_channels(t, okid).map_err(|p| fail(k, p))?;
                Record::new(t.dt, t.inputs.as_ref(), t.outputs.as_ref())
                    .map_err(|e| fail(k, e.into()))
            })
            .collect::<Result<Vec<_>>>()?;
        let (observer_order, observer_scan) = match (okid, id.observer_order) {
            (false, _) => (None, None),
            (true, Some(p)) => (Some(p), None),
            (true, None) => {
                let min = self.config.okid(None, 1)?.minimum_order(&records[0]);
                let scan = scan_observer_order(&records, min).map_err(|e| fail(0, e.into()))?;
                (Some(scan.chosen), Some(scan))
            }
        };
        let (m, r) = (records[0].n_outputs(), records[0].n_inputs());
        let samples = records.iter().map(Record::samples).min().unwrap_or(0);
        let count = sizing_markov_count(samples, m, r);
        let markovs = records
            .par_iter()
            .enumerate()
            .map(|(k, rec)| match observer_order {
                Some(p) => self
                    .config
                    .okid(Some(p), count)?
                    .estimate(rec)
                    .map(|e| e.markov)
                    .map_err(|e| fail(k, e.into())),
                None => {
                    let available = impulse_span(rec).min(count);
                    MarkovParameters::from_impulse_records(std::slice::from_ref(rec), available)
                        .map_err(|e| fail(k, e.into()))
                }
            })
            .collect::<Vec<_>>();
        // The first failing test in test order, whichever thread failed first.
        let markovs = crate::reduce::in_order(markovs)?;
        // Impulse records may leave the tests different lengths of response: use the shortest.
        let shortest = markovs.iter().map(MarkovParameters::len).min().unwrap_or(0);
        let markovs = markovs
            .into_iter()
            .map(|mk| truncated(mk, shortest))
            .collect::<Result<Vec<_>>>()?;
        Ok(Trial {
            observer_order,
            observer_scan,
            markovs,
        })
    }

    /// Up to [`SIZING_TESTS`] healthy tests spread over the set, each as the first piece the
    /// preparation makes of it, with its name.
    fn sizing_tests(&self, source: &dyn RecordSource) -> Result<Vec<(String, TestRecord)>> {
        let n = source.len();
        let picks = SIZING_TESTS.min(n);
        let mut indices: Vec<usize> = (0..picks)
            .map(|i| {
                if picks > 1 {
                    i * (n - 1) / (picks - 1)
                } else {
                    0
                }
            })
            .collect();
        indices.dedup();
        // Read in parallel: reading is most of what sizing costs a diagnosis from files.
        let tests = indices
            .par_iter()
            .map(|&k| self.sizing_piece(source, k))
            .collect::<Vec<Result<_>>>();
        // The first failing test in test order, whichever thread failed first. Only a few tests
        // are read here, so an earlier one that fails too is named instead: the reduction,
        // which reads every test in order, would have come to it first.
        if let Some(&failed) = indices
            .iter()
            .zip(&tests)
            .find_map(|(k, t)| t.is_err().then_some(k))
        {
            for k in (0..failed).filter(|k| !indices.contains(k)) {
                self.sizing_piece(source, k)?;
            }
        }
        crate::reduce::in_order(tests)
    }

    /// Test `k` of `source` as the first piece the preparation makes of it, with its name.
    fn sizing_piece(&self, source: &dyn RecordSource, k: usize) -> Result<(String, TestRecord)> {
        let prep = &self.config.preparation;
        let fail = |problem: RecordProblem| PipelineError::Record {
            side: Side::Healthy,
            name: source.name(k),
            problem,
        };
        let test = source.load(k)?;
        let pieces = prepare::expand(
            &test,
            k,
            prep.segments,
            prep.augment,
            prep.augment_noise,
            prep.seed,
        )
        .map_err(fail)?;
        // `expand` gives a piece at least, or the error above.
        let first = pieces.into_iter().next().ok_or_else(|| {
            fail(RecordProblem::TooShortToCut {
                samples: test.samples(),
                segments: prep.segments,
            })
        })?;
        Ok((source.name(k), first))
    }
}

/// The decimated band keeps this margin above the highest resonance.
const RESONANCE_MARGIN: f64 = 1.25;

/// The mean of Markov parameters (one set is its own mean).
fn mean(markovs: &[MarkovParameters]) -> Result<MarkovParameters> {
    match markovs {
        [one] => Ok(one.clone()),
        many => Ok(MarkovParameters::average(many)?),
    }
}

/// Lags of the input autocorrelation that locates the excited band: a resolution of 1/512 of
/// the sample rate.
const BAND_LAGS: usize = 256;

/// The excited band ends where this fraction of the input power lies below it: the tail of a
/// band-limited excitation's filter, and the leakage of the spectral estimate, lie above.
pub const BAND_POWER: f64 = 0.95;

/// Where the inputs of `tests` put [`BAND_POWER`] of their power (Hz).
fn excited_band(tests: &[(String, TestRecord)]) -> f64 {
    let Some((_, first)) = tests.first() else {
        return f64::INFINITY;
    };
    let mut mean = fdi_era::input_autocorrelation(first.inputs.as_ref(), BAND_LAGS);
    for (_, t) in &tests[1..] {
        mean += fdi_era::input_autocorrelation(t.inputs.as_ref(), BAND_LAGS);
    }
    fdi_era::band_top(&mean, first.dt, BAND_POWER)
}

/// The sizing tests share the first one's channels and sample interval.
fn check_alike(tests: &[(String, TestRecord)]) -> Result<()> {
    let Some((first_name, first)) = tests.first() else {
        return Ok(());
    };
    let shape = Shape::of(first);
    for (name, t) in tests {
        shape.check(&Shape::of(t), Side::Healthy, name, first_name)?;
    }
    Ok(())
}

/// The samples of response after the earliest pulse of an impulse record, up to the next pulse
/// or the end (the whole record when no input is pulsed).
fn impulse_span(record: &Record<'_>) -> usize {
    let n = record.samples();
    let mut starts: Vec<usize> = (0..record.n_inputs())
        .filter_map(|j| (0..n).find(|&k| record.inputs[(k, j)] != 0.0))
        .collect();
    starts.sort_unstable();
    starts.push(n);
    starts.windows(2).map(|w| w[1] - w[0]).min().unwrap_or(n)
}

/// The first `count` Markov parameters.
pub(crate) fn truncated(markov: MarkovParameters, count: usize) -> Result<MarkovParameters> {
    if markov.len() <= count {
        return Ok(markov);
    }
    let dt = markov.dt();
    let blocks = markov.blocks()[..count].to_vec();
    Ok(MarkovParameters::new(dt, blocks)?)
}
