//! Coefficients and evidence of a healthy set, for the rule tests to change one thing in.

use fdi_expert::{Coefficients, Evidence};

/// Every coefficient at 1, the healthy n_cc known, C peaking weakly at row 2 (1-based).
pub fn healthy() -> Coefficients {
    Coefficients {
        a_dis_chg: 1.0,
        b_dis_chg: 1.0,
        c_dis_chg: 1.0,
        n_cc: 12.0,
        c_disrow_peak: 1.0,
        f_chg: 1.0,
        c_disrow_peak_row: Some(1),
        n_cc_healthy: Some(12.0),
        f_chg_median: Some(1.0),
    }
}

/// Healthy but for the frequencies: f_chg from the means at `mean`, from the medians at
/// `median`.
pub fn frequencies_moved(mean: f64, median: f64) -> Coefficients {
    Coefficients {
        f_chg: mean,
        f_chg_median: Some(median),
        ..healthy()
    }
}

/// Four outputs and `inputs` inputs, every gain 1 and on its healthy mean, misfit as healthy.
pub fn evidence(inputs: usize) -> Evidence {
    Evidence {
        output_gains: vec![1.0; 4],
        input_gains: vec![1.0; inputs],
        output_deviations: vec![0.5, -0.3, 0.2, -0.1],
        input_deviations: vec![0.1; inputs],
        misfit_chg: Some(1.0),
        ..Evidence::inputs(inputs)
    }
}
