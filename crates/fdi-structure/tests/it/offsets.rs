//! Sensor bias and drift, the excitation amplitude, and the uniform stiffness change.

use fdi_structure::{Excitation, Fault, Model, Simulator, TestRecord, rms};

use crate::common::*;

fn run(model: &Model, faults: &[&str], noise: f64, amplitude: f64) -> TestRecord {
    run_with_input_noise(model, faults, noise, amplitude, 0.02)
}

fn run_with_input_noise(
    model: &Model,
    faults: &[&str],
    noise: f64,
    amplitude: f64,
    input_noise: f64,
) -> TestRecord {
    let faults: Vec<Fault> = faults.iter().map(|s| s.parse().unwrap()).collect();
    let params = sim_params(Excitation::WhiteNoise, 0.02, 2000, noise, 42);
    Simulator::new(model, &faults, params)
        .unwrap()
        .with_input_noise(input_noise)
        .unwrap()
        .with_amplitude(amplitude)
        .unwrap()
        .simulate(3)
}

/// Largest |faulty - healthy - expected(k)| over the samples of sensor `i`, relative to the
/// channel's healthy RMS.
fn offset_error(
    faulty: &TestRecord,
    healthy: &TestRecord,
    i: usize,
    expected: impl Fn(usize) -> f64,
) -> f64 {
    let scale = rms(healthy.outputs.as_ref(), i);
    (0..healthy.outputs.nrows())
        .map(|k| {
            let seen = faulty.outputs[(k, i)] - healthy.outputs[(k, i)];
            (seen / scale - expected(k)).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_bias_adds_its_fraction_of_the_healthy_rms_to_one_sensor_only() {
    let model = five_dof();
    let healthy = run(&model, &[], 0.0, 1.0);
    let faulty = run(&model, &["sensor:2:bias=0.5"], 0.0, 1.0);
    assert!(offset_error(&faulty, &healthy, 1, |_| 0.5) < 1e-12);
    for i in [0, 2, 3, 4] {
        assert!(
            offset_error(&faulty, &healthy, i, |_| 0.0) == 0.0,
            "sensor {}",
            i + 1
        );
    }
    assert_eq!(faulty.inputs, healthy.inputs);
}

#[test]
fn a_drift_grows_linearly_from_the_start_of_its_window() {
    let model = five_dof();
    let healthy = run(&model, &[], 0.05, 1.0);
    // The same noise stream: the difference is the ramp alone. 0.02 s samples, window
    // [10, 30) s is samples 500..1500; 0.1 RMS per second.
    let faulty = run(&model, &["sensor:1:drift=0.1@10-30"], 0.05, 1.0);
    let ramp = |k: usize| {
        if (500..1500).contains(&k) {
            0.1 * (k - 500) as f64 * 0.02
        } else {
            0.0
        }
    };
    // The healthy RMS includes the noise here; the offset is set from the noise-free one.
    let clean = run(&model, &[], 0.0, 1.0);
    let ratio = rms(clean.outputs.as_ref(), 0) / rms(healthy.outputs.as_ref(), 0);
    assert!(offset_error(&faulty, &healthy, 0, |k| ramp(k) * ratio) < 1e-12);
    // Without a window the ramp starts at the first sample: 0.1 * 1999 * 0.02 at the end.
    let always = run(&model, &["sensor:1:drift=0.1"], 0.0, 1.0);
    assert!(offset_error(&always, &clean, 0, |k| 0.1 * k as f64 * 0.02) < 1e-12);
}

#[test]
fn bias_and_drift_on_one_sensor_add() {
    let model = five_dof();
    let clean = run(&model, &[], 0.0, 1.0);
    let both = run(
        &model,
        &["sensor:3:bias=-0.2", "sensor:3:drift=0.05@0-20"],
        0.0,
        1.0,
    );
    let expected = |k: usize| {
        -0.2 + if k < 1000 {
            0.05 * k as f64 * 0.02
        } else {
            0.0
        }
    };
    assert!(offset_error(&both, &clean, 2, expected) < 1e-12);
}

#[test]
fn an_offset_on_a_missing_sensor_is_refused() {
    let model = five_dof();
    let params = sim_params(Excitation::WhiteNoise, 0.02, 200, 0.0, 1);
    let fault: Fault = "sensor:6:bias=1".parse().unwrap();
    let err = Simulator::new(&model, &[fault], params.clone()).unwrap_err();
    assert!(err.to_string().contains("sensor 6"), "{err}");
    let nan = Fault::SensorDrift {
        sensor: 0,
        rate: f64::NAN,
        window: None,
    };
    let err = Simulator::new(&model, &[nan], params).unwrap_err();
    assert!(err.to_string().contains("drifts must be finite"), "{err}");
}

#[test]
fn the_amplitude_scales_the_signal_but_not_the_noise() {
    let model = five_dof();
    let (clean, noisy) = (run(&model, &[], 0.0, 1.0), run(&model, &[], 0.05, 1.0));
    let (clean_half, noisy_half) = (run(&model, &[], 0.0, 0.5), run(&model, &[], 0.05, 0.5));
    for i in 0..5 {
        let scale = rms(clean.outputs.as_ref(), i);
        for k in 0..2000 {
            let signal = clean_half.outputs[(k, i)] - 0.5 * clean.outputs[(k, i)];
            assert!(signal.abs() < 1e-12 * scale, "sensor {} sample {k}", i + 1);
            let noise = noisy.outputs[(k, i)] - clean.outputs[(k, i)];
            let noise_half = noisy_half.outputs[(k, i)] - clean_half.outputs[(k, i)];
            assert!((noise - noise_half).abs() < 1e-12 * scale);
        }
    }
    // The recorded command: half the command plus the same input noise, whose level is that
    // of the command at its own amplitude.
    let command = run_with_input_noise(&model, &[], 0.0, 1.0, 0.0).inputs;
    let command_rms = rms(command.as_ref(), 0);
    for j in 0..command.ncols() {
        for k in 0..2000 {
            let e = clean.inputs[(k, j)] - command[(k, j)];
            let e_half = clean_half.inputs[(k, j)] - 0.5 * command[(k, j)];
            assert!(
                (e - e_half).abs() < 1e-12 * command_rms,
                "input {j} sample {k}"
            );
        }
    }
    for bad in [0.0, -1.0, f64::INFINITY] {
        let params = sim_params(Excitation::WhiteNoise, 0.02, 200, 0.0, 1);
        let err = Simulator::new(&model, &[], params)
            .unwrap()
            .with_amplitude(bad)
            .unwrap_err();
        assert!(err.to_string().contains("amplitude"), "{err}");
    }
}

#[test]
fn matrix_entries_of_a_matrix_model_scale_with_their_mirror() {
    let model = Model::from_file(fixture("models/foundation-chain-8.toml")).unwrap();
    let changed = model
        .with_changes(&[
            structural("stiffness:1,2:scale=0.5"),
            structural("mass:3:scale=2"),
        ])
        .unwrap();
    let (k0, k1) = (model.stiffness_matrix(), changed.stiffness_matrix());
    let (m0, m1) = (model.mass_matrix(), changed.mass_matrix());
    for r in 0..k0.nrows() {
        for c in 0..k0.ncols() {
            let k_scale = if (r, c) == (0, 1) || (r, c) == (1, 0) {
                0.5
            } else {
                1.0
            };
            let m_scale = if (r, c) == (2, 2) { 2.0 } else { 1.0 };
            assert_eq!(k1[(r, c)], k_scale * k0[(r, c)], "K ({r},{c})");
            assert_eq!(m1[(r, c)], m_scale * m0[(r, c)], "M ({r},{c})");
        }
    }
    assert!(k0[(0, 1)] != 0.0 && m0[(2, 2)] != 0.0);
}

#[test]
fn a_uniform_stiffness_change_moves_every_frequency_by_its_square_root() {
    for file in [
        "five-dof.toml",
        "foundation-chain-8.toml",
        "truss-4m.toml",
        "truss-spring-supported.toml",
        "diaphragm-building-3.toml",
    ] {
        let model = Model::from_file(fixture(&format!("models/{file}"))).unwrap();
        let before = model.modal().unwrap();
        let after_model = model
            .with_changes(&[structural("stiffness:all:scale=0.96")])
            .unwrap();
        let after = after_model.modal().unwrap();
        for (f0, f1) in before
            .natural_frequencies_hz
            .iter()
            .zip(&after.natural_frequencies_hz)
        {
            assert!(
                (f1 / f0 - 0.96f64.sqrt()).abs() < 1e-10,
                "{file}: {f0} -> {f1}"
            );
        }
        // K' = 0.96 K exactly: the mode shapes are those of K.
        let (k0, k1) = (model.stiffness_matrix(), after_model.stiffness_matrix());
        let n = k0.nrows();
        for r in 0..n {
            for c in 0..n {
                let tol = 1e-12 * k0[(r, r)].abs().max(k0[(c, c)].abs());
                assert!(
                    (k1[(r, c)] - 0.96 * k0[(r, c)]).abs() <= tol,
                    "{file} ({r},{c})"
                );
            }
        }
    }
    let model = five_dof();
    let err = model
        .with_changes(&[structural("stiffness:all:scale=0")])
        .unwrap_err();
    assert!(err.to_string().contains("positive"), "{err}");
}
