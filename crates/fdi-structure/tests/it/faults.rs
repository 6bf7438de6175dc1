use faer::Mat;
use fdi_structure::{Excitation, Fault, Model, Simulator, StructuralChange, TestRecord, rms};

use crate::common::*;

fn run(model: &Model, faults: &[&str], noise: f64) -> TestRecord {
    let faults: Vec<Fault> = faults.iter().map(|s| s.parse().unwrap()).collect();
    let params = sim_params(Excitation::WhiteNoise, 0.02, 2000, noise, 42);
    Simulator::new(model, &faults, params).unwrap().simulate(3)
}

/// The healthy record without and with 5 % noise, and the noise that was added.
fn healthy_records(model: &Model) -> (TestRecord, TestRecord, Mat<f64>) {
    let clean = run(model, &[], 0.0);
    let noisy = run(model, &[], 0.05);
    let noise = noise_of(&noisy, &clean);
    (clean, noisy, noise)
}

fn col(m: &Mat<f64>, j: usize) -> Vec<f64> {
    m.col(j).iter().copied().collect()
}

/// Largest difference between two columns (printing whole records helps nobody).
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The noise that was added: noisy minus noise-free output of the same record.
fn noise_of(noisy: &TestRecord, clean: &TestRecord) -> Mat<f64> {
    &noisy.outputs - &clean.outputs
}

/// Sensors 2 to 5 of `faulty` read exactly what they read in `healthy`.
fn assert_other_sensors_unchanged(faulty: &TestRecord, healthy: &TestRecord) {
    for i in 1..5 {
        assert!(
            col(&faulty.outputs, i) == col(&healthy.outputs, i),
            "sensor {}",
            i + 1
        );
    }
}

#[test]
fn healthy_noise_level_is_the_stated_fraction_of_the_rms() {
    let (clean, noisy, noise) = healthy_records(&five_dof());
    // 2000 Gaussian samples: the sample RMS is within 5 % of sigma far beyond 3 sigma.
    assert_noise_level(noise.as_ref(), clean.outputs.as_ref(), 0.05, 0.05, "sensor");
    assert_eq!(
        clean.inputs, noisy.inputs,
        "noise must not disturb the command stream"
    );
}

#[test]
fn dead_sensor_reads_the_healthy_noise_floor_only() {
    let model = five_dof();
    let (healthy_clean, healthy_noisy, healthy_noise) = healthy_records(&model);
    let dead = run(&model, &["sensor:1:dead"], 0.05);
    // Equal up to the rounding of (signal + noise) - signal.
    let err = max_diff(&col(&dead.outputs, 0), &col(&healthy_noise, 0));
    assert!(
        err < 1e-12 * healthy_clean.outputs.norm_max(),
        "max difference {err:e}"
    );
    let sigma = 0.05 * rms(healthy_clean.outputs.as_ref(), 0);
    let ratio = rms(dead.outputs.as_ref(), 0) / sigma;
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "dead channel RMS / noise level = {ratio}"
    );
    assert_other_sensors_unchanged(&dead, &healthy_noisy);
}

#[test]
fn sensor_gain_scales_the_signal_but_not_the_noise() {
    let model = five_dof();
    let (clean, noisy, noise) = healthy_records(&model);
    let damaged = run(&model, &["sensor:1:gain=0.2"], 0.05);
    for k in 0..2000 {
        let expected = 0.2 * clean.outputs[(k, 0)] + noise[(k, 0)];
        let tol = 1e-12 * clean.outputs.norm_max();
        assert!(
            (damaged.outputs[(k, 0)] - expected).abs() < tol,
            "sample {k}"
        );
    }
    assert_other_sensors_unchanged(&damaged, &noisy);
}

#[test]
fn dead_actuator_keeps_its_command_and_applies_nothing() {
    let model = five_dof();
    let healthy = run(&model, &[], 0.0);
    let dead = run(&model, &["actuator:2:dead"], 0.0);
    assert_eq!(
        dead.inputs, healthy.inputs,
        "the recorded command is unchanged"
    );
    let mut without = healthy.inputs.clone();
    for k in 0..2000 {
        without[(k, 1)] = 0.0;
    }
    let reference = model
        .state_space()
        .unwrap()
        .discretize(0.02)
        .unwrap()
        .simulate(without.as_ref());
    assert!(
        dead.outputs == reference,
        "response differs from the model without actuator 2"
    );
    assert_ne!(dead.outputs, healthy.outputs);
}

#[test]
fn actuator_gain_scales_the_applied_force() {
    let model = five_dof();
    let healthy = run(&model, &[], 0.0);
    let damaged = run(&model, &["actuator:3:gain=2"], 0.0);
    assert_eq!(damaged.inputs, healthy.inputs);
    let mut doubled = healthy.inputs.clone();
    for k in 0..2000 {
        doubled[(k, 2)] *= 2.0;
    }
    let d = model.state_space().unwrap().discretize(0.02).unwrap();
    let expected = d.simulate(doubled.as_ref());
    assert!((&damaged.outputs - &expected).norm_max() < 1e-15 * expected.norm_max());
}

#[test]
fn structural_change_moves_the_response_and_keeps_the_healthy_noise_level() {
    let model = five_dof();
    let faults = ["mass:4:scale=0.5", "spring:2:scale=0.5"];
    let clean = run(&model, &faults, 0.0);
    let noisy = run(&model, &faults, 0.05);
    let changed = model
        .with_changes(&[
            StructuralChange::Mass {
                index: 3,
                scale: 0.5,
            },
            StructuralChange::Spring {
                index: 1,
                scale: 0.5,
            },
        ])
        .unwrap();
    let d = changed.state_space().unwrap().discretize(0.02).unwrap();
    assert!(clean.outputs == d.simulate(clean.inputs.as_ref()));
    // Same record index, so the same noise draws as the healthy test: the level comes from
    // the healthy structure, not the damaged one.
    let (_, _, healthy_noise) = healthy_records(&model);
    let diff = &noise_of(&noisy, &clean) - &healthy_noise;
    assert!(diff.norm_max() < 1e-12 * clean.outputs.norm_max());
}

#[test]
fn faults_compose() {
    let model = five_dof();
    let both = run(&model, &["sensor:2:gain=0.5", "actuator:1:dead"], 0.0);
    let actuator_only = run(&model, &["actuator:1:dead"], 0.0);
    for k in 0..2000 {
        assert_eq!(both.outputs[(k, 1)], 0.5 * actuator_only.outputs[(k, 1)]);
        assert_eq!(both.outputs[(k, 0)], actuator_only.outputs[(k, 0)]);
    }
}
