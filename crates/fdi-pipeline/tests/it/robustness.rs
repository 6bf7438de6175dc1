//! A reduced robustness matrix: on each of the four structures that neither reproduction study
//! models, under one of its conditions, a dead and a half-gain sensor, a dead and a half-gain
//! actuator, a 30 % stiffness loss and a healthy set must be diagnosed as what they are (class,
//! and the failed sensor). `cargo xtask robustness` runs the whole matrix.

use std::path::PathBuf;

use fdi_pipeline::Silent;
use fdi_pipeline::robustness::{self, CaseSpec, Confusion, RobustnessConfig, StructureSettings};

fn config() -> RobustnessConfig {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robustness.toml");
    let mut config = RobustnessConfig::from_file(&path).unwrap();
    // One condition per structure, a different one for each, so every excitation is covered.
    for (k, s) in config.structures.iter_mut().enumerate() {
        let c = s.conditions[k % s.conditions.len()].clone();
        s.conditions = vec![c];
    }
    config
}

/// The cases kept: sensor 1 dead, the last sensor at half gain, actuator 1 at half gain, the
/// last actuator dead, the largest loss and the first healthy set.
fn keep(s: &StructureSettings, c: &CaseSpec) -> bool {
    let largest = s.losses.last().map(|l| format!("loss {l}"));
    c.name == "sensor 1 dead"
        || c.name == "actuator 1 gain 0.5"
        || c.name == "healthy set 1"
        || Some(&c.name) == largest.as_ref()
        || c.name.ends_with("gain 0.5") && c.name.starts_with("sensor") && is_last(s, &c.name)
        || c.name.ends_with("dead") && c.name.starts_with("actuator") && is_last(s, &c.name)
}

/// Whether the case's channel number is the largest of its kind in the structure's model.
fn is_last(s: &StructureSettings, name: &str) -> bool {
    let model = fdi_structure::Model::from_file(&s.model).unwrap();
    let n = if name.starts_with("sensor") {
        model.sensors().len()
    } else {
        model.actuators().len()
    };
    name.split(' ').nth(1) == Some(n.to_string().as_str())
}

#[test]
fn unseen_structures_are_diagnosed_right() {
    let config = config();
    let outcomes = robustness::run(&config, &keep, &Silent).unwrap();
    assert_eq!(
        outcomes.len(),
        4 * 6,
        "six cases on each of four structures"
    );
    for o in &outcomes {
        assert!(
            o.correct,
            "{} / {} / {}: {:?} ({})",
            o.structure, o.condition, o.case.name, o.diagnosis, o.summary
        );
    }
    let confusion = Confusion::of(&outcomes);
    assert_eq!(confusion.correct(), 24);
    assert_eq!(confusion.false_alarms(), 0);
}
