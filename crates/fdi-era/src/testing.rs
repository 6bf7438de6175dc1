//! Random test systems shared by the test suites of the analysis crates.

use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;

use crate::error::Result;
use crate::realization::Realization;

/// A random stable discrete system of order n with well-separated eigenvalues (pairs at radii
/// 0.5-0.95, one real eigenvalue if n is odd), in random well-conditioned coordinates, drawn
/// from the uniform numbers `u` in [0, 1) (reused cyclically).
pub fn random_stable_system(n: usize, r: usize, m: usize, u: &[f64]) -> Result<Realization> {
    let mut next = {
        let mut i = 0;
        move || {
            i += 1;
            u[(i - 1) % u.len()]
        }
    };
    let pairs = n / 2;
    let mut a = Mat::<f64>::zeros(n, n);
    for p in 0..pairs {
        let rho = 0.5 + 0.45 * next();
        let theta = (p as f64 + 0.3 + 0.4 * next()) / pairs as f64 * 3.0;
        let (s, c) = theta.sin_cos();
        a[(2 * p, 2 * p)] = rho * c;
        a[(2 * p, 2 * p + 1)] = -rho * s;
        a[(2 * p + 1, 2 * p)] = rho * s;
        a[(2 * p + 1, 2 * p + 1)] = rho * c;
    }
    if n % 2 == 1 {
        a[(n - 1, n - 1)] = 0.3 + 0.5 * next();
    }
    let t = Mat::from_fn(n, n, |i, j| {
        f64::from(u8::from(i == j)) + 0.3 * (next() - 0.5)
    });
    let t_inv = t.partial_piv_lu().inverse();
    let b = Mat::from_fn(n, r, |_, _| 2.0 * next() - 1.0);
    let c = Mat::from_fn(m, n, |_, _| 2.0 * next() - 1.0);
    let d = Mat::from_fn(m, r, |_, _| 2.0 * next() - 1.0);
    Realization::new(&t * &a * &t_inv, &t * &b, &c * &t_inv, d, 0.01)
}

#[cfg(test)]
mod tests {
    use faer::c64;

    use super::*;

    #[test]
    fn the_eigenvalues_are_the_drawn_pairs_and_real_pole_whatever_the_coordinates() {
        let u = [
            0.13, 0.71, 0.42, 0.96, 0.05, 0.58, 0.33, 0.87, 0.24, 0.66, 0.49, 0.91, 0.17,
        ];
        for n in [4, 5, 7] {
            let system = random_stable_system(n, 2, 3, &u).unwrap();
            let pairs = n / 2;
            let mut want = Vec::new();
            for p in 0..pairs {
                let rho = 0.5 + 0.45 * u[2 * p];
                let theta = (p as f64 + 0.3 + 0.4 * u[2 * p + 1]) / pairs as f64 * 3.0;
                want.push(c64::from_polar(rho, theta));
                want.push(c64::from_polar(rho, -theta));
            }
            if n % 2 == 1 {
                want.push(c64::new(0.3 + 0.5 * u[2 * pairs], 0.0));
            }
            // Measured to 4.6e-16.
            let got = system.a.eigenvalues().unwrap();
            assert_eq!(got.len(), n);
            for w in &want {
                let nearest = got
                    .iter()
                    .map(|g| (g - w).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest < 1e-14, "n = {n}: {w} missing from {got:?}");
            }
            // D is drawn uniform on [-1, 1): of 6 draws from u, some fall either side of 0.5.
            let d: Vec<f64> = (0..3)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| system.d[(i, j)])
                .collect();
            assert!(d.iter().all(|v| (-1.0..1.0).contains(v)), "{d:?}");
            assert!(
                d.iter().any(|v| *v < 0.0) && d.iter().any(|v| *v > 0.0),
                "{d:?}"
            );
            // Not the block-diagonal coordinates the poles were drawn in.
            assert!(system.a[(0, n - 1)].abs() > 1e-3, "{:?}", system.a);
        }
    }
}
