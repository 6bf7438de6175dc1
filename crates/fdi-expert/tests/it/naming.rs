//! Which sensor and which actuator a diagnosis names, for every position: the name must follow
//! the evidence, not a fixed channel.

use fdi_expert::{Class, Coefficients, Evidence, Rules, Thresholds};

use crate::common::healthy;

/// Every gain 1 and on its healthy mean, the misfit as healthy, for `outputs` and `inputs`.
fn quiet(outputs: usize, inputs: usize) -> Evidence {
    Evidence {
        output_gains: vec![1.0; outputs],
        input_gains: vec![1.0; inputs],
        output_deviations: vec![0.2; outputs],
        input_deviations: vec![-0.2; inputs],
        misfit_chg: Some(1.0),
        ..Evidence::inputs(inputs)
    }
}

fn diagnose(rules: Rules, c: &Coefficients, e: &Evidence) -> fdi_expert::Diagnosis {
    rules.diagnose(c, e, &Thresholds::default()).unwrap()
}

#[test]
fn the_improved_rules_name_the_one_deviating_sensor_wherever_it_is() {
    for outputs in [1, 3, 12] {
        for k in 0..outputs {
            let mut e = quiet(outputs, 2);
            e.output_gains[k] = 0.4;
            e.output_deviations[k] = -30.0;
            let d = diagnose(Rules::Improved, &healthy(), &e);
            assert_eq!(
                (d.class, d.sensor, d.actuator),
                (Class::Sensor, Some(k), None),
                "{outputs} outputs, sensor {k}: {:?}",
                d.trace
            );
            // A dead one too.
            e.output_gains[k] = 0.01;
            let d = diagnose(Rules::Improved, &healthy(), &e);
            assert_eq!((d.class, d.sensor), (Class::Sensor, Some(k)));
            assert!(d.detail.unwrap().starts_with("dead"));
        }
    }
}

#[test]
fn the_improved_rules_name_the_one_deviating_actuator_wherever_it_is() {
    for inputs in [2, 3, 5] {
        for j in 0..inputs {
            let mut e = quiet(4, inputs);
            e.input_gains[j] = 0.5;
            e.input_deviations[j] = 25.0;
            let d = diagnose(Rules::Improved, &healthy(), &e);
            assert_eq!(
                (d.class, d.sensor, d.actuator),
                (Class::Actuator, None, Some(j)),
                "{inputs} inputs, actuator {j}: {:?}",
                d.trace
            );
            let detail = d.detail.unwrap();
            assert!(
                detail.starts_with(&format!("actuator {} ", j + 1)),
                "{detail}"
            );
        }
    }
}

#[test]
fn the_papers_rules_name_the_peak_row_of_c_wherever_it_is() {
    // A sensor failure by Table 3: C changed, A and B not, C peaking at one row.
    for k in 0..20 {
        let c = Coefficients {
            c_dis_chg: 500.0,
            c_disrow_peak: 600.0,
            c_disrow_peak_row: Some(k),
            ..healthy()
        };
        let d = diagnose(Rules::Paper, &c, &Evidence::inputs(3));
        assert_eq!(
            (d.class, d.sensor, d.actuator),
            (Class::Sensor, Some(k), None),
            "peak row {k}: {:?}",
            d.trace
        );
    }
}

#[test]
fn a_single_input_system_names_its_only_actuator() {
    // Table 3's single-input actuator branch: B changed, n_cc fell, C and A as healthy.
    let c = Coefficients {
        b_dis_chg: 300.0,
        n_cc: 0.1,
        ..healthy()
    };
    for rules in [Rules::Paper, Rules::Improved] {
        let mut e = quiet(4, 1);
        e.input_gains[0] = 0.01;
        e.input_deviations[0] = -60.0;
        let d = diagnose(rules, &c, &e);
        assert_eq!(
            (d.class, d.actuator),
            (Class::Actuator, Some(0)),
            "{rules}: {:?}",
            d.trace
        );
    }
}
