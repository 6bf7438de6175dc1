//! Autocorrelations by the fast Fourier transform: the sample autocorrelation of a sequence at
//! lags 0..=L is the inverse transform of its zero-padded power spectrum, which costs
//! O(N log N) instead of the O(N L) of the direct sums (for the long Markov sequences and
//! records the sizing and the input spectra work on, a hundred times less).

use std::f64::consts::PI;

/// e^{-2 pi i k / n} for k < n / 2: the twiddle factors of every stage of a length-n
/// transform (stage `len` uses every (n / len)-th), each computed directly so that the
/// rounding error does not grow with the length.
fn twiddles(n: usize) -> Vec<(f64, f64)> {
    (0..n / 2)
        .map(|k| {
            let a = -2.0 * PI * k as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .collect()
}

/// In-place iterative radix-2 FFT of (re, im), whose length n is a power of two, with the
/// `twiddles(n)`; `inverse` uses e^{+i...} and does not scale.
fn fft(re: &mut [f64], im: &mut [f64], twiddles: &[(f64, f64)], inverse: bool) {
    let n = re.len();
    debug_assert!(n.is_power_of_two() && im.len() == n && twiddles.len() == n / 2);
    // Bit-reversal permutation.
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let sign = if inverse { -1.0 } else { 1.0 };
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let step = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..half {
                let (wr, wi) = twiddles[k * step];
                let wi = sign * wi;
                let (a, b) = (start + k, start + k + half);
                let tr = re[b] * wr - im[b] * wi;
                let ti = re[b] * wi + im[b] * wr;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len *= 2;
    }
}

/// The sums sum_k x(k) x(k + tau) for tau = 0..=lags of each sequence, added over the
/// sequences (none divided by anything). Zero padding to at least len + lags keeps the
/// circular correlation equal to the linear one at those lags.
pub(crate) fn summed_autocorrelation<'a>(
    sequences: impl Iterator<Item = &'a [f64]>,
    len: usize,
    lags: usize,
) -> Vec<f64> {
    let lags = lags.min(len.saturating_sub(1));
    let size = (len + lags).next_power_of_two().max(2);
    let mut power = vec![0.0; size];
    let (mut re, mut im) = (vec![0.0; size], vec![0.0; size]);
    let w = twiddles(size);
    for x in sequences {
        re.fill(0.0);
        im.fill(0.0);
        re[..x.len()].copy_from_slice(x);
        fft(&mut re, &mut im, &w, false);
        for (p, (a, b)) in power.iter_mut().zip(re.iter().zip(&im)) {
            *p += a * a + b * b;
        }
    }
    re.copy_from_slice(&power);
    im.fill(0.0);
    fft(&mut re, &mut im, &w, true);
    re[..=lags].iter().map(|v| v / size as f64).collect()
}

/// sum_tau c[tau] cos(pi i tau / points) for i = 0..=points (`points` a power of two, at
/// most 2 points coefficients): a lag-window spectrum estimate on the uniform grid from 0 to
/// the Nyquist frequency, as the real part of one transform.
pub(crate) fn cosine_sums(c: &[f64], points: usize) -> Vec<f64> {
    let size = (2 * points).next_power_of_two().max(2);
    let mut re = vec![0.0; size];
    let mut im = vec![0.0; size];
    let used = c.len().min(size);
    re[..used].copy_from_slice(&c[..used]);
    fft(&mut re, &mut im, &twiddles(size), false);
    re.truncate(points + 1);
    re
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direct(x: &[f64], lags: usize) -> Vec<f64> {
        (0..=lags)
            .map(|t| (0..x.len() - t).map(|k| x[k] * x[k + t]).sum())
            .collect()
    }

    #[test]
    fn the_transform_gives_the_direct_sums() {
        // Lengths that are and are not powers of two, lags up to the length.
        // (60, 4) pads to exactly len + lags = 64, the least size that keeps the circular
        // sums linear; (50, 0) has no lag to pad for.
        for (len, lags) in [
            (1, 0),
            (2, 1),
            (7, 6),
            (50, 0),
            (60, 4),
            (64, 10),
            (100, 99),
            (1000, 300),
        ] {
            let x: Vec<f64> = (0..len)
                .map(|k| ((k * 37 % 101) as f64 / 50.0 - 1.0) + (0.3 * k as f64).sin())
                .collect();
            let y: Vec<f64> = x.iter().map(|v| 2.0 * v - 0.5).collect();
            let want: Vec<f64> = direct(&x, lags)
                .iter()
                .zip(direct(&y, lags))
                .map(|(a, b)| a + b)
                .collect();
            let got = summed_autocorrelation([&x[..], &y[..]].into_iter(), len, lags);
            assert_eq!(got.len(), lags + 1);
            let scale = want[0].abs().max(1.0);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-12 * scale, "{len} {lags}: {g} vs {w}");
            }
        }
    }

    #[test]
    fn cosine_sums_are_the_direct_sums() {
        // Up to 2 points coefficients are used, down to the one-point grid {0, Nyquist}.
        for (count, points) in [(300, 256), (2, 1), (4, 2), (7, 4)] {
            let c: Vec<f64> = (0..count)
                .map(|k| 1.0 / (1.0 + k as f64) - 0.002 * k as f64)
                .collect();
            let got = cosine_sums(&c, points);
            assert_eq!(got.len(), points + 1);
            for (i, g) in got.iter().enumerate() {
                let want: f64 = c
                    .iter()
                    .take(2 * points)
                    .enumerate()
                    .map(|(t, v)| v * (PI * (i * t) as f64 / points as f64).cos())
                    .sum();
                assert!((g - want).abs() < 1e-12, "{points} {i}: {g} vs {want}");
            }
        }
    }

    #[test]
    fn a_forward_and_inverse_transform_is_the_identity_times_n() {
        let n = 16;
        let mut re: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let mut im: Vec<f64> = (0..n).map(|k| (k * k % 7) as f64).collect();
        let (re0, im0) = (re.clone(), im.clone());
        // The transform of a unit impulse at 1 is e^{-2 pi i f / n}.
        let mut ir = vec![0.0; n];
        let mut ii = vec![0.0; n];
        ir[1] = 1.0;
        let w = twiddles(n);
        fft(&mut ir, &mut ii, &w, false);
        for f in 0..n {
            let a = -2.0 * PI * f as f64 / n as f64;
            assert!((ir[f] - a.cos()).abs() < 1e-15 && (ii[f] - a.sin()).abs() < 1e-15);
        }
        fft(&mut re, &mut im, &w, false);
        fft(&mut re, &mut im, &w, true);
        for k in 0..n {
            assert!((re[k] / n as f64 - re0[k]).abs() < 1e-13);
            assert!((im[k] / n as f64 - im0[k]).abs() < 1e-13);
        }
    }
}
