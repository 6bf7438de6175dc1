//! Unit tests of the resampling of healthy realizations: which pseudo-current sets are drawn
//! for each size, how many, and the input spectra each split is scored with.

use faer::Mat;
use fdi_structure::{Excitation as Input, Model, SimulationParams, Simulator};

use crate::calibration::{CalibrationSettings, Excitation, binomial};
use crate::{Pipeline, PipelineConfig, Silent, SimulatedSource};

/// The 5-DOF study structure, healthy, under white noise with 5 % noise: short records, so
/// that a baseline of a few tests is quick.
fn healthy_five_dof() -> Simulator {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/models/five-dof.toml");
    let params = SimulationParams {
        dt: 0.02,
        samples: 1000,
        excitation: Input::WhiteNoise,
        noise_level: 0.05,
        seed: 3,
    };
    Simulator::new(&Model::from_file(path).unwrap(), &[], params).unwrap()
}

/// Per size of pseudo-current set: (size, healthy side, distinct sets, draws kept).
fn sample_shape(tests: usize, calibration: CalibrationSettings) -> Vec<[usize; 4]> {
    let config = PipelineConfig {
        calibration,
        ..PipelineConfig::default()
    };
    let pipeline = Pipeline::new(config).unwrap();
    let baseline = pipeline
        .baseline(
            &SimulatedSource::new(&healthy_five_dof(), 0, tests),
            &Silent,
        )
        .unwrap();
    baseline
        .calibration
        .samples
        .iter()
        .map(|s| {
            for d in &s.draws {
                assert!(d.is_valid(), "size {}: {d:?}", s.current);
            }
            assert_eq!(s.distinct, binomial(tests, s.current));
            [s.current, s.healthy, s.distinct as usize, s.draws.len()]
        })
        .collect()
}

#[test]
fn every_split_of_six_is_drawn_even_one_leaving_three_to_fit() {
    // Six realizations support sets of 1 and 3 (at most half, at least 3 left). With 100
    // resamples per size both are enumerated: C(6, 1) = 6 and C(6, 3) = 20 splits, and every
    // one of a healthy structure is kept, including those that leave exactly 3 to fit.
    let shape = sample_shape(6, CalibrationSettings::default());
    assert_eq!(shape, [[1, 5, 6, 6], [3, 3, 20, 20]]);
}

#[test]
fn only_the_calibrated_size_gets_the_extra_draws_a_small_rate_needs() {
    // Twelve realizations with 4 asked for: sizes 1, 3 and 4. Twenty resamples per size, and
    // at the size calibrated for 10 / 0.25 = 40 (10 expected alarms); leave-one-out has only
    // C(12, 1) = 12 sets, enumerated.
    let settings = CalibrationSettings {
        false_alarm_rate: Some(0.25),
        current_tests: Some(4),
        resamples: 20,
        seed: 5,
    };
    let shape = sample_shape(12, settings);
    assert_eq!(shape, [[1, 11, 12, 12], [3, 9, 220, 20], [4, 8, 495, 40]]);
}

#[test]
fn a_splits_input_spectra_are_those_of_its_mean_autocorrelation() {
    // With one lag the Parzen weight is 1/4, so S(f) = R(0) + R(1) cos(2 pi f dt) / 2 for
    // each input; the mean of two autocorrelations has R(0) = (3, 2) and R(1) = (1, 0).
    let a = Mat::from_fn(2, 2, |i, j| [[2.0, 1.0], [0.5, 0.0]][i][j]);
    let b = Mat::from_fn(2, 2, |i, j| [[4.0, 3.0], [1.5, 0.0]][i][j]);
    let excitation = Excitation {
        modes: Vec::new(),
        frequencies_hz: &[0.0, 25.0, 50.0],
        step: 0.01,
    };
    let psd = excitation.psd(&[&a, &b]);
    let want = [[3.5, 2.0], [3.0, 2.0], [2.5, 2.0]];
    assert_eq!(psd.len(), want.len());
    for (got, want) in psd.iter().zip(want) {
        assert_eq!(got.len(), 2);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-14, "{psd:?}");
        }
    }
    // No realization on a side: no spectra.
    assert!(excitation.psd(&[]).is_empty());
}
