//! What can be wrong with a Universal File, as [`DataError::Uff`](crate::DataError::Uff)
//! reports it beside the file, the line and the dataset.

use std::fmt;

use super::NodeDof;
use crate::error::{Role, shown};

/// Where in a dataset a number was read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UffPlace {
    /// A field of the dataset-number line (58b: 3 byte ordering, 4 floating point format,
    /// 5 ASCII lines, 6 bytes).
    IdLine {
        /// The field (1-based).
        field: u8,
    },
    /// A field of a header record (dataset 58: records 1 to 11).
    Record {
        /// The record (1-based).
        record: u8,
        /// The field (1-based).
        field: u8,
    },
    /// A data value (record 12): its position among the dataset's values, abscissa values of
    /// x-y pairs included.
    Value {
        /// The value (1-based).
        index: usize,
    },
}

impl fmt::Display for UffPlace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UffPlace::IdLine { field } => write!(f, "field {field} of the dataset-number line"),
            UffPlace::Record { record, field } => write!(f, "record {record} field {field}"),
            UffPlace::Value { index } => write!(f, "data value {index}"),
        }
    }
}

/// The part of an abscissa in which two functions of a test differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UffAbscissaPart {
    /// The number of points (record 7 field 2).
    Points,
    /// The abscissa minimum, the time of the first sample (record 7 field 4, or the first
    /// abscissa value of x-y pairs).
    Minimum,
    /// The abscissa increment, the sample interval (record 7 field 5, or the step of x-y
    /// pairs).
    Increment,
}

impl fmt::Display for UffAbscissaPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            UffAbscissaPart::Points => "number of points",
            UffAbscissaPart::Minimum => "abscissa minimum",
            UffAbscissaPart::Increment => "abscissa increment",
        })
    }
}

/// What is wrong with a Universal File (dataset 58 or 58b) read as a test. Text from the file
/// is shown on one line and cut at 40 characters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UffProblem {
    /// No bytes.
    #[error("the file is empty")]
    Empty,
    /// A line longer than any line of a Universal File.
    #[error("a line longer than {limit} bytes (Universal File records have 80 characters)")]
    LineTooLong {
        /// The longest line allowed.
        limit: usize,
    },
    /// Text where a dataset should open with `-1`.
    #[error(
        "'{}' where a dataset should open with -1 (is this a Universal File?)",
        shown(found)
    )]
    ExpectedStart {
        /// The line found.
        found: String,
    },
    /// The line after `-1` is not a dataset number.
    #[error("'{}' after -1, where the dataset number should be", shown(found))]
    DatasetNumber {
        /// The line found.
        found: String,
    },
    /// The file ends in a dataset's header.
    #[error("the file ends before record {record} of the dataset")]
    EndInHeader {
        /// The record missing (1-based).
        record: u8,
    },
    /// The file ends in a dataset's data values.
    #[error("the file ends after {read} of the dataset's {expected} data values")]
    EndInData {
        /// The values read.
        read: usize,
        /// The values declared.
        expected: usize,
    },
    /// The file ends before the `-1` that closes a dataset.
    #[error("the file ends before the -1 that closes the dataset")]
    Unterminated,
    /// More than the declared values, or other text, where `-1` should close the dataset.
    #[error(
        "'{}' after the declared data values, where -1 should close the dataset",
        shown(found)
    )]
    ExtraData {
        /// The line found.
        found: String,
    },
    /// The dataset closes before all its declared values.
    #[error("the dataset closes (-1) after {read} of its {expected} data values")]
    TooFewValues {
        /// The values read.
        read: usize,
        /// The values declared.
        expected: usize,
    },
    /// A field is not a number.
    #[error("{place} holds '{}', not a number", shown(text))]
    NotANumber {
        /// The field.
        place: UffPlace,
        /// Its text.
        text: String,
    },
    /// A field is NaN or infinite.
    #[error("{place} holds {}", shown(text))]
    NonFinite {
        /// The field.
        place: UffPlace,
        /// Its text (or, in binary, the value).
        text: String,
    },
    /// A 58b byte ordering or floating point format other than IEEE 754 in either byte order.
    #[error(
        "58b with byte ordering {byte_order} and floating point format {float_format}: only \
         byte ordering 1 (little endian) or 2 (big endian) with format 2 (IEEE 754) is read"
    )]
    BinaryFormat {
        /// Field 3 of the dataset-number line.
        byte_order: i64,
        /// Field 4 of the dataset-number line.
        float_format: i64,
    },
    /// A 58b declares another number of ASCII header lines than dataset 58's 11.
    #[error("58b declares {lines} ASCII header lines; dataset 58 has 11")]
    BinaryHeaderLines {
        /// Field 5 of the dataset-number line.
        lines: i64,
    },
    /// A 58b's byte count disagrees with its points and data type.
    #[error("58b declares {declared} bytes of data where its points and data type make {expected}")]
    BinarySize {
        /// Field 6 of the dataset-number line.
        declared: i64,
        /// The points times the bytes per point.
        expected: u64,
    },
    /// Binary data declared beyond the end of the file.
    #[error("{bytes} bytes of binary data declared where the rest of the file holds {room}")]
    BinaryBeyondFile {
        /// The bytes declared.
        bytes: i64,
        /// The bytes left in the file.
        room: u64,
    },
    /// A time response with complex values.
    #[error("complex values (ordinate data type {code}): a time response is real")]
    Complex {
        /// Record 7 field 1 (5 or 6).
        code: i64,
    },
    /// An ordinate data type other than 2, 4, 5 and 6.
    #[error(
        "ordinate data type {code}: 2 (real single precision) or 4 (real double precision) \
         is read"
    )]
    OrdinateType {
        /// Record 7 field 1.
        code: i64,
    },
    /// An abscissa spacing other than 0 (uneven) and 1 (even).
    #[error("abscissa spacing {code}: 1 (even) or 0 (uneven, x-y pairs) is read")]
    Spacing {
        /// Record 7 field 3.
        code: i64,
    },
    /// Fewer than two points.
    #[error("{points} points; a test needs at least 2 samples")]
    TooFewPoints {
        /// Record 7 field 2.
        points: i64,
    },
    /// More points declared than the rest of the file can hold: a wrong count or a file cut
    /// short. Refused before any memory is set aside for them.
    #[error(
        "{declared} points declared where the rest of the file has room for at most {room} \
         (a wrong count, or a file cut short)"
    )]
    TooManyPoints {
        /// Record 7 field 2.
        declared: i64,
        /// The most the rest of the file can hold.
        room: u64,
    },
    /// An abscissa increment that is not positive.
    #[error("the abscissa increment is {increment}; a sample interval must be positive")]
    Increment {
        /// The increment (record 7 field 5, or the step of x-y pairs).
        increment: f64,
    },
    /// Uneven abscissa values (x-y pairs) off a uniform grid by more than their rounding.
    #[error(
        "the abscissa is not uniform: point {point} at {time} where a uniform grid puts {expected}"
    )]
    NotUniform {
        /// The point (1-based).
        point: usize,
        /// Its abscissa value.
        time: f64,
        /// The uniform grid's, from the first to the last point.
        expected: f64,
    },
    /// A response direction outside -6 to 6.
    #[error("response direction {code}: a direction is -6 to 6")]
    Direction {
        /// Record 6 field 7.
        code: i64,
    },
    /// A function's abscissa differs from the test's first channel's.
    #[error(
        "the {part} is {value} where the test's first channel (dataset {reference_dataset}) has \
         {reference}: all channels of a test share the abscissa"
    )]
    AbscissaDiffers {
        /// What differs.
        part: UffAbscissaPart,
        /// This function's.
        value: f64,
        /// The first channel's.
        reference: f64,
        /// The first channel's dataset (1-based position in the file).
        reference_dataset: usize,
    },
    /// No dataset 58 of function type 1.
    #[error(
        "no time response (dataset 58 of function type 1) among the file's {datasets} datasets"
    )]
    NoTimeResponse {
        /// The datasets in the file.
        datasets: usize,
    },
    /// No channel would be an input, or none an output.
    #[error(
        "no {role} channels: {}",
        if *role == Role::Input {
            "no time response of an excitation force (ordinate specific data type 13); name \
             the inputs by node and direction"
        } else {
            "no time response but the inputs and the excitation forces; name the outputs by \
             node and direction"
        }
    )]
    NoChannels {
        /// Inputs or outputs.
        role: Role,
    },
    /// An empty list of channels was given.
    #[error("no {role} channels were named")]
    NoneNamed {
        /// Inputs or outputs.
        role: Role,
    },
    /// A channel named by text that is no node and direction.
    #[error(
        "'{}' names no channel of a Universal File: give a node and direction such as 101+X",
        shown(text)
    )]
    NotNodeDof {
        /// The text given.
        text: String,
    },
    /// The abscissa increment differs from the sample interval given.
    #[error("the abscissa increment is {file} s but a sample interval of {given} s was given")]
    IntervalDisagrees {
        /// The file's (s).
        file: f64,
        /// The one given (s).
        given: f64,
    },
    /// A named channel is not among the file's time responses.
    #[error("no time response at {channel} (named as an {role})")]
    ChannelAbsent {
        /// The channel named.
        channel: NodeDof,
        /// Inputs or outputs.
        role: Role,
    },
    /// A named channel is recorded by more than one time response.
    #[error(
        "{channel} is recorded by two time responses (datasets {} and {}), so the name is \
         ambiguous", datasets[0], datasets[1]
    )]
    ChannelRepeated {
        /// The channel named.
        channel: NodeDof,
        /// The first two datasets recording it (1-based positions in the file).
        datasets: [usize; 2],
    },
    /// A channel listed twice as an input or twice as an output.
    #[error(
        "{channel} is listed twice as an {role} (positions {} and {})",
        positions[0], positions[1]
    )]
    ListedTwice {
        /// The channel.
        channel: NodeDof,
        /// Inputs or outputs.
        role: Role,
        /// Its 1-based positions in the list.
        positions: [usize; 2],
    },
    /// A channel named as an input and as an output.
    #[error("{channel} is both an input and an output")]
    InputAndOutput {
        /// The channel.
        channel: NodeDof,
    },
}
