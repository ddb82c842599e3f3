//! Chunk-parallel counting that returns the single pass bit for bit.
//!
//! The turning points are found on every chunk at once, each chunk from a
//! fresh detector (the block kernel). A fresh detector and the true one
//! (carrying the state of everything before the chunk) agree from the first
//! sample after which their states are equal: from then on they read the
//! same samples from the same state, and the points still to come are those
//! from the common candidate on. So the true detector is replayed over the
//! head of each chunk only, until it meets the fresh one, and the fresh
//! chunk's later turning points are taken as they are. A chunk where they
//! never meet is replayed whole: the result is exact either way. The
//! four-point stack then runs over every chunk's true points at once (a
//! fresh stack each) and the chunks are merged exactly
//! ([`crate::par_stack`]); the ASTM stack runs over the points in order. The cycles, their order and the residue are
//! those of [`rainflow`](crate::rainflow).

use rayon::prelude::*;

use crate::chunked::{
    Carry, ChunkPoints, chunk_carry, chunk_points, chunk_stack_fused, merge_chunks,
};
use crate::par_stack::FreshStack;
use crate::{Cycle, Error, Options};

/// The cycles of `x` as [`rainflow`](crate::rainflow) gives them, counted in
/// chunks of `chunk` samples on rayon's threads (`chunk = 0`: about four
/// chunks per thread, at least 65 536 samples): the stages of
/// [`chunk_points`](crate::chunk_points) … [`merge_chunks`](crate::merge_chunks),
/// the two parallel ones on the chunks at once.
///
/// ```
/// use envsim_fatigue::{rainflow, rainflow_par, Options};
/// let x: Vec<f64> = (0..1000).map(|i| ((i * 7919) % 1013) as f64).collect();
/// let o = Options { hysteresis: 3.0, ..Default::default() };
/// assert_eq!(rainflow_par(&x, &o, 17).unwrap(), rainflow(&x, &o).unwrap());
/// ```
pub fn rainflow_par(x: &[f64], opts: &Options, chunk: usize) -> Result<Vec<Cycle>, Error> {
    opts.validate()?;
    let chunk = if chunk == 0 {
        (x.len() / (4 * rayon::current_num_threads()).max(1)).max(1 << 16)
    } else {
        chunk
    };
    // Stage 1 with stage 3's stack over all but the first fresh point: what
    // stage 3 needs when the detectors meet before the second (always
    // without hysteresis), so that the chunk's points are read once.
    let four = opts.method == crate::Method::FourPoint;
    let fresh: Vec<(ChunkPoints, Option<FreshStack>)> = x
        .par_chunks(chunk)
        .enumerate()
        .map(|(k, c)| {
            let f = chunk_points(c, (k * chunk) as u64, opts)?;
            let tail = four.then(|| FreshStack::new(f.points.get(1..).unwrap_or_default()));
            Ok((f, tail))
        })
        .collect::<Result<_, Error>>()?;
    let mut carries = Vec::with_capacity(fresh.len());
    let mut carry = Carry::start();
    for (c, (f, _)) in x.chunks(chunk).zip(&fresh) {
        carry = chunk_carry(c, f, &carry, opts)?;
        carries.push(carry.clone());
    }
    let stacks: Vec<_> = fresh
        .into_par_iter()
        .zip(&carries)
        .map(|((f, tail), c)| chunk_stack_fused(f, tail, c, opts))
        .collect();
    merge_chunks(opts, &stacks, &carry)
}
