//! The report of `fdi identify` on a simulated test of the paper's five-storey chain: the text
//! in full as a snapshot, the JSON as its shape, and the identified frequencies against the
//! model's own, checked independently of any snapshot.

use fdi_report::Width;
use std::path::PathBuf;
use std::sync::OnceLock;

use fdi_data::TestRecord;
use fdi_pipeline::{Identification, Pipeline, PipelineConfig};
use fdi_structure::{Excitation, Model, SimulationParams, Simulator};

use crate::shape::shape;

/// The model, one white-noise test of it (2 % output noise, seed 3) and its identification.
fn identified() -> &'static (Model, TestRecord, Identification) {
    static RUN: OnceLock<(Model, TestRecord, Identification)> = OnceLock::new();
    RUN.get_or_init(|| {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/models/five-dof.toml");
        let model = Model::from_file(path).unwrap();
        let params = SimulationParams {
            dt: 0.02,
            samples: 2000,
            excitation: Excitation::WhiteNoise,
            noise_level: 0.02,
            seed: 3,
        };
        let record = Simulator::new(&model, &[], params).unwrap().simulate(0);
        let id = Pipeline::new(PipelineConfig::default())
            .unwrap()
            .identify(&record)
            .unwrap();
        (model, record, id)
    })
}

#[test]
fn identify_text_report() {
    let (_, record, id) = identified();
    let text = fdi_report::render_identification("five-dof test 1", record, id, Width::Narrow);
    assert!(
        text.lines()
            .all(|l| l.chars().count() <= fdi_report::COLUMNS),
        "{text}"
    );
    insta::assert_snapshot!(text);
}

#[test]
fn identify_wide_report_keeps_each_item_on_one_line() {
    let (_, record, id) = identified();
    let wide = fdi_report::render_identification("five-dof test 1", record, id, Width::Wide);
    let narrow = fdi_report::render_identification("five-dof test 1", record, id, Width::Narrow);
    assert!(wide.lines().count() < narrow.lines().count());
    let observer = wide
        .lines()
        .find(|l| l.starts_with("Markov parameters"))
        .unwrap();
    assert!(observer.chars().count() > fdi_report::COLUMNS, "{observer}");
    let words = |t: &str| t.split_whitespace().map(str::to_owned).collect::<Vec<_>>();
    assert_eq!(words(&wide), words(&narrow));
}

#[test]
fn identify_json_shape() {
    let (_, _, id) = identified();
    let mut out = String::new();
    shape(&fdi_report::identification_json(id), 0, &mut out);
    insta::assert_snapshot!(out);
}

/// Relative error allowed on an identified frequency: the largest measured on this test is
/// 8.5e-5 (mode 4, 8.1478 against 8.1471 Hz), so this is about 25 times that.
const FREQUENCY_TOLERANCE: f64 = 2e-3;

#[test]
fn identified_frequencies_are_the_models() {
    let (model, _, id) = identified();
    let exact = model.modal().unwrap().damped_frequencies_hz;
    let found: Vec<f64> = id.modes.iter().map(|m| m.frequency_hz).collect();
    assert_eq!(found.len(), exact.len(), "{found:?} against {exact:?}");
    for (k, (f, e)) in found.iter().zip(&exact).enumerate() {
        let error = (f - e).abs() / e;
        assert!(
            error <= FREQUENCY_TOLERANCE,
            "mode {}: {f} Hz against {e} Hz (relative error {error:.1e})",
            k + 1
        );
    }
    assert!(id.modes.iter().all(|m| m.oscillatory && m.stable));
}
