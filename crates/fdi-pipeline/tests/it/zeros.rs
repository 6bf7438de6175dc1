//! A biased or drifting sensor: invisible to the Markov parameters, found by the zero test.

use fdi_expert::Class;
use fdi_pipeline::{Pipeline, PipelineConfig, Silent, SimulatedSource};
use fdi_structure::Simulator;

fn simulator(faults: &[&str]) -> Simulator {
    crate::common::five_dof_with(faults, 31)
}

#[test]
fn a_biased_or_drifting_sensor_is_named_and_a_healthy_one_is_not() {
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    let healthy = simulator(&[]);
    let baseline = pipeline
        .baseline(&SimulatedSource::new(&healthy, 0, 20), &Silent)
        .unwrap();
    // The same streams with and without the offset: only the zero differs.
    for spec in ["sensor:3:bias=1", "sensor:3:drift=0.025"] {
        let faulty = simulator(&[spec]);
        let report = pipeline
            .diagnose(&baseline, &SimulatedSource::new(&faulty, 100, 5), &Silent)
            .unwrap();
        let d = &report.diagnosis;
        assert_eq!(
            (d.class, d.sensor),
            (Class::Sensor, Some(2)),
            "{spec}: {:?}",
            d.trace
        );
        assert!(
            d.detail.as_deref().unwrap().starts_with("offset"),
            "{spec}: {:?}",
            d.detail
        );
        let offsets = &report.evidence.output_offsets;
        assert!(offsets[2].abs() > 10.0, "{spec}: {offsets:?}");
        for i in [0, 1, 3, 4] {
            assert!(
                offsets[i].abs() < 5.0,
                "{spec}: output {}: {offsets:?}",
                i + 1
            );
        }
        let clean = pipeline
            .diagnose(&baseline, &SimulatedSource::new(&healthy, 100, 5), &Silent)
            .unwrap();
        assert_eq!(clean.diagnosis.class, Class::Healthy);
        assert!(clean.evidence.output_offsets.iter().all(|o| o.abs() < 5.0));
    }
}
