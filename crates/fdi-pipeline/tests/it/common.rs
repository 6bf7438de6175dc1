//! What several test modules simulate: the 5-DOF study structure under white noise.

use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};

/// The 5-DOF model with `faults`, 2000 samples at 0.02 s of white noise with 5 % noise, from
/// `seed`.
pub fn five_dof(faults: &[Fault], seed: u64) -> Simulator {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/models/five-dof.toml");
    let params = SimulationParams {
        dt: 0.02,
        samples: 2000,
        excitation: Excitation::WhiteNoise,
        noise_level: 0.05,
        seed,
    };
    Simulator::new(&Model::from_file(path).unwrap(), faults, params).unwrap()
}

/// [`five_dof`] with faults written as specs (`sensor:2:gain=0.5`).
pub fn five_dof_with(specs: &[&str], seed: u64) -> Simulator {
    let faults: Vec<Fault> = specs.iter().map(|s| s.parse().unwrap()).collect();
    five_dof(&faults, seed)
}
