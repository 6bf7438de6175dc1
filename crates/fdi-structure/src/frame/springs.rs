//! Spring supports: a free degree of freedom of a frame or truss tied to ground by a spring
//! (an elastic bearing, a soft mount, a rotational restraint).

use serde::{Deserialize, Serialize};

use super::{Direction, FrameModel};
use crate::error::{Result, StructureError, Subject};

/// A spring to ground at a node, before validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    /// Optional label (e.g. "bearing east").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Node (1-based).
    pub node: usize,
    /// Direction of the spring (a rotation for a rotational spring of a frame).
    pub direction: Direction,
    /// Stiffness (N/m, or N m/rad for a rotation), positive.
    pub stiffness: f64,
}

impl FrameModel {
    /// The same model resting on `springs`, each on a free degree of freedom. The springs are
    /// part of the full stiffness, before the rotations of a lumped-mass frame are condensed, so
    /// a rotational spring is condensed with the rest.
    pub fn with_springs(mut self, springs: &[SpringSpec]) -> Result<Self> {
        for (i, s) in springs.iter().enumerate() {
            let what = || Subject::numbered("spring", i + 1).named(s.name.clone());
            if s.node == 0 || s.node > self.nodes.len() {
                return Err(StructureError::NodeOutOfRange {
                    what: what(),
                    node: s.node,
                    count: self.nodes.len(),
                });
            }
            if s.direction.offset() >= self.dofs_per_node {
                return Err(StructureError::TrussRotation {
                    what: what(),
                    direction: s.direction,
                });
            }
            if !(s.stiffness.is_finite() && s.stiffness > 0.0) {
                return Err(StructureError::OutOfRange {
                    what: what(),
                    quantity: Some("stiffness"),
                    value: s.stiffness,
                    expected: "positive",
                });
            }
            let Some(free) = self.dof_map[s.node - 1][s.direction.offset()] else {
                return Err(StructureError::NoSuchDof {
                    what: what(),
                    node: s.node,
                    direction: s.direction,
                });
            };
            self.springs.push((free, s.stiffness));
        }
        Ok(self)
    }
}
