//! Unit tests of the frame and truss elements against beam theory.

use super::*;
use crate::error::Subject;
use std::collections::BTreeMap;

fn steel() -> Section {
    Section {
        e: 2.0e11,
        g: 8.0e10,
        density: 7850.0,
        area: 1e-3,
        iy: 2e-7,
        iz: 3e-7,
        j: 4e-7,
    }
}

/// A member of `kind` from node `a` to node `b` (1-based), of the section named `section`.
fn member(kind: ElementKind, a: usize, b: usize, section: &str) -> ElementSpec {
    ElementSpec {
        kind,
        nodes: [a, b],
        section: section.into(),
        name: None,
    }
}

/// `segments` members of `kind` in a line from node 1 to node `segments + 1`.
fn line(kind: ElementKind, segments: usize) -> Vec<ElementSpec> {
    (0..segments)
        .map(|i| member(kind, i + 1, i + 2, "s"))
        .collect()
}

/// Node 1 held in every direction.
fn clamped_root() -> SupportSpec {
    SupportSpec {
        node: 1,
        fixed: vec![],
    }
}

/// A frame with `dofs` per node whose one section, "s", is [`steel`], without point masses.
fn steel_frame(
    dofs: usize,
    mass: MassModel,
    nodes: Vec<[f64; 3]>,
    elements: &[ElementSpec],
    supports: &[SupportSpec],
) -> Result<FrameModel> {
    let mut sections = BTreeMap::new();
    sections.insert("s".to_string(), steel());
    FrameModel::new(dofs, mass, nodes, &sections, elements, supports, &[])
}

fn cantilever(segments: usize, kind: ElementKind) -> FrameModel {
    let l = 2.0;
    let nodes: Vec<[f64; 3]> = (0..=segments)
        .map(|i| [l * i as f64 / segments as f64, 0.0, 0.0])
        .collect();
    // A bar line has no lateral stiffness: hold its nodes laterally.
    let mut supports = vec![clamped_root()];
    if kind == ElementKind::Bar {
        for n in 2..=segments + 1 {
            supports.push(SupportSpec {
                node: n,
                fixed: vec![Direction::Y, Direction::Z],
            });
        }
    }
    let dofs = if kind == ElementKind::Beam { 6 } else { 3 };
    steel_frame(
        dofs,
        MassModel::Consistent,
        nodes,
        &line(kind, segments),
        &supports,
    )
    .unwrap()
}

/// Tip deflection under a unit tip load: K u = f.
fn tip(model: &FrameModel, direction: Direction) -> f64 {
    let k = model.stiffness();
    let tip = model.nodes.len() - 1;
    let g = model.dof(tip, direction).unwrap();
    let f = Mat::from_fn(model.n_dof, 1, |i, _| if i == g { 1.0 } else { 0.0 });
    let u = faer::linalg::solvers::Solve::solve(&k.partial_piv_lu(), &f);
    u[(g, 0)]
}

/// The tip of a 2 m steel cantilever moves L / EA under a unit axial load.
fn assert_axial_tip(model: &FrameModel) {
    let s = steel();
    let axial = 2.0 / (s.e * s.area);
    assert!((tip(model, Direction::X) - axial).abs() < 1e-12 * axial);
}

#[test]
fn beam_tip_deflections_match_beam_theory() {
    let s = steel();
    let model = cantilever(4, ElementKind::Beam);
    // Axial L / EA; bending L^3 / 3EI about each axis (exact for cubic elements). The local
    // y axis of a horizontal member is vertical, so a global-Z deflection bends about Iz and
    // a global-Y one about Iy.
    assert_axial_tip(&model);
    let wz = 8.0 / (3.0 * s.e * s.iz);
    assert!((tip(&model, Direction::Z) - wz).abs() < 1e-9 * wz);
    let wy = 8.0 / (3.0 * s.e * s.iy);
    assert!((tip(&model, Direction::Y) - wy).abs() < 1e-9 * wy);
    let twist = 2.0 / (s.g * s.j);
    assert!((tip(&model, Direction::Rx) - twist).abs() < 1e-9 * twist);
}

#[test]
fn beam_mass_sums_to_the_member_mass_and_frequencies_converge() {
    let model = cantilever(10, ElementKind::Beam);
    let m = model.mass();
    // Rigid translation along y of all nodes (with the fixed root) carries the free mass.
    let s = steel();
    let total = s.density * s.area * 2.0;
    let y: Vec<usize> = (1..model.nodes.len())
        .map(|n| model.dof(n, Direction::Y).unwrap())
        .collect();
    let mut sum = 0.0;
    for &i in &y {
        for &j in &y {
            sum += m[(i, j)];
        }
    }
    // The fixed root drops M_rr = 156 f and twice M_r2 = 54 f, f = element mass / 420.
    let root_share = total / 10.0 * (156.0 + 2.0 * 54.0) / 420.0;
    assert!(
        (sum - (total - root_share)).abs() < 1e-9 * total,
        "{sum} vs {}",
        total - root_share
    );
    // First bending frequency of a cantilever: (1.8751^2 / 2 pi) sqrt(EI / (rho A L^4)).
    let k = model.stiffness();
    let llt = m.llt(faer::Side::Lower).unwrap();
    let sym = crate::modal::reduced_stiffness(llt.L(), &k);
    let eig = sym.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    let f1 = eig[0].sqrt() / (2.0 * std::f64::consts::PI);
    let exact = 1.875_104_f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (s.e * s.iy.min(s.iz) / (s.density * s.area * 16.0)).sqrt();
    assert!((f1 - exact).abs() < 1e-4 * exact, "{f1} vs {exact}");
}

#[test]
fn lumped_mass_condenses_rotations_exactly() {
    // Static condensation keeps the static response of the translations: the tip deflection
    // of a lumped-mass cantilever is still L^3 / 3EI.
    let s = steel();
    let nodes: Vec<[f64; 3]> = (0..=4).map(|i| [0.5 * i as f64, 0.0, 0.0]).collect();
    let elements = line(ElementKind::Beam, 4);
    let model = steel_frame(6, MassModel::Lumped, nodes, &elements, &[clamped_root()]).unwrap();
    assert_eq!(model.n_dof, 12);
    assert!(model.dof(4, Direction::Rz).is_none());
    let wz = 8.0 / (3.0 * s.e * s.iz);
    assert!((tip(&model, Direction::Z) - wz).abs() < 1e-9 * wz);
    // Lumped mass: half of each element at its ends.
    let m = model.mass();
    let each = s.density * s.area * 0.5;
    let tip_z = model.dof(4, Direction::Z).unwrap();
    assert!((m[(tip_z, tip_z)] - 0.5 * each).abs() < 1e-12);
    let mid_z = model.dof(2, Direction::Z).unwrap();
    assert!((m[(mid_z, mid_z)] - each).abs() < 1e-12);
}

#[test]
fn bars_carry_axial_load_only() {
    let s = steel();
    assert_axial_tip(&cantilever(3, ElementKind::Bar));
    // A bar rotated in space has the same axial stiffness along its own axis.
    let nodes = vec![[0.0; 3], [1.0, 2.0, 2.0]];
    let bar = line(ElementKind::Bar, 1);
    let m = steel_frame(3, MassModel::Consistent, nodes, &bar, &[clamped_root()]).unwrap();
    let k = m.stiffness();
    let e = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
    let axial: f64 = (0..3)
        .map(|i| (0..3).map(|j| e[i] * k[(i, j)] * e[j]).sum::<f64>())
        .sum();
    assert!((axial - s.e * s.area / 3.0).abs() < 1e-9 * axial);
}

/// Whether an error is the one expected.
type Check = fn(&StructureError) -> bool;

#[test]
fn invalid_frames_are_rejected() {
    let nodes = vec![[0.0; 3], [1.0, 0.0, 0.0]];
    let el = |a, b, section| member(ElementKind::Beam, a, b, section);
    let fixed = [clamped_root()];
    let cases: [(_, Check); 3] = [
        (vec![el(1, 3, "s")], |e| {
            matches!(
                e,
                StructureError::ElementNodes {
                    nodes: [1, 3],
                    count: 2,
                    ..
                }
            )
        }),
        (vec![el(1, 1, "s")], |e| {
            matches!(e, StructureError::ElementNodes { nodes: [1, 1], .. })
        }),
        (
            vec![el(1, 2, "t")],
            |e| matches!(e, StructureError::UnknownSection { section, .. } if section == "t"),
        ),
    ];
    for (els, check) in cases {
        let e = steel_frame(6, MassModel::Consistent, nodes.clone(), &els, &fixed).unwrap_err();
        assert!(check(&e), "{e}");
    }
    let e = steel_frame(3, MassModel::Consistent, nodes, &[el(1, 2, "s")], &fixed).unwrap_err();
    assert!(
        matches!(&e, StructureError::TrussBeam { what } if *what == Subject::numbered("element", 1)),
        "{e}"
    );
    let same = vec![[0.0; 3], [0.0; 3]];
    let e = steel_frame(6, MassModel::Consistent, same, &[el(1, 2, "s")], &fixed).unwrap_err();
    assert!(
        matches!(&e, StructureError::ZeroLength { what } if *what == Subject::numbered("element", 1)),
        "{e}"
    );
}
