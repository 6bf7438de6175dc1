//! No input makes the readers or the pipeline panic: arbitrary bytes and mutated valid files
//! give an error or a result whose every number is finite. Fixed seeds, so a failure
//! reproduces.

use std::fs;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use fdi_pipeline::{
    Baseline, DataDirectory, Pipeline, PipelineConfig, ReadOptions, Silent, read_file,
    study::StudyConfig,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn runner(cases: u32, seed: u8) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/examples")
}

/// One edit of a file.
#[derive(Debug, Clone)]
enum Edit {
    /// Overwrite the byte at a fraction of the length.
    Byte(f64, u8),
    /// Delete a run of bytes.
    Delete(f64, usize),
    /// Insert bytes.
    Insert(f64, Vec<u8>),
    /// Cut the file.
    Truncate(f64),
    /// Replace one cell (row, column fractions) by a token.
    Cell(f64, f64, &'static str),
    /// Repeat a line.
    DuplicateLine(f64),
    /// Set a whole column to a token.
    Column(f64, &'static str),
    /// Multiply a data column (not time) by a factor.
    Scale(f64, f64),
}

/// Valid numbers that stress the arithmetic rather than the parser.
const NUMBERS: [&str; 7] = ["0", "1e308", "-1e308", "1e-320", "5e-324", "1e30", "-7"];
const FACTORS: [f64; 8] = [0.0, 1e-9, 1e9, -1.0, 1e150, 1e-150, 1e-300, 3.0];

const TOKENS: [&str; 14] = [
    "NaN", "inf", "-inf", "1e308", "-1e308", "1e-320", "0", "", "abc", "1,2", "\"", "1e999",
    "0x10", " 7 ",
];

fn edit() -> impl Strategy<Value = Edit> {
    let frac = 0.0..1.0f64;
    let token = proptest::sample::select(TOKENS.to_vec());
    prop_oneof![
        1 => (frac.clone(), any::<u8>()).prop_map(|(f, b)| Edit::Byte(f, b)),
        1 => (frac.clone(), 1..200usize).prop_map(|(f, n)| Edit::Delete(f, n)),
        1 => (frac.clone(), proptest::collection::vec(any::<u8>(), 1..20))
            .prop_map(|(f, b)| Edit::Insert(f, b)),
        1 => frac.clone().prop_map(Edit::Truncate),
        1 => (frac.clone(), frac.clone(), token.clone()).prop_map(|(r, c, t)| Edit::Cell(r, c, t)),
        1 => frac.clone().prop_map(Edit::DuplicateLine),
        1 => (frac.clone(), token).prop_map(|(c, t)| Edit::Column(c, t)),
        3 => (
            frac.clone(),
            frac.clone(),
            proptest::sample::select(NUMBERS.to_vec())
        )
            .prop_map(|(r, c, t)| Edit::Cell(r, c, t)),
        2 => (frac.clone(), proptest::sample::select(NUMBERS.to_vec()))
            .prop_map(|(c, t)| Edit::Column(c, t)),
        4 => (frac, proptest::sample::select(FACTORS.to_vec())).prop_map(|(c, f)| Edit::Scale(c, f)),
    ]
}

fn at(len: usize, f: f64) -> usize {
    ((len as f64 * f) as usize).min(len)
}

fn apply(bytes: &[u8], edit: &Edit) -> Vec<u8> {
    let mut out = bytes.to_vec();
    match edit {
        Edit::Byte(f, b) => {
            if !out.is_empty() {
                let i = at(out.len() - 1, *f);
                out[i] = *b;
            }
        }
        Edit::Delete(f, n) => {
            let i = at(out.len(), *f);
            let j = (i + n).min(out.len());
            out.drain(i..j);
        }
        Edit::Insert(f, b) => {
            let i = at(out.len(), *f);
            out.splice(i..i, b.iter().copied());
        }
        Edit::Truncate(f) => out.truncate(at(out.len(), *f)),
        Edit::Cell(..) | Edit::DuplicateLine(_) | Edit::Column(..) | Edit::Scale(..) => {
            let text = String::from_utf8_lossy(bytes).into_owned();
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            if lines.len() < 2 {
                return out;
            }
            let width = lines[0].split(',').count();
            match edit {
                Edit::Cell(r, c, t) => {
                    let row = 1 + at(lines.len() - 2, *r);
                    let col = at(width - 1, *c);
                    let mut cells: Vec<&str> = lines[row].split(',').collect();
                    if col < cells.len() {
                        cells[col] = t;
                    }
                    lines[row] = cells.join(",");
                }
                Edit::DuplicateLine(r) => {
                    let row = at(lines.len() - 1, *r);
                    let line = lines[row].clone();
                    lines.insert(row, line);
                }
                Edit::Column(c, t) => {
                    let col = at(width - 1, *c);
                    for line in lines.iter_mut().skip(1) {
                        let mut cells: Vec<&str> = line.split(',').collect();
                        if col < cells.len() {
                            cells[col] = t;
                        }
                        *line = cells.join(",");
                    }
                }
                Edit::Scale(c, f) => {
                    let col = 1 + at(width - 2, *c);
                    for line in lines.iter_mut().skip(1) {
                        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
                        if let Some(v) = cells.get(col).and_then(|v| v.parse::<f64>().ok()) {
                            cells[col] = format!("{:e}", v * f);
                        }
                        *line = cells.join(",");
                    }
                }
                _ => {}
            }
            out = lines.join("\n").into_bytes();
        }
    }
    out
}

/// Reads `bytes` as a test file: it must not panic, and a record it accepts must be usable.
fn check_read(dir: &Path, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = dir.join("t.csv");
    fs::write(&path, bytes).unwrap();
    let result = catch_unwind(|| read_file(&path, &ReadOptions::default(), 0));
    let Ok(result) = result else {
        return Err(TestCaseError::fail(format!(
            "read_file panicked on {:?}",
            String::from_utf8_lossy(bytes)
        )));
    };
    match result {
        Ok(record) => {
            prop_assert!(record.dt.is_finite() && record.dt > 0.0);
            prop_assert!(record.inputs.nrows() >= 2);
            prop_assert!(record.inputs.is_all_finite() && record.outputs.is_all_finite());
        }
        Err(e) => {
            let text = e.to_string();
            prop_assert!(text.contains("t.csv"), "the error names the file: {}", text);
            prop_assert!(!text.contains('\n'), "one line: {}", text);
        }
    }
    Ok(())
}

#[test]
fn arbitrary_bytes_never_panic_the_csv_reader() {
    let dir = tempfile::tempdir().unwrap();
    runner(300, 21)
        .run(&proptest::collection::vec(any::<u8>(), 0..400), |bytes| {
            check_read(dir.path(), &bytes)
        })
        .unwrap();
}

#[test]
fn mutated_csv_files_never_panic_the_reader() {
    let dir = tempfile::tempdir().unwrap();
    // A real test file of the examples: 500 rows, 3 inputs, 5 outputs.
    let good = fs::read(examples().join("healthy/test-001.csv")).unwrap();
    runner(400, 22)
        .run(&proptest::collection::vec(edit(), 1..4), |edits| {
            let bytes = edits.iter().fold(good.clone(), |b, e| apply(&b, e));
            check_read(dir.path(), &bytes)
        })
        .unwrap();
}

/// Any text, and single-line edits of a valid file, for each TOML reader.
fn toml_cases(valid: &str) -> impl Strategy<Value = String> + use<> {
    let lines: Vec<String> = valid.lines().map(str::to_string).collect();
    let n = lines.len();
    prop_oneof![
        "(?s).{0,200}",
        (
            0..n,
            proptest::sample::select(vec![
                "",
                "x = 1",
                "[x]",
                "= 3",
                "dt = -1",
                "dt = 0",
                "samples = 0",
                "nan",
                "1e999",
                "[[case]]",
                "masses = []",
                "\"",
                "dof = 0",
            ])
        )
            .prop_map(move |(i, line)| {
                let mut l = lines.clone();
                if let Some(eq) = l[i].find('=')
                    && line.is_empty()
                {
                    l[i].truncate(eq + 1);
                } else {
                    l[i] = line.to_string();
                }
                l.join("\n")
            }),
    ]
}

#[test]
fn toml_readers_never_panic() {
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let study = fs::read_to_string(fixtures.join("table2.toml")).unwrap();
    runner(300, 23)
        .run(&toml_cases(&study), |text| {
            let parsed = catch_unwind(|| StudyConfig::from_toml_str(&text, &fixtures));
            prop_assert!(parsed.is_ok(), "StudyConfig panicked on {:?}", text);
            Ok(())
        })
        .unwrap();
    let pipeline = "[identification]\norder = 10\nobserver_order = 12\nalpha = 20\nbeta = 20\n\
                    [preparation]\nsegments = 2\n[thresholds]\nf_chg = 10.0\n";
    runner(300, 24)
        .run(&toml_cases(pipeline), |text| {
            let checked = catch_unwind(|| {
                PipelineConfig::from_toml_str(&text).map(|c| Pipeline::new(c).map(|_| ()))
            });
            prop_assert!(checked.is_ok(), "PipelineConfig panicked on {:?}", text);
            Ok(())
        })
        .unwrap();
    let thresholds = "a_dis_chg = 10.0\nb_dis_chg = 10.0\nc_dis_chg = 10.0\nc_disrow_peak = 10.0\n\
                      f_chg = 10.0\nn_cc = 0.01\ndead_gain = 0.1\n";
    runner(200, 27)
        .run(&toml_cases(thresholds), |text| {
            let read = catch_unwind(|| fdi_expert::Thresholds::from_toml_str(&text).map(|_| ()));
            prop_assert!(read.is_ok(), "Thresholds panicked on {:?}", text);
            Ok(())
        })
        .unwrap();
    for name in ["five-dof.toml", "steel-frame-32.toml", "truss-4m.toml"] {
        let model = fs::read_to_string(fixtures.join("models").join(name)).unwrap();
        runner(150, 25)
            .run(&toml_cases(&model), |text| {
                let built = catch_unwind(|| {
                    fdi_structure::Model::from_toml_str(&text).map(|m| m.modal().map(|_| ()))
                });
                prop_assert!(built.is_ok(), "Model panicked on {:?}", text);
                Ok(())
            })
            .unwrap();
    }
}

fn example_baseline() -> &'static (Pipeline, Baseline) {
    static BASELINE: OnceLock<(Pipeline, Baseline)> = OnceLock::new();
    BASELINE.get_or_init(|| {
        let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
        let healthy =
            DataDirectory::open(&examples().join("healthy"), ReadOptions::default()).unwrap();
        let baseline = pipeline.baseline(&healthy, &Silent).unwrap();
        (pipeline, baseline)
    })
}

#[test]
fn mutated_current_data_give_an_error_or_a_finite_diagnosis() {
    let (pipeline, baseline) = example_baseline();
    let source = examples().join("sensor-2-damaged");
    let files: Vec<Vec<u8>> = ["test-001.csv", "test-002.csv"]
        .iter()
        .map(|f| fs::read(source.join(f)).unwrap())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let outcomes = [AtomicUsize::new(0), AtomicUsize::new(0)];
    runner(256, 26)
        .run(
            &(0..2usize, proptest::collection::vec(edit(), 1..3)),
            |(which, edits)| {
                for (k, bytes) in files.iter().enumerate() {
                    let bytes = if k == which {
                        edits.iter().fold(bytes.clone(), |b, e| apply(&b, e))
                    } else {
                        bytes.clone()
                    };
                    fs::write(dir.path().join(format!("test-{k}.csv")), bytes).unwrap();
                }
                let run = catch_unwind(AssertUnwindSafe(|| {
                    let current = DataDirectory::open(dir.path(), ReadOptions::default())?;
                    pipeline.diagnose(baseline, &current, &Silent)
                }));
                let Ok(result) = run else {
                    return Err(TestCaseError::fail(format!("diagnose panicked: {edits:?}")));
                };
                match result {
                    Ok(report) => {
                        outcomes[0].fetch_add(1, Ordering::Relaxed);
                        let c = &report.comparison.coefficients;
                        for v in [c.a_dis_chg, c.b_dis_chg, c.c_dis_chg, c.n_cc, c.f_chg] {
                            prop_assert!(v.is_finite(), "{edits:?}");
                        }
                        prop_assert_eq!(report.first_non_finite(), None);
                        // Every number survives the JSON round trip (a NaN would come back null).
                        let text = serde_json::to_string(&report).unwrap();
                        let back: fdi_pipeline::Report = serde_json::from_str(&text).unwrap();
                        prop_assert_eq!(serde_json::to_string(&back).unwrap(), text);
                    }
                    Err(e) => {
                        outcomes[1].fetch_add(1, Ordering::Relaxed);
                        prop_assert!(!e.to_string().contains('\n'), "one line: {e}");
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    // Both outcomes occur, so the property covers the diagnosis path and the error path.
    let [ok, err] = outcomes.map(AtomicUsize::into_inner);
    assert!(ok > 5 && err > 5, "{ok} diagnoses, {err} errors");
}

/// The JSON pointer of every number in `value`.
fn number_pointers(value: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match value {
        serde_json::Value::Number(_) => out.push(at),
        serde_json::Value::Array(items) => {
            for (k, v) in items.iter().enumerate() {
                number_pointers(v, format!("{at}/{k}"), out);
            }
        }
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                number_pointers(v, format!("{at}/{k}"), out);
            }
        }
        _ => {}
    }
}

/// One edit of a stored baseline: a number replaced, a value's type changed, or a key added.
#[derive(Debug, Clone)]
enum BaselineEdit {
    Number(f64, f64),
    Null(f64),
    Text(f64),
    UnknownKey,
}

#[test]
fn mutated_baselines_are_refused_or_give_a_finite_diagnosis() {
    let (pipeline, baseline) = example_baseline();
    let good = serde_json::to_value(baseline).unwrap();
    let mut pointers = Vec::new();
    number_pointers(&good, String::new(), &mut pointers);
    let current =
        DataDirectory::open(&examples().join("structural"), ReadOptions::default()).unwrap();
    let values = [0.0, -1.0, 1e308, -1e308, 1e-308, 1e100, 2.5, -0.5, 7e3];
    let edit = prop_oneof![
        (0.0..1.0f64, proptest::sample::select(values.to_vec()))
            .prop_map(|(at, v)| BaselineEdit::Number(at, v)),
        (0.0..1.0f64).prop_map(BaselineEdit::Null),
        (0.0..1.0f64).prop_map(BaselineEdit::Text),
        Just(BaselineEdit::UnknownKey),
    ];
    let outcomes = [AtomicUsize::new(0), AtomicUsize::new(0)];
    runner(96, 28)
        .run(&edit, |edit| {
            let mut v = good.clone();
            let pick = |at: f64| {
                &pointers[((at * pointers.len() as f64) as usize).min(pointers.len() - 1)]
            };
            match &edit {
                BaselineEdit::Number(at, x) => *v.pointer_mut(pick(*at)).unwrap() = (*x).into(),
                BaselineEdit::Null(at) => {
                    *v.pointer_mut(pick(*at)).unwrap() = serde_json::Value::Null
                }
                BaselineEdit::Text(at) => *v.pointer_mut(pick(*at)).unwrap() = "x".into(),
                BaselineEdit::UnknownKey => v["sizes"]["extra"] = 1.into(),
            }
            let run = catch_unwind(AssertUnwindSafe(|| {
                let edited: Baseline = serde_json::from_value(v).map_err(|e| e.to_string())?;
                edited.check().map_err(|e| e.to_string())?;
                pipeline
                    .diagnose(&edited, &current, &Silent)
                    .map_err(|e| e.to_string())
            }));
            let Ok(result) = run else {
                return Err(TestCaseError::fail(format!("panicked: {edit:?}")));
            };
            match result {
                Ok(report) => {
                    outcomes[0].fetch_add(1, Ordering::Relaxed);
                    prop_assert_eq!(report.first_non_finite(), None, "{:?}", edit);
                }
                Err(e) => {
                    outcomes[1].fetch_add(1, Ordering::Relaxed);
                    prop_assert!(!e.contains('\n'), "one line: {e}");
                }
            }
            Ok(())
        })
        .unwrap();
    // Edits the checks let through (a harmless number) and edits they refuse both occur.
    let [ok, err] = outcomes.map(AtomicUsize::into_inner);
    assert!(ok > 5 && err > 5, "{ok} diagnoses, {err} refusals");
}
