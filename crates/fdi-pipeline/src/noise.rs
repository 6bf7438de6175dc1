//! The reference's order from the noise of single tests.
//!
//! The largest drop of the Hankel singular values fails when a few modes dominate the response:
//! the drop after them dwarfs the one to the noise, and the order comes out a fraction of the
//! structure's. The healthy tests say instead what a single test can identify. With the
//! reference's Hankel matrix H = U S V', the deviation E_t = H(Y_t) - H of one test's is its
//! noise, and |E_t v_k| is how much of it falls along the k-th right singular direction (to
//! first order, how far that test moves the k-th singular value and its left vector). A
//! direction is identified in single tests when sigma_k exceeds [`NOISE_MARGIN`] times the RMS
//! of |E_t v_k| over up to [`NOISE_TESTS`] tests. The order is the last direction that is,
//! rounded down to even. Noise concentrated elsewhere (poorly excited high modes, say) does
//! not cap the order of the directions it leaves alone, as one global noise level would.

use faer::Mat;
use fdi_era::{HankelSize, MarkovParameters, hankel_strided};

/// A direction is identified in a single test when its singular value is this many times the
/// RMS of that test's noise along it.
pub const NOISE_MARGIN: f64 = 3.0;

/// The noise is measured on at most this many tests, spread over the set.
const NOISE_TESTS: usize = 8;

/// The last of the reference's leading `limit` Hankel singular directions whose singular value
/// exceeds [`NOISE_MARGIN`] times the RMS of the tests' noise along it (0 if none), with the
/// Hankel matrix of `size`; `None` if the reference's Hankel matrix has no SVD.
pub(crate) fn identified_order(
    tests: &[&MarkovParameters],
    reference: &MarkovParameters,
    size: HankelSize,
    limit: usize,
) -> Option<usize> {
    let h = hankel_strided(reference, size.alpha, size.beta, size.stride, 0);
    let svd = h.thin_svd().ok()?;
    let sigma: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let k = limit.min(sigma.len());
    let v = svd.V().subcols(0, k);
    let n = tests.len();
    let picks = NOISE_TESTS.min(n);
    let mut power = vec![0.0; k];
    let mut used = 0;
    for k_test in (0..picks).map(|i| {
        if picks > 1 {
            i * (n - 1) / (picks - 1)
        } else {
            0
        }
    }) {
        let Some(diff) = difference(tests[k_test], reference) else {
            continue;
        };
        let e = hankel_strided(&diff, size.alpha, size.beta, size.stride, 0);
        let ev: Mat<f64> = &e * v;
        for (j, p) in power.iter_mut().enumerate() {
            *p += ev.col(j).squared_norm_l2();
        }
        used += 1;
    }
    if used == 0 {
        return Some(k);
    }
    Some(
        (0..k)
            .filter(|&j| sigma[j] > NOISE_MARGIN * (power[j] / used as f64).sqrt())
            .map(|j| j + 1)
            .max()
            .unwrap_or(0),
    )
}

fn difference(a: &MarkovParameters, b: &MarkovParameters) -> Option<MarkovParameters> {
    let blocks = a
        .blocks()
        .iter()
        .zip(b.blocks())
        .map(|(x, y)| x - y)
        .collect();
    MarkovParameters::new(a.dt(), blocks).ok()
}
