//! What callers other than the rules read: the verdict's printed form, the limits by key, the
//! failure test on its own, and the limits of the details at their exact binary values.

use fdi_expert::{Class, Coefficients, Diagnosis, Evidence, Rules, Thresholds};

use crate::common::{evidence, frequencies_moved, healthy};

/// Every key of the thresholds file, with the field it names.
const KEYS: [&str; 11] = [
    "a_dis_chg",
    "b_dis_chg",
    "c_dis_chg",
    "c_disrow_peak",
    "f_chg",
    "n_cc",
    "n_cc_relative",
    "dead_gain",
    "gain_deviation",
    "misfit_chg",
    "clean_misfit",
];

/// Thresholds with limit i at 1 + i, so that each key has its own value.
fn distinct() -> Thresholds {
    Thresholds {
        a_dis_chg: 1.0,
        b_dis_chg: 2.0,
        c_dis_chg: 3.0,
        c_disrow_peak: 4.0,
        f_chg: 5.0,
        n_cc: 6.0,
        n_cc_relative: 7.0,
        dead_gain: 8.0,
        gain_deviation: 9.0,
        misfit_chg: 10.0,
        clean_misfit: 11.0,
    }
}

#[test]
fn each_limit_is_read_and_written_by_its_key() {
    let t = distinct();
    for (i, key) in KEYS.iter().enumerate() {
        assert_eq!(t.get(key), Some(1.0 + i as f64), "{key}");
    }
    assert_eq!(t.get("g_chg"), None);
    assert_eq!(t.get(""), None);
    for (i, key) in KEYS.iter().enumerate() {
        let mut u = distinct();
        assert!(u.set(key, -1.0), "{key}");
        // Only the named limit moved.
        for (j, other) in KEYS.iter().enumerate() {
            let want = if i == j { -1.0 } else { 1.0 + j as f64 };
            assert_eq!(u.get(other), Some(want), "set {key}, read {other}");
        }
    }
    let mut u = distinct();
    assert!(!u.set("g_chg", 0.5));
    assert_eq!(u, distinct());
}

/// Cases on both sides of rule 1: healthy, each aligned matrix alone, frequencies, gains.
fn cases() -> Vec<(Coefficients, Evidence)> {
    let mut out = vec![(healthy(), evidence(3)), (healthy(), Evidence::inputs(3))];
    for k in 0..3 {
        let mut c = healthy();
        *[&mut c.a_dis_chg, &mut c.b_dis_chg, &mut c.c_dis_chg][k] = 1e3;
        out.push((c.clone(), evidence(3)));
        out.push((c, Evidence::inputs(3)));
    }
    out.push((frequencies_moved(100.0, 100.0), evidence(3)));
    let mut e = evidence(3);
    e.output_deviations[1] = 50.0;
    out.push((healthy(), e));
    let mut e = evidence(3);
    e.misfit_chg = Some(50.0);
    out.push((healthy(), e));
    out
}

#[test]
fn the_failure_test_alone_agrees_with_the_full_diagnosis() {
    let t = Thresholds::default();
    for rules in [Rules::Paper, Rules::Improved] {
        let (mut fired, mut quiet) = (0, 0);
        for (i, (c, e)) in cases().iter().enumerate() {
            let present = rules.failure_present(c, e, &t);
            let class = rules.diagnose(c, e, &t).unwrap().class;
            assert_eq!(
                present,
                class != Class::Healthy,
                "{rules} case {i}: {class}"
            );
            if present {
                fired += 1;
            } else {
                quiet += 1;
            }
        }
        // The cases reach both sides under either rule set.
        assert!(
            fired >= 3 && quiet >= 1,
            "{rules}: {fired} fired, {quiet} quiet"
        );
    }
}

#[test]
fn an_aligned_matrix_changed_alone_is_named_the_alignments_whichever_it_is() {
    for k in 0..3 {
        let mut c = healthy();
        *[&mut c.a_dis_chg, &mut c.b_dis_chg, &mut c.c_dis_chg][k] = 1e3;
        let d = Rules::Improved
            .diagnose(&c, &evidence(3), &Thresholds::default())
            .unwrap();
        assert_eq!(d.class, Class::Healthy);
        assert!(
            d.trace[0].contains("only the aligned matrices changed"),
            "matrix {k}: {}",
            d.trace[0]
        );
    }
    let d = Rules::Improved
        .diagnose(&healthy(), &evidence(3), &Thresholds::default())
        .unwrap();
    assert!(
        d.trace[0].ends_with("neither the realizations, the frequencies nor the gains changed"),
        "{}",
        d.trace[0]
    );
}

#[test]
fn classes_and_verdicts_print_as_a_user_reads_them() {
    let names = [
        (Class::Healthy, "healthy"),
        (Class::Sensor, "sensor"),
        (Class::Actuator, "actuator"),
        (Class::Structural, "structural"),
    ];
    for (class, name) in names {
        assert_eq!(class.to_string(), name);
    }
    let sensor = Diagnosis {
        class: Class::Sensor,
        sensor: Some(2),
        actuator: None,
        detail: Some("dead".into()),
        trace: vec![],
    };
    // The sensor is printed 1-based.
    assert_eq!(sensor.to_string(), "sensor (sensor 3): dead");
    let healthy = Diagnosis {
        class: Class::Healthy,
        sensor: None,
        actuator: None,
        detail: None,
        trace: vec!["x".into()],
    };
    assert_eq!(healthy.to_string(), "healthy");
}

/// The paper's sensor branch (C changed, its peak at row 2, 0-based) on these zero offsets.
fn paper_sensor_detail(offset: f64) -> String {
    let mut c = healthy();
    c.c_dis_chg = 1e3;
    c.c_disrow_peak = 1e3;
    c.c_disrow_peak_row = Some(2);
    let mut e = evidence(3);
    e.output_offsets = vec![0.0, 0.0, offset, 0.0];
    let d = Rules::Paper
        .diagnose(&c, &e, &Thresholds::default())
        .unwrap();
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(2)));
    d.detail.unwrap()
}

#[test]
fn a_zero_offset_names_the_sensor_offset_only_beyond_its_limit() {
    let limit = Thresholds::default().gain_deviation;
    assert!(paper_sensor_detail(limit).starts_with("damaged"));
    assert!(paper_sensor_detail(limit.next_up()).starts_with("offset"));
}

#[test]
fn an_actuator_exactly_a_quarter_octave_off_is_named() {
    // The limit is "not below a factor 2^(1/4)", on either side of 1.
    let limit = 2f64.powf(0.25);
    let mut c = healthy();
    c.b_dis_chg = 1e3;
    let named = |g: f64| {
        let mut e = Evidence::inputs(2);
        e.input_gains = vec![1.0, g];
        let d = Rules::Paper
            .diagnose(&c, &e, &Thresholds::default())
            .unwrap();
        assert_eq!(d.class, Class::Actuator);
        d.actuator
    };
    assert_eq!(named(limit), Some(1));
    assert_eq!(named(limit.next_down()), None);
    assert_eq!(named(1.0 / limit), Some(1));
    assert_eq!(named(1.0 / limit.next_down()), None);
}
