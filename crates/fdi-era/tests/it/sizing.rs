//! The Hankel size chosen from Markov parameters, by closed form: a sampling of 2048 Hz puts
//! the spectrum's 1024 points 1 Hz apart, so that modes at whole frequencies are found where
//! they are, and every rule of the choice can be worked out by hand.

use faer::Mat;
use fdi_era::{
    EraError, HankelSize, MarkovParameters, OrderSelection, SpanLimit, choose_hankel, resonances,
    sizing_markov_count,
};

const DT: f64 = 1.0 / 2048.0;

/// Impulse responses of lightly damped (1 %) modes at `modes_hz`, `outputs` x 1, the i-th
/// output scaled by 10^(3 i) (the spectrum weighs every pair by its own energy), Y0 = 0.
fn modal_markov(modes_hz: &[f64], count: usize, outputs: usize) -> MarkovParameters {
    let modes: Vec<(f64, f64)> = modes_hz.iter().map(|f| (*f, 1.0)).collect();
    let per_output: Vec<Vec<(f64, f64)>> = (0..outputs)
        .map(|i| {
            modes
                .iter()
                .map(|(f, a)| (*f, a * 1e3f64.powi(i as i32)))
                .collect()
        })
        .collect();
    markov_of(&per_output, count)
}

/// One input and an output per entry of `outputs`, each the sum of its (frequency in Hz,
/// amplitude) modes, 1 % damped, Y0 = 0.
fn markov_of(outputs: &[Vec<(f64, f64)>], count: usize) -> MarkovParameters {
    let blocks = (0..count)
        .map(|k| {
            let t = k as f64 * DT;
            Mat::from_fn(outputs.len(), 1, |i, _| {
                outputs[i]
                    .iter()
                    .map(|(f, a)| {
                        let w = 2.0 * std::f64::consts::PI * f;
                        a * (-0.01 * w * t).exp() * (w * t).sin()
                    })
                    .sum()
            })
        })
        .collect();
    MarkovParameters::new(DT, blocks).unwrap()
}

#[test]
fn each_pair_weighs_alike_and_weak_peaks_are_not_resonances() {
    // Output 1 sees 16 Hz only, output 2 128 Hz only, 1e6 times larger: scaled to unit
    // energy, both peaks count.
    let apart = markov_of(&[vec![(16.0, 1.0)], vec![(128.0, 1e6)]], 1000);
    assert_eq!(resonances(&apart), vec![16.0, 128.0]);
    // A third mode at 300 Hz with 0.3 of the amplitude counts: its energy, a^2 / (4 zeta w),
    // is 4.8e-3 of the 16 Hz mode's, and the lag window spreads both peaks alike. With 1e-3
    // of the amplitude (5e-8 of the energy, far below MIN_PEAK = 1e-3) it does not.
    let strong = markov_of(&[vec![(16.0, 1.0), (300.0, 0.3)]], 1000);
    assert_eq!(resonances(&strong), vec![16.0, 300.0]);
    let weak = markov_of(&[vec![(16.0, 1.0), (300.0, 1e-3)]], 1000);
    assert_eq!(resonances(&weak), vec![16.0]);
}

#[test]
fn every_output_input_pair_shows_its_modes_and_the_feed_through_none() {
    // Two outputs and two inputs, each pair with a mode of its own at amplitudes 1e3 apart,
    // one pair silent (a sensor no input reaches): three resonances.
    let pair_modes = [[(16.0, 1.0), (128.0, 1e3)], [(300.0, 1e-3), (0.0, 0.0)]];
    let w = |f: f64| 2.0 * std::f64::consts::PI * f;
    let with_feed_through = |d: f64| {
        let blocks = (0..1000)
            .map(|k| {
                let t = k as f64 * DT;
                Mat::from_fn(2, 2, |i, j| {
                    let (f, a) = pair_modes[i][j];
                    if k == 0 {
                        d
                    } else {
                        a * (-0.01 * w(f) * t).exp() * (w(f) * t).sin()
                    }
                })
            })
            .collect();
        MarkovParameters::new(DT, blocks).unwrap()
    };
    assert_eq!(
        resonances(&with_feed_through(0.0)),
        vec![16.0, 128.0, 300.0]
    );
    // Y0 = D is the feed-through, not the dynamics: it does not enter the spectrum.
    assert_eq!(
        resonances(&with_feed_through(1e3)),
        vec![16.0, 128.0, 300.0]
    );
    // A 4-sample response [0, 1, 0, -1] has, over 2 lags, the spectrum
    // 2/3 - 2 parzen(2, 2) / 3 cos(2 w): one peak, at half the Nyquist frequency. With
    // fewer than 4 samples there is no spectrum.
    let short = |values: &[f64]| {
        let blocks = values
            .iter()
            .map(|v| Mat::from_fn(1, 1, |_, _| *v))
            .collect();
        MarkovParameters::new(DT, blocks).unwrap()
    };
    assert_eq!(resonances(&short(&[0.0, 1.0, 0.0, -1.0])), vec![512.0]);
    for len in 1..4 {
        assert!(resonances(&short(&[0.0, 1.0, 0.0, -1.0][..len])).is_empty());
    }
}

#[test]
fn resonances_are_the_spectrum_peaks_whatever_the_units() {
    for outputs in [1, 2] {
        let markov = modal_markov(&[16.0, 128.0], 1000, outputs);
        assert_eq!(resonances(&markov), vec![16.0, 128.0], "{outputs} outputs");
    }
    // Fewer than 4 Markov parameters have no spectrum.
    assert!(resonances(&modal_markov(&[16.0], 3, 1)).is_empty());
}

#[test]
fn the_span_covers_three_periods_of_the_slowest_mode() {
    // 16 Hz: ceil(3 * 2048 / 16) = 384 samples. The top mode's 1.25 x 128 = 160 Hz asks
    // blocks floor(2048 / (8 * 160)) = 1 sample apart: 384 blocks, split 192 + 192.
    let choice = choose_hankel(&[modal_markov(&[16.0, 128.0], 1000, 1)], None).unwrap();
    assert_eq!(
        choice.size,
        HankelSize {
            alpha: 192,
            beta: 192,
            stride: 1
        }
    );
    assert_eq!((choice.size.markov_count(), choice.size.span()), (385, 384));
    assert_eq!(choice.limit, SpanLimit::Periods);
    assert_eq!(
        (choice.slowest_hz, choice.highest_hz),
        (Some(16.0), Some(160.0))
    );
    assert_eq!(choice.decay_samples, None);
    let era = choice.size.era(OrderSelection::Fixed(4));
    assert_eq!(
        (era.alpha, era.beta, era.stride, era.order),
        (Some(192), Some(192), 1, OrderSelection::Fixed(4))
    );
    assert_eq!(
        choice.describe(DT),
        "192 x 192 block Hankel, stride 1, span 0.1875 s (3.0 periods of the slowest mode \
         (16.0000 Hz), as aimed)"
    );
}

#[test]
fn the_span_stops_at_the_markov_parameters_available_and_at_the_budget() {
    // 385 Markov parameters give exactly the 384 samples aimed at: the aim, not the cut.
    let exact = choose_hankel(&[modal_markov(&[16.0, 128.0], 385, 1)], None).unwrap();
    assert_eq!((exact.size.alpha, exact.size.beta), (192, 192));
    assert_eq!(exact.limit, SpanLimit::Periods);
    // 300 Markov parameters give 299 samples: 150 + 149 blocks.
    let short = choose_hankel(&[modal_markov(&[16.0, 128.0], 300, 1)], None).unwrap();
    assert_eq!((short.size.alpha, short.size.beta), (150, 149));
    assert_eq!(short.limit, SpanLimit::Available);
    assert!(
        short
            .describe(DT)
            .ends_with("cut at the Markov parameters available)")
    );
    // 4 Hz asks 1536 blocks; one output and one input afford 503 (252 x 251 x 251 = 1.59e7
    // of the SVD budget 1.6e7, 252^3 = 1.6003e7 is over).
    let slow = choose_hankel(&[modal_markov(&[4.0, 128.0], 2000, 1)], None).unwrap();
    assert_eq!((slow.size.alpha, slow.size.beta), (252, 251));
    assert_eq!(slow.limit, SpanLimit::Budget);
    assert!(slow.describe(DT).ends_with("cut to the SVD budget)"));
}

#[test]
fn a_single_fast_mode_gets_the_minimum_dimensions() {
    // 64 Hz: 96 samples at a stride of floor(2048 / (8 * 80)) = 3 are 33 blocks, fewer than
    // the 40 + 40 the minimum dimension needs.
    let choice = choose_hankel(&[modal_markov(&[64.0], 1000, 1)], None).unwrap();
    assert_eq!(
        choice.size,
        HankelSize {
            alpha: 40,
            beta: 40,
            stride: 3
        }
    );
    assert_eq!(choice.limit, SpanLimit::Minimum);
    assert!(choice.describe(DT).ends_with("the minimum size)"));
    // Eight modes, 128 to 352 Hz, expect 16 states: each dimension at least 4 x 8 + 10 = 42.
    let modes: Vec<f64> = (0..8).map(|i| 128.0 + 32.0 * i as f64).collect();
    let markov = modal_markov(&modes, 1000, 1);
    // The outer peaks lean one grid step (1 Hz) away from their neighbours' skirts.
    let found = resonances(&markov);
    assert_eq!(found.len(), 8, "{found:?}");
    assert!(
        found.iter().zip(&modes).all(|(f, m)| (f - m).abs() <= 1.0),
        "{found:?}"
    );
    let choice = choose_hankel(&[markov], None).unwrap();
    assert_eq!((choice.size.alpha, choice.size.beta), (42, 42));
    assert_eq!(choice.limit, SpanLimit::Minimum);
    // One output and three inputs: 40 block rows of 1 and 14 block columns of 3 (42 >= 40).
    // An even split of the 54 blocks would round to 41 + 13, columns 39 wide.
    let wide = {
        let one = modal_markov(&[64.0], 1000, 1);
        let blocks = (0..1000)
            .map(|k| Mat::from_fn(1, 3, |_, j| one.get(k)[(0, 0)] * (j + 1) as f64))
            .collect();
        MarkovParameters::new(DT, blocks).unwrap()
    };
    let choice = choose_hankel(&[wide], None).unwrap();
    assert_eq!((choice.size.alpha, choice.size.beta), (40, 14));
    // Six hundred outputs and inputs: even one block each (600 x 600 x 600) exceeds the
    // budget.
    let huge = MarkovParameters::new(DT, vec![Mat::zeros(600, 600); 5]).unwrap();
    assert!(matches!(
        choose_hankel(&[huge], None),
        Err(EraError::HankelBudget {
            outputs: 600,
            inputs: 600
        })
    ));
    // With 100 Markov parameters, 40 + 40 blocks 3 apart do not fit: 99 samples hold
    // 97 / 3 + 2 = 34 blocks, split 17 + 17.
    let choice = choose_hankel(&[modal_markov(&[64.0], 100, 1)], None).unwrap();
    assert_eq!((choice.size.alpha, choice.size.beta), (17, 17));
    assert_eq!(choice.limit, SpanLimit::Available);
}

#[test]
fn modes_above_the_band_do_not_set_the_size() {
    let markov = modal_markov(&[16.0, 128.0], 1000, 1);
    // Only 16 Hz lies in a band to 100 Hz: the stride follows 1.25 x 16 = 20 Hz.
    let low = choose_hankel(std::slice::from_ref(&markov), Some(100.0)).unwrap();
    assert_eq!((low.highest_hz, low.size.stride), (Some(20.0), 12));
    // A band to 150 Hz keeps both modes and caps the top at 150 Hz.
    let high = choose_hankel(std::slice::from_ref(&markov), Some(150.0)).unwrap();
    assert_eq!((high.highest_hz, high.size.stride), (Some(150.0), 1));
    // A band top that is not a frequency is ignored.
    for bad in [f64::NAN, 0.0, -5.0] {
        let any = choose_hankel(std::slice::from_ref(&markov), Some(bad)).unwrap();
        assert_eq!(any.highest_hz, Some(160.0));
    }
}

#[test]
fn without_modes_the_size_is_the_classical_one() {
    let silent = MarkovParameters::new(DT, vec![Mat::zeros(1, 1); 200]).unwrap();
    let choice = choose_hankel(&[silent], None).unwrap();
    assert_eq!(
        choice.size,
        HankelSize {
            alpha: 20,
            beta: 20,
            stride: 1
        }
    );
    assert_eq!(
        (choice.limit, choice.slowest_hz),
        (SpanLimit::NoModes, None)
    );
    assert!(
        choice
            .describe(DT)
            .ends_with("(no mode of interest found: the classical size)")
    );
    // 30 Markov parameters leave 28 blocks, 14 + 14.
    let short = MarkovParameters::new(DT, vec![Mat::zeros(1, 1); 30]).unwrap();
    let choice = choose_hankel(&[short], None).unwrap();
    assert_eq!((choice.size.alpha, choice.size.beta), (14, 14));
    assert!(matches!(
        choose_hankel(&[], None),
        Err(EraError::Empty { .. })
    ));
}

/// Two tests about `markov` that agree up to lag `k0` and then differ by +-10 at every lag:
/// their mean is `markov`, their scatter 200 per lag from `k0` on and 0 before.
fn split_at(markov: &MarkovParameters, k0: usize) -> [MarkovParameters; 2] {
    [1.0, -1.0].map(|sign| {
        let blocks = (0..markov.len())
            .map(|k| {
                let offset = if k >= k0 { 10.0 * sign } else { 0.0 };
                Mat::from_fn(1, 1, |_, _| markov.get(k)[(0, 0)] + offset)
            })
            .collect();
        MarkovParameters::new(DT, blocks).unwrap()
    })
}

#[test]
fn the_decay_horizon_is_where_the_scatter_takes_over() {
    let markov = modal_markov(&[16.0, 128.0], 1000, 1);
    // Smoothed over 1000 / 80 = 12 lags either side, the scatter window first reaches into
    // lag k0 at k0 - 12: the horizon is k0 - 13.
    for (k0, limit) in [(600, SpanLimit::Periods), (300, SpanLimit::Decay)] {
        let tests = split_at(&markov, k0);
        let choice = choose_hankel(&tests, None).unwrap();
        assert_eq!(choice.decay_samples, Some(k0 - 13), "k0 {k0}");
        assert_eq!(choice.limit, limit, "k0 {k0}");
    }
    // Three tests h + e, h - e and h about a mean of energy 1 to lag 499 and 0.01 after,
    // with e^2 = 0.2 at every lag: the scatter, 2 e^2 / (3 - 1), sums to 5 over a window of
    // 25 lags, which holds c lags of energy 1 when it ends at 512 - c: 0.99 c + 0.25 > 5
    // first fails at c = 4, so the horizon is 507.
    let e = 0.2f64.sqrt();
    let plateau = |offset: f64| {
        let blocks = (0..1000)
            .map(|k| Mat::from_fn(1, 1, |_, _| if k < 500 { 1.0 } else { 0.1 } + offset))
            .collect();
        MarkovParameters::new(DT, blocks).unwrap()
    };
    let three = [plateau(e), plateau(-e), plateau(0.0)];
    assert_eq!(
        choose_hankel(&three, None).unwrap().decay_samples,
        Some(507)
    );
    // Two identical tests: no scatter, so the horizon is the last lag, 399 of 400 Markov
    // parameters; 8 Hz asks more than that, and what cuts the span is what is available.
    let markov = modal_markov(&[8.0, 128.0], 400, 1);
    let choice = choose_hankel(&[markov.clone(), markov], None).unwrap();
    assert_eq!(choice.decay_samples, Some(399));
    assert_eq!(choice.limit, SpanLimit::Available);
    assert_eq!((choice.size.alpha, choice.size.beta), (200, 199));
    // A response that stops at lag 300, twice: where neither energy nor scatter is left,
    // nothing stands out; the last window still reaching lag 299 ends at 311.
    let ringing = modal_markov(&[16.0], 1000, 1);
    let stopped = MarkovParameters::new(
        DT,
        (0..1000)
            .map(|k| ringing.get(k) * if k < 300 { 1.0 } else { 0.0 })
            .collect(),
    )
    .unwrap();
    let choice = choose_hankel(&[stopped.clone(), stopped], None).unwrap();
    assert_eq!(choice.decay_samples, Some(311));
    let markov = modal_markov(&[16.0, 128.0], 1000, 1);
    // Cut at 287 samples: 144 + 143 blocks.
    let choice = choose_hankel(&split_at(&markov, 300), None).unwrap();
    assert_eq!((choice.size.alpha, choice.size.beta), (144, 143));
    assert!(choice.describe(DT).ends_with("cut at the decay horizon)"));
}

#[test]
fn the_sizing_estimate_is_a_third_of_the_record_within_the_budget() {
    // One output and one input afford 503 blocks (above), 16 samples apart at most:
    // 501 * 16 + 3 = 8019 Markov parameters. Three of each afford 84 + 83 blocks
    // (252 x 249 x 249 = 1.56e7): 165 * 16 + 3 = 2643.
    assert_eq!(sizing_markov_count(3000, 1, 1), 1000);
    assert_eq!(sizing_markov_count(1_000_000, 1, 1), 8019);
    assert_eq!(sizing_markov_count(1_000_000, 3, 3), 2643);
    // Three outputs and one input: rows 3 x 84 and columns 251 (1.59e7), 335 blocks:
    // 333 * 16 + 3 = 5331. Six hundred of each: no split fits, the classical 40 blocks:
    // 38 * 16 + 3 = 611.
    assert_eq!(sizing_markov_count(1_000_000, 3, 1), 5331);
    assert_eq!(sizing_markov_count(1_000_000, 600, 600), 611);
    // Never fewer than the classical 40 blocks' 43.
    assert_eq!(sizing_markov_count(60, 1, 1), 43);
}
