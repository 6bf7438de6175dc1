//! Which columns of a header are the time, the inputs and the outputs.

use crate::Columns;
use crate::error::{CsvProblem, Role};

/// The positions of the time, input and output columns in a header.
pub(super) struct Layout {
    /// The time column; `None` when there is none and the sample interval is given.
    pub time: Option<usize>,
    pub inputs: Vec<usize>,
    pub outputs: Vec<usize>,
}

/// Finds the time, input and output columns of a header. Without a time column the interval
/// must be given (`interval_given`).
pub(super) fn locate(
    headers: &csv::StringRecord,
    columns: &Columns,
    interval_given: bool,
) -> Result<Layout, CsvProblem> {
    let mut time = None;
    for (col, name) in headers.iter().enumerate() {
        let lower = name.to_ascii_lowercase();
        if (lower == "time" || lower == "t") && time.replace(col).is_some() {
            return Err(CsvProblem::TwoTimeColumns);
        }
    }
    if time.is_none() && !interval_given {
        return Err(CsvProblem::NoTimeColumn);
    }
    let find = |role: Role, names: &Option<Vec<String>>| match names {
        Some(names) => named(headers, names, role),
        None => numbered(headers, role),
    };
    let inputs = find(Role::Input, &columns.inputs)?;
    let outputs = find(Role::Output, &columns.outputs)?;
    if let Some(c) = inputs.iter().chain(&outputs).find(|c| Some(**c) == time) {
        return Err(CsvProblem::TimeIsChannel {
            name: headers[*c].to_string(),
        });
    }
    let mut all: Vec<usize> = inputs.iter().chain(&outputs).copied().collect();
    all.sort();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(CsvProblem::InputAndOutput {
            name: headers[w[0]].to_string(),
        });
    }
    Ok(Layout {
        time,
        inputs,
        outputs,
    })
}

/// The columns named `names`, each of which must appear exactly once.
fn named(
    headers: &csv::StringRecord,
    names: &[String],
    role: Role,
) -> Result<Vec<usize>, CsvProblem> {
    if names.is_empty() {
        return Err(CsvProblem::NoneNamed { role });
    }
    if let Some((k, name)) = names
        .iter()
        .enumerate()
        .find(|(k, n)| names[..*k].contains(n))
    {
        let first = names.iter().position(|n| n == name).unwrap_or(0);
        return Err(CsvProblem::ListedTwice {
            name: name.clone(),
            role,
            positions: [first + 1, k + 1],
        });
    }
    names
        .iter()
        .map(|n| {
            let hits: Vec<usize> = headers
                .iter()
                .enumerate()
                .filter(|(_, h)| h == n)
                .map(|(i, _)| i)
                .collect();
            match hits[..] {
                [i] => Ok(i),
                [] => Err(CsvProblem::NamedColumnAbsent {
                    name: n.clone(),
                    role,
                }),
                _ => Err(CsvProblem::NamedColumnRepeated {
                    name: n.clone(),
                    times: hits.len(),
                }),
            }
        })
        .collect()
}

/// The columns `u1, u2, ...` (or `y1, ...`), numbered from 1 without a gap, in number order.
fn numbered(headers: &csv::StringRecord, role: Role) -> Result<Vec<usize>, CsvProblem> {
    let prefix = role.prefix();
    let mut found: Vec<(usize, usize)> = headers
        .iter()
        .enumerate()
        .filter_map(|(col, name)| {
            let lower = name.to_ascii_lowercase();
            let k = lower.strip_prefix(prefix)?.parse::<usize>().ok()?;
            (k >= 1).then_some((k, col))
        })
        .collect();
    // `y５` (a full-width digit) reads as a channel to a person but not as a number.
    if let Some(name) = headers.iter().find(|name| {
        name.to_lowercase()
            .strip_prefix(prefix)
            .is_some_and(|rest| {
                !rest.is_empty()
                    && rest.chars().all(char::is_numeric)
                    && !rest.chars().all(|c| c.is_ascii_digit())
            })
    }) {
        return Err(CsvProblem::NumberNotAscii {
            name: name.to_string(),
        });
    }
    found.sort();
    if found.is_empty() {
        return Err(CsvProblem::NoNumberedColumns { role });
    }
    for (i, (k, _)) in found.iter().enumerate() {
        if *k != i + 1 {
            if i > 0 && found[i - 1].0 == *k {
                return Err(CsvProblem::NumberedColumnTwice { role, number: *k });
            }
            return Err(CsvProblem::NumberedColumnMissing {
                role,
                number: i + 1,
            });
        }
    }
    Ok(found.into_iter().map(|(_, c)| c).collect())
}
