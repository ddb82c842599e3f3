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
//! four-point stack then runs over chunks of the turning points at once and
//! the chunks are merged exactly ([`crate::par_stack`]); the ASTM stack runs
//! over the points in order. The cycles, their order and the residue are
//! those of [`rainflow`](crate::rainflow).

use rayon::prelude::*;

use crate::kernel::Scratch;
use crate::turning::Gate;
use crate::{Counter, Cycle, Error, Options, Point, TurningPoints};

/// One chunk seen by a fresh detector: its turning points, and the
/// detector's state at the end.
struct Fresh {
    points: Vec<Point>,
    end: Gate,
}

fn fresh(x: &[f64], first: u64, opts: &Options) -> Result<Fresh, Error> {
    let mut tp = TurningPoints::new(opts)?.starting_at(first);
    let mut points = Vec::with_capacity(x.len() / 2 + 2);
    tp.push_slice(x, &mut Scratch::default(), &mut |p| {
        points.extend_from_slice(p)
    })?;
    Ok(Fresh {
        points,
        end: tp.gate(),
    })
}

/// The first index of the turning points a detector in state `g` has yet
/// to give: its candidate's (every point it gave lies before it).
fn not_yet_given(g: Gate) -> u64 {
    match g {
        Gate::Empty => 0,
        Gate::Undecided(first) => first.index + 1,
        Gate::Moving(_, cand) => cand.index,
    }
}

/// The cycles of `x` as [`rainflow`](crate::rainflow) gives them, with the
/// turning points found in chunks of `chunk` samples on rayon's threads
/// (`chunk = 0`: about four chunks per thread, at least 65 536 samples).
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
    let parts: Vec<Result<Fresh, Error>> = x
        .par_chunks(chunk)
        .enumerate()
        .map(|(k, c)| fresh(c, (k * chunk) as u64, opts))
        .collect();
    let mut fresh_parts = Vec::with_capacity(parts.len());
    for p in parts {
        fresh_parts.push(p?);
    }
    let mut points: Vec<Point> = Vec::with_capacity(x.len() / 2 + 2);
    let mut gate = Gate::Empty;
    for (k, part) in fresh_parts.into_iter().enumerate() {
        let first = (k * chunk) as u64;
        if k == 0 {
            points.extend_from_slice(&part.points);
            gate = part.end;
            continue;
        }
        let mut truth = TurningPoints::new(opts)?.starting_at(first);
        truth.set_gate(gate);
        let mut probe = TurningPoints::new(opts)?.starting_at(first);
        let xs = &x[k * chunk..(k * chunk + chunk).min(x.len())];
        let mut met = None;
        for &v in xs {
            truth.push(v, &mut |p| points.push(p))?;
            probe.push(v, &mut |_| {})?;
            if truth.gate() == probe.gate() {
                met = Some(not_yet_given(truth.gate()));
                break;
            }
        }
        match met {
            Some(from) => {
                let k = part.points.partition_point(|p| p.index < from);
                points.extend_from_slice(&part.points[k..]);
                gate = part.end;
            }
            None => gate = truth.gate(),
        }
    }
    let mut counter = Counter::new(opts)?;
    let mut out = match counter.take_residue() {
        Some(r) => {
            // The four-point stack in chunks of `chunk` turning points.
            let (cycles, r) = crate::par_stack::push_all(r, &points, chunk);
            counter.set_residue(r);
            cycles
        }
        None => {
            let mut out = Vec::with_capacity(points.len() / 2 + 8);
            for p in points {
                counter.push_point(p, &mut |c| out.push(c));
            }
            out
        }
    };
    if let Gate::Moving(_, cand) = gate {
        counter.push_point(cand, &mut |c| out.push(c));
    }
    counter.finish(&mut |c| out.push(c));
    Ok(out)
}
