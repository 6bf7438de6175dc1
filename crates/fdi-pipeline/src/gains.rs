//! The gain of every output and input, and the misfit of the current Markov parameters
//! against the healthy ones: evidence that needs no alignment.
//!
//! A sensor whose gain changes by g scales its row of every Markov parameter by g, an actuator
//! its column; neither changes anything else. So each test's Markov parameters Y are fitted to
//! the healthy mean X as Y(i, j) ~ g_i X(i, j) h_j, by least squares on their transfer
//! functions at [`FREQUENCIES`] frequencies up to the Nyquist frequency, each weighted by the
//! healthy inputs' spectrum there (alternating between g and h; the common factor is fixed by
//! setting the median output gain to 1, or the median input gain when there are more inputs
//! than outputs). The weighting matters for band-limited excitation: where the inputs carry
//! little power, OKID's estimate of the response is mostly noise, and unweighted it would
//! dominate the fit. For white inputs it is the plain least squares over the lags (Parseval).
//! What the gains cannot explain, relative to the weighted energy of X, is the *misfit*.
//! Healthy tests are fitted against the mean of the others (leave one out), which gives the
//! test-to-test scatter of every gain.
//!
//! The misfit of one test mixes its noise with any systematic change, and noise grows whenever
//! a failed channel lowers the signal (a dead actuator, an input that is not recorded). So the
//! misfit compared is that of the *mean* current Markov parameters against the healthy mean, in
//! units of what the two sets' scatter alone would give it ([`set_mean_variance`]: s_c / N_c +
//! s_h / N_h, plus the part of the healthy scatter the current set lacks; s the mean squared
//! deviation of one test from its set's mean, over the energy of X), and never of less than
//! [`MISFIT_EFFECT`]: at most about 1 for two healthy sets, whatever their noise and size, and
//! far above it when the dynamics changed.

use std::borrow::Borrow;

use faer::Mat;
use fdi_era::MarkovParameters;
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

/// The variance the difference of the current and healthy set means has when both sets are
/// healthy, from each set's test-to-test variance and size.
///
/// The healthy tests are taken to be recorded over varying conditions (temperature, mounting,
/// the day's noise), so their variance is a within-condition part plus a between-condition
/// part; a current set recorded in one session carries the whole between part in its mean, as
/// in a one-way random-effects model. The current set's own variance measures the within part,
/// and the rest of the healthy variance, max(0, v_h - v_c), is the between part. With no
/// varying condition the two variances agree and this is v_h / N_h + v_c / N_c; a single
/// current test has no variance of its own and takes the healthy one's.
pub(crate) fn set_mean_variance(healthy: f64, nh: f64, current: Option<f64>, nc: f64) -> f64 {
    let current = current.unwrap_or(healthy);
    healthy / nh + current / nc + (healthy - current).max(0.0)
}

/// Frequencies of the fit, evenly spaced over (0, Nyquist).
pub const FREQUENCIES: usize = 128;

/// Alternating least-squares sweeps of the gain fit (it converges in a few for gain faults).
const SWEEPS: usize = 60;

/// The frequencies of the fit and each input's weight there: its healthy power spectral
/// density, scaled to a mean of 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Sample interval of the Markov parameters (s).
    pub dt: f64,
    /// `weights[j][f]`: input j's weight at frequency f.
    pub weights: Vec<Vec<f64>>,
}

impl Band {
    /// The band of inputs with the (mean healthy) autocorrelation `autocorrelation` at sample
    /// interval `dt`.
    pub fn from_autocorrelation(autocorrelation: &Mat<f64>, dt: f64) -> Self {
        let psd: Vec<Vec<f64>> = (0..FREQUENCIES)
            .map(|k| fdi_era::input_psd(autocorrelation, dt, frequency(k, dt)))
            .collect();
        let weights = (0..autocorrelation.ncols())
            .map(|j| {
                let column: Vec<f64> = psd.iter().map(|p| p[j]).collect();
                let mean = column.iter().sum::<f64>() / FREQUENCIES as f64;
                column
                    .iter()
                    .map(|w| if mean > 0.0 { w / mean } else { 0.0 })
                    .collect()
            })
            .collect();
        Self { dt, weights }
    }

    /// The weighted transfer functions of `y` at the band's frequencies: row f, column
    /// i r + j holds sqrt(w_j(f)) sum_{k >= 1} Y_k(i, j) e^{-2 pi i f k dt}, split into its
    /// real and imaginary parts.
    #[cfg(test)]
    fn transform(&self, y: &MarkovParameters) -> Spectrum {
        self.transform_all(&[y]).remove(0)
    }

    /// [`Band::transform`] of every sequence, with one table of the Fourier kernel per length.
    pub(crate) fn transform_all(&self, ys: &[&MarkovParameters]) -> Vec<Spectrum> {
        let mut kernels: Vec<(usize, Mat<f64>, Mat<f64>)> = Vec::new();
        ys.iter()
            .map(|y| {
                let lags = y.len().saturating_sub(1);
                let k = match kernels.iter().position(|(l, _, _)| *l == lags) {
                    Some(k) => k,
                    None => {
                        kernels.push(self.kernel(lags));
                        kernels.len() - 1
                    }
                };
                let (_, cos, sin) = &kernels[k];
                self.apply(y, cos, sin)
            })
            .collect()
    }

    /// cos and -sin of 2 pi f k dt for the band's frequencies (rows) and lags k = 1..=lags.
    fn kernel(&self, lags: usize) -> (usize, Mat<f64>, Mat<f64>) {
        let phase = |f: usize, k: usize| {
            2.0 * std::f64::consts::PI * frequency(f, self.dt) * (k + 1) as f64 * self.dt
        };
        let cos = Mat::from_fn(FREQUENCIES, lags, |f, k| phase(f, k).cos());
        let sin = Mat::from_fn(FREQUENCIES, lags, |f, k| -phase(f, k).sin());
        (lags, cos, sin)
    }

    fn apply(&self, y: &MarkovParameters, cos: &Mat<f64>, sin: &Mat<f64>) -> Spectrum {
        let (m, r, len) = (y.n_outputs(), y.n_inputs(), y.len());
        let sequences = Mat::from_fn(len.saturating_sub(1), m * r, |k, c| {
            y.get(k + 1)[(c / r, c % r)]
        });
        let mut re = cos * &sequences;
        let mut im = sin * &sequences;
        for f in 0..FREQUENCIES {
            for c in 0..m * r {
                let w = self.weights.get(c % r).map_or(1.0, |w| w[f].sqrt());
                re[(f, c)] *= w;
                im[(f, c)] *= w;
            }
        }
        Spectrum { re, im, m, r }
    }
}

/// Frequency k of the fit (Hz): the midpoints of FREQUENCIES bands from 0 to Nyquist.
fn frequency(k: usize, dt: f64) -> f64 {
    (k as f64 + 0.5) / FREQUENCIES as f64 * 0.5 / dt
}

/// Weighted transfer functions (see [`Band::transform`]).
#[derive(Clone)]
pub(crate) struct Spectrum {
    re: Mat<f64>,
    im: Mat<f64>,
    m: usize,
    r: usize,
}

impl Spectrum {
    /// The energy of the difference from `other`.
    fn distance(&self, other: &Spectrum) -> f64 {
        (&self.re - &other.re).squared_norm_l2() + (&self.im - &other.im).squared_norm_l2()
    }

    fn energy(&self) -> f64 {
        self.re.squared_norm_l2() + self.im.squared_norm_l2()
    }
}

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

/// Sums over the band of Re(Y conj X), |X|^2 and |Y|^2, per output and input.
struct Products {
    yx: Mat<f64>,
    xx: Mat<f64>,
    yy: Mat<f64>,
}

fn products(y: &Spectrum, x: &Spectrum) -> Products {
    let (m, r) = (x.m, x.r);
    let entry = |c: usize| {
        let (mut yx, mut xx, mut yy) = (0.0, 0.0, 0.0);
        for f in 0..FREQUENCIES {
            let (a, b) = ((y.re[(f, c)], y.im[(f, c)]), (x.re[(f, c)], x.im[(f, c)]));
            yx += a.0 * b.0 + a.1 * b.1;
            xx += b.0 * b.0 + b.1 * b.1;
            yy += a.0 * a.0 + a.1 * a.1;
        }
        (yx, xx, yy)
    };
    let values: Vec<(f64, f64, f64)> = (0..m * r).map(entry).collect();
    Products {
        yx: Mat::from_fn(m, r, |i, j| values[i * r + j].0),
        xx: Mat::from_fn(m, r, |i, j| values[i * r + j].1),
        yy: Mat::from_fn(m, r, |i, j| values[i * r + j].2),
    }
}

/// The median (1 for no values: the neutral gain).
pub(crate) fn median(v: &[f64]) -> f64 {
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
#[serde(deny_unknown_fields)]
pub struct GainBaseline {
    /// Mean healthy Markov parameters, the reference of every fit.
    pub mean: MarkovParameters,
    /// The frequencies of the fit and their weights.
    pub band: Band,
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
    /// What the scatter of the two sets alone gives that misfit ([`set_mean_variance`]).
    pub misfit_noise: f64,
    /// misfit / max(misfit_noise, [`MISFIT_EFFECT`]).
    pub misfit_chg: f64,
}

/// The mean and the (N - 1) standard deviation of `values` (0 for one value).
pub(crate) fn mean_sd(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = values.clone().count().max(1) as f64;
    let mean = values.clone().sum::<f64>() / n;
    let var = values.map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

fn column(fits: &[GainFit], pick: impl Fn(&GainFit) -> f64 + Copy) -> (f64, f64) {
    mean_sd(fits.iter().map(pick))
}

impl GainBaseline {
    /// Fits every healthy test against the mean of the others, weighing frequencies by `band`.
    pub fn fit(healthy: &[&MarkovParameters], band: Band) -> Result<Self> {
        let n = healthy.len();
        if n < 2 {
            return Err(PipelineError::TooFewForGains { found: n });
        }
        let owned: Vec<MarkovParameters> = healthy.iter().map(|m| (*m).clone()).collect();
        let mean = MarkovParameters::average(&owned)?;
        let mut spectra = band.transform_all(&[&[&mean][..], healthy].concat());
        let center = spectra.remove(0);
        let s = GainScatter::fit(&spectra, &center);
        Ok(Self {
            output_mean: s.output_mean,
            output_sd: s.output_sd,
            input_mean: s.input_mean,
            input_sd: s.input_sd,
            scatter: s.scatter,
            mean,
            band,
            tests: n,
        })
    }

    /// Fits every current test against the healthy mean and compares.
    pub fn compare(&self, current: &[&MarkovParameters]) -> GainComparison {
        let mut spectra = self
            .band
            .transform_all(&[&[&self.mean][..], current].concat());
        let healthy = spectra.remove(0);
        let scatter = GainScatter {
            output_mean: self.output_mean.clone(),
            output_sd: self.output_sd.clone(),
            input_mean: self.input_mean.clone(),
            input_sd: self.input_sd.clone(),
            scatter: self.scatter,
            tests: self.tests,
        };
        scatter.compare(&healthy, &spectra)
    }
}

/// The healthy side of the gain comparison on spectra: what [`GainBaseline`] holds besides its
/// mean and band, so that subsets of the healthy tests can be compared among themselves
/// (the false-alarm calibration) without transforming their Markov parameters again.
pub(crate) struct GainScatter {
    output_mean: Vec<f64>,
    output_sd: Vec<f64>,
    input_mean: Vec<f64>,
    input_sd: Vec<f64>,
    scatter: f64,
    tests: usize,
}

impl GainScatter {
    /// The leave-one-out gains of every healthy spectrum against `center`, their mean.
    pub(crate) fn fit<S: Borrow<Spectrum>>(spectra: &[S], center: &Spectrum) -> Self {
        let n = spectra.len();
        let fits: Vec<GainFit> = spectra
            .iter()
            .map(|y| {
                let y = y.borrow();
                fit(&products(y, &leave_out(center, y, n)))
            })
            .collect();
        let (m, r) = (center.m, center.r);
        let outputs: Vec<(f64, f64)> = (0..m).map(|i| column(&fits, |f| f.outputs[i])).collect();
        let inputs: Vec<(f64, f64)> = (0..r).map(|j| column(&fits, |f| f.inputs[j])).collect();
        Self {
            output_mean: outputs.iter().map(|x| x.0).collect(),
            output_sd: outputs.iter().map(|x| x.1).collect(),
            input_mean: inputs.iter().map(|x| x.0).collect(),
            input_sd: inputs.iter().map(|x| x.1).collect(),
            scatter: scatter(spectra, center),
            tests: n,
        }
    }

    /// The current spectra against the healthy mean spectrum `healthy`.
    pub(crate) fn compare<S: Borrow<Spectrum>>(
        &self,
        healthy: &Spectrum,
        spectra: &[S],
    ) -> GainComparison {
        let fits: Vec<GainFit> = spectra
            .iter()
            .map(|y| fit(&products(y.borrow(), healthy)))
            .collect();
        let (nh, nc) = (self.tests as f64, fits.len().max(1) as f64);
        let side =
            |healthy_mean: &[f64], healthy_sd: &[f64], pick: &dyn Fn(&GainFit, usize) -> f64| {
                let mut gains = Vec::with_capacity(healthy_mean.len());
                let mut deviations = Vec::with_capacity(healthy_mean.len());
                for (i, (&hm, &hs)) in healthy_mean.iter().zip(healthy_sd).enumerate() {
                    let (cm, cs) = mean_sd(fits.iter().map(|f| pick(f, i)));
                    let own = (fits.len() > 1).then(|| cs.max(GAIN_SCATTER_FLOOR).powi(2));
                    let healthy_var = hs.max(GAIN_SCATTER_FLOOR).powi(2);
                    let se = set_mean_variance(healthy_var, nh, own, nc).sqrt();
                    gains.push(if hm != 0.0 { cm / hm } else { cm });
                    deviations.push((cm - hm) / se);
                }
                (gains, deviations)
            };
        let (output_gains, output_deviations) =
            side(&self.output_mean, &self.output_sd, &|f, i| f.outputs[i]);
        let (input_gains, input_deviations) =
            side(&self.input_mean, &self.input_sd, &|f, j| f.inputs[j]);
        let (misfit, misfit_noise) = match mean_spectrum(spectra) {
            Some(mean) => {
                let systematic = fit(&products(&mean, healthy)).misfit;
                let own = (spectra.len() > 1).then(|| scatter(spectra, &mean));
                (systematic, set_mean_variance(self.scatter, nh, own, nc))
            }
            None => (0.0, 0.0),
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
    pub(crate) fn check(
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
            || self.band.weights.len() != inputs
            || self.band.weights.iter().any(|w| w.len() != FREQUENCIES)
        {
            return Err("gain statistics of the wrong shape".into());
        }
        if !(finite(&self.output_mean)
            && finite(&self.output_sd)
            && finite(&self.input_mean)
            && finite(&self.input_sd)
            && self
                .band
                .weights
                .iter()
                .flatten()
                .all(|w| w.is_finite() && *w >= 0.0)
            && self.scatter.is_finite()
            && self.scatter >= 0.0
            && self.tests >= 2)
        {
            return Err("non-finite gain statistics".into());
        }
        // A healthy response of zero size would make every current gain 0/0.
        let positive = |v: &[f64]| v.iter().all(|x| *x > 0.0);
        let spread = |v: &[f64]| v.iter().all(|x| *x >= 0.0);
        if !(positive(&self.output_mean) && positive(&self.input_mean)) {
            return Err("a healthy output or input response that is not positive".into());
        }
        if !(spread(&self.output_sd) && spread(&self.input_sd)) {
            return Err("a negative scatter of the healthy gains".into());
        }
        Ok(())
    }
}

/// sum over tests of |Y_t - mean|^2 (weighted over the band), over (N - 1) |mean|^2.
fn scatter<S: Borrow<Spectrum>>(tests: &[S], mean: &Spectrum) -> f64 {
    let energy = mean.energy();
    let deviation: f64 = tests.iter().map(|t| t.borrow().distance(mean)).sum();
    let dof = (tests.len().max(2) - 1) as f64;
    if energy > 0.0 {
        deviation / (dof * energy)
    } else {
        0.0
    }
}

/// The mean of spectra (`None` for none).
pub(crate) fn mean_spectrum<S: Borrow<Spectrum>>(spectra: &[S]) -> Option<Spectrum> {
    let first = spectra.first()?.borrow();
    let k = spectra.len() as f64;
    let mut re = first.re.clone();
    let mut im = first.im.clone();
    for s in &spectra[1..] {
        re += &s.borrow().re;
        im += &s.borrow().im;
    }
    Some(Spectrum {
        re: re / k,
        im: im / k,
        m: first.m,
        r: first.r,
    })
}

/// The mean of the `n` tests whose mean is `mean`, without `y`.
fn leave_out(mean: &Spectrum, y: &Spectrum, n: usize) -> Spectrum {
    let k = n as f64;
    Spectrum {
        re: (&mean.re * k - &y.re) / (k - 1.0),
        im: (&mean.im * k - &y.im) / (k - 1.0),
        m: mean.m,
        r: mean.r,
    }
}

#[cfg(test)]
#[path = "gains_tests.rs"]
mod tests;
