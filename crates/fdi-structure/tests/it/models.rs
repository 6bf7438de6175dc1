use std::sync::LazyLock;

use fdi_structure::{Grounding, Model, StructureError, Subject};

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

/// The error of the two-mass chain with `from` replaced by `to`.
fn changed(from: &str, to: &str) -> StructureError {
    let text = BASE.replace(from, to);
    assert_ne!(text, *BASE, "{from}");
    model_error(&text)
}

#[test]
fn out_of_range_values_are_rejected() {
    let e = changed("[2.0, 1.0]", "[-2.0, 1.0]");
    let mass = Subject::numbered("mass", 1);
    assert_eq!(out_of_range(&e), (&mass, None, -2.0, "positive"));
    let e = changed("[10.0, 20.0, 30.0]", "[10.0, 20.0]");
    assert!(
        matches!(
            e,
            StructureError::ChainSprings {
                masses: 2,
                grounded: Grounding::Both,
                expected: 3,
                found: 2,
            }
        ),
        "{e}"
    );
    let e = changed("[0.01, 0.02]", "[0.01, 1.0]");
    let mode = Subject::numbered("mode", 2);
    assert_eq!(
        out_of_range(&e),
        (&mode, Some("damping ratio"), 1.0, "in [0, 1)")
    );
    let e = changed("[0.01, 0.02]", "[0.01]");
    assert!(
        matches!(e, StructureError::DampingRatioCount { modes: 2, found: 1 }),
        "{e}"
    );
    let e = changed("dof = 2", "dof = 3");
    assert!(
        matches!(&e, StructureError::DofOutOfRange { what, dof: 3, count: 2 }
            if *what == Subject::numbered("sensor", 1)),
        "{e}"
    );
    let e = changed("[[actuators]]\ndof = 1", "[[actuators]]");
    assert!(
        matches!(&e, StructureError::Needs { what, needs }
            if *what == Subject::numbered("actuator", 1) && needs.starts_with("exactly one of")),
        "{e}"
    );
    // A schema error is the TOML reader's, named by its text.
    let e = changed("quantity = \"velocity\"", "quantity = \"strain\"").to_string();
    assert!(e.contains("strain"), "{e}");
}

#[test]
fn matrices_must_be_square_symmetric_and_definite() {
    let with = |m: &str, k: &str| {
        BASE.replace(
            TWO_MASS_CHAIN,
            &format!("kind = \"matrices\"\nmass = {m}\nstiffness = {k}"),
        )
    };
    let e = model_error(&with(
        "[[1.0, 0.0], [0.0, 1.0]]",
        "[[2.0, -1.0], [-1.5, 2.0]]",
    ));
    assert!(
        matches!(&e, StructureError::Asymmetric { matrix, row: 2, col: 1, value, mirror }
            if *matrix == Subject::new("stiffness") && *value == -1.5 && *mirror == -1.0),
        "{e}"
    );
    let e = model_error(&with("[[1.0, 0.0], [0.0]]", "[[2.0, -1.0], [-1.0, 2.0]]"));
    assert!(
        matches!(&e, StructureError::RaggedMatrix { matrix, rows: 2, row: 2, entries: 1 }
            if *matrix == Subject::new("mass")),
        "{e}"
    );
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
    // 1e-300 kg: a mode near 1e150 Hz.
    let e = changed("masses = [2.0, 1.0]", "masses = [2.0, 1.0e-300]");
    assert!(
        matches!(e, StructureError::FrequencyTooHigh { frequency_hz, limit_hz }
            if frequency_hz > 1e149 && limit_hz == 1e9),
        "{e}"
    );
    // 1e-17 kg: a mode near 3.6e8 Hz, and the 0.73 Hz one lost to round-off.
    let e = changed("masses = [2.0, 1.0]", "masses = [2.0, 1.0e-17]");
    assert!(
        matches!(e, StructureError::ModesLost { lost: 1, rigid_body: 0, highest_hz }
            if highest_hz > 1e8),
        "{e}"
    );
    // A spread of 1e4 (a stiff and a soft part) is a structure, not a unit error.
    let text = BASE.replace("masses = [2.0, 1.0]", "masses = [2.0, 1.0e-7]");
    let model = Model::from_toml_str(&text).unwrap();
    let f = model.modal().unwrap().natural_frequencies_hz;
    assert!(f[1] / f[0] > 1e3 && f[1] / f[0] < 1e5, "{f:?}");
}
