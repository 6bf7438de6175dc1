//! Segments and noisy copies of a test record.

use faer::Mat;
use fdi_data::TestRecord;
use fdi_structure::rms;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The realizations made from test `k`: `segments` consecutive blocks of equal length (the
/// remainder of the record is dropped), each either kept or, with `copies > 0`, replaced by that
/// many copies with Gaussian output noise of `level` times each output's RMS in the block.
pub fn expand(
    test: &TestRecord,
    k: usize,
    segments: usize,
    copies: usize,
    level: f64,
    seed: u64,
) -> Result<Vec<TestRecord>, crate::RecordProblem> {
    let n = test.inputs.nrows();
    // The first look at a loaded test: a record made in memory (not read from a file) may
    // have inputs and outputs of different lengths.
    if test.outputs.nrows() != n {
        return Err(crate::RecordProblem::Era(
            fdi_era::EraError::LengthMismatch {
                inputs: n,
                outputs: test.outputs.nrows(),
            },
        ));
    }
    let length = n / segments.max(1);
    if length < 2 {
        return Err(crate::RecordProblem::TooShortToCut {
            samples: n,
            segments,
        });
    }
    let mut out = Vec::with_capacity(segments * copies.max(1));
    for s in 0..segments {
        let rows = s * length..(s + 1) * length;
        let block = TestRecord {
            index: test.index,
            dt: test.dt,
            inputs: test.inputs.as_ref().subrows(rows.start, length).to_owned(),
            outputs: test.outputs.as_ref().subrows(rows.start, length).to_owned(),
        };
        if copies == 0 {
            out.push(block);
            continue;
        }
        let m = block.outputs.ncols();
        let sigma: Vec<f64> = (0..m)
            .map(|i| level * rms(block.outputs.as_ref(), i))
            .collect();
        for c in 0..copies {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(((k * segments + s) * copies + c) as u64);
            let mut outputs = Mat::<f64>::zeros(length, m);
            for t in 0..length {
                for i in 0..m {
                    let e: f64 = StandardNormal.sample(&mut rng);
                    outputs[(t, i)] = block.outputs[(t, i)] + sigma[i] * e;
                }
            }
            out.push(TestRecord {
                outputs,
                ..block.clone()
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(n: usize) -> TestRecord {
        TestRecord {
            index: 0,
            dt: 0.1,
            inputs: Mat::from_fn(n, 1, |k, _| k as f64),
            outputs: Mat::from_fn(n, 2, |k, i| ((k + i) as f64).sin()),
        }
    }

    #[test]
    fn segments_are_consecutive_equal_blocks() {
        let parts = expand(&record(10), 0, 3, 0, 0.0, 0).unwrap();
        assert_eq!(parts.len(), 3);
        for (s, p) in parts.iter().enumerate() {
            assert_eq!(p.inputs.nrows(), 3);
            assert_eq!(p.inputs[(0, 0)], (3 * s) as f64);
        }
        assert!(expand(&record(5), 0, 3, 0, 0.0, 0).is_err());
    }

    #[test]
    fn inputs_and_outputs_of_different_lengths_are_an_error_not_a_panic() {
        let mut test = record(10);
        test.outputs = Mat::zeros(9, 2);
        let error = expand(&test, 0, 2, 0, 0.0, 0).unwrap_err();
        assert_eq!(
            error.to_string(),
            "inputs have 10 samples but outputs have 9"
        );
    }

    #[test]
    fn copies_add_noise_of_the_stated_level_reproducibly() {
        let base = record(4000);
        let copies = expand(&base, 2, 1, 3, 0.1, 9).unwrap();
        assert_eq!(copies.len(), 3);
        let again = expand(&base, 2, 1, 3, 0.1, 9).unwrap();
        assert!(copies[1].outputs == again[1].outputs);
        assert!(copies[0].outputs != copies[1].outputs);
        for c in &copies {
            assert!(c.inputs == base.inputs);
            let noise = &c.outputs - &base.outputs;
            for i in 0..2 {
                let ratio = rms(noise.as_ref(), i) / (0.1 * rms(base.outputs.as_ref(), i));
                assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
            }
        }
    }
}
