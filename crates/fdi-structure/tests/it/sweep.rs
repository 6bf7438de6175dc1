//! Swept-sine excitation, the documented random streams, and input measurement noise.

use faer::Mat;
use fdi_structure::{Excitation, Fault, SimulationParams, Simulator, StructureError, TestRecord};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

use crate::common::*;

fn params(excitation: Excitation, dt: f64, samples: usize, noise: f64) -> SimulationParams {
    sim_params(excitation, dt, samples, noise, 21)
}

fn run(p: SimulationParams, input_noise: f64, faults: &[Fault], index: u64) -> TestRecord {
    Simulator::new(&five_dof(), faults, p)
        .unwrap()
        .with_input_noise(input_noise)
        .unwrap()
        .simulate(index)
}

/// (time, frequency) estimates from successive zero crossings (linearly interpolated): half a
/// period between two crossings, at their mid-point.
fn crossing_frequencies(u: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let mut crossings = Vec::new();
    for k in 1..u.len() {
        if (u[k - 1] < 0.0) != (u[k] < 0.0) {
            crossings.push((k as f64 - 1.0 + u[k - 1] / (u[k - 1] - u[k])) * dt);
        }
    }
    crossings
        .windows(2)
        .map(|w| (0.5 * (w[0] + w[1]), 0.5 / (w[1] - w[0])))
        .collect()
}

#[test]
fn sweeps_follow_the_linear_frequency_law_in_opposite_directions() {
    let (f0, f1, dt, samples) = (2.0, 40.0, 1e-3, 20_000);
    let test = run(
        params(
            Excitation::Sweep {
                f0_hz: f0,
                f1_hz: f1,
            },
            dt,
            samples,
            0.0,
        ),
        0.0,
        &[],
        0,
    );
    let span = (samples - 1) as f64 * dt;
    // Three actuators: the first pair sweeps from the start, actuator 3 from half way through
    // the band, wrapping round at its end.
    let start = [0.0, 0.0, 0.5];
    let fraction = |j: usize, t: f64| (t / span + start[j]).fract();
    for j in 0..3 {
        let u: Vec<f64> = test.inputs.col(j).iter().copied().collect();
        let (fa, fb) = if j % 2 == 0 { (f0, f1) } else { (f1, f0) };
        let estimates = crossing_frequencies(&u, dt);
        // A linear chirp's mean frequency over any interval is its frequency at the midpoint,
        // so the half-period estimate is exact up to the interpolation of the crossings (away
        // from the jump where a shifted sweep wraps round).
        let worst = estimates
            .iter()
            .filter(|(t, _)| (0.01..0.99).contains(&fraction(j, *t)))
            .map(|(t, f)| (f - (fa + (fb - fa) * fraction(j, *t))).abs() / f)
            .fold(0.0, f64::max);
        assert!(worst < 5e-4, "actuator {}: relative error {worst:e}", j + 1);
        // The first and last half periods lie within 0.5 s of the ends (about 1 Hz of sweep).
        let (first, last) = (estimates[0].1, estimates[estimates.len() - 1].1);
        match j {
            1 => assert!(
                first > 39.0 && last < 3.0,
                "actuator 2: {first} -> {last} Hz"
            ),
            0 => assert!(first < 3.0 && last > 39.0, "actuator 1: {first} -> {last}"),
            _ => {
                // Half way through the band at the start and just before it at the end.
                let middle = 0.5 * (f0 + f1);
                assert!(
                    (first - middle).abs() < 1.0,
                    "actuator 3 starts at {first} Hz"
                );
                assert!((last - middle).abs() < 1.0, "actuator 3 ends at {last} Hz");
            }
        }
        let rms = (u.iter().map(|x| x * x).sum::<f64>() / u.len() as f64).sqrt();
        assert!((rms - 1.0).abs() < 1e-2, "actuator {}: RMS {rms}", j + 1);
        let peak = u.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(
            peak <= std::f64::consts::SQRT_2 && peak > 1.414,
            "peak {peak}"
        );
    }
}

#[test]
fn the_random_draws_are_those_documented() {
    // White noise: standard normals of stream `index`, sample by sample, actuators inner.
    let white = run(params(Excitation::WhiteNoise, 0.02, 300, 0.0), 0.0, &[], 4);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    rng.set_stream(4);
    for k in 0..300 {
        for j in 0..3 {
            let x: f64 = StandardNormal.sample(&mut rng);
            assert_eq!(white.inputs[(k, j)], x, "sample {k}, actuator {j}");
        }
    }
    // A sweep: one uniform phase in [0, 2 pi) per actuator, first in the stream, so that
    // u(0) = sqrt(2) sin(phase).
    let sweep = Excitation::Sweep {
        f0_hz: 1.0,
        f1_hz: 5.0,
    };
    for index in [0, 7] {
        let test = run(params(sweep.clone(), 0.02, 300, 0.0), 0.0, &[], index);
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        rng.set_stream(index);
        for j in 0..3 {
            let x: f64 = StandardUniform.sample(&mut rng);
            let want = std::f64::consts::SQRT_2 * (2.0 * std::f64::consts::PI * x).sin();
            assert!((test.inputs[(0, j)] - want).abs() < 1e-15, "test {index}");
        }
    }
}

#[test]
fn sweep_text_and_limits() {
    for (text, f0, f1) in [("sweep:0.5-20", 0.5, 20.0), ("sweep: 1e-1 - 5", 0.1, 5.0)] {
        assert_eq!(
            text.parse::<Excitation>().unwrap(),
            Excitation::Sweep {
                f0_hz: f0,
                f1_hz: f1
            }
        );
    }
    for bad in ["sweep:5", "sweep:a-b", "sweep:"] {
        let e = bad.parse::<Excitation>().unwrap_err();
        assert!(
            matches!(&e, StructureError::MalformedExcitation { text, expected }
                if text == bad && expected.starts_with("sweep:F0-F1")),
            "{bad}: {e}"
        );
    }
    // dt = 0.02 s: Nyquist 25 Hz.
    for (f0, f1) in [
        (0.0, 5.0),
        (5.0, 5.0),
        (6.0, 5.0),
        (1.0, 25.0),
        (f64::NAN, 5.0),
    ] {
        let p = params(
            Excitation::Sweep {
                f0_hz: f0,
                f1_hz: f1,
            },
            0.02,
            100,
            0.0,
        );
        let e = Simulator::new(&five_dof(), &[], p).unwrap_err();
        assert!(
            matches!(e, StructureError::SweepBand { f0_hz, f1_hz, nyquist_hz }
                if f0_hz.total_cmp(&f0).is_eq() && f1_hz == f1 && nyquist_hz == 25.0),
            "{f0}-{f1}: {e}"
        );
    }
}

#[test]
fn input_noise_has_the_stated_level_and_leaves_the_outputs_alone() {
    let samples = 20_000;
    let dead: Fault = "actuator:2:dead".parse().unwrap();
    let cases = [
        (Excitation::WhiteNoise, vec![]),
        (
            Excitation::Sweep {
                f0_hz: 0.5,
                f1_hz: 12.0,
            },
            vec![dead],
        ),
        (Excitation::Impulse { actuator: None }, vec![]),
    ];
    for (excitation, faults) in cases {
        let p = params(excitation.clone(), 0.02, samples, 0.05);
        let clean = run(p.clone(), 0.0, &faults, 3);
        let noisy = run(p, 0.1, &faults, 3);
        assert_eq!(
            clean.outputs, noisy.outputs,
            "{excitation:?}: outputs changed"
        );
        let noise: Mat<f64> = &noisy.inputs - &clean.inputs;
        // 20000 Gaussian samples: the sample RMS is within 3 % of sigma far beyond 3 sigma.
        let what = format!("{excitation:?}, actuator");
        assert_noise_level(noise.as_ref(), clean.inputs.as_ref(), 0.1, 0.03, &what);
    }
    // Level 0 is the simulator without the builder.
    let p = params(Excitation::WhiteNoise, 0.02, 500, 0.05);
    let plain = Simulator::new(&five_dof(), &[], p.clone())
        .unwrap()
        .simulate(1);
    let zero = run(p.clone(), 0.0, &[], 1);
    assert_eq!((plain.inputs, plain.outputs), (zero.inputs, zero.outputs));
    for level in [-0.1, f64::NAN, f64::INFINITY] {
        let e = Simulator::new(&five_dof(), &[], p.clone())
            .unwrap()
            .with_input_noise(level)
            .unwrap_err();
        assert!(
            matches!(e, StructureError::SettingOutOfRange {
                what: "the input noise level",
                value,
                expected: "finite and non-negative",
            } if value.total_cmp(&level).is_eq()),
            "{level}: {e}"
        );
    }
}
