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

use crate::error::{PipelineError, RecordProblem, Result};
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
    /// The poles of every order around the chosen one, read from the same Hankel SVD.
    pub stabilisation: fdi_era::StabilisationDiagram,
    /// What could make the result wrong: unstable modes, or negative damping.
    pub warnings: Vec<String>,
}

impl crate::PipelineConfig {
    /// The settings one record is identified with on its own (`fdi identify`, `fdi.identify`
    /// in Python): the defaults with the order, observer order and Hankel size given, and the
    /// Markov parameters read from the response when the record is an impulse test.
    pub fn for_record(
        record: &TestRecord,
        order: Option<usize>,
        observer_order: Option<usize>,
        hankel: Option<(usize, usize)>,
    ) -> Self {
        let mut config = Self::default();
        let id = &mut config.identification;
        id.order = order;
        id.observer_order = observer_order;
        if let Some((alpha, beta)) = hankel {
            id.alpha = Some(alpha);
            id.beta = Some(beta);
        }
        if record.is_impulse() {
            id.markov = MarkovMethod::Impulse;
        }
        config
    }
}

impl Pipeline {
    /// Identifies one test record on its own.
    pub fn identify(&self, record: &TestRecord) -> Result<Identification> {
        let _seq = crate::SequentialFaer::new();
        // The sizing names its tests "healthy test N"; here there is one record, not a set.
        let sizes = self
            .choose_sizes(&vec![record.clone()])
            .map_err(|e| match e {
                PipelineError::Record { problem, .. } => PipelineError::Single {
                    problem: match problem {
                        // One record is not a baseline: the channel error on its own.
                        RecordProblem::HealthyChannel { error } => RecordProblem::Era(error),
                        other => other,
                    },
                },
                PipelineError::HankelTooLong {
                    alpha,
                    beta,
                    stride,
                    needed,
                    samples,
                    hint,
                    ..
                } => PipelineError::HankelTooLong {
                    alpha,
                    beta,
                    stride,
                    needed,
                    samples,
                    name: "the record".into(),
                    hint,
                },
                other => other,
            })?;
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
                            let scale = block_noise_scale(NOISE_SEGMENTS);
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
        let era = sizes.hankel.era(selection).check()?;
        let hankel = era.decompose(&markov)?;
        let realization = hankel.realize(era.order(&hankel)?)?;
        let stabilisation = self.stabilisation.diagram(&hankel, realization.order());
        let modes = realization.modes()?;
        let warnings = unphysical_modes(&modes);
        Ok(Identification {
            sizes,
            source,
            order_rule,
            realization,
            modes,
            stabilisation,
            warnings,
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

/// The factor from the RMS deviation of `blocks` equal blocks' estimates from the whole
/// record's to the whole record's own noise: a block holds 1/K of the data, so its deviation
/// from the whole has K - 1 times the whole's variance.
fn block_noise_scale(blocks: usize) -> f64 {
    1.0 / (blocks.saturating_sub(1).max(1) as f64).sqrt()
}

/// A warning for each mode a structure at rest cannot have: one that grows (a pole on or
/// outside the unit circle, which is negative damping). A record too short for its sizes, or
/// an order too high, gives them.
fn unphysical_modes(modes: &[Mode]) -> Vec<String> {
    modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.stable)
        .map(|(k, m)| {
            format!(
                "mode {} ({:.4} Hz) grows (damping {:.1} %): no structure at rest has it; the \
                 record may be too short or the order too high, so treat the result with care",
                k + 1,
                m.frequency_hz,
                100.0 * m.damping_ratio
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use faer::Mat;
    use fdi_era::Realization;

    /// The modes of two 2 x 2 rotation blocks with radii `r1` and `r2` (r > 1 grows).
    fn modes(r1: f64, r2: f64) -> Vec<fdi_era::Mode> {
        let block = |r: f64, angle: f64| [r * angle.cos(), -r * angle.sin(), r * angle.sin()];
        let (p, q) = (block(r1, 0.3), block(r2, 0.9));
        let a = Mat::from_fn(4, 4, |i, j| match (i, j) {
            (0, 0) | (1, 1) => p[0],
            (0, 1) => p[1],
            (1, 0) => p[2],
            (2, 2) | (3, 3) => q[0],
            (2, 3) => q[1],
            (3, 2) => q[2],
            _ => 0.0,
        });
        let realization = Realization {
            a,
            b: Mat::from_fn(4, 1, |i, _| 1.0 + i as f64),
            c: Mat::from_fn(1, 4, |_, j| 1.0 - 0.1 * j as f64),
            d: Mat::zeros(1, 1),
            dt: 0.01,
            hankel_singular_values: vec![1.0; 4],
            emac_blocks: None,
        };
        realization.modes().unwrap()
    }

    #[test]
    fn block_deviations_scaled_give_the_whole_records_noise() {
        // Monte Carlo of the closed form: K blocks of n samples of unit-variance noise; the
        // whole record's mean has variance 1/(nK); each block mean's deviation from it, scaled,
        // must have the same.
        let (k, n, trials) = (super::NOISE_SEGMENTS, 50, 4000);
        let mut state = 7u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            // Uniform on [-sqrt 3, sqrt 3): unit variance.
            ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * 3f64.sqrt()
        };
        let (mut whole_var, mut scaled_var) = (0.0, 0.0);
        for _ in 0..trials {
            let means: Vec<f64> = (0..k)
                .map(|_| (0..n).map(|_| uniform()).sum::<f64>() / n as f64)
                .collect();
            let whole = means.iter().sum::<f64>() / k as f64;
            whole_var += whole * whole;
            let dev = means.iter().map(|m| (m - whole).powi(2)).sum::<f64>() / k as f64;
            scaled_var += dev * super::block_noise_scale(k).powi(2);
        }
        let expected = 1.0 / (n * k) as f64;
        // Two estimates of one variance over 4000 trials (sampling error about 2 %; measured
        // 0.5 % and 0.2 % off).
        assert!((whole_var / trials as f64 / expected - 1.0).abs() < 0.06);
        assert!((scaled_var / trials as f64 / expected - 1.0).abs() < 0.06);
        assert_eq!(super::block_noise_scale(4), 1.0 / 3f64.sqrt());
    }

    #[test]
    fn a_growing_mode_is_flagged_and_decaying_ones_are_not() {
        assert!(super::unphysical_modes(&modes(0.99, 0.98)).is_empty());
        let warnings = super::unphysical_modes(&modes(0.99, 1.02));
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        // The growing block turns 0.9 rad per 0.01 s step: 14.32 Hz, the 2nd mode by frequency.
        assert!(
            warnings[0].starts_with("mode 2 (14.3239 Hz) grows (damping -"),
            "{warnings:?}"
        );
    }
}
