//! Spring supports: a free degree of freedom of a frame or truss tied to ground by a spring
//! (an elastic bearing, a soft mount, a rotational restraint).

use serde::{Deserialize, Serialize};

use super::{Direction, FrameModel, invalid};
use crate::error::Result;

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
            let label = match &s.name {
                Some(name) => format!("spring {} ('{name}')", i + 1),
                None => format!("spring {}", i + 1),
            };
            if s.node == 0 || s.node > self.nodes.len() {
                return Err(invalid(format!(
                    "{label} is at node {}; nodes are numbered 1..{}",
                    s.node,
                    self.nodes.len()
                )));
            }
            if s.direction.offset() >= self.dofs_per_node {
                return Err(invalid(format!(
                    "{label}: a truss has no rotation {:?}",
                    s.direction
                )));
            }
            if !(s.stiffness.is_finite() && s.stiffness > 0.0) {
                return Err(invalid(format!(
                    "{label} has stiffness {}; it must be positive",
                    s.stiffness
                )));
            }
            let Some(free) = self.dof_map[s.node - 1][s.direction.offset()] else {
                return Err(invalid(format!(
                    "{label} is at node {} direction {:?}, which is supported",
                    s.node, s.direction
                )));
            };
            self.springs.push((free, s.stiffness));
        }
        Ok(self)
    }
}
