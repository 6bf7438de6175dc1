//! Faults to inject into a simulation, and their text form (`sensor:1:gain=0.2`, ...).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::change::StructuralChange;
use crate::error::StructureError;

/// A time interval [start, end) in seconds during which a sensor or actuator fault acts.
///
/// Serialised as `[start, end]`. Reading one, like `Window::try_from([start, end])`, refuses
/// non-finite ends, a negative start and an end not after the start
/// ([`StructureError::EmptyWindow`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "[f64; 2]", into = "[f64; 2]")]
pub struct Window {
    /// Start (s), inclusive.
    pub start: f64,
    /// End (s), exclusive.
    pub end: f64,
}

impl Window {
    /// True if time `t` lies in the window.
    pub fn contains(&self, t: f64) -> bool {
        t >= self.start && t < self.end
    }

    /// The samples [first, end) of the window at sample interval `dt`: sample k (at k dt)
    /// belongs to it when start <= k dt < end. The 1e-9 allowance keeps a boundary that falls
    /// on a sample (10.0 s at 1 ms) on that sample despite the rounding of the division.
    pub fn samples(&self, dt: f64) -> (usize, usize) {
        let at = |t: f64| (t / dt - 1e-9).ceil().max(0.0) as usize;
        (at(self.start), at(self.end))
    }
}

impl TryFrom<[f64; 2]> for Window {
    type Error = StructureError;

    /// The window `[start, end)`: both finite, `0 <= start < end`.
    fn try_from([start, end]: [f64; 2]) -> Result<Self, StructureError> {
        if start.is_finite() && end.is_finite() && start >= 0.0 && end > start {
            Ok(Window { start, end })
        } else {
            Err(StructureError::EmptyWindow { start, end })
        }
    }
}

impl From<Window> for [f64; 2] {
    fn from(w: Window) -> Self {
        [w.start, w.end]
    }
}

/// One injected failure. Indices are 0-based; the text form is 1-based.
///
/// Faults compose: a simulation can carry any number of them. Sensor and actuator faults act
/// for the whole test unless given a [`Window`] (text form `...@START-END`, seconds).
///
/// Serialised as its text form ([`Display`](fmt::Display), read back by [`FromStr`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum Fault {
    /// The sensor reads `gain` times the true value (0.2 is an 80 % loss).
    SensorGain {
        /// 0-based output.
        sensor: usize,
        /// Multiplier on the true signal.
        gain: f64,
        /// When it acts (always if `None`).
        window: Option<Window>,
    },
    /// The sensor reads measurement noise only.
    SensorDead {
        /// 0-based output.
        sensor: usize,
        /// When it acts (always if `None`).
        window: Option<Window>,
    },
    /// The actuator applies `gain` times the recorded command.
    ActuatorGain {
        /// 0-based input.
        actuator: usize,
        /// Multiplier on the applied force.
        gain: f64,
        /// When it acts (always if `None`).
        window: Option<Window>,
    },
    /// The actuator applies no force while the command is still recorded.
    ActuatorDead {
        /// 0-based input.
        actuator: usize,
        /// When it acts (always if `None`).
        window: Option<Window>,
    },
    /// The sensor reads the true value plus a constant offset of `bias` times the RMS of its
    /// noise-free healthy response (a zero shift, a loose mounting's static tilt).
    SensorBias {
        /// 0-based output.
        sensor: usize,
        /// Offset, as a fraction of the channel's healthy RMS.
        bias: f64,
        /// When it acts (always if `None`).
        window: Option<Window>,
    },
    /// The sensor's zero drifts: it reads the true value plus `rate` times its healthy RMS per
    /// second, counted from the start of the test or of the window (a warming charge
    /// amplifier, a creeping strain gauge).
    SensorDrift {
        /// 0-based output.
        sensor: usize,
        /// Drift rate, as a fraction of the channel's healthy RMS per second.
        rate: f64,
        /// When it acts (always if `None`).
        window: Option<Window>,
    },
    /// The structure itself changed.
    Structural(StructuralChange),
}

fn window_text(w: &Option<Window>) -> String {
    w.map_or(String::new(), |w| format!("@{}-{}", w.start, w.end))
}

impl Fault {
    /// The fault of sensor `index` (`sensor` true) or actuator `index` (0-based): it reads or
    /// applies `gain` times the true value, or is dead for `None`, during `window` (throughout
    /// for `None`).
    pub fn channel(sensor: bool, index: usize, gain: Option<f64>, window: Option<Window>) -> Self {
        match (sensor, gain) {
            (true, Some(gain)) => Fault::SensorGain {
                sensor: index,
                gain,
                window,
            },
            (false, Some(gain)) => Fault::ActuatorGain {
                actuator: index,
                gain,
                window,
            },
            (true, None) => Fault::SensorDead {
                sensor: index,
                window,
            },
            (false, None) => Fault::ActuatorDead {
                actuator: index,
                window,
            },
        }
    }

    /// True for faults that change the structure (and so its modes).
    pub fn is_structural(&self) -> bool {
        matches!(self, Fault::Structural(_))
    }

    /// The sensor an offset fault (bias or drift) acts on, with its bias, drift rate and window.
    pub(crate) fn offset(&self) -> Option<(usize, f64, f64, Option<Window>)> {
        match *self {
            Fault::SensorBias {
                sensor,
                bias,
                window,
            } => Some((sensor, bias, 0.0, window)),
            Fault::SensorDrift {
                sensor,
                rate,
                window,
            } => Some((sensor, 0.0, rate, window)),
            _ => None,
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (kind, index, gain, window) = match *self {
            Fault::SensorGain {
                sensor,
                gain,
                window,
            } => ("sensor", sensor, Some(gain), window),
            Fault::ActuatorGain {
                actuator,
                gain,
                window,
            } => ("actuator", actuator, Some(gain), window),
            Fault::SensorDead { sensor, window } => ("sensor", sensor, None, window),
            Fault::ActuatorDead { actuator, window } => ("actuator", actuator, None, window),
            Fault::Structural(change) => return write_structural(f, change),
            Fault::SensorBias {
                sensor,
                bias,
                window,
            } => {
                let w = window_text(&window);
                return write!(f, "sensor:{}:bias={bias}{w}", sensor + 1);
            }
            Fault::SensorDrift {
                sensor,
                rate,
                window,
            } => {
                let w = window_text(&window);
                return write!(f, "sensor:{}:drift={rate}{w}", sensor + 1);
            }
        };
        // Sensors and actuators share one form: KIND:N:gain=G or KIND:N:dead, then any window.
        let window = window_text(&window);
        match gain {
            Some(gain) => write!(f, "{kind}:{}:gain={gain}{window}", index + 1),
            None => write!(f, "{kind}:{}:dead{window}", index + 1),
        }
    }
}

/// The text form of a structural change: `element:N:scale=F`, `mass:I,J:scale=F`, ...
fn write_structural(f: &mut fmt::Formatter<'_>, change: StructuralChange) -> fmt::Result {
    match change {
        StructuralChange::Element { index, scale } => {
            write!(f, "element:{}:scale={scale}", index + 1)
        }
        StructuralChange::Mass { index, scale } => write!(f, "mass:{}:scale={scale}", index + 1),
        StructuralChange::Spring { index, scale } => {
            write!(f, "spring:{}:scale={scale}", index + 1)
        }
        StructuralChange::MassEntry { row, col, scale } => {
            write!(f, "mass:{},{}:scale={scale}", row + 1, col + 1)
        }
        StructuralChange::StiffnessEntry { row, col, scale } => {
            write!(f, "stiffness:{},{}:scale={scale}", row + 1, col + 1)
        }
        StructuralChange::AllStiffness { scale } => write!(f, "stiffness:all:scale={scale}"),
    }
}

impl From<Fault> for String {
    fn from(fault: Fault) -> Self {
        fault.to_string()
    }
}

impl TryFrom<String> for Fault {
    type Error = StructureError;

    fn try_from(spec: String) -> Result<Self, StructureError> {
        spec.parse()
    }
}

impl FromStr for Fault {
    type Err = StructureError;

    /// Parses `sensor:I:gain=G`, `sensor:I:dead`, `sensor:I:bias=B`, `sensor:I:drift=R`,
    /// `actuator:J:gain=G`, `actuator:J:dead` (each optionally followed by `@START-END`, a window
    /// in seconds), `mass:I:scale=F`, `spring:I:scale=F`, `element:I:scale=F`,
    /// `mass:I,J:scale=F`, `stiffness:I,J:scale=F` or `stiffness:all:scale=F` (1-based
    /// indices).
    fn from_str(spec: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = spec.trim().split(':').collect();
        let [kind, index, action] = parts[..] else {
            return Err(invalid_fault(
                spec,
                "expected KIND:INDEX:ACTION, e.g. sensor:1:gain=0.2",
            ));
        };
        let (action, window) = split_window(spec, action)?;
        if window.is_some() && !matches!(kind.trim(), "sensor" | "actuator") {
            return Err(invalid_fault(
                spec,
                "only sensor and actuator faults take a time window",
            ));
        }
        let p = FaultParts { spec, action };
        match kind.trim() {
            "sensor" | "actuator" => p.channel(kind.trim() == "sensor", index, window),
            "mass" => p.mass(index),
            "spring" => Ok(Fault::Structural(StructuralChange::Spring {
                index: p.one_based(index)?,
                scale: p.value("scale")?,
            })),
            "element" => Ok(Fault::Structural(StructuralChange::Element {
                index: p.one_based(index)?,
                scale: p.value("scale")?,
            })),
            "stiffness" => p.stiffness_entry(index),
            other => Err(p.fail(&format!(
                "unknown kind '{other}' (sensor, actuator, mass, spring, element, stiffness)"
            ))),
        }
    }
}

/// The error for a fault spec, which always quotes the whole spec.
fn invalid_fault(spec: &str, reason: &str) -> StructureError {
    StructureError::InvalidFault {
        spec: spec.to_string(),
        reason: reason.to_string(),
    }
}

/// Splits `ACTION@START-END` into the action and its window (`None` without `@`).
fn split_window<'a>(
    spec: &str,
    action: &'a str,
) -> Result<(&'a str, Option<Window>), StructureError> {
    let Some((a, w)) = action.split_once('@') else {
        return Ok((action, None));
    };
    let bad = || invalid_fault(spec, "a window is @START-END in seconds, e.g. @10-12.5");
    let (start, end) = w.split_once('-').ok_or_else(bad)?;
    let start: f64 = start.trim().parse().map_err(|_| bad())?;
    let end: f64 = end.trim().parse().map_err(|_| bad())?;
    let window = Window::try_from([start, end]).map_err(|_| bad())?;
    Ok((a, Some(window)))
}

/// The whole spec (for error messages) and its action with any window removed.
struct FaultParts<'a> {
    spec: &'a str,
    action: &'a str,
}

impl FaultParts<'_> {
    /// The error for this spec.
    fn fail(&self, reason: &str) -> StructureError {
        invalid_fault(self.spec, reason)
    }

    /// A 1-based index in the text, returned 0-based.
    fn one_based(&self, text: &str) -> Result<usize, StructureError> {
        match text.trim().parse::<usize>() {
            Ok(0) => Err(self.fail("indices start at 1")),
            Ok(i) => Ok(i - 1),
            Err(_) => Err(self.fail(&format!("'{text}' is not a positive index"))),
        }
    }

    /// The finite number of an action `KEY=VALUE`.
    fn value(&self, key: &str) -> Result<f64, StructureError> {
        let action = self.action;
        let Some(text) = action.strip_prefix(key).and_then(|t| t.strip_prefix('=')) else {
            return Err(self.fail(&format!("expected {key}=VALUE, found '{action}'")));
        };
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.fail(&format!("'{text}' is not a finite number"))),
        }
    }

    /// A matrix entry `ROW,COL` (0-based), or `None` for a single index.
    fn pair(&self, text: &str) -> Result<Option<(usize, usize)>, StructureError> {
        match text.split_once(',') {
            None => Ok(None),
            Some((i, j)) => Ok(Some((self.one_based(i)?, self.one_based(j)?))),
        }
    }

    /// A sensor or actuator fault: `dead` or `gain=G`.
    fn channel(
        &self,
        sensor: bool,
        index: &str,
        window: Option<Window>,
    ) -> Result<Fault, StructureError> {
        let i = self.one_based(index)?;
        let action = self.action.trim();
        if sensor && action.starts_with("bias=") {
            let bias = self.value("bias")?;
            return Ok(Fault::SensorBias {
                sensor: i,
                bias,
                window,
            });
        }
        if sensor && action.starts_with("drift=") {
            let rate = self.value("drift")?;
            return Ok(Fault::SensorDrift {
                sensor: i,
                rate,
                window,
            });
        }
        let gain = match action {
            "dead" => None,
            _ => Some(self.value("gain")?),
        };
        Ok(Fault::channel(sensor, i, gain, window))
    }

    /// A lumped mass `I` or a mass-matrix entry `I,J`.
    fn mass(&self, index: &str) -> Result<Fault, StructureError> {
        let scale = self.value("scale")?;
        Ok(Fault::Structural(match self.pair(index)? {
            Some((row, col)) => StructuralChange::MassEntry { row, col, scale },
            None => StructuralChange::Mass {
                index: self.one_based(index)?,
                scale,
            },
        }))
    }

    /// A stiffness-matrix entry, which has no single-index form.
    fn stiffness_entry(&self, index: &str) -> Result<Fault, StructureError> {
        let scale = self.value("scale")?;
        if index.trim() == "all" {
            return Ok(Fault::Structural(StructuralChange::AllStiffness { scale }));
        }
        let Some((row, col)) = self.pair(index)? else {
            return Err(self.fail("a stiffness entry needs ROW,COL, or 'all'"));
        };
        Ok(Fault::Structural(StructuralChange::StiffnessEntry {
            row,
            col,
            scale,
        }))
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
            "element:12:scale=0.6",
            "actuator:2:dead@10-12.5",
            "sensor:20:gain=0.6@0-1",
            "sensor:2:bias=0.5",
            "sensor:1:drift=-0.02@3-9",
            "stiffness:all:scale=0.99",
        ] {
            let fault: Fault = spec.parse().unwrap();
            assert_eq!(fault.to_string(), spec);
        }
        assert_eq!(
            "sensor:1:gain=0.2".parse::<Fault>().unwrap(),
            Fault::SensorGain {
                sensor: 0,
                gain: 0.2,
                window: None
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
            "actuator:1:dead@5",
            "actuator:1:dead@5-3",
            "mass:1:scale=0.5@1-2",
            "actuator:1:bias=0.5",
            "sensor:1:bias=inf",
            "stiffness:every:scale=0.9",
            "stiffness:all:scale=0.9@1-2",
            "",
        ] {
            let err = spec.parse::<Fault>().unwrap_err();
            assert!(err.to_string().contains("invalid fault"), "{spec}: {err}");
        }
    }

    #[test]
    fn a_window_holds_the_samples_whose_time_lies_in_it() {
        // Boundaries on samples, after a division that rounds: 10 s / 1 ms = 9999.999...
        let w = Window {
            start: 10.0,
            end: 12.5,
        };
        assert_eq!(w.samples(0.001), (10000, 12500));
        // Between samples: 0, 0.02 and 0.04 s lie in [0, 0.05).
        let w = Window {
            start: 0.0,
            end: 0.05,
        };
        assert_eq!(w.samples(0.02), (0, 3));
        for k in 0..6 {
            let (a, b) = w.samples(0.02);
            assert_eq!(
                (a..b).contains(&k),
                w.contains(k as f64 * 0.02),
                "sample {k}"
            );
        }
    }
}
