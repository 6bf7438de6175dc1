//! The claims of the docs enforced: `--check` of `reproduce-table2` and `reproduce-table4`
//! (every scenario classified as in the paper's table, or an error naming each one that is not)
//! and `cargo xtask verify-claims`, which runs every seed, statistics option and rule set that
//! `docs/reproduction.md` claims, in the release build.

use std::fmt::{self, Write as _};
use std::time::Instant;

use anyhow::{Result, bail};
use fdi_expert::{Class, Diagnosis, Rules};
use fdi_outlier::StatsPreset;
use fdi_pipeline::study::{CaseResult, StudyResult};

use crate::table2::StudyOptions;
use crate::{table2, table4};

/// What a paper's table expects of a case: the class and, for a sensor fault, the sensor
/// (1-based).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Expected {
    pub class: String,
    pub sensor: Option<usize>,
}

impl Expected {
    /// `d` is of the expected class and, if a sensor fault, at the expected sensor.
    pub(crate) fn matches(&self, d: &Diagnosis) -> bool {
        d.class.to_string() == self.class
            && (d.class != Class::Sensor || d.sensor.map(|s| s + 1) == self.sensor)
    }
}

impl fmt::Display for Expected {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.sensor {
            Some(s) => write!(f, "{} {s}", self.class),
            None => f.write_str(&self.class),
        }
    }
}

/// A diagnosis as a table names it: "sensor 3", "structural".
pub(crate) fn class_label(d: &Diagnosis) -> String {
    match d.class {
        Class::Sensor => format!(
            "sensor {}",
            d.sensor.map_or("?".into(), |s| (s + 1).to_string())
        ),
        other => other.to_string(),
    }
}

/// A case the study did not classify as the table does.
#[derive(Debug, Clone)]
pub(crate) struct Miss {
    system: String,
    case: String,
    diagnosed: String,
    expected: Option<Expected>,
}

impl fmt::Display for Miss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {}: diagnosed {}, ",
            self.system, self.case, self.diagnosed
        )?;
        match &self.expected {
            Some(e) => write!(f, "the paper's table says {e}"),
            None => f.write_str("not in the paper's table"),
        }
    }
}

/// The cases of `result` whose diagnosis is not what `expected` gives for them, in order (a
/// case without an expectation is a miss).
pub(crate) fn misses(
    result: &StudyResult,
    expected: impl Fn(&CaseResult) -> Option<Expected>,
) -> Vec<Miss> {
    result
        .cases
        .iter()
        .filter_map(|c| {
            let want = expected(c);
            let d = &c.report.diagnosis;
            (!want.as_ref().is_some_and(|e| e.matches(d))).then(|| Miss {
                system: c.system.clone(),
                case: c.case.clone(),
                diagnosed: class_label(d),
                expected: want,
            })
        })
        .collect()
}

/// `--check`: an error naming every miss of the run `what` (its table, seed and settings), or a
/// line saying that all `cases` are as in the table.
pub(crate) fn enforce(what: &str, cases: usize, misses: &[Miss]) -> Result<()> {
    if misses.is_empty() {
        println!("check passed: {what}: {cases} of {cases} scenarios as in the paper's table");
        return Ok(());
    }
    let mut message = format!(
        "check failed: {what}: {} of {cases} scenarios not as in the paper's table:",
        misses.len()
    );
    for m in misses {
        let _ = write!(message, "\n  {m}");
    }
    bail!(message)
}

/// Table 2 claims: seeds 1-20 with each statistics option and each rule set, 11 of 11.
const TABLE2_SEEDS: std::ops::RangeInclusive<u64> = 1..=20;
/// Table 4 claims: seeds 1-8 with each rule set, 5 of 5.
const TABLE4_SEEDS: std::ops::RangeInclusive<u64> = 1..=8;
const RULES: [Rules; 2] = [Rules::Improved, Rules::Paper];
const STATS: [StatsPreset; 2] = [StatsPreset::Paper, StatsPreset::Robust];

/// One claim: a table under one set of settings, over its seeds.
struct Claim {
    label: String,
    runs: usize,
    cases: usize,
    misses: Vec<String>,
    seconds: f64,
}

impl Claim {
    fn new(label: String) -> Self {
        Claim {
            label,
            runs: 0,
            cases: 0,
            misses: Vec::new(),
            seconds: 0.0,
        }
    }

    /// Adds the run of `seed` (`cases` scenarios, `misses`, `seconds`), with a progress line.
    fn add(&mut self, seed: u64, cases: usize, misses: &[Miss], seconds: f64) {
        self.runs += 1;
        self.cases += cases;
        self.seconds += seconds;
        self.misses.extend(
            misses
                .iter()
                .map(|m| format!("{}, seed {seed}: {m}", self.label)),
        );
        println!(
            "{:<44} seed {seed:>2}: {:>2} of {cases} as in the paper ({seconds:.1} s)",
            self.label,
            cases - misses.len()
        );
    }
}

/// `cargo xtask verify-claims`: every claim of `docs/reproduction.md` on the studies' decisions,
/// with `--check` semantics; a summary table, and an error listing every miss.
pub fn verify() -> Result<()> {
    let start = Instant::now();
    let mut claims = Vec::new();
    for rules in RULES {
        for stats in STATS {
            let mut claim = Claim::new(format!("Table 2, {stats} statistics, {rules} rules"));
            for seed in TABLE2_SEEDS {
                let options = table2::Options {
                    common: StudyOptions::fixed(seed, rules),
                    stats: Some(stats),
                };
                let run = table2::evaluate(&options)?;
                claim.add(
                    seed,
                    run.result.cases.len(),
                    &run.misses(),
                    run.result.seconds,
                );
            }
            claims.push(claim);
        }
        let mut claim = Claim::new(format!("Table 4, {rules} rules"));
        for seed in TABLE4_SEEDS {
            let common = StudyOptions::fixed(seed, rules);
            let run = table4::evaluate(&common)?;
            claim.add(
                seed,
                run.result.cases.len(),
                &run.misses(),
                run.result.seconds,
            );
        }
        claims.push(claim);
    }
    print!("{}", summary(&claims));
    println!("wall time {:.1} s", start.elapsed().as_secs_f64());
    let misses: Vec<&String> = claims.iter().flat_map(|c| &c.misses).collect();
    if !misses.is_empty() {
        let list: Vec<String> = misses.iter().map(|m| format!("\n  {m}")).collect();
        bail!(
            "{} scenarios not as in the paper's tables:{}",
            misses.len(),
            list.concat()
        );
    }
    Ok(())
}

/// The table of the claims: runs, scenarios as in the paper, study time.
fn summary(claims: &[Claim]) -> String {
    let mut s = String::new();
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<44} {:>6} {:>10} {:>14} {:>9}",
        "claim", "seeds", "scenarios", "as the paper", "study s"
    );
    for c in claims {
        let _ = writeln!(
            s,
            "{:<44} {:>6} {:>10} {:>14} {:>9.1}",
            c.label,
            c.runs,
            c.cases,
            c.cases - c.misses.len(),
            c.seconds
        );
    }
    let (cases, missed) = claims
        .iter()
        .fold((0, 0), |(n, m), c| (n + c.cases, m + c.misses.len()));
    let verdict = if missed == 0 { "hold" } else { "FAIL" };
    let _ = writeln!(
        s,
        "all claims {verdict}: {} of {cases} scenarios over {} runs as in the paper",
        cases - missed,
        claims.iter().map(|c| c.runs).sum::<usize>()
    );
    s
}

#[cfg(test)]
mod tests {
    use fdi_expert::{Class, Diagnosis};

    use super::{Expected, enforce};

    fn diagnosis(class: Class, sensor: Option<usize>) -> Diagnosis {
        Diagnosis {
            class,
            sensor,
            actuator: None,
            detail: None,
            trace: Vec::new(),
        }
    }

    fn expect(class: &str, sensor: Option<usize>) -> Expected {
        Expected {
            class: class.to_string(),
            sensor,
        }
    }

    #[test]
    fn a_sensor_fault_matches_only_at_its_sensor_and_other_classes_by_name() {
        let sensor_1 = expect("sensor", Some(1));
        assert!(sensor_1.matches(&diagnosis(Class::Sensor, Some(0))));
        assert!(!sensor_1.matches(&diagnosis(Class::Sensor, Some(1))));
        assert!(!sensor_1.matches(&diagnosis(Class::Sensor, None)));
        assert!(!sensor_1.matches(&diagnosis(Class::Actuator, None)));
        let actuator = expect("actuator", None);
        assert!(actuator.matches(&diagnosis(Class::Actuator, None)));
        assert!(!actuator.matches(&diagnosis(Class::Structural, None)));
        assert!(!expect("healthy", None).matches(&diagnosis(Class::Sensor, Some(0))));
        assert_eq!(sensor_1.to_string(), "sensor 1");
    }

    #[test]
    fn the_check_names_every_miss_and_passes_without_one() {
        let miss = super::Miss {
            system: "multi".into(),
            case: "actuator_dead".into(),
            diagnosed: "structural".into(),
            expected: Some(expect("actuator", None)),
        };
        let unknown = super::Miss {
            system: "single".into(),
            case: "extra".into(),
            diagnosed: "sensor 2".into(),
            expected: None,
        };
        let Err(e) = enforce("Table 2, seed 3", 11, &[miss, unknown]) else {
            unreachable!("two misses must fail the check");
        };
        assert_eq!(
            e.to_string(),
            "check failed: Table 2, seed 3: 2 of 11 scenarios not as in the paper's table:\n  \
             multi actuator_dead: diagnosed structural, the paper's table says actuator\n  \
             single extra: diagnosed sensor 2, not in the paper's table"
        );
        assert!(enforce("Table 2, seed 3", 11, &[]).is_ok());
    }
}
