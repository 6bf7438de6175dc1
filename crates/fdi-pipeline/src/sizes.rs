//! The identification sizes a baseline fixes for every test: the OKID observer order and the
//! Hankel matrix, as configured or chosen from a few healthy tests.

use fdi_era::{
    HankelChoice, HankelSize, MarkovParameters, ObserverOrderScan, Record, choose_hankel,
    scan_observer_order, sizing_markov_count,
};
use fdi_structure::TestRecord;
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result};
use crate::{MarkovMethod, Pipeline, RecordSource, prepare};

/// The sizes are chosen on at most this many healthy tests, spread over the set: enough to
/// average the criterion and to see the test-to-test scatter, few enough to cost little.
pub const SIZING_TESTS: usize = 4;

/// How the observer order and the Hankel size were found, and what they are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sizes {
    /// OKID observer order (`None` for impulse records).
    pub observer_order: Option<usize>,
    /// The information-criterion search, when the order was chosen from the data.
    pub observer_scan: Option<ObserverOrderScan>,
    /// The Hankel matrix.
    pub hankel: HankelSize,
    /// How the Hankel size was chosen from the data (`None`: as configured).
    pub hankel_choice: Option<HankelChoice>,
}

impl Sizes {
    /// Markov parameters each test needs.
    pub fn markov_count(&self) -> usize {
        self.hankel.markov_count()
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

impl Pipeline {
    /// The observer order and Hankel size for the healthy tests of `source`: as configured, or
    /// chosen on up to [`SIZING_TESTS`] of them (the first piece of each, after segmenting).
    pub fn choose_sizes(&self, source: &dyn RecordSource) -> Result<Sizes> {
        let id = &self.config.identification;
        let okid = id.markov == MarkovMethod::Okid;
        let configured = self.config.configured_hankel();
        if let Some(hankel) = configured
            && (!okid || id.observer_order.is_some())
        {
            return Ok(Sizes {
                observer_order: id.observer_order.filter(|_| okid),
                observer_scan: None,
                hankel,
                hankel_choice: None,
            });
        }
        let tests = self.sizing_tests(source)?;
        check_alike(&tests)?;
        let records = tests
            .iter()
            .map(|(name, t)| {
                Record::new(t.dt, t.inputs.as_ref(), t.outputs.as_ref()).map_err(|e| {
                    PipelineError::Record {
                        which: "healthy",
                        name: name.clone(),
                        message: e.to_string(),
                    }
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let fail = |k: usize, e: fdi_era::EraError| PipelineError::Record {
            which: "healthy",
            name: tests[k].0.clone(),
            message: e.to_string(),
        };
        // A dead channel is named as such before any size is chosen on it.
        for (k, rec) in records.iter().enumerate() {
            let checked = if okid {
                fdi_era::check_channels(rec)
            } else {
                fdi_era::check_outputs(rec)
            };
            checked.map_err(|e| PipelineError::Record {
                which: "healthy",
                name: tests[k].0.clone(),
                message: format!("{e}{}", crate::reduce::HEALTHY_CHANNELS),
            })?;
        }
        let (observer_order, observer_scan) = match (okid, id.observer_order) {
            (false, _) => (None, None),
            (true, Some(p)) => (Some(p), None),
            (true, None) => {
                let min = self.config.okid(None, 1)?.minimum_order(&records[0]);
                let scan = scan_observer_order(&records, min).map_err(|e| fail(0, e))?;
                (Some(scan.chosen), Some(scan))
            }
        };
        if let Some(hankel) = configured {
            return Ok(Sizes {
                observer_order,
                observer_scan,
                hankel,
                hankel_choice: None,
            });
        }
        let (m, r) = (records[0].n_outputs(), records[0].n_inputs());
        let samples = records.iter().map(Record::samples).min().unwrap_or(0);
        let count = sizing_markov_count(samples, m, r);
        let markovs = records
            .iter()
            .enumerate()
            .map(|(k, rec)| match observer_order {
                Some(p) => self
                    .config
                    .okid(Some(p), count)?
                    .estimate(rec)
                    .map(|e| e.markov)
                    .map_err(|e| fail(k, e)),
                None => {
                    let available = impulse_span(rec).min(count);
                    MarkovParameters::from_impulse_records(std::slice::from_ref(rec), available)
                        .map_err(|e| fail(k, e))
                }
            })
            .collect::<Result<Vec<_>>>()?;
        // Impulse records may leave the tests different lengths of response: use the shortest.
        let shortest = markovs.iter().map(MarkovParameters::len).min().unwrap_or(0);
        let markovs = markovs
            .into_iter()
            .map(|mk| truncated(mk, shortest))
            .collect::<Result<Vec<_>>>()?;
        let order = self.config.reference_order(observer_order, m);
        let choice = choose_hankel(&markovs, order).map_err(|e| fail(0, e))?;
        Ok(Sizes {
            observer_order,
            observer_scan,
            hankel: choice.size,
            hankel_choice: Some(choice),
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
        let prep = &self.config.preparation;
        indices
            .into_iter()
            .map(|k| {
                let fail = |message: String| PipelineError::Record {
                    which: "healthy",
                    name: source.name(k),
                    message,
                };
                let test = source.load(k).map_err(PipelineError::Data)?;
                let pieces = prepare::expand(
                    &test,
                    k,
                    prep.segments,
                    prep.augment,
                    prep.augment_noise,
                    prep.seed,
                )
                .map_err(fail)?;
                let first = pieces.into_iter().next().ok_or_else(|| {
                    PipelineError::Data(format!("{}: no samples", source.name(k)))
                })?;
                Ok((source.name(k), first))
            })
            .collect()
    }
}

/// The sizing tests share the first one's channels and sample interval.
fn check_alike(tests: &[(String, TestRecord)]) -> Result<()> {
    let Some((first_name, first)) = tests.first() else {
        return Ok(());
    };
    for (name, t) in tests {
        if (t.inputs.ncols(), t.outputs.ncols()) != (first.inputs.ncols(), first.outputs.ncols()) {
            return Err(PipelineError::Mismatch(format!(
                "healthy {name} has {} inputs and {} outputs, {first_name} has {} and {}",
                t.inputs.ncols(),
                t.outputs.ncols(),
                first.inputs.ncols(),
                first.outputs.ncols()
            )));
        }
        if !crate::same_interval(t.dt, first.dt) {
            return Err(PipelineError::Mismatch(format!(
                "healthy {name} has sample interval {} s, {first_name} has {} s",
                t.dt, first.dt
            )));
        }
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
