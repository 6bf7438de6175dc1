//! Actuator and damping specifications that cannot be built: each refused with the
//! 1-based number of the part at fault.

use fdi_structure::{Model, StructureError};

use crate::common::{cantilever, model_error, out_of_range};

/// The cantilever with a good first actuator, then `second`, and `damping`.
fn with_actuators(second: &str, damping: &str) -> String {
    cantilever(&format!(
        r#"
[damping]
{damping}
[[actuators]]
node = 5
vector = [0.0, 0.0, 1.0]
[[actuators]]
{second}
[[sensors]]
node = 5
direction = "z"
quantity = "displacement"
"#
    ))
}

#[test]
fn a_force_vector_must_be_finite_non_zero_and_alone() {
    let good = "node = 4\nvector = [0.0, 1.0, 0.0]";
    let model = Model::from_toml_str(&with_actuators(good, "uniform = 0.01")).unwrap();
    assert_eq!(model.actuators().len(), 2);
    // A zero component is fine; all zero, a non-finite one, or weights beside it are not.
    for second in [
        "node = 4\nvector = [0.0, 0.0, 0.0]",
        "node = 4\nvector = [nan, 0.0, 1.0]",
        "node = 4\nvector = [0.0, 1.0, 0.0]\nweights = [1.0]",
    ] {
        let e = model_error(&with_actuators(second, "uniform = 0.01"));
        assert!(
            matches!(e, StructureError::ForceVector { actuator: 2 }),
            "{second}: {e}"
        );
    }
}

#[test]
fn an_actuator_with_two_placements_is_named_by_its_number() {
    let e = model_error(&with_actuators(
        "dof = 3\nnode = 4\ndirection = \"y\"",
        "uniform = 0.01",
    ));
    let StructureError::Needs { what, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!((what.kind, what.number), ("actuator", Some(2)), "{e}");
}

#[test]
fn rayleigh_coefficients_must_be_finite_and_non_negative() {
    let good = "node = 4\nvector = [0.0, 1.0, 0.0]";
    for (damping, quantity, value) in [
        (
            "rayleigh = { mass = -1.0, stiffness = 1e-4 }",
            "mass coefficient",
            -1.0,
        ),
        (
            "rayleigh = { mass = 0.1, stiffness = -2.0 }",
            "stiffness coefficient",
            -2.0,
        ),
    ] {
        let e = model_error(&with_actuators(good, damping));
        let (what, q, v, _) = out_of_range(&e);
        assert_eq!(
            (what.kind, q, v),
            ("Rayleigh damping", Some(quantity), value),
            "{e}"
        );
    }
    let ok = Model::from_toml_str(&with_actuators(
        good,
        "rayleigh = { mass = 0.1, stiffness = 1e-4 }",
    ));
    assert!(ok.is_ok(), "{:?}", ok.err().map(|e| e.to_string()));
}

#[test]
fn an_actuator_force_pattern_of_the_wrong_length_is_named_by_its_number() {
    let e = model_error(&with_actuators("weights = [1.0, 0.0]", "uniform = 0.01"));
    let StructureError::WeightCount { what, found, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(
        (what.kind, what.number, *found),
        ("actuator", Some(2), 2),
        "{e}"
    );
}
