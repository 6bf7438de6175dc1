use std::path::PathBuf;

use faer::MatRef;
use fdi_structure::{
    Excitation, Fault, Model, SimulationParams, StructuralChange, StructureError, rms,
};

pub const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

pub fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

pub fn five_dof() -> Model {
    Model::from_file(fixture("models/five-dof.toml")).unwrap()
}

/// Reference values of `shared/reference/README.md` (computed independently from Eq. 4).
pub const F_N_HEALTHY: [f64; 5] = [2.53061, 4.15980, 6.04290, 8.14805, 9.59529];
pub const F_D_HEALTHY: [f64; 5] = [2.52947, 4.15850, 6.04170, 8.14713, 9.59481];
pub const F_N_DAMAGED: [f64; 5] = [2.77350, 4.14970, 5.98753, 6.44132, 11.81740];
pub const F_D_DAMAGED: [f64; 5] = [2.77225, 4.14840, 5.98633, 6.44059, 11.81681];

/// The `[structure]` body of two masses (2 and 1 kg) between three springs (10, 20 and 30 N/m).
pub const TWO_MASS_CHAIN: &str =
    "kind = \"chain\"\nmasses = [2.0, 1.0]\nsprings = [10.0, 20.0, 30.0]\ngrounded = \"both\"";

/// A velocity sensor at DOF 2, as a `[[sensors]]` table.
pub const VELOCITY_AT_2: &str = "[[sensors]]\ndof = 2\nquantity = \"velocity\"";

/// A model file pushed at DOF 1: the `[structure]` table's body, the `[damping]` table's body,
/// then the `[[sensors]]` tables.
pub fn model_file(structure: &str, damping: &str, sensors: &str) -> String {
    format!("[structure]\n{structure}\n[damping]\n{damping}\n[[actuators]]\ndof = 1\n{sensors}\n")
}

/// The message of the error of reading the model file `text`.
pub fn model_err(text: &str) -> String {
    model_error(text).to_string()
}

/// The error of reading the model file `text`.
pub fn model_error(text: &str) -> StructureError {
    Model::from_toml_str(text).unwrap_err()
}

/// The structural change of a fault spec such as `element:2:scale=0.5` (1-based).
pub fn structural(spec: &str) -> StructuralChange {
    let Fault::Structural(change) = spec.parse::<Fault>().unwrap() else {
        panic!("{spec} is not structural")
    };
    change
}

/// The natural frequencies (Hz) of `model` after the structural fault `spec`.
pub fn frequencies_after(model: &Model, spec: &str) -> Vec<f64> {
    model
        .with_changes(&[structural(spec)])
        .unwrap()
        .modal()
        .unwrap()
        .natural_frequencies_hz
}

/// Simulation settings.
pub fn sim_params(
    excitation: Excitation,
    dt: f64,
    samples: usize,
    noise_level: f64,
    seed: u64,
) -> SimulationParams {
    SimulationParams {
        dt,
        samples,
        excitation,
        noise_level,
        seed,
    }
}

/// The model has `(dofs, actuators, sensors)`.
pub fn assert_sizes(model: &Model, sizes: (usize, usize, usize)) {
    assert_eq!(
        (
            model.n_dof(),
            model.actuators().len(),
            model.sensors().len()
        ),
        sizes,
        "{}: DOFs, actuators and sensors",
        model.name()
    );
}

/// Every column of `noise` has an RMS of `level` times that of the same column of `signal`,
/// within the relative tolerance `within` (`what` names the columns in a failure).
pub fn assert_noise_level(
    noise: MatRef<'_, f64>,
    signal: MatRef<'_, f64>,
    level: f64,
    within: f64,
    what: &str,
) {
    for j in 0..signal.ncols() {
        let ratio = rms(noise, j) / rms(signal, j);
        assert!(
            (ratio - level).abs() < level * within,
            "{what} {}: {ratio}",
            j + 1
        );
    }
}
