//! The streaming counter: turning points, then rainflow, `O(residue)` memory.

use crate::astm::AstmStack;
use crate::kernel::Scratch;
use crate::{Cycle, Error, Method, Options, Point, Residue, ResidueMethod, TurningPoints};

/// Rainflow counting of a stream of samples: [`TurningPoints`] into the
/// four-point [`Residue`] or the ASTM three-point stack. Closed cycles leave
/// as soon as they close; the memory held is the residue.
///
/// ```
/// use envsim_fatigue::{Counter, Options};
/// let mut c = Counter::new(&Options::default()).unwrap();
/// let mut cycles = Vec::new();
/// for x in [0.0, 2.0, 1.0, 3.0, 0.0] {
///     c.push(x, &mut |cy| cycles.push(cy)).unwrap();
/// }
/// c.finish(&mut |cy| cycles.push(cy));
/// assert_eq!(cycles[0].range(), 1.0); // 2 -> 1 closed by 3
/// assert_eq!(cycles.iter().map(|c| c.count).sum::<f64>(), 2.0); // + 2 halves of the residue
/// ```
#[derive(Debug, Clone)]
pub struct Counter {
    tp: TurningPoints,
    stack: Stack,
    residue: ResidueMethod,
    scratch: Scratch,
}

#[derive(Debug, Clone)]
enum Stack {
    Four(Residue),
    Astm(AstmStack),
}

impl Counter {
    /// A counter for `opts` (validated).
    pub fn new(opts: &Options) -> Result<Counter, Error> {
        Ok(Counter {
            tp: TurningPoints::new(opts)?,
            stack: match opts.method {
                Method::FourPoint => Stack::Four(Residue::new()),
                Method::Astm => Stack::Astm(AstmStack::default()),
            },
            residue: opts.residue,
            scratch: Scratch::default(),
        })
    }

    /// The same counter for a signal whose first sample has index `first`
    /// (a chunk of a longer signal: indices stay those of the whole).
    pub fn with_first_index(mut self, first: u64) -> Counter {
        self.tp = self.tp.starting_at(first);
        self
    }

    /// Reads one sample; the cycles it closes go to `out`.
    #[inline]
    pub fn push(&mut self, x: f64, out: &mut impl FnMut(Cycle)) -> Result<(), Error> {
        let Counter {
            tp, stack, residue, ..
        } = self;
        let keep_half = *residue != ResidueMethod::None;
        tp.push(x, &mut |p| push_point(stack, p, keep_half, out))
    }

    /// Reads the samples `xs`, as many [`push`](Counter::push)es give the
    /// same cycles, in the same order, and the same state after, bit for bit
    /// (an error names the first bad sample; the samples before it are
    /// counted). The fast path: blocks of samples are classed and scanned for
    /// turning points without a data-dependent branch, then pushed on the
    /// four-point stack (the ASTM method reads sample by sample).
    pub fn push_slice(&mut self, xs: &[f64], out: &mut impl FnMut(Cycle)) -> Result<(), Error> {
        if matches!(self.stack, Stack::Astm(_)) {
            for &v in xs {
                self.push(v, out)?;
            }
            return Ok(());
        }
        let Counter {
            tp, stack, scratch, ..
        } = self;
        let Stack::Four(r) = stack else {
            unreachable!("the ASTM method reads sample by sample")
        };
        tp.push_slice(xs, scratch, &mut |points| {
            for &p in points {
                r.push_reversal(p, out);
            }
        })
    }

    /// Ends the signal: the last turning point, then the residue's cycles
    /// (per the residue method) go to `out`. Returns the four-point residue
    /// (for the ASTM method: the points left at step 6).
    pub fn finish(mut self, out: &mut impl FnMut(Cycle)) -> Residue {
        let keep_half = self.residue != ResidueMethod::None;
        let stack = &mut self.stack;
        self.tp
            .finish(&mut |p| push_point(stack, p, keep_half, out));
        match self.stack {
            Stack::Four(r) => {
                match self.residue {
                    ResidueMethod::None => {}
                    ResidueMethod::Half => r.half_cycles(out),
                    ResidueMethod::Repeated => r.repeated_cycles(out),
                }
                r
            }
            Stack::Astm(a) => {
                if keep_half {
                    a.finish(out);
                }
                let mut r = Residue::new();
                for &p in a.points() {
                    r.push(p, &mut |_| {});
                }
                r
            }
        }
    }

    /// The counter's whole state (the next index, the turning-point gate and
    /// the stack): a few points, to carry a count from one process to
    /// another (`envsim.dask.rainflow` passes it from chunk to chunk).
    pub fn state(&self) -> CounterState {
        CounterState {
            next: self.tp.samples(),
            gate: self.tp.gate(),
            stack: self.residue_points().to_vec(),
        }
    }

    /// A counter for `opts` that goes on from `state` (taken from a counter
    /// with the same options): the cycles and residue are those of one pass.
    pub fn resume(opts: &Options, state: CounterState) -> Result<Counter, Error> {
        let mut c = Counter::new(opts)?.with_first_index(state.next);
        c.tp.set_gate(state.gate);
        c.stack = match opts.method {
            Method::FourPoint => Stack::Four(Residue::from_points(state.stack)),
            Method::Astm => Stack::Astm(AstmStack::from_points(state.stack)),
        };
        Ok(c)
    }

    /// Takes the four-point stack out (an empty one stays); the ASTM stack
    /// is left as it is and `None` returned.
    pub(crate) fn take_residue(&mut self) -> Option<Residue> {
        match &mut self.stack {
            Stack::Four(r) => Some(std::mem::take(r)),
            Stack::Astm(_) => None,
        }
    }

    /// Puts a four-point stack in (the chunk-parallel path's merged one).
    pub(crate) fn set_residue(&mut self, r: Residue) {
        self.stack = Stack::Four(r);
    }

    /// Pushes a turning point found elsewhere (the chunk-parallel path).
    pub(crate) fn push_point(&mut self, p: Point, out: &mut impl FnMut(Cycle)) {
        let keep_half = self.residue != ResidueMethod::None;
        push_point(&mut self.stack, p, keep_half, out);
    }

    /// The residue so far (four-point: the stack; ASTM: the points left).
    pub fn residue_points(&self) -> &[Point] {
        match &self.stack {
            Stack::Four(r) => r.points(),
            Stack::Astm(a) => a.points(),
        }
    }

    /// Samples read so far.
    pub fn samples(&self) -> u64 {
        self.tp.samples()
    }
}

#[inline]
fn push_point(stack: &mut Stack, p: Point, keep_half: bool, out: &mut impl FnMut(Cycle)) {
    match stack {
        Stack::Four(r) => r.push(p, out),
        Stack::Astm(a) => {
            // `out` is borrowed once: the half cycles of step 5 are filtered here.
            let mut sink = |c: Cycle| {
                if c.count == 1.0 || keep_half {
                    out(c)
                }
            };
            a.push_one(p, &mut sink);
        }
    }
}

/// A [`Counter`]'s state between two samples (see [`Counter::state`]);
/// serialisable.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CounterState {
    next: u64,
    gate: crate::turning::Gate,
    stack: Vec<Point>,
}

/// The cycles of `x`: closed cycles in the order they close, then the
/// residue's cycles (see the crate's conventions).
pub fn rainflow(x: &[f64], opts: &Options) -> Result<Vec<Cycle>, Error> {
    let mut c = Counter::new(opts)?;
    let mut out = Vec::with_capacity(x.len() / 4 + 8);
    c.push_slice(x, &mut |cy| out.push(cy))?;
    c.finish(&mut |cy| out.push(cy));
    Ok(out)
}
