//! System identification for `fdi`: from one test's records to a minimal discrete state-space
//! realization [A, B, C, D] and its modes.
//!
//! This is the first analysis stage of the pipeline. Each healthy and each current test passes
//! through it:
//!
//! 1. **Markov parameters** Y0 = D, Yk = C A^(k-1) B, either read off impulse records
//!    ([`MarkovParameters::from_impulse_records`]) or estimated from arbitrary input/output
//!    records by OKID ([`OkidParams`], [`Okid::estimate`]); several tests can be averaged into a
//!    low-noise reference ([`MarkovParameters::average`]).
//! 2. **ERA** ([`EraParams`], [`Era::realize`]): block Hankel matrices H(0), H(1), the thin SVD
//!    of H(0), truncation to order n, and the realization, with all Hankel singular values kept.
//! 3. **Modes** ([`Realization::modes`]): frequencies, damping, shapes at the sensors and
//!    participation of the inputs, with MPC and EMAC to tell physical modes from computational
//!    ones, and [`mac`] to compare shapes.
//! 4. **Stabilisation diagram** ([`StabilisationParams`], [`Stabilisation::diagram`]): the poles
//!    of every order up to well above the chosen one, from the one SVD
//!    ([`Era::decompose`]), marked stable where frequency, damping and shape have settled.
//!
//! `fdi-align` then brings realizations into common coordinates; nothing here depends on how the
//! records were produced.
//!
//! # Example
//!
//! ```
//! use faer::Mat;
//! use fdi_era::{EraParams, MarkovParameters, OrderSelection};
//!
//! // Markov parameters of x[k+1] = 0.9 x[k] + u[k], y = 2 x: Yk = 2 * 0.9^(k-1).
//! let blocks: Vec<Mat<f64>> = (0..21)
//!     .map(|k| Mat::from_fn(1, 1, |_, _| if k == 0 { 0.0 } else { 2.0 * 0.9f64.powi(k - 1) }))
//!     .collect();
//! let markov = MarkovParameters::new(0.01, blocks)?;
//! let era = EraParams { order: OrderSelection::Fixed(1), ..EraParams::default() }.check()?;
//! let realization = era.realize(&markov)?;
//! assert!((realization.a[(0, 0)] - 0.9).abs() < 1e-12);
//! let reproduced = realization.markov_parameters(21)?;
//! assert!(reproduced.relative_difference(&markov) < 1e-12);
//! # Ok::<(), fdi_era::EraError>(())
//! ```

mod era;
mod error;
mod fft;
mod hankel;
mod markov;
mod matching;
mod modal;
mod okid;
mod realization;
mod record;
pub mod serde_mat;
mod sizing;
mod spectrum;
mod stabilisation;

pub use era::{
    DEFAULT_HANKEL_BLOCKS, Era, EraParams, HankelDecomposition, OrderSelection,
    hankel_markov_count, numerical_rank, select_order,
};
pub use error::{EraError, Result};
pub use hankel::{hankel, hankel_strided};
pub use markov::MarkovParameters;
pub use matching::{ModeMatching, assign};
pub use modal::{ModalDecomposition, Mode, mac, mpc};
pub use okid::{
    DroppedChannels, MAX_OBSERVER_ORDER, ObserverOrderScan, Okid, OkidEstimate, OkidParams,
    OkidSolver, check_channels, check_outputs, constant_outputs, max_observer_order,
    okid_order_limit, scan_observer_order, system_markov_from_observer,
};
pub use realization::{EmacBlocks, Realization};
pub use record::{Record, SAME_INTERVAL, same_interval};
pub use sizing::{
    HankelChoice, HankelSize, MIN_DIMENSION, PERIODS, SVD_BUDGET, SpanLimit, choose_hankel,
    resonances, sizing_markov_count,
};
pub use spectrum::{band_top, input_autocorrelation, input_psd, parzen};
pub use stabilisation::{
    DEFAULT_ORDER_STEP, DEFAULT_ORDERS_ABOVE, OrderPoles, Pole, PoleStatus, Stabilisation,
    StabilisationDiagram, StabilisationParams, StabilityCriteria,
};

#[doc(hidden)]
pub mod internals {
    //! Exposed for tests and benchmarks only.
    pub use crate::okid::{normal_equations, regressor};
    pub use crate::testing::random_stable_system;
}

mod testing;

/// The power of two at or below `peak` (1 for zero or a non-finite value): dividing by it is
/// exact in floating point and brings the peak into [1, 2). The exponent is clamped so that the
/// scale itself stays a normal number.
pub(crate) fn binary_scale(peak: f64) -> f64 {
    if peak > 0.0 && peak.is_finite() {
        2f64.powi((peak.log2().floor() as i32).clamp(-1022, 1023))
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn binary_scale_is_a_power_of_two_bringing_the_peak_to_one_or_two() {
        for peak in [1e-300, 2.5e-7, 1.0, 3.0, 1023.9, 1024.0, 1e300, f64::MAX] {
            let s = super::binary_scale(peak);
            assert_eq!(s.log2().fract(), 0.0, "{peak}: {s}");
            assert!((1.0..2.0).contains(&(peak / s)), "{peak}: {s}");
        }
        // Subnormal peaks keep a normal scale; zero and non-finite values are left alone.
        assert_eq!(super::binary_scale(5e-324), 2f64.powi(-1022));
        for peak in [0.0, f64::INFINITY, f64::NAN] {
            assert_eq!(super::binary_scale(peak), 1.0);
        }
    }
}
