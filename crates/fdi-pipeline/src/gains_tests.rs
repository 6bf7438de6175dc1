//! Unit tests of the gain fit.
use super::*;

fn markov(m: usize, r: usize, len: usize, scale: impl Fn(usize, usize) -> f64) -> MarkovParameters {
    let blocks = (0..len)
        .map(|k| {
            Mat::from_fn(m, r, |i, j| {
                scale(i, j) * (0.9f64.powi(k as i32) * ((k * (i + 2 * j + 1)) as f64 * 0.3).sin())
            })
        })
        .collect();
    MarkovParameters::new(0.01, blocks).unwrap()
}

fn white(r: usize) -> Band {
    Band {
        dt: 0.01,
        weights: vec![vec![1.0; FREQUENCIES]; r],
    }
}

#[test]
fn a_row_or_column_gain_is_recovered_exactly_with_no_misfit() {
    let band = white(3);
    let x = band.transform(&markov(5, 3, 40, |_, _| 1.0));
    // Sensor 2 at 0.3, actuator 3 at 2: Y = diag(g) X diag(h).
    let y = band.transform(&markov(5, 3, 40, |i, j| {
        (if i == 1 { 0.3 } else { 1.0 }) * if j == 2 { 2.0 } else { 1.0 }
    }));
    let f = fit(&products(&y, &x));
    let want_g = [1.0, 0.3, 1.0, 1.0, 1.0];
    let want_h = [1.0, 1.0, 2.0];
    for (a, b) in f
        .outputs
        .iter()
        .zip(want_g)
        .chain(f.inputs.iter().zip(want_h))
    {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    assert!(f.misfit < 1e-14, "{}", f.misfit);
    // A change that is no gain pattern leaves a misfit: one entry's response gone while its
    // row and column stay.
    let z = band.transform(&markov(
        5,
        3,
        40,
        |i, j| if (i, j) == (0, 0) { 0.0 } else { 1.0 },
    ));
    assert!(fit(&products(&z, &x)).misfit > 1e-3);
}

#[test]
fn white_weights_give_the_time_domain_energy() {
    // Parseval on the midpoint grid: sum_f cos(pi (f + 1/2) d / F) over the F frequencies
    // is F for d = 0 and 0 for every other lag difference |d| < 2F, so with unit weights
    // the band's energy is exactly F times the sequence's for fewer than 2F lags.
    let band = white(1);
    let y = markov(1, 1, 200, |_, _| 1.0);
    let time: f64 = (1..200).map(|k| y.get(k)[(0, 0)].powi(2)).sum();
    let ratio = band.transform(&y).energy() / (FREQUENCIES as f64 * time);
    assert!((ratio - 1.0).abs() < 1e-12, "{ratio}");
}
