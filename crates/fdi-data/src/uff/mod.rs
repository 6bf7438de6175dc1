//! Reading test records from Universal Files: dataset 58 (function at nodal DOF), ASCII or
//! binary 58b, one time response per channel, one test per file.
//!
//! A Universal File is a sequence of datasets, each opened and closed by a `    -1` line, its
//! number on the line after the opening one. Dataset 58 holds one function: ID lines (records
//! 1 to 5), the DOF (record 6: function type, response node and direction), the data form
//! (record 7: data type, points, abscissa spacing, minimum and increment), the axes (records 8
//! to 11: specific data type, unit exponents, label and units label) and the values (record
//! 12, fixed-width Fortran fields). In 58b the dataset-number line `    58b` also gives the
//! byte ordering, the floating point format and the byte count, and the values follow the 11
//! ASCII header lines as raw binary. The layout is the one of the SDRC dataset-58
//! specification and the UC-SDRL 58b note.
//!
//! Every time response (function type 1) chosen by [`UffChannels`] is a channel; other
//! functions (spectra, FRFs) and other datasets (151, 164, 2411, ...) are passed over. All
//! channels must share the abscissa, whose increment is the sample interval.

mod dof;
mod header;
mod info;
mod problem;
mod reader;
mod values;

use std::path::Path;

pub use dof::{NodeDof, ParseNodeDofError, UffChannels};
pub use info::{UffAxis, UffChannel, UffInfo, UffPrecision};
pub use problem::{UffAbscissaPart, UffPlace, UffProblem};

use self::header::{IdLine, TimeHeader};
use self::reader::Reader;
use self::values::{Layout, Samples};
use crate::error::{DataError, Result, Role};
use crate::{TIME_TOLERANCE, TestRecord};

/// The relative rounding of an abscissa value printed E13.5 (half a unit in the sixth
/// significant digit), with a margin: x-y pairs are uniform when every abscissa value is
/// within this of a uniform grid, plus [`TIME_TOLERANCE`] of a step.
const ABSCISSA_ROUNDING: f64 = 5e-6 * (1.0 + 1e-3);

/// The relative difference within which two channels' increments (and minima) are the same:
/// twice the rounding of record 7's E13.5 fields.
const ABSCISSA_MATCH: f64 = 1e-5;

/// A time response's abscissa: its points, first time and step (s).
#[derive(Debug, Clone, Copy)]
struct Abscissa {
    points: usize,
    start: f64,
    step: f64,
}

/// A time response read as a channel of the test.
struct Function {
    channel: UffChannel,
    /// The line of its record 7, which errors about its abscissa name.
    record7: u64,
    abscissa: Abscissa,
    /// Its record 8.
    abscissa_axis: UffAxis,
    values: Vec<f64>,
}

/// What a pass over the file found.
struct Scan {
    datasets: usize,
    time_responses: usize,
    functions: Vec<Function>,
}

/// Reads one test from a Universal File: each time response (dataset 58 or 58b of function
/// type 1) chosen by `channels` is a column of the record's inputs or outputs, and `index` is
/// the record's index. Returns the record and what the file says about its channels (nodes,
/// directions, roles, data types and units), in the record's column order.
///
/// Values may be real single precision (ordinate data type 2: ASCII 6E13.5, or 32-bit 58b) or
/// double (4: 4E20.12, or 64-bit), with even abscissa spacing or as x-y pairs that are uniform
/// within the rounding of their E13.5 abscissa. Complex functions (5, 6) are refused: a time
/// response is real. 58b must be IEEE 754, in either byte order.
///
/// The sample interval is the abscissa increment (record 7 field 5, printed to six significant
/// digits; Universal Files keep time in seconds), or the step of x-y pairs. All channels must
/// share the number of points, the abscissa minimum and the increment. Every value must be a
/// finite number. A point count is checked against the bytes left in the file before memory
/// is set aside for it, so memory stays within the declared points times the channels, and
/// the file is read once, streaming. Errors name the file, the line where there is one, and
/// the dataset (its 1-based position among the file's datasets).
pub fn read_uff(path: &Path, channels: &UffChannels, index: u64) -> Result<(TestRecord, UffInfo)> {
    channels.check().map_err(|problem| DataError::Uff {
        path: path.to_path_buf(),
        line: None,
        dataset: None,
        problem,
    })?;
    let mut reader = Reader::open(path)?;
    let scan = scan(&mut reader, channels)?;
    assemble(&reader, scan, channels, index)
}

/// Reads the file's datasets, keeping the time responses that are channels.
fn scan(reader: &mut Reader, channels: &UffChannels) -> Result<Scan> {
    let mut scan = Scan {
        datasets: 0,
        time_responses: 0,
        functions: Vec::new(),
    };
    while reader.next_nonblank()? {
        if !reader.is_delimiter() {
            let found = reader.text_lossy();
            return Err(reader.fail(UffProblem::ExpectedStart { found }));
        }
        scan.datasets += 1;
        reader.set_dataset(scan.datasets);
        if !reader.next_line()? {
            return Err(reader.fail(UffProblem::Unterminated));
        }
        let id = header::id_line(reader.text())
            .map_err(|p| reader.fail(p))?
            .filter(|id| id.number > 0)
            .ok_or_else(|| {
                let found = reader.text_lossy();
                reader.fail(UffProblem::DatasetNumber { found })
            })?;
        match (id.number, &id.binary) {
            (58, _) => {
                if let Some(function) = dataset_58(reader, &id, channels, &mut scan)? {
                    same_abscissa(reader, &scan.functions, &function)?;
                    scan.functions.push(function);
                }
            }
            (_, Some(binary)) => values::skip_binary(reader, binary.ascii_lines, binary.bytes)?,
            (_, None) => values::skip_ascii(reader)?,
        }
    }
    Ok(scan)
}

/// Reads the rest of a dataset 58 after its number line: a channel, or `None` for a function
/// that is not one (which is skipped).
fn dataset_58(
    reader: &mut Reader,
    id: &IdLine,
    channels: &UffChannels,
    scan: &mut Scan,
) -> Result<Option<Function>> {
    if let Some(binary) = &id.binary
        && binary.ascii_lines != 11
    {
        let lines = binary.ascii_lines;
        return Err(reader.fail(UffProblem::BinaryHeaderLines { lines }));
    }
    let mut records = Vec::with_capacity(11);
    for record in 1..=11 {
        if !reader.next_line()? {
            return Err(reader.fail(UffProblem::EndInHeader { record }));
        }
        records.push(reader.text().to_vec());
    }
    let record1 = reader.line() - 10;
    let function_type =
        header::function_type(&records[5]).map_err(|p| reader.fail_at(Some(record1 + 5), p))?;
    let skip = |reader: &mut Reader| match &id.binary {
        Some(binary) => values::skip_binary(reader, 0, binary.bytes),
        None => values::skip_ascii(reader),
    };
    if function_type != 1 {
        return skip(reader).map(|()| None);
    }
    scan.time_responses += 1;
    let head = header::time_header(&records)
        .map_err(|(record, p)| reader.fail_at(Some(record1 + u64::from(record) - 1), p))?;
    let Some(role) = channels.role(head.dof, head.ordinate.data_type == 13) else {
        return skip(reader).map(|()| None);
    };
    let record7 = record1 + 6;
    let layout = layout(&head).map_err(|p| reader.fail_at(Some(record7), p))?;
    let samples = match &id.binary {
        Some(binary) => {
            let x_bytes = binary_form(reader, &layout, binary, &head).map_err(|(at, p)| {
                let line = match at {
                    At::IdLine => record1 - 1,
                    At::Record7 => record7,
                };
                reader.fail_at(Some(line), p)
            })?;
            values::read_binary(reader, &layout, binary.byte_order == 1, x_bytes)?
        }
        None => {
            room(reader, &head, layout.ascii_bytes_per_point())
                .map_err(|p| reader.fail_at(Some(record7), p))?;
            values::read_ascii(reader, &layout)?
        }
    };
    let abscissa = abscissa(&head, &samples)
        .map_err(|(line, p)| reader.fail_at(line.then_some(record7), p))?;
    let dataset = reader.dataset().unwrap_or(scan.datasets);
    Ok(Some(Function {
        channel: UffChannel {
            dof: head.dof,
            role,
            dataset,
            description: head.description,
            ordinate: head.ordinate,
            precision: layout.precision,
            binary: id.binary.is_some(),
        },
        record7,
        abscissa,
        abscissa_axis: head.abscissa,
        values: samples.y,
    }))
}

/// The layout of a time response's values (record 7 fields 1 to 3).
fn layout(head: &TimeHeader) -> Result<Layout, UffProblem> {
    let precision = match head.data_type {
        2 => UffPrecision::Single,
        4 => UffPrecision::Double,
        code @ (5 | 6) => return Err(UffProblem::Complex { code }),
        code => return Err(UffProblem::OrdinateType { code }),
    };
    let even = match head.spacing {
        1 => true,
        0 => false,
        code => return Err(UffProblem::Spacing { code }),
    };
    if head.points < 2 {
        return Err(UffProblem::TooFewPoints {
            points: head.points,
        });
    }
    let points = usize::try_from(head.points).map_err(|_| UffProblem::TooManyPoints {
        declared: head.points,
        room: 0,
    })?;
    Ok(Layout {
        precision,
        even,
        points,
    })
}

/// Refuses more points than the rest of the file can hold at `bytes_per_point`.
fn room(reader: &Reader, head: &TimeHeader, bytes_per_point: u64) -> Result<(), UffProblem> {
    let left = reader.remaining();
    if head.points.unsigned_abs().saturating_mul(bytes_per_point) > left {
        return Err(UffProblem::TooManyPoints {
            declared: head.points,
            room: left / bytes_per_point,
        });
    }
    Ok(())
}

/// The header line a 58b problem is on.
enum At {
    /// The dataset-number line, with the 58b fields.
    IdLine,
    /// Record 7, with the data form.
    Record7,
}

/// Checks a 58b's binary fields against its data form, the declared points against the bytes
/// left before anything is set aside for them; returns the bytes of an x-y pair's abscissa
/// value (8, or 4 when a double-precision pair stores it single as in ASCII).
fn binary_form(
    reader: &Reader,
    layout: &Layout,
    binary: &header::BinaryId,
    head: &TimeHeader,
) -> Result<usize, (At, UffProblem)> {
    if !matches!(binary.byte_order, 1 | 2) || binary.float_format != 2 {
        let (byte_order, float_format) = (binary.byte_order, binary.float_format);
        let problem = UffProblem::BinaryFormat {
            byte_order,
            float_format,
        };
        return Err((At::IdLine, problem));
    }
    let y_bytes: u64 = match layout.precision {
        UffPrecision::Single => 4,
        UffPrecision::Double => 8,
    };
    // With the points bounded by the file's length, the products below cannot overflow.
    room(reader, head, y_bytes).map_err(|p| (At::Record7, p))?;
    let (points, declared) = (layout.points as u64, binary.bytes);
    let x_bytes = if layout.even {
        0
    } else if layout.precision == UffPrecision::Double && declared == (12 * points) as i64 {
        4
    } else {
        y_bytes
    };
    room(reader, head, x_bytes + y_bytes).map_err(|p| (At::Record7, p))?;
    let expected = points * (x_bytes + y_bytes);
    if declared != expected as i64 {
        return Err((At::IdLine, UffProblem::BinarySize { declared, expected }));
    }
    Ok(x_bytes as usize)
}

/// A time response's abscissa: record 7's minimum and increment for even spacing, or the
/// abscissa values of x-y pairs, which must be uniform within their rounding. An error comes
/// with whether it is about record 7.
fn abscissa(head: &TimeHeader, samples: &Samples) -> Result<Abscissa, (bool, UffProblem)> {
    let points = samples.y.len();
    let x = &samples.x;
    if x.is_empty() {
        if head.increment.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            let increment = head.increment;
            return Err((true, UffProblem::Increment { increment }));
        }
        return Ok(Abscissa {
            points,
            start: head.minimum,
            step: head.increment,
        });
    }
    // Each value is checked against the grid through the first and the last, so that one
    // value off the grid is named where it is.
    let (start, last) = (x[0], x[points - 1]);
    let grid = (last - start) / (points - 1) as f64;
    if grid.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return Err((false, UffProblem::Increment { increment: grid }));
    }
    for (k, &time) in x.iter().enumerate() {
        let expected = start + k as f64 * grid;
        let allowed = TIME_TOLERANCE * grid + ABSCISSA_ROUNDING * time.abs().max(expected.abs());
        if (time - expected).abs() > allowed {
            let point = k + 1;
            return Err((
                false,
                UffProblem::NotUniform {
                    point,
                    time,
                    expected,
                },
            ));
        }
    }
    // The step is the slope of the least-squares line through the points, less sensitive to
    // the rounding of the values than the first and last alone.
    let middle = (points - 1) as f64 / 2.0;
    let mean = x.iter().sum::<f64>() / points as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, &time) in x.iter().enumerate() {
        let d = k as f64 - middle;
        sxy += d * (time - mean);
        sxx += d * d;
    }
    let step = sxy / sxx;
    Ok(Abscissa {
        points,
        start,
        step,
    })
}

/// Refuses a channel whose abscissa differs from the first channel's.
fn same_abscissa(reader: &Reader, functions: &[Function], function: &Function) -> Result<()> {
    let Some(first) = functions.first() else {
        return Ok(());
    };
    let (a, b) = (first.abscissa, function.abscissa);
    let close =
        |x: f64, y: f64, slack: f64| (x - y).abs() <= ABSCISSA_MATCH * x.abs().max(y.abs()) + slack;
    let differs = if a.points != b.points {
        Some((UffAbscissaPart::Points, b.points as f64, a.points as f64))
    } else if !close(a.step, b.step, 0.0) {
        Some((UffAbscissaPart::Increment, b.step, a.step))
    } else if !close(a.start, b.start, TIME_TOLERANCE * a.step) {
        Some((UffAbscissaPart::Minimum, b.start, a.start))
    } else {
        None
    };
    match differs {
        None => Ok(()),
        Some((part, value, reference)) => Err(reader.fail_at(
            Some(function.record7),
            UffProblem::AbscissaDiffers {
                part,
                value,
                reference,
                reference_dataset: first.channel.dataset,
            },
        )),
    }
}

/// The channels of `role` in column order (indices into `functions`): the named ones in the
/// order named, or those given the role, in file order.
fn ordered(
    functions: &[Function],
    role: Role,
    named: Option<&[NodeDof]>,
) -> Result<Vec<usize>, UffProblem> {
    let Some(named) = named else {
        let mine = (0..functions.len()).filter(|&k| functions[k].channel.role == role);
        return Ok(mine.collect());
    };
    named
        .iter()
        .map(|&dof| {
            let hits: Vec<usize> = (0..functions.len())
                .filter(|&k| functions[k].channel.dof == dof)
                .collect();
            match hits[..] {
                [k] => Ok(k),
                [] => Err(UffProblem::ChannelAbsent { channel: dof, role }),
                [k, l, ..] => Err(UffProblem::ChannelRepeated {
                    channel: dof,
                    datasets: [functions[k].channel.dataset, functions[l].channel.dataset],
                }),
            }
        })
        .collect()
}

/// The record and its description from the channels read.
fn assemble(
    reader: &Reader,
    scan: Scan,
    channels: &UffChannels,
    index: u64,
) -> Result<(TestRecord, UffInfo)> {
    let fail = |problem| DataError::Uff {
        path: reader.path().to_path_buf(),
        line: None,
        dataset: None,
        problem,
    };
    if scan.time_responses == 0 {
        let datasets = scan.datasets;
        return Err(fail(UffProblem::NoTimeResponse { datasets }));
    }
    let inputs = ordered(&scan.functions, Role::Input, channels.inputs.as_deref()).map_err(fail)?;
    let outputs =
        ordered(&scan.functions, Role::Output, channels.outputs.as_deref()).map_err(fail)?;
    for (role, list) in [(Role::Input, &inputs), (Role::Output, &outputs)] {
        if list.is_empty() {
            return Err(fail(UffProblem::NoChannels { role }));
        }
    }
    let Some(first) = scan.functions.first() else {
        return Err(fail(UffProblem::NoChannels { role: Role::Input }));
    };
    let Abscissa {
        points,
        start,
        step: dt,
    } = first.abscissa;
    let abscissa = first.abscissa_axis.clone();
    let mut functions: Vec<Option<Function>> = scan.functions.into_iter().map(Some).collect();
    let mut infos = Vec::with_capacity(inputs.len() + outputs.len());
    let mut columns = |list: &[usize]| {
        let mut columns = Vec::with_capacity(list.len());
        for function in list.iter().filter_map(|&k| functions[k].take()) {
            infos.push(function.channel);
            columns.push(function.values);
        }
        columns
    };
    let (u, y) = (columns(&inputs), columns(&outputs));
    let record = TestRecord {
        index,
        dt,
        inputs: crate::read::to_matrix(points, u),
        outputs: crate::read::to_matrix(points, y),
    };
    let info = UffInfo {
        abscissa,
        start,
        channels: infos,
    };
    Ok((record, info))
}
