//! Damaged files of every format: bytes overwritten, cut short or repeated. Whatever the damage,
//! reading gives a record of finite values or one error naming the file, never a panic.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use fdi_data::{ReadOptions, read_file};
use proptest::prelude::*;

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

/// One valid file of each format, and the options that read it.
fn originals() -> Vec<(PathBuf, ReadOptions)> {
    let npy = ReadOptions {
        columns: fdi_data::Columns {
            inputs: Some(vec!["1".into(), "2".into(), "3".into()]),
            outputs: None,
        },
        dt: Some(0.02),
        ..ReadOptions::default()
    };
    vec![
        (
            fixture("formats/healthy/test-001.npz"),
            ReadOptions::default(),
        ),
        (
            fixture("formats/healthy/test-002.mat"),
            ReadOptions::default(),
        ),
        (
            fixture("formats/healthy/test-003.uff"),
            ReadOptions::default(),
        ),
        (
            fixture("formats/healthy/test-004.txt"),
            ReadOptions::default(),
        ),
        (
            fixture("formats/healthy/test-005.mat"),
            ReadOptions::default(),
        ),
        (
            fixture("formats/sensor-2-damaged/test-001.unv"),
            ReadOptions::default(),
        ),
        (
            fixture("formats/sensor-2-damaged/test-002.npz"),
            ReadOptions::default(),
        ),
        (fixture("formats/npy/test-001.npy"), npy),
    ]
}

#[test]
fn the_originals_read() {
    for (path, options) in originals() {
        let record = read_file(&path, &options, 0).unwrap();
        assert_eq!(
            (
                record.samples(),
                record.inputs.ncols(),
                record.outputs.ncols()
            ),
            (500, 3, 5),
            "{}",
            path.display()
        );
        assert_eq!(record.dt, 0.02, "{}", path.display());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn damaged_files_give_a_clean_record_or_an_error_naming_them(
        which in 0usize..8,
        at in 0.0f64..1.0,
        len in 1usize..64,
        byte in any::<u8>(),
        damage in 0usize..3,
    ) {
        let (path, options) = originals().swap_remove(which);
        let mut bytes = std::fs::read(&path).unwrap();
        let start = ((bytes.len() as f64 * at) as usize).min(bytes.len() - 1);
        let end = (start + len).min(bytes.len());
        match damage {
            0 => bytes[start..end].fill(byte),
            1 => bytes.truncate(start),
            _ => {
                let piece = bytes[start..end].to_vec();
                bytes.splice(start..start, piece);
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let copy = dir.path().join(path.file_name().unwrap());
        std::fs::write(&copy, &bytes).unwrap();
        let read = catch_unwind(AssertUnwindSafe(|| read_file(&copy, &options, 0)));
        match read {
            Err(_) => prop_assert!(false, "read_file panicked on damaged {}", path.display()),
            Ok(Ok(record)) => {
                let finite = |m: &faer::Mat<f64>| {
                    (0..m.ncols()).all(|j| m.col(j).iter().all(|v| v.is_finite()))
                };
                prop_assert!(finite(&record.inputs) && finite(&record.outputs));
                prop_assert!(record.dt.is_finite() && record.dt > 0.0);
            }
            Ok(Err(e)) => {
                let text = e.to_string();
                prop_assert!(text.contains(&copy.display().to_string()), "{}", text);
                prop_assert!(!text.contains('\n'), "{}", text);
            }
        }
    }
}
