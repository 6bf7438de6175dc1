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

fn diagnose_args(healthy: &Path, current: &Path, out: &Path) -> Vec<String> {
    vec![
        "diagnose".into(),
        "--healthy".into(),
        healthy.display().to_string(),
        "--current".into(),
        current.display().to_string(),
        "--json".into(),
        out.join("r.json").display().to_string(),
        "--report".into(),
        out.join("r.html").display().to_string(),
        "--plots".into(),
        out.join("plots").display().to_string(),
        "--quiet".into(),
    ]
}

fn run(args: &[String]) -> std::process::Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    fdi(&refs, None)
}

#[test]
fn a_failed_run_leaves_the_previous_outputs_as_they_were() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, current, out) = (
        dir.path().join("h"),
        dir.path().join("c"),
        dir.path().join("out"),
    );
    simulate_five_dof(&healthy, 8, &[]);
    simulate_five_dof(&current, 8, &["--fault", "sensor:2:gain=0.3"]);
    fs::create_dir_all(&out).unwrap();
    let first = run(&diagnose_args(&healthy, &current, &out));
    assert!(first.status.success(), "{}", stderr(&first));
    let before = snapshot(&out);
    assert_eq!(before.len(), 5, "JSON, HTML and three plots");
    // A broken current file: the error comes before anything is written.
    let broken = dir.path().join("broken");
    simulate_five_dof(&broken, 3, &[]);
    let file = broken.join("test-002.csv");
    let text = fs::read_to_string(&file).unwrap();
    fs::write(&file, &text[..text.len() / 2]).unwrap();
    let failed = run(&diagnose_args(&healthy, &broken, &out));
    assert_eq!(failed.status.code(), Some(1), "{}", stderr(&failed));
    assert_eq!(snapshot(&out), before);
    // A write that cannot happen (the report path is a directory): nothing is replaced, not
    // even the JSON that could have been written, and no temporary file stays behind.
    let mut args = diagnose_args(&healthy, &broken.join("..").join("h"), &out);
    let blocked = out.join("blocked");
    fs::create_dir_all(&blocked).unwrap();
    args[8] = blocked.display().to_string();
    let failed = run(&args);
    assert_one_line_error(&failed, "blocked: it is a directory");
    fs::remove_dir(&blocked).unwrap();
    assert_eq!(snapshot(&out), before);
}

#[test]
fn an_interrupted_run_leaves_the_old_file_or_a_complete_new_one() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, current, out) = (
        dir.path().join("h"),
        dir.path().join("c"),
        dir.path().join("out"),
    );
    simulate_five_dof(&healthy, 20, &[]);
    simulate_five_dof(&current, 20, &["--fault", "sensor:4:dead"]);
    fs::create_dir_all(&out).unwrap();
    let json = out.join("r.json");
    let old = b"{\"previous\": true}".to_vec();
    let args = diagnose_args(&healthy, &current, &out);
    let complete = {
        let done = run(&args);
        assert!(done.status.success(), "{}", stderr(&done));
        fs::read(&json).unwrap()
    };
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
