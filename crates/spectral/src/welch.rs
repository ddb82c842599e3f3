//! Welch's averaged periodogram: PSD, cross-spectrum, coherence, FRF, and the
//! streaming form.

use std::sync::Arc;

use realfft::num_complex::Complex64;
use realfft::{RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};

use crate::{Average, Detrend, Error, Scaling, Window};

mod median;
mod oneshot;
mod sides;
mod stream;

pub use oneshot::{PeriodogramConfig, coherence, csd, frf_h1, periodogram, welch};
pub use stream::WelchStream;

/// Parameters of a Welch estimate (everything but the sampling rate).
///
/// Defaults are those of `scipy.signal.welch`: `nperseg = 256`,
/// `noverlap = nperseg / 2` (integer division), `nfft = nperseg`, periodic Hann
/// window, constant detrend, density scaling.
///
/// ```
/// use envsim_spectral::{WelchConfig, Window};
/// let cfg = WelchConfig { nperseg: 1024, window: Window::Hamming, ..WelchConfig::default() };
/// assert_eq!(cfg.noverlap, None); // means 512
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WelchConfig {
    /// Samples per segment (>= 1).
    pub nperseg: usize,
    /// Samples shared by consecutive segments (`< nperseg`); `None` = `nperseg / 2`.
    pub noverlap: Option<usize>,
    /// FFT length (`>= nperseg`, the segment is zero-padded); `None` = `nperseg`.
    pub nfft: Option<usize>,
    /// Window applied to each (detrended) segment.
    pub window: Window,
    /// Trend removed from each segment before windowing.
    pub detrend: Detrend,
    /// Density (units²/Hz) or spectrum (units²) scaling.
    pub scaling: Scaling,
    /// How the segments' periodograms are combined: mean (Welch) or median
    /// (robust to bursts; bias-corrected as scipy does). PSD and CSD only:
    /// coherence and FRF always use the mean, as `scipy.signal.coherence` does.
    pub average: Average,
}

impl Default for WelchConfig {
    fn default() -> Self {
        Self {
            nperseg: 256,
            noverlap: None,
            nfft: None,
            window: Window::Hann,
            detrend: Detrend::Constant,
            scaling: Scaling::Density,
            average: Average::Mean,
        }
    }
}

/// A one-sided real spectrum: PSD, power spectrum or coherence.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequencies `k fs / nfft`, `k = 0 ..= nfft/2`, in the units of `fs`
    /// (Hz for time signals, cycles/m for road profiles).
    pub freq: Vec<f64>,
    /// The value at each frequency.
    pub values: Vec<f64>,
    /// How many segments were averaged.
    pub n_segments: usize,
}

/// A one-sided complex cross-spectrum `Pxy`.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossSpectrum {
    /// Frequencies, as in [`Spectrum::freq`].
    pub freq: Vec<f64>,
    /// `Pxy = mean over segments of conj(X) Y`, scaled (see [`Welch`]).
    pub values: Vec<Complex64>,
    /// How many segments were averaged.
    pub n_segments: usize,
}

/// A frequency-response estimate with its coherence.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    /// Frequencies, as in [`Spectrum::freq`].
    pub freq: Vec<f64>,
    /// `H1 = Pxy / Pxx` (output over input; 0 where `Pxx = 0`).
    pub h1: Vec<Complex64>,
    /// Magnitude-squared coherence `|Pxy|² / (Pxx Pyy)` (0 where `Pxx Pyy = 0`).
    pub coherence: Vec<f64>,
    /// How many segments were averaged.
    pub n_segments: usize,
}

/// A validated Welch estimator: window, scale and FFT plan built once, then
/// cheap calls on any number of signals.
///
/// # Conventions (those of `scipy.signal.welch` / `csd` / `coherence`)
///
/// * Segments: segment `s` covers samples `[s·step, s·step + nperseg)` with
///   `step = nperseg − noverlap`; there are `⌊(N − nperseg)/step⌋ + 1` of them. The
///   last partial segment (samples after the last full one) is **dropped**, no
///   padding. Fewer than `nperseg` samples is an error ([`Error::TooShort`]).
/// * Each segment is detrended, multiplied by the window `w`, zero-padded to
///   `nfft` and transformed: `X_k = Σ_i w_i x_i e^{−2πi ik/nfft}`.
/// * Per segment `P_k = c · conj(X_k) Y_k` with `c = 1/(fs Σw²)` (density) or
///   `c = 1/(Σw)²` (spectrum); the result is the **mean** over segments.
/// * One-sided: bins `k = 0 ..= ⌊nfft/2⌋` at `f_k = k fs / nfft`; every bin except
///   DC (and Nyquist when `nfft` is even) is doubled, so that `Σ_k P_k Δf` is the
///   mean square of the (windowed, detrended) signal.
/// * Units: density is `units² / (unit of fs)`: m²/Hz, N²/Hz, or for a road
///   profile sampled with `fs = 1/dx` cycles/m, m²/(cycles/m) = m³ (ISO 8608 `Gd`).
///
/// No allocation happens per segment: one workspace per call.
///
/// ```
/// use envsim_spectral::{Welch, WelchConfig};
/// let fs = 100.0;
/// let x: Vec<f64> = (0..4096).map(|i| (2.0 * std::f64::consts::PI * 12.5 * i as f64 / fs).sin()).collect();
/// let welch = Welch::new(fs, &WelchConfig { nperseg: 512, ..Default::default() }).unwrap();
/// let p = welch.psd(&x).unwrap();
/// let peak = p.values.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
/// assert_eq!(p.freq[peak], 12.5);
/// ```
#[derive(Clone)]
pub struct Welch {
    fs: f64,
    nperseg: usize,
    noverlap: usize,
    nfft: usize,
    detrend: Detrend,
    /// Shared: a clone (a stream, a thread) does not copy `nperseg` values.
    window: Arc<[f64]>,
    scale: f64,
    average: Average,
    fft: Arc<dyn RealToComplex<f64>>,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch")
            .field("fs", &self.fs)
            .field("nperseg", &self.nperseg)
            .field("noverlap", &self.noverlap)
            .field("nfft", &self.nfft)
            .field("detrend", &self.detrend)
            .finish_non_exhaustive()
    }
}

/// Summed `|X|²`, `|Y|²`, `conj(X) Y` and the segment count.
type CrossSums = (Vec<f64>, Vec<f64>, Vec<Complex64>, usize);

/// Scratch buffers of one Welch call (allocated once, reused for every segment).
pub(crate) struct Workspace {
    pub(crate) input: Vec<f64>,
    pub(crate) x: Vec<Complex64>,
    pub(crate) y: Vec<Complex64>,
    pub(crate) scratch: Vec<Complex64>,
}

impl Welch {
    /// Validates the configuration and plans the FFT.
    ///
    /// Errors: `fs` not finite and positive, `nperseg = 0`, `noverlap >= nperseg`,
    /// `nfft < nperseg`.
    pub fn new(fs: f64, config: &WelchConfig) -> Result<Self, Error> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::InvalidParameter {
                name: "fs",
                value: fs,
                reason: "the sampling rate must be finite and positive",
            });
        }
        let nperseg = config.nperseg;
        if nperseg == 0 {
            return Err(Error::InvalidParameter {
                name: "nperseg",
                value: 0.0,
                reason: "a segment needs at least one sample",
            });
        }
        for (name, value) in [
            ("nperseg", nperseg),
            ("nfft", config.nfft.unwrap_or(nperseg)),
        ] {
            if value > crate::MAX_SEGMENT {
                return Err(Error::TooLarge {
                    name,
                    value,
                    limit: crate::MAX_SEGMENT,
                });
            }
        }
        let noverlap = config.noverlap.unwrap_or(nperseg / 2);
        if noverlap >= nperseg {
            return Err(Error::InvalidParameter {
                name: "noverlap",
                value: noverlap as f64,
                reason: "the overlap must be smaller than nperseg",
            });
        }
        let nfft = config.nfft.unwrap_or(nperseg);
        if nfft < nperseg {
            return Err(Error::InvalidParameter {
                name: "nfft",
                value: nfft as f64,
                reason: "nfft must be at least nperseg",
            });
        }
        config.window.validate(nperseg)?;
        let window = config.window.coefficients(nperseg);
        let scale = match config.scaling {
            Scaling::Density => 1.0 / (fs * window.iter().map(|w| w * w).sum::<f64>()),
            Scaling::Spectrum => {
                let s: f64 = window.iter().sum();
                1.0 / (s * s)
            }
        };
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(nfft);
        Ok(Self {
            fs,
            nperseg,
            noverlap,
            nfft,
            detrend: config.detrend,
            window: window.into(),
            scale,
            average: config.average,
            fft,
        })
    }

    /// Sampling rate given at construction.
    pub fn fs(&self) -> f64 {
        self.fs
    }

    /// Samples per segment.
    pub fn nperseg(&self) -> usize {
        self.nperseg
    }

    /// Overlap in samples (resolved default).
    pub fn noverlap(&self) -> usize {
        self.noverlap
    }

    /// FFT length (resolved default).
    pub fn nfft(&self) -> usize {
        self.nfft
    }

    /// Hop between segment starts, `nperseg − noverlap`.
    pub fn step(&self) -> usize {
        self.nperseg - self.noverlap
    }

    /// Number of one-sided bins, `nfft/2 + 1`.
    pub fn n_freqs(&self) -> usize {
        self.nfft / 2 + 1
    }

    /// The one-sided frequencies `k fs / nfft` (as `numpy.fft.rfftfreq`).
    pub fn frequencies(&self) -> Vec<f64> {
        let d = 1.0 / self.fs;
        let val = 1.0 / (self.nfft as f64 * d);
        (0..self.n_freqs()).map(|k| k as f64 * val).collect()
    }

    /// Number of full segments in `n` samples (0 if `n < nperseg`).
    pub fn n_segments(&self, n: usize) -> usize {
        if n < self.nperseg {
            0
        } else {
            (n - self.nperseg) / self.step() + 1
        }
    }

    pub(crate) fn workspace(&self) -> Workspace {
        Workspace {
            input: self.fft.make_input_vec(),
            x: self.fft.make_output_vec(),
            y: self.fft.make_output_vec(),
            scratch: self.fft.make_scratch_vec(),
        }
    }

    pub(crate) fn check(&self, x: &[f64], name: &'static str) -> Result<usize, Error> {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                signal: name,
                index: i,
                value: x[i],
            });
        }
        match self.n_segments(x.len()) {
            0 => Err(Error::TooShort {
                needed: self.nperseg,
                got: x.len(),
            }),
            n => Ok(n),
        }
    }

    /// Detrends, windows and transforms one segment into `out`.
    pub(crate) fn transform(
        &self,
        seg: &[f64],
        input: &mut [f64],
        out: &mut [Complex64],
        scratch: &mut [Complex64],
    ) {
        let n = self.nperseg;
        debug_assert_eq!(seg.len(), n);
        let w: &[f64] = &self.window;
        match self.detrend {
            Detrend::None => {
                for ((o, &s), &wi) in input.iter_mut().zip(seg).zip(w) {
                    *o = s * wi;
                }
            }
            Detrend::Constant => {
                let mean = seg.iter().sum::<f64>() / n as f64;
                for ((o, &s), &wi) in input.iter_mut().zip(seg).zip(w) {
                    *o = (s - mean) * wi;
                }
            }
            Detrend::Linear => {
                let mean = seg.iter().sum::<f64>() / n as f64;
                let c = (n as f64 - 1.0) / 2.0;
                let slope = if n > 1 {
                    let sxx = n as f64 * ((n * n) as f64 - 1.0) / 12.0;
                    seg.iter()
                        .enumerate()
                        .map(|(i, &s)| (i as f64 - c) * (s - mean))
                        .sum::<f64>()
                        / sxx
                } else {
                    0.0
                };
                for (i, ((o, &s), &wi)) in input.iter_mut().zip(seg).zip(w).enumerate() {
                    *o = (s - mean - slope * (i as f64 - c)) * wi;
                }
            }
        }
        input[n..].fill(0.0);
        self.fft
            .process_with_scratch(input, out, scratch)
            .expect("buffer sizes come from the plan");
    }

    /// Turns summed `|X|²` (or `conj(X)Y`) into the one-sided scaled mean.
    fn finish_scale(&self, nseg: usize) -> impl Fn(usize) -> f64 + '_ {
        let nf = self.n_freqs();
        let even = self.nfft.is_multiple_of(2);
        let base = self.scale / nseg as f64;
        move |k| {
            let doubled = k > 0 && !(even && k == nf - 1);
            if doubled { 2.0 * base } else { base }
        }
    }

    /// Welch power spectral density of `x` (see the conventions above): the
    /// [`WelchStream`] fed `x` in one block, so a stream in any chunking
    /// gives the same bits.
    ///
    /// Errors: a non-finite sample, fewer than `nperseg` samples.
    pub fn psd(&self, x: &[f64]) -> Result<Spectrum, Error> {
        let mut s = self.stream();
        s.extend(x)?;
        s.finish()
    }

    /// The PSD from the summed `|X|²` of `nseg` segments, checked finite
    /// (every mean-averaged PSD, one-shot, parallel or streamed, ends here).
    pub(crate) fn finish_psd(&self, mut acc: Vec<f64>, nseg: usize) -> Result<Spectrum, Error> {
        let f = self.finish_scale(nseg);
        for (k, a) in acc.iter_mut().enumerate() {
            *a *= f(k);
        }
        crate::check_output("psd", &acc)?;
        Ok(Spectrum {
            freq: self.frequencies(),
            values: acc,
            n_segments: nseg,
        })
    }

    /// Sums of `|X|²`, `|Y|²` and `conj(X) Y` over the segments of two signals.
    fn cross_sums(&self, x: &[f64], y: &[f64]) -> Result<CrossSums, Error> {
        if x.len() != y.len() {
            return Err(Error::LengthMismatch {
                x: x.len(),
                y: y.len(),
            });
        }
        let nseg = self.check(x, "x")?;
        self.check(y, "y")?;
        let nf = self.n_freqs();
        let mut ws = self.workspace();
        let (mut pxx, mut pyy) = (vec![0.0; nf], vec![0.0; nf]);
        let mut pxy = vec![Complex64::new(0.0, 0.0); nf];
        let step = self.step();
        for s in 0..nseg {
            let r = s * step..s * step + self.nperseg;
            self.transform(&x[r.clone()], &mut ws.input, &mut ws.x, &mut ws.scratch);
            self.transform(&y[r], &mut ws.input, &mut ws.y, &mut ws.scratch);
            for k in 0..nf {
                let (a, b) = (ws.x[k], ws.y[k]);
                pxx[k] += a.norm_sqr();
                pyy[k] += b.norm_sqr();
                pxy[k] += a.conj() * b;
            }
        }
        Ok((pxx, pyy, pxy, nseg))
    }

    /// Cross-spectral density `Pxy = mean(conj(X) Y)` (scipy's `csd(x, y)`).
    ///
    /// Errors: lengths differ, a non-finite sample, fewer than `nperseg` samples.
    pub fn csd(&self, x: &[f64], y: &[f64]) -> Result<CrossSpectrum, Error> {
        if self.average == Average::Median {
            let s = self.csd_median(x, y)?;
            crate::check_complex("pxy", &s.values)?;
            return Ok(s);
        }
        let (_, _, mut pxy, nseg) = self.cross_sums(x, y)?;
        let f = self.finish_scale(nseg);
        for (k, p) in pxy.iter_mut().enumerate() {
            *p *= f(k);
        }
        crate::check_complex("pxy", &pxy)?;
        Ok(CrossSpectrum {
            freq: self.frequencies(),
            values: pxy,
            n_segments: nseg,
        })
    }

    /// Magnitude-squared coherence `|Pxy|² / (Pxx Pyy)` in `[0, 1]`
    /// (scipy's `coherence`); 0 at bins where `Pxx Pyy = 0`.
    pub fn coherence(&self, x: &[f64], y: &[f64]) -> Result<Spectrum, Error> {
        let frf = self.frf_h1(x, y)?;
        Ok(Spectrum {
            freq: frf.freq,
            values: frf.coherence,
            n_segments: frf.n_segments,
        })
    }

    /// Frequency-response estimate `H1 = Pxy / Pxx` from input `x` to output `y`,
    /// with the coherence. Scaling cancels in both; bins where `Pxx = 0` get
    /// `H1 = 0` and coherence 0 (no input power, nothing to estimate).
    pub fn frf_h1(&self, x: &[f64], y: &[f64]) -> Result<Frf, Error> {
        let (pxx, pyy, pxy, nseg) = self.cross_sums(x, y)?;
        let f = self.finish_scale(nseg);
        let mut h1 = Vec::with_capacity(pxx.len());
        let mut coh = Vec::with_capacity(pxx.len());
        for k in 0..pxx.len() {
            let c = f(k);
            let (sxx, syy, sxy) = (pxx[k] * c, pyy[k] * c, pxy[k] * c);
            h1.push(if sxx > 0.0 {
                sxy / sxx
            } else {
                Complex64::new(0.0, 0.0)
            });
            let d = sxx * syy;
            coh.push(if d > 0.0 {
                sxy.norm_sqr() / sxx / syy
            } else {
                0.0
            });
        }
        crate::check_complex("h1", &h1)?;
        crate::check_output("coherence", &coh)?;
        Ok(Frf {
            freq: self.frequencies(),
            h1,
            coherence: coh,
            n_segments: nseg,
        })
    }
}

#[inline]
pub(crate) fn accumulate_power(acc: &mut [f64], x: &[Complex64]) {
    for (a, c) in acc.iter_mut().zip(x) {
        *a += c.re * c.re + c.im * c.im;
    }
}
