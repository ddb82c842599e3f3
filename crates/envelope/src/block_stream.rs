//! The streaming form on the batch kernel: [`BlockStream`].

use crate::stream::admit;
use crate::{Envelope, Error};

/// Default block of [`Envelope::block_stream`]: outputs filtered at once.
pub const STREAM_BLOCK: usize = 4096;

/// A stream that filters its input in blocks with the batch kernel of
/// [`Envelope::apply`]; see [`Envelope::block_stream`].
///
/// The heights are kept until a block of outputs has its halo
/// ([`Envelope::halo`]) of road ahead; the block is then filtered as
/// [`Envelope::apply_span`] filters a window (exact by the halo argument),
/// and the road more than a halo behind the next output is dropped. So the
/// outputs equal [`Envelope::apply`] on the whole input bit for bit, they
/// lag the input by at most [`BlockStream::latency`] samples (one block plus
/// the halo, less one), and the memory is O(block + halo) whatever the
/// input's length. Per sample it costs what the batch filter does, a fraction
/// of the incremental envelope of [`Stream`](crate::Stream) (which gives
/// each output as soon as its window is in).
///
/// ```
/// use envsim_envelope::{Envelope, Model, R0};
/// let env = Envelope::new(Model::Rwf { radius: R0 }, 0.001)?;
/// let z: Vec<f64> = (0..10_000).map(|i| ((i / 300) % 4) as f64 * 0.01).collect();
/// let mut s = env.block_stream(1000)?;
/// let mut out = Vec::new();
/// for chunk in z.chunks(777) {
///     s.push_chunk(chunk, &mut out)?;
///     assert!(s.pushed() - out.len() <= s.latency());
/// }
/// out.extend(s.finish());
/// let whole = env.apply(&z)?;
/// assert!(out.iter().map(|o| o.0).eq(whole.w.iter().copied()));
/// assert!(out.iter().map(|o| o.1).eq(whole.beta.iter().copied()));
/// # Ok::<(), envsim_envelope::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct BlockStream {
    env: Envelope,
    block: usize,
    halo: usize,
    /// Heights `base .. base + z.len()` of the stream.
    z: Vec<f64>,
    base: usize,
    /// Outputs `0 .. done` are out.
    done: usize,
    w: Vec<f64>,
    beta: Vec<f64>,
    finished: bool,
}

impl Envelope {
    /// A stream on the batch kernel, in blocks of `block` outputs
    /// ([`STREAM_BLOCK`] is a good default): the same numbers as
    /// [`Envelope::apply`], a lag of at most `block + halo - 1` samples, O(block
    /// + halo) memory. Error: `block = 0` ([`Error::InvalidParameter`]).
    pub fn block_stream(&self, block: usize) -> Result<BlockStream, Error> {
        if block == 0 {
            return Err(Error::InvalidParameter {
                name: "block",
                value: 0.0,
                reason: "a block needs at least one sample",
            });
        }
        let halo = self.halo();
        Ok(BlockStream {
            env: self.clone(),
            block,
            halo,
            z: Vec::with_capacity(block + 2 * halo),
            base: 0,
            done: 0,
            w: Vec::with_capacity(block),
            beta: Vec::with_capacity(block),
            finished: false,
        })
    }
}

impl BlockStream {
    /// The largest lag: after `n` pushes, the outputs of samples
    /// `0 .. n - k` are out with `k <= latency` (`block + halo - 1`).
    pub fn latency(&self) -> usize {
        self.block + self.halo - 1
    }

    /// Number of heights pushed so far.
    pub fn pushed(&self) -> usize {
        self.base + self.z.len()
    }

    /// Pushes a chunk of heights (any length), appending the outputs that
    /// become ready to `out`, a block at a time. On a non-finite height the
    /// samples before it are in (the outputs they complete appended) and the
    /// error ([`Error::NonFinite`]) names its stream-wide index; pushing after
    /// [`BlockStream::finish`] is an error ([`Error::InvalidParameter`]).
    pub fn push_chunk(&mut self, z: &[f64], out: &mut Vec<(f64, f64)>) -> Result<(), Error> {
        let mut rest = z;
        while !rest.is_empty() {
            // Heights until the next block has its halo ahead (at least 1).
            let need = self.done + self.block + self.halo - self.pushed();
            let (now, later) = rest.split_at(need.min(rest.len()));
            let bad = now.iter().position(|v| !v.is_finite());
            let good = &now[..bad.unwrap_or(now.len())];
            admit(self.finished, self.pushed(), now[0], "push after finish")?;
            self.z.extend_from_slice(good);
            if let Some(i) = bad {
                admit(false, self.pushed(), now[i], "")?;
            }
            rest = later;
            if self.pushed() == self.done + self.block + self.halo {
                self.emit(self.done + self.block, out);
            }
        }
        Ok(())
    }

    /// Outputs `done .. end` (their halo ahead is in, or the input ended).
    fn emit(&mut self, end: usize, out: &mut Vec<(f64, f64)>) {
        let lo = self.done.saturating_sub(self.halo).max(self.base);
        let hi = (end + self.halo).min(self.pushed());
        let n = end - self.done;
        self.w.resize(n, 0.0);
        self.beta.resize(n, 0.0);
        let window = &self.z[lo - self.base..hi - self.base];
        // As `Stream`, the values are given as computed (an overflow shows
        // as an infinity); `Envelope::apply` is where it is an error.
        let _finite = self
            .env
            .span_unchecked(window, self.done - lo, &mut self.w, &mut self.beta);
        out.extend(self.w.iter().copied().zip(self.beta.iter().copied()));
        self.done = end;
        let keep = self.done.saturating_sub(self.halo);
        if keep > self.base {
            self.z.drain(..keep - self.base);
            self.base = keep;
        }
    }

    /// Ends the input and returns the outputs not yet given. With a single
    /// sample pushed, its slope is 0 (as [`Stream::finish`](crate::Stream::finish));
    /// [`Envelope::apply`] rejects such input.
    pub fn finish(&mut self) -> Vec<(f64, f64)> {
        if self.finished {
            return Vec::new();
        }
        self.finished = true;
        let mut out = Vec::new();
        let n = self.pushed();
        if n == 1 {
            let mut s = self.env.stream();
            out.extend(s.push(self.z[0]).ok().flatten());
            out.extend(s.finish());
        } else if n > self.done {
            self.emit(n, &mut out);
        }
        out
    }
}
