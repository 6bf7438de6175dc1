//! Operational variability: healthy tests recorded over a temperature-like spread of stiffness.

use fdi_data::TestRecord;
use fdi_expert::Class;
use fdi_pipeline::{Pipeline, PipelineConfig, Silent};
use fdi_structure::{Fault, Simulator, StructuralChange};

fn simulator(scale: f64) -> Simulator {
    let change = Fault::Structural(StructuralChange::AllStiffness { scale });
    crate::common::five_dof(&[change], 23)
}

/// Tests `first..first + count`, test k at the stiffness scale `scales[k % len]`.
fn records(scales: &[f64], first: u64, count: usize) -> Vec<TestRecord> {
    let sims: Vec<Simulator> = scales.iter().map(|&s| simulator(s)).collect();
    (0..count)
        .map(|k| sims[k % sims.len()].simulate(first + k as u64))
        .collect()
}

#[test]
fn a_drift_inside_the_baselines_spread_is_healthy_and_one_outside_it_is_structural() {
    // Healthy tests over stiffnesses 0.99 to 1.01 (frequencies +-0.5 %).
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    let spread = [0.99, 0.995, 1.0, 1.005, 1.01];
    let baseline = pipeline
        .baseline(&records(&spread, 0, 20), &Silent)
        .unwrap();
    // Five current sets of 5 tests, all recorded at +0.6 % (one session each, inside the
    // spread): each mean lies off the healthy mean by far more than the two sets' noise, but
    // not by more than the healthy sessions' own spread.
    for set in 0..5 {
        let current = records(&[1.006], 1000 + 10 * set, 5);
        let report = pipeline.diagnose(&baseline, &current, &Silent).unwrap();
        assert_eq!(report.diagnosis.class, Class::Healthy, "set {set}");
        let misfit = report.evidence.misfit_chg.unwrap();
        assert!(misfit < 3.0, "set {set}: misfit_chg {misfit}");
    }
    // +3 %, three times the spread: a change the baseline has never seen.
    let current = records(&[1.03], 2000, 5);
    let report = pipeline.diagnose(&baseline, &current, &Silent).unwrap();
    assert_eq!(report.diagnosis.class, Class::Structural);
}
