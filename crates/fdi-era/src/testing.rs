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
