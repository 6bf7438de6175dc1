//! Pipeline settings: one TOML-able struct, validated once into a [`Pipeline`](crate::Pipeline).

use fdi_align::AlignParams;
use fdi_era::{HankelSize, ModeMatching, OkidParams, OkidSolver, OrderSelection, okid_order_limit};
use fdi_expert::{Rules, Thresholds};
use fdi_outlier::StatsParams;
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result, SettingProblem};

/// The most noisy copies of one test (`--augment`).
pub const MAX_COPIES: usize = 1000;

/// The largest copy noise level, as a fraction of each output's RMS.
pub const MAX_COPY_NOISE: f64 = 1.0;

/// Where each test's Markov parameters come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MarkovMethod {
    /// OKID on arbitrary input/output records.
    #[default]
    Okid,
    /// Impulse records: every input a single pulse.
    Impulse,
}

/// Which realization the others are aligned to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum ReferenceChoice {
    /// ERA of the mean of the healthy tests' Markov parameters: the least noisy reference.
    #[default]
    Averaged,
    /// ERA of one healthy test (1-based in files).
    Test(usize),
}

/// Identification settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IdentificationConfig {
    /// Markov parameter source.
    pub markov: MarkovMethod,
    /// OKID observer order (`None`: chosen from the healthy tests by the information criterion
    /// of `fdi_era::scan_observer_order`).
    pub observer_order: Option<usize>,
    /// OKID Tikhonov regularisation.
    pub regularization: f64,
    /// OKID least-squares solver.
    pub solver: OkidSolver,
    /// Hankel block rows (`None`, with `beta`: chosen from the healthy tests by
    /// `fdi_era::choose_hankel`).
    pub alpha: Option<usize>,
    /// Hankel block columns (`None`: as `alpha`).
    pub beta: Option<usize>,
    /// Samples between Hankel blocks when `alpha` is given (default 1).
    pub stride: Option<usize>,
    /// Model order; `None` keeps the reference's Hankel singular directions that stand
    /// 3 times above a single healthy test's noise (`NOISE_MARGIN`), rounded down
    /// to even.
    pub order: Option<usize>,
}

impl Default for IdentificationConfig {
    fn default() -> Self {
        Self {
            markov: MarkovMethod::Okid,
            observer_order: None,
            regularization: 0.0,
            solver: OkidSolver::NormalEquations,
            alpha: None,
            beta: None,
            stride: None,
            order: None,
        }
    }
}

/// How test records become realizations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Preparation {
    /// Cut every test (healthy and current) into this many consecutive blocks of equal length,
    /// each its own realization (the paper's "different time blocks of the same test").
    pub segments: usize,
    /// Replace every healthy test (or block) by this many copies with added output noise (the
    /// paper's step 1b, for a baseline of few tests); 0 keeps the tests as they are.
    pub augment: usize,
    /// Standard deviation of that noise as a fraction of each output's RMS in the copied block.
    pub augment_noise: f64,
    /// Seed of that noise; copy j of block s of test k draws from stream (k S + s) N + j.
    pub seed: u64,
    /// Keep every D-th sample after an anti-alias low-pass filter of inputs and outputs alike
    /// (`None`: D from the healthy tests' excited band, see [`crate::decimation`]; 1: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decimation: Option<usize>,
}

impl Default for Preparation {
    fn default() -> Self {
        Self {
            segments: 1,
            augment: 0,
            augment_noise: 0.0,
            seed: 0,
            decimation: None,
        }
    }
}

/// All pipeline settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PipelineConfig {
    /// Segments and noisy copies.
    pub preparation: Preparation,
    /// Markov parameters and ERA.
    pub identification: IdentificationConfig,
    /// The reference realization.
    pub reference: ReferenceChoice,
    /// Coordinate alignment.
    pub alignment: AlignParams,
    /// Mode pairing for the frequency observations.
    pub matching: ModeMatching,
    /// Discordance statistics.
    pub statistics: StatsParams,
    /// Expert system limits.
    pub thresholds: Thresholds,
    /// Which rules classify (the improved ones by default; `paper` for Fig. 6 exactly).
    pub rules: Rules,
    /// The false-alarm estimate and the calibration of the thresholds to a rate.
    pub calibration: crate::CalibrationSettings,
}

impl PipelineConfig {
    /// Parses settings from TOML (unknown keys are errors).
    pub fn from_toml_str(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| PipelineError::Toml {
            path: None,
            error: fdi_vocab::TomlError::new(text, &e),
        })
    }

    /// Reads a settings file; errors name it.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        Self::from_toml_str(&read_settings(path)?).map_err(|e| match e {
            PipelineError::Toml { error, .. } => PipelineError::Toml {
                path: Some(path.to_path_buf()),
                error,
            },
            other => other,
        })
    }

    /// Checks every range and cross-condition; the thresholds come back checked.
    fn checked(self) -> Result<Self> {
        let id = &self.identification;
        let at_least = |key, min, found: Option<usize>| match found {
            Some(found) if found < min => Err(setting(key, SettingProblem::AtLeast { min, found })),
            _ => Ok(()),
        };
        at_least("alpha", 1, id.alpha)?;
        at_least("beta", 1, id.beta)?;
        at_least("stride", 1, id.stride)?;
        if id.alpha.is_none() && (id.beta.is_some() || id.stride.is_some()) {
            return Err(setting(
                "beta and stride",
                SettingProblem::Needs {
                    other: "alpha",
                    hint: "give alpha (and beta) to fix the Hankel size, or none of them to \
                           choose it from the data",
                },
            ));
        }
        at_least("order", 1, id.order)?;
        let prep = &self.preparation;
        at_least("decimation", 1, prep.decimation)?;
        at_least("segments", 1, Some(prep.segments))?;
        check_copies(prep)?;
        if self.reference == ReferenceChoice::Test(0) {
            return Err(setting(
                "reference",
                SettingProblem::AtLeast { min: 1, found: 0 },
            ));
        }
        self.okid(id.observer_order, 1)?;
        if let Some(size) = self.configured_hankel() {
            size.era(OrderSelection::Fixed(1)).check()?;
            // Even one output and one input could not hold it.
            crate::sizes::check_hankel_memory(size, 1, 1)?;
        }
        self.matching.check()?;
        self.statistics.check()?;
        self.calibration.check()?;
        let thresholds = self.thresholds.clone().check()?;
        Ok(Self { thresholds, ..self })
    }

    /// The Hankel size the settings fix, if they fix one.
    pub fn configured_hankel(&self) -> Option<HankelSize> {
        let id = &self.identification;
        id.alpha.map(|alpha| HankelSize {
            alpha,
            beta: id.beta.unwrap_or(alpha),
            stride: id.stride.unwrap_or(1),
        })
    }

    /// OKID with the given observer order (`None`: chosen per record) and Markov count.
    pub fn okid(&self, observer_order: Option<usize>, count: usize) -> Result<fdi_era::Okid> {
        let id = &self.identification;
        Ok(OkidParams {
            observer_order,
            markov_count: count,
            regularization: id.regularization,
            solver: id.solver,
            target_order: id.order,
        }
        .check()?)
    }

    /// The order selection for the reference: fixed, or the largest even gap below the OKID
    /// rank artefact of an observer of order `observer_order` (none for impulse records).
    pub fn reference_order(&self, observer_order: Option<usize>, outputs: usize) -> OrderSelection {
        match self.identification.order {
            Some(n) => OrderSelection::Fixed(n),
            None => OrderSelection::LargestGap {
                even: true,
                max: observer_order.map(|p| okid_order_limit(p, outputs)),
            },
        }
    }
}

/// The text of a settings file.
pub(crate) fn read_settings(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| PipelineError::Unreadable {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

impl crate::Pipeline {
    /// The pipeline of `config`, once every setting is checked: sizes at least 1, the Hankel
    /// size given whole or not at all, a positive noise level for noisy copies, and valid
    /// OKID, ERA, matching, statistics and threshold settings.
    pub fn new(config: PipelineConfig) -> Result<Self> {
        Ok(Self {
            config: config.checked()?,
            stabilisation: fdi_era::StabilisationParams::default().check()?,
        })
    }

    /// The same pipeline drawing its stabilisation diagrams (of a single test's identification
    /// and of a baseline's reference) with `params`.
    pub fn with_stabilisation(mut self, params: fdi_era::StabilisationParams) -> Result<Self> {
        self.stabilisation = params.check()?;
        Ok(self)
    }
}

fn setting(key: &'static str, problem: SettingProblem) -> PipelineError {
    PipelineError::Setting { key, problem }
}

/// Noisy copies: at most [`MAX_COPIES`], with a noise level in (0, [`MAX_COPY_NOISE`]].
fn check_copies(prep: &Preparation) -> Result<()> {
    let noise = prep.augment_noise;
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(setting(
            "augment_noise",
            SettingProblem::Negative { found: noise },
        ));
    }
    if prep.augment > 0 && noise <= 0.0 {
        return Err(setting(
            "augment_noise",
            SettingProblem::NotPositive { found: noise },
        ));
    }
    if prep.augment > MAX_COPIES {
        return Err(setting(
            "augment",
            SettingProblem::AtMost {
                max: MAX_COPIES,
                found: prep.augment,
                why: "the scatter of the statistics settles long before, and each copy holds a \
                      whole record in memory",
            },
        ));
    }
    if noise > MAX_COPY_NOISE {
        return Err(setting(
            "augment_noise",
            SettingProblem::Above {
                limit: MAX_COPY_NOISE,
                found: noise,
                why: "noise as large as the response itself leaves nothing to identify",
            },
        ));
    }
    Ok(())
}
