//! The four robustness-study models written by `fixtures/models/robustness.py`.

use fdi_structure::{Model, Structure};

use crate::common::*;

/// The model and its frequencies, checked against those robustness.py computed with its own
/// assembly and eigensolver (the header lines after "computed independently by
/// robustness.py:").
fn load(name: &str) -> (Model, Vec<f64>) {
    let path = fixture(&format!("models/{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    let freqs = text
        .lines()
        .skip_while(|l| !l.contains("computed independently by robustness.py"))
        .skip(1)
        .take_while(|l| l.starts_with("#   "))
        .flat_map(|l| {
            l.trim_start_matches('#')
                .split(',')
                .map(|x| x.trim().parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect::<Vec<f64>>();
    let model = Model::from_file(&path).unwrap();
    let got = check_frequencies(&model, &freqs);
    (model, got)
}

/// Frequencies agree with the independent ones (printed with six decimals).
fn check_frequencies(model: &Model, want: &[f64]) -> Vec<f64> {
    let got = model.modal().unwrap().natural_frequencies_hz;
    assert_eq!(got.len(), want.len(), "{}", model.name());
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() < 1e-6 + 1e-9 * w,
            "{} mode {}: {g} vs {w}",
            model.name(),
            i + 1
        );
    }
    got
}

/// A stiffness loss never raises a frequency (Rayleigh quotient) and lowers at least one.
fn damage_lowers_frequencies(model: &Model, spec: &str) {
    let before = model.modal().unwrap().natural_frequencies_hz;
    let after = frequencies_after(model, spec);
    assert!(
        after
            .iter()
            .zip(&before)
            .all(|(a, b)| *a <= b * (1.0 + 1e-12)),
        "{spec}"
    );
    assert!(
        after.iter().zip(&before).any(|(a, b)| (b - a) / b > 1e-3),
        "{spec}"
    );
}

/// The model `name` loaded (see [`load`]), with its (DOFs, actuators, sensors) checked and a
/// check that the structural fault `spec` lowers its frequencies.
fn load_sized(name: &str, sizes: (usize, usize, usize), spec: &str) -> (Model, Vec<f64>) {
    let (model, f) = load(name);
    assert_sizes(&model, sizes);
    damage_lowers_frequencies(&model, spec);
    (model, f)
}

#[test]
fn shear_frame_6() {
    let (_, f) = load_sized("shear-frame-6", (6, 2, 6), "spring:3:scale=0.7");
    assert!(f[0] > 1.0 && f[0] < 1.5 && f[5] < 10.0, "{f:?}");
}

#[test]
fn diaphragm_building_3() {
    let (model, f) = load_sized("diaphragm-building-3", (9, 3, 12), "element:2:scale=0.5");
    assert!(f[0] > 1.0 && f[0] < 2.0, "{f:?}");
    // Floor mass 1.2e5 kg with its centre at e = (0.6, 0.4) m from the DOFs' point:
    // M_x,theta = -m e_y, M_y,theta = m e_x, M_theta = m (a^2 + b^2) / 12 + m |e|^2.
    let m = model.mass_matrix();
    let (mass, ex, ey) = (1.2e5, 0.6, 0.4);
    for floor in 0..3 {
        let (x, y, t) = (3 * floor, 3 * floor + 1, 3 * floor + 2);
        assert!((m[(x, x)] - mass).abs() < 1e-9 * mass);
        assert!((m[(x, t)] + mass * ey).abs() < 1e-9 * mass);
        assert!((m[(y, t)] - mass * ex).abs() < 1e-9 * mass);
        let j = mass * (144.0 + 64.0) / 12.0 + mass * (ex * ex + ey * ey);
        assert!((m[(t, t)] - j).abs() < 1e-9 * j);
    }
    // Corner (0, 0) is at (-6, -4) m from the centre: it moves u_x - y theta = u_x + 4 theta
    // along x and u_y + x theta = u_y - 6 theta along y.
    let s = &model.sensors()[0];
    assert_eq!((s.weights[0], s.weights[1], s.weights[2]), (1.0, 0.0, 4.0));
    let s = &model.sensors()[1];
    assert_eq!((s.weights[0], s.weights[1], s.weights[2]), (0.0, 1.0, -6.0));
}

#[test]
fn truss_spring_supported() {
    let (model, f) = load("truss-spring-supported");
    assert_eq!((model.actuators().len(), model.sensors().len()), (1, 8));
    assert!(model.n_dof() <= 40, "{} DOF", model.n_dof());
    // One rocking mode on the springs far below the flexible modes.
    assert!(
        f[0] > 2.0 && f[0] < 5.0 && f[1] > 40.0 && f[1] < 80.0,
        "{f:?}"
    );
    let Structure::Frame(frame) = model.structure() else {
        panic!("not a truss")
    };
    assert_eq!(frame.springs.len(), 2);
    damage_lowers_frequencies(&model, "spring:1:scale=0.5");
    damage_lowers_frequencies(&model, "element:1:scale=0.5");
}

#[test]
fn close_modes_tower() {
    let (model, f) = load_sized("close-modes-tower", (8, 2, 8), "element:4:scale=0.6");
    assert!(f[0] > 2.0 && f[7] < 15.0, "{f:?}");
    let modal = model.modal().unwrap();
    let m = model.mass_matrix();
    for pair in 0..4 {
        let (lo, hi) = (f[2 * pair], f[2 * pair + 1]);
        let gap = (hi - lo) / lo;
        assert!(gap > 0.01 && gap < 0.02, "pair {}: {lo} and {hi}", pair + 1);
        // Neither mode of a pair is purely x or y: both carry a share of the x kinetic energy
        // phi_x' M_xx phi_x (the modes are mass-normalised, so the shares sum to 1).
        for mode in [2 * pair, 2 * pair + 1] {
            let x_share: f64 = (0..4)
                .map(|fl| m[(2 * fl, 2 * fl)] * modal.mode_shapes[(2 * fl, mode)].powi(2))
                .sum();
            assert!(
                x_share > 0.05 && x_share < 0.95,
                "mode {}: {x_share}",
                mode + 1
            );
        }
    }
}
