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

#[test]
fn each_inputs_weights_are_its_spectral_density_over_its_mean_and_a_silent_input_weighs_nothing() {
    // Lag-1 correlation half the variance: the Parzen weight at tau = 1 of 1 lag is 1/4, so
    // the density is R0 (1 + cos(w) / 4), and cos(pi (k + 1/2) / F) sums to 0 over the
    // midpoint grid: the mean is R0 and each weight 1 + cos(w) / 4. Input 2 is white with
    // variance 2.5 (weights 1); input 3 is silent. Measured to 2.2e-16.
    let autocorrelation = faer::mat![[1.0, 2.5, 0.0, 3.0], [0.5, 0.0, 0.0, 1.5]];
    let band = Band::from_autocorrelation(&autocorrelation, 0.01);
    assert_eq!(band.dt, 0.01);
    assert_eq!(band.weights.len(), 4);
    for k in 0..FREQUENCIES {
        let w = std::f64::consts::PI * (k as f64 + 0.5) / FREQUENCIES as f64;
        let coloured = 1.0 + 0.25 * w.cos();
        for (j, want) in [(0, coloured), (1, 1.0), (2, 0.0), (3, coloured)] {
            let got = band.weights[j][k];
            assert!(
                (got - want).abs() < 1e-14,
                "input {j}, frequency {k}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn sequences_of_different_lengths_are_each_transformed_at_their_own_lags() {
    // re = sqrt(w) sum_k Y_k cos(2 pi f k dt), im = -sqrt(w) sum_k Y_k sin(2 pi f k dt),
    // k = 1..len - 1, summed here directly for each sequence (measured to 7.1e-15).
    let band = Band {
        dt: 0.01,
        weights: vec![vec![4.0; FREQUENCIES], vec![0.25; FREQUENCIES]],
    };
    let short = markov(3, 2, 20, |_, _| 1.0);
    let long = markov(3, 2, 33, |i, j| 1.0 + (i + j) as f64);
    let got = band.transform_all(&[&short, &long, &short]);
    for (y, spectrum) in [&short, &long, &short].into_iter().zip(&got) {
        for f in 0..FREQUENCIES {
            for c in 0..6 {
                let (i, j) = (c / 2, c % 2);
                let scale = [2.0, 0.5][j];
                let phase =
                    |k: usize| 2.0 * std::f64::consts::PI * frequency(f, 0.01) * k as f64 * 0.01;
                let re: f64 = (1..y.len())
                    .map(|k| y.get(k)[(i, j)] * phase(k).cos())
                    .sum();
                let im: f64 = (1..y.len())
                    .map(|k| -y.get(k)[(i, j)] * phase(k).sin())
                    .sum();
                assert!(
                    (spectrum.re[(f, c)] - scale * re).abs() < 1e-13,
                    "{} {f} {c}",
                    y.len()
                );
                assert!(
                    (spectrum.im[(f, c)] - scale * im).abs() < 1e-13,
                    "{} {f} {c}",
                    y.len()
                );
            }
        }
    }
}

#[test]
fn set_mean_variance_is_the_two_sample_variance_without_a_varying_condition() {
    // Equal within-set variances: v/N_h + v/N_c, nothing between.
    assert!((set_mean_variance(2.0, 20.0, Some(2.0), 5.0) - (0.1 + 0.4)).abs() < 1e-15);
    // A single current test takes the healthy variance as its own.
    assert!((set_mean_variance(2.0, 20.0, None, 1.0) - (0.1 + 2.0)).abs() < 1e-15);
    // A noisier current set adds nothing between: the positive part of 2 - 3 is 0.
    assert!((set_mean_variance(2.0, 20.0, Some(3.0), 5.0) - (0.1 + 0.6)).abs() < 1e-15);
    // A quieter one carries the rest of the healthy variance: 0.1 + 0.5 / 5 + 1.5.
    assert!((set_mean_variance(2.0, 20.0, Some(0.5), 5.0) - 1.7).abs() < 1e-15);
}

#[test]
fn set_mean_variance_matches_a_one_way_random_effects_population() {
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    // Healthy tests each from their own session (between sd 2, within sd 1, so v_h = 5); the
    // current set of 5 tests from one new session. The variance of the difference of the
    // means is 5/40 + 2^2 + 1/5 = 4.325, and set_mean_variance estimates it from v_h and the
    // current set's own variance: their ratio averages 1 (within 3 % for 4000 trials).
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (between, within) = (
        Normal::new(0.0, 2.0).unwrap(),
        Normal::new(0.0, 1.0).unwrap(),
    );
    let (nh, nc, trials) = (40usize, 5usize, 4000usize);
    let (mut squares, mut predicted) = (0.0, 0.0);
    for _ in 0..trials {
        let healthy: Vec<f64> = (0..nh)
            .map(|_| between.sample(&mut rng) + within.sample(&mut rng))
            .collect();
        let session = between.sample(&mut rng);
        let current: Vec<f64> = (0..nc).map(|_| session + within.sample(&mut rng)).collect();
        let (hm, hs) = mean_sd(healthy.iter().copied());
        let (cm, cs) = mean_sd(current.iter().copied());
        squares += (cm - hm).powi(2);
        predicted += set_mean_variance(hs * hs, nh as f64, Some(cs * cs), nc as f64);
    }
    let truth = 5.0 / 40.0 + 4.0 + 1.0 / 5.0;
    let (observed, estimate) = (squares / trials as f64, predicted / trials as f64);
    assert!(
        (observed / truth - 1.0).abs() < 0.06,
        "observed {observed} vs {truth}"
    );
    assert!(
        (estimate / truth - 1.0).abs() < 0.03,
        "estimate {estimate} vs {truth}"
    );
    // The two-sample variance alone, v_h/N_h + v_c/N_c, would be about 0.33: 13 times short.
}

#[test]
fn the_scatter_is_the_spread_about_the_mean_over_the_degrees_of_freedom_and_its_energy() {
    // One channel at one frequency: responses 1 + 2i, 3 - i and 2 + 2i, mean 2 + i (energy
    // 5), squared distances 2, 5 and 1: scatter 8 / (2 x 5).
    let point = |re: f64, im: f64| Spectrum {
        re: Mat::from_fn(1, 1, |_, _| re),
        im: Mat::from_fn(1, 1, |_, _| im),
        m: 1,
        r: 1,
    };
    let tests = [point(1.0, 2.0), point(3.0, -1.0), point(2.0, 2.0)];
    let mean = mean_spectrum(&tests).unwrap();
    assert_eq!((mean.re[(0, 0)], mean.im[(0, 0)]), (2.0, 1.0));
    assert_eq!(scatter(&tests, &mean), 0.8);
    // No healthy response: no scatter to speak of.
    assert_eq!(scatter(&tests, &point(0.0, 0.0)), 0.0);
}

#[test]
fn with_one_input_each_output_gain_is_its_own_least_squares_fit() {
    // One input: the gain pattern g h is one free scale per output, s_i = Re(Y conj X) / |X|^2
    // summed over the band, and the misfit is what those fits leave, sum_i (|Y_i|^2 - s_i
    // Re(Y_i conj X_i)) over sum_i |X_i|^2: both from the spectra summed here by hand.
    let band = white(1);
    let x = band.transform(&markov(3, 1, 40, |_, _| 1.0));
    // Each output a scaled reference plus a decay of another shape: no gain pattern.
    let shifted = MarkovParameters::new(
        0.01,
        (0..40)
            .map(|k| {
                Mat::from_fn(3, 1, |i, _| {
                    let lag = |k: usize| if k == 0 { 0.0 } else { 0.5f64.powi(k as i32) };
                    [0.7, 1.3, 2.0][i] * markov(3, 1, 40, |_, _| 1.0).get(k)[(i, 0)]
                        + 0.2 * lag(k) * (i + 1) as f64
                })
            })
            .collect(),
    )
    .unwrap();
    let y = band.transform(&shifted);
    let sums = |a: &Spectrum, b: &Spectrum, c: usize| -> f64 {
        (0..FREQUENCIES)
            .map(|f| a.re[(f, c)] * b.re[(f, c)] + a.im[(f, c)] * b.im[(f, c)])
            .sum()
    };
    let fitted = fit(&products(&y, &x));
    let (mut residual, mut energy) = (0.0, 0.0);
    for i in 0..3 {
        let (yx, xx, yy) = (sums(&y, &x, i), sums(&x, &x, i), sums(&y, &y, i));
        let s = yx / xx;
        let got = fitted.outputs[i] * fitted.inputs[0];
        // Measured 1.5e-16 relative; the misfit, a difference of sums, 1.5e-14.
        assert!(
            (got - s).abs() < 1e-14 * s.abs(),
            "output {i}: {got} vs {s}"
        );
        residual += yy - s * yx;
        energy += xx;
    }
    // The common factor is fixed on the larger group, the outputs: their median gain is 1.
    assert!(
        (median(&fitted.outputs) - 1.0).abs() < 1e-15,
        "{:?}",
        fitted.outputs
    );
    let want = residual / energy;
    assert!(want > 1e-3, "the case must leave a misfit: {want}");
    assert!(
        (fitted.misfit - want).abs() < 1e-12 * want,
        "{} vs {want}",
        fitted.misfit
    );
}

#[test]
fn the_median_of_odd_and_even_counts_and_of_none() {
    assert_eq!(median(&[5.0, 1.0, 3.0]), 3.0);
    assert_eq!(median(&[4.0, 1.0, 3.0, 10.0]), 3.5);
    assert_eq!(median(&[2.0]), 2.0);
    assert_eq!(median(&[]), 1.0);
}

#[test]
fn the_common_factor_sits_on_the_larger_group_and_dead_channels_keep_a_gain_of_zero() {
    // One output, three inputs: inputs 2 and 3 at 3 and 4 times the reference, so the input
    // gains are (1, 3, 4) up to the common factor, fixed by the inputs' median: 1/3 of them.
    let band = white(3);
    let x = band.transform(&markov(1, 3, 40, |_, _| 1.0));
    let y = band.transform(&markov(1, 3, 40, |_, j| [1.0, 3.0, 4.0][j]));
    let f = fit(&products(&y, &x));
    let want = [1.0 / 3.0, 1.0, 4.0 / 3.0];
    for (got, want) in f.inputs.iter().zip(want) {
        assert!((got - want).abs() < 1e-14, "{:?}", f.inputs);
    }
    assert!((f.outputs[0] - 3.0).abs() < 1e-14, "{:?}", f.outputs);
    // Three outputs, two of them dead in the test and one silent in the reference: the
    // median output gain is 0, which fixes nothing, and a silent reference gives a gain of 0.
    let x = band.transform(&markov(3, 3, 40, |i, _| if i == 2 { 0.0 } else { 1.0 }));
    let y = band.transform(&markov(3, 3, 40, |i, _| if i == 0 { 2.0 } else { 0.0 }));
    let f = fit(&products(&y, &x));
    assert!(
        f.outputs.iter().chain(&f.inputs).all(|g| g.is_finite()),
        "{f:?}"
    );
    assert_eq!((f.outputs[1], f.outputs[2]), (0.0, 0.0));
    let product = f.outputs[0] * f.inputs[0];
    assert!((product - 2.0).abs() < 1e-12, "{f:?}");
    // A reference with no response at all: nothing to misfit (0, not 0/0).
    let silent = band.transform(&markov(3, 3, 40, |_, _| 0.0));
    assert_eq!(fit(&products(&y, &silent)).misfit, 0.0);
}

#[test]
fn healthy_gains_are_each_tests_against_the_others_and_current_ones_relative_to_them() {
    // Output 1 of three healthy tests at a = 1, 1.2 and 0.8 times the reference, the rest
    // alike: each against the mean of the other two has the gain a_k / mean_{j != k} a_j
    // (the other outputs' median fixes the common factor at 1).
    let band = white(3);
    let at = |a: f64| markov(5, 3, 40, move |i, _| if i == 0 { a } else { 1.0 });
    let healthy = [at(1.0), at(1.2), at(0.8)];
    let refs: Vec<&MarkovParameters> = healthy.iter().collect();
    let baseline = GainBaseline::fit(&refs, band.clone()).unwrap();
    let a = [1.0, 1.2, 0.8];
    let loo: Vec<f64> = (0..3).map(|k| a[k] / ((3.0 - a[k]) / 2.0)).collect();
    let mean = loo.iter().sum::<f64>() / 3.0;
    let sd = (loo.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    assert!(
        (baseline.output_mean[0] - mean).abs() < 1e-12,
        "{:?}",
        baseline.output_mean
    );
    assert!(
        (baseline.output_sd[0] - sd).abs() < 1e-12,
        "{:?}",
        baseline.output_sd
    );
    assert!((baseline.output_mean[1] - 1.0).abs() < 1e-12 && baseline.output_sd[1] < 1e-12);
    // Two current tests at 1.5 and 1.7 against the healthy mean (1.0): gains relative to the
    // healthy mean gain, deviations in standard errors of the difference of the set means.
    let current = [at(1.5), at(1.7)];
    let c = baseline.compare(&current.iter().collect::<Vec<_>>());
    let (cm, cs) = (1.6, 0.2 / 2f64.sqrt());
    assert!(
        (c.output_gains[0] - cm / mean).abs() < 1e-12,
        "{:?}",
        c.output_gains
    );
    let se = set_mean_variance(sd.powi(2), 3.0, Some(cs.powi(2)), 2.0).sqrt();
    assert!((c.output_deviations[0] - (cm - mean) / se).abs() < 1e-9 * (cm - mean) / se);
    // The misfit's noise: the two sets' scatters about their means, output 1's responses
    // off by 0, 0.2, 0.2 (healthy, N - 1 = 2) and 0.1, 0.1 (current, N - 1 = 1), over each
    // mean's energy E1 a^2 + E_rest, with E1 and E_rest the reference's band energies.
    let x = band.transform(&at(1.0));
    let energy = |rows: std::ops::Range<usize>| -> f64 {
        rows.flat_map(|i| (0..3).map(move |j| i * 3 + j))
            .map(|c| {
                (0..FREQUENCIES)
                    .map(|f| x.re[(f, c)].powi(2) + x.im[(f, c)].powi(2))
                    .sum::<f64>()
            })
            .sum()
    };
    let (e1, rest) = (energy(0..1), energy(1..5));
    let healthy_scatter = 0.08 * e1 / 2.0 / (e1 + rest);
    let own = 0.02 * e1 / (1.6f64.powi(2) * e1 + rest);
    let want = set_mean_variance(healthy_scatter, 3.0, Some(own), 2.0);
    assert!(
        (c.misfit_noise - want).abs() < 1e-12 * want,
        "{} vs {want}",
        c.misfit_noise
    );
    // A change that is no gain pattern (one entry's response gone) leaves a misfit, read in
    // units of the larger of its noise and the smallest effect worth naming.
    let broken = markov(5, 3, 40, |i, j| if (i, j) == (1, 1) { 0.0 } else { 1.0 });
    let b = baseline.compare(&[&broken]);
    assert!(b.misfit > 1e-3, "{}", b.misfit);
    let units = b.misfit_noise.max(MISFIT_EFFECT);
    assert!((b.misfit_chg - b.misfit / units).abs() < 1e-12 * b.misfit_chg);
    // One current test has no scatter of its own: the healthy one alone sets the error.
    let one = baseline.compare(&[&current[0]]);
    let se = set_mean_variance(sd.powi(2), 3.0, None, 1.0).sqrt();
    let want = (1.5 - mean) / se;
    assert!(
        (one.output_deviations[0] - want).abs() < 1e-9 * want,
        "{:?}",
        one.output_deviations
    );
    // A stored baseline is checked against the shapes it claims and its numbers' ranges.
    assert_eq!(baseline.check(5, 3, 40), Ok(()));
    assert!(baseline.check(5, 3, 41).is_err());
    for shorten in [0, 1, 2, 3] {
        let mut bad = baseline.clone();
        [
            &mut bad.output_mean,
            &mut bad.output_sd,
            &mut bad.input_mean,
            &mut bad.input_sd,
        ][shorten]
            .pop();
        assert!(
            bad.check(5, 3, 40).is_err(),
            "statistic {shorten} one short"
        );
    }
    // A band with an input or a frequency missing.
    let mut bad = baseline.clone();
    bad.band.weights.pop();
    assert!(bad.check(5, 3, 40).is_err());
    let mut bad = baseline.clone();
    bad.band.weights[2].pop();
    assert!(bad.check(5, 3, 40).is_err());
    let mut bad = baseline.clone();
    bad.output_sd[0] = -0.1;
    assert_eq!(
        bad.check(5, 3, 40),
        Err("a negative scatter of the healthy gains".to_string())
    );
    // Each number out of its range is refused by the range check itself, whatever the others.
    let non_finite = Err("non-finite gain statistics".to_string());
    let spoil: [fn(&mut GainBaseline); 9] = [
        |b| b.output_mean[0] = f64::INFINITY,
        |b| b.output_sd[4] = f64::NAN,
        |b| b.input_mean[1] = f64::NAN,
        |b| b.input_sd[2] = f64::INFINITY,
        |b| b.band.weights[1][3] = f64::NAN,
        |b| b.band.weights[0][0] = -1e-9,
        |b| b.scatter = f64::NAN,
        |b| b.scatter = -0.5,
        |b| b.tests = 1,
    ];
    for (i, edit) in spoil.iter().enumerate() {
        let mut bad = baseline.clone();
        edit(&mut bad);
        assert_eq!(bad.check(5, 3, 40), non_finite, "edit {i}");
    }
    let mut bad = baseline.clone();
    bad.input_mean[1] = 0.0;
    assert_eq!(
        bad.check(5, 3, 40),
        Err("a healthy output or input response that is not positive".to_string())
    );
    // Fewer than two healthy tests: no scatter to fit.
    assert!(GainBaseline::fit(&refs[..1], band.clone()).is_err());
    assert!(GainBaseline::fit(&refs[..2], band).is_ok());
}

#[test]
fn a_test_left_out_of_a_mean_leaves_the_mean_of_the_others() {
    let band = white(2);
    let tests: Vec<MarkovParameters> = (0..4)
        .map(|t| markov(3, 2, 30, move |i, j| 1.0 + 0.1 * (t * (i + j + 1)) as f64))
        .collect();
    let spectra: Vec<Spectrum> = tests.iter().map(|m| band.transform(m)).collect();
    let all = mean_spectrum(&spectra).unwrap();
    for k in 0..4 {
        let others: Vec<&Spectrum> = (0..4).filter(|&t| t != k).map(|t| &spectra[t]).collect();
        let want = mean_spectrum(&others).unwrap();
        let got = leave_out(&all, &spectra[k], 4);
        assert_eq!((got.m, got.r), (3, 2));
        let scale = want.re.norm_max().max(want.im.norm_max());
        assert!(
            (&got.re - &want.re).norm_max() < 1e-14 * scale,
            "re, test {k}"
        );
        assert!(
            (&got.im - &want.im).norm_max() < 1e-14 * scale,
            "im, test {k}"
        );
    }
}
