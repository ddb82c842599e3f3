//! The block kernel behind [`Counter::push_slice`](crate::Counter::push_slice):
//! the same turning points as [`TurningPoints::push`](crate::TurningPoints::push)
//! sample by sample, found without a data-dependent branch.
//!
//! A block of samples is first checked and classed (a pass of its own), then
//! scanned for reversals: the candidate is written to the output at every
//! sample and the write position advances by one only where a reversal is
//! confirmed, so the scan never branches on the data (a random walk reverses
//! at every second sample: a branch there is mispredicted half the time).
//! With `H = 0` the scan needs no running extremum at all: a sample reverses
//! the signal when it moves against the last move, and the candidate is the
//! first sample of the plateau the last move reached. The four-point stack
//! then runs over the block's turning points.

use crate::{Classes, Point};

/// Samples per block: the scratch memory of a counter (two buffers of
/// this many values), independent of the signal's length.
pub(crate) const BLOCK: usize = 2048;

/// A counter's scratch buffers, reused from block to block.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    /// The block's values as counted (class midpoints).
    pub(crate) values: Vec<f64>,
    /// The block's turning points.
    pub(crate) tp: Vec<Point>,
    /// The class path's edges and kernel.
    pub(crate) class: crate::classed::ClassPath,
}

/// The gate's state while moving: the direction of the last move (`true`:
/// rising) and the candidate turning point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moving {
    pub(crate) rising: bool,
    pub(crate) cand: Point,
}

/// The number of leading samples of `x` that are finite (the position of
/// the first that is not, or `x.len()`).
pub(crate) fn finite_prefix(x: &[f64]) -> usize {
    // `a·0` is 0 for a finite `a`, NaN for NaN and ±inf: a branch-free test
    // per sample; the position is looked up only in a
    // block that fails.
    let ok = x.iter().fold(true, |ok, &a| ok & (a * 0.0 == 0.0));
    if ok {
        x.len()
    } else {
        x.iter().position(|a| !a.is_finite()).unwrap_or(x.len())
    }
}

/// The class midpoints of `x` into `out`, up to the first sample that is
/// not finite or outside the classes; returns how many were written.
/// The same values as `Classes::midpoint(Classes::class_of(x))`: for `t`
/// in `[0, count)`, `t as i64` is `floor(t)`.
pub(crate) fn classed_prefix(x: &[f64], c: &Classes, out: &mut Vec<f64>) -> usize {
    out.clear();
    let (off, w, n) = (c.offset(), c.width(), c.count() as f64);
    let mut ok = true;
    out.extend(x.iter().map(|&a| {
        let t = (a - off) / w;
        ok &= t >= 0.0 && t < n;
        off + ((t as i64) as f64 + 0.5) * w
    }));
    if ok {
        return x.len();
    }
    let bad = x
        .iter()
        .position(|&a| {
            let t = (a - off) / w;
            !(t >= 0.0 && t < n)
        })
        .unwrap_or(x.len());
    out.truncate(bad);
    bad
}

/// Turning points of `v` (values as counted; sample `j` has index
/// `first + j`) for `H = 0`, going on from `g`, into `tp`; returns their
/// number and leaves `g` the state after the last sample.
///
/// With `H = 0` the candidate's value is always the previous sample's
/// (a sample either moves on, reverses, or equals it), so a reversal is a
/// move against the last move, and the candidate's index is where the last
/// move arrived (the first sample of a plateau).
pub(crate) fn scan_h0(v: &[f64], first: u64, g: &mut Moving, tp: &mut Vec<Point>) -> usize {
    if tp.len() <= v.len() {
        tp.resize(BLOCK.max(v.len()) + 1, g.cand);
    }
    // One branch, on "the sample moved": predicted well both for a float
    // signal (it nearly always moves) and for a classed one (it mostly
    // stays). Whether a move reverses is not branched on: the candidate is
    // written at every move and kept where the move reverses.
    let mut rising = g.rising;
    let (mut prev, mut ci) = (g.cand.value, g.cand.index);
    let mut k = 0;
    for (at, &p) in (first..).zip(v) {
        if p != prev {
            let up = p > prev;
            if let Some(slot) = tp.get_mut(k) {
                *slot = Point {
                    value: prev,
                    index: ci,
                };
            }
            k += (up != rising) as usize;
            rising = up;
            ci = at;
            prev = p;
        }
    }
    g.rising = rising;
    g.cand = Point {
        value: prev,
        index: ci,
    };
    k
}

/// As [`scan_h0`] for a gate `h > 0`: the running extremum moves on where
/// the signal goes on, and a reversal is confirmed once the signal is back
/// by more than `h` (the same comparisons as `TurningPoints::step`).
pub(crate) fn scan_h(v: &[f64], first: u64, h: f64, g: &mut Moving, tp: &mut Vec<Point>) -> usize {
    if tp.len() <= v.len() {
        tp.resize(BLOCK.max(v.len()) + 1, g.cand);
    }
    let (mut rising, mut cv, mut ci) = (g.rising, g.cand.value, g.cand.index);
    let mut k = 0;
    for (at, &p) in (first..).zip(v) {
        // Rising: goes on if p > cv, reverses if cv - p > h; falling: the
        // mirror. `-(p - cv)` is `cv - p` exactly.
        let d = if rising { p - cv } else { -(p - cv) };
        let on = d > 0.0;
        let back = -d > h;
        if let Some(slot) = tp.get_mut(k) {
            *slot = Point {
                value: cv,
                index: ci,
            };
        }
        k += back as usize;
        let take = on | back;
        cv = if take { p } else { cv };
        ci = if take { at } else { ci };
        rising ^= back;
    }
    g.rising = rising;
    g.cand = Point {
        value: cv,
        index: ci,
    };
    k
}
