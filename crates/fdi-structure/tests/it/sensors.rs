//! Sensors that read a weighted combination of the degrees of freedom.

use faer::Mat;
use fdi_structure::{Excitation, Model, Quantity, Sensor, Simulator, StructureError, Subject};

use crate::common::*;

const QUANTITIES: [Quantity; 3] = [
    Quantity::Displacement,
    Quantity::Velocity,
    Quantity::Acceleration,
];

/// Point sensors of every dof for every quantity (dof-major within a quantity), then one
/// weighted sensor per quantity; simulated without noise.
fn point_and_weighted(model: &Model, weights: &[f64], dt: f64, samples: usize) -> Mat<f64> {
    let n = model.n_dof();
    let mut sensors = Vec::new();
    for q in QUANTITIES {
        sensors.extend((0..n).map(|i| Sensor::point(format!("{q:?} {i}"), i, n, q)));
    }
    for q in QUANTITIES {
        sensors.push(Sensor {
            name: format!("{q:?} combination"),
            weights: weights.to_vec(),
            quantity: q,
        });
    }
    let model = model.with_sensors(sensors).unwrap();
    let params = sim_params(Excitation::WhiteNoise, dt, samples, 0.0, 9);
    Simulator::new(&model, &[], params)
        .unwrap()
        .simulate(2)
        .outputs
}

/// max |y_weighted - sum_i w_i y_i| relative to the largest weighted sum, per quantity.
fn worst_mismatch(y: &Mat<f64>, weights: &[f64]) -> f64 {
    let n = weights.len();
    let mut worst = 0.0f64;
    for (qi, _) in QUANTITIES.iter().enumerate() {
        let sums: Vec<f64> = (0..y.nrows())
            .map(|k| (0..n).map(|i| weights[i] * y[(k, qi * n + i)]).sum())
            .collect();
        let scale = sums.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (k, s) in sums.iter().enumerate() {
            worst = worst.max((y[(k, 3 * n + qi)] - s).abs() / scale);
        }
    }
    worst
}

#[test]
fn a_weighted_sensor_reads_the_weighted_sum_of_point_sensors() {
    // Dense simulation (5 DOF).
    let model = five_dof();
    let weights = [0.3, -1.2, 0.0, 2.0, 0.5];
    let y = point_and_weighted(&model, &weights, 0.02, 1500);
    let err = worst_mismatch(&y, &weights);
    assert!(err < 1e-12, "dense: relative mismatch {err:e}");
    // Modal simulation (63 DOF, above MODAL_ABOVE_DOF).
    let truss = Model::from_file(fixture("models/truss-4m.toml")).unwrap();
    let weights: Vec<f64> = (0..truss.n_dof())
        .map(|i| {
            if i % 7 == 0 {
                1.0 - 0.1 * i as f64
            } else {
                0.0
            }
        })
        .collect();
    let y = point_and_weighted(&truss, &weights, 1e-3, 1500);
    let err = worst_mismatch(&y, &weights);
    assert!(err < 1e-12, "modal: relative mismatch {err:e}");
}

#[test]
fn weighted_sensors_come_from_the_model_file() {
    // A displacement sensor at mass 2 and one of the difference of the two.
    let text = model_file(
        TWO_MASS_CHAIN,
        "uniform = 0.02",
        "[[sensors]]\ndof = 2\nquantity = \"displacement\"\n\
         [[sensors]]\nname = \"difference\"\nweights = [-1.0, 1.0]\nquantity = \"displacement\"",
    );
    let model = Model::from_toml_str(&text).unwrap();
    assert_eq!(model.sensors()[0].dof(), Some(1));
    assert_eq!(model.sensors()[1].dof(), None);
    assert_eq!(model.sensors()[1].name, "difference");
    // C of a displacement combination is the weight row itself, followed by zero velocities.
    let ss = model.state_space().unwrap();
    let row: Vec<f64> = (0..4).map(|j| ss.c[(1, j)]).collect();
    assert_eq!(row, vec![-1.0, 1.0, 0.0, 0.0]);
    let error = |bad: &str| model_error(&text.replace("weights = [-1.0, 1.0]", bad));
    let second = Subject::numbered("sensor", 2);
    let e = error("weights = [-1.0, 1.0, 0.0]");
    assert!(
        matches!(&e, StructureError::WeightCount { what, found: 3, dofs: 2 } if *what == second),
        "{e}"
    );
    let e = error("weights = [0.0, 0.0]");
    assert!(
        matches!(&e, StructureError::BadWeights {
            what,
            expected: "finite and not all zero",
        } if *what == second),
        "{e}"
    );
    let e = error("weights = [-1.0, 1.0]\ndof = 1");
    assert!(
        matches!(&e, StructureError::Needs { what, needs }
            if *what == second && needs.starts_with("exactly one of")),
        "{e}"
    );
    let e = model
        .with_sensors(vec![Sensor {
            name: "short".into(),
            weights: vec![1.0],
            quantity: Quantity::Velocity,
        }])
        .unwrap_err();
    assert!(
        matches!(&e, StructureError::WeightCount { what, found: 1, dofs: 2 }
            if *what == Subject::numbered("sensor", 1)),
        "{e}"
    );
}
