//! Finite-element frames and trusses: 3-D Euler-Bernoulli beam elements (6 DOF per node) and
//! pin-jointed bar elements, assembled into global mass and stiffness matrices.
//!
//! A *frame* has six degrees of freedom per node (ux, uy, uz, rx, ry, rz) and may mix beams and
//! bars (braces); a *truss* has three (ux, uy, uz) and only bars. Supported degrees of freedom are
//! removed; the remaining ones are numbered node by node, in the order above. A free degree of
//! freedom may rest on a spring to ground (`[[structure.springs]]`, [`SpringSpec`]), added
//! before the rotations of a lumped-mass frame are condensed.

use std::fmt;

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{Result, StructureError};
use crate::symmetric::symmetric_part;

mod springs;
mod validate;

pub use springs::SpringSpec;
use validate::{
    check_nodes, check_sections, checked_elements, checked_point_masses, fixed_dofs, number_dofs,
};

/// A translational or rotational direction at a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Translation along global x.
    X,
    /// Translation along global y.
    Y,
    /// Translation along global z.
    Z,
    /// Rotation about global x.
    Rx,
    /// Rotation about global y.
    Ry,
    /// Rotation about global z.
    Rz,
}

impl fmt::Display for Direction {
    /// The name a model file uses: `x`, `y`, `z`, `rx`, `ry` or `rz`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Direction::X => "x",
            Direction::Y => "y",
            Direction::Z => "z",
            Direction::Rx => "rx",
            Direction::Ry => "ry",
            Direction::Rz => "rz",
        })
    }
}

impl Direction {
    fn offset(self) -> usize {
        match self {
            Direction::X => 0,
            Direction::Y => 1,
            Direction::Z => 2,
            Direction::Rx => 3,
            Direction::Ry => 4,
            Direction::Rz => 5,
        }
    }
}

/// Cross-section and material of an element.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Young's modulus (Pa).
    pub e: f64,
    /// Shear modulus (Pa); beams only.
    #[serde(default)]
    pub g: f64,
    /// Density (kg/m^3).
    pub density: f64,
    /// Area (m^2).
    pub area: f64,
    /// Second moment of area about the local y axis (m^4); beams only.
    #[serde(default)]
    pub iy: f64,
    /// Second moment of area about the local z axis (m^4); beams only.
    #[serde(default)]
    pub iz: f64,
    /// Torsion constant (m^4); beams only.
    #[serde(default)]
    pub j: f64,
}

/// The kind of an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ElementKind {
    /// 3-D Euler-Bernoulli beam: axial, torsion and bending in two planes.
    Beam,
    /// Pin-jointed bar: axial only.
    Bar,
}

/// An element between two nodes (1-based in files).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    /// Beam or bar.
    pub kind: ElementKind,
    /// The two end nodes (1-based).
    pub nodes: [usize; 2],
    /// Name of its section.
    pub section: String,
    /// Optional label (e.g. "brace 3").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// Fixed degrees of freedom of a node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    /// Node (1-based).
    pub node: usize,
    /// Fixed directions; empty or absent means all of the node's.
    #[serde(default)]
    pub fixed: Vec<Direction>,
}

/// A point mass at a node (kg), added to its translations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    /// Node (1-based).
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
}

/// How a frame's mass is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MassModel {
    /// Consistent beam mass (translations and rotations), lumped bar mass.
    #[default]
    Consistent,
    /// Half of every element's mass on each end node, translations only; the rotations, which
    /// then carry no inertia, are condensed out statically (K_tt - K_tr K_rr^-1 K_rt), leaving
    /// three degrees of freedom per node. Without massless rotations of kHz frequency, the model
    /// suits sample rates of a few hundred Hz.
    Lumped,
}

/// A validated finite-element model.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameModel {
    /// Six (frame) or three (truss) degrees of freedom per node before condensation.
    pub dofs_per_node: usize,
    /// Mass model.
    pub mass_model: MassModel,
    /// Node coordinates (m).
    pub nodes: Vec<[f64; 3]>,
    /// Elements: kind, 0-based nodes, section, stiffness scale (1 unless changed).
    pub elements: Vec<(ElementKind, [usize; 2], Section, f64)>,
    /// Point masses (0-based node, kg).
    pub point_masses: Vec<(usize, f64)>,
    /// Springs to ground: free DOF index (before condensation) and stiffness (N/m, N m/rad).
    pub springs: Vec<(usize, f64)>,
    /// For every node and direction, the index among all free DOFs, or `None` if supported.
    pub dof_map: Vec<[Option<usize>; 6]>,
    /// Number of free degrees of freedom before condensation.
    pub n_free: usize,
    /// The free DOFs kept in the model (all, or the translations when rotations are condensed),
    /// in order: model DOF i is free DOF `kept[i]`.
    pub kept: Vec<usize>,
    /// Number of degrees of freedom of the model.
    pub n_dof: usize,
}

impl FrameModel {
    /// Validates and numbers a frame or truss.
    pub fn new(
        dofs_per_node: usize,
        mass_model: MassModel,
        nodes: Vec<[f64; 3]>,
        sections: &std::collections::BTreeMap<String, Section>,
        elements: &[ElementSpec],
        supports: &[SupportSpec],
        point_masses: &[PointMass],
    ) -> Result<Self> {
        check_nodes(&nodes)?;
        check_sections(sections)?;
        let checked = checked_elements(dofs_per_node, &nodes, sections, elements)?;
        let fixed = fixed_dofs(dofs_per_node, nodes.len(), supports)?;
        let masses = checked_point_masses(nodes.len(), point_masses)?;
        let (dof_map, n_free, kept) = number_dofs(&fixed, dofs_per_node, mass_model);
        if kept.is_empty() {
            return Err(StructureError::AllSupported);
        }
        let model = Self {
            dofs_per_node,
            mass_model,
            nodes,
            elements: checked,
            point_masses: masses,
            springs: Vec::new(),
            dof_map,
            n_free,
            n_dof: kept.len(),
            kept,
        };
        if model.mass_model == MassModel::Lumped
            && model.dofs_per_node == 6
            && model.condense(&model.assemble(true)).is_none()
        {
            return Err(StructureError::FreeRotation);
        }
        Ok(model)
    }

    /// The model DOF of a node (0-based) and direction, if it is free and kept.
    pub fn dof(&self, node: usize, direction: Direction) -> Option<usize> {
        let free = self
            .dof_map
            .get(node)?
            .get(direction.offset())
            .copied()
            .flatten()?;
        self.kept.iter().position(|&k| k == free)
    }

    /// K_tt - K_tr K_rr^-1 K_rt over the kept DOFs t and the condensed ones r.
    fn condense(&self, full: &Mat<f64>) -> Option<Mat<f64>> {
        let dropped: Vec<usize> = (0..self.n_free)
            .filter(|i| !self.kept.contains(i))
            .collect();
        let (t, r) = (&self.kept, &dropped);
        let ktt = Mat::from_fn(t.len(), t.len(), |i, j| full[(t[i], t[j])]);
        if r.is_empty() {
            return Some(ktt);
        }
        let krr = Mat::from_fn(r.len(), r.len(), |i, j| full[(r[i], r[j])]);
        let krt = Mat::from_fn(r.len(), t.len(), |i, j| full[(r[i], t[j])]);
        let llt = krr.llt(faer::Side::Lower).ok()?;
        let x = faer::linalg::solvers::Solve::solve(&llt, &krt);
        let out = &ktt - krt.transpose() * &x;
        out.is_all_finite().then_some(out)
    }

    /// Global stiffness matrix of the model DOFs (N/m, N m/rad), rotations condensed for lumped
    /// mass.
    pub fn stiffness(&self) -> Mat<f64> {
        let full = self.assemble(true);
        // Construction checked that the condensation exists.
        self.condense(&full).unwrap_or(full)
    }

    /// Global mass matrix: consistent beam mass, lumped bar mass, point masses (or all lumped).
    pub fn mass(&self) -> Mat<f64> {
        let full = self.assemble(false);
        let t = &self.kept;
        Mat::from_fn(t.len(), t.len(), |i, j| full[(t[i], t[j])])
    }

    fn assemble(&self, stiffness: bool) -> Mat<f64> {
        let mut global = Mat::<f64>::zeros(self.n_free, self.n_free);
        for &(kind, [a, b], section, scale) in &self.elements {
            let (pa, pb) = (self.nodes[a], self.nodes[b]);
            let lumped = self.mass_model == MassModel::Lumped;
            let (local, t) = match kind {
                ElementKind::Beam => {
                    let l = distance(pa, pb);
                    let k = if stiffness {
                        beam_stiffness(&section, l)
                    } else if lumped {
                        let half = 0.5 * section.density * section.area * l;
                        Mat::from_fn(12, 12, |i, j| if i == j && i % 6 < 3 { half } else { 0.0 })
                    } else {
                        beam_mass(&section, l)
                    };
                    (k, rotation_12(pa, pb))
                }
                ElementKind::Bar => {
                    let k = if stiffness {
                        bar_stiffness(&section, distance(pa, pb))
                    } else {
                        bar_mass(&section, distance(pa, pb))
                    };
                    (k, rotation_bar(pa, pb))
                }
            };
            // Global element matrix T' k T, scattered into the free DOFs of its two nodes.
            let ke = t.transpose() * &local * &t;
            let dirs = if kind == ElementKind::Beam { 6 } else { 3 };
            let index = |e: usize| -> Option<usize> {
                let node = if e < dirs { a } else { b };
                self.dof_map[node][e % dirs]
            };
            let factor = if stiffness { scale } else { 1.0 };
            for i in 0..2 * dirs {
                let Some(gi) = index(i) else { continue };
                for j in 0..2 * dirs {
                    if let Some(gj) = index(j) {
                        global[(gi, gj)] += factor * ke[(i, j)];
                    }
                }
            }
        }
        if stiffness {
            for &(g, k) in &self.springs {
                global[(g, g)] += k;
            }
        } else {
            for &(node, m) in &self.point_masses {
                for d in 0..3 {
                    if let Some(g) = self.dof_map[node][d] {
                        global[(g, g)] += m;
                    }
                }
            }
        }
        // Exact symmetry, whatever the rounding of T' k T.
        symmetric_part(global.as_ref())
    }
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
}

/// The local axes of an element: x along it; z = x cross (global z), horizontal (for a vertical
/// element x cross (global x)); y = z cross x, in the vertical plane through the element. The
/// section's `iz` thus governs bending in that vertical plane and `iy` bending sideways.
fn local_axes(a: [f64; 3], b: [f64; 3]) -> [[f64; 3]; 3] {
    let l = distance(a, b);
    let ex = [(b[0] - a[0]) / l, (b[1] - a[1]) / l, (b[2] - a[2]) / l];
    let up = if ex[2].abs() > 0.999 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let ez_raw = cross(ex, up);
    let n = (ez_raw[0].powi(2) + ez_raw[1].powi(2) + ez_raw[2].powi(2)).sqrt();
    let ez = [ez_raw[0] / n, ez_raw[1] / n, ez_raw[2] / n];
    let ey = cross(ez, ex);
    [ex, ey, ez]
}

/// The 12 x 12 transformation from global to local beam DOFs (four 3 x 3 rotation blocks).
fn rotation_12(a: [f64; 3], b: [f64; 3]) -> Mat<f64> {
    let r = local_axes(a, b);
    Mat::from_fn(
        12,
        12,
        |i, j| if i / 3 == j / 3 { r[i % 3][j % 3] } else { 0.0 },
    )
}

/// The 6 x 6 transformation of a bar's translations.
fn rotation_bar(a: [f64; 3], b: [f64; 3]) -> Mat<f64> {
    let r = local_axes(a, b);
    Mat::from_fn(
        6,
        6,
        |i, j| if i / 3 == j / 3 { r[i % 3][j % 3] } else { 0.0 },
    )
}

/// Local stiffness of a bar: EA/L along its axis.
fn bar_stiffness(s: &Section, l: f64) -> Mat<f64> {
    let k = s.e * s.area / l;
    let mut m = Mat::<f64>::zeros(6, 6);
    m[(0, 0)] = k;
    m[(3, 3)] = k;
    m[(0, 3)] = -k;
    m[(3, 0)] = -k;
    m
}

/// Lumped mass of a bar: half its mass on each end, in every translation.
fn bar_mass(s: &Section, l: f64) -> Mat<f64> {
    let half = 0.5 * s.density * s.area * l;
    Mat::from_fn(6, 6, |i, j| if i == j { half } else { 0.0 })
}

/// Adds `v` to entry (i, j) of a symmetric matrix and to its mirror (j, i), so that an element
/// matrix is written by its upper triangle alone.
fn add_symmetric(m: &mut Mat<f64>, i: usize, j: usize, v: f64) {
    m[(i, j)] += v;
    if i != j {
        m[(j, i)] += v;
    }
}

/// Local stiffness of a 3-D Euler-Bernoulli beam; DOFs (u, v, w, rx, ry, rz) at each end.
fn beam_stiffness(s: &Section, l: f64) -> Mat<f64> {
    let mut k = Mat::<f64>::zeros(12, 12);
    let mut set = |i, j, v| add_symmetric(&mut k, i, j, v);
    let ea = s.e * s.area / l;
    set(0, 0, ea);
    set(6, 6, ea);
    set(0, 6, -ea);
    let gj = s.g * s.j / l;
    set(3, 3, gj);
    set(9, 9, gj);
    set(3, 9, -gj);
    // Bending in the local x-y plane (v, rz) uses Iz; in x-z (w, ry) uses Iy.
    for (disp, rot, inertia, sign) in [(1usize, 5usize, s.iz, 1.0), (2, 4, s.iy, -1.0)] {
        let ei = s.e * inertia;
        let (a, b, c) = (12.0 * ei / l.powi(3), 6.0 * ei / l.powi(2), ei / l);
        let (v1, r1, v2, r2) = (disp, rot, disp + 6, rot + 6);
        set(v1, v1, a);
        set(v2, v2, a);
        set(v1, v2, -a);
        set(v1, r1, sign * b);
        set(v1, r2, sign * b);
        set(v2, r1, -sign * b);
        set(v2, r2, -sign * b);
        set(r1, r1, 4.0 * c);
        set(r2, r2, 4.0 * c);
        set(r1, r2, 2.0 * c);
    }
    k
}

/// Consistent mass of a 3-D beam (Przemieniecki), with the torsional inertia of the section.
fn beam_mass(s: &Section, l: f64) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(12, 12);
    let mut set = |i, j, v| add_symmetric(&mut m, i, j, v);
    let mass = s.density * s.area * l;
    set(0, 0, mass / 3.0);
    set(6, 6, mass / 3.0);
    set(0, 6, mass / 6.0);
    let polar = s.density * (s.iy + s.iz) * l;
    set(3, 3, polar / 3.0);
    set(9, 9, polar / 3.0);
    set(3, 9, polar / 6.0);
    let f = mass / 420.0;
    for (disp, rot, sign) in [(1usize, 5usize, 1.0), (2, 4, -1.0)] {
        let (v1, r1, v2, r2) = (disp, rot, disp + 6, rot + 6);
        set(v1, v1, 156.0 * f);
        set(v2, v2, 156.0 * f);
        set(v1, v2, 54.0 * f);
        set(v1, r1, sign * 22.0 * l * f);
        set(v2, r2, -sign * 22.0 * l * f);
        set(v1, r2, -sign * 13.0 * l * f);
        set(v2, r1, sign * 13.0 * l * f);
        set(r1, r1, 4.0 * l * l * f);
        set(r2, r2, 4.0 * l * l * f);
        set(r1, r2, -3.0 * l * l * f);
    }
    m
}

#[cfg(test)]
mod tests;
