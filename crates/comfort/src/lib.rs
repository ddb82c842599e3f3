//! # envsim-comfort
//!
//! Ride comfort the way ISO 2631-1:1997 measures it, with the frequency
//! weightings defined as ISO 8041-1:2017 does:
//!
//! * [`Weighting`]: Wk, Wd, Wf, Wc, We, Wj, Wb, Wm as their analog definitions
//!   ([`Weighting::response`], [`weighting_response`]);
//! * [`Filter`]: their digital realisation at any sampling rate from
//!   [`Weighting::min_fs`] up, within 0.5 % and 1° of the analog definition from
//!   the lower edge of the band's lowest one-third octave to `fs/10` (how: the
//!   [`design`] module), as second-order sections with carried state
//!   (`scipy.signal.sosfilt`'s layout), so a stream in pieces equals the whole array;
//! * [`Metrics`] / [`Comfort`]: weighted r.m.s. `a_w`, running r.m.s. (linear and
//!   exponential, time constant τ), MTVV, VDV, crest factor, the MTVV/a_w and
//!   VDV/(a_w T^¼) ratios, MSDV (Wf), the Annex C comfort reaction
//!   ([`comfort_reaction`]), [`vector_sum`] with the seat factors, and the daily
//!   exposure [`daily_exposure`] against Directive 2002/44/EC ([`Exposure`]).
//!
//! Units: acceleration in m/s², frequencies in Hz, times in s.
//!
//! ```
//! use envsim_comfort::{comfort, Weighting};
//! let fs = 1000.0;
//! let x: Vec<f64> = (0..(30.0 * fs) as usize)
//!     .map(|i| 1.5 * (2.0 * std::f64::consts::PI * 6.3 * i as f64 / fs).sin())
//!     .collect();
//! let r = comfort(&x, fs, Weighting::Wk, 1.0).unwrap();
//! let expect = 1.5 * Weighting::Wk.response(6.3).norm() / 2f64.sqrt();
//! assert!((r.summary.a_w / expect - 1.0).abs() < 0.01);
//! assert_eq!(r.comfort, "uncomfortable");
//! ```
#![deny(missing_docs)]

pub mod design;
mod error;
mod filter;
mod metrics;
mod pipe;
mod weighting;

pub use design::Section;
pub use error::{Error, Result};
pub use filter::Filter;
pub use metrics::{
    Axis, Comfort, ComfortResult, DEFAULT_TAU, EU_ACTION_VALUE, EU_LIMIT_VALUE, Exposure, Field,
    Metrics, SEAT_FACTORS, Summary, check_finite, comfort, comfort_reaction, daily_exposure,
    finite_output, vector_sum, weight,
};
pub use nalgebra::Complex;
pub use weighting::{Params, Weighting, weighting_response};
