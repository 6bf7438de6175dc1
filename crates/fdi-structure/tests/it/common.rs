use std::path::PathBuf;

use faer::MatRef;
use fdi_structure::{
    Excitation, Fault, Model, SimulationParams, StructuralChange, StructureError, Subject, rms,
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

/// Natural and damped frequencies (Hz) of the 5-DOF model, healthy and with m4 and k2 halved:
/// `fixtures/reference/five-dof-*.json`, derived with numpy/scipy from the model file by
/// `fixtures/reference/five_dof_frequencies.py` (see `fixtures/reference/README.md`).
pub const F_N_HEALTHY: [f64; 5] =
    include!("../../../../fixtures/reference/five-dof-natural-hz.json");
pub const F_D_HEALTHY: [f64; 5] =
    include!("../../../../fixtures/reference/five-dof-damped-hz.json");
pub const F_N_DAMAGED: [f64; 5] =
    include!("../../../../fixtures/reference/five-dof-damaged-natural-hz.json");
pub const F_D_DAMAGED: [f64; 5] =
    include!("../../../../fixtures/reference/five-dof-damaged-damped-hz.json");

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

/// The part, quantity, value and rule of an out-of-range error, to compare as one.
pub fn out_of_range(e: &StructureError) -> (&Subject, Option<&str>, f64, &str) {
    let StructureError::OutOfRange {
        what,
        quantity,
        value,
        expected,
    } = e
    else {
        panic!("not an out-of-range value: {e}")
    };
    (what, *quantity, *value, expected)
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

/// The error of applying the structural fault `spec` (1-based, as in a file) to `model`.
pub fn change_error(model: &Model, spec: &str) -> StructureError {
    model.with_changes(&[structural(spec)]).unwrap_err()
}

/// Asserts that the structural fault `spec` finds nothing to change in `model`, `structure`
/// having no `lacks`, and that the error says to scale an element instead.
pub fn assert_inapplicable(model: &Model, spec: &str, structure: &str, lacks: &str) {
    let e = change_error(model, spec);
    assert!(
        matches!(&e, StructureError::InapplicableChange { structure: s, lacks: l, instead: "an element" }
            if *s == structure && *l == lacks),
        "{spec}: {e}"
    );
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

/// Young's modulus (Pa) and bending inertia about z (m^4) of [`cantilever`]'s beams.
pub const CANTILEVER_EI: (f64, f64) = (2.0e11, 3.0e-7);

/// A 2 m cantilever frame along x: four steel beam elements (nodes 1 to 5, 0.5 m apart), lumped
/// mass, node 1 clamped; `rest` (springs, damping, actuators, sensors) follows.
pub fn cantilever(rest: &str) -> String {
    let (e, iz) = CANTILEVER_EI;
    let elements: String = (1..5)
        .map(|i| {
            format!(
                "[[structure.elements]]\nkind = \"beam\"\nnodes = [{i}, {}]\nsection = \"s\"\n",
                i + 1
            )
        })
        .collect();
    format!(
        r#"
[structure]
kind = "frame"
mass = "lumped"
nodes = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0], [1.5, 0.0, 0.0], [2.0, 0.0, 0.0]]
[structure.sections.s]
e = {e:e}
g = 8.0e10
density = 7850.0
area = 1.0e-3
iy = 2.0e-7
iz = {iz:e}
j = 4.0e-7
{elements}
[[structure.supports]]
node = 1
{rest}"#
    )
}
