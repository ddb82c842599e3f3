//! Time- and frequency-domain figures of a force signal.
//!
//! Conventions (the seed paper does not state its own):
//! * the *dynamic* force is `fz - F_static`, the deviation from the static
//!   wheel load; its RMS is [`ForceMetrics::rms_dyn`];
//! * a sample is *in lift-off* when the contact force is zero (the contact link
//!   never pulls, so `fz <= 0` means the tyre has left the road);
//! * band RMS is the square root of the one-sided Welch PSD integrated over the
//!   band ([`envsim_spectral::band_rms`], trapezoids);
//! * the tyre-mode peak is the bin of [`MODE_SEARCH_BAND`] that stands highest
//!   above the spectrum's power-law trend over that band ([`spectral_peak`]).

use envsim_spectral::{Spectrum, band_rms};

use super::Error;

/// The four bands of the study (Hz): below the seed's "no difference" limit,
/// up to its "SCP is higher" limit, above it, and around the tyre mode.
pub const BANDS: [(f64, f64); 4] = [(0.0, 10.0), (10.0, 19.0), (19.0, 60.0), (60.0, 100.0)];

/// Bins of the moving average that smooths the log-PSD residual before the
/// tyre-mode peak is picked ([`spectral_peak`]).
pub const SMOOTH_BINS: usize = 3;

/// Where the tyre-mode peak is searched (Hz): the belt mode of the TNO tyre is
/// 76.6 Hz with the rim held, the seed reports 77.7 Hz, Pacejka ~80 Hz.
pub const MODE_SEARCH_BAND: (f64, f64) = (50.0, 120.0);

/// Figures of one contact-force signal.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceMetrics {
    /// Static wheel load the dynamic force is measured from, N.
    pub f_static: f64,
    /// RMS of `fz - f_static`, N.
    pub rms_dyn: f64,
    /// Largest contact force, N.
    pub max: f64,
    /// Smallest contact force, N (0 in lift-off).
    pub min: f64,
    /// Largest `|fz - f_static|`, N.
    pub peak_dyn: f64,
    /// Crest factor `peak_dyn / rms_dyn` (how sharp the peaks are).
    pub crest: f64,
    /// Time with `fz <= 0`, s.
    pub liftoff_time: f64,
    /// Fraction of the samples with `fz <= 0`.
    pub liftoff_fraction: f64,
    /// Band RMS over each of [`BANDS`], N.
    pub band_rms: [f64; 4],
    /// Frequency of the tyre-mode peak, Hz (0 when the band holds no
    /// power: [`spectral_peak`]).
    pub mode_freq: f64,
    /// PSD level at the tyre-mode peak, N²/Hz (0 with `mode_freq`).
    pub mode_level: f64,
}

impl ForceMetrics {
    /// The figures of `fz` sampled every `dt` seconds, with its PSD `psd`.
    pub fn new(fz: &[f64], dt: f64, f_static: f64, psd: &Spectrum) -> Result<ForceMetrics, Error> {
        if fz.is_empty() {
            return Err(Error::Config {
                field: "length",
                reason: "the analysed stretch holds no samples".to_string(),
            });
        }
        let n = fz.len() as f64;
        let mut ss = 0.0;
        let (mut max, mut min, mut peak) = (f64::NEG_INFINITY, f64::INFINITY, 0.0f64);
        let mut off = 0usize;
        for &f in fz {
            let d = f - f_static;
            ss += d * d;
            max = max.max(f);
            min = min.min(f);
            peak = peak.max(d.abs());
            if f <= 0.0 {
                off += 1;
            }
        }
        let rms_dyn = (ss / n).sqrt();
        let mut bands = [0.0; 4];
        for (b, &(lo, hi)) in bands.iter_mut().zip(BANDS.iter()) {
            *b = band_rms(&psd.freq, &psd.values, lo, hi)?;
        }
        let (mode_freq, mode_level) = spectral_peak(psd, MODE_SEARCH_BAND)?;
        Ok(ForceMetrics {
            f_static,
            rms_dyn,
            max,
            min,
            peak_dyn: peak,
            crest: if rms_dyn > 0.0 { peak / rms_dyn } else { 0.0 },
            liftoff_time: off as f64 * dt,
            liftoff_fraction: off as f64 / n,
            band_rms: bands,
            mode_freq,
            mode_level,
        })
    }
}

/// The resonance peak of a PSD in `[band.0, band.1]`: the bin that stands
/// highest above the spectrum's power-law trend over the band, with its
/// frequency and PSD level.
///
/// A force spectrum driven by a road falls steeply with frequency (the road's
/// height PSD goes as `f^-2`), so the plain maximum of a band sits at its lower
/// edge; a mode shows as a bump on that slope. The trend is the least-squares
/// line `ln P = a + b ln f` through the band's bins; the residuals
/// `ln P - (a + b ln f)` are smoothed by a centred moving average of
/// [`SMOOTH_BINS`] bins; the peak is the bin of the largest smoothed residual,
/// refined by the vertex of the parabola through the smoothed residuals at
/// that bin and its neighbours (kept within half a bin), and the level is the
/// `P` at the refined frequency (the parabola through the raw residuals there,
/// plus the trend).
/// A peak on the band's edge bin is the bin itself.
///
/// A band with fewer than 3 bins is an error (the resolution `nperseg`
/// gives is too coarse); a band of 3 or more bins of which fewer than 3 hold
/// power has no peak, `(0, 0)`: the force did not vary there, as when the
/// tyre is in the air through every Welch segment (such a run is out of the
/// model's range, [`super::physics::in_range`], and no verdict reads it).
pub fn spectral_peak(psd: &Spectrum, band: (f64, f64)) -> Result<(f64, f64), Error> {
    let f = &psd.freq;
    let p = &psd.values;
    let in_band: Vec<usize> = (0..f.len())
        .filter(|&i| f[i] >= band.0 && f[i] <= band.1 && f[i] > 0.0)
        .collect();
    if in_band.len() < 3 {
        return Err(Error::Config {
            field: "nperseg",
            reason: format!(
                "the force spectrum has fewer than 3 bins in the tyre-mode band {}-{} Hz",
                band.0, band.1
            ),
        });
    }
    let idx: Vec<usize> = in_band.into_iter().filter(|&i| p[i] > 0.0).collect();
    if idx.len() < 3 {
        // The band is resolved but holds (almost) no power: the force did
        // not vary there (a tyre in the air through every Welch segment,
        // a run out of the model's range), so it has no mode to find.
        return Ok((0.0, 0.0));
    }
    // Least-squares trend of ln P against ln f.
    let m = idx.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for &i in &idx {
        let (x, y) = (f[i].ln(), p[i].ln());
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    let den = m * sxx - sx * sx;
    let b = if den > 0.0 {
        (m * sxy - sx * sy) / den
    } else {
        0.0
    };
    let a = (sy - b * sx) / m;
    // Residuals above the trend, smoothed by a centred moving average over
    // SMOOTH_BINS bins (fewer at the band's edges): a flat top over two bins
    // or a one-bin spike of the Welch estimate no longer moves the peak.
    let raw: Vec<f64> = idx
        .iter()
        .map(|&i| p[i].ln() - (a + b * f[i].ln()))
        .collect();
    let half = SMOOTH_BINS / 2;
    let smooth: Vec<f64> = (0..raw.len())
        .map(|j| {
            let lo = j.saturating_sub(half);
            let hi = (j + half + 1).min(raw.len());
            raw[lo..hi].iter().sum::<f64>() / (hi - lo) as f64
        })
        .collect();
    let mut k = 0;
    for j in 0..smooth.len() {
        if smooth[j] > smooth[k] {
            k = j;
        }
    }
    let at = |j: usize| (f[idx[j]], p[idx[j]]);
    if k == 0 || k + 1 == smooth.len() {
        return Ok(at(k));
    }
    let (y0, y1, y2) = (smooth[k - 1], smooth[k], smooth[k + 1]);
    let denom = y0 - 2.0 * y1 + y2;
    if denom.is_nan() || denom >= 0.0 {
        return Ok(at(k));
    }
    let delta = (0.5 * (y0 - y2) / denom).clamp(-0.5, 0.5);
    let (fa, fb) = (f[idx[k]], f[idx[k + 1]]);
    let fk = fa + delta * (fb - fa);
    // the level: the raw residuals' parabola at the refined frequency
    let (r0, r1, r2) = (raw[k - 1], raw[k], raw[k + 1]);
    let r = r1 + 0.5 * delta * (r2 - r0) + 0.5 * delta * delta * (r0 - 2.0 * r1 + r2);
    Ok((fk, (r + a + b * fk.ln()).exp()))
}

/// Relative difference `(a - b) / b` in percent.
pub fn pct(a: f64, b: f64) -> f64 {
    if b == 0.0 { 0.0 } else { 100.0 * (a - b) / b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_without_power_has_no_peak_and_a_band_without_bins_is_an_error() {
        // The seed preset's fixed axle in the air over a whole 60 m road:
        // every bin of the band is resolved and exactly zero.
        let flat = |df: f64| Spectrum {
            freq: (0..513).map(|i| i as f64 * df).collect(),
            values: vec![0.0; 513],
            n_segments: 10,
        };
        assert_eq!(
            spectral_peak(&flat(2.0), MODE_SEARCH_BAND).unwrap(),
            (0.0, 0.0)
        );
        let fz = vec![0.0; 2048];
        let m = ForceMetrics::new(&fz, 0.001, 2500.0, &flat(2.0)).unwrap();
        assert_eq!(
            (m.mode_freq, m.mode_level, m.liftoff_fraction),
            (0.0, 0.0, 1.0)
        );
        // Too coarse a resolution is still the configuration's error.
        let e = spectral_peak(&flat(40.0), MODE_SEARCH_BAND).unwrap_err();
        assert!(e.to_string().contains("fewer than 3 bins"), "{e}");
    }

    #[test]
    fn peak_of_a_sampled_gaussian_is_refined() {
        // A bump on a steep power-law slope: the plain maximum of the band is
        // at its lower edge, the resonance is where the bump stands out.
        let f: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let p: Vec<f64> = f
            .iter()
            .map(|&x| {
                1e6 * x.max(1.0).powi(-4) * (1.0 + 4.0 * (-(x - 83.3f64).powi(2) / 8.0).exp())
            })
            .collect();
        let s = Spectrum {
            freq: f,
            values: p.clone(),
            n_segments: 1,
        };
        let (fp, lp) = spectral_peak(&s, MODE_SEARCH_BAND).unwrap();
        assert!((fp - 83.3).abs() < 0.3, "{fp}");
        let at = |x: f64| 1e6 * x.powi(-4) * (1.0 + 4.0 * (-(x - 83.3f64).powi(2) / 8.0).exp());
        assert!((lp / at(fp) - 1.0).abs() < 0.05, "{lp} vs {}", at(fp));
        // A pure power law has no bump: the answer is some bin, never an error.
        let q: Vec<f64> = s.freq.iter().map(|&x| x.max(1.0).powi(-2)).collect();
        let s2 = Spectrum {
            freq: s.freq.clone(),
            values: q,
            n_segments: 1,
        };
        assert!(spectral_peak(&s2, MODE_SEARCH_BAND).is_ok());
        // A one-bin outlier of the estimate (here at 98 Hz, 3x) does not
        // move the peak off the broad resonance.
        let mut spiky = p.clone();
        spiky[98] *= 3.0;
        let s3 = Spectrum {
            freq: s.freq.clone(),
            values: spiky,
            n_segments: 1,
        };
        let (f3, _) = spectral_peak(&s3, MODE_SEARCH_BAND).unwrap();
        assert!((f3 - 83.3).abs() < 0.6, "{f3}");
        // A flat top over two bins is picked between them, not at either edge.
        let flat: Vec<f64> = s
            .freq
            .iter()
            .map(|&x| 1e6 * x.max(1.0).powi(-4) * if x == 80.0 || x == 81.0 { 5.0 } else { 1.0 })
            .collect();
        let s4 = Spectrum {
            freq: s.freq.clone(),
            values: flat,
            n_segments: 1,
        };
        let (f4, _) = spectral_peak(&s4, MODE_SEARCH_BAND).unwrap();
        assert!((f4 - 80.5).abs() <= 0.5, "{f4}");
    }

    #[test]
    fn metrics_of_a_known_signal() {
        // fz = 1000 + 100 sin, plus a stretch of lift-off.
        let mut fz: Vec<f64> = (0..1000)
            .map(|i| 1000.0 + 100.0 * (i as f64 * 0.1).sin())
            .collect();
        fz.extend(std::iter::repeat_n(0.0, 10));
        let f: Vec<f64> = (0..=200).map(|i| i as f64).collect();
        let p = vec![1.0; f.len()];
        let s = Spectrum {
            freq: f,
            values: p,
            n_segments: 1,
        };
        let m = ForceMetrics::new(&fz, 0.001, 1000.0, &s).unwrap();
        assert_eq!(m.min, 0.0);
        assert_eq!(m.peak_dyn, 1000.0);
        assert!((m.liftoff_time - 0.010).abs() < 1e-15);
        assert!((m.band_rms[0] - 10f64.sqrt()).abs() < 1e-12);
        assert!((m.band_rms[3] - 40f64.sqrt()).abs() < 1e-12);
        let expect = ((0..1000)
            .map(|i| (100.0 * (i as f64 * 0.1).sin()).powi(2))
            .sum::<f64>()
            + 10.0 * 1e6)
            / 1010.0;
        assert!((m.rms_dyn - expect.sqrt()).abs() < 1e-9);
    }
}
