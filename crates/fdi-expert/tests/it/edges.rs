//! The edges of every limit the rules and the details use, the settings' checks and parsing:
//! each test sits on a limit or on the one side of it a plausible mistake would move.

use fdi_expert::{Class, Coefficients, Diagnosis, Evidence, ExpertError, Rules, Thresholds};

use crate::common::{evidence, frequencies_moved, healthy};

fn run(rules: Rules, c: &Coefficients, e: &Evidence) -> Diagnosis {
    rules.diagnose(c, e, &Thresholds::default()).unwrap()
}

/// The dynamics moved: frequencies and misfit beyond their limits.
fn moved() -> Coefficients {
    frequencies_moved(100.0, 100.0)
}

/// The detail the paper's actuator branch gives inputs of these gains, B alone changed.
fn actuator_detail(gains: &[f64]) -> Option<String> {
    let mut c = healthy();
    c.b_dis_chg = 1e3;
    let e = Evidence {
        input_gains: gains.to_vec(),
        ..Evidence::inputs(gains.len())
    };
    run(Rules::Paper, &c, &e).detail
}

#[test]
fn rule_names_parse_and_print_back() {
    for rules in [Rules::Paper, Rules::Improved] {
        assert_eq!(rules.to_string().parse::<Rules>().unwrap(), rules);
    }
    assert_eq!("paper".parse::<Rules>().unwrap(), Rules::Paper);
    assert_eq!("improved".parse::<Rules>().unwrap(), Rules::Improved);
    assert_eq!(Rules::Paper.to_string(), "paper");
    assert_eq!(Rules::Improved.to_string(), "improved");
    let e = "fig6".parse::<Rules>().unwrap_err();
    assert!(
        matches!(&e, ExpertError::UnknownRules { name } if name == "fig6"),
        "{e}"
    );
    assert!(e.to_string().contains("'fig6'"), "{e}");
}

#[test]
fn the_paper_failure_test_fires_on_any_one_matrix() {
    for k in 0..3 {
        let mut c = healthy();
        *[&mut c.a_dis_chg, &mut c.b_dis_chg, &mut c.c_dis_chg][k] = 50.0;
        assert_ne!(
            run(Rules::Paper, &c, &Evidence::inputs(3)).class,
            Class::Healthy,
            "matrix {k}"
        );
    }
}

#[test]
fn negative_coefficients_and_misfits_are_refused_and_zero_is_not() {
    let mut c = healthy();
    c.b_dis_chg = -1.0;
    assert!(
        Rules::Paper
            .diagnose(&c, &Evidence::inputs(3), &Thresholds::default())
            .is_err()
    );
    let mut e = evidence(3);
    e.misfit_chg = Some(-1e-3);
    assert!(
        Rules::Improved
            .diagnose(&healthy(), &e, &Thresholds::default())
            .is_err()
    );
    e.misfit_chg = Some(0.0);
    assert_eq!(run(Rules::Improved, &healthy(), &e).class, Class::Healthy);
}

#[test]
fn a_gain_exactly_at_the_dead_limit_is_damaged_not_dead() {
    let limit = Thresholds::default().dead_gain;
    // A sensor, through the paper's sensor branch.
    let mut c = healthy();
    c.c_dis_chg = 100.0;
    c.c_disrow_peak = 40.0;
    let mut e = Evidence::inputs(3);
    e.output_gains = vec![1.0, limit, 1.0, 1.0];
    let d = run(Rules::Paper, &c, &e);
    assert_eq!(d.detail.as_deref(), Some("damaged (gain 0.10)"));
    // An actuator, named by the rules.
    let mut e = evidence(3);
    e.input_gains[1] = limit;
    e.input_deviations[1] = -90.0;
    let d = run(Rules::Improved, &healthy(), &e);
    assert_eq!(d.class, Class::Actuator);
    assert_eq!(d.detail.as_deref(), Some("actuator 2 damaged (gain 0.10)"));
}

#[test]
fn an_actuator_is_named_from_its_gain_beyond_a_quarter_octave() {
    // The paper's actuator branch names the input whose gain is farthest from 1, once that is
    // more than a factor 2^(1/4) = 1.189.
    let mut c = healthy();
    c.b_dis_chg = 1e3;
    let mut e = Evidence::inputs(3);
    for (gain, named) in [(1.5, true), (1.2, true), (1.18, false), (1.0 / 1.2, true)] {
        e.input_gains = vec![1.0, gain, 1.0];
        let d = run(Rules::Paper, &c, &e);
        assert_eq!(d.class, Class::Actuator);
        assert_eq!(d.detail.is_some(), named, "gain {gain}: {:?}", d.detail);
    }
    // One input is "the actuator", several are numbered.
    let detail = actuator_detail(&[1.5]);
    assert_eq!(detail.as_deref(), Some("the actuator damaged (gain 1.50)"));
}

#[test]
fn huge_gains_switch_to_scientific_notation_at_ten_thousand() {
    for (gain, detail) in [
        (9999.0, "actuator 2 damaged (gain 9999.00)"),
        (1e4, "actuator 2 damaged (gain 1.00e4)"),
    ] {
        assert_eq!(actuator_detail(&[1.0, gain]).as_deref(), Some(detail));
    }
}

#[test]
fn without_a_misfit_the_aligned_matrices_still_decide() {
    // Gains known but no misfit: the coordinate-free evidence is incomplete, so a change of
    // the aligned matrices alone is a failure, as in the paper.
    let mut c = healthy();
    c.a_dis_chg = 1e3;
    let mut e = evidence(3);
    e.misfit_chg = None;
    assert_ne!(run(Rules::Improved, &c, &e).class, Class::Healthy);
    e.misfit_chg = Some(1.0);
    assert_eq!(run(Rules::Improved, &c, &e).class, Class::Healthy);
}

#[test]
fn a_weak_channel_with_moved_dynamics_is_structural_and_a_dead_one_is_not() {
    let mut e = evidence(3);
    e.misfit_chg = Some(50.0);
    // An output at the dead limit (not below it) is not dead: the dynamics decide.
    e.output_gains[2] = Thresholds::default().dead_gain;
    e.output_deviations[2] = -80.0;
    assert_eq!(run(Rules::Improved, &moved(), &e).class, Class::Structural);
    e.output_gains[2] = 0.02;
    let d = run(Rules::Improved, &moved(), &e);
    assert_eq!((d.class, d.sensor), (Class::Sensor, Some(2)));
    // An input at half gain, or at the dead limit, is not dead either.
    for gain in [0.5, Thresholds::default().dead_gain] {
        let mut e = evidence(3);
        e.misfit_chg = Some(50.0);
        e.input_gains[0] = gain;
        e.input_deviations[0] = -40.0;
        assert_eq!(
            run(Rules::Improved, &moved(), &e).class,
            Class::Structural,
            "{gain}"
        );
    }
    let mut e = evidence(3);
    e.misfit_chg = Some(50.0);
    e.input_gains[0] = 0.02;
    e.input_deviations[0] = -40.0;
    assert_eq!(run(Rules::Improved, &moved(), &e).class, Class::Actuator);
}

#[test]
fn one_weak_input_with_clean_markov_parameters_is_an_actuator_whatever_c_says() {
    // A peaking C row would send the paper's branches to a sensor; the gains say actuator 1.
    let mut c = healthy();
    c.c_dis_chg = 80.0;
    c.c_disrow_peak = 40.0;
    let mut e = evidence(3);
    e.input_gains[0] = 0.5;
    e.input_deviations[0] = -40.0;
    let d = run(Rules::Improved, &c, &e);
    assert_eq!(d.class, Class::Actuator);
    assert_eq!(d.detail.as_deref(), Some("actuator 1 damaged (gain 0.50)"));
}

/// One input, dead, and the outputs deviating with it: the dynamics test sees moved
/// frequencies, and only the input's collapse says the data are noise.
fn single_input_case(input_gain: f64) -> Diagnosis {
    let mut c = moved();
    c.n_cc = 6.0; // half the healthy n_cc: the n_cc test alone does not fire
    let mut e = evidence(1);
    e.misfit_chg = Some(50.0);
    e.input_gains[0] = input_gain;
    e.input_deviations[0] = -60.0;
    e.output_deviations[1] = 30.0;
    run(Rules::Improved, &c, &e)
}

#[test]
fn a_collapsed_single_input_is_a_dead_actuator_even_when_the_frequencies_moved() {
    let d = single_input_case(0.05);
    assert_eq!(d.class, Class::Actuator, "{:?}", d.trace);
    assert_eq!(
        d.detail.as_deref(),
        Some("dead (the only actuator applies no force)")
    );
    // At the dead limit, or at half gain, the input still drives the structure.
    assert_eq!(
        single_input_case(Thresholds::default().dead_gain).class,
        Class::Structural
    );
    assert_eq!(single_input_case(0.5).class, Class::Structural);
}

#[test]
fn zero_thresholds_are_refused() {
    let e = Thresholds::from_toml_str("gain_deviation = 0.0\n").unwrap_err();
    assert!(
        matches!(e, ExpertError::Threshold { name: "gain_deviation", value } if value == 0.0),
        "{e}"
    );
    assert!(Thresholds::from_toml_str("clean_misfit = 1e-300\n").is_ok());
}

#[test]
fn toml_errors_give_line_and_column() {
    let place = |text: &str| match Thresholds::from_toml_str(text) {
        Err(ExpertError::Parse(e)) => (e.line, e.column),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        place("f_chg = 5.0\n\nmisfit_chg = \"ten\"\n"),
        (Some(3), Some(14))
    );
    assert_eq!(place("f_chg = 5.0\n  n_cc = [\n").0, Some(2));
}

#[test]
fn thresholds_are_read_from_a_file_and_its_errors_name_it() {
    let dir = std::env::temp_dir().join(format!("fdi-expert-edges-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("thresholds.toml");
    std::fs::write(&path, "f_chg = 4.0\ndead_gain = 0.05\n").unwrap();
    let t = Thresholds::from_file(&path).unwrap();
    assert_eq!((t.f_chg, t.dead_gain, t.a_dis_chg), (4.0, 0.05, 10.0));
    std::fs::write(&path, "f_chg = -4.0\n").unwrap();
    match Thresholds::from_file(&path).unwrap_err() {
        ExpertError::InFile { path: p, error } => {
            assert_eq!(p, path);
            assert!(matches!(
                *error,
                ExpertError::Threshold { name: "f_chg", .. }
            ));
        }
        other => panic!("{other:?}"),
    }
    let absent = dir.join("absent.toml");
    let e = Thresholds::from_file(&absent).unwrap_err();
    assert!(
        matches!(&e, ExpertError::Unreadable { path, .. } if *path == absent),
        "{e}"
    );
    assert!(e.to_string().contains("absent.toml"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_actuator_failure_names_its_input_in_a_field() {
    // The paper's branch: input 2 singled out by its gain; none when no gain stands out.
    let mut c = healthy();
    c.b_dis_chg = 1e3;
    let mut e = Evidence::inputs(3);
    e.input_gains = vec![1.0, 0.01, 1.0];
    let d = run(Rules::Paper, &c, &e);
    assert_eq!(
        (d.class, d.actuator, d.sensor),
        (Class::Actuator, Some(1), None)
    );
    e.input_gains = vec![1.0, 1.0, 1.0];
    assert_eq!(run(Rules::Paper, &c, &e).actuator, None);
    // JSON numbers it from 1, as it does the sensor; a diagnosis without the field reads back.
    let d = Diagnosis {
        actuator: Some(1),
        ..run(Rules::Paper, &c, &e)
    };
    let json = serde_json::to_value(&d).unwrap();
    assert_eq!(json["actuator"], 2);
    let mut old = json.clone();
    old.as_object_mut().unwrap().remove("actuator");
    let back: Diagnosis = serde_json::from_value(old).unwrap();
    assert_eq!(back.actuator, None);
    assert_eq!(serde_json::from_value::<Diagnosis>(json).unwrap(), d);
}
