//! Validation of a model description into a [`Model`]: structure, damping, actuators, sensors.

use faer::Mat;

use crate::elements::ElementsModel;
use crate::error::{Result, StructureError};
use crate::frame::{Direction, FrameModel};
use crate::model::{
    Actuator, ActuatorSpec, Damping, DampingSpec, FrameSpec, Grounding, Model, ModelSpec, Sensor,
    SensorSpec, Structure, StructureSpec,
};

impl ModelSpec {
    /// Validates the description and builds the model.
    pub fn build(self) -> Result<Model> {
        let structure = build_structure(self.structure)?;
        let n_dof = structure.n_dof();
        let damping = build_damping(self.damping, n_dof)?;
        let actuators = self
            .actuators
            .into_iter()
            .enumerate()
            .map(|(j, a)| build_actuator(&structure, j, a))
            .collect::<Result<Vec<_>>>()?;
        let sensors = self
            .sensors
            .into_iter()
            .enumerate()
            .map(|(i, s)| build_sensor(&structure, i, s))
            .collect::<Result<Vec<_>>>()?;
        let model = Model {
            name: self.name.unwrap_or_else(|| "model".to_string()),
            structure,
            damping,
            actuators,
            sensors,
        };
        // Catch an indefinite mass or stiffness now rather than at first use.
        let modal = model.modal()?;
        check_frequency_range(&modal.natural_frequencies_hz)?;
        check_no_mode_lost(&modal.natural_frequencies_hz, &model.stiffness_matrix())?;
        Ok(model)
    }
}

/// The highest natural frequency may be at most this many times the lowest non-rigid one.
pub const MAX_FREQUENCY_SPREAD: f64 = 1e8;

/// The highest natural frequency a model may have (Hz).
pub const MAX_FREQUENCY_HZ: f64 = 1e9;

/// Refuses a model whose low modes drowned in the round-off of its high ones: they come out
/// at 0 Hz like rigid-body modes, but the stiffness matrix has fewer null directions than
/// there are such modes (2 kg beside 1e-17 kg, say).
fn check_no_mode_lost(frequencies_hz: &[f64], stiffness: &Mat<f64>) -> Result<()> {
    let highest = frequencies_hz.iter().copied().fold(0.0, f64::max);
    let at_zero = frequencies_hz
        .iter()
        .filter(|f| **f <= 1e-9 * highest)
        .count();
    if at_zero == 0 {
        return Ok(());
    }
    let eigenvalues = stiffness
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|_| StructureError::Decomposition {
            operation: "the eigenvalues of the stiffness matrix",
        })?;
    let largest = eigenvalues.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let null = eigenvalues
        .iter()
        .filter(|v| v.abs() <= 1e-10 * largest)
        .count();
    if at_zero > null {
        return Err(StructureError::InvalidModel(format!(
            "{} of its modes come out at 0 Hz although the stiffness matrix allows {null} \
             rigid-body modes: masses or stiffnesses spread over so many orders of magnitude \
             (highest mode {} Hz) that the low modes are lost to round-off; check for a unit \
             error",
            at_zero,
            fdi_vocab::Number(highest)
        )));
    }
    Ok(())
}

/// Refuses dynamics no test can record: a mass of 1e-300 kg puts a mode at 1e150 Hz, and
/// every sample interval that resolves the structure's other modes then simulates it as zero.
fn check_frequency_range(frequencies_hz: &[f64]) -> Result<()> {
    let highest = frequencies_hz.iter().copied().fold(0.0, f64::max);
    // Rigid-body modes of a free structure sit at round-off above 0 Hz.
    let lowest = frequencies_hz
        .iter()
        .copied()
        .filter(|f| *f > 1e-9 * highest)
        .fold(f64::INFINITY, f64::min);
    let spread = highest / lowest;
    if !highest.is_finite() || highest > MAX_FREQUENCY_HZ {
        return Err(StructureError::InvalidModel(format!(
            "a natural frequency of {} Hz, above {} Hz: check the masses and stiffnesses \
             for a unit error",
            fdi_vocab::Number(highest),
            fdi_vocab::Number(MAX_FREQUENCY_HZ)
        )));
    }
    if lowest.is_finite() && spread > MAX_FREQUENCY_SPREAD {
        return Err(StructureError::InvalidModel(format!(
            "natural frequencies from {} to {} Hz, a spread of {} (at most {}): no sample \
             interval records both ends; check the masses and stiffnesses for a unit error",
            fdi_vocab::Number(lowest),
            fdi_vocab::Number(highest),
            fdi_vocab::Number(spread),
            fdi_vocab::Number(MAX_FREQUENCY_SPREAD)
        )));
    }
    Ok(())
}

fn build_structure(spec: StructureSpec) -> Result<Structure> {
    Ok(match spec {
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
        StructureSpec::Elements(e) => Structure::Elements(ElementsModel::new(e)?),
    })
}

fn build_damping(spec: DampingSpec, n_dof: usize) -> Result<Damping> {
    Ok(match spec {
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
    })
}

fn build_actuator(structure: &Structure, j: usize, a: ActuatorSpec) -> Result<Actuator> {
    let n_dof = structure.n_dof();
    let name = a.name.unwrap_or_else(|| format!("u{}", j + 1));
    if let (Some(node), Some(v), None, None) = (a.node, a.vector, a.direction, a.dof) {
        if a.weights.is_some() || v.iter().any(|c| !c.is_finite()) || v.iter().all(|c| *c == 0.0) {
            return Err(invalid(format!(
                "actuator {}: a force vector must be finite and not zero, without weights",
                j + 1
            )));
        }
        let mut w = vec![0.0; n_dof];
        for (c, dir) in v.iter().zip([Direction::X, Direction::Y, Direction::Z]) {
            if *c != 0.0 {
                w[node_dof(structure, "actuator", j, node, dir)?] = *c;
            }
        }
        return Ok(Actuator { name, weights: w });
    }
    let point = match (a.dof, a.node, a.direction) {
        (Some(dof), None, None) => {
            check_dof("actuator", j, dof, n_dof)?;
            Some(dof - 1)
        }
        (None, Some(node), Some(dir)) => Some(node_dof(structure, "actuator", j, node, dir)?),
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
            check_weights("actuator", j, &w, n_dof)?;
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
    Ok(Actuator { name, weights })
}

fn build_sensor(structure: &Structure, i: usize, s: SensorSpec) -> Result<Sensor> {
    let n_dof = structure.n_dof();
    let name = s.name.unwrap_or_else(|| format!("y{}", i + 1));
    let dof = match (s.dof, s.node, s.direction, s.weights) {
        (Some(dof), None, None, None) => {
            check_dof("sensor", i, dof, n_dof)?;
            dof - 1
        }
        (None, Some(node), Some(dir), None) => node_dof(structure, "sensor", i, node, dir)?,
        (None, None, None, Some(weights)) => {
            check_weights("sensor", i, &weights, n_dof)?;
            return Ok(Sensor {
                name,
                weights,
                quantity: s.quantity,
            });
        }
        _ => {
            return Err(invalid(format!(
                "sensor {} needs exactly one of `dof`, `node` with `direction`, or `weights`",
                i + 1
            )));
        }
    };
    Ok(Sensor::point(name, dof, n_dof, s.quantity))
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
    )?
    .with_springs(&f.springs)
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

pub(crate) fn invalid(msg: impl Into<String>) -> StructureError {
    StructureError::InvalidModel(msg.into())
}

pub(crate) fn check_positive(what: &str, values: &[f64]) -> Result<()> {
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

/// One finite weight per degree of freedom, not all zero (an actuator's force pattern, a
/// sensor's combination, a rank-one element's vector).
pub(crate) fn check_weights(what: &str, index: usize, w: &[f64], n_dof: usize) -> Result<()> {
    if w.len() != n_dof {
        return Err(invalid(format!(
            "{what} {} has {} weights; the model has {n_dof} degrees of freedom",
            index + 1,
            w.len()
        )));
    }
    if w.iter().any(|x| !x.is_finite()) || w.iter().all(|x| *x == 0.0) {
        return Err(invalid(format!(
            "{what} {} weights must be finite and not all zero",
            index + 1
        )));
    }
    Ok(())
}

pub(crate) fn square_symmetric(what: &str, rows: &[Vec<f64>]) -> Result<Mat<f64>> {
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
