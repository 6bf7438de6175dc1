use std::path::PathBuf;

use fdi_expert::Class;
use fdi_pipeline::Silent;
use fdi_pipeline::study::{self, StudyConfig};
use fdi_structure::Fault;

pub fn config(realizations: usize) -> StudyConfig {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/table2.toml");
    let mut config = StudyConfig::from_file(&path).unwrap();
    config.realizations = realizations;
    config
}

/// What the paper's Table 2 says for each scenario.
fn expected(case: &str) -> Class {
    match case {
        "healthy" => Class::Healthy,
        "sensor_damaged" | "sensor_dead" => Class::Sensor,
        "structural" => Class::Structural,
        "actuator_dead" | "actuator_damaged" => Class::Actuator,
        other => panic!("unknown case {other}"),
    }
}

/// The actuator (0-based) the case's fault is on, and its gain (`None`: dead).
fn faulty_actuator(config: &StudyConfig, system: &str, name: &str) -> Option<(usize, Option<f64>)> {
    let case = config
        .cases
        .iter()
        .find(|c| c.system == system && c.name == name)?;
    case.faults.iter().find_map(|f| match f {
        Fault::ActuatorGain { actuator, gain, .. } => Some((*actuator, Some(*gain))),
        Fault::ActuatorDead { actuator, .. } => Some((*actuator, None)),
        _ => None,
    })
}

/// Checks the actuator named and what the detail says of it against the fault: "dead" for a
/// dead one, its gain within 10 % for a damaged one (both Table 2 gains of 2 read "2.00", to
/// the detail's two decimals). The gains rotated among the inputs make the dead actuator read
/// "damaged (gain 1.00)", which the name alone would not show.
fn check_actuator(config: &StudyConfig, case: &study::CaseResult) {
    let d = &case.report.diagnosis;
    let label = format!("{} {}: {:?}", case.system, case.case, d.detail);
    let Some((actuator, gain)) = faulty_actuator(config, &case.system, &case.case) else {
        panic!("{label}: no actuator fault in the case");
    };
    assert_eq!(d.actuator, Some(actuator), "{label}");
    let detail = d.detail.as_deref().unwrap_or_default();
    match gain {
        None => assert!(detail.contains(" dead "), "{label}"),
        Some(g) => {
            let reported: f64 = detail
                .split("(gain ")
                .nth(1)
                .and_then(|t| t.trim_end_matches(')').parse().ok())
                .unwrap_or(f64::NAN);
            assert!((reported / g - 1.0).abs() < 0.1, "{label}: gain {g}");
        }
    }
}

#[test]
fn every_scenario_is_classified_as_in_the_paper() {
    let config = config(40);
    let result = study::run(&config, 7, &Silent).unwrap();
    assert_eq!(result.cases.len(), 11);
    assert_eq!(result.realizations, 40 * 13);
    for case in &result.cases {
        let d = &case.report.diagnosis;
        assert_eq!(
            d.class,
            expected(&case.case),
            "{} {}: {:?}",
            case.system,
            case.case,
            d.trace
        );
        if d.class == Class::Sensor {
            assert_eq!(
                d.sensor,
                Some(0),
                "{} {}: the fault is on sensor 1",
                case.system,
                case.case
            );
        }
        if d.class == Class::Actuator {
            check_actuator(&config, case);
        }
    }
    // The study scores healthy realizations in-sample (the paper's statistics), so its healthy
    // coefficients sit near the Gaussian in-sample bias (N + 1) / (N - p - 2) of a slot with p
    // variables: 1.464 for the A and C rows and B columns (p = n = 10), 1.108 for a frequency
    // (p = 1). Over 40 seeds at N = 40 they measured b 1.52 +- 0.13, c 1.51 +- 0.14, f 1.13 +-
    // 0.18, and a 1.77 +- 0.21: the A rows are heavy-tailed (Mardia kurtosis 124-163 against 117
    // for Gaussian rows), which random splits of the pooled realizations put at +0.22 above the
    // model. The bands are 3 standard deviations of the seed-to-seed spread.
    let healthy = &result.cases[0].report.comparison.coefficients;
    let (a_model, f_model) = (in_sample_bias(40, 10), in_sample_bias(40, 1));
    for (name, v, centre, band) in [
        ("a_dis_chg", healthy.a_dis_chg, a_model + 0.22, 0.65),
        ("b_dis_chg", healthy.b_dis_chg, a_model, 0.45),
        ("c_dis_chg", healthy.c_dis_chg, a_model, 0.45),
        ("f_chg", healthy.f_chg, f_model, 0.55),
    ] {
        assert!(
            (v - centre).abs() < band,
            "healthy {name} {v}, expected {centre:.3} +- {band}"
        );
    }
}

/// The mean in-sample discordance of a new Gaussian observation over that of the healthy ones,
/// for a slot of `p` variables estimated from `n` realizations.
fn in_sample_bias(n: usize, p: usize) -> f64 {
    (n as f64 + 1.0) / (n as f64 - p as f64 - 2.0)
}

/// With the healthy realizations scored leave-one-out (the robust statistics) healthy and
/// current realizations are on the same footing, and the healthy coefficients sit at 1: over
/// 40 seeds at N = 40, a 1.02 +- 0.09, b 1.01-1.06 +- 0.08, c 1.02-1.07 +- 0.07, f 1.01 +- 0.16
/// (all 40 within the bands below, which are 3.5-4 standard deviations).
#[test]
fn healthy_coefficients_are_near_one_with_the_robust_statistics() {
    let mut config = config(40);
    config.pipeline.statistics = fdi_outlier::StatsParams::robust();
    config
        .cases
        .retain(|c| c.system == "multi" && c.name == "healthy");
    for seed in [7, 11] {
        let result = study::run(&config, seed, &Silent).unwrap();
        let report = &result.cases[0].report;
        assert_eq!(report.diagnosis.class, Class::Healthy, "seed {seed}");
        let c = &report.comparison.coefficients;
        for (name, v, band) in [
            ("a_dis_chg", c.a_dis_chg, 0.3),
            ("b_dis_chg", c.b_dis_chg, 0.3),
            ("c_dis_chg", c.c_dis_chg, 0.3),
            ("f_chg", c.f_chg, 0.5),
        ] {
            assert!((v - 1.0).abs() < band, "seed {seed}: healthy {name} {v}");
        }
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let mut config = config(12);
    config
        .cases
        .retain(|c| c.system == "multi" && (c.name == "healthy" || c.name == "structural"));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let result = pool.install(|| study::run(&config, 3, &Silent).unwrap());
        serde_json::to_string(&result.cases).unwrap()
    };
    let (one, two) = (run(1), run(2));
    assert!(one == two, "the study differs between 1 and 2 threads");
}

#[test]
fn table4_analogues_are_classified_as_in_the_paper() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/table4.toml");
    let mut config = StudyConfig::from_file(&path).unwrap();
    config.realizations = 25;
    let result = study::run(&config, 2, &Silent).unwrap();
    let expected = [
        ("frame", "healthy", Class::Healthy, None),
        ("frame", "structurally_damaged", Class::Structural, None),
        ("frame", "sensor_damaged", Class::Sensor, Some(19)),
        ("truss", "healthy", Class::Healthy, None),
        ("truss", "actuator_damaged", Class::Actuator, None),
    ];
    assert_eq!(result.cases.len(), expected.len());
    for (case, (system, name, class, sensor)) in result.cases.iter().zip(expected) {
        assert_eq!((case.system.as_str(), case.case.as_str()), (system, name));
        let d = &case.report.diagnosis;
        assert_eq!(d.class, class, "{system} {name}: {:?}", d.trace);
        assert_eq!(d.sensor, sensor, "{system} {name}");
    }
}

/// On the truss, now and then one realization's alignment is conditioned fifty to five hundred
/// times worse than its peers', and its discordances alone carried the mean of a healthy set
/// past the paper's threshold (an actuator diagnosis at seeds 6 and 7 with the paper's rules).
/// Set aside, with a warning, those realizations leave the healthy checks healthy.
#[test]
fn outlying_alignments_do_not_raise_false_alarms() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/table4.toml");
    let mut config = StudyConfig::from_file(&path).unwrap();
    config.set_rules(fdi_expert::Rules::Paper);
    config
        .cases
        .retain(|c| c.system == "truss" && c.name == "healthy");
    for seed in [6, 7] {
        let result = study::run(&config, seed, &Silent).unwrap();
        let report = &result.cases[0].report;
        assert_eq!(
            report.diagnosis.class,
            Class::Healthy,
            "seed {seed}: {:?}",
            report.diagnosis.trace
        );
        assert!(
            report
                .warnings
                .iter()
                .any(|w| w.contains("were left out of the statistics")),
            "seed {seed}: {:?}",
            report.warnings
        );
    }
}
