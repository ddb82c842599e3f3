//! Exact chunk-parallel filtering (rayon).
//!
//! Output sample `i` depends only on the road samples within
//! [`Envelope::halo`] of it (the kernel half width plus what the slope or the
//! cam shift reads), and the profile ends are the only places where the
//! formulas clamp. So a block of outputs can be computed from the block plus a
//! halo of that many samples on each side (cut short at the profile ends),
//! treated as a profile of its own: the sums maximised are the very same, the
//! result is bit-identical to [`Envelope::apply`], whatever the block size and
//! the number of threads.

use rayon::prelude::*;

use crate::filter::check_input;
use crate::{Envelope, Error, Filtered};

/// Default block of [`Envelope::apply_par`] (samples), raised to eight halos
/// when the window is wider.
pub const DEFAULT_BLOCK: usize = 1 << 16;

impl Envelope {
    /// Samples of road each side of an output sample that it depends on (the
    /// kernel half width plus the reach of the slope or cam shift); equal to
    /// [`Envelope::latency`]. A block filtered with this much road on both
    /// sides (or up to the profile end) is exact.
    ///
    /// ```
    /// use envsim_envelope::{Envelope, Model, R0};
    /// let env = Envelope::new(Model::Rwf { radius: R0 }, 0.001)?;
    /// assert_eq!(env.halo(), 314); // 313 taps + 1 for the central difference
    /// # Ok::<(), envsim_envelope::Error>(())
    /// ```
    pub fn halo(&self) -> usize {
        self.latency()
    }

    /// The block size [`Envelope::apply_par`] uses: [`DEFAULT_BLOCK`] or eight
    /// halos, whichever is larger.
    pub fn default_block(&self) -> usize {
        DEFAULT_BLOCK.max(8 * self.halo())
    }

    /// [`Envelope::apply`] on all threads of the current rayon pool, in
    /// blocks of [`Envelope::default_block`] samples; bit-identical to it.
    ///
    /// ```
    /// use envsim_envelope::{CamParams, Envelope, Model};
    /// let env = Envelope::new(Model::Dec(CamParams::tno(4000.0)), 0.001)?;
    /// let z: Vec<f64> = (0..200_000).map(|i| ((i / 700) % 3) as f64 * 0.01).collect();
    /// assert_eq!(env.apply_par(&z)?, env.apply(&z)?);
    /// # Ok::<(), envsim_envelope::Error>(())
    /// ```
    pub fn apply_par(&self, z: &[f64]) -> Result<Filtered, Error> {
        self.apply_par_blocks(z, self.default_block())
    }

    /// [`Envelope::apply_par`] with blocks of `block` output samples (any
    /// `block >= 1`; each block reads its halo on both sides, so blocks much
    /// smaller than the halo only waste work). Errors as [`Envelope::apply`],
    /// and [`Error::InvalidParameter`] for `block = 0`.
    pub fn apply_par_blocks(&self, z: &[f64], block: usize) -> Result<Filtered, Error> {
        let mut w = vec![0.0; z.len()];
        let mut beta = vec![0.0; z.len()];
        self.apply_par_into(z, block, &mut w, &mut beta)?;
        Ok(Filtered { w, beta })
    }

    /// [`Envelope::apply_par_blocks`] into caller buffers of `z`'s length.
    pub fn apply_par_into(
        &self,
        z: &[f64],
        block: usize,
        w: &mut [f64],
        beta: &mut [f64],
    ) -> Result<(), Error> {
        if block == 0 {
            return Err(Error::InvalidParameter {
                name: "block",
                value: 0.0,
                reason: "a block needs at least one sample",
            });
        }
        if z.len() < 2 {
            return check_input(z);
        }
        if let Some(index) = z.par_iter().position_first(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                index,
                value: z[index],
            });
        }
        check_lengths(z.len(), w.len(), beta.len())?;
        let halo = self.halo();
        let n = z.len();
        let ok = w
            .par_chunks_mut(block)
            .zip(beta.par_chunks_mut(block))
            .enumerate()
            .map(|(b, (wb, bb))| {
                let start = b * block;
                let lo = start.saturating_sub(halo);
                let hi = (start + wb.len() + halo).min(n);
                self.span_unchecked(&z[lo..hi], start - lo, wb, bb)
            })
            .reduce(|| true, |a, b| a & b);
        if !ok {
            crate::error::check_output("w", w)?;
            crate::error::check_output("beta", beta)?;
        }
        Ok(())
    }

    /// Filters part of a longer profile: `z` is a window of it, treated as a
    /// profile of its own (its ends are profile ends), and the outputs of
    /// window samples `lo .. lo + w.len()` go to `w` and `beta`. They equal
    /// those of [`Envelope::apply`] on the whole profile exactly when the
    /// window reaches [`Envelope::halo`] samples beyond that range on each
    /// side, or to the profile end on that side. This is the building block of
    /// block-parallel, streaming and distributed filtering.
    ///
    /// Errors: `z` shorter than 2 samples or not finite (indices within `z`),
    /// `w` and `beta` of different lengths or reaching past the end of `z`.
    ///
    /// ```
    /// use envsim_envelope::{Envelope, Model};
    /// let env = Envelope::new(Model::Rwf { radius: 0.05 }, 0.01)?;
    /// let z: Vec<f64> = (0..100).map(|i| ((i * 37) % 11) as f64 * 1e-3).collect();
    /// let whole = env.apply(&z)?;
    /// // Outputs 40..60 from samples 40 - halo .. 60 + halo.
    /// let h = env.halo();
    /// let (mut w, mut beta) = (vec![0.0; 20], vec![0.0; 20]);
    /// env.apply_span(&z[40 - h..60 + h], h, &mut w, &mut beta)?;
    /// assert_eq!(w, whole.w[40..60]);
    /// assert_eq!(beta, whole.beta[40..60]);
    /// # Ok::<(), envsim_envelope::Error>(())
    /// ```
    pub fn apply_span(
        &self,
        z: &[f64],
        lo: usize,
        w: &mut [f64],
        beta: &mut [f64],
    ) -> Result<(), Error> {
        check_input(z)?;
        if beta.len() != w.len() {
            return Err(Error::LengthMismatch {
                what: "beta",
                expected: w.len(),
                got: beta.len(),
            });
        }
        if lo + w.len() > z.len() {
            return Err(Error::LengthMismatch {
                what: "w",
                expected: z.len().saturating_sub(lo),
                got: w.len(),
            });
        }
        if !self.span_unchecked(z, lo, w, beta) {
            crate::error::check_output("w", w)?;
            crate::error::check_output("beta", beta)?;
        }
        Ok(())
    }

    /// [`Envelope::apply_span`] on checked input; whether all of `w` and
    /// `beta` is finite.
    pub(crate) fn span_unchecked(
        &self,
        z: &[f64],
        lo: usize,
        w: &mut [f64],
        beta: &mut [f64],
    ) -> bool {
        if self.kernel.is_none() {
            // SCP: `w` and `beta` straight from `z`, in one pass.
            return self.post.apply(z, lo, w, beta);
        }
        let mut h = vec![0.0; z.len()];
        self.dilate_into(z, &mut h);
        // (for `Post::Central`, `w` is copied from `h` in the same pass)
        self.post.apply(&h, lo, w, beta)
    }
}

fn check_lengths(n: usize, w: usize, beta: usize) -> Result<(), Error> {
    for (what, got) in [("w", w), ("beta", beta)] {
        if got != n {
            return Err(Error::LengthMismatch {
                what,
                expected: n,
                got,
            });
        }
    }
    Ok(())
}
