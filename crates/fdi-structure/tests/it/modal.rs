use faer::Mat;

use crate::common::*;

fn assert_table(got: &[f64], want: &[f64], what: &str) {
    // The table has five decimals, so 1e-5 Hz allows its rounding and nothing more.
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= 1e-5, "{what} mode {}: {g} vs {w}", i + 1);
    }
}

#[test]
fn five_dof_matrices_are_those_of_eq4() {
    let model = five_dof();
    let m = model.mass_matrix();
    let k = model.stiffness_matrix();
    let m_eq4 = [100.0, 30.0, 50.0, 70.0, 90.0];
    let k_eq4 = [
        [13.0, -5.0, 0.0, 0.0, 0.0],
        [-5.0, 6.0, -1.0, 0.0, 0.0],
        [0.0, -1.0, 10.0, -9.0, 0.0],
        [0.0, 0.0, -9.0, 14.0, -5.0],
        [0.0, 0.0, 0.0, -5.0, 12.0],
    ];
    for i in 0..5 {
        for j in 0..5 {
            assert_eq!(m[(i, j)], if i == j { m_eq4[i] } else { 0.0 });
            assert_eq!(k[(i, j)], k_eq4[i][j] * 1e4);
        }
    }
}

#[test]
fn five_dof_frequencies_match_the_reference_table() {
    let modal = five_dof().modal().unwrap();
    assert_table(&modal.natural_frequencies_hz, &F_N_HEALTHY, "f_n healthy");
    assert_table(&modal.damped_frequencies_hz, &F_D_HEALTHY, "f_d healthy");
    assert_eq!(modal.damping_ratios, vec![0.03, 0.025, 0.02, 0.015, 0.01]);
}

#[test]
fn damaged_five_dof_frequencies_match_the_reference_table() {
    // The paper's structural case: m4 and k2 halved (1-based, as in the CLI spec).
    let changes = ["mass:4:scale=0.5", "spring:2:scale=0.5"].map(structural);
    let damaged = five_dof().with_changes(&changes).unwrap();
    let modal = damaged.modal().unwrap();
    assert_table(&modal.natural_frequencies_hz, &F_N_DAMAGED, "f_n damaged");
    assert_table(&modal.damped_frequencies_hz, &F_D_DAMAGED, "f_d damaged");
}

#[test]
fn mode_shapes_are_mass_normalised_and_solve_the_eigenproblem() {
    let model = five_dof();
    let modal = model.modal().unwrap();
    let (m, k, phi) = (
        model.mass_matrix(),
        model.stiffness_matrix(),
        &modal.mode_shapes,
    );
    let gram = phi.transpose() * &m * phi;
    let omegas = modal.circular_frequencies();
    for i in 0..5 {
        for j in 0..5 {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((gram[(i, j)] - want).abs() < 1e-12);
        }
        let residual = &k * phi.col(i) - omegas[i] * omegas[i] * (&m * phi.col(i));
        assert!(residual.norm_l2() < 1e-9 * omegas[i] * omegas[i]);
    }
}

#[test]
fn modal_damping_matrix_gives_the_requested_ratios() {
    // The poles of the continuous model are -zeta w +- i w sqrt(1 - zeta^2).
    let model = five_dof();
    let modal = model.modal().unwrap();
    let ss = model.state_space().unwrap();
    let mut poles: Vec<_> =
        ss.a.eigenvalues()
            .unwrap()
            .into_iter()
            .filter(|p| p.im > 0.0)
            .collect();
    poles.sort_by(|a, b| a.im.total_cmp(&b.im));
    for (i, p) in poles.iter().enumerate() {
        let wn = (p.re * p.re + p.im * p.im).sqrt();
        assert!((-p.re / wn - modal.damping_ratios[i]).abs() < 1e-10);
        let f_d = p.im / (2.0 * std::f64::consts::PI);
        assert!((f_d - modal.damped_frequencies_hz[i]).abs() < 1e-9);
    }
}

#[test]
fn rayleigh_damping_follows_its_formula() {
    let text = std::fs::read_to_string(fixture("models/five-dof.toml"))
        .unwrap()
        .replace(
            "modal = [0.03, 0.025, 0.02, 0.015, 0.01]",
            "rayleigh = { mass = 0.5, stiffness = 2e-4 }",
        );
    let model = fdi_structure::Model::from_toml_str(&text).unwrap();
    let modal = model.modal().unwrap();
    for (w, z) in modal
        .circular_frequencies()
        .iter()
        .zip(&modal.damping_ratios)
    {
        assert!((z - (0.5 / (2.0 * w) + 2e-4 * w / 2.0)).abs() < 1e-14);
    }
    let c = model.damping_matrix().unwrap();
    let expected = 0.5 * model.mass_matrix() + 2e-4 * model.stiffness_matrix();
    assert!((&c - &expected).norm_max() < 1e-9);
}

#[test]
fn discrete_poles_are_exponentials_of_the_continuous_ones() {
    let model = five_dof();
    let ss = model.state_space().unwrap();
    let dt = 0.02;
    let d = ss.discretize(dt).unwrap();
    let mut cont: Vec<_> = ss.a.eigenvalues().unwrap();
    let mut disc: Vec<_> = d.a.eigenvalues().unwrap();
    let key = |z: &faer::c64| (z.im.atan2(z.re) * 1e6).round() as i64;
    let mut expected: Vec<faer::c64> = cont
        .drain(..)
        .map(|s| {
            let r = (s.re * dt).exp();
            faer::c64::new(r * (s.im * dt).cos(), r * (s.im * dt).sin())
        })
        .collect();
    expected.sort_by_key(key);
    disc.sort_by_key(key);
    for (e, g) in expected.iter().zip(&disc) {
        assert!((e - g).norm() < 1e-12, "{e:?} vs {g:?}");
    }
    let _ = Mat::<f64>::zeros(1, 1);
}
