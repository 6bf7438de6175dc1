//! Benchmarks of the identification stage: OKID on a 2000-sample record with 3 inputs and 5
//! outputs, and ERA on a 20 x 20 block Hankel matrix (the sizes of the paper's study).
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use fdi_era::{EraParams, MarkovParameters, OkidParams, OkidSolver, OrderSelection, Record};
use fdi_structure::{Excitation, Model, SimulationParams, Simulator, TestRecord};

/// Test `index` (its random stream) of `model`, a fixture, under white noise.
fn test_record(model: &str, samples: usize, index: u64) -> TestRecord {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/models")
        .join(model);
    let model = Model::from_file(path).unwrap();
    let params = SimulationParams {
        dt: 0.02,
        samples,
        excitation: Excitation::WhiteNoise,
        noise_level: 0.05,
        seed: 1,
    };
    Simulator::new(&model, &[], params).unwrap().simulate(index)
}

/// The record of all of `test`'s channels.
fn record(test: &TestRecord) -> Record<'_> {
    Record::new(test.dt, test.inputs.as_ref(), test.outputs.as_ref()).unwrap()
}

/// ERA on the 20 x 20 block Hankel matrix of `markov` at a fixed `order`, then the modes of
/// the realization; `shape` (outputs x inputs) names the benchmarks.
fn bench_realization(c: &mut Criterion, markov: &MarkovParameters, shape: &str, order: usize) {
    let era = EraParams {
        stride: 1,
        alpha: Some(20),
        beta: Some(20),
        order: OrderSelection::Fixed(order),
    }
    .check()
    .unwrap();
    c.bench_function(&format!("era/hankel-20x20/{shape}/order{order}"), |b| {
        b.iter(|| era.realize(black_box(markov)).unwrap())
    });
    let realization = era.realize(markov).unwrap();
    c.bench_function(&format!("modes/order{order}"), |b| {
        b.iter(|| black_box(&realization).modes().unwrap())
    });
}

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    bench_five_dof(c);
    bench_twelve_outputs(c);
    bench_sizing(c);
}

/// The sizes of the paper's study: 3 inputs, 5 outputs, 2000 samples.
fn bench_five_dof(c: &mut Criterion) {
    let test = test_record("five-dof.toml", 2000, 0);
    let record = record(&test);
    for (name, solver) in [
        ("normal-equations", OkidSolver::NormalEquations),
        ("qr", OkidSolver::Qr),
    ] {
        let okid = OkidParams {
            observer_order: Some(10),
            markov_count: 41,
            regularization: 0.0,
            solver,
            target_order: None,
        }
        .check()
        .unwrap();
        c.bench_function(&format!("okid/2000x3x5/p10/{name}"), |b| {
            b.iter(|| okid.estimate(black_box(&record)).unwrap())
        });
    }
    let okid = OkidParams {
        observer_order: Some(10),
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    let markov = okid.estimate(&record).unwrap().markov;
    bench_realization(c, &markov, "5x3", 10);
}

/// The size of the `fdi diagnose` performance target: 3 inputs, 12 accelerometers.
fn bench_twelve_outputs(c: &mut Criterion) {
    let big = test_record("foundation-chain-12.toml", 4000, 0);
    let record = record(&big);
    let okid = OkidParams {
        observer_order: Some(5),
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    c.bench_function("okid/4000x3x12/p5/normal-equations", |b| {
        b.iter(|| okid.estimate(black_box(&record)).unwrap())
    });
    let markov = okid.estimate(&record).unwrap().markov;
    bench_realization(c, &markov, "12x3", 24);
}

/// Choosing the sizes on four records of the `fdi diagnose` target: the observer order
/// (information criterion, with every output left out in turn) and the Hankel size from long
/// Markov parameters.
fn bench_sizing(c: &mut Criterion) {
    let tests: Vec<_> = (0..4)
        .map(|k| test_record("foundation-chain-12.toml", 4000, k))
        .collect();
    let records: Vec<Record<'_>> = tests.iter().map(record).collect();
    c.bench_function("observer-order-scan/4x4000x3x12", |b| {
        b.iter(|| fdi_era::scan_observer_order(black_box(&records), 1).unwrap())
    });
    let p = fdi_era::scan_observer_order(&records, 1).unwrap().chosen;
    let count = fdi_era::sizing_markov_count(4000, 12, 3);
    let okid = OkidParams {
        observer_order: Some(p),
        markov_count: count,
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    c.bench_function(&format!("okid/4000x3x12/p{p}/{count}-markov"), |b| {
        b.iter(|| okid.estimate(black_box(&records[0])).unwrap())
    });
    let markovs: Vec<_> = records
        .iter()
        .map(|r| okid.estimate(r).unwrap().markov)
        .collect();
    c.bench_function("choose-hankel/4x12x3", |b| {
        b.iter(|| fdi_era::choose_hankel(black_box(&markovs), None).unwrap())
    });
    c.bench_function("resonances/12x3", |b| {
        b.iter(|| fdi_era::resonances(black_box(&markovs[0])))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
