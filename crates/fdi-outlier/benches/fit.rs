//! Benchmark of fitting the healthy statistics of the bench-numpy baseline's shape (20
//! realizations of order 24, 3 inputs, 12 outputs, 12 modes), with the robust statistics (the paper's sample covariance is singular at this size). The
//! false-alarm calibration repeats this fit for every resampled healthy set, so its cost sets
//! that stage's (docs/performance.md).
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use fdi_outlier::{Baseline, Observation, StatsParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn observations(count: usize) -> Vec<Observation> {
    let (n, r, m) = (24, 3, 12);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut draw = |rows: usize, cols: usize, centre: f64| {
        Mat::from_fn(rows, cols, |i, j| {
            let e: f64 = StandardNormal.sample(&mut rng);
            centre * (1.0 + (i * cols + j) as f64 / 100.0) + 0.01 * e
        })
    };
    (0..count)
        .map(|k| {
            let frequencies = (0..m)
                .map(|i| Some(1.0 + i as f64 + 1e-3 * k as f64))
                .collect();
            Observation::new(
                draw(n, n, 0.1),
                draw(n, r, 1.0),
                draw(m, n, 2.0),
                frequencies,
                1.0,
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let healthy = observations(20);
    for (name, params) in [
        ("robust", StatsParams::robust()),
        ("paper", StatsParams::paper()),
    ] {
        c.bench_function(&format!("baseline-fit/{name}/20x(n24,r3,m12)"), |b| {
            b.iter(|| Baseline::fit(black_box(&healthy), &params).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
