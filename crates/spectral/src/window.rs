//! Data windows, detrending and scaling options.

use serde::{Deserialize, Serialize};

use crate::Error;

/// A data window applied to each segment before its FFT.
///
/// All windows are **periodic** ("DFT-even", `scipy.signal.get_window(name, n)`
/// with its default `fftbins=True`): the `n`-point window is the first `n`
/// points of the symmetric `n + 1`-point window. For sample `i = 0..n`,
///
/// ```text
/// Hann      w[i] = 0.5  - 0.5  cos(2 pi i / n)
/// Hamming   w[i] = 0.54 - 0.46 cos(2 pi i / n)
/// Blackman  w[i] = 0.42 - 0.5  cos(2 pi i / n) + 0.08 cos(4 pi i / n)
/// Boxcar    w[i] = 1
/// ```
///
/// The cosines are evaluated as scipy's `general_cosine` does
/// (`cos(k (-pi + 2 pi i / n))` with alternating signs), so the coefficients agree
/// with scipy to the last bits.
///
/// ```
/// use envsim_spectral::Window;
/// let w = Window::Hann.coefficients(4);
/// assert!((w[0] - 0.0).abs() < 1e-15 && (w[2] - 1.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Window {
    /// Periodic Hann (raised cosine), the default, as in `scipy.signal.welch`.
    #[default]
    Hann,
    /// Periodic Hamming (0.54/0.46).
    Hamming,
    /// Periodic Blackman (0.42/0.5/0.08).
    Blackman,
    /// Rectangular window (no taper); the default of the periodogram.
    Boxcar,
}

impl Window {
    /// The cosine-series coefficients `a_k` of the window
    /// (`w = sum_k (-1)^k a_k cos(2 pi k i / n)`).
    fn cosine_terms(self) -> &'static [f64] {
        match self {
            Window::Hann => &[0.5, 0.5],
            // scipy's general_hamming passes `1 - alpha`, which is not exactly 0.46.
            Window::Hamming => &[0.54, 1.0 - 0.54],
            Window::Blackman => &[0.42, 0.5, 0.08],
            Window::Boxcar => &[1.0],
        }
    }

    /// The `n` periodic window coefficients (empty for `n = 0`, `[1]` for `n = 1`).
    ///
    /// ```
    /// use envsim_spectral::Window;
    /// assert_eq!(Window::Boxcar.coefficients(3), vec![1.0, 1.0, 1.0]);
    /// ```
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        if n == 0 {
            return Vec::new();
        }
        if n == 1 || self == Window::Boxcar {
            return vec![1.0; n];
        }
        // scipy: fac = linspace(-pi, pi, n + 1)[:n]; w = sum a_k cos(k fac).
        // linspace computes start + i * step with step = (stop - start) / (num - 1).
        let m = n + 1;
        let step = (2.0 * std::f64::consts::PI) / (m - 1) as f64;
        let terms = self.cosine_terms();
        (0..n)
            .map(|i| {
                let fac = -std::f64::consts::PI + i as f64 * step;
                let mut w = 0.0;
                for (k, a) in terms.iter().enumerate() {
                    w += a * (k as f64 * fac).cos();
                }
                w
            })
            .collect()
    }

    /// The name used on the command line and in Python (`"hann"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Hamming => "hamming",
            Window::Blackman => "blackman",
            Window::Boxcar => "boxcar",
        }
    }
}

impl std::str::FromStr for Window {
    type Err = Error;

    /// Parses `hann` (also `hanning`), `hamming`, `blackman`, `boxcar` (also
    /// `rect`, `rectangular`, `none`), case-insensitively.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "hann" | "hanning" => Ok(Window::Hann),
            "hamming" => Ok(Window::Hamming),
            "blackman" => Ok(Window::Blackman),
            "boxcar" | "rect" | "rectangular" | "none" | "ones" => Ok(Window::Boxcar),
            _ => Err(Error::UnknownName {
                what: "window",
                name: s.to_string(),
                expected: "hann, hamming, blackman, boxcar",
            }),
        }
    }
}

/// Trend removed from each segment before windowing (`scipy.signal.detrend`).
///
/// ```
/// use envsim_spectral::Detrend;
/// assert_eq!("linear".parse::<Detrend>().unwrap(), Detrend::Linear);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Detrend {
    /// Nothing removed (scipy `detrend=False`).
    None,
    /// The segment's mean is removed (the default, as in scipy).
    #[default]
    Constant,
    /// The least-squares straight line through the segment is removed.
    Linear,
}

impl std::str::FromStr for Detrend {
    type Err = Error;

    /// Parses `none` (also `false`, `off`), `constant` (also `mean`), `linear`.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "none" | "false" | "off" => Ok(Detrend::None),
            "constant" | "mean" => Ok(Detrend::Constant),
            "linear" => Ok(Detrend::Linear),
            _ => Err(Error::UnknownName {
                what: "detrend",
                name: s.to_string(),
                expected: "none, constant, linear",
            }),
        }
    }
}

/// What the one-sided spectrum measures.
///
/// With window `w` (length `nperseg`) and sampling rate `fs`, the per-segment
/// scale factor applied to `conj(X_k) Y_k` is
///
/// ```text
/// Density   1 / (fs * sum_i w[i]^2)     -> units^2 / Hz (or units^2 / (cycles/m))
/// Spectrum  1 / (sum_i w[i])^2          -> units^2 (power per bin, a sine of
///                                          amplitude A shows A^2/2 at its bin)
/// ```
///
/// ```
/// use envsim_spectral::Scaling;
/// assert_eq!("spectrum".parse::<Scaling>().unwrap(), Scaling::Spectrum);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Scaling {
    /// Power spectral density (the default).
    #[default]
    Density,
    /// Power spectrum (power per frequency bin).
    Spectrum,
}

impl std::str::FromStr for Scaling {
    type Err = Error;

    /// Parses `density` or `spectrum`.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "density" => Ok(Scaling::Density),
            "spectrum" => Ok(Scaling::Spectrum),
            _ => Err(Error::UnknownName {
                what: "scaling",
                name: s.to_string(),
                expected: "density, spectrum",
            }),
        }
    }
}
