//! What a failed, interrupted or piped run leaves behind.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::common::*;

/// The files a diagnosis writes, by name, with their contents.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let name = path.strip_prefix(dir).unwrap().display().to_string();
                files.push((name, fs::read(&path).unwrap()));
            }
        }
    }
    files.sort();
    files
}

/// Healthy records and current ones with `fault`, `tests` of each, and an empty output
/// directory, in a new temporary directory.
fn data_sets(tests: usize, fault: &str) -> (tempfile::TempDir, PathBuf, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let [healthy, current, out] = ["h", "c", "out"].map(|name| dir.path().join(name));
    simulate_five_dof(&healthy, tests, &[]);
    simulate_five_dof(&current, tests, &["--fault", fault]);
    fs::create_dir_all(&out).unwrap();
    (dir, healthy, current, out)
}

/// [`diagnose_args`] with `--quiet`.
fn quiet_diagnose_args(healthy: &Path, current: &Path, out: &Path) -> Vec<String> {
    let mut args = diagnose_args(healthy, current, out);
    args.push("--quiet".into());
    args
}

#[test]
fn a_failed_run_leaves_the_previous_outputs_as_they_were() {
    let (dir, healthy, current, out) = data_sets(8, "sensor:2:gain=0.3");
    succeeded(fdi_owned(
        &quiet_diagnose_args(&healthy, &current, &out),
        None,
    ));
    let before = snapshot(&out);
    assert_eq!(before.len(), 6, "JSON, HTML and four plots");
    // A broken current file: the error comes before anything is written.
    let broken = dir.path().join("broken");
    simulate_five_dof(&broken, 3, &[]);
    let file = broken.join("test-002.csv");
    let text = fs::read_to_string(&file).unwrap();
    fs::write(&file, &text[..text.len() / 2]).unwrap();
    let failed = fdi_owned(&quiet_diagnose_args(&healthy, &broken, &out), None);
    assert_eq!(failed.status.code(), Some(1), "{}", stderr(&failed));
    assert_eq!(snapshot(&out), before);
    // A write that cannot happen (the report path is a directory): nothing is replaced, not
    // even the JSON that could have been written, and no temporary file stays behind.
    let mut args = quiet_diagnose_args(&healthy, &broken.join("..").join("h"), &out);
    let blocked = out.join("blocked");
    fs::create_dir_all(&blocked).unwrap();
    args[8] = blocked.display().to_string();
    let failed = fdi_owned(&args, None);
    assert_one_line_error(&failed, "blocked: it is a directory");
    fs::remove_dir(&blocked).unwrap();
    assert_eq!(snapshot(&out), before);
}

#[test]
fn an_interrupted_run_leaves_the_old_file_or_a_complete_new_one() {
    let (_dir, healthy, current, out) = data_sets(20, "sensor:4:dead");
    let json = out.join("r.json");
    let old = b"{\"previous\": true}".to_vec();
    let args = quiet_diagnose_args(&healthy, &current, &out);
    succeeded(fdi_owned(&args, None));
    let complete = fs::read(&json).unwrap();
    // Kill the program at different moments: the JSON is always either the old file or the
    // complete new one, never a prefix of it.
    let mut seen = [0usize; 2];
    for delay_ms in [0u64, 5, 20, 40, 80, 120, 200, 400] {
        fs::write(&json, &old).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_fdi"))
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        let _ = child.kill();
        child.wait().unwrap();
        let now = fs::read(&json).unwrap();
        if now == old {
            seen[0] += 1;
        } else {
            assert_eq!(now, complete, "a partial JSON after {delay_ms} ms");
            seen[1] += 1;
        }
        for (name, bytes) in snapshot(&out) {
            if !name.contains(".tmp-") {
                assert!(!bytes.is_empty(), "{name} is empty after {delay_ms} ms");
            }
        }
    }
    assert!(seen[0] > 0, "no kill landed before the write: {seen:?}");
}

#[test]
fn a_closed_stdout_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let healthy: PathBuf = dir.path().join("h");
    simulate_five_dof(&healthy, 6, &[]);
    // `fdi diagnose ... | head -c 0`: the reader is gone before anything is printed.
    let mut child = Command::new(env!("CARGO_BIN_EXE_fdi"))
        .args([
            "diagnose",
            "--healthy",
            healthy.to_str().unwrap(),
            "--current",
            healthy.to_str().unwrap(),
            "--quiet",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(status.success(), "exit {status}: {err}");
    assert!(err.is_empty(), "{err}");
}
