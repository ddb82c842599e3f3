//! # envsim-spectral
//!
//! Spectral tools for tyre forces and road profiles, with the conventions of
//! `scipy.signal` (same inputs, same numbers):
//!
//! * [`Welch`] / [`welch`]: Welch's averaged, windowed, detrended periodogram
//!   (power spectral density), plus [`csd`] (cross-spectrum), [`coherence`] and
//!   [`frf_h1`] (`H1 = Pxy / Pxx`); [`periodogram`] (one segment);
//! * [`WelchStream`]: the same PSD computed on a stream, `O(nperseg)` memory;
//! * [`band_rms`] (PSD integrated over a band) and [`third_octave_bands`].
//!
//! ## Conventions
//!
//! * **One-sided.** Only `f_k = k fs / nfft`, `k = 0 ..= ⌊nfft/2⌋`, are returned;
//!   all bins but DC (and Nyquist for even `nfft`) are doubled, so the integral
//!   of the PSD over `[0, fs/2]` is the signal's variance.
//! * **Units.** Frequencies are in the unit of `fs`: give `fs` in Hz for a time
//!   signal (the PSD of a force in N is in N²/Hz), or `fs = 1/dx` in cycles/m for a
//!   road profile (the PSD of a height in m is in m²/(cycles/m) = m³, the unit of
//!   ISO 8608's `Gd(n)`). A temporal frequency is `f = V n` at speed `V`.
//! * **Segments.** `nperseg` samples per segment, consecutive segments overlap by
//!   `noverlap` (default `nperseg/2`), the segment is detrended (default: its mean
//!   removed), multiplied by the window (default: periodic Hann) and zero-padded
//!   to `nfft` (default `nperseg`). Trailing samples that do not fill a segment
//!   are ignored; fewer than `nperseg` samples is an error, not a silent
//!   shrinking of `nperseg` (scipy warns and shrinks).
//! * **Scaling.** `density`: `1/(fs Σw²)`; `spectrum`: `1/(Σw)²` (see [`Scaling`]).
//! * **Cross-spectrum.** `Pxy = mean conj(X) Y`, as scipy: the phase of `Pxy` is
//!   the phase of `y` relative to `x`.
//!
//! The FFT (realfft) is planned once per [`Welch`] and the window and scale are
//! precomputed; a call allocates one workspace and nothing per segment.
//!
//! ```
//! use envsim_spectral::{band_rms, welch, WelchConfig};
//! // A 5 Hz sine of amplitude 2 sampled at 200 Hz: its RMS is sqrt(2).
//! let fs = 200.0;
//! let x: Vec<f64> = (0..20_000)
//!     .map(|i| 2.0 * (2.0 * std::f64::consts::PI * 5.0 * i as f64 / fs).sin())
//!     .collect();
//! let p = welch(&x, fs, &WelchConfig { nperseg: 1000, ..Default::default() }).unwrap();
//! let rms = band_rms(&p.freq, &p.values, 3.0, 7.0).unwrap();
//! assert!((rms - 2f64.sqrt()).abs() < 1e-3);
//! ```
#![deny(missing_docs)]

mod bands;
mod par;
mod welch;
mod window;

pub use bands::{Band, band_rms, third_octave_bands};
pub use realfft::num_complex::Complex64;
pub use welch::{
    CrossSpectrum, Frf, PeriodogramConfig, Spectrum, Welch, WelchConfig, WelchStream, coherence,
    csd, frf_h1, periodogram, welch,
};
pub use window::{Average, Detrend, Scaling, Window};

/// The largest segment and FFT length accepted (2²⁶ = 67 108 864 samples):
/// larger `nperseg`/`nfft` (and so a periodogram of more samples) are refused
/// before anything is allocated, since the plan and its buffers take about
/// 40 bytes per sample.
pub const MAX_SEGMENT: usize = 1 << 26;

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
    /// A name (window, detrend, scaling) is not known.
    #[error("unknown {what} {name:?} (expected one of: {expected})")]
    UnknownName {
        /// What was being named.
        what: &'static str,
        /// The name given.
        name: String,
        /// The accepted names.
        expected: &'static str,
    },
    /// A size above [`MAX_SEGMENT`].
    #[error("{name} = {value} is larger than the limit of {limit} samples")]
    TooLarge {
        /// Parameter name (`nperseg` or `nfft`).
        name: &'static str,
        /// The size asked for.
        value: usize,
        /// The limit.
        limit: usize,
    },
    /// Fewer samples than one segment needs.
    #[error("{got} samples are fewer than the {needed} one segment needs (nperseg)")]
    TooShort {
        /// Samples needed.
        needed: usize,
        /// Samples given.
        got: usize,
    },
    /// Two signals that must have the same length do not.
    #[error("lengths differ: {x} and {y}")]
    LengthMismatch {
        /// Length of the first.
        x: usize,
        /// Length of the second.
        y: usize,
    },
    /// A sample is NaN or infinite.
    #[error("{signal}[{index}] = {value:?} is not finite")]
    NonFinite {
        /// Which signal (`x` or `y`).
        signal: &'static str,
        /// Index of the sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Frequencies are not strictly increasing.
    #[error("frequency [{index}] = {value:?} does not increase (after {previous:?})")]
    NotIncreasing {
        /// Index of the offending frequency.
        index: usize,
        /// Its value.
        value: f64,
        /// The value before it.
        previous: f64,
    },
    /// A computed value overflowed to ±inf or NaN (finite samples too large
    /// in magnitude, e.g. near ±1e308: their squares overflow); every
    /// output of every function is checked (one `check_output`).
    #[error(
        "{what}[{index}] overflowed to {value:?}: the input is too large in magnitude for this \
         computation (scale it down, e.g. to kN)"
    )]
    Overflow {
        /// Which output (`psd`, `pxy`, `h1`, `coherence`, `band_rms`).
        what: &'static str,
        /// Index of the first non-finite value (of the real and imaginary
        /// parts in turn, for a complex output).
        index: usize,
        /// The value.
        value: f64,
    },
    /// A band with `lo >= hi` or non-finite edges.
    #[error("invalid band [{lo:?}, {hi:?}]: need finite lo < hi")]
    InvalidBand {
        /// Lower edge.
        lo: f64,
        /// Upper edge.
        hi: f64,
    },
    /// A band outside the frequencies of the spectrum.
    #[error("band [{lo:?}, {hi:?}] lies outside the spectrum's range [{f_min:?}, {f_max:?}]")]
    BandOutside {
        /// Lower edge.
        lo: f64,
        /// Upper edge.
        hi: f64,
        /// Lowest frequency available.
        f_min: f64,
        /// Highest frequency available.
        f_max: f64,
    },
}

/// The one output check of this crate: every value of an output finite, else
/// [`Error::Overflow`] naming the output and the first bad index.
pub(crate) fn check_output(what: &'static str, values: &[f64]) -> Result<(), Error> {
    // A branch-free pass keeps the loop vectorised; the position only on failure.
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

/// [`check_output`] of complex values, real and imaginary parts in turn
/// (the index counts both: `2k` is the real part of value `k`).
pub(crate) fn check_complex(what: &'static str, values: &[Complex64]) -> Result<(), Error> {
    if values
        .iter()
        .fold(true, |ok, c| ok & c.re.is_finite() & c.im.is_finite())
    {
        return Ok(());
    }
    let (index, value) = values
        .iter()
        .flat_map(|c| [c.re, c.im])
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .unwrap_or((0, f64::NAN));
    Err(Error::Overflow { what, index, value })
}
