//! One test identified on its own (`fdi identify`), by the rules a baseline uses.
//!
//! The observer order, the decimation and the Hankel size come from [`Pipeline::choose_sizes`]
//! on the one record. The order follows the noise rule of [`crate::noise`]: with no other tests
//! to measure one test's noise, the record is cut into [`NOISE_SEGMENTS`] blocks, and each
//! block's deviation from the whole, scaled by 1/sqrt(K - 1), stands for the whole record's
//! noise. An impulse record (whose blocks hold no pulse) or a record too short to cut falls
//! back to the largest drop of the Hankel singular values, and says so.

use fdi_data::TestRecord;
use fdi_era::{MarkovParameters, Mode, OrderSelection, Realization, Record};

use crate::error::Result;
use crate::noise::{OrderRule, noise_order};
use crate::sizes::Sizes;
use crate::{MarkovMethod, Pipeline};

/// Blocks a single record is cut into to measure its noise.
pub const NOISE_SEGMENTS: usize = 4;

/// Where a single test's Markov parameters came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarkovSource {
    /// Read from an impulse response.
    Impulse,
    /// OKID.
    Okid {
        /// Condition number of the regression.
        condition: f64,
        /// `Some((rank, unknowns))` when the regression had no unique solution.
        deficient: Option<(usize, usize)>,
    },
}

/// One test's realization, and how each of its sizes was chosen.
#[derive(Debug, Clone)]
pub struct Identification {
    /// Observer order, Hankel size and decimation.
    pub sizes: Sizes,
    /// How the Markov parameters were obtained.
    pub source: MarkovSource,
    /// How the order was chosen.
    pub order_rule: OrderRule,
    /// The realization (at the decimated interval).
    pub realization: Realization,
    /// Its modes.
    pub modes: Vec<Mode>,
}

impl Pipeline {
    /// Identifies one test record on its own.
    pub fn identify(&self, record: &TestRecord) -> Result<Identification> {
        let _seq = crate::SequentialFaer::new();
        let sizes = self.choose_sizes(&vec![record.clone()])?;
        let prepared = sizes.decimated(record);
        sizes.check_record(
            prepared.samples(),
            prepared.outputs.ncols(),
            prepared.inputs.ncols(),
            "the record",
        )?;
        let (markov, source) = self.single_markov(&sizes, &prepared)?;
        let outputs = markov.n_outputs();
        let (selection, order_rule) =
            match self.config.reference_order(sizes.observer_order, outputs) {
                OrderSelection::LargestGap { max, even } => {
                    let limit = sizes.order_limit(max, outputs, markov.n_inputs());
                    match self.segment_markovs(&sizes, &prepared) {
                        Some(blocks) => {
                            let blocks: Vec<&MarkovParameters> = blocks.iter().collect();
                            let scale = 1.0 / ((NOISE_SEGMENTS - 1) as f64).sqrt();
                            let order = noise_order(&blocks, &markov, sizes.hankel, limit, scale)?;
                            (OrderSelection::Fixed(order), OrderRule::NoiseMargin)
                        }
                        None => (
                            OrderSelection::LargestGap { even, max },
                            OrderRule::LargestGap,
                        ),
                    }
                }
                fixed => (fixed, OrderRule::Configured),
            };
        let realization = sizes.hankel.era(selection).check()?.realize(&markov)?;
        let modes = realization.modes()?;
        Ok(Identification {
            sizes,
            source,
            order_rule,
            realization,
            modes,
        })
    }

    /// The Markov parameters of the (decimated) record.
    fn single_markov(
        &self,
        sizes: &Sizes,
        prepared: &TestRecord,
    ) -> Result<(MarkovParameters, MarkovSource)> {
        let record = Record::new(
            prepared.dt,
            prepared.inputs.as_ref(),
            prepared.outputs.as_ref(),
        )?;
        let count = sizes.markov_count();
        let Some(p) = sizes.observer_order else {
            let markov =
                MarkovParameters::from_impulse_records(std::slice::from_ref(&record), count)?;
            return Ok((markov, MarkovSource::Impulse));
        };
        let estimate = self.config.okid(Some(p), count)?.estimate(&record)?;
        let source = MarkovSource::Okid {
            condition: estimate.condition,
            deficient: estimate.deficient_rank.map(|r| (r, estimate.unknowns)),
        };
        Ok((estimate.markov, source))
    }

    /// The Markov parameters of each of [`NOISE_SEGMENTS`] blocks of the record, with the
    /// record's observer order; `None` for impulse records or when a block is too short for a
    /// unique regression.
    fn segment_markovs(
        &self,
        sizes: &Sizes,
        prepared: &TestRecord,
    ) -> Option<Vec<MarkovParameters>> {
        if self.config.identification.markov == MarkovMethod::Impulse {
            return None;
        }
        let p = sizes.observer_order?;
        let okid = self.config.okid(Some(p), sizes.markov_count()).ok()?;
        let blocks = crate::prepare::expand(prepared, 0, NOISE_SEGMENTS, 0, 0.0, 0).ok()?;
        blocks
            .iter()
            .map(|b| {
                let record = Record::new(b.dt, b.inputs.as_ref(), b.outputs.as_ref()).ok()?;
                // A rank-deficient block says more about its length than about the noise.
                let e = okid.estimate(&record).ok()?;
                e.deficient_rank.is_none().then_some(e.markov)
            })
            .collect()
    }
}
