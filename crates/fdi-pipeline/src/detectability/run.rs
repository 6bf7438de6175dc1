//! Running a structure's sweep: baselines, current sets in parallel, each judged under every
//! set of thresholds.

use fdi_data::{RecordSource, TestRecord};
use fdi_expert::{Class, Rules, Thresholds};
use fdi_structure::{Fault, Model, SimulationParams, Simulator, StructuralChange};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{
    DetectabilityConfig, Family, Point, PointResult, SiteTally, Tally, current_case, points,
    spread_conditions,
};
use crate::calibration::NullDraw;
use crate::error::{PipelineError, Result, SettingProblem};
use crate::robustness::{RobustnessConfig, StructureSettings, Truth};
use crate::{Baseline, Pipeline, PipelineConfig, Progress, SimulatedSource};

/// Everything one structure gives.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StructureResult {
    /// Its name.
    pub name: String,
    /// The condition swept.
    pub condition: String,
    /// The threshold sets, in the order of every tally.
    pub labels: Vec<String>,
    /// Every point.
    pub points: Vec<PointResult>,
    /// The thresholds of each baseline (outer) under each set (inner); a rate the draws could
    /// not support keeps the paper's, and is `None` here.
    pub thresholds: Vec<Vec<Option<Thresholds>>>,
    /// The rate each baseline's calibrated thresholds give on its own draws.
    pub estimated_rate: Vec<Vec<Option<f64>>>,
    /// The fresh healthy sets, recorded as the baseline, under each set.
    pub healthy: Vec<Tally>,
}

/// What every current set of a structure is run with.
struct Sweep<'a> {
    config: &'a DetectabilityConfig,
    s: &'a StructureSettings,
    model: Model,
    input_noise: f64,
    params: SimulationParams,
    band_top: f64,
    pipeline: Pipeline,
    points: Vec<Point>,
    progress: &'a dyn Progress,
}

/// Runs the sweep of one structure.
pub fn run_structure(
    config: &DetectabilityConfig,
    matrix: &RobustnessConfig,
    s: &StructureSettings,
    progress: &dyn Progress,
) -> Result<StructureResult> {
    sweep_structure(config, matrix, s, progress, &|_| {}, &|_| true)
}

/// The sweep of one structure with its simulation changed by `adjust`, on the points `keep`
/// accepts.
pub(crate) fn sweep_structure(
    config: &DetectabilityConfig,
    matrix: &RobustnessConfig,
    s: &StructureSettings,
    progress: &dyn Progress,
    adjust: &dyn Fn(&mut SimulationParams),
    keep: &dyn Fn(&Point) -> bool,
) -> Result<StructureResult> {
    let model = Model::from_file(&s.model)?;
    let Some(condition) = s.conditions.first() else {
        return Err(PipelineError::Setting {
            key: "condition",
            problem: SettingProblem::AtLeast { min: 1, found: 0 },
        });
    };
    let mut pipeline_config: PipelineConfig = s.pipeline.clone().unwrap_or_default();
    pipeline_config.calibration.false_alarm_rate = Some(config.smallest_rate());
    pipeline_config.calibration.seed = config.seed;
    pipeline_config.calibration.current_tests = Some(config.current_tests);
    let mut params = crate::robustness::simulation(&model, s, condition, matrix)?;
    params.seed = config.seed;
    adjust(&mut params);
    let sweep = Sweep {
        config,
        s,
        band_top: super::band_top(&model, s),
        points: points(config, s, &model)
            .into_iter()
            .filter(|p| keep(p))
            .collect(),
        model,
        input_noise: condition.input_noise,
        params,
        pipeline: Pipeline::new(pipeline_config)?,
        progress,
    };
    let labels = config.threshold_labels();
    let mut out = StructureResult {
        name: s.name.clone(),
        condition: condition.label(),
        points: sweep
            .points
            .iter()
            .map(|p| PointResult {
                structure: s.name.clone(),
                point: p.clone(),
                tallies: vec![Tally::default(); labels.len()],
            })
            .collect(),
        labels,
        thresholds: Vec::new(),
        estimated_rate: Vec::new(),
        healthy: vec![Tally::default(); config.false_alarm_rates.len() + 1],
    };
    for b in 0..config.baselines {
        sweep.run_baseline(b, &mut out)?;
    }
    Ok(out)
}

impl Sweep<'_> {
    fn simulator(
        &self,
        faults: &[Fault],
        p: &SimulationParams,
        amplitude: f64,
    ) -> Result<Simulator> {
        Ok(Simulator::new(&self.model, faults, p.clone())?
            .with_input_noise(self.input_noise)?
            .with_amplitude(amplitude)?)
    }

    /// The baseline of healthy tests recorded over the spread of stiffnesses and amplitudes,
    /// with its threshold sets (streams from `first` on), when a point needs it.
    fn spread_baseline(&self, first: u64) -> Result<Option<(Baseline, Vec<Thresholds>)>> {
        if !self.points.iter().any(|p| p.family == Family::Spread) {
            return Ok(None);
        }
        let simulators = spread_conditions(self.config)
            .into_iter()
            .map(|(scale, amplitude)| {
                let change = StructuralChange::AllStiffness { scale };
                self.simulator(&[Fault::Structural(change)], &self.params, amplitude)
            })
            .collect::<Result<Vec<_>>>()?;
        let source = Cycled {
            simulators: &simulators,
            first,
            count: self.config.healthy_tests,
        };
        let baseline = self.pipeline.baseline(&source, self.progress)?;
        let (sets, _, _) = self.threshold_sets(&baseline);
        Ok(Some((baseline, sets)))
    }

    /// The paper's thresholds and those calibrated on `baseline` to each rate (the paper's
    /// where the draws do not support a rate, with `None` in the record).
    fn threshold_sets(
        &self,
        baseline: &Baseline,
    ) -> (Vec<Thresholds>, Vec<Option<Thresholds>>, Vec<Option<f64>>) {
        let configured = &self.pipeline.config().thresholds;
        let rules = self.pipeline.config().rules;
        let mut sets = vec![Thresholds::default()];
        let (mut record, mut rates) = (vec![Some(Thresholds::default())], vec![None]);
        for &p in &self.config.false_alarm_rates {
            let c = baseline
                .calibration
                .calibrate_to(rules, configured, p, Some(self.config.current_tests))
                .ok();
            sets.push(
                c.as_ref()
                    .map_or_else(Thresholds::default, |c| c.thresholds.clone()),
            );
            record.push(c.as_ref().map(|c| c.thresholds.clone()));
            rates.push(c.map(|c| c.rate));
        }
        (sets, record, rates)
    }

    /// Baseline `b` from its own streams, then every point's current sets and the fresh
    /// healthy sets against it, each set taking the next streams in point order.
    fn run_baseline(&self, b: usize, out: &mut StructureResult) -> Result<()> {
        let config = self.config;
        let base = 10_000_000 * (b as u64 + 1);
        let healthy = self.simulator(&[], &self.params, 1.0)?;
        let baseline = self.pipeline.baseline(
            &SimulatedSource::new(&healthy, base, config.healthy_tests),
            self.progress,
        )?;
        let (sets, record, rates) = self.threshold_sets(&baseline);
        out.thresholds.push(record);
        out.estimated_rate.push(rates);
        // The spread baseline's streams lie past any this baseline's points could take.
        let spread = self.spread_baseline(base + SPREAD_STREAMS)?;
        let per_baseline = config.repeats.div_ceil(config.baselines);
        let mut stream = base + config.healthy_tests as u64;
        for (point, result) in self.points.iter().zip(out.points.iter_mut()) {
            let mut tests = config.current_tests;
            let sites = point
                .sites
                .iter()
                .map(|site| {
                    let case = current_case(
                        point,
                        site,
                        self.s,
                        &self.params,
                        self.band_top,
                        config.current_tests,
                    );
                    tests = case.tests;
                    let sim = self.simulator(&case.faults, &case.params, case.amplitude)?;
                    Ok((sim, site.truth))
                })
                .collect::<Result<Vec<_>>>()?;
            let (against, against_sets) = match (&spread, point.family) {
                (Some((w, w_sets)), Family::Spread) => (w, w_sets.as_slice()),
                _ => (&baseline, sets.as_slice()),
            };
            let judged = self.judge_all(
                &sites,
                (against, against_sets),
                stream,
                tests,
                b * per_baseline..(b + 1) * per_baseline,
            );
            stream += (per_baseline * tests) as u64;
            for (site, j) in &judged {
                add_all(&mut result.tallies, j.as_deref(), *site, sites.len());
            }
        }
        let sets_per_baseline = config.healthy_sets.div_ceil(config.baselines);
        let tests = config.current_tests;
        let judged = self.judge_all(
            &[(healthy, Truth::Healthy)],
            (&baseline, &sets),
            stream,
            tests,
            b * sets_per_baseline..(b + 1) * sets_per_baseline,
        );
        for (site, j) in &judged {
            add_all(&mut out.healthy, j.as_deref(), *site, 1);
        }
        Ok(())
    }

    /// The current sets numbered `numbers` (over every baseline) of `tests` tests each, from
    /// stream `first` on, in parallel and in order: set k from the simulator of site k modulo
    /// their number, judged against `against` under each of its thresholds. Each comes with its
    /// site.
    fn judge_all(
        &self,
        sites: &[(Simulator, Truth)],
        against: (&Baseline, &[Thresholds]),
        first: u64,
        tests: usize,
        numbers: std::ops::Range<usize>,
    ) -> Vec<(usize, Option<Vec<Verdict>>)> {
        let start = numbers.start;
        numbers
            .into_par_iter()
            .map(|k| {
                let site = super::site_index(k, sites.len());
                let (sim, truth) = &sites[site];
                let stream = first + ((k - start) * tests) as u64;
                let source = SimulatedSource::new(sim, stream, tests);
                let verdicts = judge(
                    &self.pipeline,
                    against.0,
                    &source,
                    against.1,
                    *truth,
                    self.progress,
                );
                (site, verdicts)
            })
            .collect()
    }
}

/// Offset of the spread baseline's streams from its baseline's first.
const SPREAD_STREAMS: u64 = 5_000_000;

/// Test `k` of `first..first + count`, from simulator `k` modulo their number: healthy tests
/// recorded in turn under each of several conditions.
struct Cycled<'a> {
    simulators: &'a [Simulator],
    first: u64,
    count: usize,
}

impl RecordSource for Cycled<'_> {
    fn len(&self) -> usize {
        self.count
    }
    fn load(&self, index: usize) -> fdi_data::Result<TestRecord> {
        let sim = &self.simulators[index % self.simulators.len()];
        Ok(sim.simulate(self.first + index as u64))
    }
}

/// Counts one set's verdicts, from site `site` of `sites`, under every set of thresholds.
fn add_all(tallies: &mut [Tally], verdicts: Option<&[Verdict]>, site: usize, sites: usize) {
    for (k, t) in tallies.iter_mut().enumerate() {
        t.add(verdicts.map(|v| &v[k]), site, sites);
    }
}

/// One diagnosis under one set of thresholds.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Verdict {
    detected: bool,
    right: bool,
    score: f64,
}

impl Tally {
    /// Counts one verdict (`None`: the run ended in an error) from site `site` of `sites`.
    fn add(&mut self, v: Option<&Verdict>, site: usize, sites: usize) {
        if self.by_site.len() < sites {
            self.by_site.resize(sites, SiteTally::default());
        }
        let at = &mut self.by_site[site];
        self.trials += 1;
        at.trials += 1;
        match v {
            Some(v) => {
                self.detected += usize::from(v.detected);
                self.right += usize::from(v.right);
                at.detected += usize::from(v.detected);
                at.right += usize::from(v.right);
                self.scores.push(v.score);
            }
            None => self.errors += 1,
        }
    }
}

/// Diagnoses one current set, and classifies its coefficients and evidence under every set of
/// thresholds; `None` when the diagnosis ends in an error.
fn judge(
    pipeline: &Pipeline,
    baseline: &Baseline,
    source: &SimulatedSource<'_>,
    sets: &[Thresholds],
    truth: Truth,
    progress: &dyn Progress,
) -> Option<Vec<Verdict>> {
    let report = pipeline.diagnose(baseline, source, progress).ok()?;
    let rules: Rules = report.config.rules;
    let coefficients = &report.comparison.coefficients;
    let draw = NullDraw::of(coefficients, &report.evidence);
    sets.iter()
        .map(|t| {
            let d = rules.diagnose(coefficients, &report.evidence, t).ok()?;
            Some(Verdict {
                detected: d.class != Class::Healthy,
                right: truth.matches(&d),
                score: draw.score(rules, t),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{Tally, Verdict, add_all};

    #[test]
    fn each_set_is_counted_at_its_site_and_in_the_whole() {
        let hit = Verdict {
            detected: true,
            right: true,
            score: 2.0,
        };
        let miss = Verdict {
            detected: false,
            right: false,
            score: 0.5,
        };
        // Two threshold sets; sets from sites 0, 2, 2 and an error at site 1, of 3 sites.
        let mut tallies = vec![Tally::default(); 2];
        add_all(&mut tallies, Some(&[hit, miss]), 0, 3);
        add_all(&mut tallies, Some(&[hit, hit]), 2, 3);
        add_all(&mut tallies, Some(&[miss, miss]), 2, 3);
        add_all(&mut tallies, None, 1, 3);
        let first = &tallies[0];
        assert_eq!((first.trials, first.detected, first.right), (4, 2, 2));
        assert_eq!((first.errors, first.scores.len()), (1, 3));
        let sites: Vec<(usize, usize, usize)> = first
            .by_site
            .iter()
            .map(|s| (s.trials, s.detected, s.right))
            .collect();
        assert_eq!(sites, [(1, 1, 1), (1, 0, 0), (2, 1, 1)]);
        let second: Vec<usize> = tallies[1].by_site.iter().map(|s| s.detected).collect();
        assert_eq!(second, [0, 0, 1]);
        assert_eq!(tallies[1].detected, 1);
    }
}
