//! Benchmark of one alignment at the largest order of the scaling sweep (n = 80, 2 inputs,
//! 16 outputs), and of the pieces it is made of.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use fdi_align::{AlignParams, Aligner};
use fdi_era::internals::random_stable_system;

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let n = 80;
    let u: Vec<f64> = (0..4096)
        .map(|k| ((k * 7919) % 1000) as f64 / 1000.0)
        .collect();
    let mut reference = random_stable_system(n, 2, 16, &u).unwrap();
    let radius = reference
        .a
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .fold(0.0f64, f64::max);
    reference.a = (0.99 / radius) * &reference.a;
    let t = Mat::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else {
            0.01 * ((i * 3 + j) % 7) as f64
        }
    });
    let t_inv = t.partial_piv_lu().inverse();
    let other = reference.similarity(t.as_ref(), t_inv.as_ref()).unwrap();
    let aligner = Aligner::new(&reference, AlignParams::default()).unwrap();
    c.bench_function("align/controllability/n80-r2-m16", |b| {
        b.iter(|| aligner.align(black_box(&other)).unwrap())
    });
    c.bench_function("modes/n80", |b| {
        b.iter(|| black_box(&other).modes().unwrap())
    });
    let modes = (reference.modes().unwrap(), other.modes().unwrap());
    let matching = fdi_era::ModeMatching::default();
    c.bench_function("pair-modes/40-with-40", |b| {
        b.iter(|| matching.pair(black_box(&modes.0), &modes.1))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
