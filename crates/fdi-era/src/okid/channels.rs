//! Channel checks: constant, silent, spiky and proportional channels, named in errors.

use faer::MatRef;

use crate::error::{EraError, Result};
use crate::record::Record;

/// Channels [`Okid::estimate_dropping_constant`](super::Okid::estimate_dropping_constant) left out (0-based indices).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct DroppedChannels {
    /// Constant inputs.
    pub inputs: Vec<usize>,
    /// Constant outputs.
    pub outputs: Vec<usize>,
}

impl DroppedChannels {
    /// No channel was left out.
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty() && self.outputs.is_empty()
    }
}

/// Fails with [`EraError::SilentChannel`] or [`EraError::ConstantChannel`] for the first input
/// or output of `record` that is constant over the record.
pub fn check_channels(record: &Record<'_>) -> Result<()> {
    ChannelStats::of(record).check_constant(record)
}

/// Like [`check_channels`] for the outputs only (an impulse record's inputs are zero but for
/// their pulses).
pub fn check_outputs(record: &Record<'_>) -> Result<()> {
    match (0..record.n_outputs()).find(|&i| Stat::of(record.outputs, i).is_constant()) {
        Some(i) => Err(constant_error("output", record.outputs, i)),
        None => Ok(()),
    }
}

/// The outputs of `record` that are constant over it (0-based): what a stuck or disconnected
/// sensor looks like.
pub fn constant_outputs(record: &Record<'_>) -> Vec<usize> {
    (0..record.n_outputs())
        .filter(|&i| Stat::of(record.outputs, i).is_constant())
        .collect()
}

/// Range of one channel, from a single pass over it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stat {
    lo: f64,
    hi: f64,
    pub(super) peak: f64,
}

impl Stat {
    pub(super) fn of(m: MatRef<'_, f64>, j: usize) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut visit = |x: f64| {
            if x < lo {
                lo = x;
            }
            if x > hi {
                hi = x;
            }
        };
        match m.col(j).try_as_col_major() {
            Some(col) => col.as_slice().iter().for_each(|&x| visit(x)),
            None => m.col(j).iter().for_each(|&x| visit(x)),
        }
        Self {
            lo,
            hi,
            peak: lo.abs().max(hi.abs()),
        }
    }

    /// All samples agree to 1e-12 of the largest magnitude: a constant carries no dynamic
    /// information and makes every lag of it the same regressor.
    pub(super) fn is_constant(&self) -> bool {
        self.hi - self.lo <= 1e-12 * self.peak
    }

    /// The power of two at or below the peak (1 for a silent channel).
    pub(super) fn scale(&self) -> f64 {
        crate::binary_scale(self.peak)
    }
}

/// [`Stat`] of every input and output.
pub(super) struct ChannelStats {
    pub(super) inputs: Vec<Stat>,
    pub(super) outputs: Vec<Stat>,
}

impl ChannelStats {
    pub(super) fn of(record: &Record<'_>) -> Self {
        Self {
            inputs: (0..record.n_inputs())
                .map(|j| Stat::of(record.inputs, j))
                .collect(),
            outputs: (0..record.n_outputs())
                .map(|i| Stat::of(record.outputs, i))
                .collect(),
        }
    }

    pub(super) fn check_constant(&self, record: &Record<'_>) -> Result<()> {
        for (what, list, m) in [
            ("input", &self.inputs, record.inputs),
            ("output", &self.outputs, record.outputs),
        ] {
            if let Some(j) = list.iter().position(Stat::is_constant) {
                return Err(constant_error(what, m, j));
            }
        }
        Ok(())
    }
}

fn constant_error(what: &'static str, m: MatRef<'_, f64>, j: usize) -> EraError {
    let value = m.col(j).iter().next().copied().unwrap_or(0.0);
    if value == 0.0 {
        EraError::SilentChannel {
            what,
            column: j + 1,
        }
    } else {
        EraError::ConstantChannel {
            what,
            column: j + 1,
            value,
        }
    }
}

/// Replaces a rank-deficiency or overflow error by a more specific one when a channel is to
/// blame: values lost to underflow, a single spike that dwarfs the rest of the channel, or two
/// proportional channels (cosine within 1e-9 of one). No observer order fixes those.
pub(super) fn explain_failure(err: EraError, record: &Record<'_>) -> EraError {
    if !matches!(
        err,
        EraError::RankDeficient { .. } | EraError::NumericalFailure(_)
    ) {
        return err;
    }
    let (r, m) = (record.n_inputs(), record.n_outputs());
    for (what, mat) in [("input", record.inputs), ("output", record.outputs)] {
        for j in 0..mat.ncols() {
            let col = mat.col(j);
            let (at, peak) = col.iter().enumerate().fold((0, 0.0f64), |(i, p), (k, x)| {
                if x.abs() > p { (k, x.abs()) } else { (i, p) }
            });
            let energy: f64 = col.iter().map(|x| (x / peak).powi(2)).sum();
            if peak > 0.0 && energy < 1.0 / 0.999 {
                return EraError::SpikeChannel {
                    what,
                    column: j + 1,
                    sample: at + 1,
                    value: col[at],
                };
            }
        }
    }
    let channel = |c: usize| {
        if c < r {
            ("input", c + 1, record.inputs.col(c))
        } else {
            ("output", c - r + 1, record.outputs.col(c - r))
        }
    };
    for a in 0..r + m {
        for b in a + 1..r + m {
            let (wa, ia, ca) = channel(a);
            let (wb, ib, cb) = channel(b);
            let dot: f64 = ca.iter().zip(cb.iter()).map(|(x, y)| x * y).sum();
            let cosine = dot / (ca.norm_l2() * cb.norm_l2());
            if cosine.abs() > 1.0 - 1e-9 {
                return EraError::ProportionalChannels {
                    first: format!("{wa} {ia}"),
                    second: format!("{wb} {ib}"),
                };
            }
        }
    }
    err
}

#[cfg(test)]
mod tests {
    use faer::Mat;

    use super::*;

    /// 64 samples of 2 inputs and 4 outputs, every channel varying and no two proportional,
    /// then `edit` applied.
    fn channels(edit: impl Fn(&mut Mat<f64>, &mut Mat<f64>)) -> (Mat<f64>, Mat<f64>) {
        let wave = |k: usize, c: usize| ((k * (c + 2) * 7 % 31) as f64 * 0.4 + c as f64).sin();
        let mut u = Mat::from_fn(64, 2, wave);
        let mut y = Mat::from_fn(64, 4, |k, c| wave(k, c + 2));
        edit(&mut u, &mut y);
        (u, y)
    }

    #[test]
    fn constant_and_silent_channels_are_named_one_based_inputs_first() {
        let (u, y) = channels(|u, y| {
            u.col_mut(1).fill(0.0);
            y.col_mut(2).fill(-0.75);
        });
        let record = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap();
        let err = check_channels(&record).unwrap_err();
        assert!(
            matches!(
                err,
                EraError::SilentChannel {
                    what: "input",
                    column: 2
                }
            ),
            "{err}"
        );
        // An impulse record's quiet inputs are not checked.
        let err = check_outputs(&record).unwrap_err();
        assert!(
            matches!(err, EraError::ConstantChannel { what: "output", column: 3, value } if value == -0.75),
            "{err}"
        );
        let (u, y) = channels(|_, y| {
            y.col_mut(0).fill(2.0);
            y.col_mut(3).fill(0.0);
        });
        let record = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap();
        assert_eq!(constant_outputs(&record), [0, 3]);
        let (u, y) = channels(|_, _| {});
        let record = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap();
        assert!(check_channels(&record).is_ok());
        assert!(check_outputs(&record).is_ok());
        assert!(constant_outputs(&record).is_empty());
    }

    #[test]
    fn a_channel_is_constant_within_1e_12_of_its_peak_and_scaled_by_a_power_of_two() {
        // 1024 + 2^-30 differs from 1024 by 9.1e-13 of the peak; 1024 + 2^-29 by 1.8e-12.
        for (step, constant) in [(2f64.powi(-30), true), (2f64.powi(-29), false)] {
            let m = Mat::from_fn(5, 1, |k, _| 1024.0 + if k == 3 { step } else { 0.0 });
            let stat = Stat::of(m.as_ref(), 0);
            assert_eq!(stat.is_constant(), constant, "{step:e}");
            assert_eq!(stat.peak, 1024.0 + step);
            assert_eq!(stat.scale(), 1024.0);
        }
        let m = Mat::from_fn(4, 1, |k, _| [-0.3, 0.1, 0.2, -0.05][k]);
        let stat = Stat::of(m.as_ref(), 0);
        assert_eq!((stat.peak, stat.scale()), (0.3, 0.25));
        assert!(!stat.is_constant());
    }

    #[test]
    fn a_failure_no_channel_explains_is_returned_unchanged_in_any_units() {
        for unit in [1.0, 1e3] {
            let (u, y) = channels(|u, y| {
                *u *= unit;
                *y *= unit;
            });
            let record = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap();
            let rank = EraError::RankDeficient {
                observer_order: 4,
                condition: 1e17,
            };
            let err = explain_failure(rank, &record);
            assert!(
                matches!(err, EraError::RankDeficient { observer_order: 4, condition } if condition == 1e17),
                "{unit}: {err}"
            );
            let err = explain_failure(EraError::NumericalFailure("x"), &record);
            assert!(
                matches!(err, EraError::NumericalFailure("x")),
                "{unit}: {err}"
            );
        }
        // The same data with output 4 a copy of input 1 scaled: now a channel is to blame.
        let (u, y) = channels(|u, y| {
            let copy = Mat::from_fn(64, 1, |k, _| -2.0 * u[(k, 0)]);
            y.col_mut(3).copy_from(copy.col(0));
        });
        let record = Record::new(0.01, u.as_ref(), y.as_ref()).unwrap();
        let err = explain_failure(EraError::NumericalFailure("x"), &record);
        assert!(
            matches!(&err, EraError::ProportionalChannels { first, second } if first == "input 1" && second == "output 4"),
            "{err}"
        );
    }
}
