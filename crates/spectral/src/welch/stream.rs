//! The streaming form of the Welch estimator.

use super::Spectrum;
use super::{Welch, Workspace, accumulate_power};
use crate::{Average, Error};

impl Welch {
    /// A streaming estimator with this configuration: push samples as they come,
    /// memory `O(nperseg)`, the same numbers as [`Welch::psd`] on the whole signal.
    ///
    /// ```
    /// use envsim_spectral::{Welch, WelchConfig};
    /// let x: Vec<f64> = (0..1000).map(|i| ((i * 7919) % 101) as f64).collect();
    /// let w = Welch::new(2.0, &WelchConfig { nperseg: 64, ..Default::default() }).unwrap();
    /// let mut s = w.stream();
    /// for &v in &x { s.push(v).unwrap(); }
    /// assert_eq!(s.finish().unwrap(), w.psd(&x).unwrap());
    /// ```
    pub fn stream(&self) -> WelchStream {
        WelchStream {
            ws: self.workspace(),
            acc: vec![0.0; self.n_freqs()],
            segments: Vec::new(),
            buf: Vec::with_capacity(self.nperseg),
            nseg: 0,
            count: 0,
            welch: self.clone(),
        }
    }
}

/// Streaming Welch PSD (see [`Welch::stream`]).
///
/// Keeps one segment of samples, the FFT workspace and the running sums:
/// `O(nperseg)` memory whatever the length of the input. Segments are processed
/// as soon as they are complete, in the same order and with the same arithmetic
/// as [`Welch::psd`], so the result is bit-identical. With median averaging
/// every segment's periodogram is kept (`O(segments × nfft)` memory), as the
/// median needs them all.
pub struct WelchStream {
    welch: Welch,
    ws: Workspace,
    acc: Vec<f64>,
    segments: Vec<Vec<f64>>,
    buf: Vec<f64>,
    nseg: usize,
    count: usize,
}

impl std::fmt::Debug for WelchStream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WelchStream")
            .field("welch", &self.welch)
            .field("samples", &self.count)
            .field("segments", &self.nseg)
            .finish_non_exhaustive()
    }
}

impl WelchStream {
    /// Adds one sample. Errors on a non-finite value (its index in the stream).
    pub fn push(&mut self, v: f64) -> Result<(), Error> {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                signal: "x",
                index: self.count,
                value: v,
            });
        }
        self.count += 1;
        self.buf.push(v);
        if self.buf.len() == self.welch.nperseg {
            let w = &self.welch;
            w.transform(
                &self.buf,
                &mut self.ws.input,
                &mut self.ws.x,
                &mut self.ws.scratch,
            );
            if w.average == Average::Median {
                self.segments
                    .push(self.ws.x.iter().map(|c| c.norm_sqr()).collect());
            } else {
                accumulate_power(&mut self.acc, &self.ws.x);
            }
            self.nseg += 1;
            let step = w.step();
            self.buf.drain(..step);
        }
        Ok(())
    }

    /// Adds a block of samples.
    pub fn extend(&mut self, xs: &[f64]) -> Result<(), Error> {
        xs.iter().try_for_each(|&v| self.push(v))
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.count
    }

    /// Full segments processed so far.
    pub fn segments(&self) -> usize {
        self.nseg
    }

    /// The PSD of everything pushed. Errors if fewer than `nperseg` samples came.
    pub fn finish(self) -> Result<Spectrum, Error> {
        if self.nseg == 0 {
            return Err(Error::TooShort {
                needed: self.welch.nperseg,
                got: self.count,
            });
        }
        if self.welch.average == Average::Median {
            return Ok(self.welch.finish_median(&self.segments));
        }
        self.welch.finish_psd(self.acc, self.nseg)
    }
}
