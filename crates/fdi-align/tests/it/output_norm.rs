//! n_cc's input-normal norm against hand computations. For a realization of the reference's
//! own system the output map is the reference's C, and |C Q1|_F^2 is the sum of the squared
//! Markov parameters C A^(k s) B over the blocks of Q1 (k = 0..b-1, stride s), whatever
//! coordinates the realization comes in. With A = diag(0.5, -0.25), B = [1; 2], C = [1, 1]
//! those are h_k = 0.5^k + 2 (-0.25)^k: 3, 0, 0.375, 0.09375 for b = 4, s = 1, so
//! |C Q1|_F^2 = 9.1494140625 exactly, where the plain |C|_F is sqrt(2). The other cases were
//! summed the same way in Python. Measured relative errors are at most 2.9e-16; tolerances 1e-14.

use faer::Mat;
use fdi_align::{AlignParams, Aligner};
use fdi_era::Realization;

fn system(b: &[&[f64]], c: &[&[f64]]) -> Realization {
    let a = Mat::from_fn(2, 2, |i, j| if i == j { [0.5, -0.25][i] } else { 0.0 });
    let b = Mat::from_fn(2, b[0].len(), |i, j| b[i][j]);
    let c = Mat::from_fn(c.len(), 2, |i, j| c[i][j]);
    let d = Mat::zeros(c.nrows(), b.ncols());
    Realization::new(a, b, c, d, 0.01).unwrap()
}

/// The same system in coordinates z = T x, T = [[2, 1], [0, 1]].
fn moved(r: &Realization) -> Realization {
    let t = Mat::from_fn(2, 2, |i, j| [[2.0, 1.0], [0.0, 1.0]][i][j]);
    let t_inv = Mat::from_fn(2, 2, |i, j| [[0.5, -0.5], [0.0, 1.0]][i][j]);
    r.similarity(t.as_ref(), t_inv.as_ref()).unwrap()
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-14 * want
}

#[test]
fn the_output_norm_is_that_of_the_markov_parameters_the_reference_excites() {
    let reference = system(&[&[1.0], &[2.0]], &[&[1.0, 1.0]]);
    for (stride, want) in [
        (None, 9.149_414_062_5f64.sqrt()),
        (Some(2), 3.024_207_083_764_088),
    ] {
        let params = AlignParams {
            stride,
            ..AlignParams::default()
        };
        let aligner = Aligner::new(&reference, params).unwrap();
        for r in [reference.clone(), moved(&reference)] {
            let aligned = aligner.align(&r).unwrap();
            let got = aligned.output_norm;
            assert!(close(got, want), "stride {stride:?}: {got} vs {want}");
            // The output map itself is the reference's C, whose plain norm is sqrt(2). Measured
            // within 1.1e-15 of it; allowed 1e-13.
            let c = &aligned.output_map;
            assert!((c[(0, 0)] - 1.0).abs() < 1e-13 && (c[(0, 1)] - 1.0).abs() < 1e-13);
        }
    }
}

#[test]
fn a_sensor_gain_scales_the_output_norm() {
    let reference = system(&[&[1.0], &[2.0]], &[&[1.0, 1.0]]);
    let aligner = Aligner::new(&reference, AlignParams::default()).unwrap();
    let mut weak = moved(&reference);
    weak.c = 0.25 * &weak.c;
    let got = aligner.align(&weak).unwrap().output_norm;
    let want = 0.25 * 9.149_414_062_5f64.sqrt();
    assert!(close(got, want), "{got} vs {want}");
}

#[test]
fn several_inputs_and_outputs_sum_every_markov_entry() {
    // B = [[1, 0], [2, 1]], C = [[1, 1], [1, -1]]: two blocks of Q1 (2n / 2 inputs), and the
    // entries of C B and C A B squared sum to 13.125; the plain |C|_F is 2.
    let reference = system(&[&[1.0, 0.0], &[2.0, 1.0]], &[&[1.0, 1.0], &[1.0, -1.0]]);
    let aligner = Aligner::new(&reference, AlignParams::default()).unwrap();
    let got = aligner.align(&moved(&reference)).unwrap().output_norm;
    let want = 13.125f64.sqrt();
    assert!(close(got, want), "{got} vs {want}");
}
