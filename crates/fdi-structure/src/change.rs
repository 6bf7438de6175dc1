//! Structural changes: the paper's "structural damage", applied to a validated structure.

use faer::Mat;

use crate::elements::ElementsModel;
use crate::error::{Result, StructureError, Subject};
use crate::frame::FrameModel;
use crate::model::Structure;

/// A change of the structure itself: the paper's "structural damage".
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StructuralChange {
    /// Scale mass `index` (0-based) of a chain, or diagonal entry (index, index) of a full M (a
    /// matrix or elements model).
    Mass {
        /// 0-based mass or dof.
        index: usize,
        /// Factor (0.5 halves it).
        scale: f64,
    },
    /// Scale spring `index` (0-based, file order) of a chain, or support spring `index` of a
    /// frame or truss.
    Spring {
        /// 0-based spring.
        index: usize,
        /// Factor.
        scale: f64,
    },
    /// Scale entry (row, col) and its mirror of a full mass matrix (a matrix or elements model).
    MassEntry {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// Factor.
        scale: f64,
    },
    /// Scale the stiffness of element `index` (0-based) of a frame, truss or elements model, e.g.
    /// a brace whose bolted connection loosened or a column line that cracked.
    Element {
        /// 0-based element.
        index: usize,
        /// Factor.
        scale: f64,
    },
    /// Scale every stiffness of the structure by one factor: every spring, element and
    /// stiffness-matrix entry. A uniform change of the modulus, as temperature gives: every
    /// natural frequency moves by the factor's square root and no mode shape changes.
    AllStiffness {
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
    pub(crate) fn apply(&self, structure: &mut Structure) -> Result<()> {
        if let StructuralChange::AllStiffness { scale } = *self {
            check_scale(scale, true)?;
            scale_all_stiffness(structure, scale);
            return Ok(());
        }
        match structure {
            Structure::Chain {
                masses, springs, ..
            } => self.apply_chain(masses, springs),
            Structure::Matrices { mass, stiffness } => self.apply_matrices(mass, stiffness),
            Structure::Frame(f) => self.apply_frame(f),
            Structure::Elements(e) => self.apply_elements(e),
        }
    }

    fn apply_chain(&self, masses: &mut [f64], springs: &mut [f64]) -> Result<()> {
        match *self {
            StructuralChange::Mass { index, scale } => {
                *item(masses, "mass", index, scale, true)? *= scale;
            }
            StructuralChange::Spring { index, scale } => {
                *item(springs, "spring", index, scale, false)? *= scale;
            }
            StructuralChange::Element { .. } => return Err(lacks(CHAIN, "elements")),
            StructuralChange::MassEntry { .. } | StructuralChange::StiffnessEntry { .. } => {
                return Err(lacks(CHAIN, "matrix entries"));
            }
            // Applied to the whole structure before the per-kind changes.
            StructuralChange::AllStiffness { .. } => {}
        }
        Ok(())
    }

    fn apply_matrices(&self, mass: &mut Mat<f64>, stiffness: &mut Mat<f64>) -> Result<()> {
        match *self {
            StructuralChange::Mass { index, scale } => scale_diagonal_mass(mass, index, scale)?,
            StructuralChange::Spring { .. } => {
                return Err(StructureError::InapplicableChange {
                    structure: "the matrix model",
                    lacks: "springs",
                    instead: "a stiffness entry",
                });
            }
            StructuralChange::MassEntry { row, col, scale } => {
                check_scale(scale, true)?;
                scale_entry(mass, "mass", row, col, scale)?;
            }
            StructuralChange::StiffnessEntry { row, col, scale } => {
                check_scale(scale, false)?;
                scale_entry(stiffness, "stiffness", row, col, scale)?;
            }
            StructuralChange::Element { .. } => {
                return Err(StructureError::InapplicableChange {
                    structure: "the matrix model",
                    lacks: "elements",
                    instead: "a mass or stiffness entry",
                });
            }
            StructuralChange::AllStiffness { .. } => {}
        }
        Ok(())
    }

    fn apply_frame(&self, f: &mut FrameModel) -> Result<()> {
        match *self {
            StructuralChange::Element { index, scale } => {
                item(&mut f.elements, "element", index, scale, false)?.3 *= scale;
            }
            StructuralChange::Spring { index, scale } if !f.springs.is_empty() => {
                item(&mut f.springs, "spring", index, scale, false)?.1 *= scale;
            }
            StructuralChange::Mass { .. } => return Err(lacks(FRAME, "masses")),
            StructuralChange::Spring { .. } => return Err(lacks(FRAME, "support springs")),
            StructuralChange::MassEntry { .. } | StructuralChange::StiffnessEntry { .. } => {
                return Err(lacks(FRAME, "matrix entries"));
            }
            StructuralChange::AllStiffness { .. } => {}
        }
        Ok(())
    }

    fn apply_elements(&self, e: &mut ElementsModel) -> Result<()> {
        match *self {
            StructuralChange::Element { index, scale } => {
                item(&mut e.elements, "element", index, scale, false)?.stiffness *= scale;
            }
            StructuralChange::Mass { index, scale } => {
                scale_diagonal_mass(&mut e.mass, index, scale)?;
            }
            StructuralChange::MassEntry { row, col, scale } => {
                check_scale(scale, true)?;
                scale_entry(&mut e.mass, "mass", row, col, scale)?;
            }
            StructuralChange::Spring { .. } => return Err(lacks(ELEMENTS, "springs")),
            StructuralChange::StiffnessEntry { .. } => {
                return Err(lacks(ELEMENTS, "stiffness entries"));
            }
            StructuralChange::AllStiffness { .. } => {}
        }
        Ok(())
    }
}

/// Every stiffness of `structure` times `scale`.
fn scale_all_stiffness(structure: &mut Structure, scale: f64) {
    match structure {
        Structure::Chain { springs, .. } => springs.iter_mut().for_each(|k| *k *= scale),
        Structure::Matrices { stiffness, .. } => *stiffness = &*stiffness * faer::Scale(scale),
        Structure::Frame(f) => {
            f.elements.iter_mut().for_each(|e| e.3 *= scale);
            f.springs.iter_mut().for_each(|s| s.1 *= scale);
        }
        Structure::Elements(e) => e.elements.iter_mut().for_each(|e| e.stiffness *= scale),
    }
}

fn check_scale(scale: f64, positive: bool) -> Result<()> {
    if !scale.is_finite() || scale < 0.0 || (positive && scale == 0.0) {
        Err(StructureError::OutOfRange {
            what: Subject::new("the scale factor"),
            quantity: None,
            value: scale,
            expected: if positive {
                "finite and positive"
            } else {
                "finite and non-negative"
            },
        })
    } else {
        Ok(())
    }
}

fn range(what: &'static str, index: usize, count: usize) -> Result<()> {
    if index >= count {
        Err(StructureError::IndexOutOfRange {
            what,
            index: index + 1,
            count,
        })
    } else {
        Ok(())
    }
}

/// Item `index` of the `what`s in `items`, once `scale` passes [`check_scale`] (zero allowed
/// unless `positive`) and the index is in range: what a change is about to scale.
fn item<'a, T>(
    items: &'a mut [T],
    what: &'static str,
    index: usize,
    scale: f64,
    positive: bool,
) -> Result<&'a mut T> {
    check_scale(scale, positive)?;
    range(what, index, items.len())?;
    Ok(&mut items[index])
}

/// Scales diagonal entry `index` of a full mass matrix: the lumped mass of that dof, in effect.
fn scale_diagonal_mass(m: &mut Mat<f64>, index: usize, scale: f64) -> Result<()> {
    check_scale(scale, true)?;
    range("mass", index, m.nrows())?;
    m[(index, index)] *= scale;
    Ok(())
}

/// Scales entry (row, col) of a symmetric matrix and its mirror.
fn scale_entry(m: &mut Mat<f64>, what: &str, row: usize, col: usize, scale: f64) -> Result<()> {
    let n = m.nrows();
    let (row_what, col_what) = match what {
        "mass" => ("mass matrix row", "mass matrix column"),
        _ => ("stiffness matrix row", "stiffness matrix column"),
    };
    range(row_what, row, n)?;
    range(col_what, col, n)?;
    m[(row, col)] *= scale;
    if row != col {
        m[(col, row)] *= scale;
    }
    Ok(())
}

const CHAIN: &str = "the chain";
const FRAME: &str = "the frame or truss";
const ELEMENTS: &str = "the elements model";

/// The change scales something `structure` lacks; the error says what to scale instead.
fn lacks(structure: &'static str, lacks: &'static str) -> StructureError {
    let instead = match structure {
        CHAIN => "a mass or spring",
        _ => "an element",
    };
    StructureError::InapplicableChange {
        structure,
        lacks,
        instead,
    }
}
