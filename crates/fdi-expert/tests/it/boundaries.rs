use fdi_expert::{Class, Coefficients, Evidence, ExpertError, Thresholds, diagnose};
use fdi_vocab::VocabError;

/// A healthy set of coefficients: everything at 1, C peaking weakly at row 3 (1-based), and
/// neither the healthy n_cc nor the median f_chg known (the absolute Table 3 tests).
fn healthy() -> Coefficients {
    Coefficients {
        c_disrow_peak_row: Some(2),
        n_cc_healthy: None,
        f_chg_median: None,
        ..crate::common::healthy()
    }
}

fn class_of(c: &Coefficients, inputs: usize) -> Class {
    diagnose(c, &Evidence::inputs(inputs), &Thresholds::default())
        .unwrap()
        .class
}

const BELOW: f64 = 10.0;
const ABOVE: f64 = 10.0 * (1.0 + 1e-12);

#[test]
fn each_failure_coefficient_detects_on_its_own() {
    assert_eq!(class_of(&healthy(), 3), Class::Healthy);
    for set in [
        |c: &mut Coefficients, v| c.a_dis_chg = v,
        |c: &mut Coefficients, v| c.b_dis_chg = v,
        |c: &mut Coefficients, v| c.c_dis_chg = v,
    ] {
        let mut c = healthy();
        set(&mut c, BELOW);
        assert_eq!(class_of(&c, 3), Class::Healthy, "at the limit: no failure");
        set(&mut c, ABOVE);
        assert_ne!(class_of(&c, 3), Class::Healthy, "just above: a failure");
    }
}

#[test]
fn sensor_rule_boundaries() {
    let mut c = healthy();
    c.c_dis_chg = 100.0;
    c.c_disrow_peak = ABOVE;
    let d = diagnose(&c, &Evidence::inputs(3), &Thresholds::default()).unwrap();
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(2)));
    c.c_disrow_peak = BELOW;
    assert_eq!(
        class_of(&c, 3),
        Class::Actuator,
        "peak at the limit: not a sensor"
    );
    // A peaking row with moved frequencies is not a sensor failure.
    c.c_disrow_peak = 50.0;
    assert_split_on_f_chg(c, Class::Sensor);
}

#[test]
fn actuator_and_structural_split_on_f_chg() {
    let mut c = healthy();
    c.b_dis_chg = 1e3;
    assert_split_on_f_chg(c, Class::Actuator);
}

/// With f_chg at its limit `c` is a failure of class `unmoved`, and just above it structural
/// damage.
fn assert_split_on_f_chg(mut c: Coefficients, unmoved: Class) {
    c.f_chg = BELOW;
    assert_eq!(class_of(&c, 3), unmoved);
    c.f_chg = ABOVE;
    assert_eq!(class_of(&c, 3), Class::Structural);
}

#[test]
fn single_input_dead_actuator_boundaries() {
    let mut c = healthy();
    c.a_dis_chg = 1e3;
    c.f_chg = 50.0;
    c.n_cc = 1e-2;
    assert_eq!(
        class_of(&c, 1),
        Class::Structural,
        "n_cc at the limit is not small"
    );
    c.n_cc = 1e-2 * (1.0 - 1e-12);
    assert_eq!(class_of(&c, 1), Class::Actuator);
    assert_eq!(
        class_of(&c, 3),
        Class::Structural,
        "the n_cc rule is for one input only"
    );
    // Relative form: n_cc / n_cc_healthy against 1e-2.
    c.n_cc = 0.5;
    c.n_cc_healthy = Some(50.0);
    assert_eq!(class_of(&c, 1), Class::Structural, "ratio exactly 1e-2");
    c.n_cc = 0.49;
    assert_eq!(class_of(&c, 1), Class::Actuator);
    let d = diagnose(&c, &Evidence::inputs(1), &Thresholds::default()).unwrap();
    assert_eq!(
        d.detail.as_deref(),
        Some("dead (the only actuator applies no force)")
    );
}

#[test]
fn details_come_from_the_gains() {
    let mut c = healthy();
    c.c_dis_chg = 100.0;
    c.c_disrow_peak = 40.0;
    let mut e = Evidence::inputs(3);
    e.output_gains = vec![1.0, 1.0, 0.02, 1.0];
    let d = diagnose(&c, &e, &Thresholds::default()).unwrap();
    assert_eq!(
        d.detail.as_deref(),
        Some("dead (response 2.0 % of healthy)")
    );
    e.output_gains[2] = 0.2;
    let d = diagnose(&c, &e, &Thresholds::default()).unwrap();
    assert_eq!(d.detail.as_deref(), Some("damaged (gain 0.20)"));
    let mut c = healthy();
    c.b_dis_chg = 1e3;
    e.input_gains = vec![1.0, 0.001, 1.02];
    let d = diagnose(&c, &e, &Thresholds::default()).unwrap();
    assert_eq!(
        d.detail.as_deref(),
        Some("actuator 2 dead (response 0.1 % of healthy)")
    );
    e.input_gains = vec![1.0, 1.0, 2.0];
    let d = diagnose(&c, &e, &Thresholds::default()).unwrap();
    assert_eq!(d.detail.as_deref(), Some("actuator 3 damaged (gain 2.00)"));
}

#[test]
fn the_trace_names_values_and_limits() {
    let mut c = healthy();
    c.a_dis_chg = 2.56e3;
    c.f_chg = 78.3;
    let d = diagnose(&c, &Evidence::inputs(3), &Thresholds::default()).unwrap();
    assert_eq!(d.class, Class::Structural);
    let text = d.trace.join("\n");
    assert!(text.contains("A_dis_chg = 2.560e3 > 1.000e1"), "{text}");
    assert!(text.contains("f_chg = 7.830e1 > 1.000e1"), "{text}");
}

#[test]
fn thresholds_from_toml_are_validated() {
    let t = Thresholds::from_toml_str("f_chg = 5.0\n").unwrap();
    assert_eq!(t.f_chg, 5.0);
    assert_eq!(t.a_dis_chg, 10.0);
    let e = Thresholds::from_toml_str("f_chang = 5.0\n").unwrap_err();
    assert!(e.to_string().contains("f_chang"), "{e}");
    let e = Thresholds::from_toml_str("n_cc = -1.0\n").unwrap_err();
    assert!(e.to_string().contains("n_cc is -1"), "{e}");
}

#[test]
fn bad_coefficients_are_errors_not_verdicts() {
    let mut c = healthy();
    c.f_chg = f64::NAN;
    assert!(matches!(
        diagnose(&c, &Evidence::inputs(3), &Thresholds::default()),
        Err(ExpertError::Vocab(VocabError::Coefficient { name: "f_chg", value })) if value.is_nan()
    ));
    assert!(matches!(
        diagnose(&healthy(), &Evidence::inputs(0), &Thresholds::default()),
        Err(ExpertError::Vocab(VocabError::NoInputs))
    ));
    let parsed = Coefficients::from_json_str(
        r#"{"a_dis_chg": 1.09, "b_dis_chg": 1.23, "c_dis_chg": 1.17, "n_cc": 11.8,
            "c_disrow_peak": 1.0, "f_chg": 1.07, "c_disrow_peak_row": 1}"#,
    )
    .unwrap();
    assert_eq!(parsed.c_disrow_peak_row, Some(0));
    assert!(Coefficients::from_json_str(r#"{"a_dis_chg": 1.0}"#).is_err());
    assert!(Coefficients::from_json_str(r#"{"a_dis_chg": 1, "b_dis_chg": 1, "c_dis_chg": 1, "n_cc": 1, "c_disrow_peak": 1, "f_chg": 1, "extra": 2}"#).is_err());
}

#[test]
fn rule_tests_report_each_comparison_on_both_sides_of_its_limit() {
    use fdi_expert::RuleTests;
    let t = Thresholds::default();
    let mut c = healthy();
    c.a_dis_chg = ABOVE;
    c.n_cc_healthy = Some(12.0);
    let tests = RuleTests::new(&c, &Evidence::inputs(3), &t, fdi_expert::Rules::Paper);
    assert!(tests.a_dis_chg.exceeded);
    assert_eq!(tests.a_dis_chg.to_string(), "A_dis_chg = 1.000e1 > 1.000e1");
    assert!(!tests.b_dis_chg.exceeded);
    assert_eq!(
        tests.b_dis_chg.to_string(),
        "B_dis_chg = 1.000e0 <= 1.000e1"
    );
    // n_cc fires below its limit, and uses the healthy ratio when the healthy value is known.
    assert_eq!(tests.n_cc.name, "n_cc / n_cc_healthy");
    assert_eq!(tests.n_cc.value, 1.0);
    assert!(!tests.n_cc.exceeded);
    c.n_cc = 0.5 * t.n_cc_relative * 12.0;
    let tests = RuleTests::new(&c, &Evidence::inputs(3), &t, fdi_expert::Rules::Paper);
    assert!(tests.n_cc.exceeded);
    assert!(tests.n_cc.to_string().contains(" < "));
    c.n_cc_healthy = None;
    c.n_cc = t.n_cc;
    let tests = RuleTests::new(&c, &Evidence::inputs(3), &t, fdi_expert::Rules::Paper);
    assert_eq!(tests.n_cc.name, "n_cc");
    assert!(!tests.n_cc.exceeded, "at the limit: not below it");
    let names: Vec<&str> = tests.all().iter().map(|r| r.name).collect();
    assert_eq!(
        names,
        [
            "A_dis_chg",
            "B_dis_chg",
            "C_dis_chg",
            "C_disrow_peak",
            "f_chg",
            "n_cc"
        ]
    );
}
