//! What does not depend on the number of worker threads: every file `fdi baseline` and
//! `fdi diagnose` write, byte for byte, and which of several bad test files an error names
//! (the first in file order, docs/reliability.md).

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use crate::common::*;

/// Every file under `dir` (relative path) with its bytes.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                let rel = path.strip_prefix(dir).unwrap().to_path_buf();
                files.insert(rel, fs::read(&path).unwrap());
            }
        }
    }
    files
}

/// Runs `fdi baseline --json` and `fdi diagnose` with every output (JSON, HTML report, plots)
/// into a fresh `out`, with `threads` workers; returns every file written.
fn outputs(
    healthy: &Path,
    current: &Path,
    out: &Path,
    threads: usize,
) -> BTreeMap<PathBuf, Vec<u8>> {
    if out.exists() {
        fs::remove_dir_all(out).unwrap();
    }
    fs::create_dir(out).unwrap();
    let base = out.join("baseline.json");
    let baseline = [
        "baseline",
        "--healthy",
        arg(healthy),
        "--json",
        arg(&base),
        "--quiet",
    ];
    succeeded(fdi(&baseline, Some(threads)));
    succeeded(fdi_owned(
        &diagnose_args(healthy, current, out),
        Some(threads),
    ));
    tree(out)
}

#[test]
fn every_output_file_is_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, current) = (dir.path().join("h"), dir.path().join("c"));
    simulate_records(FIVE_DOF, &healthy, 8, 1, "20", &[]);
    simulate_records(
        FIVE_DOF,
        &current,
        4,
        2,
        "20",
        &["--fault", "sensor:2:gain=0.2"],
    );
    // The same output paths for both runs: a file may name where it was written.
    let out = dir.path().join("out");
    let one = outputs(&healthy, &current, &out, 1);
    let two = outputs(&healthy, &current, &out, 2);
    let names: Vec<&str> = one.keys().map(|p| p.to_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "baseline.json",
            "plots/discordances.svg",
            "plots/frequencies.svg",
            "plots/hankel-singular-values.svg",
            "plots/stabilisation.svg",
            "r.html",
            "r.json",
        ],
        "the files written with 1 thread"
    );
    let text = String::from_utf8_lossy(&one[Path::new("r.json")]);
    assert!(
        text.contains("\"sensor\": 2"),
        "a diagnosis of sensor 2 expected: {text}"
    );
    assert_eq!(
        two.keys().collect::<Vec<_>>(),
        one.keys().collect::<Vec<_>>(),
        "the files written with 2 threads"
    );
    for (name, bytes) in &one {
        assert!(
            two[name] == *bytes,
            "{} differs between 1 and 2 threads",
            name.display()
        );
    }
}

/// The one-line error of `args` with `threads` workers, checked to name `first` and none of
/// the `later` bad files.
fn assert_names_first(args: &[&str], threads: usize, first: &str, later: &[&str]) {
    let out = fdi(args, Some(threads));
    assert_one_line_error(&out, first);
    let message = stderr(&out);
    for name in later {
        assert!(!message.contains(name), "{threads} threads: {message}");
    }
}

#[test]
fn the_first_bad_file_in_file_order_is_named_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, current) = (dir.path().join("h"), dir.path().join("c"));
    simulate_records(FIVE_DOF, &healthy, 10, 1, "20", &[]);
    simulate_records(FIVE_DOF, &current, 6, 2, "20", &[]);
    let (good, base) = (dir.path().join("good"), dir.path().join("b.json"));
    simulate_records(FIVE_DOF, &good, 6, 1, "20", &[]);
    baseline(&good, &base, &[]);
    // Each first bad file fails late (its last row, after the whole file is parsed), the later
    // ones at once (their first row), so a thread on a later one would fail first. Healthy
    // test 7 (and 10) is one of the few the sizing stage reads before the rest; test 3 is not.
    let last_row = 1001;
    glitch(&healthy.join("test-003.csv"), last_row, 2, "x");
    glitch(&healthy.join("test-007.csv"), 2, 2, "x");
    glitch(&healthy.join("test-010.csv"), 2, 2, "x");
    glitch(&current.join("test-002.csv"), last_row, 2, "x");
    glitch(&current.join("test-004.csv"), 2, 2, "x");
    glitch(&current.join("test-006.csv"), 2, 2, "x");
    let json = dir.path().join("out.json");
    let build = [
        "baseline",
        "--healthy",
        arg(&healthy),
        "--json",
        arg(&json),
        "--quiet",
    ];
    let from_files = [
        "diagnose",
        "--healthy",
        arg(&healthy),
        "--current",
        arg(&current),
        "--quiet",
    ];
    let against_baseline = [
        "diagnose",
        "--baseline",
        arg(&base),
        "--current",
        arg(&current),
        "--quiet",
    ];
    for threads in [1, 2] {
        let later = ["test-007.csv", "test-010.csv"];
        assert_names_first(&build, threads, "test-003.csv:1001", &later);
        assert_names_first(&from_files, threads, "test-003.csv:1001", &later);
        let later = ["test-004.csv", "test-006.csv"];
        assert_names_first(&against_baseline, threads, "test-002.csv:1001", &later);
    }
    assert!(!json.exists());
}
