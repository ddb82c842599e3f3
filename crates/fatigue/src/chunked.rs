//! Counting a signal cut in chunks that live in different places (the
//! blocks of a Dask array on a cluster's workers), exactly: the cycles of
//! [`rainflow`](crate::rainflow) on the whole, bit for bit, in order.
//!
//! Four stages, each a function of small inputs:
//!
//! 1. [`chunk_points`], per chunk and in parallel: the chunk's turning points
//!    by a fresh detector (indices of the whole signal) and its state at the
//!    end; a bad sample is kept as the chunk's error.
//! 2. [`chunk_carry`], per chunk in order (the one serial chain, cheap): the
//!    true detector (the state the chunks before left, a few numbers) is
//!    replayed over the chunk's head until it meets the fresh one (their
//!    states equal: from then on they read the same samples from the same
//!    state); the head's true points, where the fresh points take over, and
//!    the state at the chunk's end go on to the next chunk.
//! 3. [`chunk_stack`], per chunk and in parallel: the chunk's true points
//!    (the head's, then the fresh ones) counted on an empty four-point stack,
//!    with the records the exact merge reads ([`crate::par_stack`]).
//! 4. [`merge_chunks`], once: the stacks merged in order onto the true stack
//!    (only the pushes whose fresh closing looked below the merged part are
//!    replayed), the last candidate, then the residue's cycles.
//!
//! Every stage's value has a compact byte form (`to_bytes`/`from_bytes`) to
//! travel between processes. [`rainflow_par`](crate::rainflow_par) runs
//! stages 1 and 2 on rayon's threads.

use crate::par_stack::FreshStack;
use crate::turning::Gate;
use crate::{Counter, Cycle, Error, Options, Point, Residue, TurningPoints};

mod bytes;

/// Stage 1: a chunk's turning points as a fresh detector finds them.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkPoints {
    pub(crate) first: u64,
    pub(crate) len: u64,
    pub(crate) points: Vec<Point>,
    pub(crate) end: Gate,
    pub(crate) error: Option<Error>,
}

/// Stage 2: what the true detector carries out of a chunk, and the chunk's
/// head as it saw it.
#[derive(Debug, Clone, PartialEq)]
pub struct Carry {
    /// The true state after the chunk.
    pub(crate) gate: Gate,
    /// The first bad sample so far (the count stops there).
    pub(crate) error: Option<Error>,
    /// The turning points of the chunk's head by the true detector.
    pub(crate) head: Vec<Point>,
    /// The fresh points from this index on are the true ones (`None`: the
    /// detectors never met, the head is the whole chunk).
    pub(crate) from: Option<u64>,
}

/// Stage 3: a chunk's true turning points: a few pushed one by one, the
/// rest on an empty four-point stack.
#[derive(Debug, Clone)]
pub struct ChunkStack {
    /// Pushed one by one before the stack is merged.
    pub(crate) head: Vec<Point>,
    /// `points[skip..]` are counted on the fresh stack.
    pub(crate) points: Vec<Point>,
    pub(crate) skip: usize,
    /// The fresh stack's records over `points[skip..]` (four-point method
    /// only).
    pub(crate) stack: Option<FreshStack>,
}

/// The first index a detector in state `g` has yet to give a point at: its
/// candidate's (every point it gave lies before it).
fn not_yet_given(g: Gate) -> u64 {
    match g {
        Gate::Empty => 0,
        Gate::Undecided(first) => first.index + 1,
        Gate::Moving(_, cand) => cand.index,
    }
}

/// Stage 1 on the chunk `x` whose first sample is sample `first` of the
/// whole (an error only for bad options; a bad sample is kept in the value).
pub fn chunk_points(x: &[f64], first: u64, opts: &Options) -> Result<ChunkPoints, Error> {
    let mut tp = TurningPoints::new(opts)?.starting_at(first);
    let mut points = Vec::with_capacity(x.len() / 2 + 2);
    let r = tp.push_slice(x, &mut Default::default(), &mut |p| {
        points.extend_from_slice(p)
    });
    Ok(ChunkPoints {
        first,
        len: x.len() as u64,
        points,
        end: tp.gate(),
        error: r.err(),
    })
}

impl Carry {
    /// Before the first chunk.
    pub fn start() -> Carry {
        Carry {
            gate: Gate::Empty,
            error: None,
            head: Vec::new(),
            from: None,
        }
    }
}

/// Stage 2: the chunk `x` (stage 1 gave `fresh` on it) after the chunks that
/// left `prev`.
pub fn chunk_carry(
    x: &[f64],
    fresh: &ChunkPoints,
    prev: &Carry,
    opts: &Options,
) -> Result<Carry, Error> {
    if fresh.len != x.len() as u64 {
        return Err(Error::Record {
            what: "the chunk's points are of another chunk",
        });
    }
    let mut out = Carry {
        gate: prev.gate,
        error: prev.error.clone(),
        head: Vec::new(),
        from: None,
    };
    if out.error.is_some() {
        return Ok(out);
    }
    let mut truth = TurningPoints::new(opts)?.starting_at(fresh.first);
    truth.set_gate(prev.gate);
    let mut probe = TurningPoints::new(opts)?.starting_at(fresh.first);
    for &v in x {
        if let Err(e) = truth.push(v, &mut |p| out.head.push(p)) {
            out.error = Some(e);
            return Ok(out);
        }
        // The probe is the fresh detector: it reads what the truth read.
        let _ = probe.push(v, &mut |_| {});
        if truth.gate() == probe.gate() {
            out.from = Some(not_yet_given(truth.gate()));
            out.gate = fresh.end;
            out.error = fresh.error.clone();
            return Ok(out);
        }
    }
    out.gate = truth.gate();
    Ok(out)
}

impl ChunkPoints {
    /// The chunk's true turning points: the head's, then the fresh ones
    /// from where the detectors met (in place: the head usually replaces as
    /// many fresh points as it has).
    fn into_true_points(self, carry: &Carry) -> Vec<Point> {
        match carry.from {
            Some(from) => {
                let mut points = self.points;
                let k = points.partition_point(|p| p.index < from);
                points.splice(..k, carry.head.iter().copied());
                points
            }
            None => carry.head.clone(),
        }
    }
}

/// Stage 3: the chunk's true points (stage 1 `fresh`, stage 2 `carry` of the
/// same chunk) on an empty stack.
pub fn chunk_stack(fresh: ChunkPoints, carry: &Carry, opts: &Options) -> ChunkStack {
    let points = if carry.error.is_some() {
        Vec::new()
    } else {
        fresh.into_true_points(carry)
    };
    let stack = (opts.method == crate::Method::FourPoint).then(|| FreshStack::new(&points));
    ChunkStack {
        head: Vec::new(),
        points,
        skip: 0,
        stack,
    }
}

/// Stage 3 when stage 1 already counted `fresh.points[1..]` on an empty
/// stack (`tail`, the chunk-parallel path): if the detectors met before the
/// second fresh point (a gate without hysteresis always does), the head's
/// true points are pushed one by one and `tail` is the stack of the rest;
/// otherwise stage 3 as [`chunk_stack`].
pub(crate) fn chunk_stack_fused(
    fresh: ChunkPoints,
    tail: Option<FreshStack>,
    carry: &Carry,
    opts: &Options,
) -> ChunkStack {
    let k = carry
        .from
        .map(|from| fresh.points.partition_point(|p| p.index < from));
    match tail {
        Some(stack) if carry.error.is_none() && k == Some(1) => ChunkStack {
            head: carry.head.clone(),
            points: fresh.points,
            skip: 1,
            stack: Some(stack),
        },
        _ => chunk_stack(fresh, carry, opts),
    }
}

/// Stage 4: the cycles of the whole from the chunks' stacks in order and the
/// last chunk's carry (its error, if a sample was bad).
pub fn merge_chunks(
    opts: &Options,
    stacks: &[ChunkStack],
    last: &Carry,
) -> Result<Vec<Cycle>, Error> {
    if let Some(e) = &last.error {
        return Err(e.clone());
    }
    let mut counter = Counter::new(opts)?;
    let closed: usize = stacks
        .iter()
        .map(|s| {
            s.stack
                .as_ref()
                .map_or(s.points.len() / 2, |f| f.cycles.len())
        })
        .sum();
    // The residue's cycles on top (a random walk's residue: tens of points).
    let mut out = Vec::with_capacity(closed + 1024);
    match counter.take_residue() {
        Some(r) => {
            let mut truth = r;
            for s in stacks {
                let Some(f) = &s.stack else {
                    return Err(Error::Record {
                        what: "a four-point count needs the chunks' stacks",
                    });
                };
                for &p in &s.head {
                    truth.push_reversal(p, &mut |c| out.push(c));
                }
                let mut t = truth.into_points();
                crate::par_stack::merge(&mut t, &s.points[s.skip..], f, &mut out);
                truth = Residue::from_points(t);
            }
            counter.set_residue(truth);
        }
        None => {
            for s in stacks {
                for p in s.head.iter().chain(&s.points[s.skip..]) {
                    counter.push_point(*p, &mut |c| out.push(c));
                }
            }
        }
    }
    finish(counter, last.gate, &mut out);
    Ok(out)
}

/// The last candidate, then the residue's cycles.
pub(crate) fn finish(mut counter: Counter, gate: Gate, out: &mut Vec<Cycle>) {
    if let Gate::Moving(_, cand) = gate {
        counter.push_point(cand, &mut |c| out.push(c));
    }
    counter.finish(&mut |c| out.push(c));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Classes, Method, ResidueMethod, rainflow};
    use proptest::prelude::*;

    /// The four stages over `x` cut at `cuts`, every value through its
    /// bytes.
    fn staged(x: &[f64], cuts: &[usize], o: &Options) -> Result<Vec<Cycle>, Error> {
        let mut bounds = vec![0];
        bounds.extend(cuts.iter().map(|&c| c.min(x.len())));
        bounds.push(x.len());
        bounds.sort_unstable();
        let mut carry = Carry::start();
        let mut stacks = Vec::new();
        for w in bounds.windows(2) {
            let part = &x[w[0]..w[1]];
            let fresh = chunk_points(part, w[0] as u64, o)?;
            let fresh = ChunkPoints::from_bytes(&fresh.to_bytes()).unwrap();
            carry = chunk_carry(part, &fresh, &carry, o)?;
            carry = Carry::from_bytes(&carry.to_bytes()).unwrap();
            let s = chunk_stack(fresh, &carry, o);
            stacks.push(ChunkStack::from_bytes(&s.to_bytes()).unwrap());
        }
        merge_chunks(o, &stacks, &carry)
    }

    fn signal() -> impl Strategy<Value = Vec<f64>> {
        let v = prop_oneof![
            20 => (-6i32..6).prop_map(f64::from),
            4 => -6.0f64..6.0,
            1 => Just(f64::NAN),
            1 => Just(9.0),
        ];
        prop::collection::vec(v, 0..90)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        /// Any cut, chunks of one sample included: the single pass bit for
        /// bit (ties, plateaus, the gate, classes, both methods, every
        /// residue), and its error at the same sample.
        #[test]
        fn stages_are_the_single_pass(
            x in signal(),
            cuts in prop::collection::vec(0usize..90, 0..8),
            ones in any::<bool>(),
            h in prop_oneof![Just(0.0), 0.0f64..3.0],
            classed in any::<bool>(),
            m in 0usize..4,
        ) {
            let (residue, method) = [
                (ResidueMethod::Half, Method::FourPoint),
                (ResidueMethod::Repeated, Method::FourPoint),
                (ResidueMethod::None, Method::FourPoint),
                (ResidueMethod::Half, Method::Astm),
            ][m];
            let o = Options {
                hysteresis: h,
                classes: classed.then(|| Classes::new(12, 1.0, -6.0).unwrap()),
                residue,
                method,
            };
            let cuts: Vec<usize> = if ones { (0..x.len()).collect() } else { cuts };
            let want = rainflow(&x, &o);
            let got = staged(&x, &cuts, &o);
            prop_assert_eq!(format!("{got:?}"), format!("{want:?}"));
        }
    }

    #[test]
    fn damaged_bytes_are_refused() {
        let o = Options::default();
        let f = chunk_points(&[0.0, 2.0, 1.0, 3.0], 0, &o).unwrap();
        let b = f.to_bytes();
        assert_eq!(ChunkPoints::from_bytes(&b).unwrap(), f);
        for n in 0..b.len() {
            assert!(ChunkPoints::from_bytes(&b[..n]).is_err(), "{n}");
        }
        let c = chunk_carry(&[0.0, 2.0, 1.0, 3.0], &f, &Carry::start(), &o).unwrap();
        let s = chunk_stack(f, &c, &o).to_bytes();
        for n in 0..s.len() {
            assert!(ChunkStack::from_bytes(&s[..n]).is_err(), "{n}");
        }
        assert!(Carry::from_bytes(b"not a carry").is_err());
    }
}
