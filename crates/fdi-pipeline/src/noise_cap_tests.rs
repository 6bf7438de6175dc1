//! The automatic (noise-margin) order rule with a cap: a 5-state system, two damped rotations
//! and a real pole, whose five Hankel directions all stand far above noise of 1e-9, so the
//! directions identified are exactly min(5, cap), and the order is that rounded down to even.

use faer::Mat;
use fdi_era::{HankelSize, MarkovParameters, hankel_strided};

/// Y0 = 0, Yk of the 5-state system plus `noise` times a fixed pseudo-random pattern.
fn markov(noise: f64, seed: u64) -> MarkovParameters {
    let mut blocks = vec![Mat::<f64>::zeros(1, 1)];
    let mut state = seed;
    for k in 1..30 {
        let j = (k - 1) as f64;
        let y = 0.95f64.powf(j) * (0.4 * j).cos()
            + 0.7 * 0.9f64.powf(j) * (1.1 * j).sin()
            + 0.8 * 0.6f64.powf(j);
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let e = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        blocks.push(Mat::from_fn(1, 1, |_, _| y + noise * e));
    }
    MarkovParameters::new(0.01, blocks).unwrap()
}

#[test]
fn the_cap_bounds_the_identified_directions_and_the_order_stays_even() {
    let reference = markov(0.0, 1);
    let tests: Vec<MarkovParameters> = (2..7).map(|s| markov(1e-9, s)).collect();
    let tests: Vec<&MarkovParameters> = tests.iter().collect();
    let size = HankelSize {
        alpha: 10,
        beta: 10,
        stride: 1,
    };
    let svd = hankel_strided(&reference, 10, 10, 1, 0).thin_svd().unwrap();
    // (cap, directions identified, order).
    for (cap, identified, order) in [
        (10, 5, 4),
        (5, 5, 4),
        (4, 4, 4),
        (3, 3, 2),
        (2, 2, 2),
        (1, 1, 2),
    ] {
        let got = super::identified_order(&tests, &reference, &svd, size, cap, 1.0);
        assert_eq!(got, identified, "cap {cap}");
        let got = super::noise_order(&tests, &reference, size, cap, 1.0).unwrap();
        assert_eq!(got, order, "cap {cap}");
    }
}
