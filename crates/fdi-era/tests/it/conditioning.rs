//! OKID on regressions that are ill-conditioned without any input to blame: oversampled,
//! lightly damped outputs make the output lags nearly collinear, while the input (white noise
//! through a decimation-like low-pass) excites every lag combination. The normal-equation
//! solver must then give what least squares gives, as the QR solver does.

use std::path::PathBuf;

use faer::Mat;
use fdi_era::{Okid, OkidParams, OkidSolver, Record};
use fdi_structure::{Butterworth, Excitation, Model, SimulationParams, Simulator};

/// The 6-storey shear frame of the robustness matrix (1.26-9.20 Hz, 2 % damping, two shakers,
/// six accelerometers).
fn shear_frame() -> Model {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/models/shear-frame-6.toml");
    Model::from_file(path).unwrap()
}

/// Sampled at 20 times the top mode with white noise on both shakers and 5 % output noise, then
/// decimated by 3 as the pipeline does: both channels through an 8th-order Butterworth
/// low-pass at half the new Nyquist frequency, every third sample kept.
const RAW_DT: f64 = 1.0 / (20.0 * 9.2);
const FACTOR: usize = 3;

fn simulator(model: &Model) -> Simulator {
    let params = SimulationParams {
        dt: RAW_DT,
        samples: 14_700,
        excitation: Excitation::WhiteNoise,
        noise_level: 0.05,
        seed: 1,
    };
    Simulator::new(model, &[], params).unwrap()
}

fn decimated(channels: &Mat<f64>) -> Mat<f64> {
    let dt = RAW_DT * FACTOR as f64;
    let filter = Butterworth::low_pass(0.25 / dt, 8, RAW_DT);
    let n = channels.nrows() / FACTOR;
    let mut out = Mat::<f64>::zeros(n, channels.ncols());
    for j in 0..channels.ncols() {
        let column: Vec<f64> = channels.col(j).iter().copied().collect();
        let filtered = filter.apply(&column);
        for k in 0..n {
            out[(k, j)] = filtered[k * FACTOR];
        }
    }
    out
}

fn okid(solver: OkidSolver, observer_order: usize) -> Okid {
    OkidParams {
        observer_order: Some(observer_order),
        markov_count: 60,
        regularization: 0.0,
        solver,
        target_order: None,
    }
    .check()
    .unwrap()
}

/// The largest difference between the normal-equation and the QR solvers' Markov parameters
/// over `records` records, relative to the largest QR block.
fn worst_difference(records: u64) -> f64 {
    let model = shear_frame();
    let sim = simulator(&model);
    let dt = RAW_DT * FACTOR as f64;
    // The observer order the pipeline chooses for these records.
    let (normal, qr) = (
        okid(OkidSolver::NormalEquations, 17),
        okid(OkidSolver::Qr, 17),
    );
    let mut worst = 0.0f64;
    for index in 0..records {
        let test = sim.simulate(index);
        let (u, y) = (decimated(&test.inputs), decimated(&test.outputs));
        let record = Record::new(dt, u.as_ref(), y.as_ref()).unwrap();
        let n = normal.estimate(&record).unwrap();
        let q = qr.estimate(&record).unwrap();
        // The case this file is about: the squared condition beyond the 1e8 at which the
        // solver looks at the input lags' own.
        assert!(
            n.condition > 1e8,
            "record {index}: condition {:.2e}",
            n.condition
        );
        worst = worst.max(n.markov.relative_difference(&q.markov));
    }
    worst
}

#[test]
fn normal_equations_match_qr_when_only_the_outputs_are_collinear() {
    // Measured over 60 records: at most 4.6e-11 of the largest block apart. Setting the input
    // lag combinations near the Nyquist frequency aside (what the solver did before it asked
    // the input lags' own condition) put them 0.14 apart on most records and 0.23 on the worst.
    let worst = worst_difference(60);
    assert!(worst < 1e-9, "the solvers differ by {worst:.3e}");
}

/// A sweep from 0.63 to 11.5 Hz at 46 Hz (5 times the top mode, as the robustness matrix's
/// swept condition), with output noise at `noise_level`: the input lags above the sweep carry
/// nothing.
fn swept_record(model: &Model, index: u64, noise_level: f64) -> fdi_structure::TestRecord {
    let params = SimulationParams {
        dt: 1.0 / (5.0 * 9.2),
        samples: 3650,
        excitation: Excitation::Sweep {
            f0_hz: 0.63,
            f1_hz: 11.5,
        },
        noise_level,
        seed: 1,
    };
    Simulator::new(model, &[], params).unwrap().simulate(index)
}

#[test]
fn input_lags_are_set_aside_for_a_sweep_and_not_for_a_decimated_white_input() {
    let model = shear_frame();
    // The observer orders the pipeline chooses for these records.
    let (swept, white) = (
        okid(OkidSolver::NormalEquations, 15),
        okid(OkidSolver::NormalEquations, 17),
    );
    let sim = simulator(&model);
    let dt = RAW_DT * FACTOR as f64;
    for index in 0..4 {
        let test = swept_record(&model, index, 0.05);
        let record = Record::new(test.dt, test.inputs.as_ref(), test.outputs.as_ref()).unwrap();
        let e = swept.estimate(&record).unwrap();
        // The path under test: the normal equations beyond 1e8 (4.2e11 measured), not the
        // truncated solve of a regression without a unique solution.
        assert!(e.deficient_rank.is_none() && (1e8..1e12).contains(&e.condition));
        assert!(e.insignificant > 0, "sweep {index}: nothing set aside");
        let test = sim.simulate(index);
        let (u, y) = (decimated(&test.inputs), decimated(&test.outputs));
        let record = Record::new(dt, u.as_ref(), y.as_ref()).unwrap();
        let e = white.estimate(&record).unwrap();
        assert_eq!(e.insignificant, 0, "white {index}: directions set aside");
    }
}

#[test]
fn normal_equations_beyond_their_limit_give_way_to_the_truncated_solve() {
    // The 5-DOF model with 10 observer lags and outputs nearly noise-free: the lagged outputs
    // the 10 states already explain are told apart only by noise at 1e-6 or 1e-7, which
    // puts the normal equations' condition beyond 1e12 (2.4e13 and 2.5e15 measured). The
    // truncated solve of the regressor takes over, reporting the regressor's own condition
    // (its square root, 5.0e6 and 5.0e7), and sets the 40 noise directions of the lagged
    // outputs aside, where the noise level is all they carry.
    // The QR solver hands over beyond 1e4, the square root of where the normal equations
    // start to look at directions (1e8).
    let model = crate::common::five_dof();
    for (solver, noise) in [
        (OkidSolver::NormalEquations, 1e-6),
        (OkidSolver::NormalEquations, 1e-7),
        (OkidSolver::Qr, 1e-6),
    ] {
        let okid = OkidParams {
            observer_order: Some(10),
            solver,
            ..OkidParams::default()
        }
        .check()
        .unwrap();
        let (_, truth) = crate::common::true_markov(&model, okid.params().markov_count);
        let test = crate::common::simulate(&model, 2000, noise, 1, 0);
        let e = okid.estimate(&crate::common::record(&test)).unwrap();
        assert!(
            (1e6..1e12).contains(&e.condition),
            "{solver:?}, noise {noise:e}: condition {:e}",
            e.condition
        );
        assert_eq!(e.insignificant, 40, "{solver:?}, noise {noise:e}");
        // Set aside as insignificant, not truncated: every singular value lies above the
        // truncation (1e-10 of the largest), so the solution is unique.
        assert_eq!(e.deficient_rank, None, "{solver:?}, noise {noise:e}");
        // The Markov parameters' error follows the noise (0.37 of it measured).
        let err = e.markov.relative_difference(&truth);
        assert!(err < 4.0 * noise, "{solver:?}, noise {noise:e}: {err:e}");
    }
}

#[test]
fn a_sweeps_markov_parameters_are_those_of_the_structure_less_the_unexcited_band() {
    // The input lags are solved direction by direction, given the output lags' least-squares
    // coefficients: the Markov parameters then differ from the structure's only by what the
    // sweep leaves unexcited above 11.5 Hz, 6.2 % of the largest block at 5 % noise and 2.5 %
    // at 0.1 % (measured). Solving the input lags against the wrong remainder (the output
    // lags' share added instead of taken off, or taken with the input lags) puts them 3 to
    // 450 times the largest block off.
    let model = shear_frame();
    let okid = okid(OkidSolver::NormalEquations, 15);
    for noise in [0.05, 1e-3] {
        let test = swept_record(&model, 0, noise);
        let record = Record::new(test.dt, test.inputs.as_ref(), test.outputs.as_ref()).unwrap();
        let e = okid.estimate(&record).unwrap();
        assert!(e.deficient_rank.is_none() && (1e8..1e12).contains(&e.condition));
        assert!(e.insignificant > 0, "noise {noise:e}: nothing set aside");
        let d = model.state_space().unwrap().discretize(test.dt).unwrap();
        let truth = fdi_era::MarkovParameters::new(test.dt, d.markov_parameters(60)).unwrap();
        let err = e.markov.relative_difference(&truth);
        assert!(err < 0.5, "noise {noise:e}: {err:e} of the largest block");
    }
}

#[test]
fn a_dead_actuators_record_is_left_to_least_squares() {
    // The sweep's force recorded but not applied: the outputs are noise that no input
    // direction explains. Every direction would be set aside, which would claim a structure
    // that does not respond; the regression is left to least squares instead, nothing set
    // aside (32 directions would be).
    let model = shear_frame();
    let okid = okid(OkidSolver::NormalEquations, 15);
    let test = swept_record(&model, 0, 0.05);
    let mut state = 11u64;
    let noise = Mat::from_fn(test.outputs.nrows(), test.outputs.ncols(), |_, _| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    });
    let record = Record::new(test.dt, test.inputs.as_ref(), noise.as_ref()).unwrap();
    let e = okid.estimate(&record).unwrap();
    assert!(e.deficient_rank.is_none() && (1e8..1e12).contains(&e.condition));
    assert_eq!(e.insignificant, 0);
    assert_eq!(e.markov.len(), 60);
    assert!(e.markov.blocks().iter().all(|b| b.is_all_finite()));
}
