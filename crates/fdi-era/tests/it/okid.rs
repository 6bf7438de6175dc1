use faer::Mat;
use fdi_era::{
    EraParams, MarkovParameters, OkidParams, OkidSolver, OrderSelection,
    system_markov_from_observer,
};

use crate::common::*;

fn okid(p: usize, count: usize, solver: OkidSolver) -> fdi_era::Okid {
    OkidParams {
        observer_order: Some(p),
        markov_count: count,
        regularization: 0.0,
        solver,
        target_order: None,
    }
    .check()
    .unwrap()
}

fn era10() -> fdi_era::Era {
    EraParams {
        stride: 1,
        alpha: Some(20),
        beta: Some(20),
        order: OrderSelection::Fixed(10),
    }
    .check()
    .unwrap()
}

#[test]
fn recursion_uses_every_term_including_d() {
    // Observer Markov parameters of a known system and observer gain, built from their
    // definition: Ybar_i^u = C Abar^(i-1) (B + G D), Ybar_i^y = -C Abar^(i-1) G, Abar = A + G C.
    let a = Mat::from_fn(3, 3, |i, j| {
        [[0.5, 0.2, 0.0], [-0.1, 0.7, 0.3], [0.0, -0.2, 0.6]][i][j]
    });
    let b = Mat::from_fn(3, 2, |i, j| [[1.0, 0.0], [0.5, -1.0], [0.0, 2.0]][i][j]);
    let c = Mat::from_fn(2, 3, |i, j| [[1.0, 0.0, 1.0], [0.0, 2.0, -1.0]][i][j]);
    let d = Mat::from_fn(2, 2, |i, j| [[0.3, -0.2], [0.1, 0.4]][i][j]);
    let g = Mat::from_fn(3, 2, |i, j| [[-0.2, 0.1], [0.0, -0.3], [0.1, 0.0]][i][j]);
    let abar = &a + &g * &c;
    let bu = &b + &g * &d;
    let p = 60; // Abar^60 is negligible.
    let mut power = Mat::<f64>::identity(3, 3);
    let mut observer = Vec::new();
    for _ in 0..p {
        observer.push((&c * &power * &bu, -1.0 * (&c * &power * &g)));
        power = &power * &abar;
    }
    let got = system_markov_from_observer(&d, &observer, 30);
    let mut ab = b.clone();
    for (k, yk) in got.iter().enumerate() {
        let want = if k == 0 {
            d.clone()
        } else {
            let y = &c * &ab;
            ab = &a * &ab;
            y
        };
        assert!((yk - &want).norm_max() < 1e-12, "Y{k}");
    }
    // Dropping the i = k term (the one multiplying Y0 = D) breaks Y1 already.
    let y1_wrong = &observer[0].0;
    assert!((y1_wrong - &c * &b).norm_max() > 1e-2);
}

fn check_noise_free(model: &fdi_structure::Model, solver: OkidSolver) {
    // p = 2: two past output vectors of 5 sensors span the 10 states exactly, so the noise-free
    // regression has a unique solution.
    let test = simulate(model, 2000, 0.0, 3, 0);
    let estimate = okid(2, 41, solver).estimate(&record(&test)).unwrap();
    let (_, truth) = true_markov(model, 41);
    let err = estimate.markov.relative_difference(&truth);
    assert!(err < 1e-8, "{solver:?}: Markov parameters off by {err:e}");
    let modes = era10().realize(&estimate.markov).unwrap().modes().unwrap();
    let exact = damped_frequencies(model);
    assert_eq!(modes.len(), 5);
    for (i, mode) in modes.iter().enumerate() {
        assert!(
            (mode.frequency_hz - exact[i]).abs() < 1e-6,
            "mode {}",
            i + 1
        );
        assert!(
            (mode.frequency_hz - F_D_TABLE[i]).abs() < 1e-5,
            "mode {}",
            i + 1
        );
        assert!(mode.emac.unwrap() > 0.999 && mode.mpc > 0.999);
    }
}

#[test]
fn noise_free_displacement_data_give_the_exact_markov_parameters() {
    let model = five_dof();
    check_noise_free(&model, OkidSolver::NormalEquations);
    check_noise_free(&model, OkidSolver::Qr);
}

#[test]
fn noise_free_accelerometer_data_give_the_exact_markov_parameters() {
    let model = five_dof_accelerometers();
    check_noise_free(&model, OkidSolver::NormalEquations);
    check_noise_free(&model, OkidSolver::Qr);
}

#[test]
fn normal_equations_equal_the_explicit_regressor_gram() {
    let model = five_dof();
    let test = simulate(&model, 300, 0.05, 1, 0);
    let rec = record(&test);
    let p = 7;
    let (g, rhs) = fdi_era::internals::normal_equations(&rec, p);
    let phi = fdi_era::internals::regressor(&rec, p);
    let g_direct = phi.transpose() * &phi;
    let target = test.outputs.as_ref().subrows(p, 300 - p);
    let rhs_direct = phi.transpose() * target;
    // q = r + p (r + m) unknowns: 3 + 7 * 8 for 3 inputs and 5 outputs.
    assert_eq!(
        (g.nrows(), g.ncols(), rhs.nrows(), rhs.ncols()),
        (59, 59, 59, 5)
    );
    // Entries span inputs (~1) and outputs (~1e-5): compare each entry to its own scale.
    for i in 0..g.nrows() {
        for j in 0..g.ncols() {
            let scale = (g_direct[(i, i)] * g_direct[(j, j)]).sqrt();
            assert!(
                (g[(i, j)] - g_direct[(i, j)]).abs() < 1e-10 * scale,
                "G({i}, {j})"
            );
        }
        for j in 0..rhs.ncols() {
            let scale = (g_direct[(i, i)] * target.col(j).squared_norm_l2()).sqrt();
            assert!(
                (rhs[(i, j)] - rhs_direct[(i, j)]).abs() < 1e-10 * scale,
                "R({i}, {j})"
            );
        }
    }
}

#[test]
fn five_percent_noise_keeps_frequencies_and_damping_close() {
    let model = five_dof();
    let exact = model.modal().unwrap();
    let okid = okid(10, 41, OkidSolver::NormalEquations);
    for index in 0..5 {
        let test = simulate(&model, 4000, 0.05, 17, index);
        let estimate = okid.estimate(&record(&test)).unwrap();
        let modes = era10().realize(&estimate.markov).unwrap().modes().unwrap();
        assert_eq!(modes.len(), 5);
        for (i, mode) in modes.iter().enumerate() {
            let f = exact.damped_frequencies_hz[i];
            let rel = (mode.frequency_hz - f).abs() / f;
            // Measured over the 25 modes: frequency within 1.6e-4, damping within 8.6e-4
            // (6.9 % of the lightest damping). The limits are 12x and 6x that: these are the
            // scatter of estimates from noisy records, not a rounding error.
            assert!(
                rel < 2e-3,
                "test {index} mode {}: {} vs {f} Hz",
                i + 1,
                mode.frequency_hz
            );
            let dz = (mode.damping_ratio - exact.damping_ratios[i]).abs();
            assert!(
                dz < 0.005,
                "test {index} mode {}: damping off by {dz}",
                i + 1
            );
        }
    }
}

#[test]
fn two_data_sets_give_the_same_system() {
    let model = five_dof();
    let okid = okid(2, 41, OkidSolver::Qr);
    let a = simulate(&model, 1500, 0.0, 1, 0);
    let b = simulate(&model, 2500, 0.0, 2, 7);
    let ra = era10()
        .realize(&okid.estimate(&record(&a)).unwrap().markov)
        .unwrap();
    let rb = era10()
        .realize(&okid.estimate(&record(&b)).unwrap().markov)
        .unwrap();
    let (ma, mb) = (ra.modes().unwrap(), rb.modes().unwrap());
    for (x, y) in ma.iter().zip(&mb) {
        assert!((x.eigenvalue - y.eigenvalue).norm() < 1e-9);
    }
    let ya = ra.markov_parameters(60).unwrap();
    let yb = rb.markov_parameters(60).unwrap();
    assert!(ya.relative_difference(&yb) < 1e-8);
}

#[test]
fn averaging_reduces_the_noise() {
    let model = five_dof();
    let okid = okid(10, 41, OkidSolver::NormalEquations);
    let (_, truth) = true_markov(&model, 41);
    let sets: Vec<MarkovParameters> = (0..16)
        .map(|k| {
            okid.estimate(&record(&simulate(&model, 2000, 0.05, 5, k)))
                .unwrap()
                .markov
        })
        .collect();
    let single = sets[0].relative_difference(&truth);
    let mean = MarkovParameters::average(&sets)
        .unwrap()
        .relative_difference(&truth);
    assert!(mean < 0.5 * single, "average {mean:e} vs single {single:e}");
}

#[test]
fn the_largest_observer_order_keeps_four_samples_per_unknown() {
    // 60 lags at most, and at most 600 unknowns per output: (600 - 3) / 15 = 39 for 3 + 12.
    assert_eq!(fdi_era::max_observer_order(3, 5, 100_000), 60);
    assert_eq!(fdi_era::max_observer_order(3, 12, 100_000), 39);
    // Short records lower it until the regression has four samples per unknown.
    let p = fdi_era::max_observer_order(3, 5, 300);
    assert!(300 >= p + 4 * (3 + 8 * p) && 300 < (p + 1) + 4 * (3 + 8 * (p + 1)));
    // Exactly four samples per unknown is enough: p = 8 needs 8 + 4 (3 + 64) = 276 samples.
    assert_eq!(fdi_era::max_observer_order(3, 5, 276), 8);
    assert_eq!(fdi_era::max_observer_order(3, 5, 275), 7);
    // A record too short for any order still gets order 1, which OKID then refuses by name.
    assert_eq!(fdi_era::max_observer_order(3, 5, 10), 1);
}

#[test]
fn the_observer_order_scan_reads_as_one_line() {
    let mut scan = fdi_era::ObserverOrderScan {
        chosen: 8,
        orders: (1..=16).collect(),
        criterion: vec![0.0; 16],
        relative_residual: vec![0.1; 16],
        exact: false,
        sensor_loss: None,
        loss_orders: Vec::new(),
        records: 4,
    };
    assert_eq!(
        scan.describe(),
        "observer order 8 (minimum of the information criterion BIC of the one-step \
         prediction residual over p = 1..16 on 4 records)"
    );
    scan.sensor_loss = Some(2);
    scan.records = 1;
    assert_eq!(
        scan.describe(),
        "observer order 8 (minimum of the information criterion BIC of the one-step \
         prediction residual over p = 1..16 on the record, enough for the observer to do \
         without output 3)"
    );
    scan.exact = true;
    scan.chosen = 5;
    scan.orders = (1..=6).collect();
    assert_eq!(
        scan.describe(),
        "observer order 5 (noise-free data: one lag above the first exact fit, over p = 1..6 \
         on the record)"
    );
}

#[test]
fn both_solvers_report_the_same_residuals() {
    // The normal-equation residual comes from the Gram matrix, the QR one from the regressor.
    let model = five_dof();
    let test = simulate(&model, 1500, 0.05, 8, 0);
    let rec = record(&test);
    let a = okid(6, 41, OkidSolver::NormalEquations)
        .estimate(&rec)
        .unwrap();
    let b = okid(6, 41, OkidSolver::Qr).estimate(&rec).unwrap();
    for (x, y) in a.residual_rms.iter().zip(&b.residual_rms) {
        assert!((x - y).abs() < 1e-6 * y, "{x} vs {y}");
    }
    // With 5 % white measurement noise the one-step residual is at least that noise.
    let clean = simulate(&model, 1500, 0.0, 8, 0);
    for (i, r) in a.residual_rms.iter().enumerate() {
        let sigma = 0.05 * fdi_structure::rms(clean.outputs.as_ref(), i);
        assert!(
            *r > 0.9 * sigma && *r < 2.0 * sigma,
            "output {}: {r} vs noise {sigma}",
            i + 1
        );
    }
}

#[test]
fn a_known_order_raises_the_observer_order() {
    // 5 outputs: an order of 40 needs p >= 2 * 40 / 5 = 16.
    let model = five_dof();
    let test = simulate(&model, 3000, 0.05, 4, 0);
    let rec = record(&test);
    let plain = OkidParams {
        markov_count: 41,
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    // From the data alone the criterion asks for fewer lags than an order of 40 needs.
    let from_data = plain.estimate(&rec).unwrap().observer_order;
    assert!((8..16).contains(&from_data), "{from_data}");
    let raised = OkidParams {
        markov_count: 41,
        target_order: Some(40),
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    assert_eq!(raised.estimate(&rec).unwrap().observer_order, 16);
    // An explicit observer order wins.
    let fixed = OkidParams {
        observer_order: Some(3),
        target_order: Some(40),
        ..OkidParams::default()
    }
    .check()
    .unwrap();
    assert_eq!(fixed.estimate(&rec).unwrap().observer_order, 3);
}

#[test]
fn both_solvers_solve_the_same_ridge_problem() {
    // A ridge lambda on the unit diagonal of the Jacobi-scaled normal equations is the
    // least-squares problem of the column-scaled regressor stacked on sqrt(lambda) I: the
    // Cholesky and the QR solvers must agree, and differ from the plain solve.
    let model = five_dof();
    let test = simulate(&model, 1500, 0.05, 4, 0);
    let rec = record(&test);
    let ridge = |solver, regularization| {
        OkidParams {
            observer_order: Some(6),
            markov_count: 30,
            regularization,
            solver,
            target_order: None,
        }
        .check()
        .unwrap()
        .estimate(&rec)
        .unwrap()
        .markov
    };
    let normal = ridge(OkidSolver::NormalEquations, 0.5);
    let qr = ridge(OkidSolver::Qr, 0.5);
    let plain = ridge(OkidSolver::Qr, 0.0);
    let apart = normal.relative_difference(&qr);
    let shrunk = plain.relative_difference(&qr);
    // Measured 1.0e-15 apart; the ridge moves the estimate by 0.90 of its largest block.
    assert!(apart < 1e-13, "the solvers differ by {apart:e}");
    assert!(shrunk > 0.3, "the ridge moved it by {shrunk:e} only");
}
