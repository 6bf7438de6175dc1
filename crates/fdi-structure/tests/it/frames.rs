use faer::Mat;
use fdi_structure::{
    Butterworth, Direction, Excitation, Fault, Model, Simulator, StructureError, Subject,
};

use crate::common::*;

#[test]
fn butterworth_filters_have_the_bilinear_butterworth_response() {
    // For the bilinear transform with prewarping, |H|^2 = 1 / (1 + (tan(w/2) / tan(w0/2))^2N).
    let dt = 1e-3;
    for (cutoff, order) in [(50.0, 2), (250.0, 4), (100.0, 8)] {
        let f = Butterworth::low_pass(cutoff, order, dt);
        let w0 = std::f64::consts::PI * cutoff * dt;
        for freq in [0.0, 10.0, cutoff, 1.5 * cutoff, 400.0] {
            let w = std::f64::consts::PI * freq * dt;
            let want = 1.0 / (1.0 + (w.tan() / w0.tan()).powi(2 * order as i32)).sqrt();
            let got = f.gain(freq, dt);
            assert!(
                (got - want).abs() < 1e-10,
                "order {order} cutoff {cutoff} at {freq} Hz: {got} vs {want}"
            );
        }
        // Unit DC gain: a long run of ones filters to one.
        let y = f.apply(&vec![1.0; 20_000]);
        assert!((y[19_999] - 1.0).abs() < 1e-9);
    }
}

#[test]
fn modal_and_dense_simulations_agree() {
    for model in [
        five_dof(),
        Model::from_file(fixture("models/foundation-chain-12.toml")).unwrap(),
    ] {
        let dt = 0.02;
        let dense = model.state_space().unwrap().discretize(dt).unwrap();
        let modal = model.modal_state_space(dt).unwrap();
        let r = model.actuators().len();
        let u = Mat::from_fn(800, r, |k, j| ((k * (j + 3)) as f64 * 0.37).sin());
        let (a, b) = (dense.simulate(u.as_ref()), modal.simulate(u.as_ref()));
        let err = (&a - &b).norm_max() / a.norm_max();
        assert!(err < 1e-10, "{}: relative difference {err:e}", model.name());
    }
}

#[test]
fn steel_frame_fixture_is_what_it_says() {
    let model = Model::from_file(fixture("models/steel-frame-32.toml")).unwrap();
    assert_sizes(&model, (36, 1, 32));
    let modal = model.modal().unwrap();
    assert!(
        modal
            .damping_ratios
            .iter()
            .all(|z| (*z - 0.01).abs() < 1e-15)
    );
    let f = &modal.natural_frequencies_hz;
    assert!(f[0] > 30.0 && f[35] < 660.0, "{} .. {}", f[0], f[35]);
    // Sensor 20 is the x accelerometer of node 14 (counting x, y and corner z per node from 7).
    let fdi_structure::Structure::Frame(frame) = model.structure() else {
        panic!("not a frame")
    };
    assert_eq!(model.sensors()[19].dof(), frame.dof(13, Direction::X));
    // The hammer acts along [0.7, 0.7, 0] at node 18.
    let w = &model.actuators()[0].weights;
    assert_eq!(w[frame.dof(17, Direction::X).unwrap()], 0.7);
    assert_eq!(w[frame.dof(17, Direction::Y).unwrap()], 0.7);
    assert_eq!(w.iter().filter(|x| **x != 0.0).count(), 2);
    // A loosened brace lowers frequencies and never raises them.
    let g = frequencies_after(&model, "element:27:scale=0.625");
    assert!(g.iter().zip(f).all(|(a, b)| *a <= *b * (1.0 + 1e-12)));
    assert!(g.iter().zip(f).any(|(a, b)| (b - a) / b > 0.01));
}

#[test]
fn truss_fixture_and_a_windowed_actuator_fault() {
    let model = Model::from_file(fixture("models/truss-4m.toml")).unwrap();
    assert_sizes(&model, (63, 2, 12));
    let excitation = Excitation::LowPass {
        cutoff_hz: 250.0,
        order: 4,
    };
    let params = sim_params(excitation, 1e-3, 3000, 0.0, 3);
    let healthy = Simulator::new(&model, &[], params.clone())
        .unwrap()
        .simulate(0);
    let fault: Fault = "actuator:2:dead@1-2".parse().unwrap();
    let faulty = Simulator::new(&model, &[fault], params)
        .unwrap()
        .simulate(0);
    assert!(
        faulty.inputs == healthy.inputs,
        "the command is still recorded"
    );
    // Identical before the window, different inside it.
    let tol = 1e-12 * healthy.outputs.norm_max();
    for k in 0..1000 {
        for i in 0..12 {
            assert!((faulty.outputs[(k, i)] - healthy.outputs[(k, i)]).abs() <= tol);
        }
    }
    let inside = (1000..2000)
        .map(|k| (faulty.outputs[(k, 0)] - healthy.outputs[(k, 0)]).abs())
        .fold(0.0, f64::max);
    assert!(inside > 1e-3 * healthy.outputs.norm_max());
}

#[test]
fn frame_toml_errors_are_named() {
    let text = std::fs::read_to_string(fixture("models/truss-4m.toml")).unwrap();
    // What the file says and what it says instead.
    let error = |from: &str, to: &str| {
        let changed = text.replacen(from, to, 1);
        assert_ne!(changed, text, "{from}");
        model_error(&changed)
    };
    let e = error("nodes = [1, 2]", "nodes = [1, 99]");
    assert!(
        matches!(
            e,
            StructureError::ElementNodes {
                nodes: [1, 99],
                count: 27,
                ..
            }
        ),
        "{e}"
    );
    let e = error("section = \"tube\"", "section = \"pipe\"");
    assert!(
        matches!(&e, StructureError::UnknownSection { section, .. } if section == "pipe"),
        "{e}"
    );
    let e = error("direction = \"z\"", "direction = \"rz\"");
    assert!(
        matches!(
            e,
            StructureError::NoSuchDof {
                direction: Direction::Rz,
                ..
            }
        ),
        "{e}"
    );
    let tube = Subject::new("section").named(Some("tube".into()));
    let e = error("area = 8.72e-5", "area = -1.0");
    assert_eq!(out_of_range(&e), (&tube, Some("area"), -1.0, "positive"));
    let ratio = Subject::new("the damping ratio");
    let e = error("uniform = 0.01", "uniform = 1.5");
    assert_eq!(out_of_range(&e), (&ratio, None, 1.5, "in [0, 1)"));
}

#[test]
fn frame_changes_are_checked_against_the_frame() {
    let text = std::fs::read_to_string(fixture("models/truss-4m.toml")).unwrap();
    let model = Model::from_toml_str(&text).unwrap();
    let err = change_error(&model, "element:201:scale=0.5");
    assert!(
        matches!(
            err,
            StructureError::IndexOutOfRange {
                what: "element",
                index: 201,
                ..
            }
        ),
        "{err}"
    );
    assert_inapplicable(&model, "mass:1:scale=0.5", "the frame or truss", "masses");
}
