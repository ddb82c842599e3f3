//! # envsim-road
//!
//! Road profiles for tyre and vehicle simulation:
//!
//! * [`iso8608`]: random roads of ISO 8608 with the displacement PSD
//!   `Gd(n) = Gd(n0) (n/n0)^(−w)`, `n0 = 0.1` cycles/m, classes A–H at their
//!   geometric means ([`IsoClass`]) or any `Gd(n0)` and waviness `w`, synthesised
//!   as random-phase harmonics by one inverse real FFT with a seeded ChaCha20
//!   generator ([`iso8608::generate`]);
//! * [`classify`]: the ISO 8608 class of a profile from its Welch PSD
//!   (least-squares fit of `Gd(n0)` with the exponent fixed at 2, and free);
//! * [`obstacle`]: step, rectangular cleat, ramp, sine and pothole test roads;
//! * [`resample`](mod@resample): linear interpolation of an irregular profile onto a
//!   uniform grid, streaming ([`Resampler`]) or whole ([`resample()`]).
//! * [`iri`]: the International Roughness Index (ASTM E1926), whole-profile
//!   and per segment, from a slice or streamed.
//!
//! Units: x and z in m, spatial frequency `n` in cycles/m, `Gd` in
//! m²/(cycles/m) = m³ (one-sided: `∫_0^∞ Gd(n) dn` is the height variance).
//!
//! ```
//! use envsim_road::{classify, iso8608, Iso8608Params, IsoClass};
//! let road = iso8608::generate(&Iso8608Params::class(IsoClass::B, 1000.0, 0.05, 42)).unwrap();
//! let rms = (road.z.iter().map(|z| z * z).sum::<f64>() / road.z.len() as f64).sqrt();
//! let expect = iso8608::analytic_rms(IsoClass::B.gd_n0(), 2.0, 0.011, 10.0);
//! assert!((rms / expect - 1.0).abs() < 0.1);
//! assert_eq!(classify(&road.z, road.dx).unwrap().class, IsoClass::B);
//! ```
#![deny(missing_docs)]

mod classify;
pub mod iri;
pub mod iso8608;
pub mod obstacle;
pub mod resample;
mod summary;
pub mod tracks;

pub use classify::{Classification, ClassifyConfig, classify, classify_with};
pub use iri::{Iri, IriReport, IriStream};
pub use iso8608::{Iso8608Params, IsoClass, Roughness};
pub use obstacle::{Obstacle, ObstacleParams};
pub use resample::{Resampler, resample};
pub use summary::{ClassificationSummary, FreeFit};

/// The most samples a generated or resampled profile may hold (2²⁷ ≈ 1.3e8,
/// about 1 GiB per array of `f64`): larger sizes are refused before anything
/// is allocated.
pub const MAX_SAMPLES: usize = 1 << 27;

/// A count derived from a float (a length over a spacing, a span over a
/// step), checked before anything of that size is allocated or looped over:
/// `value` must be finite, non-negative and at most `limit`, else
/// [`Error::TooManySamples`]. The one rule for every size this crate computes
/// from floating-point input.
pub(crate) fn checked_count(value: f64, limit: usize) -> Result<usize, Error> {
    if value.is_finite() && (0.0..=limit as f64).contains(&value) {
        Ok(value as usize)
    } else {
        Err(Error::TooManySamples {
            samples: value,
            limit,
        })
    }
}

/// The one output check of this crate, used by every public function that
/// returns computed values: a non-finite value is [`Error::Overflow`] (finite
/// input too large in magnitude, e.g. near ±1e308), never returned.
pub(crate) fn check_output(what: &'static str, values: &[f64]) -> Result<(), Error> {
    // A branch-free pass: `fold` keeps the loop vectorised.
    if values.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Ok(());
    }
    let index = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Err(Error::Overflow {
        what,
        index,
        value: values[index],
    })
}

/// A uniformly sampled road profile: `z[i]` is the height (m) at
/// `x = x0 + i dx` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Position of the first sample, m.
    pub x0: f64,
    /// Sample spacing, m.
    pub dx: f64,
    /// Heights, m.
    pub z: Vec<f64>,
}

impl Profile {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.z.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// Position of sample `i`, `x0 + i dx`.
    pub fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }

    /// All positions.
    pub fn xs(&self) -> Vec<f64> {
        (0..self.z.len()).map(|i| self.x(i)).collect()
    }
}

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is out of its valid range.
    #[error("invalid parameter {name} = {value:?}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// Not an ISO 8608 class letter.
    #[error("unknown ISO 8608 class {name:?} (expected a letter A to H)")]
    UnknownClass {
        /// What was given.
        name: String,
    },
    /// No harmonic or PSD bin falls in the band.
    #[error(
        "the band [{n_min:?}, {n_max:?}] cycles/m holds no frequency of this road \
         (resolution {dn:?} cycles/m, Nyquist {nyquist:?} cycles/m)"
    )]
    EmptyBand {
        /// Lower edge, cycles/m.
        n_min: f64,
        /// Upper edge, cycles/m.
        n_max: f64,
        /// Frequency resolution, cycles/m.
        dn: f64,
        /// Nyquist frequency `1/(2dx)`, cycles/m.
        nyquist: f64,
    },
    /// A height is NaN or infinite.
    #[error("z[{index}] = {value:?} is not finite")]
    NonFinite {
        /// Index of the sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The profile is too short to classify.
    #[error("{samples} samples are too few to classify ({reason}; need at least {needed})")]
    TooShortToClassify {
        /// Samples given.
        samples: usize,
        /// Samples needed.
        needed: usize,
        /// Why.
        reason: &'static str,
    },
    /// The profile is shorter than the IRI's 11 m lead-in.
    #[error(
        "{samples} samples ({length:?} m) are too few for the IRI: the initial slope is taken \
         over the first 11 m, which needs at least {needed} samples at this spacing"
    )]
    TooShortForIri {
        /// Samples given.
        samples: usize,
        /// Their length, m.
        length: f64,
        /// Samples needed.
        needed: usize,
    },
    /// The profile has no roughness in the band (constant or too smooth).
    #[error(
        "the profile has zero PSD at {n:?} cycles/m: it is flat (constant), nothing to classify"
    )]
    Flat {
        /// First frequency with zero PSD, cycles/m.
        n: f64,
    },
    /// `x` is not finite or does not increase.
    #[error("x is not increasing ({x:?} after {prev:?})")]
    NotIncreasing {
        /// The previous `x` (NaN for the first point).
        prev: f64,
        /// The offending `x`.
        x: f64,
    },
    /// One gap of the input would give too many grid points.
    #[error(
        "resampling from x = {from:?} to x = {to:?} at dx = {dx:?} would give {points:.3e} points \
         (more than {limit} from one gap): check the x column or use a coarser step"
    )]
    ResampleGap {
        /// `x` before the gap.
        from: f64,
        /// `x` after the gap.
        to: f64,
        /// The resampling step.
        dx: f64,
        /// How many points the gap would give.
        points: f64,
        /// The most one gap may give.
        limit: u64,
        /// Whether the gap is the profile's first interval: then the step
        /// itself is refused (no interval of the profile is coarse enough),
        /// not one gap longer than the rest.
        first: bool,
    },
    /// A profile would hold more samples than [`MAX_SAMPLES`].
    #[error("{samples:e} samples are more than the limit of {limit} (about 1 GiB per array)")]
    TooManySamples {
        /// Samples asked for.
        samples: f64,
        /// The limit.
        limit: usize,
    },
    /// A computed value overflowed to ±inf or NaN (finite input too large
    /// in magnitude); see `check_output`.
    #[error(
        "{what}[{index}] overflowed to {value:?}: the input is too large in magnitude for this \
         computation (scale it down, e.g. to m)"
    )]
    Overflow {
        /// Which output.
        what: &'static str,
        /// Index of the first non-finite value.
        index: usize,
        /// The value (±inf or NaN).
        value: f64,
    },
    /// An error of the spectral estimate.
    #[error(transparent)]
    Spectral(#[from] envsim_spectral::Error),
}
