//! Structural models and their simulation: the first stage of the `fdi` pipeline.
//!
//! `fdi-structure` turns a description of a vibrating structure (a lumped spring-mass chain, full
//! mass and stiffness matrices, a mass matrix with stiffness elements (springs, rank-one
//! elements such as the column lines of a rigid-diaphragm floor), or a 3-D frame or truss of beam
//! and bar elements, optionally on spring supports; a damping model; actuators and sensors, each
//! at one degree of freedom or a weighted combination of them) into
//!
//! - a modal analysis (natural and damped frequencies, damping ratios, mass-normalised mode
//!   shapes), see [`Model::modal`];
//! - a continuous state-space model and its exact zero-order-hold discretisation through a
//!   Padé scaling-and-squaring matrix exponential ([`expm`]);
//! - simulated test records with faults injected (sensor gain or death, actuator gain or death,
//!   for a whole test or a time window; changed masses, springs or elements) under white,
//!   band-limited, swept-sine or impulse excitation ([`Excitation`]), with measurement noise
//!   whose level is fixed by the healthy structure and optional noise on the recorded inputs,
//!   every record drawn from its own random stream so that results never depend on thread count
//!   ([`Simulator`]). Large models are simulated in modal coordinates
//!   ([`ModalStateSpace`]), exactly and in O(n) per sample.
//!
//! Later stages (`fdi-era`, `fdi-align`, `fdi-outlier`, `fdi-expert`) never depend on this crate:
//! they work on records, whatever produced them. `fdi-pipeline` and the `fdi simulate` command use
//! it to generate the paper's study.
//!
//! # Example
//!
//! ```
//! use fdi_structure::{Excitation, Fault, Model, SimulationParams, Simulator};
//!
//! let model = Model::from_toml_str(r#"
//!     [structure]
//!     kind = "chain"
//!     masses = [1.0, 1.0]
//!     springs = [100.0, 100.0, 100.0]
//!     grounded = "both"
//!     [damping]
//!     modal = [0.02, 0.02]
//!     [[actuators]]
//!     dof = 1
//!     [[sensors]]
//!     dof = 2
//!     quantity = "displacement"
//! "#)?;
//! let modal = model.modal()?;
//! // Two equal masses between three equal springs: omega^2 = k/m and 3k/m.
//! assert!((modal.natural_frequencies_hz[0] - 10.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
//!
//! let params = SimulationParams {
//!     dt: 0.01,
//!     samples: 500,
//!     excitation: Excitation::WhiteNoise,
//!     noise_level: 0.05,
//!     seed: 1,
//! };
//! let faults: Vec<Fault> = vec!["sensor:1:gain=0.2".parse()?];
//! let test = Simulator::new(&model, &faults, params)?.simulate(0);
//! assert_eq!((test.inputs.nrows(), test.inputs.ncols(), test.outputs.ncols()), (500, 1, 1));
//! # Ok::<(), fdi_structure::StructureError>(())
//! ```

mod build;
mod change;
mod elements;
mod error;
pub mod excitation;
mod expm;
mod fault;
pub mod frame;
mod modal;
mod modal_ss;
mod model;
mod simulate;
mod state_space;
mod symmetric;

pub use change::StructuralChange;
pub use elements::{ElementsModel, ElementsSpec, StiffnessElement, StiffnessElementSpec};
pub use error::{Result, StructureError, Subject};
pub use excitation::{Butterworth, Excitation, sweep};
pub use expm::expm;
pub use fault::{Fault, Window};
pub use fdi_data::TestRecord;
pub use frame::{
    Direction, ElementKind, ElementSpec, FrameModel, MassModel, PointMass, Section, SpringSpec,
    SupportSpec,
};
pub use modal::ModalAnalysis;
pub use modal_ss::{ModalBlock, ModalStateSpace};
pub use model::{
    Actuator, ActuatorSpec, Damping, DampingSpec, FrameSpec, Grounding, Model, ModelSpec, Quantity,
    Sensor, SensorSpec, Structure, StructureSpec,
};
pub use simulate::{MODAL_ABOVE_DOF, SimulationParams, Simulator, rms};
pub use state_space::{DiscreteStateSpace, StateSpace};
