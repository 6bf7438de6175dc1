//! The time column: how finely its stamps were printed, and the uniform step they must show.

use crate::error::CsvProblem;

/// Relative tolerance on the spacing of the time column: every step within 0.1 % of the
/// median step.
pub const TIME_TOLERANCE: f64 = 1e-3;

/// The decimal places a number was printed with (`0.000333` and `3.33e-4` both 6; `12` 0; a
/// decimal comma counts as a point).
pub(super) fn printed_decimals(text: &[u8]) -> i32 {
    let (mantissa, exponent) = match text.iter().position(|b| matches!(b, b'e' | b'E')) {
        Some(e) => (
            &text[..e],
            std::str::from_utf8(&text[e + 1..])
                .ok()
                .and_then(|x| x.parse::<i32>().ok())
                .unwrap_or(0),
        ),
        None => (text, 0),
    };
    let places = mantissa
        .iter()
        .position(|&b| b == b'.' || b == b',')
        .map_or(0, |dot| {
            mantissa[dot + 1..]
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count()
        });
    (places as i32 - exponent).clamp(0, 400)
}

/// Time stamps rounded to a quantum coarser than this fraction of the step are not trusted to
/// show a uniform step within their rounding.
const COARSEST_QUANTUM: f64 = 0.01;

/// The step deviation a time column may show: [`TIME_TOLERANCE`] of the median step, or, for
/// stamps printed to a quantum q (one unit in their last place, at most 1 % of the step), q
/// itself: two stamps each rounded by up to q/2 differ from the true step by up to q. A 3 kHz
/// record printed to microseconds steps 333 and 334 us.
fn allowed_deviation(median: f64, decimals: i32) -> f64 {
    let quantum = 10f64.powi(-decimals);
    let relative = TIME_TOLERANCE * median;
    if quantum <= COARSEST_QUANTUM * median {
        relative.max(quantum * (1.0 + 1e-9))
    } else {
        relative
    }
}

/// The step of time stamps printed with `decimals` places (0 when unknown), which must be
/// uniform: the sample whose step is off the median by more than [`allowed_deviation`] is
/// returned (0-based) with the problem. At least two stamps.
pub(crate) fn uniform_step(time: &[f64], decimals: i32) -> Result<f64, (usize, CsvProblem)> {
    let n = time.len();
    if n < 2 {
        return Err((0, CsvProblem::TooFewRows { rows: n }));
    }
    if let Some(k) = (1..n).find(|&k| time[k] <= time[k - 1]) {
        return Err((
            k,
            CsvProblem::TimeNotIncreasing {
                time: time[k],
                previous: time[k - 1],
            },
        ));
    }
    // The median step is the reference, so one gap or doubled sample is reported where it
    // is rather than shifting the mean and condemning every row. Up to 65,536 evenly spread
    // steps give the median without another column's worth of memory on long files.
    let stride = (n - 1).div_ceil(1 << 16);
    let mut steps: Vec<f64> = (1..n)
        .step_by(stride)
        .map(|k| time[k] - time[k - 1])
        .collect();
    let middle = steps.len() / 2;
    let median = *steps.select_nth_unstable_by(middle, f64::total_cmp).1;
    // Plus the rounding of the subtraction itself, which grows with the time stamps.
    let allowed = allowed_deviation(median, decimals)
        + 4.0 * f64::EPSILON * time[n - 1].abs().max(time[0].abs());
    for k in 1..n {
        let step = time[k] - time[k - 1];
        if (step - median).abs() > allowed {
            return Err((k, CsvProblem::NotUniform { step, median }));
        }
    }
    Ok((time[n - 1] - time[0]) / (n - 1) as f64)
}

/// Whether a file's sample interval and one given (s) are the same, to [`TIME_TOLERANCE`]:
/// the tolerance a time column's steps are held to.
pub(crate) fn same_step(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs())
}
