//! Structural models: what the TOML files describe, validated once into [`Model`].
//!
//! A model file has four parts:
//!
//! ```toml
//! name = "five-dof"
//!
//! [structure]            # a lumped chain ...
//! kind = "chain"
//! masses = [100.0, 30.0, 50.0, 70.0, 90.0]           # kg
//! springs = [8e4, 5e4, 1e4, 9e4, 5e4, 7e4]           # N/m, ground-m1 first
//! grounded = "both"                                   # "left", "right", "both", "none"
//!
//! [damping]
//! modal = [0.03, 0.025, 0.02, 0.015, 0.01]            # one ratio per mode, ascending frequency
//!
//! [[actuators]]
//! dof = 1                                              # 1-based; or `weights = [...]`
//!
//! [[sensors]]
//! dof = 1
//! quantity = "displacement"                            # or "velocity", "acceleration"
//! ```
//!
//! Instead of a chain, `kind = "matrices"` takes full `mass` and `stiffness` matrices (rows of
//! numbers, SI units), and `kind = "frame"` or `"truss"` a finite-element model: `nodes`
//! (coordinates in m), `[structure.sections.NAME]` (e, g, density, area, iy, iz, j),
//! `[[structure.elements]]` (`kind = "beam"` or `"bar"`, `nodes = [i, j]`, `section`),
//! `[[structure.supports]]` (`node`, optional `fixed` directions), `[[structure.springs]]`
//! (`node`, `direction`, `stiffness`: a spring to ground), `[[structure.point_masses]]`
//! and `mass = "consistent"` or `"lumped"` (see [`crate::frame`]); its sensors and actuators are
//! placed by `node` and `direction` (`x`, `y`, `z`, `rx`, `ry`, `rz`), actuators also by a force
//! `vector = [fx, fy, fz]`. Instead of modal ratios, `uniform = z` puts the same ratio on every
//! mode and `rayleigh = { mass = a, stiffness = b }` gives C = a M + b K.
//!
//! `kind = "elements"` builds K from stiffness elements over a mass matrix (`mass = [[...]]`, or
//! a diagonal `masses = [...]`), for spring networks and rigid-diaphragm floor models:
//!
//! ```toml
//! [structure]
//! kind = "elements"
//! masses = [2.0e4, 2.0e4]
//! [[structure.elements]]
//! name = "storey 1"            # optional
//! stiffness = 3.2e7            # N/m (or N m/rad)
//! dofs = [1]                   # a spring to ground: k e1 e1'
//! [[structure.elements]]
//! stiffness = 2.5e7
//! dofs = [2, 1]                # a spring between dofs 2 and 1: k w w', w = e2 - e1
//! [[structure.elements]]
//! stiffness = 1.0e6
//! weights = [0.5, -1.0]        # any rank-one element k w w' (one weight per dof)
//! [[structure.elements]]
//! dofs = [1, 2]                # a symmetric positive semi-definite matrix over those dofs,
//! matrix = [[1e5, -1e5], [-1e5, 1e5]]   # times `stiffness` (default 1)
//! ```
//!
//! Sensors may also read a combination of the degrees of freedom, `weights = [...]` (one per
//! dof) with a `quantity`: a corner accelerometer of a rigid floor reads u_x - y theta.

use std::path::Path;

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::build::check_weights;
use crate::change::StructuralChange;
use crate::elements::{ElementsModel, ElementsSpec};
use crate::error::{Result, StructureError, Subject};
use crate::frame::{
    Direction, ElementSpec, FrameModel, MassModel, PointMass, Section, SpringSpec, SupportSpec,
};

/// Which ends of a chain are attached to ground by a spring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Grounding {
    /// Springs to ground at both ends: `masses + 1` springs.
    Both,
    /// A spring to ground before the first mass only: `masses` springs.
    Left,
    /// A spring to ground after the last mass only: `masses` springs.
    Right,
    /// A free-free chain: `masses - 1` springs (rigid-body mode at 0 Hz).
    None,
}

impl std::fmt::Display for Grounding {
    /// The name a model file uses: `both`, `left`, `right` or `none`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Grounding::Both => "both",
            Grounding::Left => "left",
            Grounding::Right => "right",
            Grounding::None => "none",
        })
    }
}

impl Grounding {
    pub(crate) fn spring_count(self, masses: usize) -> usize {
        match self {
            Grounding::Both => masses + 1,
            Grounding::Left | Grounding::Right => masses,
            Grounding::None => masses.saturating_sub(1),
        }
    }
}

/// The structure part of a model file, before validation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum StructureSpec {
    /// Lumped masses connected in a line by springs.
    Chain {
        /// Masses in kg, in chain order.
        masses: Vec<f64>,
        /// Spring stiffnesses in N/m, in chain order (ground spring first if grounded left).
        springs: Vec<f64>,
        /// Which ends are grounded.
        grounded: Grounding,
    },
    /// Full symmetric mass and stiffness matrices (kg, N/m).
    Matrices {
        /// Mass matrix rows.
        mass: Vec<Vec<f64>>,
        /// Stiffness matrix rows.
        stiffness: Vec<Vec<f64>>,
    },
    /// A 3-D frame of beam (and bar) elements, six DOF per node.
    Frame(FrameSpec),
    /// A 3-D pin-jointed truss of bar elements, three DOF per node.
    Truss(FrameSpec),
    /// A mass matrix and stiffness elements (springs, rank-one elements, element matrices).
    Elements(ElementsSpec),
}

/// Nodes, sections, elements, supports and point masses of a frame or truss.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameSpec {
    /// Node coordinates (m), node 1 first.
    pub nodes: Vec<[f64; 3]>,
    /// Sections by name.
    pub sections: std::collections::BTreeMap<String, Section>,
    /// Elements.
    pub elements: Vec<ElementSpec>,
    /// Supported (fixed) degrees of freedom.
    #[serde(default)]
    pub supports: Vec<SupportSpec>,
    /// Springs to ground on free degrees of freedom.
    #[serde(default)]
    pub springs: Vec<SpringSpec>,
    /// Point masses.
    #[serde(default)]
    pub point_masses: Vec<PointMass>,
    /// Mass model (`consistent` or `lumped`).
    #[serde(default)]
    pub mass: MassModel,
}

/// Damping description, before validation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum DampingSpec {
    /// One critical-damping ratio per mode, modes in ascending frequency.
    Modal(Vec<f64>),
    /// The same ratio on every mode.
    Uniform(f64),
    /// Proportional damping C = mass * M + stiffness * K.
    Rayleigh {
        /// Mass-proportional coefficient (1/s).
        mass: f64,
        /// Stiffness-proportional coefficient (s).
        stiffness: f64,
    },
}

/// An actuator, before validation: a point force at `dof` or a force pattern `weights`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Optional label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// 1-based degree of freedom that receives the force.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dof: Option<usize>,
    /// Node (1-based) of a frame or truss that receives the force, with `direction`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Direction of the force at `node`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Direction>,
    /// A force vector [fx, fy, fz] at `node` (in place of `direction`): a hammer blow or shaker
    /// at an angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vector: Option<[f64; 3]>,
    /// Force distribution over all degrees of freedom.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
}

/// What a sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantity {
    /// Displacement (m).
    Displacement,
    /// Velocity (m/s).
    Velocity,
    /// Acceleration (m/s^2); gives a direct feed-through D.
    Acceleration,
}

/// A sensor, before validation: a point sensor at `dof` (or `node` and `direction`), or a
/// combination `weights` of the degrees of freedom.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Optional label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// 1-based degree of freedom measured (or `node` and `direction` for a frame or truss).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dof: Option<usize>,
    /// Node (1-based) of a frame or truss.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Direction at `node`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Direction>,
    /// The measured combination of the degrees of freedom, one weight per dof.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
    /// Measured quantity.
    pub quantity: Quantity,
}

/// A whole model file, before validation. Parse with [`ModelSpec::from_toml_str`] and validate
/// with [`ModelSpec::build`] (or use [`Model::from_file`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Model name, used in reports.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Masses and stiffnesses.
    pub structure: StructureSpec,
    /// Damping model.
    pub damping: DampingSpec,
    /// Force inputs.
    #[serde(default)]
    pub actuators: Vec<ActuatorSpec>,
    /// Measured outputs.
    #[serde(default)]
    pub sensors: Vec<SensorSpec>,
}

impl ModelSpec {
    /// Parses a model description (no validation beyond the schema).
    pub fn from_toml_str(text: &str) -> std::result::Result<Self, toml::de::Error> {
        toml::from_str(text)
    }
}

/// The mass and stiffness description of a validated model.
#[derive(Debug, Clone)]
pub enum Structure {
    /// Lumped chain.
    Chain {
        /// Masses (kg).
        masses: Vec<f64>,
        /// Springs (N/m).
        springs: Vec<f64>,
        /// Grounded ends.
        grounded: Grounding,
    },
    /// Full matrices.
    Matrices {
        /// Mass matrix (kg).
        mass: Mat<f64>,
        /// Stiffness matrix (N/m).
        stiffness: Mat<f64>,
    },
    /// Finite elements.
    Frame(FrameModel),
    /// Mass matrix and stiffness elements.
    Elements(ElementsModel),
}

impl Structure {
    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        match self {
            Structure::Chain { masses, .. } => masses.len(),
            Structure::Matrices { mass, .. } => mass.nrows(),
            Structure::Frame(f) => f.n_dof,
            Structure::Elements(e) => e.mass.nrows(),
        }
    }

    /// The mass matrix M (kg).
    pub fn mass_matrix(&self) -> Mat<f64> {
        match self {
            Structure::Chain { masses, .. } => Mat::from_fn(masses.len(), masses.len(), |i, j| {
                if i == j { masses[i] } else { 0.0 }
            }),
            Structure::Matrices { mass, .. } => mass.clone(),
            Structure::Frame(f) => f.mass(),
            Structure::Elements(e) => e.mass.clone(),
        }
    }

    /// The stiffness matrix K (N/m).
    pub fn stiffness_matrix(&self) -> Mat<f64> {
        match self {
            Structure::Chain {
                masses,
                springs,
                grounded,
            } => {
                let n = masses.len();
                let mut k = Mat::<f64>::zeros(n, n);
                // Each spring joins two "nodes"; node None is ground.
                let joints: Vec<(Option<usize>, Option<usize>)> = match grounded {
                    Grounding::Both => (0..=n)
                        .map(|s| (s.checked_sub(1), (s < n).then_some(s)))
                        .collect(),
                    Grounding::Left => (0..n).map(|s| (s.checked_sub(1), Some(s))).collect(),
                    Grounding::Right => (0..n)
                        .map(|s| (Some(s), (s + 1 < n).then_some(s + 1)))
                        .collect(),
                    Grounding::None => (0..n.saturating_sub(1))
                        .map(|s| (Some(s), Some(s + 1)))
                        .collect(),
                };
                for (&ks, (a, b)) in springs.iter().zip(joints) {
                    if let Some(a) = a {
                        k[(a, a)] += ks;
                    }
                    if let Some(b) = b {
                        k[(b, b)] += ks;
                    }
                    if let (Some(a), Some(b)) = (a, b) {
                        k[(a, b)] -= ks;
                        k[(b, a)] -= ks;
                    }
                }
                k
            }
            Structure::Matrices { stiffness, .. } => stiffness.clone(),
            Structure::Frame(f) => f.stiffness(),
            Structure::Elements(e) => e.stiffness(),
        }
    }
}

/// Damping of a validated model.
#[derive(Debug, Clone, PartialEq)]
pub enum Damping {
    /// Ratios per mode, ascending frequency. A changed structure keeps the ratios on its own
    /// (changed) modes.
    Modal(Vec<f64>),
    /// C = mass * M + stiffness * K.
    Rayleigh {
        /// Mass coefficient (1/s).
        mass: f64,
        /// Stiffness coefficient (s).
        stiffness: f64,
    },
}

/// A force input: its pattern over the degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// Label (`u1`, ... when the file gives none).
    pub name: String,
    /// Force distribution over the degrees of freedom (one entry per dof).
    pub weights: Vec<f64>,
}

/// A measured output: `quantity` of the combination `weights` of the degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Label (`y1`, ... when the file gives none).
    pub name: String,
    /// The measured combination of the degrees of freedom, one weight per dof; a point sensor
    /// is a unit vector.
    pub weights: Vec<f64>,
    /// What is measured.
    pub quantity: Quantity,
}

impl Sensor {
    /// A sensor of `quantity` at degree of freedom `dof` (0-based) of a model with `n_dof`.
    pub fn point(name: impl Into<String>, dof: usize, n_dof: usize, quantity: Quantity) -> Self {
        Self {
            name: name.into(),
            weights: (0..n_dof)
                .map(|i| if i == dof { 1.0 } else { 0.0 })
                .collect(),
            quantity,
        }
    }

    /// The degree of freedom (0-based) of a point sensor, `None` for a combination.
    pub fn dof(&self) -> Option<usize> {
        let mut nonzero = self.weights.iter().enumerate().filter(|(_, w)| **w != 0.0);
        match (nonzero.next(), nonzero.next()) {
            (Some((i, w)), None) => (*w == 1.0).then_some(i),
            _ => None,
        }
    }

    /// The weighted sum of `value(dof)` over the nonzero weights.
    ///
    /// The sum starts from its first term rather than from zero so that a point sensor reads
    /// its degree of freedom bit for bit (signed zeros included), as before sensors had weights.
    pub(crate) fn read(&self, value: impl Fn(usize) -> f64) -> f64 {
        self.weights
            .iter()
            .enumerate()
            .filter(|(_, w)| **w != 0.0)
            .map(|(i, w)| w * value(i))
            .reduce(|a, b| a + b)
            .unwrap_or(0.0)
    }
}

/// A validated structural model: structure, damping, actuators and sensors.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) structure: Structure,
    pub(crate) damping: Damping,
    pub(crate) actuators: Vec<Actuator>,
    pub(crate) sensors: Vec<Sensor>,
}

impl Model {
    /// Reads and validates a TOML model file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| StructureError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Self::from_toml_str(&text).map_err(|e| match e {
            StructureError::Parse { error, .. } => StructureError::Parse {
                path: path.to_path_buf(),
                error,
            },
            other => other,
        })
    }

    /// Parses and validates a TOML model description.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        ModelSpec::from_toml_str(text)
            .map_err(|e| StructureError::Parse {
                path: "<string>".into(),
                error: fdi_vocab::TomlError::new(text, &e),
            })?
            .build()
    }

    /// Model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Masses and stiffnesses.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// Damping model.
    pub fn damping(&self) -> &Damping {
        &self.damping
    }

    /// Actuators, in input order.
    pub fn actuators(&self) -> &[Actuator] {
        &self.actuators
    }

    /// Sensors, in output order.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        self.structure.n_dof()
    }

    /// Mass matrix (kg).
    pub fn mass_matrix(&self) -> Mat<f64> {
        self.structure.mass_matrix()
    }

    /// Stiffness matrix (N/m).
    pub fn stiffness_matrix(&self) -> Mat<f64> {
        self.structure.stiffness_matrix()
    }

    /// The same structure with another set of actuators (e.g. the single-input configuration).
    pub fn with_actuators(&self, actuators: Vec<Actuator>) -> Result<Self> {
        for (j, a) in actuators.iter().enumerate() {
            if a.weights.len() != self.n_dof() || a.weights.iter().any(|w| !w.is_finite()) {
                let what = Subject::numbered("actuator", j + 1);
                return Err(if a.weights.len() == self.n_dof() {
                    StructureError::BadWeights {
                        what,
                        expected: "finite",
                    }
                } else {
                    StructureError::WeightCount {
                        what,
                        found: a.weights.len(),
                        dofs: self.n_dof(),
                    }
                });
            }
        }
        Ok(Self {
            actuators,
            ..self.clone()
        })
    }

    /// The same structure with another set of sensors.
    pub fn with_sensors(&self, sensors: Vec<Sensor>) -> Result<Self> {
        for (i, s) in sensors.iter().enumerate() {
            check_weights(Subject::numbered("sensor", i + 1), &s.weights, self.n_dof())?;
        }
        Ok(Self {
            sensors,
            ..self.clone()
        })
    }

    /// The same model with the structural changes applied (masses or springs scaled).
    pub fn with_changes(&self, changes: &[StructuralChange]) -> Result<Self> {
        let mut structure = self.structure.clone();
        for change in changes {
            change.apply(&mut structure)?;
        }
        let model = Self {
            structure,
            ..self.clone()
        };
        model.modal()?;
        Ok(model)
    }
}
