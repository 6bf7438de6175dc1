use faer::Mat;
use fdi_structure::{Excitation, Model, SimulationParams, Simulator, StructureError, Subject};

use crate::common::*;

/// 2 kg on an 800 N/m spring with 5 % damping, pushed and measured in displacement, velocity
/// and acceleration.
fn sdof() -> Model {
    let sensors = ["displacement", "velocity", "acceleration"]
        .map(|q| format!("[[sensors]]\ndof = 1\nquantity = \"{q}\"\n"))
        .concat();
    let structure = "kind = \"chain\"\nmasses = [2.0]\nsprings = [800.0]\ngrounded = \"left\"";
    Model::from_toml_str(&model_file(structure, "modal = [0.05]", &sensors)).unwrap()
}

/// The outputs of the first record of `model` without faults.
fn outputs(model: &Model, params: SimulationParams) -> Mat<f64> {
    Simulator::new(model, &[], params)
        .unwrap()
        .simulate(0)
        .outputs
}

#[test]
fn one_dof_free_response_matches_the_analytical_solution() {
    // A unit force held for one sample (zero-order hold), then free vibration: the exact
    // response is the difference of two step responses, s(t) - s(t - dt).
    let (m, k, zeta) = (2.0f64, 800.0f64, 0.05f64);
    let wn = (k / m).sqrt();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let step_x = |t: f64| {
        if t < 0.0 {
            0.0
        } else {
            (1.0 - (-zeta * wn * t).exp() * ((wd * t).cos() + zeta * wn / wd * (wd * t).sin())) / k
        }
    };
    let step_v = |t: f64| {
        if t < 0.0 {
            0.0
        } else {
            (-zeta * wn * t).exp() * (wd * t).sin() / (m * wd)
        }
    };
    let dt = 0.01;
    let params = sim_params(Excitation::Impulse { actuator: None }, dt, 400, 0.0, 0);
    let y = outputs(&sdof(), params);
    let peak = (0..400).map(|k| y[(k, 0)].abs()).fold(0.0, f64::max);
    for s in 1..400 {
        let t = s as f64 * dt;
        let x = step_x(t) - step_x(t - dt);
        let v = step_v(t) - step_v(t - dt);
        let a = -(k * x + 2.0 * zeta * wn * m * v) / m;
        assert!(
            (y[(s, 0)] - x).abs() < 1e-12 * peak.max(1e-30) + 1e-15,
            "x at {t}"
        );
        assert!((y[(s, 1)] - v).abs() < 1e-10 * wn * peak, "v at {t}");
        assert!((y[(s, 2)] - a).abs() < 1e-9 * wn * wn * peak, "a at {t}");
    }
    // During the pulse the accelerometer sees the force directly: a(0) = F / m.
    assert!((y[(0, 2)] - 1.0 / m).abs() < 1e-14);
    assert_eq!(y[(0, 0)], 0.0);
}

#[test]
fn impulse_response_equals_the_markov_parameters() {
    let model = five_dof();
    let d = model.state_space().unwrap().discretize(0.02).unwrap();
    let markov = d.markov_parameters(60);
    for j in 0..3 {
        let params = sim_params(Excitation::Impulse { actuator: Some(j) }, 0.02, 60, 0.0, 0);
        let y = outputs(&model, params);
        for (k, yk) in markov.iter().enumerate() {
            for i in 0..5 {
                assert!((y[(k, i)] - yk[(i, j)]).abs() <= 1e-15 + 1e-12 * yk.norm_max());
            }
        }
    }
}

#[test]
fn supplied_excitation_is_used_as_given() {
    let model = sdof();
    let u = Mat::from_fn(100, 1, |k, _| ((k as f64) * 0.3).sin());
    let params = sim_params(Excitation::Supplied(u.clone()), 0.01, 100, 0.0, 0);
    let test = Simulator::new(&model, &[], params).unwrap().simulate(5);
    assert_eq!(test.inputs, u);
    let d = model.state_space().unwrap().discretize(0.01).unwrap();
    assert_eq!(test.outputs, d.simulate(u.as_ref()));
}

#[test]
fn invalid_settings_are_errors() {
    let model = five_dof();
    let good = sim_params(Excitation::WhiteNoise, 0.02, 100, 0.05, 1);
    let cases = [
        SimulationParams {
            dt: 0.0,
            ..good.clone()
        },
        SimulationParams {
            dt: f64::NAN,
            ..good.clone()
        },
        SimulationParams {
            samples: 1,
            ..good.clone()
        },
        SimulationParams {
            noise_level: -0.1,
            ..good.clone()
        },
        SimulationParams {
            excitation: Excitation::Impulse { actuator: Some(3) },
            ..good.clone()
        },
        SimulationParams {
            excitation: Excitation::Supplied(Mat::zeros(10, 3)),
            ..good.clone()
        },
    ];
    for p in cases {
        assert!(Simulator::new(&model, &[], p.clone()).is_err(), "{p:?}");
    }
    for (spec, kind, number) in [
        ("sensor:6:dead", "sensor", 6),
        ("actuator:4:gain=2", "actuator", 4),
        ("mass:6:scale=0.5", "mass", 6),
        ("spring:7:scale=0.5", "spring", 7),
    ] {
        let fault = spec.parse().unwrap();
        let e = Simulator::new(&model, &[fault], good.clone()).unwrap_err();
        assert!(
            matches!(e, StructureError::IndexOutOfRange { what, index, .. }
                if what == kind && index == number),
            "{spec}: {e}"
        );
    }
    let e = Simulator::new(&model, &["mass:1:scale=0".parse().unwrap()], good).unwrap_err();
    assert!(
        matches!(&e, StructureError::OutOfRange {
            what,
            value,
            expected: "finite and positive",
            ..
        } if *what == Subject::new("the scale factor") && *value == 0.0),
        "{e}"
    );
}
