//! Channels named by node and direction (`101+X`), and which of a file's time responses are
//! the inputs and which the outputs.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::UffProblem;
use crate::error::Role;

/// A node and direction, the response DOF of a function (dataset 58 record 6 fields 6 and 7),
/// written `101+X`, `3-Z`, `7+RY` (rotations RX, RY, RZ) or `12` (a scalar point).
///
/// ```
/// use fdi_data::NodeDof;
///
/// let dof: NodeDof = "3-z".parse()?;
/// assert_eq!((dof.node(), dof.direction()), (3, -3));
/// assert_eq!(dof.to_string(), "3-Z");
/// assert_eq!("101X".parse::<NodeDof>()?, NodeDof::new(101, 1).unwrap());
/// assert!("101+W".parse::<NodeDof>().is_err());
/// # Ok::<(), fdi_data::ParseNodeDofError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct NodeDof {
    node: i64,
    direction: i8,
}

/// The axes of directions 1 to 6.
const AXES: [&str; 6] = ["X", "Y", "Z", "RX", "RY", "RZ"];

impl NodeDof {
    /// The node and the UFF direction code: 0 scalar, 1 to 3 +X, +Y, +Z translations, 4 to 6
    /// +X, +Y, +Z rotations, negative for the negative directions. `None` outside -6 to 6.
    pub fn new(node: i64, direction: i64) -> Option<Self> {
        let direction = i8::try_from(direction).ok().filter(|d| d.abs() <= 6)?;
        Some(Self { node, direction })
    }

    /// The node.
    pub fn node(self) -> i64 {
        self.node
    }

    /// The UFF direction code (-6 to 6; 0 a scalar point).
    pub fn direction(self) -> i8 {
        self.direction
    }
}

impl fmt::Display for NodeDof {
    /// `101+X`, `3-Z`, `7-RY`, or the node alone for a scalar point.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.node)?;
        if self.direction != 0 {
            let sign = if self.direction > 0 { '+' } else { '-' };
            let axis = AXES[usize::from(self.direction.unsigned_abs()) - 1];
            write!(f, "{sign}{axis}")?;
        }
        Ok(())
    }
}

/// Text that is not a node and direction.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{text}' is not a node and direction such as 101+X, 3-Z or 7+RY")]
pub struct ParseNodeDofError {
    /// The text given.
    pub text: String,
}

impl FromStr for NodeDof {
    type Err = ParseNodeDofError;

    /// A node number, then optionally a sign (`+` when left out) and an axis `X`, `Y`, `Z`,
    /// `RX`, `RY` or `RZ` in either case; no axis: a scalar point.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || ParseNodeDofError {
            text: s.to_string(),
        };
        let text = s.trim();
        let digits_from = usize::from(text.starts_with('-'));
        let split = text[digits_from..]
            .find(|c: char| !c.is_ascii_digit())
            .map_or(text.len(), |k| k + digits_from);
        let node: i64 = text[..split].parse().map_err(|_| err())?;
        let rest = &text[split..];
        if rest.is_empty() {
            return Ok(Self { node, direction: 0 });
        }
        let (sign, axis) = match rest.as_bytes()[0] {
            b'+' => (1, &rest[1..]),
            b'-' => (-1, &rest[1..]),
            _ => (1, rest),
        };
        let k = AXES
            .iter()
            .position(|a| a.eq_ignore_ascii_case(axis))
            .ok_or_else(err)?;
        Self::new(node, sign * (k as i64 + 1)).ok_or_else(err)
    }
}

impl TryFrom<String> for NodeDof {
    type Error = ParseNodeDofError;

    fn try_from(text: String) -> Result<Self, Self::Error> {
        text.parse()
    }
}

impl From<NodeDof> for String {
    fn from(dof: NodeDof) -> Self {
        dof.to_string()
    }
}

/// Which time responses of a Universal File are the inputs and which the outputs.
///
/// By default the time responses whose ordinate is an excitation force (ordinate specific
/// data type 13) are the inputs and every other time response is an output, both in file
/// order. A list names channels by node and direction, in the order given; a channel named in
/// one list is left out of the other's default, and an excitation force not named as an input
/// while inputs are named is no channel.
///
/// ```
/// use fdi_data::UffChannels;
///
/// let channels = UffChannels {
///     inputs: Some(vec!["1+Z".parse()?]),
///     outputs: None,
/// };
/// assert_eq!(channels.to_string(), "inputs 1+Z and outputs the other time responses");
/// # Ok::<(), fdi_data::ParseNodeDofError>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct UffChannels {
    /// The input channels in input order; `None`: the excitation forces, less any named as
    /// outputs.
    pub inputs: Option<Vec<NodeDof>>,
    /// The output channels in output order; `None`: the time responses that are not
    /// excitation forces, less any named as inputs.
    pub outputs: Option<Vec<NodeDof>>,
}

impl fmt::Display for UffChannels {
    /// "inputs 1+Z, 2-Y and outputs the other time responses", or the defaults' words.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |dofs: &Option<Vec<NodeDof>>, default: &str| match dofs {
            Some(dofs) => dofs
                .iter()
                .map(NodeDof::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            None => default.to_string(),
        };
        write!(
            f,
            "inputs {} and outputs {}",
            list(&self.inputs, "the excitation forces"),
            list(&self.outputs, "the other time responses")
        )
    }
}

impl UffChannels {
    /// The channels that `columns` names by node and direction (`101+X`), or the text that
    /// is none.
    pub fn from_columns(columns: &crate::Columns) -> Result<Self, ParseNodeDofError> {
        let parse = |list: &Option<Vec<String>>| {
            list.as_ref()
                .map(|l| {
                    l.iter()
                        .map(|t| t.parse())
                        .collect::<Result<Vec<NodeDof>, _>>()
                })
                .transpose()
        };
        Ok(Self {
            inputs: parse(&columns.inputs)?,
            outputs: parse(&columns.outputs)?,
        })
    }

    /// Refuses empty lists, a channel listed twice and one listed as input and output.
    pub(super) fn check(&self) -> Result<(), UffProblem> {
        for (role, list) in [(Role::Input, &self.inputs), (Role::Output, &self.outputs)] {
            let Some(list) = list else { continue };
            if list.is_empty() {
                return Err(UffProblem::NoneNamed { role });
            }
            for (k, dof) in list.iter().enumerate() {
                if let Some(first) = list[..k].iter().position(|d| d == dof) {
                    return Err(UffProblem::ListedTwice {
                        channel: *dof,
                        role,
                        positions: [first + 1, k + 1],
                    });
                }
            }
        }
        if let (Some(inputs), Some(outputs)) = (&self.inputs, &self.outputs)
            && let Some(dof) = inputs.iter().find(|d| outputs.contains(d))
        {
            return Err(UffProblem::InputAndOutput { channel: *dof });
        }
        Ok(())
    }

    /// The role of a time response at `dof`, `None` when it is not a channel of the test.
    pub(super) fn role(&self, dof: NodeDof, force: bool) -> Option<Role> {
        let named = |list: &Option<Vec<NodeDof>>| list.as_ref().is_some_and(|l| l.contains(&dof));
        if named(&self.inputs) {
            Some(Role::Input)
        } else if named(&self.outputs) {
            Some(Role::Output)
        } else if force && self.inputs.is_none() {
            Some(Role::Input)
        } else if !force && self.outputs.is_none() {
            Some(Role::Output)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_dofs_parse_and_display() {
        for (text, node, direction, shown) in [
            ("101+X", 101, 1, "101+X"),
            ("3-z", 3, -3, "3-Z"),
            (" 7+RY ", 7, 5, "7+RY"),
            ("12-rz", 12, -6, "12-RZ"),
            ("4Y", 4, 2, "4+Y"),
            ("12", 12, 0, "12"),
            ("-5-X", -5, -1, "-5-X"),
        ] {
            let dof: NodeDof = text.parse().unwrap();
            assert_eq!((dof.node(), dof.direction()), (node, direction), "{text}");
            assert_eq!(dof.to_string(), shown);
            assert_eq!(shown.parse::<NodeDof>(), Ok(dof));
            assert_eq!(NodeDof::try_from(String::from(dof)), Ok(dof));
        }
        for bad in [
            "", "-", "+X", "101+W", "101++X", "1.5+X", "X101", "101+X1", "١٢+X",
        ] {
            let err = bad.parse::<NodeDof>().unwrap_err();
            assert_eq!(err.text, bad);
        }
        assert_eq!(NodeDof::new(1, 7), None);
        assert_eq!(
            NodeDof::new(1, -6).map(|d| d.to_string()),
            Some("1-RZ".into())
        );
    }

    #[test]
    fn channel_lists_give_roles_and_refuse_contradictions() {
        let dof = |t: &str| t.parse::<NodeDof>().unwrap();
        let default = UffChannels::default();
        assert_eq!(default.role(dof("1+Z"), true), Some(Role::Input));
        assert_eq!(default.role(dof("1+Z"), false), Some(Role::Output));
        let named = UffChannels {
            inputs: Some(vec![dof("2+X")]),
            outputs: None,
        };
        assert_eq!(named.role(dof("1+Z"), true), None);
        assert_eq!(named.role(dof("2+X"), false), Some(Role::Input));
        assert_eq!(named.role(dof("3+X"), false), Some(Role::Output));
        assert_eq!(named.check(), Ok(()));
    }
}
