//! Unit tests of the resampling and the calibration, against closed forms.

use fdi_expert::{Rules, Thresholds};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::calibration::{NullDraw, NullSample, binomial, calibration_size, sizes_for, subsets};
use crate::false_alarm::{Calibration, ThresholdSource, calibrate, wilson};

fn draw(v: [f64; 7]) -> NullDraw {
    NullDraw::from(v)
}

/// `count` draws whose three improved-rule statistics are `stat(rng)` each, the others 0.
fn sample(count: usize, seed: u64, stat: impl Fn(&mut ChaCha8Rng) -> [f64; 3]) -> NullSample {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let draws = (0..count)
        .map(|_| {
            let [f, g, m] = stat(&mut rng);
            draw([0.0, 0.0, 0.0, f, f, g, m])
        })
        .collect();
    NullSample {
        current: 10,
        healthy: 30,
        distinct: binomial(40, 10),
        draws,
    }
}

fn exponential(rng: &mut ChaCha8Rng) -> f64 {
    -(1.0 - rng.random::<f64>()).ln()
}

#[test]
fn binomial_coefficients_are_the_closed_form() {
    assert_eq!(binomial(5, 2), 10.0);
    assert_eq!(binomial(20, 10), 184_756.0);
    assert_eq!(binomial(4, 0), 1.0);
    assert_eq!(binomial(7, 7), 1.0);
    // By its smaller side, C(n, k) = C(n, n - k): three exact products, not 97 rounded ones.
    assert_eq!(binomial(100, 97), 161_700.0);
    assert_eq!(binomial(60, 57), binomial(60, 3));
    // 100 choose 50 = 1.0089e29.
    assert!((binomial(100, 50) / 1.008_913_445_455_642e29 - 1.0).abs() < 1e-12);
}

#[test]
fn sizes_leave_at_least_half_and_three_to_fit() {
    assert!(sizes_for(3, None).is_empty());
    assert_eq!(sizes_for(4, None), vec![1]);
    assert_eq!(sizes_for(5, None), vec![1]);
    assert_eq!(sizes_for(6, None), vec![1, 3]);
    assert_eq!(sizes_for(20, None), vec![1, 3, 10]);
    assert_eq!(sizes_for(100, None), vec![1, 3, 10, 30]);
    // A size asked for joins the grid when the realizations support it.
    assert_eq!(sizes_for(20, Some(5)), vec![1, 3, 5, 10]);
    assert_eq!(sizes_for(20, Some(3)), vec![1, 3, 10]);
    assert_eq!(sizes_for(20, Some(11)), vec![1, 3, 10]);
    assert_eq!(sizes_for(20, Some(0)), vec![1, 3, 10]);
}

#[test]
fn the_calibration_size_is_the_one_asked_for_when_supported() {
    assert_eq!(calibration_size(&[1, 3, 5, 10], Some(5)), Some(5));
    assert_eq!(calibration_size(&[1, 3, 10], Some(5)), Some(10));
    assert_eq!(calibration_size(&[1, 3, 10], None), Some(10));
    assert_eq!(calibration_size(&[], Some(5)), None);
}

#[test]
fn few_subsets_are_enumerated_and_many_drawn_reproducibly() {
    let all = subsets(5, 2, 200, 0);
    assert_eq!(all.len(), 10);
    assert_eq!(all[0], vec![0, 1]);
    assert_eq!(all[1], vec![0, 2]);
    assert_eq!(all[9], vec![3, 4]);
    let mut unique = all.clone();
    unique.dedup();
    assert_eq!(unique.len(), 10);
    let drawn = subsets(20, 10, 400, 7);
    assert_eq!(drawn.len(), 400);
    for set in &drawn {
        assert_eq!(set.len(), 10);
        assert!(
            set.windows(2).all(|w| w[0] < w[1]) && set[9] < 20,
            "{set:?}"
        );
    }
    assert_eq!(drawn, subsets(20, 10, 400, 7));
    assert_ne!(drawn, subsets(20, 10, 400, 8));
    // Every realization is held out about k / n of the time: 400 x 10 / 20 = 200 times, with a
    // binomial sd of 10.
    for i in 0..20 {
        let count = drawn.iter().filter(|s| s.contains(&i)).count();
        assert!((150..=250).contains(&count), "realization {i}: {count}");
    }
}

#[test]
fn a_draw_is_stored_as_seven_numbers() {
    let d = draw([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
    let text = serde_json::to_string(&d).unwrap();
    assert_eq!(text, "[1.0,2.0,3.0,4.0,5.0,6.0,7.0]");
    assert_eq!(serde_json::from_str::<NullDraw>(&text).unwrap(), d);
}

proptest! {
    #[test]
    fn the_failure_test_fires_exactly_when_the_score_exceeds_one(
        v in prop::array::uniform7(0.0f64..30.0),
        scale in prop::array::uniform3(0.2f64..5.0),
        paper in any::<bool>(),
    ) {
        let rules = if paper { Rules::Paper } else { Rules::Improved };
        let mut t = Thresholds::default();
        let keys = if paper { ["a_dis_chg", "b_dis_chg", "c_dis_chg"] } else { ["f_chg", "gain_deviation", "misfit_chg"] };
        for (key, s) in keys.iter().zip(scale) {
            t.set(key, 10.0 * s);
        }
        let d = draw(v);
        let score = d.score(rules, &t);
        prop_assume!((score - 1.0).abs() > 1e-9);
        prop_assert_eq!(d.alarms(rules, &t), score > 1.0);
    }
}

#[test]
fn independent_statistics_share_the_rate_and_fresh_draws_keep_it() {
    // Three independent unit exponentials: each limit must be -ln(a) with
    // 1 - (1 - a)^3 = p, a = 1 - 0.95^(1/3) = 0.016952, -ln(a) = 4.0773.
    let p = 0.05;
    let three = |rng: &mut ChaCha8Rng| [exponential(rng), exponential(rng), exponential(rng)];
    let s = sample(4000, 1, three);
    let c = calibrate(
        std::slice::from_ref(&s),
        None,
        Rules::Improved,
        &Thresholds::default(),
        p,
    )
    .unwrap();
    let want = -(1.0 - 0.95f64.powf(1.0 / 3.0)).ln();
    for key in ["f_chg", "gain_deviation", "misfit_chg"] {
        let got = c.thresholds.get(key).unwrap();
        // The quantile's standard error at 4000 draws is 0.12.
        assert!((got - want).abs() < 0.4, "{key}: {got} vs {want}");
    }
    assert_eq!(c.keys, ["f_chg", "gain_deviation", "misfit_chg"]);
    // On the draws: at most p, and no more than one draw per limit short of it.
    assert!(c.rate <= p && c.rate > p - 4.0 / 4000.0, "{}", c.rate);
    // On fresh draws from the same law: within the binomial 99.9 % band of p.
    let fresh = sample(4000, 2, three);
    let rate = fresh.rate(Rules::Improved, &c.thresholds);
    assert!(
        (rate - p).abs() < 3.3 * (p * (1.0 - p) / 4000.0f64).sqrt() + 0.01,
        "{rate}"
    );
    // The other limits are untouched.
    assert_eq!(
        c.thresholds.c_disrow_peak,
        Thresholds::default().c_disrow_peak
    );
}

#[test]
fn identical_statistics_each_get_the_plain_quantile() {
    // One exponential copied three times: the union is one statistic, a = p, -ln(0.05) = 2.996.
    let s = sample(4000, 3, |rng| {
        let x = exponential(rng);
        [x, x, x]
    });
    let c = calibrate(
        std::slice::from_ref(&s),
        None,
        Rules::Improved,
        &Thresholds::default(),
        0.05,
    )
    .unwrap();
    let got = c.thresholds.f_chg;
    assert!((got - 0.05f64.ln().abs()).abs() < 0.3, "{got}");
    assert_eq!(c.flagged_each, 200);
}

#[test]
fn a_rate_the_draws_cannot_support_is_refused() {
    let s = NullSample {
        distinct: 10.0,
        ..sample(10, 4, |rng| [exponential(rng); 3])
    };
    let why = calibrate(&[s], None, Rules::Improved, &Thresholds::default(), 0.05).unwrap_err();
    assert!(
        why.contains("10 distinct sets") && why.contains("200"),
        "{why}"
    );
    assert!(calibrate(&[], None, Rules::Improved, &Thresholds::default(), 0.05).is_err());
    // 200 distinct sets support 0.05 but not 0.01.
    let s = NullSample {
        distinct: 300.0,
        ..sample(300, 5, |rng| [exponential(rng); 3])
    };
    assert!(
        calibrate(
            std::slice::from_ref(&s),
            None,
            Rules::Improved,
            &Thresholds::default(),
            0.05
        )
        .is_ok()
    );
    assert!(calibrate(&[s], None, Rules::Improved, &Thresholds::default(), 0.01).is_err());
}

#[test]
fn wilson_intervals_match_their_closed_form() {
    // 0 of 10: [0, z^2 / (n + z^2)] = [0, 0.2775]; 5 of 10: 0.5 -+ 0.2634.
    let [lo, hi] = wilson(0, 10);
    assert!(lo == 0.0 && (hi - 0.277_532).abs() < 1e-5, "{hi}");
    let [lo, hi] = wilson(5, 10);
    assert!(
        (lo - 0.236_593).abs() < 1e-5 && (hi - 0.763_407).abs() < 1e-5,
        "{lo} {hi}"
    );
    assert_eq!(wilson(0, 0), [0.0, 1.0]);
}

fn calibration_with(samples: Vec<NullSample>) -> Calibration {
    Calibration {
        samples,
        ..Calibration::default()
    }
}

#[test]
fn the_estimate_reads_the_largest_sample_not_above_the_current_size() {
    let small = NullSample {
        current: 2,
        ..sample(100, 6, |_| [20.0, 0.0, 0.0])
    };
    let large = NullSample {
        current: 10,
        ..sample(100, 7, |_| [0.5, 0.0, 0.0])
    };
    let c = calibration_with(vec![small, large]);
    let t = Thresholds::default();
    let at = |n| c.false_alarm(Rules::Improved, &t, ThresholdSource::Configured, n, 0.05);
    // Every draw of the size-2 sample alarms (f_chg 20 > 10), none of the size-10 one.
    let (two, nine, ten, one) = (at(2), at(9), at(10), at(1));
    assert_eq!((two.rate, two.pseudo_current), (Some(1.0), Some(2)));
    assert!(two.too_high && two.warning(40).unwrap().contains("100.0 %"));
    assert_eq!(nine.pseudo_current, Some(2));
    assert_eq!(
        (ten.rate, ten.pseudo_current, ten.too_high),
        (Some(0.0), Some(10), false)
    );
    assert!(ten.warning(40).is_none());
    // Smaller than every sample: the smallest is the nearest.
    assert_eq!(one.pseudo_current, Some(2));
    let none = calibration_with(Vec::new()).false_alarm(
        Rules::Improved,
        &t,
        ThresholdSource::Configured,
        5,
        0.05,
    );
    assert!(none.too_high && none.rate.is_none());
    assert!(
        none.warning(3)
            .unwrap()
            .contains("3 healthy realizations are too few")
    );
}

#[test]
fn calibrated_thresholds_apply_only_to_the_settings_they_came_from() {
    let s = sample(1000, 8, |rng| [exponential(rng); 3]);
    let configured = Thresholds::default();
    let cal = calibrate(
        std::slice::from_ref(&s),
        None,
        Rules::Improved,
        &configured,
        0.05,
    )
    .unwrap();
    let c = Calibration {
        calibrated: Some(cal.clone()),
        ..calibration_with(vec![s])
    };
    assert_eq!(
        c.thresholds_for(&configured, Rules::Improved),
        (cal.thresholds.clone(), ThresholdSource::Calibrated)
    );
    let given = Thresholds {
        f_chg: 7.0,
        ..Thresholds::default()
    };
    assert_eq!(
        c.thresholds_for(&given, Rules::Improved),
        (given, ThresholdSource::Configured)
    );
    assert_eq!(
        c.thresholds_for(&configured, Rules::Paper).1,
        ThresholdSource::Configured
    );
}

#[test]
fn both_the_distinct_sets_and_the_draws_must_reach_ten_over_the_rate() {
    let with = |distinct: f64, draws: usize| NullSample {
        distinct,
        ..sample(draws, 9, |rng| [exponential(rng); 3])
    };
    let calibrated =
        |s: NullSample| calibrate(&[s], None, Rules::Improved, &Thresholds::default(), 0.05);
    // 10 / 0.05 = 200 of each, exactly, suffices.
    assert!(calibrated(with(200.0, 200)).is_ok());
    // Many distinct sets but few draws, or the other way round, does not.
    assert!(calibrated(with(1e6, 199)).is_err());
    let why = calibrated(with(199.0, 400)).unwrap_err();
    // The message counts the realizations, 10 set aside and 30 fitted.
    assert!(
        why.starts_with("40 healthy realizations give 199 distinct sets of 10"),
        "{why}"
    );
}

#[test]
fn each_limit_lies_halfway_between_two_ranked_draws_and_a_silent_statistic_keeps_its_own() {
    // 200 draws: f_chg (medians) = 1, 2, ..., 200; gain deviations 0.5 below it; misfit 0.
    // At 5 %, 10 draws may alarm; f_chg and the gains flag the same draws, so J = 10 and the
    // limits lie between the 10th and 11th largest: 190.5 and 190.
    let draws = (1..=200)
        .map(|k| {
            let f = k as f64;
            draw([0.0, 0.0, 0.0, f, f, f - 0.5, 0.0])
        })
        .collect();
    let s = NullSample {
        current: 10,
        healthy: 30,
        distinct: 1e6,
        draws,
    };
    let c = calibrate(&[s], None, Rules::Improved, &Thresholds::default(), 0.05).unwrap();
    assert_eq!(c.flagged_each, 10);
    assert_eq!(c.thresholds.f_chg, 190.5);
    assert_eq!(c.thresholds.gain_deviation, 190.0);
    // misfit_chg is 0 on every draw: no limit can be read, the configured one stays.
    assert_eq!(c.thresholds.misfit_chg, 10.0);
    assert_eq!(c.keys, ["f_chg", "gain_deviation"]);
    assert_eq!(c.rate, 0.05);
}

#[test]
fn statistics_silent_on_every_draw_keep_every_configured_limit() {
    // No draw compares a mode, fits a gain or a misfit: no rank gives a limit, every rank
    // alarms on no draw, and the search ends at the last rank that has a next draw.
    let s = sample(300, 5, |_| [0.0; 3]);
    let configured = Thresholds::default();
    let c = calibrate(&[s], None, Rules::Improved, &configured, 0.05).unwrap();
    assert_eq!(c.thresholds, configured);
    assert!(c.keys.is_empty(), "{:?}", c.keys);
    assert_eq!(c.rate, 0.0);
    assert_eq!(c.flagged_each, 299);
}

#[test]
fn calibration_settings_are_checked_at_each_limit() {
    use crate::calibration::{CalibrationSettings, DEFAULT_FALSE_ALARM_LEVEL};
    use crate::error::{PipelineError, SettingProblem};
    let with = |rate: Option<f64>, current: Option<usize>, resamples: usize| CalibrationSettings {
        false_alarm_rate: rate,
        current_tests: current,
        resamples,
        seed: 0,
    };
    for rate in [1e-9, 0.01, 0.5] {
        assert!(with(Some(rate), None, 100).check().is_ok(), "{rate}");
        assert_eq!(with(Some(rate), None, 100).level(), rate);
    }
    assert_eq!(with(None, None, 100).level(), DEFAULT_FALSE_ALARM_LEVEL);
    for rate in [0.0, -0.1, 0.5 + 1e-12, f64::NAN] {
        let err = with(Some(rate), None, 100).check().unwrap_err();
        assert!(
            matches!(
                err,
                PipelineError::Setting {
                    key: "false_alarm_rate",
                    problem: SettingProblem::Above { found, .. }
                } if found.to_bits() == rate.to_bits()
            ),
            "{rate}: {err}"
        );
    }
    assert!(with(None, Some(1), 20).check().is_ok());
    let err = with(None, Some(0), 100).check().unwrap_err();
    assert!(
        matches!(
            err,
            PipelineError::Setting {
                key: "current_tests",
                problem: SettingProblem::AtLeast { min: 1, found: 0 }
            }
        ),
        "{err}"
    );
    let err = with(None, None, 19).check().unwrap_err();
    assert!(
        matches!(
            err,
            PipelineError::Setting {
                key: "resamples",
                problem: SettingProblem::AtLeast { min: 20, found: 19 }
            }
        ),
        "{err}"
    );
}

#[test]
fn a_draw_is_kept_only_when_every_statistic_is_finite_and_not_negative() {
    assert!(draw([0.0; 7]).is_valid());
    assert!(draw([1.2, 0.8, 3.0, 1.0, 0.9, 2.5, 1e100]).is_valid());
    for (k, bad) in [(0, f64::NAN), (3, -1e-300), (5, f64::INFINITY), (6, -2.0)] {
        let mut v = [1.0; 7];
        v[k] = bad;
        assert!(!draw(v).is_valid(), "{k}: {bad}");
    }
}
