//! Evidence that needs no alignment: the gain of every output and input and the misfit of the
//! current Markov parameters against the healthy ones, and how much of each mode's healthy
//! excitation the current tests still give it.
//!
//! A sensor whose gain changes by g scales its row of every Markov parameter by g, an actuator
//! its column; neither changes anything else. So each test's Markov parameters Y are fitted to
//! the healthy mean X as Y(i, j, k) ~ g_i X(i, j, k) h_j (least squares over lags 1..L,
//! alternating between g and h; the common factor is fixed by setting the median output gain to
//! 1, or the median input gain when there are more inputs than outputs). What the gains cannot
//! explain, relative to the energy of X, is the *misfit*. Healthy tests are fitted against the
//! mean of the others (leave one out), which gives the test-to-test scatter of every gain.
//!
//! The misfit of one test mixes its noise with any systematic change, and noise grows whenever
//! a failed channel lowers the signal (a dead actuator, an input that is not recorded). So the
//! misfit compared is that of the *mean* current Markov parameters against the healthy mean, in
//! units of what the two sets' scatter alone would give it, s_c / N_c + s_h / N_h (s the mean
//! squared deviation of one test from its set's mean, over the energy of X), and never of less
//! than [`MISFIT_EFFECT`]: at most about 1 for two healthy sets, whatever their noise and
//! size, and far above it when the dynamics changed.

use faer::Mat;
use fdi_era::{MarkovParameters, Mode};
use serde::{Deserialize, Serialize};

use crate::error::{PipelineError, Result};

/// A gain's test-to-test standard deviation is taken as at least this: a 1 % gain change is
/// the finest a structural test resolves, whatever the averaging of many tests suggests.
pub const GAIN_SCATTER_FLOOR: f64 = 0.01;

/// A systematic misfit is measured against at least this, (2 %)^2 of the healthy energy: the
/// excitation and the signal-to-noise ratio alone move OKID's estimates by that much (a dead
/// actuator or a doubled one moves the 5-DOF study's by 0.5 to 0.9 % RMS with the Markov
/// parameters' shape untouched), so only a change beyond it speaks of the dynamics. A 5 %
/// spring loss there gives 9 %.
pub const MISFIT_EFFECT: f64 = 4e-4;

/// Alternating least-squares sweeps of the gain fit (it converges in a few for gain faults).
const SWEEPS: usize = 60;

/// The gains and misfit of one test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GainFit {
    /// Output gains g.
    pub outputs: Vec<f64>,
    /// Input gains h.
    pub inputs: Vec<f64>,
    /// Residual energy over the reference's energy.
    pub misfit: f64,
}

/// Sums over lags 1.. of Y X, X X and Y Y, per output and input.
struct Products {
    yx: Mat<f64>,
    xx: Mat<f64>,
    yy: Mat<f64>,
}

fn products(y: &MarkovParameters, x: &MarkovParameters) -> Products {
    let (m, r) = (x.n_outputs(), x.n_inputs());
    let mut p = Products {
        yx: Mat::zeros(m, r),
        xx: Mat::zeros(m, r),
        yy: Mat::zeros(m, r),
    };
    for k in 1..x.len().min(y.len()) {
        let (a, b) = (y.get(k), x.get(k));
        for i in 0..m {
            for j in 0..r {
                p.yx[(i, j)] += a[(i, j)] * b[(i, j)];
                p.xx[(i, j)] += b[(i, j)] * b[(i, j)];
                p.yy[(i, j)] += a[(i, j)] * a[(i, j)];
            }
        }
    }
    p
}

fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => 1.0,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

fn fit(p: &Products) -> GainFit {
    let (m, r) = (p.xx.nrows(), p.xx.ncols());
    let mut g = vec![1.0; m];
    let mut h = vec![1.0; r];
    // Each half-sweep is the exact least-squares update of one group with the other fixed.
    let update = |gain: &mut [f64], other: &[f64], entry: &dyn Fn(usize, usize) -> (f64, f64)| {
        for (a, slot) in gain.iter_mut().enumerate() {
            let (num, den) = other.iter().enumerate().fold((0.0, 0.0), |(n, d), (b, o)| {
                let (yx, xx) = entry(a, b);
                (n + yx * o, d + xx * o * o)
            });
            *slot = if den > 0.0 { num / den } else { 0.0 };
        }
    };
    for _ in 0..SWEEPS {
        update(&mut g, &h, &|i, j| (p.yx[(i, j)], p.xx[(i, j)]));
        update(&mut h, &g, &|j, i| (p.yx[(i, j)], p.xx[(i, j)]));
    }
    // Fix the common factor on the larger group, whose median one fault cannot move.
    let c = if m >= r { median(&g) } else { 1.0 / median(&h) };
    if c.is_finite() && c != 0.0 {
        g.iter_mut().for_each(|x| *x /= c);
        h.iter_mut().for_each(|x| *x *= c);
    }
    let energy: f64 = (0..m)
        .flat_map(|i| (0..r).map(move |j| (i, j)))
        .map(|(i, j)| p.xx[(i, j)])
        .sum();
    let mut residual = 0.0;
    for (i, gi) in g.iter().enumerate() {
        for (j, hj) in h.iter().enumerate() {
            let s = gi * hj;
            residual += p.yy[(i, j)] - 2.0 * s * p.yx[(i, j)] + s * s * p.xx[(i, j)];
        }
    }
    GainFit {
        outputs: g,
        inputs: h,
        misfit: if energy > 0.0 {
            residual.max(0.0) / energy
        } else {
            0.0
        },
    }
}

/// The healthy side: the mean Markov parameters and the scatter of the leave-one-out fits.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GainBaseline {
    /// Mean healthy Markov parameters, the reference of every fit.
    pub mean: MarkovParameters,
    /// Per output, the mean and standard deviation of the healthy leave-one-out gains.
    pub output_mean: Vec<f64>,
    /// See `output_mean`.
    pub output_sd: Vec<f64>,
    /// Per input, the same.
    pub input_mean: Vec<f64>,
    /// See `input_mean`.
    pub input_sd: Vec<f64>,
    /// Scatter of one healthy test about the healthy mean: sum |Y_t - X|^2 / ((N - 1) |X|^2).
    pub scatter: f64,
    /// Healthy tests.
    pub tests: usize,
}

/// The current tests' gains against the healthy ones.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GainComparison {
    /// Per output, mean current gain over mean healthy gain.
    pub output_gains: Vec<f64>,
    /// Per input, the same.
    pub input_gains: Vec<f64>,
    /// Per output, (current - healthy mean gain) in standard errors.
    pub output_deviations: Vec<f64>,
    /// Per input, the same.
    pub input_deviations: Vec<f64>,
    /// Misfit of the mean current Markov parameters against the healthy mean, after the
    /// gains (relative to the healthy energy).
    pub misfit: f64,
    /// What the scatter of the two sets alone gives that misfit, s_c / N_c + s_h / N_h.
    pub misfit_noise: f64,
    /// misfit / max(misfit_noise, [`MISFIT_EFFECT`]).
    pub misfit_chg: f64,
}

fn mean_sd(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = values.clone().count().max(1) as f64;
    let mean = values.clone().sum::<f64>() / n;
    let var = values.map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

fn column(fits: &[GainFit], pick: impl Fn(&GainFit) -> f64 + Copy) -> (f64, f64) {
    mean_sd(fits.iter().map(pick))
}

impl GainBaseline {
    /// Fits every healthy test against the mean of the others.
    pub fn fit(healthy: &[&MarkovParameters]) -> Result<Self> {
        let n = healthy.len();
        if n < 2 {
            return Err(PipelineError::Mismatch(
                "the gain scatter needs at least two healthy tests".into(),
            ));
        }
        let owned: Vec<MarkovParameters> = healthy.iter().map(|m| (*m).clone()).collect();
        let mean = MarkovParameters::average(&owned)?;
        let fits: Vec<GainFit> = healthy
            .iter()
            .map(|y| {
                let others = leave_out(&mean, y, n)?;
                Ok(fit(&products(y, &others)))
            })
            .collect::<Result<_>>()?;
        let (m, r) = (mean.n_outputs(), mean.n_inputs());
        let outputs: Vec<(f64, f64)> = (0..m).map(|i| column(&fits, |f| f.outputs[i])).collect();
        let inputs: Vec<(f64, f64)> = (0..r).map(|j| column(&fits, |f| f.inputs[j])).collect();
        Ok(Self {
            output_mean: outputs.iter().map(|x| x.0).collect(),
            output_sd: outputs.iter().map(|x| x.1).collect(),
            input_mean: inputs.iter().map(|x| x.0).collect(),
            input_sd: inputs.iter().map(|x| x.1).collect(),
            scatter: scatter(healthy, &mean),
            mean,
            tests: n,
        })
    }

    /// Fits every current test against the healthy mean and compares.
    pub fn compare(&self, current: &[&MarkovParameters]) -> GainComparison {
        let fits: Vec<GainFit> = current
            .iter()
            .map(|y| fit(&products(y, &self.mean)))
            .collect();
        let (nh, nc) = (self.tests as f64, fits.len().max(1) as f64);
        let side =
            |healthy_mean: &[f64], healthy_sd: &[f64], pick: &dyn Fn(&GainFit, usize) -> f64| {
                let mut gains = Vec::with_capacity(healthy_mean.len());
                let mut deviations = Vec::with_capacity(healthy_mean.len());
                for (i, (&hm, &hs)) in healthy_mean.iter().zip(healthy_sd).enumerate() {
                    let (cm, cs) = mean_sd(fits.iter().map(|f| pick(f, i)));
                    let se = (hs.max(GAIN_SCATTER_FLOOR).powi(2) / nh
                        + cs.max(GAIN_SCATTER_FLOOR).powi(2) / nc)
                        .sqrt();
                    gains.push(if hm != 0.0 { cm / hm } else { cm });
                    deviations.push((cm - hm) / se);
                }
                (gains, deviations)
            };
        let (output_gains, output_deviations) =
            side(&self.output_mean, &self.output_sd, &|f, i| f.outputs[i]);
        let (input_gains, input_deviations) =
            side(&self.input_mean, &self.input_sd, &|f, j| f.inputs[j]);
        let owned: Vec<MarkovParameters> = current.iter().map(|m| (*m).clone()).collect();
        let (misfit, misfit_noise) = match MarkovParameters::average(&owned) {
            Ok(mean) => {
                let systematic = fit(&products(&mean, &self.mean)).misfit;
                let noise = self.scatter / nh
                    + if current.len() > 1 {
                        scatter(current, &mean) / nc
                    } else {
                        // One test has no scatter of its own: take the healthy one's.
                        self.scatter / nc
                    };
                (systematic, noise)
            }
            Err(_) => (0.0, 0.0),
        };
        GainComparison {
            output_gains,
            input_gains,
            output_deviations,
            input_deviations,
            misfit,
            misfit_noise,
            misfit_chg: misfit / misfit_noise.max(MISFIT_EFFECT),
        }
    }
}

impl GainBaseline {
    /// `Err(what)` unless the shapes fit `outputs` x `inputs` with `count` Markov parameters and
    /// every number is finite.
    pub(crate) fn validate(
        &self,
        outputs: usize,
        inputs: usize,
        count: usize,
    ) -> std::result::Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if (self.mean.n_outputs(), self.mean.n_inputs(), self.mean.len())
            != (outputs, inputs, count)
            || self.output_mean.len() != outputs
            || self.output_sd.len() != outputs
            || self.input_mean.len() != inputs
            || self.input_sd.len() != inputs
        {
            return Err("gain statistics of the wrong shape".into());
        }
        if !(finite(&self.output_mean)
            && finite(&self.output_sd)
            && finite(&self.input_mean)
            && finite(&self.input_sd)
            && self.scatter.is_finite()
            && self.scatter >= 0.0
            && self.tests >= 2)
        {
            return Err("non-finite gain statistics".into());
        }
        Ok(())
    }
}

/// sum over tests of |Y_t - mean|^2 (lags 1..), over (N - 1) |mean|^2.
fn scatter(tests: &[&MarkovParameters], mean: &MarkovParameters) -> f64 {
    let (mut deviation, mut energy) = (0.0, 0.0);
    for k in 1..mean.len() {
        let x = mean.get(k);
        energy += x.squared_norm_l2();
        for t in tests {
            deviation += (t.get(k) - x).squared_norm_l2();
        }
    }
    let dof = (tests.len().max(2) - 1) as f64;
    if energy > 0.0 {
        deviation / (dof * energy)
    } else {
        0.0
    }
}

/// The mean of the `n` tests whose mean is `mean`, without `y`.
fn leave_out(mean: &MarkovParameters, y: &MarkovParameters, n: usize) -> Result<MarkovParameters> {
    let k = n as f64;
    let blocks = mean
        .blocks()
        .iter()
        .zip(y.blocks())
        .map(|(a, b)| {
            Mat::from_fn(a.nrows(), a.ncols(), |i, j| {
                (k * a[(i, j)] - b[(i, j)]) / (k - 1.0)
            })
        })
        .collect();
    Ok(MarkovParameters::new(mean.dt(), blocks)?)
}

/// Autocorrelation r(0..=lags) of each input over the record, per sample (lags x inputs).
pub(crate) fn input_autocorrelation(inputs: faer::MatRef<'_, f64>, lags: usize) -> Mat<f64> {
    let (n, r) = (inputs.nrows(), inputs.ncols());
    let mut out = Mat::zeros(lags + 1, r);
    for j in 0..r {
        let x: Vec<f64> = inputs.col(j).iter().copied().collect();
        for tau in 0..=lags.min(n.saturating_sub(1)) {
            let s: f64 = x[..n - tau].iter().zip(&x[tau..]).map(|(a, b)| a * b).sum();
            out[(tau, j)] = s / n as f64;
        }
    }
    out
}

/// The Bartlett (triangular lag window) estimate of each input's power spectral density at
/// `f_hz`, from an autocorrelation of `input_autocorrelation`; non-negative by construction.
pub(crate) fn input_psd(autocorrelation: &Mat<f64>, dt: f64, f_hz: f64) -> Vec<f64> {
    let lags = autocorrelation.nrows() - 1;
    let w = 2.0 * std::f64::consts::PI * f_hz * dt;
    (0..autocorrelation.ncols())
        .map(|j| {
            let mut s = autocorrelation[(0, j)];
            for tau in 1..=lags {
                let weight = 1.0 - tau as f64 / (lags + 1) as f64;
                s += 2.0 * weight * autocorrelation[(tau, j)] * (w * tau as f64).cos();
            }
            s.max(0.0)
        })
        .collect()
}

/// Lags of the input autocorrelation: about the Hankel span, within 16..=256.
pub(crate) fn spectrum_lags(span: usize) -> usize {
    span.clamp(16, 256)
}

/// The fraction of each reference mode's healthy excitation the current tests still give it:
/// the input side sum_j w_kj h_j^2 S_j,now(f_k) / S_j,healthy(f_k), with w_kj input j's share of
/// the mode's healthy modal force |participation_kj|^2 S_j,healthy(f_k), times the output side
/// sum_i v_ik g_i^2, with v_ik sensor i's share |shape_ik|^2 of the mode's healthy response.
/// `None` for a mode no input drove in the healthy tests.
pub(crate) fn mode_excitation(
    modes: &[&Mode],
    healthy_psd: &[Vec<f64>],
    current_psd: &[Vec<f64>],
    gains: &GainComparison,
) -> Vec<Option<f64>> {
    modes
        .iter()
        .zip(healthy_psd.iter().zip(current_psd))
        .map(|(mode, (sh, sc))| {
            let force: Vec<f64> = mode
                .participation
                .iter()
                .zip(sh)
                .map(|(p, s)| p.norm_sqr() * s)
                .collect();
            let total: f64 = force.iter().sum();
            if total.is_nan() || total <= 0.0 {
                return None;
            }
            let input: f64 = (0..force.len())
                .map(|j| {
                    let ratio = if sh[j] > 0.0 { sc[j] / sh[j] } else { 0.0 };
                    force[j] / total * gains.input_gains[j].powi(2) * ratio
                })
                .sum();
            let seen: f64 = mode.shape.iter().map(|z| z.norm_sqr()).sum();
            let output = if seen > 0.0 {
                mode.shape
                    .iter()
                    .zip(&gains.output_gains)
                    .map(|(z, g)| z.norm_sqr() / seen * g * g)
                    .sum()
            } else {
                1.0
            };
            Some(input * output)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn markov(
        m: usize,
        r: usize,
        len: usize,
        scale: impl Fn(usize, usize) -> f64,
    ) -> MarkovParameters {
        let blocks = (0..len)
            .map(|k| {
                Mat::from_fn(m, r, |i, j| {
                    scale(i, j)
                        * (0.9f64.powi(k as i32) * ((k * (i + 2 * j + 1)) as f64 * 0.3).sin())
                })
            })
            .collect();
        MarkovParameters::new(0.01, blocks).unwrap()
    }

    #[test]
    fn a_row_or_column_gain_is_recovered_exactly_with_no_misfit() {
        let x = markov(5, 3, 40, |_, _| 1.0);
        // Sensor 2 at 0.3, actuator 3 at 2: Y = diag(g) X diag(h).
        let y = markov(5, 3, 40, |i, j| {
            (if i == 1 { 0.3 } else { 1.0 }) * if j == 2 { 2.0 } else { 1.0 }
        });
        let f = fit(&products(&y, &x));
        let want_g = [1.0, 0.3, 1.0, 1.0, 1.0];
        let want_h = [1.0, 1.0, 2.0];
        for (a, b) in f
            .outputs
            .iter()
            .zip(want_g)
            .chain(f.inputs.iter().zip(want_h))
        {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        assert!(f.misfit < 1e-14, "{}", f.misfit);
        // A change that is no gain pattern leaves a misfit: half of one entry's energy gone
        // while its row and column stay.
        let z = markov(5, 3, 40, |i, j| if (i, j) == (0, 0) { 0.0 } else { 1.0 });
        assert!(fit(&products(&z, &x)).misfit > 1e-3);
    }

    #[test]
    fn the_psd_of_white_noise_is_flat_and_a_sine_peaks_at_its_frequency() {
        let n = 20_000;
        let dt = 0.01;
        // A deterministic "white" sequence with unit variance and a 7 Hz sine of unit amplitude.
        let mut state = 1u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 12f64.sqrt()
        };
        let u = Mat::from_fn(n, 2, |k, j| {
            if j == 0 {
                next()
            } else {
                (2.0 * std::f64::consts::PI * 7.0 * k as f64 * dt).sin()
            }
        });
        let r = input_autocorrelation(u.as_ref(), 100);
        // Unit variance white noise: S(f) = r(0) = 1 (per sample) at every frequency.
        for f in [3.0, 11.0, 40.0] {
            let s = input_psd(&r, dt, f)[0];
            assert!((s - 1.0).abs() < 0.1, "{f} Hz: {s}");
        }
        let at = input_psd(&r, dt, 7.0)[1];
        let off = input_psd(&r, dt, 20.0)[1];
        assert!(at > 20.0 && off < 0.05 * at, "{at} {off}");
    }
}
