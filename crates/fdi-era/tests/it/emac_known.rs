//! EMAC on cases of known value. For a two-state damped rotation A = rho R(theta), any
//! kappa R(phi) commutes with A and has its eigenvectors, with eigenvalues kappa e^(+-i phi).
//! Setting the Hankel blocks EMAC reads to O_last = C A^q kappa R(phi) (and likewise the
//! controllability block) makes every identified entry kappa e^(+-i phi) times its prediction,
//! so the coherence is min(kappa, 1/kappa) (1 - |phi| / 45 degrees) by its definition, whatever
//! C and B are.

use faer::Mat;
use fdi_era::{EmacBlocks, Realization};

fn rotation(angle: f64, scale: f64) -> Mat<f64> {
    let (s, c) = angle.sin_cos();
    Mat::from_fn(2, 2, |i, j| scale * [[c, -s], [s, c]][i][j])
}

fn power(a: &Mat<f64>, k: usize) -> Mat<f64> {
    let mut p = Mat::<f64>::identity(2, 2);
    for _ in 0..k {
        p = &p * a;
    }
    p
}

/// The realization with its EMAC blocks distorted by (kappa, phi) on the output side and on the
/// input side.
fn distorted(out: (f64, f64), inp: (f64, f64)) -> Realization {
    let a = rotation(0.3, 0.97);
    let b = Mat::from_fn(2, 2, |i, j| [[1.0, 0.4], [0.3, -0.8]][i][j]);
    let c = Mat::from_fn(3, 2, |i, j| [[1.0, 0.5], [0.2, -1.0], [0.7, 0.1]][i][j]);
    let mut r = Realization::new(a.clone(), b.clone(), c.clone(), Mat::zeros(3, 2), 0.01).unwrap();
    let (alpha, beta, stride) = (4, 3, 2);
    let obs = &c * power(&a, (alpha - 1) * stride) * rotation(out.1, out.0);
    let ctrl = rotation(inp.1, inp.0) * power(&a, (beta - 1) * stride) * &b;
    r.emac_blocks = Some(EmacBlocks {
        alpha,
        beta,
        stride,
        observability_last: obs,
        controllability_last: ctrl,
    });
    r
}

#[test]
fn emac_is_the_amplitude_and_phase_coherence_of_the_hankel_blocks() {
    let eighth = std::f64::consts::FRAC_PI_8;
    // (output kappa, phi), (input kappa, phi), expected output, input and product.
    let cases = [
        ((1.0, 0.0), (1.0, 0.0), 1.0, 1.0),
        ((0.5, 0.0), (2.0, 0.0), 0.5, 0.5),
        ((1.0, eighth), (1.0, -eighth / 2.0), 0.5, 0.75),
        ((0.8, eighth / 2.0), (1.25, 0.0), 0.8 * 0.75, 0.8),
        ((1.0, 2.0 * eighth), (1.0, 0.0), 0.0, 1.0),
        ((1.0, 3.0 * eighth), (0.25, 0.0), 0.0, 0.25),
    ];
    for (out, inp, want_out, want_in) in cases {
        let modes = distorted(out, inp).modes().unwrap();
        assert_eq!(modes.len(), 1);
        let m = &modes[0];
        assert!(m.oscillatory && m.stable);
        let (eo, ei, e) = (
            m.emac_output.unwrap(),
            m.emac_input.unwrap(),
            m.emac.unwrap(),
        );
        // Measured errors are at most 1.7e-16.
        assert!((eo - want_out).abs() < 1e-14, "{out:?}: output {eo}");
        assert!((ei - want_in).abs() < 1e-14, "{inp:?}: input {ei}");
        assert!((e - want_out * want_in).abs() < 1e-14, "{e}");
        // The consistency test reads the product.
        let limit = want_out * want_in;
        assert!(m.is_consistent(limit - 1e-9, 0.0));
        assert!(!m.is_consistent(limit + 1e-9, 0.0));
    }
}

#[test]
fn without_hankel_blocks_there_is_no_emac() {
    let mut r = distorted((0.5, 0.0), (1.0, 0.0));
    r.emac_blocks = None;
    let m = &r.modes().unwrap()[0];
    assert_eq!((m.emac_output, m.emac_input, m.emac), (None, None, None));
    assert!(m.is_consistent(1.0, 0.0));
}

#[test]
fn a_modes_contribution_sums_its_response_over_the_hankel_horizon() {
    // A = 0.97 R(0.3): the pole e^{0.3 i} has eigenvector psi = (1, -i) and dual row
    // w = (1, i) / 2 (w psi = 1), so the pair contributes 2 |C psi| |w B| sum_{k < h} 0.97^k,
    // over h = (alpha + beta) stride = 14 samples of the Hankel data, and 1000 without them.
    let c = [[1.0, 0.5], [0.2, -1.0], [0.7, 0.1]];
    let b = [[1.0, 0.4], [0.3, -0.8]];
    let i = faer::c64::new(0.0, 1.0);
    let one = faer::c64::new(1.0, 0.0);
    let c_psi: f64 = c
        .iter()
        .map(|row| (one * row[0] - i * row[1]).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let w_b: f64 = (0..2)
        .map(|j| ((one * b[0][j] + i * b[1][j]) * 0.5).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let want = |h: i32| 2.0 * c_psi * w_b * (1.0 - 0.97f64.powi(h)) / (1.0 - 0.97);
    let mut r = distorted((1.0, 0.0), (1.0, 0.0));
    // The pair is reported once, by its eigenvalue of positive imaginary part.
    let mode = &r.modes().unwrap()[0];
    let lambda = faer::c64::new(0.97 * 0.3f64.cos(), 0.97 * 0.3f64.sin());
    assert!(
        (mode.eigenvalue - lambda).norm() < 1e-15,
        "{}",
        mode.eigenvalue
    );
    // s = ln(lambda) / dt at dt = 0.01 s: its size, its imaginary part and -Re s / |s|.
    let s = faer::c64::new(0.97f64.ln(), 0.3) / 0.01;
    let two_pi = 2.0 * std::f64::consts::PI;
    assert!((mode.frequency_hz - 0.3 / 0.01 / two_pi).abs() < 1e-12);
    assert!((mode.natural_frequency_hz - s.norm() / two_pi).abs() < 1e-12);
    assert!((mode.damping_ratio + s.re / s.norm()).abs() < 1e-14);
    let with_blocks = mode.contribution;
    r.emac_blocks = None;
    let without = r.modes().unwrap()[0].contribution;
    for (got, h) in [(with_blocks, 14), (without, 1000)] {
        // Measured 4.4e-16 relative.
        let rel = (got / want(h) - 1.0).abs();
        assert!(rel < 1e-14, "horizon {h}: {got} vs {}", want(h));
    }
}

#[test]
fn a_pole_at_one_has_no_frequency_and_no_damping() {
    // An integrator: lambda = 1, s = 0, neither oscillatory nor stable, damping 0 (not 0/0).
    let one = Mat::from_fn(1, 1, |_, _| 1.0);
    let r = Realization::new(one.clone(), one.clone(), one, Mat::zeros(1, 1), 0.01).unwrap();
    let modes = r.modes().unwrap();
    let m = &modes[0];
    assert_eq!((m.natural_frequency_hz, m.damping_ratio), (0.0, 0.0));
    assert!(!m.oscillatory && !m.stable);
    // Its response never decays: over the 1000-sample horizon of a realization without
    // Hankel blocks it sums to |c| |b| 1000 (not the geometric series' 0/0).
    assert_eq!(m.contribution, 1000.0);
}
