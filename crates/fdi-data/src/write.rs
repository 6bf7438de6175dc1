//! Writing test records as CSV, in the layout [`read_file`](crate::read_file) reads.

use std::fmt::Write;

use crate::TestRecord;

/// The CSV text of a record: a header `time,u1..ur,y1..ym`, then one row per sample, the time
/// `k dt` and the values in shortest round-trip form (they read back bit for bit) or with
/// `digits` significant digits.
pub fn to_csv(record: &TestRecord, digits: Option<usize>) -> String {
    let value = |text: &mut String, v: f64| {
        let _ = match digits {
            Some(d) => write!(text, ",{:.*e}", d.max(1) - 1, v),
            None => write!(text, ",{v:e}"),
        };
    };
    let (n, r, m) = (
        record.inputs.nrows(),
        record.inputs.ncols(),
        record.outputs.ncols(),
    );
    let mut text = String::with_capacity(n * (r + m + 1) * 24);
    text.push_str("time");
    for j in 1..=r {
        let _ = write!(text, ",u{j}");
    }
    for i in 1..=m {
        let _ = write!(text, ",y{i}");
    }
    text.push('\n');
    for k in 0..n {
        let _ = write!(text, "{}", k as f64 * record.dt);
        for j in 0..r {
            value(&mut text, record.inputs[(k, j)]);
        }
        for i in 0..m {
            value(&mut text, record.outputs[(k, i)]);
        }
        text.push('\n');
    }
    text
}
