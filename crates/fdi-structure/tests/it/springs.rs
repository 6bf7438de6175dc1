//! Spring supports of frames and trusses.

use faer::Mat;
use fdi_structure::{Direction, Model, Structure, StructureError, Subject};

use crate::common::*;

const E: f64 = 7.0e10;
const AREA: f64 = 1.0e-4;
const DENSITY: f64 = 2700.0;

/// One bar along x from a pinned node 1 to node 2 (2 m), which carries 3 kg, is held in `fixed`
/// and rests on `springs` (TOML tables).
fn bar(fixed: &str, springs: &str) -> String {
    format!(
        r#"
[structure]
kind = "truss"
nodes = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]]
[structure.sections.s]
e = {E}
density = {DENSITY}
area = {AREA}
[[structure.elements]]
kind = "bar"
nodes = [1, 2]
section = "s"
[[structure.supports]]
node = 1
[[structure.supports]]
node = 2
fixed = [{fixed}]
[[structure.point_masses]]
node = 2
mass = 3.0
{springs}
[damping]
uniform = 0.01
"#
    )
}

fn spring(node: usize, direction: &str, k: f64) -> String {
    format!(
        "[[structure.springs]]\nnode = {node}\ndirection = \"{direction}\"\nstiffness = {k:?}\n"
    )
}

#[test]
fn a_bar_on_springs_has_the_exact_frequencies() {
    // Node 2 carries its point mass and half the bar (lumped): M2 = 3 + rho A L / 2. Along
    // the bar EA/L + k_x; across it only the spring k_y (a bar has no lateral stiffness).
    let (kx, ky) = (2.0e6, 5.0e3);
    let m2 = 3.0 + 0.5 * DENSITY * AREA * 2.0;
    let text = bar(
        "\"z\"",
        &format!("{}{}", spring(2, "x", kx), spring(2, "y", ky)),
    );
    let model = Model::from_toml_str(&text).unwrap();
    let f = model.modal().unwrap().natural_frequencies_hz;
    let axial = E * AREA / 2.0;
    let want = [(ky / m2).sqrt(), ((axial + kx) / m2).sqrt()];
    for (got, w) in f.iter().zip(want) {
        assert!(
            (got * TWO_PI - w).abs() < 1e-12 * w,
            "{got} vs {}",
            w / TWO_PI
        );
    }
    // spring:N scales support spring N of a frame or truss.
    let f = frequencies_after(&model, "spring:2:scale=0.25")[0];
    assert!((f * TWO_PI - (0.25 * ky / m2).sqrt()).abs() < 1e-12 * f * TWO_PI);
}

#[test]
fn a_frame_spring_is_added_before_the_rotations_are_condensed() {
    // A lumped-mass cantilever (rotations condensed) with a rotational spring k_r about y at
    // its tip: beam theory gives the tip flexibility [[L^3/3EI, L^2/2EI], [L^2/2EI, L/EI]] for
    // (force, moment); adding k_r to the inverse's rotational entry and inverting again gives
    // the tip deflection under a unit vertical load, exact for cubic beam elements.
    let ((e, iz), l, kr) = (CANTILEVER_EI, 2.0f64, 4.0e4f64);
    let text = cantilever(&format!(
        r#"
[[structure.springs]]
name = "tip rotation"
node = 5
direction = "ry"
stiffness = {kr:e}
[damping]
uniform = 0.01
"#
    ));
    let model = Model::from_toml_str(&text).unwrap();
    let Structure::Frame(frame) = model.structure() else {
        panic!("not a frame")
    };
    assert_eq!(model.n_dof(), 12, "rotations condensed");
    let tip = frame.dof(4, Direction::Z).unwrap();
    let f = Mat::from_fn(model.n_dof(), 1, |i, _| if i == tip { 1.0 } else { 0.0 });
    let u = faer::linalg::solvers::Solve::solve(&model.stiffness_matrix().partial_piv_lu(), &f);
    let ei = e * iz;
    let (a, b, c) = (l.powi(3) / (3.0 * ei), l * l / (2.0 * ei), l / ei);
    let det = a * c - b * b;
    let (k11, k12, k22) = (c / det, -b / det, a / det + kr);
    let want = k22 / (k11 * k22 - k12 * k12);
    assert!(
        (u[(tip, 0)] - want).abs() < 1e-9 * want,
        "{} vs {want}",
        u[(tip, 0)]
    );
    // Without the spring the tip is softer: L^3 / 3EI.
    assert!(want < a);
}

#[test]
fn invalid_springs_are_rejected() {
    let error = |springs: &str| model_error(&bar("\"y\", \"z\"", springs));
    let first = Subject::numbered("spring", 1);
    let e = error(&spring(2, "y", 1.0));
    assert!(
        matches!(&e, StructureError::NoSuchDof { what, node: 2, direction: Direction::Y }
            if *what == first),
        "{e}"
    );
    let e = error(&spring(3, "x", 1.0));
    assert!(
        matches!(&e, StructureError::NodeOutOfRange { what, node: 3, count: 2 } if *what == first),
        "{e}"
    );
    let e = error(&spring(2, "rx", 1.0));
    assert!(
        matches!(&e, StructureError::TrussRotation { what, direction: Direction::Rx }
            if *what == first),
        "{e}"
    );
    let e = error(&format!("{}{}", spring(2, "x", 1.0), spring(2, "x", -2.0)));
    let second = Subject::numbered("spring", 2);
    assert_eq!(
        out_of_range(&e),
        (&second, Some("stiffness"), -2.0, "positive")
    );
    // A frame without springs still says how to damage it.
    let model = Model::from_toml_str(&bar("\"y\", \"z\"", "")).unwrap();
    assert_inapplicable(
        &model,
        "spring:1:scale=0.5",
        "the frame or truss",
        "support springs",
    );
}
