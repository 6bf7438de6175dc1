//! What a Universal File says about a test beside its values: where each channel was measured,
//! what it measures and in which units, so that a report can state them.

use super::NodeDof;
use crate::error::Role;

/// The description of a test read from a Universal File, returned beside its
/// [`TestRecord`](crate::TestRecord) by [`read_uff`](crate::read_uff).
#[derive(Debug, Clone, PartialEq)]
pub struct UffInfo {
    /// The abscissa of the first channel (dataset 58 record 8): normally time (specific data
    /// type 17), which Universal Files keep in seconds.
    pub abscissa: UffAxis,
    /// The abscissa minimum: the time of the first sample (s).
    pub start: f64,
    /// The channels: the inputs in input order, then the outputs in output order, as the
    /// record's columns.
    pub channels: Vec<UffChannel>,
}

impl UffInfo {
    /// The input channels, in the order of the record's input columns.
    pub fn inputs(&self) -> impl Iterator<Item = &UffChannel> {
        self.channels.iter().filter(|c| c.role == Role::Input)
    }

    /// The output channels, in the order of the record's output columns.
    pub fn outputs(&self) -> impl Iterator<Item = &UffChannel> {
        self.channels.iter().filter(|c| c.role == Role::Output)
    }
}

/// One channel: a time response (dataset 58 of function type 1).
#[derive(Debug, Clone, PartialEq)]
pub struct UffChannel {
    /// The response node and direction (record 6 fields 6 and 7).
    pub dof: NodeDof,
    /// Input or output.
    pub role: Role,
    /// The dataset (1-based position in the file, datasets of every kind counted).
    pub dataset: usize,
    /// The function's description (ID line 1), unless blank or `NONE`.
    pub description: Option<String>,
    /// The ordinate (record 9): what the channel measures, and its units.
    pub ordinate: UffAxis,
    /// Single or double precision, as stored.
    pub precision: UffPrecision,
    /// Stored as binary 58b (`true`) or ASCII 58.
    pub binary: bool,
}

/// The precision a function's values were stored in (record 7 field 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UffPrecision {
    /// Real single precision (data type 2): ASCII E13.5, six significant digits, or 32-bit
    /// binary.
    Single,
    /// Real double precision (data type 4): ASCII E20.12, or 64-bit binary.
    Double,
}

/// The characteristics of an axis (dataset 58 records 8 to 11).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UffAxis {
    /// The specific data type (field 1): 17 time, 13 excitation force, 12 acceleration, ...;
    /// see [`UffAxis::data_type_name`].
    pub data_type: i64,
    /// The length, force and temperature unit exponents (fields 2 to 4).
    pub exponents: [i64; 3],
    /// The axis label (field 5), unless blank or `NONE`.
    pub label: Option<String>,
    /// The axis units label (field 6), such as `m/s^2`, unless blank or `NONE`.
    pub units: Option<String>,
}

impl UffAxis {
    /// The name of the specific data type in the dataset-58 specification (`"excitation
    /// force"` for 13), `None` for a code it does not name.
    pub fn data_type_name(&self) -> Option<&'static str> {
        Some(match self.data_type {
            0 => "unknown",
            1 => "general",
            2 => "stress",
            3 => "strain",
            5 => "temperature",
            6 => "heat flux",
            8 => "displacement",
            9 => "reaction force",
            11 => "velocity",
            12 => "acceleration",
            13 => "excitation force",
            15 => "pressure",
            16 => "mass",
            17 => "time",
            18 => "frequency",
            19 => "rpm",
            20 => "order",
            _ => return None,
        })
    }
}
