//! Faults to inject into a simulation, and their text form (`sensor:1:gain=0.2`, ...).

use std::fmt;
use std::str::FromStr;

use crate::error::StructureError;
use crate::model::StructuralChange;

/// One injected failure. Indices are 0-based; the text form is 1-based.
///
/// Faults compose: a simulation can carry any number of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fault {
    /// The sensor reads `gain` times the true value (0.2 is an 80 % loss).
    SensorGain {
        /// 0-based output.
        sensor: usize,
        /// Multiplier on the true signal.
        gain: f64,
    },
    /// The sensor reads measurement noise only.
    SensorDead {
        /// 0-based output.
        sensor: usize,
    },
    /// The actuator applies `gain` times the recorded command.
    ActuatorGain {
        /// 0-based input.
        actuator: usize,
        /// Multiplier on the applied force.
        gain: f64,
    },
    /// The actuator applies no force while the command is still recorded.
    ActuatorDead {
        /// 0-based input.
        actuator: usize,
    },
    /// The structure itself changed.
    Structural(StructuralChange),
}

impl Fault {
    /// True for faults that change the structure (and so its modes).
    pub fn is_structural(&self) -> bool {
        matches!(self, Fault::Structural(_))
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fault::SensorGain { sensor, gain } => write!(f, "sensor:{}:gain={gain}", sensor + 1),
            Fault::SensorDead { sensor } => write!(f, "sensor:{}:dead", sensor + 1),
            Fault::ActuatorGain { actuator, gain } => {
                write!(f, "actuator:{}:gain={gain}", actuator + 1)
            }
            Fault::ActuatorDead { actuator } => write!(f, "actuator:{}:dead", actuator + 1),
            Fault::Structural(StructuralChange::Mass { index, scale }) => {
                write!(f, "mass:{}:scale={scale}", index + 1)
            }
            Fault::Structural(StructuralChange::Spring { index, scale }) => {
                write!(f, "spring:{}:scale={scale}", index + 1)
            }
            Fault::Structural(StructuralChange::MassEntry { row, col, scale }) => {
                write!(f, "mass:{},{}:scale={scale}", row + 1, col + 1)
            }
            Fault::Structural(StructuralChange::StiffnessEntry { row, col, scale }) => {
                write!(f, "stiffness:{},{}:scale={scale}", row + 1, col + 1)
            }
        }
    }
}

impl FromStr for Fault {
    type Err = StructureError;

    /// Parses `sensor:I:gain=G`, `sensor:I:dead`, `actuator:J:gain=G`, `actuator:J:dead`,
    /// `mass:I:scale=F`, `spring:I:scale=F`, `mass:I,J:scale=F` or `stiffness:I,J:scale=F`
    /// (1-based indices).
    fn from_str(spec: &str) -> Result<Self, Self::Err> {
        let fail = |reason: &str| StructureError::InvalidFault {
            spec: spec.to_string(),
            reason: reason.to_string(),
        };
        let parts: Vec<&str> = spec.trim().split(':').collect();
        let [kind, index, action] = parts[..] else {
            return Err(fail("expected KIND:INDEX:ACTION, e.g. sensor:1:gain=0.2"));
        };
        let one_based = |text: &str| -> Result<usize, StructureError> {
            match text.trim().parse::<usize>() {
                Ok(0) => Err(fail("indices start at 1")),
                Ok(i) => Ok(i - 1),
                Err(_) => Err(fail(&format!("'{text}' is not a positive index"))),
            }
        };
        let value = |key: &str| -> Result<f64, StructureError> {
            let Some(text) = action.strip_prefix(key).and_then(|t| t.strip_prefix('=')) else {
                return Err(fail(&format!("expected {key}=VALUE, found '{action}'")));
            };
            match text.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(fail(&format!("'{text}' is not a finite number"))),
            }
        };
        let pair = |text: &str| -> Result<Option<(usize, usize)>, StructureError> {
            match text.split_once(',') {
                None => Ok(None),
                Some((i, j)) => Ok(Some((one_based(i)?, one_based(j)?))),
            }
        };
        match kind.trim() {
            "sensor" | "actuator" => {
                let i = one_based(index)?;
                let sensor = kind.trim() == "sensor";
                match action.trim() {
                    "dead" if sensor => Ok(Fault::SensorDead { sensor: i }),
                    "dead" => Ok(Fault::ActuatorDead { actuator: i }),
                    _ => {
                        let gain = value("gain")?;
                        Ok(if sensor {
                            Fault::SensorGain { sensor: i, gain }
                        } else {
                            Fault::ActuatorGain { actuator: i, gain }
                        })
                    }
                }
            }
            "mass" => {
                let scale = value("scale")?;
                Ok(Fault::Structural(match pair(index)? {
                    Some((row, col)) => StructuralChange::MassEntry { row, col, scale },
                    None => StructuralChange::Mass {
                        index: one_based(index)?,
                        scale,
                    },
                }))
            }
            "spring" => Ok(Fault::Structural(StructuralChange::Spring {
                index: one_based(index)?,
                scale: value("scale")?,
            })),
            "stiffness" => {
                let scale = value("scale")?;
                let Some((row, col)) = pair(index)? else {
                    return Err(fail("a stiffness entry needs ROW,COL"));
                };
                Ok(Fault::Structural(StructuralChange::StiffnessEntry {
                    row,
                    col,
                    scale,
                }))
            }
            other => Err(fail(&format!(
                "unknown kind '{other}' (sensor, actuator, mass, spring, stiffness)"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_parses_and_prints_back() {
        for spec in [
            "sensor:1:gain=0.2",
            "sensor:3:dead",
            "actuator:2:gain=2",
            "actuator:2:dead",
            "mass:4:scale=0.5",
            "spring:2:scale=0.5",
            "mass:1,2:scale=0.9",
            "stiffness:2,3:scale=0.7",
        ] {
            let fault: Fault = spec.parse().unwrap();
            assert_eq!(fault.to_string(), spec);
        }
        assert_eq!(
            "sensor:1:gain=0.2".parse::<Fault>().unwrap(),
            Fault::SensorGain {
                sensor: 0,
                gain: 0.2
            }
        );
    }

    #[test]
    fn malformed_specs_are_rejected_with_a_reason() {
        for spec in [
            "sensor:0:dead",
            "sensor:x:dead",
            "sensor:1",
            "sensor:1:gain=",
            "sensor:1:gain=nan",
            "valve:1:dead",
            "mass:1:dead",
            "stiffness:1:scale=2",
            "",
        ] {
            let err = spec.parse::<Fault>().unwrap_err();
            assert!(err.to_string().contains("invalid fault"), "{spec}: {err}");
        }
    }
}
