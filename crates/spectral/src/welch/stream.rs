//! The streaming form of the Welch estimator (also the body of [`Welch::psd`]).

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
            buf: Vec::new(),
            nseg: 0,
            count: 0,
            welch: self.clone(),
        }
    }
}

/// Streaming Welch PSD (see [`Welch::stream`]).
///
/// Keeps less than one segment of samples between calls, the FFT workspace
/// and the running sums: `O(nperseg)` memory whatever the length of the
/// input. Segments are processed as soon as they are complete, in the same
/// order and with the same arithmetic as [`Welch::psd`] (which is this
/// stream fed the whole slice at once), so the result is bit-identical in
/// any chunking. A block given to [`WelchStream::extend`] is read in place:
/// only the segments that straddle two blocks are gathered (at most
/// `2 nperseg` samples copied per block). With median averaging every
/// segment's periodogram is kept (`O(segments × nfft)` memory), as the
/// median needs them all.
pub struct WelchStream {
    welch: Welch,
    ws: Workspace,
    acc: Vec<f64>,
    segments: Vec<Vec<f64>>,
    /// The samples from the start of the next segment on (fewer than
    /// `nperseg` between calls).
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
        self.extend(std::slice::from_ref(&v))
    }

    /// Adds a block of samples. On a non-finite value, the samples before it
    /// are added and the error names its index in the stream (as pushing
    /// them one by one would).
    pub fn extend(&mut self, xs: &[f64]) -> Result<(), Error> {
        match xs.iter().position(|v| !v.is_finite()) {
            None => {
                self.extend_finite(xs);
                Ok(())
            }
            Some(i) => {
                self.extend_finite(&xs[..i]);
                Err(Error::NonFinite {
                    signal: "x",
                    index: self.count,
                    value: xs[i],
                })
            }
        }
    }

    /// One segment's periodogram, into the sum (or kept, for the median).
    fn segment(&mut self, seg: &[f64]) {
        let w = &self.welch;
        let ws = &mut self.ws;
        w.transform(seg, &mut ws.input, &mut ws.x, &mut ws.scratch);
        if w.average == Average::Median {
            self.segments
                .push(ws.x.iter().map(|c| c.norm_sqr()).collect());
        } else {
            accumulate_power(&mut self.acc, &ws.x);
        }
        self.nseg += 1;
    }

    /// [`WelchStream::extend`] of finite samples: the segments that start in
    /// the kept samples (gathered with at most `nperseg − 1` new ones), then
    /// those that lie in `xs`, read in place; the rest is kept.
    fn extend_finite(&mut self, xs: &[f64]) {
        let (n, step) = (self.welch.nperseg, self.welch.step());
        self.count += xs.len();
        let kept = self.buf.len();
        // Offset of the next segment start, counted from the first kept sample.
        let mut o = 0;
        if kept > 0 {
            // A segment starting at o < kept ends before kept + n − 1.
            self.buf.extend_from_slice(&xs[..xs.len().min(n - 1)]);
            let mut buf = std::mem::take(&mut self.buf);
            while o < kept && o + n <= buf.len() {
                self.segment(&buf[o..o + n]);
                o += step;
            }
            if o < kept {
                // No segment fits any more: all of xs is in buf.
                buf.drain(..o);
                self.buf = buf;
                return;
            }
            buf.clear();
            self.buf = buf;
        }
        let mut d = o - kept;
        while d + n <= xs.len() {
            self.segment(&xs[d..d + n]);
            d += step;
        }
        self.buf.extend_from_slice(&xs[d.min(xs.len())..]);
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.count
    }

    /// Full segments processed so far.
    pub fn segments(&self) -> usize {
        self.nseg
    }

    /// The PSD of everything pushed. Errors if fewer than `nperseg` samples
    /// came, or if the PSD overflowed ([`Error::Overflow`]).
    pub fn finish(self) -> Result<Spectrum, Error> {
        if self.nseg == 0 {
            return Err(Error::TooShort {
                needed: self.welch.nperseg,
                got: self.count,
            });
        }
        if self.welch.average == Average::Median {
            let s = self.welch.finish_median(&self.segments);
            crate::check_output("psd", &s.values)?;
            return Ok(s);
        }
        self.welch.finish_psd(self.acc, self.nseg)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::super::{Welch, WelchConfig, accumulate_power};
    use crate::{Average, Detrend, Error, Scaling, Spectrum, Window};

    /// The PSD by the direct loop over the segments of the whole slice (the
    /// body of `Welch::psd` before it became the stream), an independent
    /// reference for the block logic of `extend`.
    fn direct(w: &Welch, x: &[f64]) -> Result<Spectrum, Error> {
        let nseg = w.check(x, "x")?;
        let mut ws = w.workspace();
        let (n, step) = (w.nperseg, w.step());
        let segs = (0..nseg).map(|s| &x[s * step..s * step + n]);
        if w.average == Average::Median {
            let p: Vec<Vec<f64>> = segs
                .map(|seg| {
                    w.transform(seg, &mut ws.input, &mut ws.x, &mut ws.scratch);
                    ws.x.iter().map(|c| c.norm_sqr()).collect()
                })
                .collect();
            return Ok(w.finish_median(&p));
        }
        let mut acc = vec![0.0; w.n_freqs()];
        for seg in segs {
            w.transform(seg, &mut ws.input, &mut ws.x, &mut ws.scratch);
            accumulate_power(&mut acc, &ws.x);
        }
        w.finish_psd(acc, nseg)
    }

    fn signal(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..n)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5 + 1e-3 * i as f64
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Blocks of any sizes (from 1 sample to several segments, mixed)
        /// give the bits of the direct loop, for every window, detrend,
        /// scaling, averaging, overlap and zero padding; the stream never
        /// keeps a full segment between blocks.
        #[test]
        fn blocks_equal_the_direct_loop(
            n in 1usize..700,
            nperseg in 1usize..80,
            ov in 0.0f64..1.0,
            pad in 0usize..9,
            seed in 0u64..1000,
            sizes in proptest::collection::vec(0.0f64..3.5, 1..12),
            wi in 0usize..5,
            di in 0usize..3,
            spectrum: bool,
            median: bool,
        ) {
            let noverlap = ((nperseg as f64 * ov) as usize).min(nperseg - 1);
            let cfg = WelchConfig {
                nperseg,
                noverlap: Some(noverlap),
                nfft: Some(nperseg + pad),
                window: [Window::Hann, Window::Hamming, Window::Blackman, Window::Boxcar, Window::Tukey(0.3)][wi].clone(),
                detrend: [Detrend::None, Detrend::Constant, Detrend::Linear][di],
                scaling: if spectrum { Scaling::Spectrum } else { Scaling::Density },
                average: if median { Average::Median } else { Average::Mean },
            };
            let x = signal(n, seed);
            let w = Welch::new(3.0, &cfg).unwrap();
            let want = direct(&w, &x);
            // Block sizes as multiples of nperseg (0.0 .. 3.5 segments, at
            // least one sample), cycled until x is used up.
            let mut s = w.stream();
            let mut at = 0;
            for f in sizes.iter().cycle() {
                if at == x.len() {
                    break;
                }
                let len = ((f * nperseg as f64) as usize).max(1).min(x.len() - at);
                s.extend(&x[at..at + len]).unwrap();
                at += len;
                prop_assert!(s.buf.len() < nperseg);
                prop_assert_eq!(s.samples(), at);
                prop_assert_eq!(s.segments(), w.n_segments(at));
            }
            prop_assert_eq!(s.finish(), want.clone());
            prop_assert_eq!(w.psd(&x), want);
        }

        /// A non-finite sample in any block: the error names its index in
        /// the stream, as the slice's check does.
        #[test]
        fn a_non_finite_sample_is_named_by_its_index(
            n in 1usize..300,
            at in 0usize..300,
            block in 1usize..40,
            nperseg in 1usize..20,
        ) {
            let at = at % n;
            let mut x = signal(n, 5);
            x[at] = f64::NAN;
            let w = Welch::new(1.0, &WelchConfig { nperseg, ..Default::default() }).unwrap();
            let mut s = w.stream();
            let got = x.chunks(block).try_for_each(|c| s.extend(c));
            let want = direct(&w, &x).map(|_| ());
            let named = |r: &Result<(), Error>| matches!(r, Err(Error::NonFinite { index, .. }) if *index == at);
            prop_assert!(named(&got), "stream: {:?}", got);
            prop_assert!(named(&want), "slice: {:?}", want);
            prop_assert_eq!(s.samples(), at);
        }
    }
}
