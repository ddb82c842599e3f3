//! Band RMS and one-third-octave band levels of a one-sided PSD.

use crate::Error;

fn check_spectrum(f: &[f64], psd: &[f64]) -> Result<(), Error> {
    if f.len() != psd.len() {
        return Err(Error::LengthMismatch {
            x: f.len(),
            y: psd.len(),
        });
    }
    if f.len() < 2 {
        return Err(Error::TooShort {
            needed: 2,
            got: f.len(),
        });
    }
    if !f[0].is_finite() {
        return Err(Error::InvalidParameter {
            name: "f",
            value: f[0],
            reason: "frequencies must be finite",
        });
    }
    for (i, w) in f.windows(2).enumerate() {
        if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) || !w[1].is_finite() {
            return Err(Error::NotIncreasing {
                index: i + 1,
                value: w[1],
                previous: w[0],
            });
        }
    }
    if let Some(i) = psd.iter().position(|p| !(p.is_finite() && *p >= 0.0)) {
        return Err(Error::InvalidParameter {
            name: "psd",
            value: psd[i],
            reason: "a PSD value must be finite and non-negative",
        });
    }
    Ok(())
}

/// Mean square in `[lo, hi]` of an already-validated spectrum: the trapezoid
/// integral of the piecewise-linear PSD, clipped to `[f[0], f[last]]`.
fn integrate(f: &[f64], psd: &[f64], lo: f64, hi: f64) -> f64 {
    let lo = lo.max(f[0]);
    let hi = hi.min(f[f.len() - 1]);
    if hi <= lo {
        return 0.0;
    }
    // First interval [f[i], f[i+1]] that ends after lo.
    let start = f.partition_point(|&v| v <= lo).saturating_sub(1);
    let mut total = 0.0;
    for i in start..f.len() - 1 {
        let (f0, f1) = (f[i], f[i + 1]);
        if f0 >= hi {
            break;
        }
        let a = lo.max(f0);
        let b = hi.min(f1);
        if b <= a {
            continue;
        }
        let slope = (psd[i + 1] - psd[i]) / (f1 - f0);
        let pa = psd[i] + slope * (a - f0);
        let pb = psd[i] + slope * (b - f0);
        total += 0.5 * (pa + pb) * (b - a);
    }
    total
}

/// RMS of the signal in the band `[lo, hi]`: the square root of the integral of
/// the one-sided PSD over the band,
///
/// ```text
/// rms = sqrt( ∫_lo^hi P(f) df )
/// ```
///
/// with `P` linearly interpolated between the bins and the integral taken
/// exactly (trapezoids, partial bins at the band edges included). The band is
/// clipped to the frequencies given. Note that over the whole range
/// `[0, fs/2]` this is the trapezoid rule, which weighs the DC and Nyquist bins
/// by one half: `Σ_k P_k Δf` (Parseval's mean square) exceeds it by
/// `(P_0 + P_last) Δf / 2`.
///
/// Errors: lengths differ, fewer than 2 bins, frequencies not strictly
/// increasing, a negative or non-finite PSD value, `lo >= hi`, or a band that
/// does not overlap the frequencies at all.
///
/// ```
/// use envsim_spectral::band_rms;
/// let f = [0.0, 1.0, 2.0, 3.0];
/// let p = [2.0, 2.0, 2.0, 2.0]; // white: 2 units²/Hz
/// assert!((band_rms(&f, &p, 0.5, 2.5).unwrap() - 2.0_f64.sqrt() * 2.0_f64.sqrt()).abs() < 1e-12);
/// ```
pub fn band_rms(f: &[f64], psd: &[f64], lo: f64, hi: f64) -> Result<f64, Error> {
    check_spectrum(f, psd)?;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(Error::InvalidBand { lo, hi });
    }
    let (fmin, fmax) = (f[0], f[f.len() - 1]);
    if hi <= fmin || lo >= fmax {
        return Err(Error::BandOutside {
            lo,
            hi,
            f_min: fmin,
            f_max: fmax,
        });
    }
    let rms = integrate(f, psd, lo, hi).sqrt();
    crate::check_output("band_rms", &[rms])?;
    Ok(rms)
}

/// One band of a fractional-octave analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Exact mid-band frequency `10^(m/10)` (base-10 bands, IEC 61260), in the
    /// units of the spectrum's frequencies.
    pub centre: f64,
    /// Lower edge `centre · 10^(-1/20)`.
    pub lower: f64,
    /// Upper edge `centre · 10^(1/20)`.
    pub upper: f64,
    /// Mean square in the band, `∫ P df` over `[lower, upper]` (as [`band_rms`]).
    pub mean_square: f64,
}

impl Band {
    /// RMS in the band, `sqrt(mean_square)`.
    pub fn rms(&self) -> f64 {
        self.mean_square.sqrt()
    }

    /// Band level in dB relative to an RMS `reference`:
    /// `10 log10(mean_square / reference²)` (−∞ for an empty band).
    pub fn level_db(&self, reference: f64) -> f64 {
        10.0 * (self.mean_square / (reference * reference)).log10()
    }
}

/// One-third-octave band levels of a one-sided PSD.
///
/// Bands are base-10 (IEC 61260 / ANSI S1.11): band `m` has the exact centre
/// `f_m = 10^(m/10)` (1 Hz at `m = 0`, 1000 Hz at `m = 30`; nominal labels such
/// as 1.25 or 1.6 are roundings of these) and edges `f_m · 10^(∓1/20)`. Every band
/// whose edges lie inside `[f[1], f[last]]` is returned, in increasing order (the
/// DC bin is never the only support of a band). The mean square of each band is
/// the integral of the linearly interpolated PSD over the band (see
/// [`band_rms`]), so the bands tile the covered range without gaps or overlap.
///
/// Errors: as [`band_rms`]; no band fits in the range ([`Error::BandOutside`]).
///
/// ```
/// use envsim_spectral::third_octave_bands;
/// let f: Vec<f64> = (0..=1000).map(|k| k as f64).collect();
/// let p = vec![1.0; f.len()];
/// let bands = third_octave_bands(&f, &p).unwrap();
/// let b = bands.iter().find(|b| (b.centre - 100.0).abs() < 1e-9).unwrap();
/// assert!((b.mean_square - (b.upper - b.lower)).abs() < 1e-9);
/// ```
pub fn third_octave_bands(f: &[f64], psd: &[f64]) -> Result<Vec<Band>, Error> {
    check_spectrum(f, psd)?;
    let (fmin, fmax) = (f[1], f[f.len() - 1]);
    let half = 10f64.powf(1.0 / 20.0);
    let tol = 1e-12;
    let m_lo = (10.0 * (fmin * half).log10()).floor() as i64 - 1;
    let m_hi = (10.0 * (fmax / half).log10()).ceil() as i64 + 1;
    let mut out = Vec::new();
    if fmin > 0.0 {
        for m in m_lo..=m_hi {
            let centre = 10f64.powf(m as f64 / 10.0);
            let (lower, upper) = (centre / half, centre * half);
            if lower >= fmin * (1.0 - tol) && upper <= fmax * (1.0 + tol) {
                out.push(Band {
                    centre,
                    lower,
                    upper,
                    mean_square: integrate(f, psd, lower, upper),
                });
            }
        }
    }
    if out.is_empty() {
        return Err(Error::BandOutside {
            lo: fmin,
            hi: fmax,
            f_min: f[0],
            f_max: fmax,
        });
    }
    let ms: Vec<f64> = out.iter().map(|b| b.mean_square).collect();
    crate::check_output("mean_square", &ms)?;
    Ok(out)
}
