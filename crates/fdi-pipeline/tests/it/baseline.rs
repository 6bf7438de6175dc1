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

/// The default pipeline and a healthy simulator of `samples` samples at 50 Hz.
fn default_pipeline(samples: usize) -> (Pipeline, Simulator) {
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    (pipeline, simulator(&[], samples, 0.02))
}

/// The baseline of the first `tests` healthy tests.
fn baseline_of(pipeline: &Pipeline, healthy: &Simulator, tests: usize) -> Baseline {
    pipeline
        .baseline(&SimulatedSource::new(healthy, 0, tests), &Silent)
        .unwrap()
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
    // statistics and the false-alarm resampling (one step each).
    assert_eq!(progress.stages.load(Ordering::Relaxed), 6);
    assert_eq!(progress.steps.load(Ordering::Relaxed), 93);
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
    let (pipeline, healthy) = default_pipeline(2000);
    let baseline = baseline_of(&pipeline, &healthy, 20);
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

/// The first stored value of `rows` (a healthy frequency, a slot model), to edit.
fn first_some<T>(rows: &mut [Vec<Option<T>>]) -> &mut T {
    rows.iter_mut().flatten().flatten().next().unwrap()
}

#[test]
fn impossible_values_in_a_stored_baseline_are_refused_and_the_edges_kept() {
    use fdi_pipeline::{BaselinePart, PipelineError};
    let (pipeline, healthy) = default_pipeline(1000);
    // Three tests, the fewest the statistics accept, make a valid baseline.
    let three = baseline_of(&pipeline, &healthy, 3);
    assert_eq!((three.tests, three.statistics.healthy.len()), (3, 3));
    three.check().unwrap();
    let base = baseline_of(&pipeline, &healthy, 8);
    let cap = fdi_outlier::DISCORDANCE_CAP;
    type Edit = Box<dyn Fn(&mut Baseline)>;
    let refused: Vec<(&str, Edit)> = vec![
        (
            "fewer realizations than discordances",
            Box::new(|b| b.tests -= 1),
        ),
        (
            "a reference frequency of 0 Hz",
            Box::new(|b| b.reference_frequencies_hz[0] = 0.0),
        ),
        (
            "a negative healthy frequency",
            Box::new(|b| *first_some(&mut b.statistics.healthy_frequencies) = -1.0),
        ),
        (
            "shrinkage above 1",
            Box::new(|b| first_some(&mut b.statistics.slots).shrinkage = 1.5),
        ),
        (
            "negative shrinkage",
            Box::new(|b| first_some(&mut b.statistics.slots).shrinkage = -0.1),
        ),
        (
            "a negative discordance",
            Box::new(|b| b.statistics.healthy.a[0][0] = -1.0),
        ),
        (
            "a discordance above the cap",
            Box::new(move |b| b.statistics.healthy.c[0][0] = 2.0 * cap),
        ),
        (
            "a mode discordance above the cap",
            Box::new(move |b| *first_some(&mut b.statistics.healthy.f) = 2.0 * cap),
        ),
        (
            "a condition number below 1",
            Box::new(|b| b.conditions[0] = 0.5),
        ),
        (
            "a negative norm",
            Box::new(|b| b.statistics.healthy_c_norms[0] = -1.0),
        ),
    ];
    for (case, edit) in refused {
        let mut edited = base.clone();
        edit(&mut edited);
        let err = edited.check().unwrap_err();
        assert!(
            matches!(
                err,
                PipelineError::InconsistentBaseline {
                    part: BaselinePart::Ranges,
                    ..
                }
            ),
            "{case}: {err}"
        );
    }
    // The edges of each range are values a baseline may hold.
    let kept: Vec<(&str, Edit)> = vec![
        (
            "shrinkage 0",
            Box::new(|b| first_some(&mut b.statistics.slots).shrinkage = 0.0),
        ),
        (
            "shrinkage 1",
            Box::new(|b| first_some(&mut b.statistics.slots).shrinkage = 1.0),
        ),
        (
            "a discordance of 0",
            Box::new(|b| b.statistics.healthy.a[0][0] = 0.0),
        ),
        (
            "a discordance at the cap",
            Box::new(move |b| b.statistics.healthy.b[0][0] = cap),
        ),
        (
            "a condition number of 1",
            Box::new(|b| b.conditions[0] = 1.0),
        ),
        (
            "a norm of 0",
            Box::new(|b| b.statistics.healthy_c_norms[0] = 0.0),
        ),
    ];
    for (case, edit) in kept {
        let mut edited = base.clone();
        edit(&mut edited);
        assert!(edited.check().is_ok(), "{case}: {:?}", edited.check().err());
    }
}

#[test]
fn the_baseline_keeps_the_stabilisation_diagram_of_its_reference() {
    use fdi_pipeline::{BaselinePart, PipelineError};
    let (pipeline, healthy) = default_pipeline(1000);
    let base = baseline_of(&pipeline, &healthy, 8);
    let diagram = base.stabilisation.as_ref().unwrap();
    assert_eq!(diagram.chosen_order, base.order);
    // At the chosen order, each reference mode is a pole of the diagram at its frequency.
    let row = diagram.row(base.order).unwrap();
    for f in &base.reference_frequencies_hz {
        let nearest = row
            .poles
            .iter()
            .map(|p| (p.frequency_hz - f).abs() / f)
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-9, "{f} Hz: {nearest:e}");
    }
    // The report carries it for the figures.
    let current = SimulatedSource::new(&healthy, 8, 4);
    let report = pipeline.diagnose(&base, &current, &Silent).unwrap();
    assert_eq!(report.stabilisation.as_ref(), Some(diagram));
    // A file without one (written before it was kept) still reads; a contradicting one not.
    let mut old = base.clone();
    old.stabilisation = None;
    old.check().unwrap();
    type Edit = fn(&mut fdi_pipeline::StabilisationDiagram);
    let edits: [(&str, Edit); 3] = [
        ("another order marked", |d| d.chosen_order += 2),
        ("orders out of order", |d| d.rows.swap(0, 1)),
        ("a pole at 0 Hz", |d| d.rows[0].poles[0].frequency_hz = 0.0),
    ];
    for (case, edit) in edits {
        let mut edited = base.clone();
        edit(edited.stabilisation.as_mut().unwrap());
        let err = edited.check().unwrap_err();
        assert!(
            matches!(
                err,
                PipelineError::InconsistentBaseline {
                    part: BaselinePart::Stabilisation,
                    ..
                }
            ),
            "{case}: {err}"
        );
    }
}
