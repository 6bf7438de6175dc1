//! `cargo xtask mutants`: cargo-mutants over the analysis crates, each crate's mutants tested
//! by that crate's own tests, within a time budget per crate (docs/testing.md).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{Context, Result, bail};

/// How much of a crate one run covers.
#[derive(Debug, Clone, Copy)]
enum Coverage {
    /// Every mutant.
    Full,
    /// One of this many shards, rotating from run to run.
    Shards(usize),
}

/// A crate of the plan: its name, its coverage, (empty: all) the files mutated, and (empty:
/// every test of the crate) the arguments that choose the tests run on each mutant.
struct Planned {
    name: &'static str,
    coverage: Coverage,
    files: &'static [&'static str],
    tests: &'static [&'static str],
}

/// The crates mutation-tested, in the order they run. fdi-pipeline contributes its decision
/// and statistics parts: what the expert system is told and the false-alarm calibration.
const PLAN: [Planned; 5] = [
    Planned {
        name: "fdi-expert",
        coverage: Coverage::Full,
        files: &[],
        tests: &[],
    },
    Planned {
        name: "fdi-align",
        coverage: Coverage::Full,
        files: &[],
        tests: &[],
    },
    Planned {
        name: "fdi-outlier",
        coverage: Coverage::Full,
        files: &[],
        tests: &[],
    },
    Planned {
        name: "fdi-era",
        coverage: Coverage::Shards(8),
        files: &[],
        tests: &[],
    },
    Planned {
        name: "fdi-pipeline",
        coverage: Coverage::Shards(4),
        files: &[
            "crates/fdi-pipeline/src/evidence.rs",
            "crates/fdi-pipeline/src/gains.rs",
            "crates/fdi-pipeline/src/zeros.rs",
            "crates/fdi-pipeline/src/noise.rs",
            "crates/fdi-pipeline/src/false_alarm.rs",
            "crates/fdi-pipeline/src/calibration.rs",
        ],
        // Its unit tests, which own these parts: the integration suite (studies, CLI-sized
        // data sets) takes minutes per mutant.
        tests: &["--lib"],
    },
];

/// What `cargo xtask mutants` takes.
#[derive(Debug, clap::Args)]
pub struct Options {
    /// Only these crates of the plan (default: all of them).
    #[arg(long = "crate", value_name = "NAME")]
    crates: Vec<String>,
    /// The shard (0-based) of the sharded crates. Default: the day number modulo the shard
    /// count, so that daily runs rotate through them.
    #[arg(long, value_name = "K")]
    shard: Option<usize>,
    /// Minutes each crate may run; at the limit its run is stopped and what it found is kept.
    #[arg(long, value_name = "MINUTES", default_value_t = 60)]
    budget: u64,
    /// List the mutants instead of testing them.
    #[arg(long)]
    list: bool,
}

/// The outcome counts of one crate's run, read from cargo-mutants' output files.
#[derive(Debug, Default)]
struct Counts {
    caught: usize,
    missed: usize,
    timeout: usize,
    unviable: usize,
}

impl Counts {
    /// Caught (a timeout counts: the mutant broke the tests' termination) over viable mutants.
    fn score(&self) -> Option<f64> {
        let viable = self.caught + self.missed + self.timeout;
        (viable > 0).then(|| (self.caught + self.timeout) as f64 / viable as f64)
    }
}

pub fn run(options: &Options) -> Result<()> {
    let root = crate::workspace_root();
    check_installed()?;
    let chosen: Vec<&Planned> = PLAN
        .iter()
        .filter(|p| options.crates.is_empty() || options.crates.iter().any(|c| c == p.name))
        .collect();
    if let Some(unknown) = options
        .crates
        .iter()
        .find(|c| !PLAN.iter().any(|p| p.name == c.as_str()))
    {
        let names: Vec<&str> = PLAN.iter().map(|p| p.name).collect();
        bail!("{unknown} is not in the plan ({})", names.join(", "));
    }
    let day = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400) as usize;
    let mut rows = Vec::new();
    for planned in chosen {
        let shard = match planned.coverage {
            Coverage::Full => None,
            Coverage::Shards(n) => Some((options.shard.unwrap_or(day) % n, n)),
        };
        let out = root.join("target/mutants").join(planned.name);
        // cargo-mutants creates its output directory but not the parents, even to list.
        std::fs::create_dir_all(&out)
            .with_context(|| format!("cannot create {}", out.display()))?;
        let mut command = mutants_command(planned, shard, &out, options.list);
        if options.list {
            let status = command.current_dir(&root).status()?;
            if !status.success() {
                bail!("cargo mutants --list failed for {}", planned.name);
            }
            continue;
        }
        eprintln!("{}: {}", planned.name, describe(shard, options.budget));
        let child = command
            .current_dir(&root)
            .spawn()
            .context("cannot start cargo mutants")?;
        let finished = match wait_within(child, Duration::from_secs(60 * options.budget))? {
            // 0: every mutant caught; 2: some missed; 3: some timed out. Anything else is a
            // failed run (a baseline that does not build or pass, a bad argument).
            Some(status) if matches!(status.code(), Some(0 | 2 | 3)) => true,
            Some(status) => bail!("cargo mutants failed on {} ({status})", planned.name),
            None => false,
        };
        rows.push((planned.name, shard, finished, counts(&out)?));
    }
    if !options.list {
        print_summary(&rows);
    }
    Ok(())
}

fn check_installed() -> Result<()> {
    let found = Command::new("cargo")
        .args(["mutants", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        bail!("cargo-mutants is not installed: cargo install --locked cargo-mutants");
    }
    Ok(())
}

/// cargo-mutants on one crate with that crate's tests, its results under `out` (with `list`,
/// the mutants it would test).
fn mutants_command(
    planned: &Planned,
    shard: Option<(usize, usize)>,
    out: &Path,
    list: bool,
) -> Command {
    let mut command = Command::new("cargo");
    command
        .args(["mutants", "--package", planned.name])
        .args(["--test-package", planned.name])
        // A mutant that loops (a Hungarian step that never ends) is caught at 5 times the
        // unmutated tests' time, not after a fixed wait: a fixed 300 s made each such mutant
        // of fdi-era cost as much as 30 to 50 others. The floor covers a quick baseline.
        .args(["--timeout-multiplier", "5", "--minimum-test-timeout", "60"])
        .args(["--build-timeout", "900"])
        .arg("--output")
        .arg(out);
    if let Some((k, n)) = shard {
        command.args(["--shard", &format!("{k}/{n}")]);
    }
    for file in planned.files {
        command.args(["--file", file]);
    }
    if list {
        command.arg("--list");
    }
    // After `--`, everything goes to the test runner.
    if !planned.tests.is_empty() {
        command.arg("--").args(planned.tests);
    }
    command
}

fn describe(shard: Option<(usize, usize)>, budget: u64) -> String {
    let part = match shard {
        Some((k, n)) => format!("shard {k}/{n}"),
        None => "every mutant".to_string(),
    };
    format!("{part}, at most {budget} min")
}

/// Waits for `child`, killing it at `limit`; its exit status if it finished on its own.
fn wait_within(mut child: Child, limit: Duration) -> Result<Option<ExitStatus>> {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait()? {
            return Ok(Some(status));
        }
        if start.elapsed() >= limit {
            child.kill()?;
            child.wait()?;
            return Ok(None);
        }
        std::thread::sleep(Duration::from_secs(2));
    }
}

/// The counts in cargo-mutants' per-outcome lists (one mutant per line).
fn counts(out: &Path) -> Result<Counts> {
    let dir: PathBuf = out.join("mutants.out");
    let lines = |name: &str| -> Result<usize> {
        let path = dir.join(name);
        if !path.exists() {
            return Ok(0);
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        Ok(text.lines().filter(|l| !l.trim().is_empty()).count())
    };
    Ok(Counts {
        caught: lines("caught.txt")?,
        missed: lines("missed.txt")?,
        timeout: lines("timeout.txt")?,
        unviable: lines("unviable.txt")?,
    })
}

/// One crate's run: its name, its shard, whether it finished within the budget, its counts.
type Row<'a> = (&'a str, Option<(usize, usize)>, bool, Counts);

fn print_summary(rows: &[Row<'_>]) {
    println!(
        "{:<14} {:<8} {:>7} {:>7} {:>8} {:>9} {:>7}  run",
        "crate", "part", "caught", "missed", "timeout", "unviable", "score"
    );
    for (name, shard, finished, c) in rows {
        let part = shard.map_or("all".to_string(), |(k, n)| format!("{k}/{n}"));
        let score = c
            .score()
            .map_or("-".to_string(), |s| format!("{:.1} %", 100.0 * s));
        println!(
            "{name:<14} {part:<8} {:>7} {:>7} {:>8} {:>9} {score:>7}  {}",
            c.caught,
            c.missed,
            c.timeout,
            c.unviable,
            if *finished {
                "complete"
            } else {
                "stopped at the budget"
            }
        );
    }
    println!("missed mutants: target/mutants/CRATE/mutants.out/missed.txt");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_score_counts_timeouts_as_caught_and_leaves_unviable_mutants_out() {
        let c = Counts {
            caught: 6,
            missed: 2,
            timeout: 2,
            unviable: 40,
        };
        assert_eq!(c.score(), Some(0.8));
        assert_eq!(Counts::default().score(), None);
    }

    #[test]
    fn listing_comes_before_the_test_arguments() {
        let Some(pipeline) = PLAN.iter().find(|p| p.name == "fdi-pipeline") else {
            unreachable!("fdi-pipeline is planned");
        };
        let command = mutants_command(pipeline, Some((1, 4)), Path::new("out"), true);
        let args: Vec<String> = command
            .get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        let at = |what: &str| args.iter().position(|a| a == what);
        assert!(at("--list") < at("--"), "{args:?}");
        assert_eq!(args.last().map(String::as_str), Some("--lib"), "{args:?}");
        assert!(args.windows(2).any(|w| w == ["--shard", "1/4"]), "{args:?}");
    }

    #[test]
    fn every_planned_file_exists_and_belongs_to_its_crate() {
        let root = crate::workspace_root();
        for planned in &PLAN {
            for file in planned.files {
                assert!(root.join(file).is_file(), "{file}");
                assert!(
                    file.starts_with(&format!("crates/{}/", planned.name)),
                    "{file}"
                );
            }
        }
    }
}
