//! Input spectra: how much each input drives each frequency.
//!
//! A structure can only be identified where it was excited. The Bartlett estimate of every
//! input's power spectral density, from its autocorrelation, says where that is: the band of
//! the excitation sets the spacing of the Hankel matrix's blocks, and the pipeline compares the
//! input power at each mode's frequency between the healthy and the current tests.

use faer::{Mat, MatRef};

/// Autocorrelation r(0..=lags) of each input over the record, per sample (lags x inputs).
pub fn input_autocorrelation(inputs: MatRef<'_, f64>, lags: usize) -> Mat<f64> {
    let (n, r) = (inputs.nrows(), inputs.ncols());
    let mut out = Mat::zeros(lags + 1, r);
    for j in 0..r {
        let x: Vec<f64> = inputs.col(j).iter().copied().collect();
        for tau in 0..=lags.min(n.saturating_sub(1)) {
            let s: f64 = x[..n - tau].iter().zip(&x[tau..]).map(|(a, b)| a * b).sum();
            out[(tau, j)] = s / n as f64;
        }
    }
    out
}

/// The Parzen lag window at lag `tau` of `lags`: its spectral window is non-negative, so the
/// estimate is, and its sidelobes lie 53 dB down (the triangular window's only 26 dB, which
/// next to a lightly damped resonance reads as peaks of their own).
pub fn parzen(tau: usize, lags: usize) -> f64 {
    let u = tau as f64 / (lags + 1) as f64;
    if u <= 0.5 {
        1.0 - 6.0 * u * u + 6.0 * u * u * u
    } else {
        2.0 * (1.0 - u).powi(3)
    }
}

/// The Parzen-window estimate of each input's power spectral density at `f_hz` (per sample,
/// so that unit-variance white noise gives 1), from an autocorrelation of
/// `input_autocorrelation`; non-negative.
pub fn input_psd(autocorrelation: &Mat<f64>, dt: f64, f_hz: f64) -> Vec<f64> {
    let lags = autocorrelation.nrows() - 1;
    let w = 2.0 * std::f64::consts::PI * f_hz * dt;
    let terms: Vec<f64> = (1..=lags)
        .map(|tau| 2.0 * parzen(tau, lags) * (w * tau as f64).cos())
        .collect();
    (0..autocorrelation.ncols())
        .map(|j| {
            let s: f64 = autocorrelation[(0, j)]
                + terms
                    .iter()
                    .enumerate()
                    .map(|(i, t)| t * autocorrelation[(i + 1, j)])
                    .sum::<f64>();
            s.max(0.0)
        })
        .collect()
}

/// The frequency below which `fraction` of the inputs' total power lies (Hz), from their
/// autocorrelation (lags + 1 x inputs) at sample interval `dt`: the top of the excited band.
/// White inputs give nearly the Nyquist frequency, a sweep its upper end.
pub fn band_top(autocorrelation: &Mat<f64>, dt: f64, fraction: f64) -> f64 {
    let nyquist = 0.5 / dt;
    let points = 512;
    let density: Vec<f64> = (0..=points)
        .map(|k| {
            let f = nyquist * k as f64 / points as f64;
            input_psd(autocorrelation, dt, f).iter().sum::<f64>()
        })
        .collect();
    let total: f64 = density.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
    if total.is_nan() || total <= 0.0 {
        return nyquist;
    }
    let mut cumulative = 0.0;
    for (k, w) in density.windows(2).enumerate() {
        cumulative += 0.5 * (w[0] + w[1]);
        if cumulative >= fraction * total {
            return nyquist * (k + 1) as f64 / points as f64;
        }
    }
    nyquist
}
