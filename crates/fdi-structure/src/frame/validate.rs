//! Validation of a frame's specification and the numbering of its free degrees of freedom,
//! for [`FrameModel::new`](super::FrameModel::new).

use std::collections::BTreeMap;

use super::{ElementKind, ElementSpec, MassModel, PointMass, Section, SupportSpec, distance};
use crate::error::{Result, StructureError, Subject};

/// An element as [`FrameModel::elements`](super::FrameModel::elements) holds it.
type Element = (ElementKind, [usize; 2], Section, f64);

/// A frame needs two nodes at least, all at finite coordinates.
pub(super) fn check_nodes(nodes: &[[f64; 3]]) -> Result<()> {
    if nodes.len() < 2 {
        return Err(StructureError::Needs {
            what: Subject::new("a frame"),
            needs: "at least two nodes",
        });
    }
    for (i, n) in nodes.iter().enumerate() {
        if n.iter().any(|c| !c.is_finite()) {
            return Err(StructureError::NonFiniteCoordinate { node: i + 1 });
        }
    }
    Ok(())
}

/// Every section, used or not, needs the properties bars and beams alike depend on.
pub(super) fn check_sections(sections: &BTreeMap<String, Section>) -> Result<()> {
    for (name, s) in sections {
        let basic = [("e", s.e), ("density", s.density), ("area", s.area)];
        for (quantity, value) in basic {
            if !(value.is_finite() && value > 0.0) {
                return Err(StructureError::OutOfRange {
                    what: Subject::new("section").named(Some(name.clone())),
                    quantity: Some(quantity),
                    value,
                    expected: "positive",
                });
            }
        }
    }
    Ok(())
}

/// The elements with 0-based nodes and their sections, unscaled, after checking that each
/// joins two distinct nodes some distance apart.
pub(super) fn checked_elements(
    dofs_per_node: usize,
    nodes: &[[f64; 3]],
    sections: &BTreeMap<String, Section>,
    elements: &[ElementSpec],
) -> Result<Vec<Element>> {
    let mut out = Vec::with_capacity(elements.len());
    for (k, el) in elements.iter().enumerate() {
        let what = || Subject::numbered("element", k + 1).named(el.name.clone());
        let section = *sections
            .get(&el.section)
            .ok_or_else(|| StructureError::UnknownSection {
                what: what(),
                section: el.section.clone(),
            })?;
        let [a, b] = el.nodes;
        if a == 0 || b == 0 || a > nodes.len() || b > nodes.len() || a == b {
            return Err(StructureError::ElementNodes {
                what: what(),
                nodes: el.nodes,
                count: nodes.len(),
            });
        }
        let length = distance(nodes[a - 1], nodes[b - 1]);
        if length <= 1e-9 {
            return Err(StructureError::ZeroLength { what: what() });
        }
        if el.kind == ElementKind::Beam {
            check_beam_section(dofs_per_node, what, el, &section)?;
        }
        out.push((el.kind, [a - 1, b - 1], section, 1.0));
    }
    Ok(out)
}

/// A beam needs rotations to act on and the torsion and bending properties a bar does without.
fn check_beam_section(
    dofs_per_node: usize,
    what: impl Fn() -> Subject,
    el: &ElementSpec,
    section: &Section,
) -> Result<()> {
    if dofs_per_node != 6 {
        return Err(StructureError::TrussBeam { what: what() });
    }
    let props = [
        ("g", section.g),
        ("iy", section.iy),
        ("iz", section.iz),
        ("j", section.j),
    ];
    for (property, value) in props {
        if !(value.is_finite() && value > 0.0) {
            return Err(StructureError::BeamSection {
                what: what(),
                section: el.section.clone(),
                property,
                value,
            });
        }
    }
    Ok(())
}

/// For every node, which of its six directions the supports fix.
pub(super) fn fixed_dofs(
    dofs_per_node: usize,
    n_nodes: usize,
    supports: &[SupportSpec],
) -> Result<Vec<[bool; 6]>> {
    let mut fixed = vec![[false; 6]; n_nodes];
    for (k, s) in supports.iter().enumerate() {
        if s.node == 0 || s.node > n_nodes {
            return Err(StructureError::NodeOutOfRange {
                what: Subject::numbered("support", k + 1),
                node: s.node,
                count: n_nodes,
            });
        }
        if s.fixed.is_empty() {
            fixed[s.node - 1] = [true; 6];
        }
        for d in &s.fixed {
            if d.offset() >= dofs_per_node {
                return Err(StructureError::TrussRotation {
                    what: Subject::numbered("node", s.node),
                    direction: *d,
                });
            }
            fixed[s.node - 1][d.offset()] = true;
        }
    }
    Ok(fixed)
}

/// The point masses with 0-based nodes, each at an existing node and positive.
pub(super) fn checked_point_masses(
    n_nodes: usize,
    point_masses: &[PointMass],
) -> Result<Vec<(usize, f64)>> {
    let mut masses = Vec::new();
    for (k, p) in point_masses.iter().enumerate() {
        let what = Subject::numbered("point mass", k + 1);
        if p.node == 0 || p.node > n_nodes {
            return Err(StructureError::NodeOutOfRange {
                what,
                node: p.node,
                count: n_nodes,
            });
        }
        if !(p.mass.is_finite() && p.mass > 0.0) {
            return Err(StructureError::OutOfRange {
                what,
                quantity: None,
                value: p.mass,
                expected: "positive",
            });
        }
        masses.push((p.node - 1, p.mass));
    }
    Ok(masses)
}

/// Numbers the free DOFs node by node: the map from node and direction to free DOF, their
/// count, and the ones the model keeps (lumped mass condenses the rotations out).
pub(super) fn number_dofs(
    fixed: &[[bool; 6]],
    dofs_per_node: usize,
    mass_model: MassModel,
) -> (Vec<[Option<usize>; 6]>, usize, Vec<usize>) {
    let mut dof_map = vec![[None; 6]; fixed.len()];
    let mut n_free = 0;
    let mut kept = Vec::new();
    for (i, f) in fixed.iter().enumerate() {
        for d in 0..dofs_per_node {
            if !f[d] {
                dof_map[i][d] = Some(n_free);
                if mass_model == MassModel::Consistent || d < 3 {
                    kept.push(n_free);
                }
                n_free += 1;
            }
        }
    }
    (dof_map, n_free, kept)
}
