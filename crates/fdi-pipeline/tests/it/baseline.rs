use fdi_pipeline::{Baseline, Pipeline, PipelineConfig, Progress, Silent, SimulatedSource};
use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};

use std::sync::atomic::{AtomicUsize, Ordering};

fn model() -> Model {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/models/five-dof.toml");
    Model::from_file(path).unwrap()
}

fn simulator(faults: &[&str], samples: usize, dt: f64) -> Simulator {
    let params = SimulationParams {
        dt,
        samples,
        excitation: Excitation::WhiteNoise,
        noise_level: 0.05,
        seed: 2,
    };
    let faults: Vec<Fault> = faults.iter().map(|s| s.parse().unwrap()).collect();
    Simulator::new(&model(), &faults, params).unwrap()
}

#[derive(Default)]
struct Counter {
    stages: AtomicUsize,
    steps: AtomicUsize,
}

impl Progress for Counter {
    fn start(&self, _stage: &str, _total: usize) {
        self.stages.fetch_add(1, Ordering::Relaxed);
    }
    fn advance(&self) {
        self.steps.fetch_add(1, Ordering::Relaxed);
    }
}

#[test]
fn a_stored_baseline_gives_the_same_diagnosis() {
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    let healthy = simulator(&[], 2000, 0.02);
    let progress = Counter::default();
    let baseline = pipeline
        .baseline(&SimulatedSource::new(&healthy, 0, 30), &progress)
        .unwrap();
    // Sizes (one step), Markov parameters, ERA, alignment (one step per test each), then the
    // statistics.
    assert_eq!(progress.stages.load(Ordering::Relaxed), 5);
    assert_eq!(progress.steps.load(Ordering::Relaxed), 92);
    assert_eq!(
        baseline.order, 10,
        "the automatic order of the 5-DOF system"
    );
    assert_eq!(baseline.reference_frequencies_hz.len(), 5);
    let text = serde_json::to_string(&baseline).unwrap();
    let stored: Baseline = serde_json::from_str(&text).unwrap();
    let faulty = simulator(&["sensor:3:gain=0.2"], 2000, 0.02);
    let current = SimulatedSource::new(&faulty, 100, 30);
    let direct = pipeline.diagnose(&baseline, &current, &Silent).unwrap();
    let reloaded = pipeline.diagnose(&stored, &current, &Silent).unwrap();
    assert_eq!(direct.diagnosis.class, fdi_expert::Class::Sensor);
    assert_eq!(direct.diagnosis.sensor, Some(2));
    assert_eq!(
        serde_json::to_string(&direct.comparison).unwrap(),
        serde_json::to_string(&reloaded.comparison).unwrap()
    );
}

#[test]
fn mismatched_current_data_are_rejected() {
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    let healthy = simulator(&[], 2000, 0.02);
    let baseline = pipeline
        .baseline(&SimulatedSource::new(&healthy, 0, 20), &Silent)
        .unwrap();
    // The error of diagnosing five tests of `current`, from stream `first` on.
    let refused = |baseline: &Baseline, current: &Simulator, first| {
        let current = SimulatedSource::new(current, first, 5);
        pipeline.diagnose(baseline, &current, &Silent).unwrap_err()
    };
    let err = refused(&baseline, &simulator(&[], 2000, 0.01), 0);
    assert!(
        matches!(
            &err,
            fdi_pipeline::PipelineError::IntervalMismatch { expected, found, name }
                if *expected == 0.02 && *found == 0.01 && name == "test 1"
        ),
        "{err}"
    );
    let mut old = baseline.clone();
    old.format_version = 0;
    let err = refused(&old, &healthy, 50);
    assert!(
        matches!(
            &err,
            fdi_pipeline::PipelineError::InconsistentBaseline {
                part: fdi_pipeline::BaselinePart::Format,
                detail
            } if detail.contains("format version 0")
        ),
        "{err}"
    );
    let mut edited = baseline.clone();
    edited.statistics.slots[0].pop();
    assert!(matches!(
        edited.check().unwrap_err(),
        fdi_pipeline::PipelineError::InconsistentBaseline {
            part: fdi_pipeline::BaselinePart::SlotModels,
            ..
        }
    ));
    let mut edited = baseline.clone();
    edited.reference.a[(0, 0)] = f64::NAN;
    assert!(edited.check().is_err());
    assert!(baseline.check().is_ok());
    let err = pipeline
        .baseline(&SimulatedSource::new(&healthy, 0, 2), &Silent)
        .unwrap_err();
    assert!(
        matches!(
            err,
            fdi_pipeline::PipelineError::TooFewRealizations { found: 2 }
        ),
        "{err}"
    );
    let short = simulator(&[], 10, 0.02);
    let err = pipeline
        .baseline(&SimulatedSource::new(&short, 0, 5), &Silent)
        .unwrap_err();
    assert!(err.to_string().starts_with("healthy test 1:"), "{err}");
}
