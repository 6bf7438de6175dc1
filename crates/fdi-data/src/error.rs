//! The error type of `fdi-data`: what went wrong, and where (the file, and the line when
//! there is one).

use std::fmt;
use std::path::PathBuf;

/// What can go wrong reading test records.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A file could not be opened or read.
    #[error("{}: cannot read: {error}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Why (part of the message, so not repeated as a source).
        error: std::io::Error,
    },
    /// A directory could not be listed.
    #[error("{}: cannot read the directory: {error}", path.display())]
    UnreadableDirectory {
        /// The directory.
        path: PathBuf,
        /// Why (part of the message, so not repeated as a source).
        error: std::io::Error,
    },
    /// A CSV file is malformed.
    #[error("{}{}: {problem}", path.display(), line.map_or(String::new(), |l| format!(":{l}")))]
    Csv {
        /// The file.
        path: PathBuf,
        /// The line (1-based), when the problem has one.
        line: Option<u64>,
        /// What is wrong.
        problem: CsvProblem,
    },
    /// A Universal File (dataset 58 or 58b) is malformed or holds no test.
    #[error(
        "{}{}{}: {problem}",
        path.display(),
        line.map_or(String::new(), |l| format!(":{l}")),
        dataset.map_or(String::new(), |d| format!(": dataset {d}"))
    )]
    Uff {
        /// The file.
        path: PathBuf,
        /// The line (1-based), when the problem has one.
        line: Option<u64>,
        /// The dataset (1-based position among the file's datasets), when the problem is in
        /// one.
        dataset: Option<usize>,
        /// What is wrong.
        problem: crate::uff::UffProblem,
    },
    /// A NumPy or MATLAB file is malformed or its arrays make no test.
    #[error("{} ({format}): {problem}", path.display())]
    Array {
        /// The file.
        path: PathBuf,
        /// Its format.
        format: crate::Format,
        /// What is wrong.
        problem: ArrayProblem,
    },
    /// A file of a format `fdi` does not read.
    #[error("{}: {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What it is.
        what: crate::format::Unsupported,
    },
    /// A directory holds no test file of a supported format.
    #[error("{}: no test files in the directory (looked for {})", path.display(), crate::listing::known_extensions())]
    NoTestFiles {
        /// The directory.
        path: PathBuf,
    },
    /// The read options are inconsistent.
    #[error("{problem}")]
    Options {
        /// What is wrong.
        problem: crate::options::OptionsProblem,
    },
    /// A test asked for beyond the end of a source.
    #[error("no test {} (the source holds {count})", index + 1)]
    NoTest {
        /// The test asked for (0-based).
        index: usize,
        /// How many the source holds.
        count: usize,
    },
    /// A source of another kind could not give a test; its own words.
    #[error("{name}: {reason}")]
    Source {
        /// The test, as the source names it.
        name: String,
        /// What went wrong.
        reason: String,
    },
}

/// Result alias of this crate.
pub type Result<T, E = DataError> = std::result::Result<T, E>;

/// A channel's role, as messages name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// A recorded command (`u1`, `u2`, ...).
    Input,
    /// A measured response (`y1`, `y2`, ...).
    Output,
}

impl Role {
    /// The prefix of the role's numbered columns.
    pub fn prefix(self) -> char {
        match self {
            Role::Input => 'u',
            Role::Output => 'y',
        }
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Role::Input => "input",
            Role::Output => "output",
        })
    }
}

/// What is wrong with a CSV test file. Column names and cells are shown on one line and cut
/// at 40 characters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvProblem {
    /// No bytes, or a header of empty names only.
    #[error("the file is empty")]
    Empty,
    /// NUL bytes: not text.
    #[error("the file holds binary data (NUL bytes), not CSV text")]
    Binary,
    /// Lines end in CR alone.
    #[error("lines end in a bare CR (old Mac style); convert them to LF or CRLF")]
    BareCr,
    /// The header is not UTF-8.
    #[error("the header is not UTF-8 text (is this a CSV file?)")]
    HeaderNotUtf8,
    /// A line longer than any valid line of the file (the header's columns at most 64
    /// bytes each): refused before it is held in memory.
    #[error("a line longer than {limit} bytes, more than any valid line of this file")]
    LineTooLong {
        /// The longest line allowed.
        limit: usize,
    },
    /// The header could not be parsed.
    #[error("cannot read the header: {reason}")]
    Header {
        /// The CSV reader's words.
        reason: String,
    },
    /// Two columns are named `time` (or `t`).
    #[error("the header has two time columns")]
    TwoTimeColumns,
    /// No column is named `time` (or `t`).
    #[error(
        "no `time` column in the header (without one, give the sample interval: --sample-rate HZ or --dt S)"
    )]
    NoTimeColumn,
    /// An empty list of column names was given.
    #[error("no {role} columns were named")]
    NoneNamed {
        /// Inputs or outputs.
        role: Role,
    },
    /// A named column is not in the header.
    #[error("no column `{}` (named as an {role})", shown(name))]
    NamedColumnAbsent {
        /// The name given.
        name: String,
        /// Inputs or outputs.
        role: Role,
    },
    /// A named column appears more than once in the header.
    #[error("column `{}` appears {times} times", shown(name))]
    NamedColumnRepeated {
        /// The name given.
        name: String,
        /// How often it appears.
        times: usize,
    },
    /// No numbered columns of a role (`u1`, `u2`, ...).
    #[error("no {role} columns ({p}1, {p}2, ...) in the header", p = role.prefix())]
    NoNumberedColumns {
        /// Inputs or outputs.
        role: Role,
    },
    /// A numbered column appears twice.
    #[error("column {}{number} appears twice", role.prefix())]
    NumberedColumnTwice {
        /// Inputs or outputs.
        role: Role,
        /// Its number (1-based).
        number: usize,
    },
    /// A number is skipped in a role's numbered columns.
    #[error("column {}{number} is missing", role.prefix())]
    NumberedColumnMissing {
        /// Inputs or outputs.
        role: Role,
        /// The first number missing (1-based).
        number: usize,
    },
    /// The time column was also named as a channel.
    #[error("column `{}` cannot be both time and a channel", shown(name))]
    TimeIsChannel {
        /// The column.
        name: String,
    },
    /// A column named twice in one `--inputs` or `--outputs` list.
    #[error(
        "column `{}` is listed twice as an {role} (positions {} and {})",
        shown(name), positions[0], positions[1]
    )]
    ListedTwice {
        /// The column.
        name: String,
        /// Input or output.
        role: Role,
        /// Its 1-based positions in the list.
        positions: [usize; 2],
    },
    /// A channel header numbered with non-ASCII digits.
    #[error(
        "column `{}` is numbered with non-ASCII digits; write its number with 0-9",
        shown(name)
    )]
    NumberNotAscii {
        /// The header.
        name: String,
    },
    /// A column was named as an input and as an output.
    #[error("column `{}` is both an input and an output", shown(name))]
    InputAndOutput {
        /// The column.
        name: String,
    },
    /// A row's field count differs from the header's.
    #[error("{found} fields where the header has {expected}")]
    FieldCount {
        /// The header's.
        expected: usize,
        /// The row's.
        found: usize,
    },
    /// Any other complaint of the CSV reader.
    #[error("{reason}")]
    Unparsable {
        /// The CSV reader's words.
        reason: String,
    },
    /// A cell holds bytes that are not text.
    #[error("column `{}` holds bytes that are not text", shown(column))]
    NotText {
        /// The column.
        column: String,
    },
    /// A cell is not a number.
    #[error("column `{}` holds '{}', not a number", shown(column), shown(text))]
    NotANumber {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    /// A cell is NaN or infinite.
    #[error("column `{}` holds {}", shown(column), shown(text))]
    NonFinite {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    /// The time column goes back or stands still.
    #[error("the time column does not increase: {time} s after {previous} s")]
    TimeNotIncreasing {
        /// This row's time (s).
        time: f64,
        /// The previous row's (s).
        previous: f64,
    },
    /// The lines to skip before the header are all the file has.
    #[error("the file ends within the {skipped} lines skipped before the header")]
    SkippedEverything {
        /// The lines skipped.
        skipped: u64,
    },
    /// The time column's step differs from the sample interval given.
    #[error("the time column steps {file} s but a sample interval of {given} s was given")]
    IntervalDisagrees {
        /// The time column's step (s).
        file: f64,
        /// The one given (s).
        given: f64,
    },
    /// Fewer than two data rows.
    #[error("{rows} data rows; a test needs at least 2 samples")]
    TooFewRows {
        /// The rows found.
        rows: usize,
    },
    /// A time step differs from the median step by more than
    /// [`TIME_TOLERANCE`](crate::TIME_TOLERANCE).
    #[error(
        "the time column is not uniform: a step of {step} s where the median step is {median} s"
    )]
    NotUniform {
        /// The step (s).
        step: f64,
        /// The median step (s).
        median: f64,
    },
}

/// A cell or name as an error message shows it: on one line, at most 40 characters.
pub(crate) fn shown(text: &str) -> String {
    let mut out: String = text.chars().take(40).flat_map(char::escape_debug).collect();
    if text.chars().count() > 40 {
        out.push_str("...");
    }
    out
}

/// What is wrong with the arrays of a NumPy (`.npy`, `.npz`) or MATLAB (`.mat`) test file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArrayProblem {
    /// The file could not be parsed; the reading crate's words.
    #[error("cannot read the file: {reason}")]
    Malformed {
        /// Why.
        reason: String,
    },
    /// An array holds values that are not real numbers (strings, objects, complex).
    #[error("array `{}` holds {kind}, not real numbers", shown(name))]
    NotNumeric {
        /// The array.
        name: String,
        /// What it holds, in the format's words (a NumPy dtype, a MATLAB class).
        kind: String,
    },
    /// A named array is not in the file.
    #[error(
        "no array `{}` (named as the {role}s); the file holds {}",
        shown(name),
        if available.is_empty() { "no numeric arrays".to_string() } else { available.join(", ") }
    )]
    Absent {
        /// The name looked for.
        name: String,
        /// Inputs or outputs.
        role: Role,
        /// The arrays the file holds.
        available: Vec<String>,
    },
    /// An empty list of arrays or columns was given.
    #[error("no {role} arrays or columns were named")]
    NoneNamed {
        /// Inputs or outputs.
        role: Role,
    },
    /// An array of more than two dimensions (not of length 1).
    #[error(
        "array `{}` has shape {shape:?}; a test needs a vector or a samples x channels matrix",
        shown(name)
    )]
    NotAMatrix {
        /// The array.
        name: String,
        /// Its shape.
        shape: Vec<usize>,
    },
    /// Two arrays of a test hold different numbers of samples.
    #[error(
        "array `{}` holds {samples} samples where the others hold {expected}",
        shown(name)
    )]
    SamplesDiffer {
        /// The array.
        name: String,
        /// Its samples.
        samples: usize,
        /// The others'.
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error(
        "array `{}` holds {value} at sample {sample}, channel {channel}",
        shown(name)
    )]
    NonFinite {
        /// The array.
        name: String,
        /// The sample (1-based).
        sample: usize,
        /// The channel (1-based).
        channel: usize,
        /// The value.
        value: f64,
    },
    /// A single matrix (`.npy`) has no input columns named.
    #[error(
        "a single array of {columns} columns needs --inputs (column numbers from 1); the other \
         columns are the outputs unless --outputs numbers them"
    )]
    InputsNotNumbered {
        /// The matrix's columns.
        columns: usize,
    },
    /// A column number that is not one of the matrix's.
    #[error(
        "'{}' is not a column number from 1 to {columns} (named as an {role})",
        shown(text)
    )]
    BadColumn {
        /// The text given.
        text: String,
        /// Inputs or outputs.
        role: Role,
        /// The matrix's columns.
        columns: usize,
    },
    /// A column numbered twice in one list.
    #[error("column {column} is listed twice as an {role}")]
    ColumnTwice {
        /// The column (1-based).
        column: usize,
        /// Inputs or outputs.
        role: Role,
    },
    /// A column numbered as an input and as an output.
    #[error("column {column} is both an input and an output")]
    InputAndOutput {
        /// The column (1-based).
        column: usize,
    },
    /// `dt` is not a single number.
    #[error("array `dt` has shape {shape:?}; it must be one number (s)")]
    IntervalNotScalar {
        /// Its shape.
        shape: Vec<usize>,
    },
    /// `dt` is not positive and finite.
    #[error("array `dt` holds {value}; the sample interval must be a positive number of seconds")]
    BadInterval {
        /// Its value.
        value: f64,
    },
    /// `t` is not a vector.
    #[error("array `t` has shape {shape:?}; a time vector has one value per sample")]
    TimeNotVector {
        /// Its shape.
        shape: Vec<usize>,
    },
    /// `t` does not step uniformly.
    #[error("array `t` at sample {sample}: {problem}")]
    Time {
        /// The sample (1-based).
        sample: usize,
        /// What is wrong, as for a CSV time column.
        problem: CsvProblem,
    },
    /// No sample interval: no `dt` or `t` in the file and none given.
    #[error("no sample interval: the file has no `dt` or `t`; give --sample-rate HZ or --dt S")]
    NoInterval,
    /// The file's interval and the one given differ.
    #[error("the file's sample interval is {file} s but {given} s was given")]
    IntervalsDisagree {
        /// From the file (s).
        file: f64,
        /// Given (s).
        given: f64,
    },
    /// Fewer than two samples.
    #[error("{samples} samples; a test needs at least 2")]
    TooFewSamples {
        /// The samples.
        samples: usize,
    },
    /// An array larger than the file could hold (a corrupt header), refused before memory is
    /// set aside.
    #[error(
        "array `{}` declares {values} values, more than the file could hold",
        shown(name)
    )]
    TooLarge {
        /// The array.
        name: String,
        /// The values declared.
        values: u128,
    },
}
