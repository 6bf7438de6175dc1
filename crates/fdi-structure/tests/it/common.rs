use std::path::PathBuf;

use fdi_structure::Model;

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
