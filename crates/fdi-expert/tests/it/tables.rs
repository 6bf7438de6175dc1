use std::path::PathBuf;

use fdi_expert::{Class, Coefficients, Evidence, Rules, Thresholds};

fn table(name: &str) -> Vec<csv::StringRecord> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/reference")
        .join(name);
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .collect()
}

fn coefficients(row: &csv::StringRecord, first: usize) -> Coefficients {
    let v = |i: usize| row[first + i].parse::<f64>().unwrap();
    Coefficients {
        a_dis_chg: v(0),
        b_dis_chg: v(1),
        c_dis_chg: v(2),
        n_cc: v(3),
        c_disrow_peak: v(4),
        f_chg: v(5),
        // The tables give no peak row; naming.rs checks the sensor named at every row.
        c_disrow_peak_row: None,
        n_cc_healthy: None,
        f_chg_median: None,
    }
}

fn class(name: &str) -> Class {
    match name {
        "healthy" => Class::Healthy,
        "sensor" => Class::Sensor,
        "actuator" => Class::Actuator,
        "structural" => Class::Structural,
        other => panic!("unknown class {other}"),
    }
}

#[test]
fn every_row_of_table2_is_classified_as_the_paper_says() {
    let rows = table("table2.csv");
    assert_eq!(rows.len(), 11);
    for row in &rows {
        // system,case,six coefficients,paper_diagnosis; the healthy row is the multi-input one.
        let inputs = if &row[0] == "single" { 1 } else { 3 };
        let c = coefficients(row, 2);
        let label = format!("{} {}", &row[0], &row[1]);
        both_rules_agree(&c, inputs, class(&row[8]), &label);
    }
}

#[test]
fn every_row_of_table4_is_classified_as_the_paper_says() {
    for row in &table("table4.csv") {
        // The steel frame has one impulse input, the truss two shakers.
        let inputs = if &row[0] == "actuator_damaged" { 2 } else { 1 };
        both_rules_agree(&coefficients(row, 1), inputs, class(&row[7]), &row[0]);
    }
}

/// Both rule sets give `expected` (which sensor and actuator they name is `naming.rs`'s).
fn both_rules_agree(c: &Coefficients, inputs: usize, expected: Class, label: &str) {
    for rules in [Rules::Paper, Rules::Improved] {
        let d = rules
            .diagnose(c, &Evidence::inputs(inputs), &Thresholds::default())
            .unwrap();
        assert_eq!(d.class, expected, "{rules} {label}: {:?}", d.trace);
    }
}
