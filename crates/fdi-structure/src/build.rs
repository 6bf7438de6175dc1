//! Validation of a model description into a [`Model`]: structure, damping, actuators, sensors.

use faer::Mat;

use crate::elements::ElementsModel;
use crate::error::{Result, StructureError, Subject};
use crate::frame::{Direction, FrameModel};
use crate::model::{
    Actuator, ActuatorSpec, Damping, DampingSpec, FrameSpec, Model, ModelSpec, Sensor, SensorSpec,
    Structure, StructureSpec,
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
        return Err(StructureError::ModesLost {
            lost: at_zero,
            rigid_body: null,
            highest_hz: highest,
        });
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
        return Err(StructureError::FrequencyTooHigh {
            frequency_hz: highest,
            limit_hz: MAX_FREQUENCY_HZ,
        });
    }
    if lowest.is_finite() && spread > MAX_FREQUENCY_SPREAD {
        return Err(StructureError::FrequencySpread {
            lowest_hz: lowest,
            highest_hz: highest,
            spread,
            limit: MAX_FREQUENCY_SPREAD,
        });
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
                return Err(StructureError::Needs {
                    what: Subject::new("a chain"),
                    needs: "at least one mass",
                });
            }
            check_positive("mass", &masses)?;
            let expected = grounded.spring_count(masses.len());
            if springs.len() != expected {
                return Err(StructureError::ChainSprings {
                    masses: masses.len(),
                    grounded,
                    expected,
                    found: springs.len(),
                });
            }
            check_non_negative("spring", &springs)?;
            Structure::Chain {
                masses,
                springs,
                grounded,
            }
        }
        StructureSpec::Matrices { mass, stiffness } => {
            let m = square_symmetric(Subject::new("mass"), &mass)?;
            let k = square_symmetric(Subject::new("stiffness"), &stiffness)?;
            if m.nrows() != k.nrows() {
                return Err(StructureError::MatrixSizes {
                    mass: m.nrows(),
                    stiffness: k.nrows(),
                });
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
                return Err(StructureError::OutOfRange {
                    what: Subject::new("the damping ratio"),
                    quantity: None,
                    value: z,
                    expected: DAMPING_RANGE,
                });
            }
            Damping::Modal(vec![z; n_dof])
        }
        DampingSpec::Modal(ratios) => {
            if ratios.len() != n_dof {
                return Err(StructureError::DampingRatioCount {
                    modes: n_dof,
                    found: ratios.len(),
                });
            }
            for (i, z) in ratios.iter().enumerate() {
                if !(z.is_finite() && (0.0..1.0).contains(z)) {
                    return Err(StructureError::OutOfRange {
                        what: Subject::numbered("mode", i + 1),
                        quantity: Some("damping ratio"),
                        value: *z,
                        expected: DAMPING_RANGE,
                    });
                }
            }
            Damping::Modal(ratios)
        }
        DampingSpec::Rayleigh { mass, stiffness } => {
            let coefficients = [
                ("mass coefficient", mass),
                ("stiffness coefficient", stiffness),
            ];
            for (quantity, value) in coefficients {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(StructureError::OutOfRange {
                        what: Subject::new("Rayleigh damping"),
                        quantity: Some(quantity),
                        value,
                        expected: "finite and non-negative",
                    });
                }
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
            return Err(StructureError::ForceVector { actuator: j + 1 });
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
            return Err(StructureError::Needs {
                what: Subject::numbered("actuator", j + 1),
                needs: "`dof`, or `node` with `direction`, or `weights`",
            });
        }
    };
    let weights = match (point, a.weights) {
        (Some(dof), None) => {
            let mut w = vec![0.0; n_dof];
            w[dof] = 1.0;
            w
        }
        (None, Some(w)) => {
            check_weights(Subject::numbered("actuator", j + 1), &w, n_dof)?;
            w
        }
        _ => {
            return Err(StructureError::Needs {
                what: Subject::numbered("actuator", j + 1),
                needs: "exactly one of `dof` (or `node` and `direction`) or `weights`",
            });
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
            check_weights(Subject::numbered("sensor", i + 1), &weights, n_dof)?;
            return Ok(Sensor {
                name,
                weights,
                quantity: s.quantity,
            });
        }
        _ => {
            return Err(StructureError::Needs {
                what: Subject::numbered("sensor", i + 1),
                needs: "exactly one of `dof`, `node` with `direction`, or `weights`",
            });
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
    what: &'static str,
    index: usize,
    node: usize,
    direction: Direction,
) -> Result<usize> {
    let what = Subject::numbered(what, index + 1);
    let Structure::Frame(frame) = structure else {
        return Err(StructureError::NotAFrame { what });
    };
    if node == 0 || node > frame.nodes.len() {
        return Err(StructureError::NodeOutOfRange {
            what,
            node,
            count: frame.nodes.len(),
        });
    }
    frame
        .dof(node - 1, direction)
        .ok_or(StructureError::NoSuchDof {
            what,
            node,
            direction,
        })
}

/// The rule of every damping ratio.
const DAMPING_RANGE: &str = "in [0, 1)";

/// Every value finite and positive (`what` 1, 2, ... in order: masses).
pub(crate) fn check_positive(what: &'static str, values: &[f64]) -> Result<()> {
    check_each(what, values, "positive", |v| v > 0.0)
}

fn check_non_negative(what: &'static str, values: &[f64]) -> Result<()> {
    check_each(what, values, "non-negative", |v| v >= 0.0)
}

fn check_each(
    what: &'static str,
    values: &[f64],
    expected: &'static str,
    holds: impl Fn(f64) -> bool,
) -> Result<()> {
    match values.iter().position(|&v| !(v.is_finite() && holds(v))) {
        Some(i) => Err(StructureError::OutOfRange {
            what: Subject::numbered(what, i + 1),
            quantity: None,
            value: values[i],
            expected,
        }),
        None => Ok(()),
    }
}

fn check_dof(what: &'static str, index: usize, dof: usize, n_dof: usize) -> Result<()> {
    if dof == 0 || dof > n_dof {
        return Err(StructureError::DofOutOfRange {
            what: Subject::numbered(what, index + 1),
            dof,
            count: n_dof,
        });
    }
    Ok(())
}

/// One finite weight per degree of freedom, not all zero (an actuator's force pattern, a
/// sensor's combination, a rank-one element's vector).
pub(crate) fn check_weights(what: Subject, w: &[f64], n_dof: usize) -> Result<()> {
    if w.len() != n_dof {
        return Err(StructureError::WeightCount {
            what,
            found: w.len(),
            dofs: n_dof,
        });
    }
    if w.iter().any(|x| !x.is_finite()) || w.iter().all(|x| *x == 0.0) {
        return Err(StructureError::BadWeights {
            what,
            expected: "finite and not all zero",
        });
    }
    Ok(())
}

/// The square, finite and symmetric matrix `matrix` (`mass`, `stiffness`, an element) of `rows`.
pub(crate) fn square_symmetric(matrix: Subject, rows: &[Vec<f64>]) -> Result<Mat<f64>> {
    let n = rows.len();
    if n == 0 {
        return Err(StructureError::EmptyMatrix { matrix });
    }
    for (i, r) in rows.iter().enumerate() {
        if r.len() != n {
            return Err(StructureError::RaggedMatrix {
                matrix,
                rows: n,
                row: i + 1,
                entries: r.len(),
            });
        }
        if let Some(j) = r.iter().position(|x| !x.is_finite()) {
            return Err(StructureError::NonFiniteEntry {
                matrix,
                row: i + 1,
                col: j + 1,
            });
        }
    }
    let m = Mat::from_fn(n, n, |i, j| rows[i][j]);
    let scale = m.norm_max().max(f64::MIN_POSITIVE);
    for i in 0..n {
        for j in 0..i {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-12 * scale {
                return Err(StructureError::Asymmetric {
                    matrix,
                    row: i + 1,
                    col: j + 1,
                    value: m[(i, j)],
                    mirror: m[(j, i)],
                });
            }
        }
    }
    Ok(m)
}
