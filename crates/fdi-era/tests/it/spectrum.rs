//! The input spectra by closed form: the Parzen window's values, the estimate of a short
//! autocorrelation, and the top of the band of a white and of a one-lag input.

use faer::Mat;
use fdi_era::{band_top, input_autocorrelation, input_psd, parzen};

#[test]
fn the_parzen_window_has_its_closed_form_values() {
    // With 3 lags, u = tau / 4: 1 - 6u^2 + 6u^3 up to u = 1/2 (where both pieces give 1/4),
    // 2 (1 - u)^3 beyond.
    let want = [1.0, 0.71875, 0.25, 0.03125];
    for (tau, w) in want.iter().enumerate() {
        assert_eq!(parzen(tau, 3), *w, "lag {tau}");
    }
    // u = 0.6 with 4 lags: 2 * 0.4^3.
    assert!((parzen(3, 4) - 0.128).abs() < 1e-15);
}

#[test]
fn a_one_lag_autocorrelation_has_a_raised_cosine_spectrum() {
    // r = [1, a, 0, 0] over 3 lags: S(f) = 1 + 2 * 0.71875 * a * cos(2 pi f dt), clipped at 0.
    let dt = 0.01;
    for a in [0.3, -0.2] {
        let r = Mat::from_fn(4, 2, |k, j| match k {
            0 => 1.0 + j as f64,
            1 => a,
            _ => 0.0,
        });
        for f in [0.0, 7.0, 25.0, 50.0] {
            let psd = input_psd(&r, dt, f);
            let c = 2.0 * 0.71875 * a * (2.0 * std::f64::consts::PI * f * dt).cos();
            assert!((psd[0] - (1.0 + c)).abs() < 1e-14, "a {a}, {f} Hz");
            assert!((psd[1] - (2.0 + c)).abs() < 1e-14, "a {a}, {f} Hz");
        }
    }
    // Where the window's sum is negative (1 - 2 * 0.71875 * 0.9 at Nyquist), the estimate is 0.
    let r = Mat::from_fn(4, 1, |k, _| [1.0, 0.9, 0.0, 0.0][k]);
    assert_eq!(input_psd(&r, dt, 50.0), vec![0.0]);
}

#[test]
fn the_band_top_of_a_flat_spectrum_is_its_share_of_nyquist() {
    // A white autocorrelation (r(0) only) has a flat density on the 512-point grid: a
    // fraction f of the power lies below ceil(512 f) / 512 of the Nyquist frequency.
    let dt = 0.005;
    let white = Mat::from_fn(21, 2, |k, j| if k == 0 { 1.0 + j as f64 } else { 0.0 });
    for (fraction, points) in [(0.5, 256.0), (0.9, 461.0), (1.0, 512.0)] {
        let top = band_top(&white, dt, fraction);
        // Exact measured: the grid sums whole intervals of equal weight.
        assert!(
            (top - 100.0 * points / 512.0).abs() < 1e-12,
            "{fraction}: {top}"
        );
    }
    // A positive one-lag correlation a puts more power low: with b = 2 parzen(1, 20) a, the
    // density is 1 + b cos(pi x) at x = f / Nyquist, and half the power lies below the x
    // where x + b sin(pi x) / pi = 1/2 (bisection).
    let b = 2.0 * parzen(1, 20) * 0.45;
    let r = Mat::from_fn(21, 1, |k, _| match k {
        0 => 1.0,
        1 => 0.45,
        _ => 0.0,
    });
    let (mut lo, mut hi) = (0.0_f64, 0.5_f64);
    for _ in 0..60 {
        let x = 0.5 * (lo + hi);
        if x + b * (std::f64::consts::PI * x).sin() / std::f64::consts::PI < 0.5 {
            lo = x;
        } else {
            hi = x;
        }
    }
    let top = band_top(&r, dt, 0.5);
    // The grid's resolution is 100 / 512 Hz.
    assert!(
        (top - 100.0 * hi).abs() < 100.0 / 512.0 + 1e-9,
        "{top} vs {}",
        100.0 * hi
    );
    // Nothing at all: the band reaches Nyquist.
    assert_eq!(band_top(&Mat::zeros(21, 1), dt, 0.5), 100.0);
}

#[test]
fn the_autocorrelation_of_a_short_record_stops_at_its_length() {
    // 4 samples asked for 6 lags: lags 0..3 are the sums over the overlap, divided by 4;
    // lags beyond the record are 0.
    let x = Mat::from_fn(4, 1, |k, _| [1.0, 2.0, -1.0, 3.0][k]);
    let r = input_autocorrelation(x.as_ref(), 6);
    let want = [15.0 / 4.0, -3.0 / 4.0, 5.0 / 4.0, 3.0 / 4.0, 0.0, 0.0, 0.0];
    assert_eq!(r.nrows(), 7);
    for (tau, w) in want.iter().enumerate() {
        assert!(
            (r[(tau, 0)] - w).abs() < 1e-15,
            "lag {tau}: {}",
            r[(tau, 0)]
        );
    }
}
