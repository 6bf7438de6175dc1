//! The pooled points: every site of a fault type is taken in turn, and each current set's
//! fault is injected at its own site.

use fdi_structure::{Fault, Model, StructuralChange};

use super::{DetectabilityConfig, Family, SPREAD, current_case, describe_sites, points};
use crate::robustness::Truth;

fn fixtures() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

#[test]
fn sites_are_named_by_kind_and_number() {
    assert_eq!(describe_sites(&["sensor 3"]), "sensor 3");
    assert_eq!(
        describe_sites(&["sensor 1", "sensor 2", "sensor 3"]),
        "sensors 1-3"
    );
    assert_eq!(
        describe_sites(&["actuator 1", "actuator 2"]),
        "actuators 1, 2"
    );
    assert_eq!(
        describe_sites(&["spring 2", "spring 4", "spring 6"]),
        "springs 2, 4, 6"
    );
    assert_eq!(
        describe_sites(&["element 1", "spring 4"]),
        "element 1, spring 4"
    );
    assert_eq!(describe_sites(&["3x noise", "half"]), "3x noise, half");
}

#[test]
fn every_channel_and_loss_place_is_a_site_and_each_set_is_faulted_at_its_own() {
    let (config, matrix) =
        DetectabilityConfig::from_file(&fixtures().join("detectability.toml")).unwrap();
    for s in &matrix.structures {
        let model = Model::from_file(&s.model).unwrap();
        let all = points(&config, s, &model);
        let of = |family| all.iter().filter(move |p| p.family == family);
        // One point per severity, each holding every site of its kind.
        assert_eq!(of(Family::Stiffness).count(), config.losses.len());
        assert_eq!(of(Family::SensorGain).count(), config.gains.len());
        assert_eq!(of(Family::SensorBias).count(), config.offsets.len());
        let sensors = model.sensors().len();
        for p in of(Family::SensorGain).chain(of(Family::SensorDrift)) {
            let truths: Vec<Truth> = p.sites.iter().map(|s| s.truth).collect();
            assert_eq!(truths, (0..sensors).map(Truth::Sensor).collect::<Vec<_>>());
        }
        for p in of(Family::ActuatorGain) {
            assert_eq!(p.sites.len(), model.actuators().len());
            assert!(
                p.sites
                    .iter()
                    .all(|s| matches!(s.truth, Truth::Actuator(_)))
            );
        }
        let params = crate::robustness::simulation(&model, s, &s.conditions[0], &matrix).unwrap();
        for p in of(Family::Stiffness) {
            assert_eq!(p.sites.len(), s.losses.len());
            for (k, site) in p.sites.iter().enumerate() {
                // Set k (and k + sites) takes site k.
                assert_eq!(p.site(k + p.sites.len()), site);
                let case = current_case(p, site, s, &params, 1.0, 5);
                let (Fault::Structural(wanted), [Fault::Structural(got)]) =
                    (s.losses[k], case.faults.as_slice())
                else {
                    unreachable!("{:?} for the loss {:?}", case.faults, s.losses[k])
                };
                assert_eq!(super::place_of(got), super::place_of(&wanted));
                assert!((scale_of(got) - (1.0 - p.severity)).abs() < 1e-15);
            }
        }
        for p in of(Family::SensorBias).chain(of(Family::SensorGain)) {
            for (k, site) in p.sites.iter().enumerate() {
                let case = current_case(p, site, s, &params, 1.0, 5);
                let sensor = match case.faults.as_slice() {
                    [Fault::SensorBias { sensor, .. }]
                    | [Fault::SensorGain { sensor, .. }]
                    | [Fault::SensorDead { sensor, .. }] => *sensor,
                    other => unreachable!("{other:?}"),
                };
                assert_eq!(sensor, k);
            }
        }
    }
}

fn scale_of(c: &StructuralChange) -> f64 {
    match *c {
        StructuralChange::Spring { scale, .. }
        | StructuralChange::Element { scale, .. }
        | StructuralChange::Mass { scale, .. }
        | StructuralChange::MassEntry { scale, .. }
        | StructuralChange::StiffnessEntry { scale, .. }
        | StructuralChange::AllStiffness { scale } => scale,
    }
}

#[test]
fn severities_are_the_losses_of_gain_and_the_spread_cases_their_drifts_and_amplitude() {
    let (config, matrix) =
        DetectabilityConfig::from_file(&fixtures().join("detectability.toml")).unwrap();
    let s = &matrix.structures[0];
    let model = Model::from_file(&s.model).unwrap();
    let params = crate::robustness::simulation(&model, s, &s.conditions[0], &matrix).unwrap();
    let all = points(&config, s, &model);
    // Gains 0.995 ... 0 are losses of 0.5 % ... 100 %, exact to the digits written.
    let gains: Vec<f64> = all
        .iter()
        .filter(|p| p.family == Family::SensorGain)
        .map(|p| p.severity)
        .collect();
    let wanted: Vec<f64> = config.gains.iter().map(|g| 1.0 - g).collect();
    assert_eq!(gains.len(), wanted.len());
    for (got, want) in gains.iter().zip(&wanted) {
        assert!((got - want).abs() < 1e-9, "{gains:?}");
    }
    assert_eq!(gains[0], 0.005);
    // Against the spread baseline: every stiffness 0.6 of the spread up (inside), 3 times it
    // (outside), and the amplitude at F^-0.75.
    let spread = config.temperature_spread.unwrap();
    let factor = config.amplitude_spread.unwrap();
    let case = |name: &str| {
        let p = all.iter().find(|p| p.place == name).unwrap();
        (p.severity, current_case(p, &p.sites[0], s, &params, 1.0, 5))
    };
    for (name, drift) in [(SPREAD[0], 0.6 * spread), (SPREAD[1], 3.0 * spread)] {
        let (severity, c) = case(name);
        assert!((severity - drift).abs() < 1e-15);
        assert_eq!(c.amplitude, 1.0);
        let [Fault::Structural(StructuralChange::AllStiffness { scale })] = c.faults.as_slice()
        else {
            unreachable!("{:?}", c.faults)
        };
        assert!((scale - (1.0 + drift)).abs() < 1e-15);
    }
    let (severity, c) = case(SPREAD[2]);
    assert!((severity - 1.0 / factor.powf(0.75)).abs() < 1e-15);
    assert!(c.faults.is_empty());
    assert!((c.amplitude - severity).abs() < 1e-15);
}
