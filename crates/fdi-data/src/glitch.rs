//! Gross outliers: a sample so far from its channel's typical values that it can only be a
//! recording fault (a dropped bit, a 1e300 written by a logger), found by a robust z-score
//! against the channel's median absolute deviation.

use crate::{Role, TestRecord};

/// A sample is a glitch when it is this many robust standard deviations (1.4826 times the
/// median absolute deviation) from its channel's median. Stationary vibration responses stay
/// within about 10, and a sine within 1.5; only a recording fault comes near.
pub const GLITCH_Z: f64 = 1e3;

/// One gross outlier.
#[derive(Debug, Clone, PartialEq)]
pub struct Glitch {
    /// Input or output channel.
    pub role: Role,
    /// The channel (0-based).
    pub channel: usize,
    /// The sample (0-based).
    pub sample: usize,
    /// Its value.
    pub value: f64,
    /// Its distance from the median in robust standard deviations.
    pub z: f64,
}

impl std::fmt::Display for Glitch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} sample {} is {:.3e}, {:.1e} robust standard deviations from the channel's \
             median",
            self.role,
            self.channel + 1,
            self.sample + 1,
            self.value,
            self.z
        )
    }
}

impl TestRecord {
    /// The worst gross outlier of each channel, inputs first, that stands more than
    /// [`GLITCH_Z`] robust standard deviations from its channel's median. Channels whose
    /// median absolute deviation is zero (constant, or mostly zero such as an impulse) are not
    /// judged: they have no typical spread to stand out from.
    pub fn gross_outliers(&self) -> Vec<Glitch> {
        let mut out = Vec::new();
        for (role, m) in [(Role::Input, &self.inputs), (Role::Output, &self.outputs)] {
            for j in 0..m.ncols() {
                let column: Vec<f64> = m.col(j).iter().copied().collect();
                if let Some(g) = worst(&column) {
                    out.push(Glitch {
                        role,
                        channel: j,
                        sample: g.0,
                        value: column[g.0],
                        z: g.1,
                    });
                }
            }
        }
        out
    }
}

/// The sample farthest from the median and its robust z-score, if beyond [`GLITCH_Z`].
fn worst(column: &[f64]) -> Option<(usize, f64)> {
    let median = median(column.to_vec())?;
    let spread = median_of_deviations(column, median)? * 1.4826;
    if spread <= 0.0 {
        return None;
    }
    let (k, distance) = column
        .iter()
        .map(|x| (x - median).abs())
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let z = distance / spread;
    (z > GLITCH_Z).then_some((k, z))
}

fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let middle = values.len() / 2;
    Some(*values.select_nth_unstable_by(middle, f64::total_cmp).1)
}

fn median_of_deviations(values: &[f64], center: f64) -> Option<f64> {
    median(values.iter().map(|x| (x - center).abs()).collect())
}
