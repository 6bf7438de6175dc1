//! Every test reduced to its Markov parameters (and its inputs' autocorrelation), in parallel
//! and in test order.

use faer::Mat;
use fdi_data::TestRecord;
use fdi_era::{DroppedChannels, MarkovParameters, Okid, Record};
use rayon::prelude::*;

use crate::error::{PipelineError, RecordProblem, Result};
use crate::evidence::input_autocorrelation;
use crate::sizes::Sizes;
use crate::{Pipeline, Progress, RecordSource, prepare};

/// The set a test belongs to: the healthy baseline or the current state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The healthy tests (the baseline).
    Healthy,
    /// The tests of the structure's current state.
    Current,
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Healthy => "healthy",
            Side::Current => "current",
        })
    }
}

/// One test (or segment, or noisy copy) reduced to what the rest of the pipeline needs.
pub(crate) struct Reduced {
    pub(crate) markov: MarkovParameters,
    /// Index of the source test it came from.
    pub(crate) test: usize,
    /// The test's name, with the segment or copy when there are several.
    pub(crate) label: String,
    /// Constant channels given zero response (current tests only).
    pub(crate) dropped: DroppedChannels,
    /// Autocorrelation of each input (lags + 1 x inputs).
    pub(crate) input_autocorrelation: Mat<f64>,
    /// `Some((rank, unknowns))` when the OKID regression had no unique solution.
    pub(crate) deficient: Option<(usize, usize)>,
    /// Gross outliers of the source test (current tests only: a healthy one is refused).
    pub(crate) glitches: Vec<fdi_data::Glitch>,
    /// The zero (mean and drift) of every output.
    pub(crate) zeros: Vec<crate::zeros::Zero>,
}

/// How each piece is identified.
struct Method<'a> {
    okid: Option<&'a Okid>,
    expected: Option<Shape>,
    sizes: &'a Sizes,
    count: usize,
    lags: usize,
    which: Side,
}

impl Pipeline {
    /// Markov parameters of every test of `source` (each cut into segments, and for the
    /// healthy set replaced by noisy copies when asked), in order.
    pub(crate) fn reduce(
        &self,
        source: &dyn RecordSource,
        which: Side,
        sizes: &Sizes,
        expected: Option<Shape>,
        lags: usize,
        progress: &dyn Progress,
    ) -> Result<Vec<Reduced>> {
        let count = sizes.markov_count();
        let okid = match sizes.observer_order {
            Some(p) => Some(self.config.okid(Some(p), count)?),
            None => None,
        };
        let method = Method {
            okid: okid.as_ref(),
            expected,
            sizes,
            count,
            lags,
            which,
        };
        progress.start(&format!("{} tests: Markov parameters", which), source.len());
        let out = (0..source.len())
            .into_par_iter()
            .map(|k| {
                let reduced = self.reduce_test(source, k, &method);
                progress.advance();
                reduced
            })
            .collect::<Vec<Result<Vec<Reduced>>>>();
        progress.finish();
        let out: Vec<Reduced> = in_order(out)?.into_iter().flatten().collect();
        check_consistent(&out, source, which)?;
        Ok(out)
    }

    /// The pieces of test `k`, each reduced.
    fn reduce_test(
        &self,
        source: &dyn RecordSource,
        k: usize,
        method: &Method<'_>,
    ) -> Result<Vec<Reduced>> {
        let which = method.which;
        let fail = |name: String, problem: RecordProblem| PipelineError::Record {
            side: which,
            name,
            problem,
        };
        let test = source.load(k)?;
        if let Some(expected) = &method.expected {
            expected.check_expected(&test, source.name(k))?;
        }
        let glitches = glitches(&test, method).map_err(|m| fail(source.name(k), m))?;
        let prep = &self.config.preparation;
        let augment = if which == Side::Healthy {
            prep.augment
        } else {
            0
        };
        if which == Side::Healthy && (augment > 0 || method.okid.is_none()) {
            // Noisy copies would hide a stuck channel, and impulse records are not checked by
            // OKID: check the test itself.
            check_healthy_channels(&test, method.okid.is_some())
                .map_err(|m| fail(source.name(k), m))?;
        }
        let pieces = prepare::expand(
            &test,
            k,
            prep.segments,
            augment,
            prep.augment_noise,
            prep.seed,
        )
        .map_err(|m| fail(source.name(k), m))?;
        let several = pieces.len() > 1;
        pieces
            .iter()
            .enumerate()
            .map(|(i, piece)| {
                let label = if several {
                    format!("{} (part {} of {})", source.name(k), i + 1, pieces.len())
                } else {
                    source.name(k)
                };
                let piece = method.sizes.decimated(piece);
                method.sizes.check_record(
                    piece.samples(),
                    piece.outputs.ncols(),
                    piece.inputs.ncols(),
                    &label,
                )?;
                let (markov, dropped, deficient) =
                    identify(&piece, method).map_err(|m| fail(label.clone(), m))?;
                Ok(Reduced {
                    markov,
                    test: k,
                    label,
                    dropped,
                    input_autocorrelation: input_autocorrelation(
                        piece.inputs.as_ref(),
                        method.lags,
                    ),
                    deficient,
                    glitches: glitches.clone(),
                    zeros: crate::zeros::zeros_of(piece.outputs.as_ref(), piece.dt),
                })
            })
            .collect()
    }
}

/// The gross outliers of a current test; for a healthy one, the first is an error. Free
/// decays (impulse records) have no stationary spread to judge a sample against.
fn glitches(
    test: &TestRecord,
    method: &Method<'_>,
) -> std::result::Result<Vec<fdi_data::Glitch>, RecordProblem> {
    if method.okid.is_none() {
        return Ok(Vec::new());
    }
    let found = test.gross_outliers();
    match found.first() {
        Some(g) if method.which == Side::Healthy => {
            Err(RecordProblem::HealthyGlitch { glitch: g.clone() })
        }
        _ => Ok(found),
    }
}

type Identified = (MarkovParameters, DroppedChannels, Option<(usize, usize)>);

/// The Markov parameters of one piece: OKID (constant channels of current data given zero
/// response) or the impulse response (stuck outputs of current data zeroed likewise).
fn identify(
    piece: &TestRecord,
    method: &Method<'_>,
) -> std::result::Result<Identified, RecordProblem> {
    let record = Record::new(piece.dt, piece.inputs.as_ref(), piece.outputs.as_ref())?;
    let current = method.which == Side::Current;
    match method.okid {
        Some(okid) if current => {
            let (e, dropped) = okid.estimate_dropping_constant(&record)?;
            let deficient = e.deficient_rank.map(|r| (r, e.unknowns));
            Ok((e.markov, dropped, deficient))
        }
        Some(okid) => match okid.estimate(&record) {
            Ok(e) => {
                let deficient = e.deficient_rank.map(|r| (r, e.unknowns));
                Ok((e.markov, DroppedChannels::default(), deficient))
            }
            Err(
                error @ (fdi_era::EraError::SilentChannel { .. }
                | fdi_era::EraError::ConstantChannel { .. }),
            ) => Err(RecordProblem::HealthyChannel { error }),
            Err(e) => Err(e.into()),
        },
        None => {
            let m = MarkovParameters::from_impulse_records(
                std::slice::from_ref(&record),
                method.count,
            )?;
            // As with OKID, a stuck sensor of the current data has no response (its constant
            // reading would pass for one).
            let stuck = if current {
                fdi_era::constant_outputs(&record)
            } else {
                Vec::new()
            };
            let m = zero_outputs(m, &stuck)?;
            let dropped = DroppedChannels {
                inputs: Vec::new(),
                outputs: stuck,
            };
            Ok((m, dropped, None))
        }
    }
}

/// A healthy record's channels are all alive: OKID needs every input and output, impulse
/// records every output.
pub(crate) fn check_healthy_channels(
    test: &TestRecord,
    okid: bool,
) -> std::result::Result<(), RecordProblem> {
    let raw = Record::new(test.dt, test.inputs.as_ref(), test.outputs.as_ref())?;
    let checked = if okid {
        fdi_era::check_channels(&raw)
    } else {
        fdi_era::check_outputs(&raw)
    };
    checked.map_err(|error| RecordProblem::HealthyChannel { error })
}

/// Every piece has the first one's channels and sample interval.
fn check_consistent(out: &[Reduced], source: &dyn RecordSource, which: Side) -> Result<()> {
    let Some(first) = out.first() else {
        return Ok(());
    };
    let shape = |m: &MarkovParameters| Shape {
        inputs: m.n_inputs(),
        outputs: m.n_outputs(),
        dt: m.dt(),
    };
    let first_shape = shape(&first.markov);
    let first_name = source.name(first.test);
    for r in out {
        first_shape.check(&shape(&r.markov), which, &source.name(r.test), &first_name)?;
    }
    Ok(())
}

/// The channels and sample interval of a record: those every test of a set shares with its
/// first, and the baseline's that current tests must have.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Shape {
    pub(crate) inputs: usize,
    pub(crate) outputs: usize,
    pub(crate) dt: f64,
}

impl Shape {
    /// The shape of a record.
    pub(crate) fn of(test: &TestRecord) -> Self {
        Self {
            inputs: test.inputs.ncols(),
            outputs: test.outputs.ncols(),
            dt: test.dt,
        }
    }

    /// Fails, naming the test, unless `test` has these channels and this interval, the
    /// baseline's that current tests must have: checked before any identification, whose own
    /// complaint would hide the mismatch.
    fn check_expected(&self, test: &TestRecord, name: String) -> Result<()> {
        for (what, expected, found) in [
            ("inputs", self.inputs, test.inputs.ncols()),
            ("outputs", self.outputs, test.outputs.ncols()),
        ] {
            if expected != found {
                return Err(PipelineError::ChannelMismatch {
                    what,
                    expected,
                    found,
                    name,
                });
            }
        }
        if !crate::same_interval(test.dt, self.dt) {
            return Err(PipelineError::IntervalMismatch {
                expected: self.dt,
                found: test.dt,
                name,
            });
        }
        Ok(())
    }

    /// Test `name` (of shape `other`) has this shape, that of `first`.
    pub(crate) fn check(&self, other: &Shape, side: Side, name: &str, first: &str) -> Result<()> {
        if (other.inputs, other.outputs) != (self.inputs, self.outputs) {
            return Err(PipelineError::ChannelsDiffer {
                side,
                name: name.to_string(),
                inputs: other.inputs,
                outputs: other.outputs,
                first: first.to_string(),
                first_inputs: self.inputs,
                first_outputs: self.outputs,
            });
        }
        if !crate::same_interval(other.dt, self.dt) {
            return Err(PipelineError::IntervalsDiffer {
                side,
                name: name.to_string(),
                dt: other.dt,
                first: first.to_string(),
                first_dt: self.dt,
            });
        }
        Ok(())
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
pub(crate) fn in_order<T>(results: Vec<Result<T>>) -> Result<Vec<T>> {
    results.into_iter().collect()
}

/// One warning per current test with gross outliers: kept, but the result may be wrong.
pub(crate) fn glitch_warnings(reduced: &[Reduced], source: &dyn RecordSource) -> Vec<String> {
    let mut seen = std::collections::BTreeSet::new();
    reduced
        .iter()
        .filter(|r| !r.glitches.is_empty() && seen.insert(r.test))
        .map(|r| {
            let list: Vec<String> = r.glitches.iter().map(ToString::to_string).collect();
            format!(
                "{}: {} (a recording fault?); the diagnosis may be wrong: repair the sample or \
                 leave the test out",
                source.name(r.test),
                list.join("; ")
            )
        })
        .collect()
}

/// One warning per constant channel of the current tests, listing where it was constant.
pub(crate) fn dropped_channel_warnings(reduced: &[Reduced]) -> Vec<String> {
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
            out.push(format!(
                "current {what} {} is constant in {} ({cause}?); its response was taken as zero",
                channel + 1,
                listed(&hits)
            ));
        }
    }
    out
}

/// A warning when some regressions had no unique solution.
pub(crate) fn deficient_warning(reduced: &[Reduced], which: Side) -> Option<String> {
    let hits: Vec<&Reduced> = reduced.iter().filter(|r| r.deficient.is_some()).collect();
    let (rank, unknowns) = hits.first()?.deficient?;
    let labels: Vec<&str> = hits.iter().map(|r| r.label.as_str()).collect();
    Some(format!(
        "the OKID regression of {} {} had no unique solution (rank {rank} of {unknowns} \
         unknowns): noise-free data, or an observer order above what the data support; the \
         minimum-norm solution was used",
        which,
        listed(&labels)
    ))
}

pub(crate) fn listed(names: &[&str]) -> String {
    if names.len() > 3 {
        format!("{}, ... ({} in all)", names[..3].join(", "), names.len())
    } else {
        names.join(", ")
    }
}
