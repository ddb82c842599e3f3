//! The four-point stack over chunks of turning points in parallel, merged
//! into the single pass exactly: the same cycles with the same indices, in
//! the same order, ties and all (docs/fatigue.md, "The parallel stack").
//!
//! Each chunk is pushed on a fresh (empty) stack `T`, recording after each
//! push `t` the stack's length `L_t`, the cycles closed so far, and the
//! push whose point lay below `t`'s (a persistent stack: the fresh stack
//! at any earlier time can be read back from its top). The merge keeps the
//! true stack as `X ++ T[j..]`: `X` explicit, `T[j..]` the fresh stack's
//! top. A push whose fresh closing loop never looked below position `j`
//! (`L_t ≥ j + 4`) closes the same cycles in the single pass and leaves
//! `X ++ T_t[j..]`: it costs the merge nothing. Only the other pushes are
//! replayed on the true stack, from the few fresh points between `j` and the
//! top.

use crate::{Cycle, Point, Residue};

/// One chunk of turning points counted on an empty stack.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FreshStack {
    /// The cycles, in the order they closed.
    pub(crate) cycles: Vec<Cycle>,
    /// `closed[t]`: cycles closed before push `t` (one more entry at the end).
    pub(crate) closed: Vec<u32>,
    /// `len[t]`: the stack's length after push `t`.
    pub(crate) len: Vec<u32>,
    /// `below[t]`: the push whose point lay just below push `t`'s point
    /// after push `t` (`NONE` at the bottom). A point's neighbour below never
    /// changes while it is on the stack, so following `below` from `t` reads
    /// the stack after push `t` downwards: a persistent stack.
    pub(crate) below: Vec<u32>,
    /// The stack after the last push.
    pub(crate) end: Vec<Point>,
}

/// No push below (the bottom of the stack).
pub(crate) const NONE: u32 = u32::MAX;

impl FreshStack {
    /// Counts `points` (a strictly alternating sequence, as the gate gives
    /// them) on an empty stack.
    pub(crate) fn new(points: &[Point]) -> FreshStack {
        let n = points.len();
        let mut f = FreshStack {
            cycles: Vec::with_capacity(n / 2 + 2),
            closed: Vec::with_capacity(n + 1),
            len: Vec::with_capacity(n),
            below: Vec::with_capacity(n),
            end: Vec::new(),
        };
        // The stack: each point with the push that put it there (the
        // four-point rule of `Residue::push_reversal`, the ids moved along).
        let mut s: Vec<(Point, u32)> = Vec::with_capacity(64);
        for (t, &p) in points.iter().enumerate() {
            f.closed.push(f.cycles.len() as u32);
            s.push((p, t as u32));
            while let [.., (a, _), (b, _), (c, _), d] = s[..] {
                let x = (c.value - b.value).abs();
                if x <= (b.value - a.value).abs() && x <= (d.0.value - c.value).abs() {
                    f.cycles.push(Cycle::between(b, c, 1.0));
                    let m = s.len();
                    s[m - 3] = d;
                    s.truncate(m - 2);
                } else {
                    break;
                }
            }
            let l = s.len();
            f.below.push(if l >= 2 { s[l - 2].1 } else { NONE });
            f.len.push(l as u32);
        }
        f.closed.push(f.cycles.len() as u32);
        f.end = s.into_iter().map(|(p, _)| p).collect();
        f
    }

    /// The pushes on the stack after push `t`, from the top down.
    fn down(&self, t: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(Some(t as u32), |&s| {
            let b = self.below[s as usize];
            (b != NONE).then_some(b)
        })
        .map(|s| s as usize)
    }
}

/// Pushes the chunk `points` (counted alone as `f`) onto the true stack
/// `truth`, the cycles going to `out` in the single pass's order.
pub(crate) fn merge(
    truth: &mut Vec<Point>,
    points: &[Point],
    f: &FreshStack,
    out: &mut Vec<Cycle>,
) {
    // The true stack is `truth ++ T[j..]`, `T` the fresh stack.
    let mut j = 0usize;
    let mut copied = 0usize;
    for t in 0..points.len() {
        if f.len[t] as usize >= j + 4 {
            continue;
        }
        // Push t looked below j: the closures above j are the single pass's
        // too, the rest is replayed on the true stack.
        let n = if t == 0 { 0 } else { f.len[t - 1] as usize } + 1;
        let (c0, c1) = (f.closed[t] as usize, f.closed[t + 1] as usize);
        let shared = (c1 - c0).min(n.saturating_sub(j + 4) / 2 + usize::from(n >= j + 4));
        out.extend_from_slice(&f.cycles[copied..c0 + shared]);
        copied = c1;
        let top = n - 2 * shared;
        // The fresh stack after push t - 1, positions j ..= top - 2 (at most
        // two), read from its top down.
        if top - 1 > j {
            let skip = f.len[t - 1] as usize - (top - 1);
            let mut under: Vec<Point> = f
                .down(t - 1)
                .skip(skip)
                .take(top - 1 - j)
                .map(|s| points[s])
                .collect();
            under.reverse();
            truth.extend_from_slice(&under);
        }
        let mut r = Residue::from_points(std::mem::take(truth));
        r.push_reversal(points[t], &mut |c| out.push(c));
        *truth = r.into_points();
        // Re-join: the longest common top of the true and the fresh stack.
        let common = truth
            .iter()
            .rev()
            .zip(f.down(t))
            .take_while(|(a, s)| **a == points[*s])
            .count();
        j = f.len[t] as usize - common;
        truth.truncate(truth.len() - common);
    }
    out.extend_from_slice(&f.cycles[copied..]);
    truth.extend_from_slice(&f.end[j.min(f.end.len())..]);
}

/// The four-point stack over `points` (strictly alternating) in chunks of
/// `chunk` on rayon's threads, merged (the merge's test harness): the cycles of pushing `points` one by
/// one onto `residue`, in order, and the residue after.
#[cfg(test)]
pub(crate) fn push_all(residue: Residue, points: &[Point], chunk: usize) -> (Vec<Cycle>, Residue) {
    use rayon::prelude::*;
    let fresh: Vec<FreshStack> = points
        .par_chunks(chunk.max(1))
        .map(FreshStack::new)
        .collect();
    let mut truth = residue.into_points();
    let mut out = Vec::with_capacity(points.len() / 2 + 8);
    for (part, f) in points.chunks(chunk.max(1)).zip(&fresh) {
        merge(&mut truth, part, f, &mut out);
    }
    (out, Residue::from_points(truth))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Strictly alternating points: the distinct neighbours of a sequence of
    /// small integers, reversal points only (ties between non-neighbours
    /// everywhere).
    fn alternating(v: &[i32]) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        for (i, &x) in v.iter().enumerate() {
            let p = Point {
                value: f64::from(x),
                index: i as u64,
            };
            match out[..] {
                [.., a, b] if (b.value - a.value) * (p.value - b.value) > 0.0 => {
                    *out.last_mut().unwrap() = p;
                }
                [.., b] if b.value == p.value => {}
                _ => out.push(p),
            }
        }
        out
    }

    fn serial(residue: &[Point], points: &[Point]) -> (Vec<Cycle>, Vec<Point>) {
        let mut r = Residue::from_points(residue.to_vec());
        let mut out = Vec::new();
        for &p in points {
            r.push(p, &mut |c| out.push(c));
        }
        (out, r.into_points())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(600))]

        /// Every chunk size, on any earlier residue: the single pass, bit
        /// for bit, in order.
        #[test]
        fn chunked_stack_is_the_single_pass(v in prop::collection::vec(0i32..5, 0..80), pre in 0usize..40) {
            let all = alternating(&v);
            let pre = pre.min(all.len());
            let (_, before) = serial(&[], &all[..pre]);
            let rest = &all[pre..];
            let (want, want_res) = serial(&before, rest);
            for chunk in 1..=rest.len().max(1) {
                let (got, res) = push_all(Residue::from_points(before.clone()), rest, chunk);
                prop_assert_eq!(&got, &want, "chunk {}", chunk);
                prop_assert_eq!(res.points(), &want_res[..], "chunk {}", chunk);
            }
        }

        /// Two chunks split at every point.
        #[test]
        fn every_split(v in prop::collection::vec(0i32..4, 0..70)) {
            let all = alternating(&v);
            let (want, want_res) = serial(&[], &all);
            for m in 0..=all.len() {
                let mut truth = Vec::new();
                let mut out = Vec::new();
                for part in [&all[..m], &all[m..]] {
                    merge(&mut truth, part, &FreshStack::new(part), &mut out);
                }
                prop_assert_eq!(&out, &want, "split {}", m);
                prop_assert_eq!(&truth, &want_res, "split {}", m);
            }
        }
    }
}
