//! The `kind = "elements"` structure: springs, rank-one elements and element matrices.

use fdi_structure::{Model, StructureError, Subject};

use crate::common::*;

/// Three springs (ground-1, 1-2, 2-ground) as elements.
const SPRINGS: &str = "[[structure.elements]]\nname = \"left wall\"\nstiffness = 10.0\ndofs = [1]\n\
                       [[structure.elements]]\nstiffness = 20.0\ndofs = [2, 1]\n\
                       [[structure.elements]]\nstiffness = 30.0\ndofs = [2]";

/// Two masses (2 and 1 kg) held by the elements `body`, with a velocity sensor at mass 2.
fn with_elements(body: &str) -> String {
    model_file(
        &format!("kind = \"elements\"\nmasses = [2.0, 1.0]\n{body}"),
        "uniform = 0.01",
        VELOCITY_AT_2,
    )
}

#[test]
fn springs_as_elements_match_the_chain_and_the_closed_form() {
    let text = with_elements(SPRINGS);
    let elements = Model::from_toml_str(&text).unwrap();
    let chain = text.replace(
        &format!("kind = \"elements\"\nmasses = [2.0, 1.0]\n{SPRINGS}"),
        TWO_MASS_CHAIN,
    );
    assert_ne!(chain, text, "the chain replaces the elements");
    let chain = Model::from_toml_str(&chain).unwrap();
    assert_eq!(elements.stiffness_matrix(), chain.stiffness_matrix());
    assert_eq!(elements.mass_matrix(), chain.mass_matrix());
    // det(K - w^2 M) = (30 - 2 w^2)(50 - w^2) - 400 = 0: w^2 = 10 and 55.
    let f = elements.modal().unwrap().natural_frequencies_hz;
    assert!((f[0] - 10f64.sqrt() / TWO_PI).abs() < 1e-12, "{}", f[0]);
    assert!((f[1] - 55f64.sqrt() / TWO_PI).abs() < 1e-12, "{}", f[1]);
}

#[test]
fn weights_and_matrices_are_the_same_spring() {
    let spring = "[[structure.elements]]\nstiffness = 10.0\ndofs = [1]\n[[structure.elements]]\n\
                  stiffness = 30.0\ndofs = [2]\n";
    let forms = [
        "[[structure.elements]]\nstiffness = 20.0\ndofs = [1, 2]",
        "[[structure.elements]]\nstiffness = 20.0\nweights = [-1.0, 1.0]",
        "[[structure.elements]]\nstiffness = 20.0\ndofs = [1, 2]\nmatrix = [[1.0, -1.0], [-1.0, \
         1.0]]",
        "[[structure.elements]]\ndofs = [2, 1]\nmatrix = [[20.0, -20.0], [-20.0, 20.0]]",
    ];
    // K = [[30, -20], [-20, 50]], written out by hand.
    let want = [[30.0, -20.0], [-20.0, 50.0]];
    for form in forms {
        let k = Model::from_toml_str(&with_elements(&format!("{spring}{form}")))
            .unwrap()
            .stiffness_matrix();
        for (i, row) in want.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert_eq!(k[(i, j)], *w, "{form}: entry ({i}, {j})");
            }
        }
    }
}

#[test]
fn a_symmetric_rigid_floor_separates_into_x_y_and_torsion() {
    // One rigid floor, DOFs (u_x, u_y, theta) at its centre of mass; x column lines at
    // y = -3 and +3 m (k each), y lines at x = -5 and +5 m (k' each). Each line is k w w' on
    // its drift: w = e_x - y e_theta for an x line, e_y + x e_theta for a y line.
    let (m, j, k, kp) = (1.0e5f64, 2.0e6f64, 2.0e7f64, 3.0e7f64);
    let text = format!(
        r#"
[structure]
kind = "elements"
mass = [[{m}, 0.0, 0.0], [0.0, {m}, 0.0], [0.0, 0.0, {j}]]
[[structure.elements]]
stiffness = {k}
weights = [1.0, 0.0, 3.0]
[[structure.elements]]
stiffness = {k}
weights = [1.0, 0.0, -3.0]
[[structure.elements]]
stiffness = {kp}
weights = [0.0, 1.0, -5.0]
[[structure.elements]]
stiffness = {kp}
weights = [0.0, 1.0, 5.0]
[damping]
uniform = 0.01
"#
    );
    let model = Model::from_toml_str(&text).unwrap();
    let mut want = [
        (2.0 * k / m).sqrt(),
        (2.0 * kp / m).sqrt(),
        ((2.0 * k * 9.0 + 2.0 * kp * 25.0) / j).sqrt(),
    ];
    want.sort_by(f64::total_cmp);
    let f = model.modal().unwrap().natural_frequencies_hz;
    for (got, w) in f.iter().zip(want) {
        assert!(
            (got - w / TWO_PI).abs() < 1e-10 * w,
            "{got} vs {}",
            w / TWO_PI
        );
    }
}

#[test]
fn element_faults_scale_one_element() {
    // One mass on two ground springs (300 and 100 N/m): halving the second leaves 350 N/m.
    let text = r#"
[structure]
kind = "elements"
masses = [1.0]
[[structure.elements]]
stiffness = 300.0
dofs = [1]
[[structure.elements]]
name = "weak"
stiffness = 100.0
weights = [1.0]
[damping]
uniform = 0.02
"#;
    let model = Model::from_toml_str(text).unwrap();
    let f = frequencies_after(&model, "element:2:scale=0.5")[0];
    assert!((f - 350f64.sqrt() / TWO_PI).abs() < 1e-12);
    // A mass change of an elements model scales the diagonal of M: 400 N/m on 2 kg.
    let f = frequencies_after(&model, "mass:1:scale=2")[0];
    assert!((f - 200f64.sqrt() / TWO_PI).abs() < 1e-12);
    let e = change_error(&model, "element:3:scale=0.5");
    assert!(
        matches!(
            e,
            StructureError::IndexOutOfRange {
                what: "element",
                index: 3,
                count: 2,
            }
        ),
        "{e}"
    );
    assert_inapplicable(
        &model,
        "spring:1:scale=0.5",
        "the elements model",
        "springs",
    );
}

/// Whether an error is the one expected.
type Check = fn(&StructureError) -> bool;

/// Element `number` (1-based) of the file, unnamed.
fn element(number: usize) -> Subject {
    Subject::numbered("element", number)
}

#[test]
fn invalid_elements_are_rejected_by_number() {
    let cases: [(&str, Check); 10] = [
        (
            "[[structure.elements]]\nstiffness = 1.0\ndofs = [1, 3]",
            |e| {
                matches!(e, StructureError::DofOutOfRange { what, dof: 3, count: 2 }
                if *what == element(1))
            },
        ),
        (
            "[[structure.elements]]\nname = \"brace\"\nstiffness = 1.0\ndofs = [2, 2]",
            |e| {
                matches!(e, StructureError::RepeatedDof { what, dof: 2 }
                    if *what == element(1).named(Some("brace".into())))
            },
        ),
        (
            "[[structure.elements]]\nstiffness = 1.0\nweights = [1.0]",
            |e| {
                matches!(e, StructureError::WeightCount { what, found: 1, dofs: 2 }
                if *what == element(1))
            },
        ),
        ("[[structure.elements]]\nstiffness = 0.0\ndofs = [1]", |e| {
            matches!(e, StructureError::OutOfRange {
                what,
                quantity: Some("stiffness"),
                value,
                expected: "positive",
            } if *what == element(1) && *value == 0.0)
        }),
        ("[[structure.elements]]\ndofs = [1]", |e| {
            matches!(e, StructureError::Needs { what, needs: "a `stiffness`" }
                if *what == element(1))
        }),
        (
            "[[structure.elements]]\nstiffness = 1.0\ndofs = [1]\nweights = [1.0, 0.0]",
            |e| {
                matches!(e, StructureError::Needs { what, needs }
                    if *what == element(1) && needs.starts_with("exactly one of `dofs`"))
            },
        ),
        (
            "[[structure.elements]]\nstiffness = 1.0\ndofs = [1]\n[[structure.elements]]\ndofs = \
             [1, 2]\nmatrix = [[1.0, 2.0], [0.0, 1.0]]",
            |e| {
                matches!(e, StructureError::Asymmetric { matrix, row: 2, col: 1, value, mirror }
                    if *matrix == element(2) && *value == 0.0 && *mirror == 2.0)
            },
        ),
        (
            "[[structure.elements]]\ndofs = [1, 2]\nmatrix = [[1.0, 2.0], [2.0, 1.0]]",
            |e| {
                matches!(e, StructureError::NotSemiDefinite { matrix, eigenvalue }
                    if *matrix == element(1) && (eigenvalue + 1.0).abs() < 1e-12)
            },
        ),
        (
            "[[structure.elements]]\ndofs = [1, 2]\nmatrix = [[1.0]]",
            |e| {
                matches!(e, StructureError::ElementMatrixSize { what, dofs: 2, rows: 1 }
                if *what == element(1))
            },
        ),
        // A schema error is the TOML reader's, named by its text.
        (
            "[[structure.elements]]\nstiffness = 1.0\ndofs = [1, 2]\ncolour = 3",
            |e| matches!(e, StructureError::Parse { .. }) && e.to_string().contains("colour"),
        ),
    ];
    for (body, check) in cases {
        let e = model_error(&with_elements(body));
        assert!(check(&e), "{body}: {e}");
    }
}

#[test]
fn an_elements_model_has_one_mass_form_and_may_be_free() {
    let both = with_elements("[[structure.elements]]\nstiffness = 1.0\ndofs = [1]")
        .replace("masses = [2.0, 1.0]", "masses = [2.0, 1.0]\nmass = [[2.0]]");
    let e = model_error(&both);
    assert!(
        matches!(&e, StructureError::Needs { what, needs }
            if *what == Subject::new("an elements model")
                && needs.starts_with("exactly one of `mass`")),
        "{e}"
    );
    // A spring network may still leave a mechanism; only a negative K is rejected.
    let free = Model::from_toml_str(&with_elements(
        "[[structure.elements]]\nstiffness = 6.0\ndofs = [1, 2]",
    ))
    .unwrap();
    let f = free.modal().unwrap().natural_frequencies_hz;
    // Free-free pair: w^2 = k (1/m1 + 1/m2) = 6 * 1.5.
    assert!(f[0].abs() < 1e-6 && (f[1] - 9f64.sqrt() / TWO_PI).abs() < 1e-12);
}
