//! Input spectra: how much each input drives each frequency.
//!
//! A structure can only be identified where it was excited. The Parzen lag-window estimate of
//! every input's power spectral density, from its autocorrelation, says where that is: the band of
//! the excitation sets the spacing of the Hankel matrix's blocks, and the pipeline compares the
//! input power at each mode's frequency between the healthy and the current tests.

use faer::{Mat, MatRef};

/// Autocorrelation r(0..=lags) of each input over the record, per sample (lags x inputs).
pub fn input_autocorrelation(inputs: MatRef<'_, f64>, lags: usize) -> Mat<f64> {
    let (n, r) = (inputs.nrows(), inputs.ncols());
    let mut out = Mat::zeros(lags + 1, r);
    let computed = lags.min(n.saturating_sub(1));
    // Direct sums cost n per lag (in vector lanes), the transform about 20 log2(2n) per sample
    // whatever the lags (measured crossover).
    let by_transform = computed as f64 > 20.0 * ((2 * n).max(2) as f64).log2();
    for j in 0..r {
        let x: Vec<f64> = inputs.col(j).iter().copied().collect();
        if by_transform {
            let sums = crate::fft::summed_autocorrelation(std::iter::once(&x[..]), n, computed);
            for (tau, s) in sums.iter().enumerate() {
                out[(tau, j)] = s / n as f64;
            }
        } else {
            for tau in 0..=computed {
                out[(tau, j)] = dot(&x[..n - tau], &x[tau..]) / n as f64;
            }
        }
    }
    out
}

/// The dot product of two equally long slices, in eight interleaved partial sums (which the
/// compiler can keep in vector registers; one running sum is a chain of dependent additions).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            lanes[k] += x[k] * y[k];
        }
    }
    lanes.iter().sum::<f64>() + tail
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
    // cos(w tau) by rotation, (c + i s) e^{i w} per lag: one cosine per frequency instead of
    // one per lag, with a rounding error that grows only like tau x 1e-16.
    let (cw, sw) = (w.cos(), w.sin());
    let (mut c, mut s) = (1.0, 0.0);
    let terms: Vec<f64> = (1..=lags)
        .map(|tau| {
            (c, s) = (c * cw - s * sw, s * cw + c * sw);
            2.0 * parzen(tau, lags) * c
        })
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

/// [`input_psd`] of a one-column autocorrelation at the `points + 1` frequencies
/// i / points x Nyquist (`points` a power of two), all from one transform.
pub(crate) fn psd_grid(autocorrelation: &Mat<f64>, points: usize) -> Vec<f64> {
    let lags = autocorrelation.nrows() - 1;
    let weighted: Vec<f64> = (0..=lags)
        .map(|tau| {
            let w = if tau == 0 {
                1.0
            } else {
                2.0 * parzen(tau, lags)
            };
            w * autocorrelation[(tau, 0)]
        })
        .collect();
    crate::fft::cosine_sums(&weighted, points)
        .into_iter()
        .map(|s| s.max(0.0))
        .collect()
}

/// The frequency below which `fraction` of the inputs' total power lies (Hz), from their
/// autocorrelation (lags + 1 x inputs) at sample interval `dt`: the top of the excited band.
/// White inputs give nearly the Nyquist frequency, a sweep its upper end.
pub fn band_top(autocorrelation: &Mat<f64>, dt: f64, fraction: f64) -> f64 {
    let nyquist = 0.5 / dt;
    let points = 512;
    let total = Mat::from_fn(autocorrelation.nrows(), 1, |k, _| {
        autocorrelation.row(k).sum()
    });
    let density = psd_grid(&total, points);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_spectrum_is_the_pointwise_one() {
        // An autocorrelation with a resonance-like oscillation and decay.
        let lags = 200;
        let r = Mat::from_fn(lags + 1, 1, |k, _| {
            0.97f64.powi(k as i32) * (0.4 * k as f64).cos()
        });
        let dt = 0.01;
        let points = 256;
        let grid = psd_grid(&r, points);
        for (i, g) in grid.iter().enumerate() {
            let f = 0.5 / dt * i as f64 / points as f64;
            let want = input_psd(&r, dt, f)[0];
            assert!(
                (g - want).abs() < 1e-11 * want.abs().max(1.0),
                "{i}: {g} vs {want}"
            );
        }
    }

    #[test]
    fn both_ways_of_summing_an_autocorrelation_agree() {
        // 3000 samples at 400 lags go by the transform, at 20 lags by direct sums.
        let n = 3000;
        let x = Mat::from_fn(n, 2, |k, j| ((k * (7 + j) % 23) as f64 - 11.0) / 11.0);
        let long = input_autocorrelation(x.as_ref(), 400);
        let short = input_autocorrelation(x.as_ref(), 20);
        for j in 0..2 {
            for tau in [0, 1, 5, 20] {
                let direct: f64 = (0..n - tau)
                    .map(|k| x[(k, j)] * x[(k + tau, j)])
                    .sum::<f64>()
                    / n as f64;
                assert!((long[(tau, j)] - direct).abs() < 1e-13);
                assert!((short[(tau, j)] - direct).abs() < 1e-13);
            }
            let direct: f64 = (0..n - 400)
                .map(|k| x[(k, j)] * x[(k + 400, j)])
                .sum::<f64>()
                / n as f64;
            assert!((long[(400, j)] - direct).abs() < 1e-13);
        }
    }
}
