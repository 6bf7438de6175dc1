//! No output ever lands on what a command reads, and special files are never replaced.

use std::fs;
use std::path::Path;

use crate::common::*;

/// The data every case here reads: 4 healthy and 2 current five-DOF tests, and a baseline.
struct Sets {
    dir: tempfile::TempDir,
}

impl Sets {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        simulate_records(FIVE_DOF, &dir.path().join("healthy"), 4, 1, "20", &[]);
        simulate_records(FIVE_DOF, &dir.path().join("current"), 2, 2, "20", &[]);
        let sets = Sets { dir };
        baseline(
            &sets.path("healthy"),
            &sets.path("b.json"),
            &["--order", "10"],
        );
        sets
    }

    fn path(&self, name: &str) -> std::path::PathBuf {
        self.dir.path().join(name)
    }
}

/// `fdi diagnose --baseline B --current C` and then `extra`.
fn diagnose_with<'a>(b: &'a Path, c: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["diagnose", "--baseline", arg(b), "--current", arg(c)];
    args.extend_from_slice(extra);
    args
}

/// Runs `args`, expects one error line with `needle`, and checks that `kept` is unchanged.
fn refused(case: &str, args: &[&str], needle: &str, kept: &Path) {
    let before = fs::read(kept).unwrap();
    let out = fdi(args, None);
    assert_case_error(case, &out, needle);
    assert_eq!(
        fs::read(kept).unwrap(),
        before,
        "{case}: {} changed",
        kept.display()
    );
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let s = Sets::new();
    let (h, c, b) = (s.path("healthy"), s.path("current"), s.path("b.json"));
    let test = c.join("test-001.csv");
    let healthy_test = h.join("test-001.csv");
    #[cfg(unix)]
    std::os::unix::fs::symlink(&b, s.path("b-link.json")).unwrap();
    let hard = s.path("hard.csv");
    fs::hard_link(&test, &hard).unwrap();
    let cases: Vec<(&str, Vec<&str>, &str, &Path)> = vec![
        (
            "json onto a current test",
            diagnose_with(&b, &c, &["--json", arg(&test)]),
            "is inside the input directory",
            &test,
        ),
        (
            "json onto the baseline read",
            diagnose_with(&b, &c, &["--json", arg(&b)]),
            "would overwrite the input",
            &b,
        ),
        (
            "report inside the current directory",
            diagnose_with(&b, &c, &["--report", "x"]),
            "",
            &test,
        ),
        (
            "baseline out onto a healthy test",
            vec![
                "baseline",
                "--healthy",
                arg(&h),
                "--out",
                arg(&healthy_test),
            ],
            "is inside the input directory",
            &healthy_test,
        ),
        (
            "identify json onto its data",
            vec!["identify", "--data", arg(&test), "--json", arg(&test)],
            "would overwrite the input",
            &test,
        ),
        (
            "identify json onto a hard link of its data",
            vec!["identify", "--data", arg(&test), "--json", arg(&hard)],
            "would overwrite the input",
            &test,
        ),
        (
            "plots into the current directory",
            diagnose_with(&b, &c, &["--plots", arg(&c)]),
            "is inside the input directory",
            &test,
        ),
    ];
    for (case, args, needle, kept) in cases {
        if needle.is_empty() {
            // A relative output resolved against the working directory: run it from inside
            // the current data.
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_fdi"))
                .args(&args)
                .current_dir(&c)
                .output()
                .unwrap();
            assert_case_error(case, &out, "is inside the input directory");
            assert!(!c.join("x").exists(), "{case}");
            continue;
        }
        refused(case, &args, needle, kept);
    }
    #[cfg(unix)]
    refused(
        "json onto a link to the baseline read",
        &diagnose_with(&b, &c, &["--json", arg(&s.path("b-link.json"))]),
        "would overwrite the input",
        &b,
    );
    // A new file (nothing to canonicalize yet) under a link to the current directory: it
    // resolves through its parent, into the input directory.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&c, s.path("alias")).unwrap();
        let new = s.path("alias").join("new.json");
        refused(
            "new json under a link to the current directory",
            &diagnose_with(&b, &c, &["--json", arg(&new)]),
            "is inside the input directory",
            &test,
        );
        assert!(!c.join("new.json").exists());
    }
}

#[test]
fn two_outputs_on_one_file_are_refused_before_any_work() {
    let s = Sets::new();
    let (b, c) = (s.path("b.json"), s.path("current"));
    let x = s.path("x.html");
    let out = fdi(
        &diagnose_with(&b, &c, &["--json", arg(&x), "--report", arg(&x)]),
        None,
    );
    assert_one_line_error(&out, "--json and --report both name");
    assert!(!x.exists());
    let plots = s.path("plots");
    let clash = plots.join("frequencies.svg");
    fs::create_dir(&plots).unwrap();
    let out = fdi(
        &diagnose_with(&b, &c, &["--json", arg(&clash), "--plots", arg(&plots)]),
        None,
    );
    assert_one_line_error(&out, "--json and --plots both name");
}

#[cfg(unix)]
#[test]
fn links_are_followed_and_devices_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let s = Sets::new();
    let (b, c) = (s.path("b.json"), s.path("current"));
    let target = s.path("target.json");
    fs::write(&target, "old").unwrap();
    let link = s.path("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let diagnose_to = |json: &Path| {
        succeeded(fdi(
            &diagnose_with(&b, &c, &["--json", arg(json), "--quiet"]),
            None,
        ))
    };
    // A regular file is replaced by a new one renamed over it (so a reader never sees it half
    // written): the name points to a new inode, and a hard link keeps the old contents.
    use std::os::unix::fs::MetadataExt;
    let regular = s.path("regular.json");
    fs::write(&regular, "old").unwrap();
    fs::hard_link(&regular, s.path("regular-link.json")).unwrap();
    let inode = fs::metadata(&regular).unwrap().ino();
    diagnose_to(&regular);
    assert_ne!(fs::metadata(&regular).unwrap().ino(), inode);
    assert!(read_json(&regular)["diagnosis"]["class"].is_string());
    assert_eq!(fs::read(s.path("regular-link.json")).unwrap(), b"old");
    diagnose_to(&link);
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(read_json(&target)["diagnosis"]["class"].is_string());
    // A FIFO (like /dev/null, a file that is not regular) is written in place and stays a
    // FIFO. It stands in for /dev/null, which a broken build under test would destroy.
    let fifo = s.path("pipe.json");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|st| st.success()), "mkfifo");
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read(fifo).unwrap())
    };
    diagnose_to(&fifo);
    // Checked before the join: a FIFO renamed over would leave the reader waiting forever.
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    let sent: serde_json::Value = serde_json::from_slice(&reader.join().unwrap()).unwrap();
    assert!(sent["diagnosis"]["class"].is_string());
    // A link to nothing is refused rather than replaced by a file.
    let dangling = s.path("dangling.json");
    std::os::unix::fs::symlink(s.path("absent/x.json"), &dangling).unwrap();
    let out = fdi(&diagnose_with(&b, &c, &["--json", arg(&dangling)]), None);
    assert_one_line_error(&out, "a link to nothing");
    assert!(
        fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

#[test]
fn a_long_output_name_is_written() {
    let s = Sets::new();
    let name = format!("{}.json", "r".repeat(250));
    let json = s.path(&name);
    succeeded(fdi(
        &[
            "diagnose",
            "--baseline",
            arg(&s.path("b.json")),
            "--current",
            arg(&s.path("current")),
            "--json",
            arg(&json),
            "--quiet",
        ],
        None,
    ));
    assert!(read_json(&json)["diagnosis"].is_object());
}

#[test]
fn simulate_refuses_a_non_empty_directory_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("data");
    simulate_records(FIVE_DOF, &out, 2, 1, "2", &[]);
    let first = fs::read(out.join("test-001.csv")).unwrap();
    let options = "--duration 2 --dt 0.02 --tests 2 --seed 9";
    let again = simulate(&fixture(FIVE_DOF), &out, options, &[], None);
    assert_one_line_error(&again, "is not empty (2 entries)");
    assert_eq!(fs::read(out.join("test-001.csv")).unwrap(), first);
    succeeded(simulate(
        &fixture(FIVE_DOF),
        &out,
        options,
        &["--force"],
        None,
    ));
    assert_ne!(fs::read(out.join("test-001.csv")).unwrap(), first);
    let file = write_file(dir.path(), "file", "x");
    assert_one_line_error(
        &simulate(&fixture(FIVE_DOF), &file, options, &[], None),
        "is a file, not a directory",
    );
}

#[test]
fn hidden_files_are_skipped_and_columns_named_in_words() {
    let s = Sets::new();
    let (b, c) = (s.path("b.json"), s.path("current"));
    // A macOS resource fork beside the tests: not CSV, and hidden.
    fs::write(c.join("._test-001.csv"), b"\x00\x05\x16\x07\x00\x02").unwrap();
    let out = fdi(&diagnose_with(&b, &c, &["--quiet"]), None);
    let text = stderr(&out);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("note: 1 hidden test file was skipped"),
        "{text}"
    );
    let out = fdi(
        &diagnose_with(&b, &c, &["--outputs", "y1,y2,y3,y4", "--quiet"]),
        None,
    );
    assert_one_line_error(
        &out,
        "was built from inputs u1, u2, ... and outputs y1, y2, ..., not inputs u1, u2, ... and \
         outputs y1, y2, y3, y4",
    );
    assert!(!stderr(&out).contains("Columns {"));
}

#[cfg(unix)]
#[test]
fn a_run_waits_while_another_writes_the_same_directory() {
    use std::io::BufRead;
    let s = Sets::new();
    let out_dir = s.path("out");
    fs::create_dir(&out_dir).unwrap();
    // Another run's lock, as `fdi` takes it: on the directory itself.
    let held = fs::File::open(&out_dir).unwrap();
    held.lock().unwrap();
    let (json, html) = (out_dir.join("d.json"), out_dir.join("d.html"));
    let (b, c) = (s.path("b.json"), s.path("current"));
    let args = diagnose_with(
        &b,
        &c,
        &["--json", arg(&json), "--report", arg(&html), "--quiet"],
    );
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fdi"))
        .args(&args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The first line on stderr is the wait: without a lock the run would end with none.
    let mut lines = std::io::BufReader::new(child.stderr.take().unwrap()).lines();
    let first = lines.next().map(|l| l.unwrap()).unwrap_or_default();
    assert!(first.contains("another fdi run is writing to"), "{first:?}");
    assert!(!json.exists() && !html.exists());
    drop(held);
    assert!(child.wait().unwrap().success());
    assert!(read_json(&json)["diagnosis"].is_object());
    assert!(
        fs::read_to_string(&html)
            .unwrap()
            .starts_with("<!DOCTYPE html>")
    );
}
