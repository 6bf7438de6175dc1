//! The observer-order scan against independent truths: the observability index of noise-free
//! data, the criterion recomputed from an explicit least-squares fit, and the rule that a lost
//! output can only raise the order.

use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use fdi_era::{Record, scan_observer_order};
use fdi_structure::TestRecord;

use crate::common::*;

#[test]
fn noise_free_data_take_one_lag_past_the_observability_index() {
    // The 5-DOF chain has 10 states. Five outputs observe them in 2 steps, one output in 10:
    // the regression fits exactly from there on, and the scan takes one lag more.
    let tests = two_tests(3000, 0.0, 3);
    let all: Vec<Record<'_>> = tests.iter().map(record).collect();
    let scan = scan_observer_order(&all, 1).unwrap();
    assert!(scan.exact);
    assert_eq!(scan.chosen, 3);
    assert!(scan.loss_orders.is_empty() && scan.sensor_loss.is_none());
    let one: Vec<Record<'_>> = tests.iter().map(|t| first_outputs(t, 1)).collect();
    let scan = scan_observer_order(&one, 1).unwrap();
    assert!(scan.exact);
    // One output of ten lightly damped states is an ill-conditioned regression: explicit QR
    // fits it exactly at p = 10, while the normal equations the scan works on (condition
    // squared) leave a relative residual of 1.5e-4 there and 6e-5 at p = 11, inside the
    // exact-fit band (1e-8 in variance) only from p = 11. The choice may then be one lag
    // late, never early.
    assert!((11..=12).contains(&scan.chosen), "{}", scan.chosen);
    assert!(scan.relative_residual[9] > 1e-5 && scan.relative_residual[9] < 1e-3);
    // A minimum above that is respected.
    assert_eq!(scan_observer_order(&all, 6).unwrap().chosen, 6);
}

/// Two tests of the 5-DOF chain (streams 0 and 1 of `seed`), for a scan over several records.
fn two_tests(samples: usize, noise: f64, seed: u64) -> Vec<TestRecord> {
    let model = five_dof();
    (0..2)
        .map(|k| simulate(&model, samples, noise, seed, k))
        .collect()
}

/// Each output's residual sum of squares over its own, of order p on rows `cap..N`, from an
/// explicit QR least-squares fit of each output.
fn variance_by_qr(rec: &Record<'_>, p: usize, cap: usize) -> Vec<f64> {
    let phi = fdi_era::internals::regressor(rec, p);
    let (n, m) = (rec.samples(), rec.n_outputs());
    let rows = n - cap;
    let x = phi.as_ref().subrows(cap - p, rows).to_owned();
    let y = Mat::from_fn(rows, m, |k, i| rec.outputs[(k + cap, i)]);
    let coef = x.qr().solve_lstsq(&y);
    let residual = &y - &x * &coef;
    (0..m)
        .map(|i| residual.col(i).squared_norm_l2() / y.col(i).squared_norm_l2())
        .collect()
}

/// BIC of order p on rows `cap..N` from [`variance_by_qr`].
fn bic_by_qr(rec: &Record<'_>, p: usize, cap: usize) -> f64 {
    let (n, r, m) = (rec.samples(), rec.n_inputs(), rec.n_outputs());
    let rows = (n - cap) as f64;
    let q = (r + p * (r + m)) as f64;
    let fit: f64 = variance_by_qr(rec, p, cap)
        .iter()
        .map(|v| rows * v.ln())
        .sum();
    fit + rows.ln() * m as f64 * q
}

/// The relative RMS residual of order p: over outputs and then records, the mean of
/// sqrt(RSS / TSS).
fn relative_residual_by_qr(all: &[Record<'_>], p: usize, cap: usize) -> f64 {
    let per_record = all.iter().map(|rec| {
        let v = variance_by_qr(rec, p, cap);
        v.iter().map(|s| s.sqrt()).sum::<f64>() / v.len() as f64
    });
    per_record.sum::<f64>() / all.len() as f64
}

#[test]
fn the_criterion_is_that_of_explicit_least_squares() {
    let tests = two_tests(2000, 0.05, 4);
    let all: Vec<Record<'_>> = tests.iter().map(record).collect();
    let scan = scan_observer_order(&all, 1).unwrap();
    let cap = scan.orders.len();
    for p in [1, 3, scan.chosen, cap] {
        let want: f64 = all.iter().map(|rec| bic_by_qr(rec, p, cap)).sum();
        let got = scan.criterion[p - 1];
        assert!(
            (got - want).abs() < 1e-6 * want.abs(),
            "p = {p}: {got} vs {want}"
        );
        let want = relative_residual_by_qr(&all, p, cap);
        let got = scan.relative_residual[p - 1];
        // 1.1e-10 apart measured (the scan's ridge and Cholesky against QR).
        assert!((got - want).abs() < 1e-8 * want, "p = {p}: {got} vs {want}");
    }
    // The choice is the criterion's minimum, or the largest order a single loss needs.
    let best = (1..=cap)
        .min_by(|a, b| scan.criterion[a - 1].total_cmp(&scan.criterion[b - 1]))
        .unwrap();
    assert_eq!(scan.loss_orders.len(), 5);
    let worst = scan.loss_orders.iter().copied().max().unwrap();
    assert_eq!(scan.chosen, best.max(worst));
    match scan.sensor_loss {
        Some(i) => assert!(scan.loss_orders[i] == scan.chosen && scan.chosen > best),
        None => assert_eq!(scan.chosen, best),
    }
    // The minimum lies clear of the top of the range searched.
    assert!(
        scan.chosen + (cap / 4).max(2) <= cap,
        "{} of {cap}",
        scan.chosen
    );
}

#[test]
fn a_zero_channel_or_mismatched_records_stop_the_scan_by_name() {
    use fdi_era::EraError;
    let test = simulate(&five_dof(), 1000, 0.01, 3, 0);
    // An output, then an input, read as zero throughout: the scan names the channel, 1-based.
    let silenced: [(Edit, _); 2] = [
        (|t, k| t.outputs[(k, 2)] = 0.0, ("output", 3)),
        (|t, k| t.inputs[(k, 1)] = 0.0, ("input", 2)),
    ];
    for (edit, channel) in silenced {
        let silent = edit_samples(test.clone(), edit);
        let err = scan_observer_order(&[record(&silent)], 1).unwrap_err();
        assert!(
            matches!(err, EraError::ScanSilentChannel { what, column } if (what, column) == channel),
            "{err}"
        );
    }
    let err = scan_observer_order(&[record(&test), first_outputs(&test, 4)], 1).unwrap_err();
    assert_second_record_differs(err, 4);
    assert!(matches!(
        scan_observer_order(&[], 1),
        Err(EraError::Empty { .. })
    ));
}

#[test]
fn a_channel_alive_only_in_its_last_sample_is_named_by_its_lag_columns() {
    use fdi_era::EraError;
    // Nonzero only in the last sample: its sum of squares over the regression rows is
    // positive, but every lagged copy of it (which ends one sample earlier) is zero, so the
    // scan finds it among the lag columns, u(k - 1) and y(k - 1), rather than as a target or
    // as u(k). Every channel position is tried: 3 inputs and 5 outputs.
    let test = simulate(&five_dof(), 1000, 0.01, 3, 0);
    let last = test.samples() - 1;
    let (r, m) = (test.inputs.ncols(), test.outputs.ncols());
    let channels = (0..r)
        .map(|j| ("input", j))
        .chain((0..m).map(|i| ("output", i)));
    for (what, index) in channels {
        let late = edit_samples(test.clone(), |t, k| {
            if k < last {
                match what {
                    "input" => t.inputs[(k, index)] = 0.0,
                    _ => t.outputs[(k, index)] = 0.0,
                }
            }
        });
        let err = scan_observer_order(&[record(&late)], 1).unwrap_err();
        assert!(
            matches!(err, EraError::ScanSilentChannel { what: w, column } if (w, column) == (what, index + 1)),
            "{what} {}: {err}",
            index + 1
        );
    }
}

#[test]
fn a_scan_stopped_by_the_record_length_still_reports_every_lost_outputs_order() {
    // 300 samples of 3 inputs and 5 outputs support p = 8 at most (8 + 4 (3 + 64) = 276): the
    // scan's first range is all there is, and the order chosen lies at its top, so no wider
    // range follows. Each output left out still gets its order (empty only for one output or
    // noise-free data), none above the order chosen.
    let test = simulate(&five_dof(), 300, 0.05, 3, 0);
    let scan = scan_observer_order(&[record(&test)], 1).unwrap();
    assert!(!scan.exact);
    assert_eq!(scan.orders, (1..=8).collect::<Vec<_>>());
    assert_eq!(scan.chosen, 8);
    assert_eq!(scan.loss_orders.len(), 5, "{:?}", scan.loss_orders);
    assert!(
        scan.loss_orders.iter().all(|p| (1..=8).contains(p)),
        "{:?}",
        scan.loss_orders
    );
    // The loss named is the first that needs the most lags, when that is more than the
    // criterion's own minimum.
    let best = (1..=8)
        .min_by(|a, b| scan.criterion[a - 1].total_cmp(&scan.criterion[b - 1]))
        .unwrap();
    let most = scan.loss_orders.iter().copied().max().unwrap();
    let first_most = scan.loss_orders.iter().position(|&p| p == most);
    assert!(most > best, "{best} {:?}", scan.loss_orders);
    assert!(scan.loss_orders.iter().filter(|&&p| p == most).count() > 1);
    assert_eq!(scan.sensor_loss, first_most);
    // 150 samples support p = 4, where the criterion's own minimum lies: still no wider
    // range, still every loss's order, and none raises the order.
    let short = simulate(&five_dof(), 150, 0.05, 3, 0);
    let scan = scan_observer_order(&[record(&short)], 1).unwrap();
    assert_eq!(scan.orders, [1, 2, 3, 4]);
    let best = (1..=4)
        .min_by(|a, b| scan.criterion[a - 1].total_cmp(&scan.criterion[b - 1]))
        .unwrap();
    assert_eq!((scan.chosen, best), (4, 4));
    assert_eq!(scan.loss_orders.len(), 5, "{:?}", scan.loss_orders);
    assert_eq!(scan.sensor_loss, None);
    // A single output has no other to do without.
    let one = scan_observer_order(&[first_outputs(&test, 1)], 1).unwrap();
    assert!(!one.exact);
    assert!(
        one.loss_orders.is_empty() && one.sensor_loss.is_none(),
        "{one:?}"
    );
}

#[test]
fn the_scan_widens_until_its_minimum_is_clear_of_the_top_and_then_stops() {
    // 3000 samples support p = 60. The range doubles from 1..8 while the minimum lies within
    // a quarter of the top (at least 2): 1..16 ends with it above 12, 1..32 has it at 24 or
    // below, and the scan stops there rather than going on to 60.
    let test = simulate(&five_dof(), 3000, 0.05, 3, 0);
    let scan = scan_observer_order(&[record(&test)], 1).unwrap();
    assert_eq!(fdi_era::max_observer_order(3, 5, 3000), 60);
    assert_eq!(scan.orders, (1..=32).collect::<Vec<_>>());
    assert!((13..=24).contains(&scan.chosen), "{}", scan.chosen);
    assert_eq!(scan.criterion.len(), 32);
}

#[test]
fn each_lost_outputs_order_is_that_of_the_record_without_it() {
    // The regression a dead output i leaves is the full regression of the record with output
    // i removed: the minimum of that record's explicit least-squares criterion over the same
    // rows is the scan's order for the loss of i.
    let test = simulate(&five_dof(), 1500, 0.05, 3, 0);
    let scan = scan_observer_order(&[record(&test)], 1).unwrap();
    let cap = scan.orders.len();
    assert_eq!(scan.loss_orders.len(), 5);
    for lost in 0..5 {
        let kept: Vec<usize> = (0..5).filter(|&i| i != lost).collect();
        let outputs = Mat::from_fn(test.outputs.nrows(), 4, |k, c| test.outputs[(k, kept[c])]);
        let without = Record::new(test.dt, test.inputs.as_ref(), outputs.as_ref()).unwrap();
        let criterion: Vec<f64> = (1..=cap).map(|p| bic_by_qr(&without, p, cap)).collect();
        let best = (1..=cap)
            .min_by(|a, b| criterion[a - 1].total_cmp(&criterion[b - 1]))
            .unwrap();
        assert_eq!(scan.loss_orders[lost], best, "output {} lost", lost + 1);
    }
}
