use std::sync::LazyLock;

use fdi_structure::{Model, StructureError};

use crate::common::*;

/// The two-mass chain with modal damping and a velocity sensor at mass 2.
static BASE: LazyLock<String> =
    LazyLock::new(|| model_file(TWO_MASS_CHAIN, "modal = [0.01, 0.02]", VELOCITY_AT_2));

#[test]
fn chain_and_matrix_forms_agree() {
    let chain = Model::from_toml_str(&BASE).unwrap();
    let matrices = BASE.replace(
        TWO_MASS_CHAIN,
        "kind = \"matrices\"\nmass = [[2.0, 0.0], [0.0, 1.0]]\nstiffness = [[30.0, -20.0], [-20.0, 50.0]]",
    );
    assert_ne!(matrices, *BASE, "the matrices replace the chain");
    let full = Model::from_toml_str(&matrices).unwrap();
    let (a, b) = (chain.modal().unwrap(), full.modal().unwrap());
    for (x, y) in a
        .natural_frequencies_hz
        .iter()
        .zip(&b.natural_frequencies_hz)
    {
        assert!((x - y).abs() < 1e-12);
    }
}

#[test]
fn grounding_sets_the_spring_count() {
    for (grounded, springs, k11) in [
        ("left", "[10.0, 20.0]", 30.0),
        ("right", "[20.0, 30.0]", 20.0),
    ] {
        let text = BASE
            .replace("grounded = \"both\"", &format!("grounded = \"{grounded}\""))
            .replace("[10.0, 20.0, 30.0]", springs);
        let model = Model::from_toml_str(&text).unwrap();
        assert_eq!(model.stiffness_matrix()[(0, 0)], k11);
    }
    let free = BASE
        .replace("grounded = \"both\"", "grounded = \"none\"")
        .replace("[10.0, 20.0, 30.0]", "[20.0]");
    let modal = Model::from_toml_str(&free).unwrap().modal().unwrap();
    assert!(
        modal.natural_frequencies_hz[0].abs() < 1e-6,
        "rigid-body mode at 0 Hz"
    );
    // Free-free: omega^2 = k (1/m1 + 1/m2).
    let w = (20.0f64 * (0.5 + 1.0)).sqrt();
    assert!((modal.natural_frequencies_hz[1] - w / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
}

#[test]
fn unknown_keys_are_named() {
    let e = model_err(&BASE.replace("grounded = \"both\"", "grounded = \"both\"\nstifness = 3"));
    assert!(e.contains("stifness"), "{e}");
    let e = model_err(&format!("colour = \"red\"\n{}", *BASE));
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn out_of_range_values_are_rejected() {
    let cases = [
        (BASE.replace("[2.0, 1.0]", "[-2.0, 1.0]"), "mass 1"),
        (
            BASE.replace("[10.0, 20.0, 30.0]", "[10.0, 20.0]"),
            "needs 3 springs",
        ),
        (BASE.replace("[0.01, 0.02]", "[0.01, 1.0]"), "mode 2"),
        (BASE.replace("[0.01, 0.02]", "[0.01]"), "one ratio per mode"),
        (BASE.replace("dof = 2", "dof = 3"), "sensor 1"),
        (
            BASE.replace("[[actuators]]\ndof = 1", "[[actuators]]"),
            "exactly one of",
        ),
        (
            BASE.replace("quantity = \"velocity\"", "quantity = \"strain\""),
            "strain",
        ),
    ];
    for (text, needle) in cases {
        let e = model_err(&text);
        assert!(e.contains(needle), "expected '{needle}' in: {e}");
    }
}

#[test]
fn matrices_must_be_square_symmetric_and_definite() {
    let with = |m: &str, k: &str| {
        BASE.replace(
            TWO_MASS_CHAIN,
            &format!("kind = \"matrices\"\nmass = {m}\nstiffness = {k}"),
        )
    };
    let e = model_err(&with(
        "[[1.0, 0.0], [0.0, 1.0]]",
        "[[2.0, -1.0], [-1.5, 2.0]]",
    ));
    assert!(e.contains("not symmetric"), "{e}");
    let e = model_err(&with("[[1.0, 0.0], [0.0]]", "[[2.0, -1.0], [-1.0, 2.0]]"));
    assert!(e.contains("row 2"), "{e}");
    let e = Model::from_toml_str(&with(
        "[[1.0, 2.0], [2.0, 1.0]]",
        "[[2.0, -1.0], [-1.0, 2.0]]",
    ))
    .unwrap_err();
    assert!(matches!(e, StructureError::MassNotPositiveDefinite), "{e}");
    let e = Model::from_toml_str(&with(
        "[[1.0, 0.0], [0.0, 1.0]]",
        "[[1.0, 3.0], [3.0, 1.0]]",
    ))
    .unwrap_err();
    assert!(
        matches!(e, StructureError::StiffnessIndefinite { .. }),
        "{e}"
    );
}

#[test]
fn missing_file_and_bad_toml_name_the_file() {
    let missing = "/nonexistent/model.toml";
    let e = Model::from_file(missing).unwrap_err().to_string();
    assert!(e.contains(missing), "{e}");
    let dir = std::env::temp_dir().join(format!("fdi-structure-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.toml");
    std::fs::write(&path, "[structure\nkind = 1").unwrap();
    let e = Model::from_file(&path).unwrap_err().to_string();
    assert!(e.contains("broken.toml") && e.contains("line"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fixture_is_the_papers_configuration() {
    let model = five_dof();
    assert_eq!(model.n_dof(), 5);
    let dofs: Vec<usize> = model
        .actuators()
        .iter()
        .map(|a| a.weights.iter().position(|w| *w == 1.0).unwrap() + 1)
        .collect();
    assert_eq!(dofs, vec![1, 3, 5]);
    assert_eq!(model.sensors().len(), 5);
}

#[test]
fn dynamics_no_test_can_record_are_refused() {
    // The two-mass chain's masses are 2 and 1 kg (modes near 0.6 and 1.0 Hz).
    let cases = [
        // 1e-300 kg: a mode near 1e150 Hz.
        ("masses = [2.0, 1.0e-300]", "above 1e9 Hz"),
        // 1e-17 kg: a mode near 3.6e8 Hz, and the 0.73 Hz one lost to round-off.
        ("masses = [2.0, 1.0e-17]", "lost to round-off"),
    ];
    for (masses, needle) in cases {
        let text = BASE.replace("masses = [2.0, 1.0]", masses);
        assert_ne!(text, *BASE, "{masses}");
        match Model::from_toml_str(&text) {
            Err(StructureError::InvalidModel(m)) => assert!(m.contains(needle), "{masses}: {m}"),
            other => panic!("{masses}: {other:?}"),
        }
    }
    // A spread of 1e4 (a stiff and a soft part) is a structure, not a unit error.
    let text = BASE.replace("masses = [2.0, 1.0]", "masses = [2.0, 1.0e-7]");
    let model = Model::from_toml_str(&text).unwrap();
    let f = model.modal().unwrap().natural_frequencies_hz;
    assert!(f[1] / f[0] > 1e3 && f[1] / f[0] < 1e5, "{f:?}");
}
