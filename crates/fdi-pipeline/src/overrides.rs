//! The settings every front end offers on top of a settings file (`fdi baseline --order N`,
//! `fdi.Baseline.from_tests(..., order=N)` in Python), and those a diagnosis may change on a
//! stored baseline: each one given replaces what it names, in one place.

use fdi_expert::{Rules, Thresholds};
use fdi_outlier::StatsPreset;

use crate::error::Result;
use crate::{Baseline, Pipeline, PipelineConfig};

/// Noisy copies of every healthy test (the paper's step 1b, for a baseline of few tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Copies {
    /// Copies of each test.
    pub count: usize,
    /// Their noise, as a fraction of each output's RMS.
    pub noise: f64,
    /// The seed of that noise.
    pub seed: u64,
}

/// Analysis settings given one by one; `None` keeps the setting of the configuration they
/// are applied to.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AnalysisSettings {
    /// Model order.
    pub order: Option<usize>,
    /// Blocks every test is cut into, each its own realization.
    pub segments: Option<usize>,
    /// OKID observer order.
    pub observer_order: Option<usize>,
    /// Hankel block rows and columns (the stride then 1).
    pub hankel: Option<(usize, usize)>,
    /// The statistics preset.
    pub stats: Option<StatsPreset>,
    /// The false-alarm rate the failure test's thresholds are calibrated to.
    pub false_alarm_rate: Option<f64>,
    /// Noisy copies of the healthy tests.
    pub copies: Option<Copies>,
}

impl AnalysisSettings {
    /// `config` with every given setting in place (checked by [`Pipeline::new`]).
    pub fn apply(&self, mut config: PipelineConfig) -> PipelineConfig {
        let id = &mut config.identification;
        if let Some(n) = self.order {
            id.order = Some(n);
        }
        if let Some(p) = self.observer_order {
            id.observer_order = Some(p);
        }
        if let Some((alpha, beta)) = self.hankel {
            id.alpha = Some(alpha);
            id.beta = Some(beta);
            id.stride = None;
        }
        if let Some(k) = self.segments {
            config.preparation.segments = k;
        }
        if let Some(preset) = self.stats {
            config.statistics = preset.params();
        }
        if let Some(p) = self.false_alarm_rate {
            config.calibration.false_alarm_rate = Some(p);
        }
        if let Some(copies) = self.copies {
            config.preparation.augment = copies.count;
            config.preparation.augment_noise = copies.noise;
            config.preparation.seed = copies.seed;
        }
        config
    }
}

impl Baseline {
    /// The pipeline that diagnoses current tests against this baseline: its own settings, with
    /// other decision thresholds or rules if given (everything else is fixed by the baseline).
    pub fn diagnosis_pipeline(
        &self,
        thresholds: Option<Thresholds>,
        rules: Option<Rules>,
    ) -> Result<Pipeline> {
        let mut config = self.config.clone();
        if let Some(t) = thresholds {
            config.thresholds = t;
        }
        if let Some(r) = rules {
            config.rules = r;
        }
        Pipeline::new(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_given_settings_change() {
        let base = PipelineConfig::default();
        assert_eq!(AnalysisSettings::default().apply(base.clone()), base);
        let mut fixed = base.clone();
        fixed.identification.stride = Some(3);
        let settings = AnalysisSettings {
            order: Some(8),
            hankel: Some((20, 30)),
            copies: Some(Copies {
                count: 5,
                noise: 0.02,
                seed: 9,
            }),
            ..AnalysisSettings::default()
        };
        let config = settings.apply(fixed);
        let id = &config.identification;
        assert_eq!(
            (id.order, id.alpha, id.beta, id.stride),
            (Some(8), Some(20), Some(30), None)
        );
        let prep = &config.preparation;
        assert_eq!((prep.augment, prep.augment_noise, prep.seed), (5, 0.02, 9));
        assert_eq!(config.statistics, base.statistics);
        assert_eq!(id.observer_order, None);
    }
}
