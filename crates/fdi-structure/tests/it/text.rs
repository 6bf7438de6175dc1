//! Text forms: excitations and faults as text, windows and faults through serde, and the
//! messages of typed errors.

use faer::Mat;
use fdi_structure::{Direction, Excitation, Fault, StructureError, Subject, Window};
use serde::{Deserialize, Serialize};

/// A fault plan as a configuration file might hold it.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Plan {
    window: Window,
    faults: Vec<Fault>,
}

#[test]
fn windows_and_faults_round_trip_through_toml() {
    let faults = [
        "sensor:1:gain=0.2@0-1.5",
        "actuator:2:dead",
        "stiffness:2,3:scale=0.7",
        "element:12:scale=0.6",
    ];
    let plan = Plan {
        window: Window::try_from([10.0, 12.5]).unwrap(),
        faults: faults.iter().map(|s| s.parse().unwrap()).collect(),
    };
    let text = toml::to_string(&plan).unwrap();
    // A window is its two ends, a fault its text form.
    let read: toml::Table = toml::from_str(&text).unwrap();
    assert_eq!(
        read["window"],
        toml::Value::from(vec![10.0, 12.5]),
        "{text}"
    );
    assert_eq!(read["faults"], toml::Value::from(faults.to_vec()), "{text}");
    assert_eq!(toml::from_str::<Plan>(&text).unwrap(), plan, "{text}");
    // Integer seconds read as well.
    let plan: Plan = toml::from_str("window = [1, 3]\nfaults = []").unwrap();
    assert_eq!(
        plan.window,
        Window {
            start: 1.0,
            end: 3.0
        }
    );
}

#[test]
fn bad_windows_and_faults_are_refused() {
    for [start, end] in [
        [5.0, 3.0],
        [2.0, 2.0],
        [-1.0, 1.0],
        [f64::NAN, 1.0],
        [0.0, f64::INFINITY],
    ] {
        let e = Window::try_from([start, end]).unwrap_err();
        assert!(
            matches!(e, StructureError::EmptyWindow { start: s, end: t }
                if s.total_cmp(&start).is_eq() && t.total_cmp(&end).is_eq()),
            "[{start}, {end}]: {e}"
        );
    }
    // Through serde the reader reports the same error.
    let e = toml::from_str::<Plan>("window = [5.0, 3.0]\nfaults = []").unwrap_err();
    let want = StructureError::EmptyWindow {
        start: 5.0,
        end: 3.0,
    };
    assert!(e.message().contains(&want.to_string()), "{e}");
    let e = toml::from_str::<Plan>("window = [0.0, 1.0]\nfaults = [\"valve:1:dead\"]").unwrap_err();
    assert!(
        e.message().starts_with("invalid fault 'valve:1:dead'"),
        "{e}"
    );
}

#[test]
fn excitations_print_their_text_form() {
    for (excitation, text) in [
        (Excitation::WhiteNoise, "white"),
        (
            Excitation::LowPass {
                cutoff_hz: 12.5,
                order: 4,
            },
            "lowpass:12.5:4",
        ),
        (
            Excitation::Sweep {
                f0_hz: 0.5,
                f1_hz: 20.0,
            },
            "sweep:0.5-20",
        ),
        (Excitation::Impulse { actuator: None }, "impulse"),
        (Excitation::Impulse { actuator: Some(1) }, "impulse:2"),
        (
            Excitation::Impulse {
                actuator: Some(usize::MAX),
            },
            "impulse:18446744073709551616",
        ),
    ] {
        assert_eq!(excitation.to_string(), text);
    }
    // A supplied command has a name but no text form to read back.
    let supplied = Excitation::Supplied(Mat::zeros(3, 1));
    assert_eq!(supplied.to_string(), "supplied");
    let e = "supplied".parse::<Excitation>().unwrap_err();
    assert!(
        matches!(&e, StructureError::UnknownExcitation { text } if text == "supplied"),
        "{e}"
    );
}

#[test]
fn model_errors_keep_their_messages() {
    let cases = [
        (
            StructureError::OutOfRange {
                what: Subject::numbered("mass", 1),
                quantity: None,
                value: -100.0,
                expected: "positive",
            },
            "invalid model: mass 1 is -100; it must be positive",
        ),
        (
            StructureError::OutOfRange {
                what: Subject::numbered("element", 3).named(Some("brace".into())),
                quantity: Some("stiffness"),
                value: 0.0,
                expected: "positive",
            },
            "invalid model: element 3 ('brace') has stiffness 0; it must be positive",
        ),
        (
            StructureError::NoSuchDof {
                what: Subject::numbered("spring", 1),
                node: 2,
                direction: Direction::Ry,
            },
            "invalid model: spring 1 is at node 2 direction ry, which is supported or does not \
             exist",
        ),
        (
            StructureError::UnknownSection {
                what: Subject::numbered("element", 4),
                section: "pipe".into(),
            },
            "invalid model: element 4 uses unknown section 'pipe'",
        ),
        (
            StructureError::FrequencyTooHigh {
                frequency_hz: 1.5e150,
                limit_hz: 1e9,
            },
            "invalid model: a natural frequency of 1.5e150 Hz, above 1e9 Hz: check the masses \
             and stiffnesses for a unit error",
        ),
    ];
    for (e, text) in cases {
        assert_eq!(e.to_string(), text);
    }
}

#[test]
fn simulation_errors_keep_their_messages() {
    let cases = [
        (
            StructureError::UnknownExcitation {
                text: "sine".into(),
            },
            "invalid simulation settings: unknown excitation 'sine' (white, lowpass:F, \
             sweep:F0-F1, impulse or impulse:J)",
        ),
        (
            StructureError::SettingOutOfRange {
                what: "dt",
                value: 0.0,
                expected: "positive",
            },
            "invalid simulation settings: dt must be positive, got 0",
        ),
        (
            StructureError::NonFiniteGain {
                fault: Fault::SensorGain {
                    sensor: 1,
                    gain: f64::NAN,
                    window: None,
                },
            },
            "invalid simulation settings: fault gains, biases and drifts must be finite, got sensor:2:gain=NaN",
        ),
        (
            StructureError::EmptyWindow {
                start: 5.0,
                end: 3.0,
            },
            "window [5, 3] s is empty, negative or not finite",
        ),
    ];
    for (e, text) in cases {
        assert_eq!(e.to_string(), text);
    }
}
