//! Evidence that needs no alignment about the modes: how much of each mode's healthy
//! excitation the current tests still give it (the gains themselves are in [`crate::gains`]).

use fdi_era::Mode;
pub(crate) use fdi_era::{input_autocorrelation, input_psd};

use crate::gains::GainComparison;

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
    use faer::{Mat, c64};

    fn mode(participation: [f64; 2], shape: [f64; 3]) -> Mode {
        Mode {
            eigenvalue: c64::new(0.9, 0.1),
            pole: c64::new(-1.0, 10.0),
            frequency_hz: 1.6,
            natural_frequency_hz: 1.6,
            damping_ratio: 0.1,
            oscillatory: true,
            stable: true,
            shape: shape.iter().map(|&z| c64::new(0.0, z)).collect(),
            participation: participation.iter().map(|&p| c64::new(p, -p)).collect(),
            mpc: 1.0,
            emac_output: None,
            emac_input: None,
            emac: None,
            contribution: 1.0,
        }
    }

    #[test]
    fn each_modes_excitation_is_its_input_share_times_its_output_share_by_hand() {
        let gains = GainComparison {
            output_gains: vec![1.0, 0.5, 2.0],
            input_gains: vec![0.5, 1.0],
            output_deviations: vec![0.0; 3],
            input_deviations: vec![0.0; 2],
            misfit: 0.0,
            misfit_noise: 0.0,
            misfit_chg: 1.0,
        };
        // Mode 1: |p|^2 = 2 |p|^2 per input, healthy spectra 1 and 3: forces 2 x 1 x 1 = 2
        // and 2 x 4 x 3 = 24, shares 1/13 and 12/13. Now input 1's spectrum halves and input
        // 2's is 3: input side (1/13) 0.25 0.5 + (12/13) 1 1 = 12.125 / 13. Shape shares 1, 4,
        // 4 (of 9): output side (1 + 4 0.25 + 4 4) / 9 = 2. Mode 2 is driven by input 2 only,
        // whose spectrum is silent now and was silent before for input 1: (1) 1 0 = 0, with no
        // sensor seeing it (output side 1). Mode 3 has no healthy force at all.
        let modes = [
            mode([1.0, 2.0], [1.0, 2.0, 2.0]),
            mode([0.0, 1.0], [0.0, 0.0, 0.0]),
            mode([0.0, 0.0], [1.0, 0.0, 0.0]),
        ];
        let refs: Vec<&Mode> = modes.iter().collect();
        let healthy = vec![vec![1.0, 3.0], vec![0.0, 3.0], vec![1.0, 1.0]];
        let current = vec![vec![0.5, 3.0], vec![2.0, 0.0], vec![1.0, 1.0]];
        let got = mode_excitation(&refs, &healthy, &current, &gains);
        assert_eq!(got.len(), 3);
        let Some(first) = got[0] else {
            unreachable!("mode 1 is driven")
        };
        let want = 12.125 / 13.0 * 2.0;
        assert!((first - want).abs() < 1e-15, "{first} vs {want}");
        assert_eq!(got[1], Some(0.0));
        assert_eq!(got[2], None);
        assert_eq!(spectrum_lags(3), 16);
        assert_eq!(spectrum_lags(100), 100);
        assert_eq!(spectrum_lags(1000), 256);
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
        // r(tau) = cos(w tau) / 2, so at w: S = 1/2 + (1/2) sum_tau w(tau) (the double
        // frequency terms nearly cancel); far from it the window's sidelobes are negligible.
        let weights: f64 = (1..=100).map(|tau| fdi_era::parzen(tau, 100)).sum();
        let at = input_psd(&r, dt, 7.0)[1];
        let off = input_psd(&r, dt, 20.0)[1];
        let want = 0.5 + 0.5 * weights;
        assert!((at - want).abs() < 0.02 * want, "{at} vs {want}");
        assert!(off < 1e-3 * at, "{at} {off}");
    }
}
