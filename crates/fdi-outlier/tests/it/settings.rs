//! The presets and the settings' checks, each limit on both sides.

use fdi_outlier::{CovarianceEstimator, HealthyScoring, OutlierError, StatsParams, StatsPreset};

#[test]
fn the_presets_are_what_their_names_say() {
    let paper = StatsParams::paper();
    assert_eq!(paper.covariance, CovarianceEstimator::Sample);
    assert_eq!(paper.healthy, HealthyScoring::InSample);
    let robust = StatsParams::robust();
    assert_eq!(robust.covariance, CovarianceEstimator::LedoitWolf);
    assert_eq!(robust.healthy, HealthyScoring::LeaveOneOut);
    // Only the estimators differ.
    let robust_estimators = StatsParams {
        covariance: CovarianceEstimator::LedoitWolf,
        healthy: HealthyScoring::LeaveOneOut,
        ..paper
    };
    assert_eq!(robust, robust_estimators);
    assert_eq!(StatsParams::default(), robust);
    assert_eq!(StatsPreset::Paper.params(), paper);
    assert_eq!(StatsPreset::Robust.params(), robust);
}

/// The setting named in the error `params` get, or "fractions" for the order of the two.
fn refused(params: StatsParams) -> Option<&'static str> {
    match params.check() {
        Ok(()) => None,
        Err(OutlierError::Setting { name, .. }) => Some(name),
        Err(OutlierError::FractionOrder { .. }) => Some("fractions"),
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn each_setting_is_refused_just_outside_its_range_and_accepted_on_it() {
    let p = StatsParams::paper();
    assert_eq!(refused(p), None);
    let ratio = |v| StatsParams {
        excitation_variance_ratio: v,
        ..p
    };
    assert_eq!(refused(ratio(1.0)), Some("excitation_variance_ratio"));
    assert_eq!(refused(ratio(1f64.next_up())), None);
    assert_eq!(
        refused(ratio(f64::INFINITY)),
        Some("excitation_variance_ratio")
    );
    let alarm = |v| StatsParams {
        excitation_false_alarm: v,
        ..p
    };
    for v in [0.0, 1.0, f64::NAN] {
        assert_eq!(refused(alarm(v)), Some("excitation_false_alarm"), "{v}");
    }
    assert_eq!(refused(alarm(1e-300)), None);
    assert_eq!(refused(alarm(1f64.next_down())), None);
    let fractions = |unexcited, excited| StatsParams {
        unexcited_fraction: unexcited,
        excited_fraction: excited,
        ..p
    };
    for (u, e) in [(0.0, 0.9), (0.5, 0.5), (0.6, 0.5), (0.1, 1f64.next_up())] {
        assert_eq!(refused(fractions(u, e)), Some("fractions"), "{u}, {e}");
    }
    for (u, e) in [(1e-300, 0.9), (0.5, 0.5f64.next_up()), (0.1, 1.0)] {
        assert_eq!(refused(fractions(u, e)), None, "{u}, {e}");
    }
    let scatter = |v| StatsParams {
        shift_scatter: v,
        ..p
    };
    for v in [0.0, -1.0, f64::INFINITY] {
        assert_eq!(refused(scatter(v)), Some("shift_scatter"), "{v}");
    }
    assert_eq!(refused(scatter(1e-300)), None);
    let present = |v| StatsParams {
        min_present_fraction: v,
        ..p
    };
    for v in [-1e-300, 1f64.next_up(), f64::NAN] {
        assert_eq!(refused(present(v)), Some("min_present_fraction"), "{v}");
    }
    for v in [0.0, 1.0] {
        assert_eq!(refused(present(v)), None, "{v}");
    }
}
