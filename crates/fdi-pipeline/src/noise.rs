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
use faer::linalg::solvers::Svd;
use fdi_era::{HankelSize, MarkovParameters, hankel_strided};
use serde::{Deserialize, Serialize};

use crate::error::Result;

/// A direction is identified in a single test when its singular value is this many times the
/// RMS of that test's noise along it.
pub const NOISE_MARGIN: f64 = 3.0;

/// The noise is measured on at most this many tests, spread over the set.
const NOISE_TESTS: usize = 8;

/// How a model order was chosen. Stored in baselines as its sentence, so that a file written
/// before the rule had a type still reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum OrderRule {
    /// The order the settings (or `--order`) gave.
    Configured,
    /// The Hankel singular directions that stand [`NOISE_MARGIN`] times above one test's noise.
    NoiseMargin,
    /// The largest drop of the Hankel singular values: a single record too short, or an
    /// impulse record, to measure its own noise.
    LargestGap,
}

impl OrderRule {
    const ALL: [OrderRule; 3] = [
        OrderRule::Configured,
        OrderRule::NoiseMargin,
        OrderRule::LargestGap,
    ];
}

impl std::fmt::Display for OrderRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrderRule::Configured => f.write_str("as configured"),
            OrderRule::NoiseMargin => write!(
                f,
                "automatic: the Hankel singular directions that stand {NOISE_MARGIN} times above \
                 a single test's noise"
            ),
            OrderRule::LargestGap => f.write_str("largest drop of the singular values"),
        }
    }
}

impl From<OrderRule> for String {
    fn from(rule: OrderRule) -> Self {
        rule.to_string()
    }
}

impl TryFrom<String> for OrderRule {
    type Error = String;

    fn try_from(text: String) -> std::result::Result<Self, String> {
        fdi_vocab::text_form::named(&Self::ALL, &text)
            .ok_or_else(|| format!("unknown order rule '{text}'"))
    }
}

/// The even order (at least 2) of the reference `markov` that the noise of `tests` supports,
/// among the leading `limit` directions of its Hankel matrix of `size`. `scale` converts the
/// tests' deviations to the noise of one test: 1 when `tests` are tests like the reference's
/// own, 1/sqrt(K - 1) when they are K segments of the one record `markov` came from (a segment's
/// deviation from the whole has K - 1 times the whole's variance).
pub(crate) fn noise_order(
    tests: &[&MarkovParameters],
    markov: &MarkovParameters,
    size: HankelSize,
    limit: usize,
    scale: f64,
) -> Result<usize> {
    let h = hankel_strided(markov, size.alpha, size.beta, size.stride, 0);
    let svd = h.thin_svd().map_err(|_| {
        fdi_era::EraError::Decomposition("the SVD of the reference's Hankel matrix")
    })?;
    let identified = identified_order(tests, markov, &svd, size, limit, scale);
    Ok((identified - identified % 2).max(2))
}

/// The last of the reference's leading `limit` Hankel singular directions whose singular value
/// exceeds [`NOISE_MARGIN`] times the RMS of the tests' noise along it, times `scale` (0 if
/// none), with `svd` the decomposition of the reference's Hankel matrix of `size`.
fn identified_order(
    tests: &[&MarkovParameters],
    reference: &MarkovParameters,
    svd: &Svd<f64>,
    size: HankelSize,
    limit: usize,
    scale: f64,
) -> usize {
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
        return k;
    }
    (0..k)
        .filter(|&j| sigma[j] > NOISE_MARGIN * scale * (power[j] / used as f64).sqrt())
        .map(|j| j + 1)
        .max()
        .unwrap_or(0)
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

#[cfg(test)]
mod tests {
    use faer::Mat;
    use fdi_era::{HankelSize, MarkovParameters, hankel_strided};

    /// The Markov parameters Y0 = 0, Yk = C A^(k-1) B of a 3-state system: a damped rotation
    /// (one mode, two states) and a real pole (one state), plus `noise` times a fixed pattern.
    fn markov(noise: f64, seed: u64) -> MarkovParameters {
        let (r, angle, real) = (0.95f64, 0.4f64, 0.6f64);
        let mut blocks = vec![Mat::<f64>::zeros(1, 1)];
        let mut state = seed;
        for k in 1..24 {
            let j = (k - 1) as f64;
            let rotation = r.powf(j) * (angle * j).cos();
            let pole = 0.8 * real.powf(j);
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let e = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            blocks.push(Mat::from_fn(1, 1, |_, _| rotation + pole + noise * e));
        }
        MarkovParameters::new(0.01, blocks).unwrap()
    }

    /// The noise-free reference, its 8 x 8 Hankel size and that matrix's SVD.
    fn noise_free_reference() -> (
        MarkovParameters,
        HankelSize,
        faer::linalg::solvers::Svd<f64>,
    ) {
        let reference = markov(0.0, 1);
        let size = HankelSize {
            alpha: 8,
            beta: 8,
            stride: 1,
        };
        let svd = hankel_strided(&reference, 8, 8, 1, 0).thin_svd().unwrap();
        (reference, size, svd)
    }

    #[test]
    fn an_odd_count_of_identified_directions_rounds_down_to_even() {
        let (reference, size, svd) = noise_free_reference();
        let tests: Vec<MarkovParameters> = (2..6).map(|s| markov(1e-9, s)).collect();
        let tests: Vec<&MarkovParameters> = tests.iter().collect();
        // Three directions stand far above noise of 1e-9: the mode's two and the pole's one.
        assert_eq!(
            super::identified_order(&tests, &reference, &svd, size, 8, 1.0),
            3
        );
        assert_eq!(
            super::noise_order(&tests, &reference, size, 8, 1.0).unwrap(),
            2
        );
        // Noise as large as the response leaves nothing identified: at least 2 all the same.
        let loud: Vec<MarkovParameters> = (2..6).map(|s| markov(50.0, s)).collect();
        let loud: Vec<&MarkovParameters> = loud.iter().collect();
        assert_eq!(
            super::identified_order(&loud, &reference, &svd, size, 8, 1.0),
            0
        );
        assert_eq!(
            super::noise_order(&loud, &reference, size, 8, 1.0).unwrap(),
            2
        );
    }

    #[test]
    fn the_noise_is_read_from_eight_tests_spread_over_the_set() {
        let (reference, size, svd) = noise_free_reference();
        // Of ten tests, the eight read are i * 9 / 7 for i = 0..8: 0, 1, 2, 3, 5, 6, 7, 9.
        // Tests 4 and 8 as loud as the response are never read; test 5 is.
        let order_with_loud = |loud: &[usize]| {
            let tests: Vec<MarkovParameters> = (0..10)
                .map(|t| markov(if loud.contains(&t) { 50.0 } else { 1e-9 }, t as u64 + 2))
                .collect();
            let tests: Vec<&MarkovParameters> = tests.iter().collect();
            super::identified_order(&tests, &reference, &svd, size, 8, 1.0)
        };
        assert_eq!(order_with_loud(&[4, 8]), 3);
        assert_eq!(order_with_loud(&[5]), 0);
        assert_eq!(order_with_loud(&[9]), 0);
        // A single test is read itself.
        let one = [markov(1e-9, 2)];
        let one: Vec<&MarkovParameters> = one.iter().collect();
        assert_eq!(
            super::identified_order(&one, &reference, &svd, size, 8, 1.0),
            3
        );
    }

    #[test]
    fn the_order_falls_with_the_noise_scale_and_copies_of_a_test_count_as_one() {
        let (reference, size, svd) = noise_free_reference();
        let test = markov(0.01, 7);
        let (one, four) = (vec![&test], vec![&test; 4]);
        // Scales 2^(k/2): the noise's RMS over the tests read is what counts, so four copies
        // of one test give its order, and more noise never identifies more.
        let orders: Vec<usize> = (-40..=40)
            .map(|k| {
                let scale = 2f64.powf(f64::from(k) / 2.0);
                let single = super::identified_order(&one, &reference, &svd, size, 8, scale);
                let copies = super::identified_order(&four, &reference, &svd, size, 8, scale);
                assert_eq!(single, copies, "scale {scale:e}");
                single
            })
            .collect();
        assert!(orders.windows(2).all(|w| w[1] <= w[0]), "{orders:?}");
        assert!(orders[0] >= 3 && orders[80] == 0, "{orders:?}");
    }

    #[test]
    fn an_order_rule_is_stored_as_its_sentence_and_read_back() {
        use super::OrderRule;
        let sentences = [
            (OrderRule::Configured, "as configured".to_string()),
            (
                OrderRule::NoiseMargin,
                "automatic: the Hankel singular directions that stand 3 times above a single \
                 test's noise"
                    .to_string(),
            ),
            (
                OrderRule::LargestGap,
                "largest drop of the singular values".to_string(),
            ),
        ];
        for (rule, sentence) in sentences {
            assert_eq!(String::from(rule), sentence);
            assert_eq!(OrderRule::try_from(sentence), Ok(rule));
        }
        assert_eq!(
            OrderRule::try_from("by eye".to_string()),
            Err("unknown order rule 'by eye'".to_string())
        );
    }
}

#[cfg(test)]
#[path = "noise_cap_tests.rs"]
mod cap_tests;
