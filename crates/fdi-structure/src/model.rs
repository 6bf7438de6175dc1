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
//! `[[structure.supports]]` (`node`, optional `fixed` directions), `[[structure.point_masses]]`
//! and `mass = "consistent"` or `"lumped"` (see [`crate::frame`]); its sensors and actuators are
//! placed by `node` and `direction` (`x`, `y`, `z`, `rx`, `ry`, `rz`), actuators also by a force
//! `vector = [fx, fy, fz]`. Instead of modal ratios, `uniform = z` puts the same ratio on every
//! mode and `rayleigh = { mass = a, stiffness = b }` gives C = a M + b K.

use std::path::Path;

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{Result, StructureError};
use crate::frame::{
    Direction, ElementSpec, FrameModel, MassModel, PointMass, Section, SupportSpec,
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

impl Grounding {
    fn spring_count(self, masses: usize) -> usize {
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

/// A sensor, before validation.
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

    /// Validates the description and builds the model.
    pub fn build(self) -> Result<Model> {
        let structure = match self.structure {
            StructureSpec::Chain {
                masses,
                springs,
                grounded,
            } => {
                if masses.is_empty() {
                    return Err(invalid("a chain needs at least one mass"));
                }
                check_positive("mass", &masses)?;
                let expected = grounded.spring_count(masses.len());
                if springs.len() != expected {
                    return Err(invalid(format!(
                        "a chain of {} masses grounded '{}' needs {} springs, found {}",
                        masses.len(),
                        grounding_name(grounded),
                        expected,
                        springs.len()
                    )));
                }
                check_non_negative("spring", &springs)?;
                Structure::Chain {
                    masses,
                    springs,
                    grounded,
                }
            }
            StructureSpec::Matrices { mass, stiffness } => {
                let m = square_symmetric("mass", &mass)?;
                let k = square_symmetric("stiffness", &stiffness)?;
                if m.nrows() != k.nrows() {
                    return Err(invalid(format!(
                        "mass matrix is {0}x{0} but stiffness matrix is {1}x{1}",
                        m.nrows(),
                        k.nrows()
                    )));
                }
                Structure::Matrices {
                    mass: m,
                    stiffness: k,
                }
            }
            StructureSpec::Frame(f) => Structure::Frame(build_frame(6, f)?),
            StructureSpec::Truss(f) => Structure::Frame(build_frame(3, f)?),
        };
        let n_dof = structure.n_dof();
        let damping = match self.damping {
            DampingSpec::Uniform(z) => {
                if !(z.is_finite() && (0.0..1.0).contains(&z)) {
                    return Err(invalid(format!(
                        "the damping ratio is {z}; it must lie in [0, 1)"
                    )));
                }
                Damping::Modal(vec![z; n_dof])
            }
            DampingSpec::Modal(ratios) => {
                if ratios.len() != n_dof {
                    return Err(invalid(format!(
                        "modal damping needs one ratio per mode ({n_dof}), found {}",
                        ratios.len()
                    )));
                }
                for (i, z) in ratios.iter().enumerate() {
                    if !(z.is_finite() && (0.0..1.0).contains(z)) {
                        return Err(invalid(format!(
                            "damping ratio of mode {} is {z}; it must lie in [0, 1)",
                            i + 1
                        )));
                    }
                }
                Damping::Modal(ratios)
            }
            DampingSpec::Rayleigh { mass, stiffness } => {
                if !(mass.is_finite() && stiffness.is_finite() && mass >= 0.0 && stiffness >= 0.0) {
                    return Err(invalid(
                        "Rayleigh coefficients must be finite and non-negative",
                    ));
                }
                Damping::Rayleigh { mass, stiffness }
            }
        };
        let mut actuators = Vec::with_capacity(self.actuators.len());
        for (j, a) in self.actuators.into_iter().enumerate() {
            if let (Some(node), Some(v), None, None) = (a.node, a.vector, a.direction, a.dof) {
                if a.weights.is_some()
                    || v.iter().any(|c| !c.is_finite())
                    || v.iter().all(|c| *c == 0.0)
                {
                    return Err(invalid(format!(
                        "actuator {}: a force vector must be finite and not zero, without weights",
                        j + 1
                    )));
                }
                let mut w = vec![0.0; n_dof];
                for (c, dir) in v.iter().zip([Direction::X, Direction::Y, Direction::Z]) {
                    if *c != 0.0 {
                        w[node_dof(&structure, "actuator", j, node, dir)?] = *c;
                    }
                }
                actuators.push(Actuator {
                    name: a.name.unwrap_or_else(|| format!("u{}", j + 1)),
                    weights: w,
                });
                continue;
            }
            let point = match (a.dof, a.node, a.direction) {
                (Some(dof), None, None) => {
                    check_dof("actuator", j, dof, n_dof)?;
                    Some(dof - 1)
                }
                (None, Some(node), Some(dir)) => {
                    Some(node_dof(&structure, "actuator", j, node, dir)?)
                }
                (None, None, None) => None,
                _ => {
                    return Err(invalid(format!(
                        "actuator {} needs `dof`, or `node` with `direction`, or `weights`",
                        j + 1
                    )));
                }
            };
            let weights = match (point, a.weights) {
                (Some(dof), None) => {
                    let mut w = vec![0.0; n_dof];
                    w[dof] = 1.0;
                    w
                }
                (None, Some(w)) => {
                    if w.len() != n_dof {
                        return Err(invalid(format!(
                            "actuator {} has {} weights; the model has {n_dof} degrees of freedom",
                            j + 1,
                            w.len()
                        )));
                    }
                    if w.iter().any(|x| !x.is_finite()) || w.iter().all(|x| *x == 0.0) {
                        return Err(invalid(format!(
                            "actuator {} weights must be finite and not all zero",
                            j + 1
                        )));
                    }
                    w
                }
                _ => {
                    return Err(invalid(format!(
                        "actuator {} needs exactly one of `dof` (or `node` and `direction`) or \
                         `weights`",
                        j + 1
                    )));
                }
            };
            actuators.push(Actuator {
                name: a.name.unwrap_or_else(|| format!("u{}", j + 1)),
                weights,
            });
        }
        let mut sensors = Vec::with_capacity(self.sensors.len());
        for (i, s) in self.sensors.into_iter().enumerate() {
            let dof = match (s.dof, s.node, s.direction) {
                (Some(dof), None, None) => {
                    check_dof("sensor", i, dof, n_dof)?;
                    dof - 1
                }
                (None, Some(node), Some(dir)) => node_dof(&structure, "sensor", i, node, dir)?,
                _ => {
                    return Err(invalid(format!(
                        "sensor {} needs `dof`, or `node` with `direction`",
                        i + 1
                    )));
                }
            };
            sensors.push(Sensor {
                name: s.name.unwrap_or_else(|| format!("y{}", i + 1)),
                dof,
                quantity: s.quantity,
            });
        }
        let model = Model {
            name: self.name.unwrap_or_else(|| "model".to_string()),
            structure,
            damping,
            actuators,
            sensors,
        };
        // Catch an indefinite mass or stiffness now rather than at first use.
        model.modal()?;
        Ok(model)
    }
}

fn build_frame(dofs_per_node: usize, f: FrameSpec) -> Result<FrameModel> {
    FrameModel::new(
        dofs_per_node,
        f.mass,
        f.nodes,
        &f.sections,
        &f.elements,
        &f.supports,
        &f.point_masses,
    )
}

/// The global DOF of `node` (1-based) in `direction` for a frame or truss.
fn node_dof(
    structure: &Structure,
    what: &str,
    index: usize,
    node: usize,
    dir: Direction,
) -> Result<usize> {
    let Structure::Frame(frame) = structure else {
        return Err(invalid(format!(
            "{what} {} is placed by node, which only frames and trusses have; use `dof`",
            index + 1
        )));
    };
    if node == 0 || node > frame.nodes.len() {
        return Err(invalid(format!(
            "{what} {} is at node {node}; nodes are numbered 1..{}",
            index + 1,
            frame.nodes.len()
        )));
    }
    frame.dof(node - 1, dir).ok_or_else(|| {
        invalid(format!(
            "{what} {} is at node {node} direction {dir:?}, which is supported or does not exist",
            index + 1
        ))
    })
}

fn grounding_name(g: Grounding) -> &'static str {
    match g {
        Grounding::Both => "both",
        Grounding::Left => "left",
        Grounding::Right => "right",
        Grounding::None => "none",
    }
}

fn invalid(msg: impl Into<String>) -> StructureError {
    StructureError::InvalidModel(msg.into())
}

fn check_positive(what: &str, values: &[f64]) -> Result<()> {
    for (i, v) in values.iter().enumerate() {
        if !(v.is_finite() && *v > 0.0) {
            return Err(invalid(format!(
                "{what} {} is {v}; it must be positive",
                i + 1
            )));
        }
    }
    Ok(())
}

fn check_non_negative(what: &str, values: &[f64]) -> Result<()> {
    for (i, v) in values.iter().enumerate() {
        if !(v.is_finite() && *v >= 0.0) {
            return Err(invalid(format!(
                "{what} {} is {v}; it must be non-negative",
                i + 1
            )));
        }
    }
    Ok(())
}

fn check_dof(what: &str, index: usize, dof: usize, n_dof: usize) -> Result<()> {
    if dof == 0 || dof > n_dof {
        return Err(invalid(format!(
            "{what} {} is at dof {dof}; dofs are numbered 1..{n_dof}",
            index + 1
        )));
    }
    Ok(())
}

fn square_symmetric(what: &str, rows: &[Vec<f64>]) -> Result<Mat<f64>> {
    let n = rows.len();
    if n == 0 {
        return Err(invalid(format!("the {what} matrix is empty")));
    }
    for (i, r) in rows.iter().enumerate() {
        if r.len() != n {
            return Err(invalid(format!(
                "the {what} matrix has {n} rows but row {} has {} entries",
                i + 1,
                r.len()
            )));
        }
        if let Some(j) = r.iter().position(|x| !x.is_finite()) {
            return Err(invalid(format!(
                "the {what} matrix entry ({}, {}) is not finite",
                i + 1,
                j + 1
            )));
        }
    }
    let m = Mat::from_fn(n, n, |i, j| rows[i][j]);
    let scale = m.norm_max().max(f64::MIN_POSITIVE);
    for i in 0..n {
        for j in 0..i {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-12 * scale {
                return Err(invalid(format!(
                    "the {what} matrix is not symmetric: entry ({}, {}) = {} but ({}, {}) = {}",
                    i + 1,
                    j + 1,
                    m[(i, j)],
                    j + 1,
                    i + 1,
                    m[(j, i)]
                )));
            }
        }
    }
    Ok(m)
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
}

impl Structure {
    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        match self {
            Structure::Chain { masses, .. } => masses.len(),
            Structure::Matrices { mass, .. } => mass.nrows(),
            Structure::Frame(f) => f.n_dof,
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

/// A measured output.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Label (`y1`, ... when the file gives none).
    pub name: String,
    /// 0-based degree of freedom.
    pub dof: usize,
    /// What is measured.
    pub quantity: Quantity,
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
            StructureError::Parse { message, .. } => StructureError::Parse {
                path: path.to_path_buf(),
                message,
            },
            other => other,
        })
    }

    /// Parses and validates a TOML model description.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        ModelSpec::from_toml_str(text)
            .map_err(|e| StructureError::Parse {
                path: "<string>".into(),
                message: crate::error::describe_toml_error(text, &e),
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
                return Err(invalid(format!(
                    "actuator {} must have {} finite weights",
                    j + 1,
                    self.n_dof()
                )));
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
            check_dof("sensor", i, s.dof + 1, self.n_dof())?;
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

/// A change of the structure itself: the paper's "structural damage".
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StructuralChange {
    /// Scale mass `index` (0-based) of a chain, or diagonal entry (index, index) of a full M.
    Mass {
        /// 0-based mass or dof.
        index: usize,
        /// Factor (0.5 halves it).
        scale: f64,
    },
    /// Scale spring `index` (0-based, file order) of a chain.
    Spring {
        /// 0-based spring.
        index: usize,
        /// Factor.
        scale: f64,
    },
    /// Scale entry (row, col) and its mirror of a full mass matrix.
    MassEntry {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// Factor.
        scale: f64,
    },
    /// Scale the stiffness of element `index` (0-based) of a frame or truss, e.g. a brace whose
    /// bolted connection loosened.
    Element {
        /// 0-based element.
        index: usize,
        /// Factor.
        scale: f64,
    },
    /// Scale entry (row, col) and its mirror of a full stiffness matrix.
    StiffnessEntry {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// Factor.
        scale: f64,
    },
}

impl StructuralChange {
    fn apply(&self, structure: &mut Structure) -> Result<()> {
        let check_scale = |scale: f64, positive: bool| -> Result<()> {
            if !scale.is_finite() || scale < 0.0 || (positive && scale == 0.0) {
                Err(invalid(format!(
                    "scale factor {scale} must be finite and {}",
                    if positive { "positive" } else { "non-negative" }
                )))
            } else {
                Ok(())
            }
        };
        let n = structure.n_dof();
        let range = |what: &'static str, index: usize, count: usize| -> Result<()> {
            if index >= count {
                Err(StructureError::IndexOutOfRange {
                    what,
                    index: index + 1,
                    count,
                })
            } else {
                Ok(())
            }
        };
        match (*self, structure) {
            (StructuralChange::Mass { index, scale }, Structure::Chain { masses, .. }) => {
                check_scale(scale, true)?;
                range("mass", index, masses.len())?;
                masses[index] *= scale;
            }
            (StructuralChange::Mass { index, scale }, Structure::Matrices { mass, .. }) => {
                check_scale(scale, true)?;
                range("mass", index, n)?;
                mass[(index, index)] *= scale;
            }
            (StructuralChange::Spring { index, scale }, Structure::Chain { springs, .. }) => {
                check_scale(scale, false)?;
                range("spring", index, springs.len())?;
                springs[index] *= scale;
            }
            (StructuralChange::Element { index, scale }, Structure::Frame(f)) => {
                check_scale(scale, false)?;
                range("element", index, f.elements.len())?;
                f.elements[index].3 *= scale;
            }
            (StructuralChange::Element { .. }, _) => {
                return Err(invalid("only frames and trusses have elements"));
            }
            (
                StructuralChange::Mass { .. } | StructuralChange::Spring { .. },
                Structure::Frame(_),
            ) => {
                return Err(invalid(
                    "a frame or truss has elements, not masses and springs: scale an element",
                ));
            }
            (StructuralChange::Spring { .. }, Structure::Matrices { .. }) => {
                return Err(invalid(
                    "a matrix model has no springs: scale a stiffness entry instead",
                ));
            }
            (StructuralChange::MassEntry { row, col, scale }, Structure::Matrices { mass, .. }) => {
                check_scale(scale, true)?;
                range("mass matrix row", row, n)?;
                range("mass matrix column", col, n)?;
                mass[(row, col)] *= scale;
                if row != col {
                    mass[(col, row)] *= scale;
                }
            }
            (
                StructuralChange::StiffnessEntry { row, col, scale },
                Structure::Matrices { stiffness, .. },
            ) => {
                check_scale(scale, false)?;
                range("stiffness matrix row", row, n)?;
                range("stiffness matrix column", col, n)?;
                stiffness[(row, col)] *= scale;
                if row != col {
                    stiffness[(col, row)] *= scale;
                }
            }
            (StructuralChange::MassEntry { .. } | StructuralChange::StiffnessEntry { .. }, _) => {
                return Err(invalid(
                    "matrix entries can be scaled only in a matrix model; scale a mass or spring",
                ));
            }
        }
        Ok(())
    }
}
