//! Benchmarks of the whole pipeline: the Table 2 study (11 scenarios, 1300 realizations) and
//! one baseline of 100 healthy tests. The task `cargo xtask reproduce-table2` prints its own
//! wall time too; this gives a median over repeated runs.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::PathBuf;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use fdi_pipeline::study::{self, StudyConfig};
use fdi_pipeline::{Pipeline, RecordSource, Silent, SimulatedSource};
use fdi_structure::{Excitation, Model, SimulationParams, Simulator};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// White-noise tests of `samples` samples at 50 Hz with 5 % measurement noise, seed 1.
fn white_noise(samples: usize) -> SimulationParams {
    SimulationParams {
        dt: 0.02,
        samples,
        excitation: Excitation::WhiteNoise,
        noise_level: 0.05,
        seed: 1,
    }
}

/// A baseline of `healthy` and the diagnosis of `current` against it, timed together as
/// `fdi diagnose` runs them.
fn bench_diagnose(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    pipeline: &Pipeline,
    [healthy, current]: [&dyn RecordSource; 2],
) {
    group.bench_function(name, |b| {
        b.iter(|| {
            let baseline = pipeline.baseline(healthy, &Silent).unwrap();
            pipeline.diagnose(&baseline, current, &Silent).unwrap()
        })
    });
}

fn bench(c: &mut Criterion) {
    let config = StudyConfig::from_file(&fixtures().join("table2.toml")).unwrap();
    let mut group = c.benchmark_group("pipeline");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(12));
    group.bench_function("table2/11-scenarios/1300-realizations", |b| {
        b.iter(|| study::run(&config, 1, &Silent).unwrap())
    });
    let model = Model::from_file(fixtures().join("models/five-dof.toml")).unwrap();
    let healthy = Simulator::new(&model, &[], white_noise(2000)).unwrap();
    let pipeline = Pipeline::new(config.pipeline.clone()).unwrap();
    group.bench_function("baseline/100-tests/2000x3x5", |b| {
        b.iter(|| {
            pipeline
                .baseline(&SimulatedSource::new(&healthy, 0, 100), &Silent)
                .unwrap()
        })
    });
    // The performance target of `fdi diagnose`: 20 healthy and 20 current tests of 4000
    // samples, 3 inputs, 12 accelerometers, order 24 (records in memory).
    let plate = Model::from_file(fixtures().join("models/foundation-chain-12.toml")).unwrap();
    let params = white_noise(4000);
    let healthy: Vec<_> = Simulator::new(&plate, &[], params.clone())
        .unwrap()
        .simulate_batch(0, 20);
    let faults = ["sensor:7:gain=0.2".parse().unwrap()];
    let current: Vec<_> = Simulator::new(&plate, &faults, SimulationParams { seed: 2, ..params })
        .unwrap()
        .simulate_batch(0, 20);
    let mut config = fdi_pipeline::PipelineConfig::default();
    config.identification.order = Some(24);
    let pipeline = Pipeline::new(config).unwrap();
    let name = "diagnose/foundation-chain-12/20+20/4000x3x12/order24";
    bench_diagnose(&mut group, name, &pipeline, [&healthy, &current]);
    // What choosing the observer order, the decimation and the Hankel size costs: the sizing
    // alone, and the whole run with the sizes it chooses given instead.
    group.bench_function("sizes/foundation-chain-12/4000x3x12", |b| {
        b.iter(|| pipeline.choose_sizes(&healthy).unwrap())
    });
    let sizes = pipeline.choose_sizes(&healthy).unwrap();
    let mut fixed = fdi_pipeline::PipelineConfig::default();
    fixed.identification.order = Some(24);
    fixed.identification.observer_order = sizes.observer_order;
    fixed.identification.alpha = Some(sizes.hankel.alpha);
    fixed.identification.beta = Some(sizes.hankel.beta);
    fixed.identification.stride = Some(sizes.hankel.stride);
    fixed.preparation.decimation = Some(sizes.decimation);
    let fixed = Pipeline::new(fixed).unwrap();
    let name = "diagnose/foundation-chain-12/20+20/4000x3x12/order24/sizes-given";
    bench_diagnose(&mut group, name, &fixed, [&healthy, &current]);
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
