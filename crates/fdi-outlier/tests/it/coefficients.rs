use faer::Mat;
use fdi_outlier::{Baseline, Comparison, ModeStatus, Observation, OutlierError, StatsParams};

/// A tiny deterministic "noise" in [-0.5, 0.5).
fn noise(k: usize, salt: usize) -> f64 {
    (((k * 7919 + salt * 104_729) % 1000) as f64) / 1000.0 - 0.5
}

/// Observations with 2 states, 1 input, 3 outputs and 2 modes at 2 and 5 Hz.
fn obs(
    k: usize,
    c_gain: [f64; 3],
    freq_shift: [f64; 2],
    freq_scatter: [f64; 2],
    present: [bool; 2],
) -> Observation {
    let a = Mat::from_fn(2, 2, |i, j| {
        0.5 + 0.1 * (i + j) as f64 + 0.01 * noise(k, i * 2 + j)
    });
    let b = Mat::from_fn(2, 1, |i, _| 1.0 + 0.01 * noise(k, 10 + i));
    let c = Mat::from_fn(3, 2, |i, j| {
        c_gain[i] * (1.0 + 0.01 * noise(k, 20 + i * 2 + j))
    });
    let f = [2.0, 5.0];
    let frequencies = (0..2)
        .map(|i| {
            present[i].then(|| f[i] + freq_shift[i] + 0.001 * freq_scatter[i] * noise(k, 30 + i))
        })
        .collect();
    Observation::new(a, b, c, frequencies, c_gain.iter().sum())
}

/// Sixty current observations, `obs_of(k)` for k from 60 on (past the healthy ones' noise).
fn current(obs_of: impl Fn(usize) -> Observation) -> Vec<Observation> {
    (60..120).map(obs_of).collect()
}

/// Whether one of the notes of `cmp` says all of `words`.
fn noted(cmp: &Comparison, words: &[&str]) -> bool {
    cmp.notes
        .iter()
        .any(|n| words.iter().all(|w| n.contains(w)))
}

fn healthy() -> Vec<Observation> {
    (0..60)
        .map(|k| obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2]))
        .collect()
}

#[test]
fn a_changed_output_row_peaks_in_c_disrow() {
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    let current = current(|k| obs(k, [1.0, 0.2, 1.0], [0.0; 2], [1.0; 2], [true; 2]));
    let cmp = base.compare(&current).unwrap();
    let c = &cmp.coefficients;
    assert_eq!(c.c_disrow_peak_row, Some(1));
    let sorted = {
        let mut v = cmp.c_disrow.clone();
        v.sort_by(f64::total_cmp);
        v
    };
    assert!((c.c_disrow_peak - sorted[2] / sorted[1]).abs() < 1e-12 * c.c_disrow_peak);
    assert!(c.c_disrow_peak > 100.0 && c.c_dis_chg > 100.0);
    assert!(c.a_dis_chg < 2.0 && c.f_chg < 2.0);
    // n_cc: mean current c_norm, against the healthy mean.
    assert!((c.n_cc - 2.2).abs() < 1e-12 && (c.n_cc_healthy.unwrap() - 3.0).abs() < 1e-12);
}

#[test]
fn shifted_frequencies_raise_f_chg_but_scattered_ones_are_set_aside() {
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    let shifted = current(|k| obs(k, [1.0; 3], [0.01, 0.0], [1.0; 2], [true; 2]));
    let cmp = base.compare(&shifted).unwrap();
    assert!(cmp.coefficients.f_chg > 100.0, "{}", cmp.coefficients.f_chg);
    assert!(cmp.modes.iter().all(|m| m.status == ModeStatus::Included));
    // Mode 2 ten times noisier but centred: poorly excited, left out; f_chg stays near 1.
    let noisy = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0, 10.0], [true; 2]));
    let cmp = base.compare(&noisy).unwrap();
    assert_eq!(cmp.modes[1].status, ModeStatus::PoorlyExcited);
    assert!(cmp.coefficients.f_chg < 2.0, "{}", cmp.coefficients.f_chg);
    assert!(
        noted(&cmp, &["mode 2", "poorly excited"]),
        "{:?}",
        cmp.notes
    );
    // Mode 2 absent from most current realizations: missing, not a shift.
    let missing = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true, k % 4 == 0]));
    let cmp = base.compare(&missing).unwrap();
    assert_eq!(cmp.modes[1].status, ModeStatus::Missing);
    assert!((cmp.modes[1].present_fraction - 0.25).abs() < 1e-12);
    assert!(cmp.coefficients.f_chg < 2.0);
    // Nothing comparable at all: f_chg is the neutral 1, with a note.
    let none = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [false; 2]));
    let cmp = base.compare(&none).unwrap();
    assert_eq!(cmp.coefficients.f_chg, 1.0);
    assert!(
        noted(&cmp, &["no mode could be compared"]),
        "{:?}",
        cmp.notes
    );
    // Every mode scattered thirty times around a mean moved by a fifth of that scatter: poorly
    // excited, still no evidence of a shift.
    let scattered = current(|k| obs(k, [1.0; 3], [0.002, -0.002], [30.0, 30.0], [true; 2]));
    let cmp = base.compare(&scattered).unwrap();
    assert!(
        cmp.modes
            .iter()
            .all(|m| m.status == ModeStatus::PoorlyExcited)
    );
    assert_eq!(cmp.coefficients.f_chg, 1.0);
    // The same scatter around a mean moved by six of its standard deviations (0.05 Hz against
    // 0.03 x 0.29 = 0.0087 Hz) is a shift: a real change cannot hide behind its scatter.
    let moved = current(|k| obs(k, [1.0; 3], [0.05, -0.05], [30.0, 30.0], [true; 2]));
    let cmp = base.compare(&moved).unwrap();
    for m in &cmp.modes {
        assert_eq!(m.status, ModeStatus::Included);
        let s = m.shift_over_scatter.unwrap();
        assert!(s > 5.0 && s < 6.5, "{s}");
    }
    assert!(cmp.coefficients.f_chg > 100.0, "{}", cmp.coefficients.f_chg);
}

#[test]
fn excitation_evidence_decides_between_unexcited_scattered_and_shifted() {
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    // Mode 1 shifted by 0.01 Hz (35 healthy standard deviations) but with 5 % of its healthy
    // excitation left: its estimates say nothing about the structure, so it is set aside.
    let shifted = current(|k| obs(k, [1.0; 3], [0.01, 0.0], [1.0; 2], [true; 2]));
    let cmp = base
        .compare_with_excitation(&shifted, &[Some(0.05), Some(1.0)])
        .unwrap();
    assert_eq!(cmp.modes[0].status, ModeStatus::Unexcited);
    assert_eq!(cmp.modes[0].excitation, Some(0.05));
    assert_eq!(cmp.modes[1].status, ModeStatus::Included);
    assert!(cmp.coefficients.f_chg < 2.0, "{}", cmp.coefficients.f_chg);
    let note = ["mode 1", "5.0 % of its healthy excitation"];
    assert!(noted(&cmp, &note), "{:?}", cmp.notes);
    // At exactly the unexcited limit (0.1) the mode is compared again.
    let cmp = base
        .compare_with_excitation(&shifted, &[Some(0.1), Some(1.0)])
        .unwrap();
    assert_eq!(cmp.modes[0].status, ModeStatus::Included);
    assert!(cmp.coefficients.f_chg > 100.0);
    // Mode 2 ten times noisier around its healthy mean: poorly excited while its excitation is
    // reduced (or unknown), compared when the evidence says it is as excited as ever.
    let noisy = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0, 10.0], [true; 2]));
    // The status of mode 2 at half, unknown and nearly full excitation.
    let statuses = |current: &[Observation]| {
        [Some(0.5), None, Some(0.95)].map(|x| {
            let cmp = base.compare_with_excitation(current, &[None, x]).unwrap();
            cmp.modes[1].status
        })
    };
    let (poorly, included) = (ModeStatus::PoorlyExcited, ModeStatus::Included);
    assert_eq!(statuses(&noisy), [poorly, poorly, included]);
    // Scattered thirty times and moved by six current standard deviations: with the evidence
    // that the mode is driven half as hard, the scatter, not the shift, is what the data say.
    let moved = current(|k| obs(k, [1.0; 3], [0.0, 0.05], [1.0, 30.0], [true; 2]));
    assert_eq!(statuses(&moved), [poorly, included, included]);
    // Settings out of order are rejected.
    let mut p = StatsParams::robust();
    p.unexcited_fraction = 0.95;
    assert!(matches!(
        p.check(),
        Err(OutlierError::FractionOrder {
            unexcited: 0.95,
            excited: 0.9
        })
    ));
    p = StatsParams::robust();
    p.shift_scatter = 0.0;
    assert!(matches!(
        p.check(),
        Err(OutlierError::Setting {
            name: "shift_scatter",
            value: 0.0,
            ..
        })
    ));
}

#[test]
fn mismatched_observations_are_rejected() {
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    let bad = Observation::new(
        Mat::zeros(3, 3),
        Mat::zeros(3, 1),
        Mat::zeros(3, 3),
        vec![None, None],
        1.0,
    );
    let err = base.compare(&[bad]).unwrap_err();
    assert!(
        matches!(
            err,
            OutlierError::ShapeMismatch {
                realization: 1,
                found: (3, 1, 3, 2),
                ..
            }
        ),
        "{err}"
    );
    assert!(matches!(
        base.compare(&[]),
        Err(OutlierError::Empty {
            what: "current realizations"
        })
    ));
    assert!(matches!(
        Baseline::fit(&[], &StatsParams::robust()),
        Err(OutlierError::Empty {
            what: "healthy realizations"
        })
    ));
    let mut nan = healthy();
    nan[3].a[(0, 0)] = f64::NAN;
    assert!(matches!(
        Baseline::fit(&nan, &StatsParams::robust()),
        Err(OutlierError::NonFinite(_))
    ));
    let mut bad_params = StatsParams::robust();
    bad_params.excitation_variance_ratio = 0.5;
    assert!(matches!(
        Baseline::fit(&healthy(), &bad_params),
        Err(OutlierError::Setting {
            name: "excitation_variance_ratio",
            value: 0.5,
            ..
        })
    ));
}

#[test]
fn the_shift_of_a_scattered_mode_is_read_at_its_median() {
    // Two in five current estimates of mode 2 paired with a neighbour 0.1 Hz away, the rest
    // where the healthy ones are: the mean moves by 0.04 Hz, 0.82 standard deviations
    // (sqrt(0.4 x 0.6) x 0.1 = 0.049 Hz); the median does not move.
    let mut params = StatsParams::robust();
    params.shift_scatter = 0.5;
    let base = Baseline::fit(&healthy(), &params).unwrap();
    let paired = current(|k| {
        let off = if k % 5 < 2 { 0.1 } else { 0.0 };
        obs(k, [1.0; 3], [0.0, off], [1.0; 2], [true; 2])
    });
    let cmp = base.compare(&paired).unwrap();
    let m = &cmp.modes[1];
    let mean_shift = m.current_mean_hz.unwrap() - m.healthy_mean_hz;
    assert!((mean_shift - 0.04).abs() < 1e-3, "{mean_shift}");
    assert!((m.current_std_hz.unwrap() - 0.049).abs() < 1e-3);
    assert!(
        m.shift_over_scatter.unwrap() < 0.05,
        "{:?}",
        m.shift_over_scatter
    );
    assert_eq!(m.status, ModeStatus::PoorlyExcited);
}

#[test]
fn an_observation_whose_matrices_disagree_on_the_states_is_refused() {
    // Two states by A's rows, but a third column of A, a third row of B or a third column of C.
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    let (a, b, c) = (Mat::zeros(2, 2), Mat::zeros(2, 1), Mat::zeros(3, 2));
    let cases = [
        (Mat::zeros(2, 3), b.clone(), c.clone()),
        (a.clone(), Mat::zeros(3, 1), c.clone()),
        (a.clone(), b.clone(), Mat::zeros(3, 3)),
    ];
    for (k, (a, b, c)) in cases.into_iter().enumerate() {
        let bad = Observation::new(a, b, c, vec![Some(2.0), Some(5.0)], 3.0);
        let err = base.compare(&[bad]).unwrap_err();
        assert!(
            matches!(err, OutlierError::ShapeMismatch { realization: 1, .. }),
            "case {k}: {err}"
        );
    }
}

#[test]
fn discordances_beyond_the_cap_are_capped_and_said_so() {
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    let cmp = base
        .compare(&current(|k| {
            obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2])
        }))
        .unwrap();
    assert!(!noted(&cmp, &["capped"]), "{:?}", cmp.notes);
    // One entry of A 1e60 off, against a healthy scatter of about 0.003: a discordance near
    // 1e125, capped at 1e100.
    let mut far = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2]));
    far[0].a[(0, 0)] = 1e60;
    let cmp = base.compare(&far).unwrap();
    assert!(
        noted(&cmp, &["1 current discordances exceeded 1e100", "capped"]),
        "{:?}",
        cmp.notes
    );
    assert_eq!(cmp.current.a[0][0], fdi_outlier::DISCORDANCE_CAP);
}

#[test]
fn a_healthy_output_map_of_zero_norm_gives_no_healthy_n_cc() {
    let with_norm = |norm: f64| -> Vec<Observation> {
        healthy()
            .into_iter()
            .map(|o| Observation::new(o.a, o.b, o.c, o.frequencies, norm))
            .collect()
    };
    let now = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2]));
    let zero = Baseline::fit(&with_norm(0.0), &StatsParams::robust()).unwrap();
    assert_eq!(zero.compare(&now).unwrap().coefficients.n_cc_healthy, None);
    let some = Baseline::fit(&with_norm(2.5), &StatsParams::robust()).unwrap();
    assert_eq!(
        some.compare(&now).unwrap().coefficients.n_cc_healthy,
        Some(2.5)
    );
}

/// Healthy observations whose C rows 2 and 3 (with `None`, every row) never vary, so that
/// they score 0 whatever they read, and current ones with C row 1 scaled by `row1`.
fn constant_rows(row1: Option<f64>) -> (Baseline, Comparison) {
    let fixed = |o: Observation, gain: Option<f64>| {
        let mut c = o.c.clone();
        for j in 0..2 {
            c[(0, j)] = gain.map_or(1.0, |g| g * c[(0, j)]);
            c[(1, j)] = 1.0;
            c[(2, j)] = 1.0;
        }
        Observation::new(o.a, o.b, c, o.frequencies, o.c_norm)
    };
    let unchanged = row1.map(|_| 1.0);
    let healthy: Vec<Observation> = healthy().into_iter().map(|o| fixed(o, unchanged)).collect();
    let base = Baseline::fit(&healthy, &StatsParams::robust()).unwrap();
    let now: Vec<Observation> = current(|k| obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2]))
        .into_iter()
        .map(|o| fixed(o, row1))
        .collect();
    let cmp = base.compare(&now).unwrap();
    (base, cmp)
}

#[test]
fn a_peak_over_rows_that_score_zero_is_the_largest_finite_ratio() {
    // Row 1 moved, rows 2 and 3 score 0: the peak is as large as a ratio can be, not infinite.
    let (_, cmp) = constant_rows(Some(5.0));
    assert!(cmp.c_disrow[0] > 0.0 && cmp.c_disrow[1] == 0.0 && cmp.c_disrow[2] == 0.0);
    assert_eq!(cmp.coefficients.c_disrow_peak, f64::MAX);
    assert_eq!(cmp.coefficients.c_disrow_peak_row, Some(0));
    // No row scores anything: none stands out.
    let (_, cmp) = constant_rows(None);
    assert_eq!(cmp.c_disrow, [0.0; 3]);
    assert_eq!(cmp.coefficients.c_disrow_peak, 1.0);
}

#[test]
fn a_single_current_realization_has_no_frequency_variance() {
    let base = Baseline::fit(&healthy(), &StatsParams::robust()).unwrap();
    let one = [obs(70, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2])];
    let cmp = base.compare(&one).unwrap();
    for mode in &cmp.modes {
        assert!(mode.current_mean_hz.is_some());
        assert_eq!(mode.current_std_hz, None);
    }
    let two = [
        one[0].clone(),
        obs(71, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2]),
    ];
    let cmp = base.compare(&two).unwrap();
    assert!(cmp.modes.iter().all(|m| m.current_std_hz.is_some()));
}

#[test]
fn a_healthy_realization_whose_peers_are_degenerate_is_an_error_not_a_nan() {
    // Row 1 of A: four realizations at (-1, -1) and (1, 1), one off their line. Left out, the
    // fifth is scored against four points on a line whose Ledoit-Wolf intensity is 0 (every
    // standardised product equals its mean), a singular covariance: its discordance is
    // undefined, and the fit says so instead of carrying a NaN into the coefficients.
    let row = [
        [-1.0, -1.0],
        [1.0, 1.0],
        [-1.0, -1.0],
        [1.0, 1.0],
        [0.5, -0.3],
    ];
    let healthy: Vec<Observation> = (0..5)
        .map(|k| {
            let mut o = obs(k, [1.0; 3], [0.0; 2], [1.0; 2], [true; 2]);
            o.a[(0, 0)] = row[k][0];
            o.a[(0, 1)] = row[k][1];
            o
        })
        .collect();
    let err = Baseline::fit(&healthy, &StatsParams::robust()).unwrap_err();
    assert!(matches!(err, OutlierError::NonFinite(_)), "{err}");
}
