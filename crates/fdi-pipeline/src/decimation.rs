//! Decimation to the excited band.
//!
//! A test sampled fifty times faster than its highest mode spends most of its bandwidth on
//! noise: the OKID regression then needs tens of lags to span the dynamics, consecutive samples
//! are nearly collinear, and the slowest mode's discrete poles crowd towards 1. As modal
//! testing practice does, the records are then low-pass filtered and decimated: when the
//! inputs put 95 % of their power below f_top (`crate::sizes::BAND_POWER`), every D-th sample is kept with
//! D = floor(f_s / (5 f_top)), after an 8th-order Butterworth low-pass at 1.25 f_top applied to
//! inputs and outputs alike (the same linear filter on both leaves the input-output relation
//! unchanged, and the new Nyquist frequency, 2.5 f_top, lies twice the cutoff away: 48 dB down).
//! White or impulsive inputs fill the band and give D = 1.

use faer::Mat;
use fdi_data::TestRecord;
use fdi_structure::Butterworth;

/// The new Nyquist frequency lies this many times the excited band's top above zero.
const NYQUIST_OVER_BAND: f64 = 2.5;
/// The anti-alias cutoff, over the excited band's top.
const CUTOFF_OVER_BAND: f64 = 1.25;
/// Order of the anti-alias filter.
const FILTER_ORDER: usize = 8;

/// The decimation factor for records at sample interval `dt` whose excited band ends at
/// `band_top_hz`.
pub fn decimation(dt: f64, band_top_hz: f64) -> usize {
    let fs = 1.0 / dt;
    let d = (fs / (2.0 * NYQUIST_OVER_BAND * band_top_hz)).floor();
    if d.is_finite() && d >= 1.0 {
        d as usize
    } else {
        1
    }
}

/// `test` filtered and decimated by `factor` (unchanged for 1).
pub(crate) fn decimate(test: &TestRecord, factor: usize) -> TestRecord {
    if factor <= 1 {
        return test.clone();
    }
    let dt = test.dt;
    let new_nyquist = 0.5 / (dt * factor as f64);
    let filter = Butterworth::low_pass(
        new_nyquist * CUTOFF_OVER_BAND / NYQUIST_OVER_BAND,
        FILTER_ORDER,
        dt,
    );
    let n = test.inputs.nrows() / factor;
    let channel = |m: &Mat<f64>| -> Mat<f64> {
        let mut out = Mat::<f64>::zeros(n, m.ncols());
        for j in 0..m.ncols() {
            let column: Vec<f64> = m.col(j).iter().copied().collect();
            let filtered = filter.apply(&column);
            for k in 0..n {
                out[(k, j)] = filtered[k * factor];
            }
        }
        out
    };
    TestRecord {
        index: test.index,
        dt: dt * factor as f64,
        inputs: channel(&test.inputs),
        outputs: channel(&test.outputs),
    }
}
