//! Mode comparisons against closed forms: with the paper's estimator a mode's discordance is
//! (f - mean)^2 / var over the healthy frequencies, so f_chg, its median form, the variance
//! ratio and the shift over the scatter can be computed by hand.

use faer::Mat;
use fdi_outlier::{
    Baseline, Comparison, Discordances, Group, ModeStatus, Observation, OutlierError, StatsParams,
};

/// A small deterministic scatter in [-0.5, 0.5).
fn noise(k: usize, salt: usize) -> f64 {
    (((k * 7919 + salt * 104_729) % 1000) as f64) / 1000.0 - 0.5
}

/// 2 states, 1 input, 3 outputs; mode 1 at `f1`, mode 2 fixed at 5 Hz (no healthy scatter, so
/// unusable: mode 1 alone enters f_chg); B scaled by `b_gain`.
fn obs(k: usize, f1: Option<f64>, b_gain: f64) -> Observation {
    let a = Mat::from_fn(2, 2, |i, j| {
        0.5 + 0.1 * (i + j) as f64 + 0.01 * noise(k, i * 2 + j)
    });
    let b = Mat::from_fn(2, 1, |i, _| b_gain * (1.0 + 0.01 * noise(k, 10 + i)));
    let c = Mat::from_fn(3, 2, |i, j| 1.0 + 0.01 * noise(k, 20 + i * 2 + j));
    Observation::new(a, b, c, vec![f1, Some(5.0)], 3.0)
}

const HEALTHY: [f64; 8] = [2.0, 2.01, 1.99, 2.004, 1.997, 2.002, 1.993, 2.006];

/// The first `count` healthy observations, mode 1 at [`HEALTHY`].
fn healthy(count: usize) -> Vec<Observation> {
    (0..count).map(|k| obs(k, Some(HEALTHY[k]), 1.0)).collect()
}

fn baseline() -> Baseline {
    Baseline::fit(&healthy(HEALTHY.len()), &StatsParams::paper()).unwrap()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn var(v: &[f64]) -> f64 {
    let m = mean(v);
    v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

fn compare(freqs: &[f64], excitation: &[Option<f64>]) -> Comparison {
    let current: Vec<Observation> = freqs
        .iter()
        .enumerate()
        .map(|(k, f)| obs(100 + k, Some(*f), 1.0))
        .collect();
    baseline()
        .compare_with_excitation(&current, excitation)
        .unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs()
}

#[test]
fn f_chg_its_median_form_and_the_mode_figures_follow_their_closed_forms() {
    let (m, s2) = (mean(&HEALTHY), var(&HEALTHY));
    let d = |f: f64| (f - m).powi(2) / s2;
    let healthy_d: Vec<f64> = HEALTHY.iter().map(|f| d(*f)).collect();
    // Shifted by about three healthy standard deviations, one far outlier; odd and even sets.
    let sd = s2.sqrt();
    for offsets in [&[3.0, 3.2, 2.9, 3.1, 10.0][..], &[3.0, 3.2, 2.9, 10.0][..]] {
        let freqs: Vec<f64> = offsets.iter().map(|o| m + o * sd).collect();
        let cmp = compare(&freqs, &[]);
        let current_d: Vec<f64> = freqs.iter().map(|f| d(*f)).collect();
        let k = &cmp.coefficients;
        let mode = &cmp.modes[0];
        assert_eq!(mode.status, ModeStatus::Included, "{offsets:?}");
        assert_eq!(cmp.modes[1].status, ModeStatus::Unusable);
        let f_chg = mean(&current_d) / mean(&healthy_d);
        assert!(close(k.f_chg, f_chg), "{} vs {f_chg}", k.f_chg);
        let f_median = median(&current_d) / median(&healthy_d);
        let got = k.f_chg_median.unwrap();
        assert!(close(got, f_median), "{got} vs {f_median}");
        assert!(close(mode.discordance_ratio.unwrap(), f_chg));
        assert!(close(mode.variance_ratio.unwrap(), var(&freqs) / s2));
        let shift = (median(&freqs) - m).abs() / var(&freqs).sqrt();
        assert!(close(mode.shift_over_scatter.unwrap(), shift));
        assert!(close(mode.healthy_mean_hz, m) && close(mode.healthy_std_hz, sd));
        assert!(close(mode.current_mean_hz.unwrap(), mean(&freqs)));
    }
}

#[test]
fn identical_current_estimates_have_no_scatter_to_measure_a_shift_by() {
    let cmp = compare(&[2.1, 2.1, 2.1], &[]);
    let mode = &cmp.modes[0];
    assert_eq!(mode.variance_ratio, Some(0.0));
    assert_eq!(mode.shift_over_scatter, None);
    assert_eq!(mode.status, ModeStatus::Included);
    assert!(cmp.coefficients.f_chg > 100.0);
}

#[test]
fn small_sets_use_the_f_quantile_before_calling_a_mode_poorly_excited() {
    let (m, sd) = (mean(&HEALTHY), var(&HEALTHY).sqrt());
    // Three current estimates centred on the healthy mean with variance ratio r: the limit is
    // the 0.999 F quantile with (2, 7) degrees of freedom, 21.689 (scipy.stats.f.ppf); with
    // one degree of freedom more on either side it would be 18.8 or 18.5 or less.
    for (r, status) in [
        (20.0, ModeStatus::Included),
        (23.0, ModeStatus::PoorlyExcited),
    ] {
        let a = f64::sqrt(r) * sd;
        let cmp = compare(&[m - a, m, m + a], &[]);
        assert!(close(cmp.modes[0].variance_ratio.unwrap(), r));
        assert_eq!(cmp.modes[0].status, status, "variance ratio {r}");
    }
    // Twenty estimates scattering 5 times as much are beyond the quantile for (19, 7) degrees
    // of freedom (12.99): poorly excited.
    let many: Vec<f64> = (0..20)
        .map(|k| m + 5.0 * sd * [-1.2, 0.0, 1.2][k % 3])
        .collect();
    let cmp = compare(&many, &[]);
    assert_eq!(cmp.modes[0].status, ModeStatus::PoorlyExcited);
}

#[test]
fn a_mode_found_in_half_the_current_realizations_is_still_compared() {
    let base = baseline();
    let f = [Some(2.001), None, Some(1.999), None];
    let current: Vec<Observation> = f
        .iter()
        .enumerate()
        .map(|(k, f)| obs(60 + k, *f, 1.0))
        .collect();
    let cmp = base.compare(&current).unwrap();
    assert_eq!(cmp.modes[0].present_fraction, 0.5);
    assert_eq!(cmp.modes[0].status, ModeStatus::Included);
    let fewer: Vec<Observation> = (0..4)
        .map(|k| obs(70 + k, (k == 0).then_some(2.0), 1.0))
        .collect();
    assert_eq!(
        base.compare(&fewer).unwrap().modes[0].status,
        ModeStatus::Missing
    );
}

#[test]
fn the_excitation_limits_are_strict() {
    let (m, sd) = (mean(&HEALTHY), var(&HEALTHY).sqrt());
    let scattered: Vec<f64> = (0..20)
        .map(|k| m + 5.0 * sd * [-1.2, 0.0, 1.2][k % 3])
        .collect();
    let params = StatsParams::paper();
    // At exactly the excited fraction the mode counts as fully excited: a scatter is a change.
    let at_excited = compare(&scattered, &[Some(params.excited_fraction), None]);
    assert_eq!(at_excited.modes[0].status, ModeStatus::Included);
    let below = compare(&scattered, &[Some(0.5), None]);
    assert_eq!(below.modes[0].status, ModeStatus::PoorlyExcited);
    // At exactly the unexcited fraction the mode is still compared.
    let steady = [m, m + 0.1 * sd, m - 0.1 * sd];
    let at_unexcited = compare(&steady, &[Some(params.unexcited_fraction), None]);
    assert_eq!(at_unexcited.modes[0].status, ModeStatus::Included);
    let gone = compare(&steady, &[Some(0.05), None]);
    assert_eq!(gone.modes[0].status, ModeStatus::Unexcited);
}

#[test]
fn statuses_have_their_report_labels() {
    let labels = [
        (ModeStatus::Included, "compared"),
        (ModeStatus::Missing, "missing"),
        (ModeStatus::PoorlyExcited, "poorly excited"),
        (ModeStatus::Unexcited, "unexcited"),
        (ModeStatus::Unusable, "no healthy scatter"),
    ];
    for (status, label) in labels {
        assert_eq!(status.label(), label);
    }
}

#[test]
fn the_excitation_fractions_must_be_ordered_within_zero_and_one() {
    let mut p = StatsParams::paper();
    assert!(p.check().is_ok());
    let unordered = |p: &StatsParams| matches!(p.check(), Err(OutlierError::FractionOrder { .. }));
    p.unexcited_fraction = 0.0;
    assert!(unordered(&p));
    let mut p = StatsParams::paper();
    p.unexcited_fraction = p.excited_fraction;
    assert!(unordered(&p));
    let mut p = StatsParams::paper();
    p.excited_fraction = 1.0;
    assert!(p.check().is_ok());
    p.excited_fraction = 1.0 + 1e-9;
    assert!(unordered(&p));
}

#[test]
fn a_changed_input_column_moves_b_and_no_other_group() {
    let healthy: Vec<Observation> = (0..40)
        .map(|k| obs(k, Some(HEALTHY[k % 8] + 1e-4 * noise(k, 40)), 1.0))
        .collect();
    let base = Baseline::fit(&healthy, &StatsParams::robust()).unwrap();
    let current: Vec<Observation> = (100..140)
        .map(|k| obs(k, Some(HEALTHY[k % 8] + 1e-4 * noise(k, 40)), 1.3))
        .collect();
    let k = base.compare(&current).unwrap().coefficients;
    assert!(k.b_dis_chg > 100.0, "{}", k.b_dis_chg);
    assert!(
        k.a_dis_chg < 3.0 && k.c_dis_chg < 3.0,
        "{} {}",
        k.a_dis_chg,
        k.c_dis_chg
    );
}

#[test]
fn discordances_know_when_they_are_empty() {
    assert!(Discordances::default().is_empty());
    let d = Discordances {
        a: vec![vec![1.0, 2.0]],
        b: vec![vec![3.0, 4.0], vec![5.0, 6.0]],
        c: vec![vec![7.0, 8.0]],
        f: vec![],
    };
    assert!(!d.is_empty());
    assert_eq!(d.sums(Group::A), [1.0, 2.0]);
    assert_eq!(d.sums(Group::B), [8.0, 10.0]);
    assert_eq!(d.sums(Group::C), [7.0, 8.0]);
}

#[test]
fn a_mode_without_healthy_scatter_has_no_ratios() {
    let cmp = compare(&[2.0, 2.003, 1.998], &[]);
    let fixed = &cmp.modes[1];
    assert_eq!(fixed.status, ModeStatus::Unusable);
    assert_eq!(fixed.variance_ratio, None);
    assert_eq!(fixed.discordance_ratio, None);
}

#[test]
fn a_mode_needs_half_the_healthy_realizations_to_be_compared() {
    // Found in 6 of 10 healthy realizations: compared; in 4 of 10: unusable.
    for (found, status) in [(6, ModeStatus::Included), (4, ModeStatus::Unusable)] {
        let healthy: Vec<Observation> = (0..10)
            .map(|k| obs(k, (k < found).then(|| HEALTHY[k % 8]), 1.0))
            .collect();
        let base = Baseline::fit(&healthy, &StatsParams::paper()).unwrap();
        let current: Vec<Observation> =
            (0..4).map(|k| obs(50 + k, Some(HEALTHY[k]), 1.0)).collect();
        let cmp = base.compare(&current).unwrap();
        assert_eq!(cmp.modes[0].status, status, "found in {found} of 10");
    }
}

#[test]
fn the_presets_are_the_named_settings() {
    use fdi_outlier::StatsPreset;
    assert_eq!(StatsPreset::Paper.params(), StatsParams::paper());
    assert_eq!(StatsPreset::Robust.params(), StatsParams::robust());
    assert_ne!(StatsParams::paper(), StatsParams::robust());
    for preset in [StatsPreset::Paper, StatsPreset::Robust] {
        assert_eq!(preset.to_string().parse::<StatsPreset>().unwrap(), preset);
    }
    assert_eq!(StatsPreset::Robust.to_string(), "robust");
    assert!(matches!(
        "fancy".parse::<StatsPreset>(),
        Err(OutlierError::UnknownPreset { name }) if name == "fancy"
    ));
}

#[test]
fn errors_name_the_group_and_slot() {
    // 3 healthy realizations for slots of 2 variables: the sample covariance needs p + 2 <= N.
    let fit = |count| Baseline::fit(&healthy(count), &StatsParams::paper()).unwrap_err();
    let e = fit(3);
    let OutlierError::SingularCovariance { group, slot, .. } = &e else {
        panic!("not a singular covariance: {e}");
    };
    assert_eq!((*group, *slot), ("A row", 1));
    // The message names them too.
    assert!(e.to_string().contains("A row 1"), "{e}");
    let e = fit(2);
    assert!(
        matches!(
            e,
            OutlierError::TooFewRealizations {
                group: "A row",
                slot: 1,
                count: 2,
                needed: 3
            }
        ),
        "{e}"
    );
    assert_eq!(Group::B.slot_name(), "B column");
    assert_eq!(Group::C.slot_name(), "C row");
    assert_eq!(Group::ALL.map(Group::index), [0, 1, 2]);
}
