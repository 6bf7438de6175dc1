//! Detectability: probability-of-detection curves over fault severity, false-alarm rates on
//! many healthy sets, and operational variability, on the structures of the robustness
//! matrix; each diagnosed with the paper's thresholds and with thresholds calibrated on its
//! baseline to a false-alarm rate.
//!
//! The sweep is described in TOML (`fixtures/detectability.toml`); `cargo xtask
//! detectability` runs it and draws the curves. Every current set is diagnosed once; the
//! second set of thresholds re-reads the same coefficients and evidence, so the two operating
//! points compare the same data.

mod conditions;
mod config;
mod run;
mod stats;

use fdi_structure::{Excitation, Fault, Model, SimulationParams, StructuralChange};
use serde::{Deserialize, Serialize};

pub use conditions::{Condition, ConditionResult, ConditionSweep, ConditionValue, run_conditions};
pub use config::DetectabilityConfig;
pub use run::{StructureResult, run_structure};
pub use stats::{clopper_pearson, clopper_pearson_lower, clopper_pearson_upper, crossing};

use crate::robustness::{StructureSettings, Truth};

/// What a point of the sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// A stiffness loss at one place.
    Stiffness,
    /// One sensor's gain.
    SensorGain,
    /// One actuator's gain.
    ActuatorGain,
    /// A constant offset on one sensor.
    SensorBias,
    /// A zero drift on one sensor.
    SensorDrift,
    /// Healthy data recorded otherwise than the baseline.
    Operational,
    /// Healthy data, or a stiffness drift, against a baseline recorded over a spread of
    /// stiffnesses and amplitudes.
    Spread,
}

impl Family {
    /// True for the families swept over severity, which have POD curves.
    pub fn is_fault_sweep(self) -> bool {
        !matches!(self, Family::Operational | Family::Spread)
    }
}

/// One point: a fault (or an operational change) of given severity, at each of its sites in
/// turn. A POD over the places a fault can take, as MIL-HDBK-1823A pools flaws: one curve per
/// fault type at a fraction of the cost of one per place, whose 90 % level is held by the
/// places together; each place's own count is kept beside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// What it varies.
    pub family: Family,
    /// Where: "springs 2, 4, 6", "sensors 1-6", or the operational change.
    pub place: String,
    /// Loss of stiffness or of gain (fraction); 0 for an operational change.
    pub severity: f64,
    /// The places current set k takes in turn (site k modulo their number, k counted over
    /// every baseline), at least one.
    pub sites: Vec<Site>,
}

/// One place of a point's fault, and the diagnosis it calls for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Site {
    /// "spring 2", "sensor 1", or the operational change.
    pub name: String,
    /// The truth.
    pub truth: Truth,
}

impl Point {
    /// The site current set `k` (counted over every baseline) takes.
    pub fn site(&self, k: usize) -> &Site {
        &self.sites[site_index(k, self.sites.len())]
    }

    /// A point at every one of `sites`, named after them.
    fn at(family: Family, severity: f64, sites: Vec<Site>) -> Self {
        let names: Vec<&str> = sites.iter().map(|s| s.name.as_str()).collect();
        Point {
            family,
            place: describe_sites(&names),
            severity,
            sites,
        }
    }
}

/// The site (of `sites`) that current set `k`, counted over every baseline, takes.
pub(crate) fn site_index(k: usize, sites: usize) -> usize {
    k % sites
}

/// "spring 2" for one site; "springs 2, 4, 6" or "sensors 1-6" for sites of one kind
/// numbered as given; the names joined otherwise.
pub fn describe_sites(names: &[&str]) -> String {
    if let [one] = names {
        return one.to_string();
    }
    let split: Option<Vec<(&str, usize)>> = names
        .iter()
        .map(|n| {
            let (kind, number) = n.rsplit_once(' ')?;
            Some((kind, number.parse().ok()?))
        })
        .collect();
    let Some(split) = split.filter(|v| !v.is_empty() && v.iter().all(|(k, _)| *k == v[0].0)) else {
        return names.join(", ");
    };
    let numbers: Vec<usize> = split.iter().map(|(_, n)| *n).collect();
    let consecutive = numbers.windows(2).all(|w| w[1] == w[0] + 1);
    let listed = if consecutive && numbers.len() > 2 {
        format!("{}-{}", numbers[0], numbers[numbers.len() - 1])
    } else {
        let each: Vec<String> = numbers.iter().map(usize::to_string).collect();
        each.join(", ")
    };
    format!("{}s {listed}", split[0].0)
}

/// The outcome of one point under one set of thresholds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Tally {
    /// Current sets diagnosed.
    pub trials: usize,
    /// Any failure diagnosed.
    pub detected: usize,
    /// The right class (and sensor).
    pub right: usize,
    /// The failure test's score of each set (see [`NullDraw::score`]).
    pub scores: Vec<f64>,
    /// Runs that ended in an error.
    pub errors: usize,
    /// The same counts at each of the point's sites, in their order.
    #[serde(default)]
    pub by_site: Vec<SiteTally>,
}

/// A point's counts at one of its sites.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SiteTally {
    /// Current sets diagnosed.
    pub trials: usize,
    /// Any failure diagnosed.
    pub detected: usize,
    /// The right class (and sensor).
    pub right: usize,
}

/// One point's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// The structure.
    pub structure: String,
    /// The point.
    pub point: Point,
    /// Under each set of thresholds ([`DetectabilityConfig::threshold_labels`]).
    pub tallies: Vec<Tally>,
}

/// A severity-swept fault's curve: where it reaches 90 % detection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// The structure.
    pub structure: String,
    /// Family and place.
    pub family: Family,
    /// See [`Point::place`].
    pub place: String,
    /// Which thresholds ([`DetectabilityConfig::threshold_labels`]).
    pub thresholds: String,
    /// Severities, ascending.
    pub severities: Vec<f64>,
    /// Probability of detection (any failure) at each.
    pub pod: Vec<f64>,
    /// Its 95 % Clopper-Pearson interval.
    pub interval: Vec<[f64; 2]>,
    /// Probability of the right class and place.
    pub right: Vec<f64>,
    /// The severity at which detection reaches 90 % (interpolated; `None`: not in the sweep).
    pub a90: Option<f64>,
    /// The severity at which the one-sided 95 % lower bound of detection reaches 90 %.
    pub a90_95: Option<f64>,
}

/// Builds the curves of a structure's severity sweeps from its point results, one per fault
/// type (its places pooled) and set of thresholds (named by `labels`).
pub fn curves(results: &[PointResult], labels: &[String]) -> Vec<Curve> {
    let mut out = Vec::new();
    let mut keys: Vec<(String, Family, String)> = Vec::new();
    for r in results.iter().filter(|r| r.point.family.is_fault_sweep()) {
        let key = (r.structure.clone(), r.point.family, r.point.place.clone());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    for (structure, family, place) in keys {
        let points: Vec<&PointResult> = results
            .iter()
            .filter(|r| {
                r.structure == structure && r.point.family == family && r.point.place == place
            })
            .collect();
        for (which, label) in labels.iter().enumerate() {
            let tallies: Vec<&Tally> = points.iter().map(|r| &r.tallies[which]).collect();
            let share = |x: usize, n: usize| x as f64 / n.max(1) as f64;
            let severities: Vec<f64> = points.iter().map(|r| r.point.severity).collect();
            let pod: Vec<f64> = tallies
                .iter()
                .map(|t| share(t.detected, t.trials))
                .collect();
            let lower: Vec<f64> = tallies
                .iter()
                .map(|t| clopper_pearson_lower(t.detected, t.trials, 0.95))
                .collect();
            out.push(Curve {
                structure: structure.clone(),
                family,
                place: place.clone(),
                thresholds: label.clone(),
                a90: crossing(&severities, &pod, 0.9),
                a90_95: crossing(&severities, &lower, 0.9),
                interval: tallies
                    .iter()
                    .map(|t| clopper_pearson(t.detected, t.trials))
                    .collect(),
                right: tallies.iter().map(|t| share(t.right, t.trials)).collect(),
                severities,
                pod,
            });
        }
    }
    out
}

/// The points of a structure: the stiffness losses at each of its loss places in turn, every
/// sensor's and every actuator's gain in turn, a bias and a drift on every sensor in turn, each
/// at each severity; then the operational changes and the spread baseline's cases.
pub fn points(config: &DetectabilityConfig, s: &StructureSettings, model: &Model) -> Vec<Point> {
    let mut out = Vec::new();
    let losses: Vec<Site> = s
        .losses
        .iter()
        .filter_map(|loss| match loss {
            Fault::Structural(change) => Some(Site {
                name: place_of(change),
                truth: Truth::Structural,
            }),
            _ => None,
        })
        .collect();
    if !losses.is_empty() {
        for &severity in &config.losses {
            out.push(Point::at(Family::Stiffness, severity, losses.clone()));
        }
    }
    let channel = |sensor: bool, count: usize| -> Vec<Site> {
        (0..count)
            .map(|index| Site {
                name: format!(
                    "{} {}",
                    if sensor { "sensor" } else { "actuator" },
                    index + 1
                ),
                truth: if sensor {
                    Truth::Sensor(index)
                } else {
                    Truth::Actuator(index)
                },
            })
            .collect()
    };
    let sensors = channel(true, model.sensors().len());
    let actuators = channel(false, model.actuators().len());
    for (family, sites) in [
        (Family::SensorGain, &sensors),
        (Family::ActuatorGain, &actuators),
    ] {
        for &gain in config.gains.iter().filter(|_| !sites.is_empty()) {
            // Rounded so that 1 - 0.99 reads 0.01.
            let severity = ((1.0 - gain) * 1e9).round() / 1e9;
            out.push(Point::at(family, severity, sites.clone()));
        }
    }
    for family in [Family::SensorBias, Family::SensorDrift] {
        for &severity in config.offsets.iter().filter(|_| !sensors.is_empty()) {
            out.push(Point::at(family, severity, sensors.clone()));
        }
    }
    let alone = |family, place: &str, severity, truth| {
        Point::at(
            family,
            severity,
            vec![Site {
                name: place.to_string(),
                truth,
            }],
        )
    };
    for change in OPERATIONAL {
        out.push(alone(Family::Operational, change, 0.0, Truth::Healthy));
    }
    if let Some(s) = config.temperature_spread {
        out.push(alone(Family::Spread, SPREAD[0], 0.6 * s, Truth::Healthy));
        out.push(alone(Family::Spread, SPREAD[1], 3.0 * s, Truth::Structural));
    }
    if let Some(f) = config.amplitude_spread {
        out.push(alone(
            Family::Spread,
            SPREAD[2],
            f.powf(-0.75),
            Truth::Healthy,
        ));
    }
    out
}

/// The operational changes: healthy current sets recorded otherwise than the baseline (the
/// healthy sets recorded as the baseline are counted apart).
pub const OPERATIONAL: [&str; 6] = [
    "another excitation band",
    "3x the output noise",
    "half the record length",
    "3 current tests",
    "half the excitation amplitude",
    "twice the excitation amplitude",
];

/// The points against the baseline recorded over a spread: every stiffness raised by 0.6 of
/// the stiffness spread (inside it) and by three times it (outside it, a change of the
/// structure the baseline has never seen; the severity is the drift), and the amplitude at
/// F^-0.75 (inside; the severity is that factor).
pub const SPREAD: [&str; 3] = [
    "stiffness drift inside the spread",
    "stiffness drift outside",
    "amplitude inside the spread",
];

/// The (stiffness scale, amplitude) of the spread baseline's tests, which test k takes in
/// turn (k modulo their number): stiffnesses evenly over [1 - s, 1 + s] (5 levels) and
/// amplitudes geometrically over [1/F, F] (4 levels), each only when spread.
pub(crate) fn spread_conditions(config: &DetectabilityConfig) -> Vec<(f64, f64)> {
    let stiffness: Vec<f64> = match config.temperature_spread {
        Some(s) => (0..5).map(|k| 1.0 + s * (k as f64 / 2.0 - 1.0)).collect(),
        None => vec![1.0],
    };
    let amplitude: Vec<f64> = match config.amplitude_spread {
        Some(f) => (0..4).map(|k| f.powf(2.0 * k as f64 / 3.0 - 1.0)).collect(),
        None => vec![1.0],
    };
    amplitude
        .iter()
        .flat_map(|&a| stiffness.iter().map(move |&s| (s, a)))
        .collect()
}

/// "spring 2", "element 9".
fn place_of(change: &StructuralChange) -> String {
    let text = Fault::Structural(*change).to_string();
    let mut parts = text.split(':');
    match (parts.next(), parts.next()) {
        (Some(kind), Some(index)) => format!("{kind} {index}"),
        _ => text,
    }
}

/// The same change at a new scale.
fn rescaled(change: &StructuralChange, scale: f64) -> StructuralChange {
    use StructuralChange as S;
    match *change {
        S::Mass { index, .. } => S::Mass { index, scale },
        S::Spring { index, .. } => S::Spring { index, scale },
        S::MassEntry { row, col, .. } => S::MassEntry { row, col, scale },
        S::Element { index, .. } => S::Element { index, scale },
        S::StiffnessEntry { row, col, .. } => S::StiffnessEntry { row, col, scale },
        S::AllStiffness { .. } => S::AllStiffness { scale },
    }
}

/// How a point's current sets are simulated.
pub(crate) struct Case {
    /// The faults injected.
    pub faults: Vec<Fault>,
    /// The simulation.
    pub params: SimulationParams,
    /// Tests per current set.
    pub tests: usize,
    /// Factor on the command (the noise keeps its level).
    pub amplitude: f64,
}

/// The faults and simulation of a point's current sets at its site `site`.
pub(crate) fn current_case(
    point: &Point,
    site: &Site,
    s: &StructureSettings,
    params: &SimulationParams,
    band_top: f64,
    tests: usize,
) -> Case {
    let mut params = params.clone();
    let mut tests = tests;
    let mut amplitude = 1.0;
    let record_seconds = params.samples as f64 * params.dt;
    let faults = match point.family {
        Family::Stiffness => s
            .losses
            .iter()
            .filter_map(|f| match f {
                Fault::Structural(c) if place_of(c) == site.name => {
                    Some(Fault::Structural(rescaled(c, 1.0 - point.severity)))
                }
                _ => None,
            })
            .take(1)
            .collect(),
        Family::SensorGain | Family::ActuatorGain => {
            let (sensor, index) = match site.truth {
                Truth::Sensor(i) => (true, i),
                Truth::Actuator(j) => (false, j),
                _ => (true, 0),
            };
            let gain = 1.0 - point.severity;
            vec![Fault::channel(
                sensor,
                index,
                (gain > 0.0).then_some(gain),
                None,
            )]
        }
        Family::SensorBias => vec![Fault::SensorBias {
            sensor: site_sensor(site),
            bias: point.severity,
            window: None,
        }],
        Family::SensorDrift => vec![Fault::SensorDrift {
            sensor: site_sensor(site),
            rate: point.severity / record_seconds,
            window: None,
        }],
        Family::Spread if site.name == SPREAD[2] => {
            amplitude = point.severity;
            Vec::new()
        }
        Family::Spread => vec![Fault::Structural(StructuralChange::AllStiffness {
            scale: 1.0 + point.severity,
        })],
        Family::Operational => {
            let [band, noise, short, few, half, twice] = OPERATIONAL;
            match site.name.as_str() {
                p if p == band => {
                    params.excitation = other_band(&params.excitation, band_top, params.dt)
                }
                p if p == noise => params.noise_level *= 3.0,
                p if p == short => params.samples /= 2,
                p if p == few => tests = tests.min(3),
                p if p == half => amplitude = 0.5,
                p if p == twice => amplitude = 2.0,
                _ => {}
            }
            Vec::new()
        }
    };
    Case {
        faults,
        params,
        tests,
        amplitude,
    }
}

/// The sensor a sensor site's fault is on.
fn site_sensor(site: &Site) -> usize {
    match site.truth {
        Truth::Sensor(i) => i,
        _ => 0,
    }
}

/// Another excitation: white noise for band-limited noise, and for white noise or a sweep
/// noise band-limited to 60 % of the band's top, which leaves the upper modes weakly driven.
fn other_band(e: &Excitation, band_top: f64, dt: f64) -> Excitation {
    match e {
        Excitation::LowPass { .. } => Excitation::WhiteNoise,
        _ => Excitation::LowPass {
            cutoff_hz: (0.6 * band_top).min(0.45 / dt),
            order: 4,
        },
    }
}

/// The top of a structure's band (Hz).
pub(crate) fn band_top(model: &Model, s: &StructureSettings) -> f64 {
    match s.band_hz {
        Some([_, high]) => high,
        None => model
            .modal()
            .ok()
            .and_then(|m| m.natural_frequencies_hz.last().copied())
            .unwrap_or(1.0),
    }
}

#[cfg(test)]
mod tests;
