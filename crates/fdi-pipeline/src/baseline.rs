//! The healthy side of a diagnosis, computed once and stored.

use faer::Mat;
use fdi_era::Realization;
use serde::{Deserialize, Serialize};

use crate::error::{BaselinePart, PipelineError, Result};
use crate::gains::GainBaseline;
use crate::sizes::Sizes;
use crate::{BASELINE_FORMAT_VERSION, PipelineConfig};

/// Everything the healthy tests determine, reusable for any number of diagnoses.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    pub order_rule: crate::OrderRule,
    /// The reference realization (ERA coordinates).
    pub reference: Realization,
    /// Damped frequencies of the reference's oscillatory modes (Hz).
    pub reference_frequencies_hz: Vec<f64>,
    /// Per-slot statistics and healthy discordances.
    pub statistics: fdi_outlier::Baseline,
    /// The observer order and Hankel size every test is identified with.
    pub sizes: Sizes,
    /// The healthy gains of every output and input and their scatter.
    pub gains: GainBaseline,
    /// The healthy zeros (mean and drift) of every output and their scatter.
    pub zeros: crate::zeros::ZeroBaseline,
    /// Mean autocorrelation of each input over the healthy tests (lags + 1 x inputs).
    #[serde(with = "fdi_era::serde_mat")]
    pub input_autocorrelation: Mat<f64>,
    /// Power spectral density of each input at each compared reference mode:
    /// `input_psd[mode][input]`.
    pub input_psd: Vec<Vec<f64>>,
    /// What the user should know about the baseline (an order at the observer's limit, a
    /// rank-deficient regression).
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Condition number of each healthy alignment.
    pub conditions: Vec<f64>,
    /// Number of healthy realizations (tests times segments times copies).
    pub tests: usize,
    /// The false-alarm draws of resampled healthy sets, and the calibrated thresholds.
    pub calibration: crate::Calibration,
    /// The stabilisation diagram of the reference's Markov parameters (`None` in a baseline
    /// written before it was kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stabilisation: Option<fdi_era::StabilisationDiagram>,
}

impl Baseline {
    /// Checks that a baseline read from a file is consistent with itself, so that a truncated
    /// or hand-edited file gives an error here rather than nonsense later.
    pub fn check(&self) -> Result<()> {
        self.check_consistent()
            .map_err(|(part, detail)| PipelineError::InconsistentBaseline { part, detail })?;
        self.statistics.params.check()?;
        Ok(())
    }

    /// The first inconsistency among the stored fields, unprefixed; always checked in the same
    /// order (format, reference, slot models, summary shapes, gains, summary values) so that
    /// one file always gives one message.
    fn check_consistent(&self) -> std::result::Result<(), (BaselinePart, String)> {
        let at = |part| move |detail| (part, detail);
        if self.format_version != BASELINE_FORMAT_VERSION {
            return Err((
                BaselinePart::Format,
                format!(
                    "format version {}, this program reads version {}",
                    self.format_version, BASELINE_FORMAT_VERSION
                ),
            ));
        }
        self.check_reference()
            .map_err(at(BaselinePart::Reference))?;
        self.check_slot_models()
            .map_err(at(BaselinePart::SlotModels))?;
        self.check_summary_shapes()
            .map_err(at(BaselinePart::Shapes))?;
        self.gains
            .check(self.outputs, self.inputs, self.sizes.markov_count())
            .map_err(at(BaselinePart::Gains))?;
        self.zeros
            .check(self.outputs)
            .map_err(|d| (BaselinePart::Zeros, d.to_string()))?;
        self.check_summaries_finite()
            .map_err(at(BaselinePart::Values))?;
        self.check_ranges().map_err(at(BaselinePart::Ranges))?;
        self.check_stabilisation()
            .map_err(at(BaselinePart::Stabilisation))
    }

    /// The stabilisation diagram, if kept, marks the baseline's order and holds real poles.
    fn check_stabilisation(&self) -> std::result::Result<(), String> {
        let Some(diagram) = &self.stabilisation else {
            return Ok(());
        };
        if diagram.chosen_order != self.order {
            return Err(format!(
                "the stabilisation diagram marks order {}, the baseline's order is {}",
                diagram.chosen_order, self.order
            ));
        }
        diagram.check()
    }

    /// Values that are finite but impossible: fewer than 3 realizations, a frequency that is
    /// not positive, a shrinkage outside [0, 1], a healthy discordance above the cap (1e100) or a
    /// negative one, a condition number below 1.
    fn check_ranges(&self) -> std::result::Result<(), String> {
        let st = &self.statistics;
        // Realizations set aside as unalignable leave fewer discordances than realizations.
        if st.healthy.len() < fdi_outlier::MIN_HEALTHY || st.healthy.len() > self.tests {
            return Err(format!(
                "{} healthy realizations stated, {} with discordances (at least {} are needed, \
                 and no more than the realizations)",
                self.tests,
                st.healthy.len(),
                fdi_outlier::MIN_HEALTHY
            ));
        }
        if self.reference_frequencies_hz.iter().any(|f| *f <= 0.0)
            || st
                .healthy_frequencies
                .iter()
                .flatten()
                .flatten()
                .any(|f| *f <= 0.0)
        {
            return Err("a frequency that is not positive".into());
        }
        if st
            .slots
            .iter()
            .flatten()
            .flatten()
            .any(|m| !(0.0..=1.0).contains(&m.shrinkage))
        {
            return Err("a shrinkage intensity outside [0, 1]".into());
        }
        let groups = [&st.healthy.a, &st.healthy.b, &st.healthy.c];
        let discordances = groups
            .into_iter()
            .flatten()
            .flatten()
            .copied()
            .chain(st.healthy.f.iter().flatten().flatten().copied());
        if discordances
            .into_iter()
            .any(|d| !(0.0..=fdi_outlier::DISCORDANCE_CAP).contains(&d))
        {
            return Err(format!(
                "a healthy discordance that is negative or above the cap {}",
                fdi_vocab::Number(fdi_outlier::DISCORDANCE_CAP)
            ));
        }
        if self.conditions.iter().any(|c| *c < 1.0) || st.healthy_c_norms.iter().any(|c| *c < 0.0) {
            return Err("a condition number below 1 or a negative norm".into());
        }
        Ok(())
    }

    /// Slots of each group of the statistics (A, B, C, frequencies) and the variables of each
    /// slot's model.
    fn slot_counts(&self) -> ([usize; 4], [usize; 4]) {
        let modes = self.reference_frequencies_hz.len();
        (
            [self.order, self.inputs, self.outputs, modes],
            [self.order, self.order, self.order, 1],
        )
    }

    /// The reference realization's shapes against the stated order and channels, its sample
    /// interval against the baseline's, and its finiteness.
    fn check_reference(&self) -> std::result::Result<(), String> {
        let r = &self.reference;
        if (r.order(), r.n_inputs(), r.n_outputs()) != (self.order, self.inputs, self.outputs)
            || r.a.ncols() != self.order
            || r.d.nrows() != self.outputs
            || r.d.ncols() != self.inputs
        {
            return Err(
                "the reference realization does not match the stated order and channels".into(),
            );
        }
        let step = self.dt * self.sizes.decimation.max(1) as f64;
        if !(self.dt.is_finite() && self.dt > 0.0 && crate::same_interval(r.dt, step)) {
            return Err(format!("sample interval {}", self.dt));
        }
        if !(r.a.is_all_finite()
            && r.b.is_all_finite()
            && r.c.is_all_finite()
            && r.d.is_all_finite())
        {
            return Err("the reference realization holds non-finite values".into());
        }
        Ok(())
    }

    /// The statistics' shape and every slot model: sizes that agree, kept variables that
    /// exist, finite values and a factor with a positive diagonal.
    fn check_slot_models(&self) -> std::result::Result<(), String> {
        let st = &self.statistics;
        let modes = self.reference_frequencies_hz.len();
        if st.shape != (self.order, self.inputs, self.outputs, modes) {
            return Err(format!("statistics of shape {:?}", st.shape));
        }
        let (slots, variables) = self.slot_counts();
        for g in 0..4 {
            if st.slots[g].len() != slots[g] {
                return Err(format!(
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
                    return Err("a slot model is malformed".into());
                }
            }
        }
        Ok(())
    }

    /// The healthy discordances (finite, one per slot and realization) and the lengths of the
    /// other healthy summaries.
    fn check_summary_shapes(&self) -> std::result::Result<(), String> {
        let st = &self.statistics;
        let modes = self.reference_frequencies_hz.len();
        let (slots, _) = self.slot_counts();
        let n = st.healthy.len();
        let groups = [&st.healthy.a, &st.healthy.b, &st.healthy.c];
        for (g, group) in groups.iter().enumerate() {
            if group.len() != slots[g]
                || group
                    .iter()
                    .any(|v| v.len() != n || v.iter().any(|x| !x.is_finite()))
            {
                return Err("healthy discordances of the wrong shape".into());
            }
        }
        if st.healthy.f.len() != modes
            || st.healthy.f.iter().any(|v| v.len() != n)
            || st.healthy_frequencies.len() != modes
            || st.healthy_frequencies.iter().any(|v| v.len() != n)
            || st.healthy_c_norms.len() != n
            || self.input_psd.len() != modes
            || self.input_psd.iter().any(|v| v.len() != self.inputs)
            || self.input_autocorrelation.ncols() != self.inputs
            || self.input_autocorrelation.nrows() == 0
        {
            return Err("healthy summaries of the wrong length".into());
        }
        Ok(())
    }

    /// The finiteness of every healthy summary the shapes did not already cover.
    fn check_summaries_finite(&self) -> std::result::Result<(), String> {
        let st = &self.statistics;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&self.reference_frequencies_hz)
            && self.input_psd.iter().all(|v| finite(v))
            && self.input_autocorrelation.is_all_finite()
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
            return Err("non-finite healthy summaries".into());
        }
        Ok(())
    }
}
