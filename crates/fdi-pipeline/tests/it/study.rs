use std::path::PathBuf;

use fdi_expert::Class;
use fdi_pipeline::Silent;
use fdi_pipeline::study::{self, StudyConfig};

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

#[test]
fn every_scenario_is_classified_as_in_the_paper() {
    let result = study::run(&config(40), 7, &Silent).unwrap();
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
    }
    let healthy = &result.cases[0].report.comparison.coefficients;
    // In-sample bias at N = 40, p = 10: about (N + 1) / (N - p - 2) = 1.46.
    for v in [
        healthy.a_dis_chg,
        healthy.b_dis_chg,
        healthy.c_dis_chg,
        healthy.f_chg,
    ] {
        assert!((v - 1.0).abs() < 1.0, "healthy coefficient {v}");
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
