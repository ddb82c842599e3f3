//! # envsim-envelope: tyre envelope filters (SCP, RWF, DEC)
//!
//! A tyre with a finite contact patch cannot follow a sharp road edge: the road
//! it "feels", the *effective road*, is smoother than the measured one. This
//! crate turns a uniformly sampled road profile `z[i]` (m) at `x[i] = x0 + i dx`
//! into the effective height `w[i]` (m) and the effective slope `beta[i]`
//! (dimensionless, `dw/dx`, positive uphill in +x), by one of three models:
//!
//! * [`Model::Scp`], single contact point: `w = z`, `beta` the central
//!   difference of `z` (one-sided at the ends).
//! * [`Model::Rwf`], rigid wheel follower of radius `R`:
//!   `w[i] = max_{|j dx| <= R} z[i+j] + sqrt(R^2 - (j dx)^2) - R`,
//!   `beta` the central difference of `w`.
//! * [`Model::Dec`], Schmeitz's tandem elliptical cam: one cam, a super-ellipse
//!   `(x/a_e)^c_e + (y/b_e)^c_e = 1`, gives
//!   `h[i] = max_{|j dx| <= a_e} z[i+j] + b_e (1 - |j dx/a_e|^c_e)^(1/c_e) - b_e`;
//!   two cams `l_s` apart give `w(x) = (h(x + l_s/2) + h(x - l_s/2)) / 2` and
//!   `beta(x) = (h(x + l_s/2) - h(x - l_s/2)) / l_s`, with `h` linearly
//!   interpolated between samples and clamped at the profile ends.
//!
//! ## Conventions
//! * Samples beyond either end of the profile do not exist (`-inf` in the max):
//!   a kernel only sees the road that is there, and a flat road comes out flat,
//!   ends included, exactly (`w == z`, `beta == 0`).
//! * The kernels are sampled once into a table shifted so that `g(0) = 0`
//!   ([`Kernel`]); the maximum is then over `z[k] + g[|i-k|]`, which makes
//!   `w >= z` exact for the RWF.
//! * With `l_s = 0` the DEC is a single cam: `w = h` and `beta` is the central
//!   difference of `h`.
//! * Input shorter than 2 samples is an error ([`Error::TooShort`]): it has no
//!   slope. Non-finite heights are an error ([`Error::NonFinite`]).
//!
//! ## Cost
//! [`Envelope::apply`] evaluates the defining maximum for 16 outputs at a
//! time, eight taps at a time (one vector add and max per tap, AVX2 or
//! AVX-512 when the CPU has them), and skips every group of taps that cannot
//! win: its largest road height (block maxima and a sparse table over them)
//! plus its largest kernel value is not above the smallest of the 16 running
//! maxima. Each side stops when nothing left on it can win. It evaluates a
//! subset of the sums the brute force of [`brute`] compares, containing the
//! largest, so it returns the same numbers bit for bit.
//! [`BlockStream`] streams on this batch kernel, a block of outputs at a
//! time (a lag of up to a block plus the halo).
//! The streaming form [`Stream`] (an output per sample pushed, as soon as its
//! window is in), and the batch filter within a kernel
//! width of the profile ends, use the incremental upper envelope of
//! Felzenszwalb and Huttenlocher: concave kernels cross at most once, so the
//! winning candidates form a stack of sites and breakpoints, amortised O(1)
//! per sample whatever the window (closed-form crossing for the circle, a
//! search in the table for the super-ellipse), with a fixed latency
//! ([`Envelope::latency`]) and O(window) memory; it too equals the brute force
//! bit for bit.
//!
//! ## Example
//! ```
//! use envsim_envelope::{CamParams, Envelope, Model, R0};
//!
//! // A 10 mm step, sampled every millimetre.
//! let z: Vec<f64> = (0..2000).map(|i| if i < 1000 { 0.0 } else { 0.01 }).collect();
//! let rwf = Envelope::new(Model::Rwf { radius: R0 }, 0.001)?;
//! let out = rwf.apply(&z)?;
//! assert!(out.w.iter().zip(&z).all(|(w, z)| w >= z));
//!
//! let dec = Envelope::new(Model::Dec(CamParams::tno(4000.0)), 0.001)?;
//! let mut stream = dec.stream();
//! let mut streamed = Vec::new();
//! for &zi in &z {
//!     streamed.extend(stream.push(zi)?);
//! }
//! streamed.extend(stream.finish());
//! let batch = dec.apply(&z)?;
//! assert_eq!(streamed.len(), z.len());
//! assert!(streamed.iter().zip(batch.w.iter().zip(&batch.beta)).all(|(s, (w, b))| s.0 == *w && s.1 == *b));
//! # Ok::<(), envsim_envelope::Error>(())
//! ```
#![deny(missing_docs)]

use serde::{Deserialize, Serialize};

mod block_stream;
mod blocks;
pub mod brute;
mod cam;
mod dilate;
mod dynamic;
mod error;
mod filter;
mod kernel;
pub mod lanes;
mod par;
mod spec;
mod stream;
mod vector;

pub use block_stream::{BlockStream, STREAM_BLOCK};
pub use cam::{CamParams, TyreGeometry, paper_half_contact_length};
pub use dynamic::{ContactLength, DynamicTandem};
pub use error::Error;
pub use filter::Envelope;
pub use kernel::{Kernel, MAX_HALF_WIDTH, Shape};
pub use par::DEFAULT_BLOCK;
pub use spec::{CamSource, EnvelopeSpec, ModelKind, PAPER_LOAD, PAPER_ZETA};
pub use stream::Stream;

/// Free radius of the default tyre, TNO 205/60 R15 (m).
pub const R0: f64 = 0.3135;

/// Nominal wheel load of the default tyre, FNOMIN (N).
pub const FNOMIN: f64 = 4000.0;

/// An envelope model and its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "lowercase")]
pub enum Model {
    /// Single contact point: `w = z`.
    Scp,
    /// Rigid wheel follower of radius `radius` (m).
    Rwf {
        /// Wheel radius R (m), > 0.
        radius: f64,
    },
    /// Tandem elliptical cam (Schmeitz).
    Dec(CamParams),
}

impl Model {
    /// Short lower-case name: `scp`, `rwf` or `dec`.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Scp => "scp",
            Model::Rwf { .. } => "rwf",
            Model::Dec(_) => "dec",
        }
    }
}

/// Effective road: height `w` (m) and slope `beta` (-), one per input sample.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Filtered {
    /// Effective height (m).
    pub w: Vec<f64>,
    /// Effective slope dw/dx (-), positive uphill in +x.
    pub beta: Vec<f64>,
}
