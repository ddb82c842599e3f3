//! Welch across segments in parallel (rayon), bit-identical to the serial
//! estimate.
//!
//! The segment periodograms `|X_s|²` are independent: they are computed in
//! batches on the threads of the current rayon pool, one workspace per task,
//! and then added into the running sum one segment after the other, in the
//! order [`Welch::psd`] adds them, so every floating-point sum is the same.
//! Memory is one batch of periodograms (a few per thread), whatever the
//! length of the signal.

use rayon::prelude::*;

use crate::welch::accumulate_power;
use crate::{Error, Spectrum, Welch};

/// Segment periodograms computed per thread and batch.
const PER_THREAD: usize = 8;

impl Welch {
    /// [`Welch::psd`] on all threads of the current rayon pool, bit-identical
    /// to it; memory `O(threads · nfft)` on top of the input.
    ///
    /// Errors: as [`Welch::psd`].
    ///
    /// ```
    /// use envsim_spectral::{Welch, WelchConfig};
    /// let x: Vec<f64> = (0..50_000).map(|i| ((i * 7919) % 1013) as f64 * 1e-3).collect();
    /// let w = Welch::new(100.0, &WelchConfig { nperseg: 512, ..Default::default() }).unwrap();
    /// assert_eq!(w.psd_par(&x).unwrap(), w.psd(&x).unwrap());
    /// ```
    pub fn psd_par(&self, x: &[f64]) -> Result<Spectrum, Error> {
        self.psd_par_batch(x, PER_THREAD * rayon::current_num_threads())
    }

    /// [`Welch::psd_par`] with `batch` segments in flight at a time (`>= 1`;
    /// memory `batch · (nfft/2 + 1)` values).
    ///
    /// Errors: as [`Welch::psd`], and [`Error::InvalidParameter`] for `batch = 0`.
    pub fn psd_par_batch(&self, x: &[f64], batch: usize) -> Result<Spectrum, Error> {
        if batch == 0 {
            return Err(Error::InvalidParameter {
                name: "batch",
                value: 0.0,
                reason: "a batch needs at least one segment",
            });
        }
        let nseg = self.check(x, "x")?;
        let nf = self.n_freqs();
        let (step, nperseg) = (self.step(), self.nperseg());
        let mut acc = vec![0.0; nf];
        let mut pgrams = vec![0.0; batch.min(nseg) * nf];
        let mut first = 0;
        while first < nseg {
            let count = batch.min(nseg - first);
            pgrams[..count * nf]
                .par_chunks_mut(nf)
                .enumerate()
                .for_each_init(
                    || self.workspace(),
                    |ws, (j, p)| {
                        let s = (first + j) * step;
                        self.transform(
                            &x[s..s + nperseg],
                            &mut ws.input,
                            &mut ws.x,
                            &mut ws.scratch,
                        );
                        p.fill(0.0);
                        accumulate_power(p, &ws.x);
                    },
                );
            for p in pgrams[..count * nf].chunks(nf) {
                for (a, v) in acc.iter_mut().zip(p) {
                    *a += v;
                }
            }
            first += count;
        }
        self.finish_psd(acc, nseg)
    }
}
