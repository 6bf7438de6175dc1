//! The `kind = "elements"` structure: a mass matrix and a stiffness assembled from elements.
//!
//! Each element contributes `stiffness * E` over a few degrees of freedom: a spring between two
//! dofs (E = w w', w = e_i - e_j), a spring to ground (w = e_i), a general rank-one element
//! (any w, e.g. a column line of a rigid-diaphragm floor model, whose drift is
//! u_x(f) - y_c theta(f) - (u_x(f-1) - y_c theta(f-1))), or a symmetric positive semi-definite
//! element matrix over listed dofs. Because K is a sum of named parts, a local stiffness loss
//! (`element:N:scale=F`) is physical.

use faer::{Mat, Side};
use serde::{Deserialize, Serialize};

use crate::build::{check_positive, check_weights, square_symmetric};
use crate::error::{Result, StructureError, Subject};
use crate::symmetric::symmetric_part;

/// The structure of an elements model, before validation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementsSpec {
    /// Full symmetric positive-definite mass matrix rows (kg, kg m, kg m^2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Vec<Vec<f64>>>,
    /// A diagonal mass matrix (kg), in place of `mass`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub masses: Option<Vec<f64>>,
    /// The stiffness elements; K is their sum.
    pub elements: Vec<StiffnessElementSpec>,
}

/// One stiffness element, before validation: `dofs` (one or two), `weights`, or `dofs` with a
/// `matrix`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessElementSpec {
    /// Optional label (e.g. "storey 2 column line A").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Stiffness (N/m or N m/rad), positive; required except with `matrix` (default 1 there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// 1-based dofs: `[i]` a spring to ground, `[i, j]` a spring between i and j, or the dofs
    /// of `matrix`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dofs: Option<Vec<usize>>,
    /// A rank-one element k w w', one weight per degree of freedom.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
    /// A symmetric positive semi-definite element matrix over `dofs`, scaled by `stiffness`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub matrix: Option<Vec<Vec<f64>>>,
}

/// A validated stiffness element: `stiffness * matrix` over `dofs`.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessElement {
    /// Label (`element N` when the file gives none).
    pub name: String,
    /// 0-based degrees of freedom, distinct.
    pub dofs: Vec<usize>,
    /// Exactly symmetric positive semi-definite pattern over `dofs`.
    pub matrix: Mat<f64>,
    /// Factor on `matrix` (scaled by structural changes).
    pub stiffness: f64,
}

/// A validated elements model.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementsModel {
    /// Mass matrix.
    pub mass: Mat<f64>,
    /// Stiffness elements in file order.
    pub elements: Vec<StiffnessElement>,
}

impl ElementsModel {
    /// Validates the mass and every element (dofs in range and distinct, weights per dof,
    /// symmetric positive semi-definite element matrices).
    pub fn new(spec: ElementsSpec) -> Result<Self> {
        let mass = match (spec.mass, spec.masses) {
            (Some(rows), None) => square_symmetric(Subject::new("mass"), &rows)?,
            (None, Some(m)) => {
                if m.is_empty() {
                    return Err(needs(MODEL, "at least one mass"));
                }
                check_positive("mass", &m)?;
                Mat::from_fn(m.len(), m.len(), |i, j| if i == j { m[i] } else { 0.0 })
            }
            _ => {
                return Err(needs(
                    MODEL,
                    "exactly one of `mass` (a matrix) or `masses` (its diagonal)",
                ));
            }
        };
        if spec.elements.is_empty() {
            return Err(needs(MODEL, "at least one element"));
        }
        let n = mass.nrows();
        let elements = spec
            .elements
            .into_iter()
            .enumerate()
            .map(|(k, e)| element(k, e, n))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self { mass, elements })
    }

    /// The stiffness matrix, the sum of the elements.
    pub fn stiffness(&self) -> Mat<f64> {
        let n = self.mass.nrows();
        let mut k = Mat::<f64>::zeros(n, n);
        for e in &self.elements {
            for (a, &da) in e.dofs.iter().enumerate() {
                for (b, &db) in e.dofs.iter().enumerate() {
                    k[(da, db)] += e.stiffness * e.matrix[(a, b)];
                }
            }
        }
        k
    }
}

/// Element `k` (0-based) of a model with `n` degrees of freedom.
fn element(k: usize, spec: StiffnessElementSpec, n: usize) -> Result<StiffnessElement> {
    let label = Subject::numbered("element", k + 1).named(spec.name.clone());
    let stiffness = match (spec.stiffness, &spec.matrix) {
        (Some(s), _) => s,
        (None, Some(_)) => 1.0,
        (None, None) => {
            return Err(StructureError::Needs {
                what: label,
                needs: "a `stiffness`",
            });
        }
    };
    if !(stiffness.is_finite() && stiffness > 0.0) {
        return Err(StructureError::OutOfRange {
            what: label,
            quantity: Some("stiffness"),
            value: stiffness,
            expected: "positive",
        });
    }
    let (dofs, matrix) = match (spec.dofs, spec.weights, spec.matrix) {
        (Some(dofs), None, None) => {
            let dofs = element_dofs(&label, &dofs, n)?;
            let matrix = match dofs.len() {
                1 => Mat::from_fn(1, 1, |_, _| 1.0),
                2 => Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { -1.0 }),
                count => return Err(StructureError::SpringDofs { what: label, count }),
            };
            (dofs, matrix)
        }
        (None, Some(w), None) => {
            check_weights(label.clone(), &w, n)?;
            let dofs: Vec<usize> = (0..n).filter(|&i| w[i] != 0.0).collect();
            let matrix = Mat::from_fn(dofs.len(), dofs.len(), |a, b| w[dofs[a]] * w[dofs[b]]);
            (dofs, matrix)
        }
        (Some(dofs), None, Some(rows)) => {
            let dofs = element_dofs(&label, &dofs, n)?;
            (
                dofs.clone(),
                element_matrix(label.clone(), &rows, dofs.len())?,
            )
        }
        _ => {
            return Err(StructureError::Needs {
                what: label,
                needs: "exactly one of `dofs`, `weights`, or `dofs` with `matrix`",
            });
        }
    };
    Ok(StiffnessElement {
        name: spec.name.unwrap_or_else(|| format!("element {}", k + 1)),
        dofs,
        matrix,
        stiffness,
    })
}

/// 1-based dofs to 0-based, each in range and none repeated.
fn element_dofs(label: &Subject, dofs: &[usize], n: usize) -> Result<Vec<usize>> {
    if dofs.is_empty() {
        return Err(StructureError::Needs {
            what: label.clone(),
            needs: "at least one dof in `dofs`",
        });
    }
    for (i, &dof) in dofs.iter().enumerate() {
        if dof == 0 || dof > n {
            return Err(StructureError::DofOutOfRange {
                what: label.clone(),
                dof,
                count: n,
            });
        }
        if dofs[..i].contains(&dof) {
            return Err(StructureError::RepeatedDof {
                what: label.clone(),
                dof,
            });
        }
    }
    Ok(dofs.iter().map(|d| d - 1).collect())
}

/// A symmetric positive semi-definite `size` x `size` element matrix, made exactly symmetric.
fn element_matrix(label: Subject, rows: &[Vec<f64>], size: usize) -> Result<Mat<f64>> {
    if rows.len() != size {
        return Err(StructureError::ElementMatrixSize {
            what: label,
            dofs: size,
            rows: rows.len(),
        });
    }
    let m = square_symmetric(label.clone(), rows)?;
    let m = symmetric_part(m.as_ref());
    let eig =
        m.self_adjoint_eigenvalues(Side::Lower)
            .map_err(|_| StructureError::Decomposition {
                operation: "the eigenvalues of an element matrix",
            })?;
    let largest = eig.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    if largest == 0.0 {
        return Err(StructureError::ZeroMatrix { matrix: label });
    }
    let most_negative = eig.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    // Relative to the largest eigenvalue: rounding in the user's numbers is not indefiniteness.
    if most_negative < -1e-10 * largest {
        return Err(StructureError::NotSemiDefinite {
            matrix: label,
            eigenvalue: most_negative,
        });
    }
    Ok(m)
}

/// The subject of the errors of the model as a whole.
const MODEL: &str = "an elements model";

fn needs(what: &'static str, needs: &'static str) -> StructureError {
    StructureError::Needs {
        what: Subject::new(what),
        needs,
    }
}
