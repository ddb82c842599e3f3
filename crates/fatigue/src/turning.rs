//! Turning points: reversals with a hysteresis gate, on classes or not.

use crate::kernel::{self, BLOCK, Moving, Scratch};
use crate::{Classes, Error, Options};
use crate::{classed, skip};

/// A turning point: its value (a class midpoint with classes) and the
/// 0-based index of its sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Point {
    /// The value as counted.
    pub value: f64,
    /// The sample's index.
    pub index: u64,
}

/// The streaming turning-point detector (state: the running extremum and
/// its direction; `O(1)` memory).
///
/// ```
/// use envsim_fatigue::{Options, TurningPoints};
/// let mut tp = TurningPoints::new(&Options { hysteresis: 0.5, ..Default::default() }).unwrap();
/// let mut out = Vec::new();
/// for x in [0.0, 1.0, 0.8, 2.0, 0.0] {
///     tp.push(x, &mut |p| out.push(p.value)).unwrap();
/// }
/// tp.finish(&mut |p| out.push(p.value));
/// assert_eq!(out, [0.0, 2.0, 0.0]); // the 0.2 dip is inside the gate
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TurningPoints {
    hysteresis: f64,
    classes: Option<Classes>,
    next: u64,
    state: Gate,
}

/// The gate's state: comparable, so that two detectors can be seen to agree.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) enum Gate {
    /// No sample yet.
    Empty,
    /// Every sample so far within `H` of the first (already emitted), `cand`.
    Undecided(Point),
    /// Rising (`true`) or falling towards the running extremum `cand`.
    Moving(bool, Point),
}

impl TurningPoints {
    /// A detector for `opts` (its hysteresis and classes), first index 0.
    pub fn new(opts: &Options) -> Result<TurningPoints, Error> {
        opts.validate()?;
        Ok(TurningPoints {
            hysteresis: opts.hysteresis,
            classes: opts.classes,
            next: 0,
            state: Gate::Empty,
        })
    }

    /// The same detector starting at sample index `first` (a chunk of a
    /// longer signal).
    pub(crate) fn starting_at(mut self, first: u64) -> TurningPoints {
        self.next = first;
        self
    }

    pub(crate) fn gate(&self) -> Gate {
        self.state
    }

    pub(crate) fn set_gate(&mut self, g: Gate) {
        self.state = g;
    }

    /// The value as counted (classed) of sample `x`, index `index`.
    #[inline]
    pub(crate) fn value(&self, x: f64, index: u64) -> Result<f64, Error> {
        if !x.is_finite() {
            return Err(Error::NotFinite { index, value: x });
        }
        match &self.classes {
            None => Ok(x),
            Some(c) => Ok(c.midpoint(c.class_of(x, index)?)),
        }
    }

    /// Reads the next sample; a confirmed turning point goes to `out`.
    #[inline]
    pub fn push(&mut self, x: f64, out: &mut impl FnMut(Point)) -> Result<(), Error> {
        let index = self.next;
        let value = self.value(x, index)?;
        self.next += 1;
        self.step(Point { value, index }, out);
        Ok(())
    }

    #[inline]
    pub(crate) fn step(&mut self, p: Point, out: &mut impl FnMut(Point)) {
        let h = self.hysteresis;
        match self.state {
            Gate::Empty => {
                out(p);
                self.state = Gate::Undecided(p);
            }
            Gate::Undecided(first) => {
                if p.value - first.value > h {
                    self.state = Gate::Moving(true, p);
                } else if first.value - p.value > h {
                    self.state = Gate::Moving(false, p);
                }
            }
            Gate::Moving(true, cand) => {
                if p.value > cand.value {
                    self.state = Gate::Moving(true, p);
                } else if cand.value - p.value > h {
                    out(cand);
                    self.state = Gate::Moving(false, p);
                }
            }
            Gate::Moving(false, cand) => {
                if p.value < cand.value {
                    self.state = Gate::Moving(false, p);
                } else if p.value - cand.value > h {
                    out(cand);
                    self.state = Gate::Moving(true, p);
                }
            }
        }
    }

    /// Reads the samples `xs`, as many [`push`](TurningPoints::push)es give
    /// the same turning points and the same state after, bit for bit (an
    /// error names the first bad sample; the samples before it are read).
    /// The turning points go to `out` a block at a time. On classes, only
    /// the samples that change the gate are read (the class path,
    /// [`crate::classed`]); on floats, blocks of samples are scanned without
    /// a data-dependent branch (the block kernel).
    pub(crate) fn push_slice(
        &mut self,
        xs: &[f64],
        scratch: &mut Scratch,
        out: &mut impl FnMut(&[Point]),
    ) -> Result<(), Error> {
        match self.classes {
            Some(c) if c.count() <= classed::MAX_CLASSES => self.push_classed(xs, &c, scratch, out),
            _ => self.push_blocks(xs, scratch, out),
        }
    }

    /// [`push_slice`](TurningPoints::push_slice) on classes: after each
    /// sample read, the run of samples that leave the gate as it is (one
    /// interval of values) is skipped by the vector scan.
    fn push_classed(
        &mut self,
        xs: &[f64],
        c: &Classes,
        scratch: &mut Scratch,
        out: &mut impl FnMut(&[Point]),
    ) -> Result<(), Error> {
        let Scratch { tp, class, .. } = scratch;
        let kernel = class.kernel();
        let (off, w, n, h) = (c.offset(), c.width(), c.count() as f64, self.hysteresis);
        // Nothing is skipped before a sample is read here.
        let (mut lo, mut hi) = (f64::NAN, f64::NAN);
        tp.clear();
        let mut i = 0;
        while i < xs.len() {
            i += skip::run_inside(kernel, &xs[i..], lo, hi);
            let Some(&a) = xs.get(i) else { break };
            // The class test and midpoint of `kernel::classed_prefix`.
            let t = (a - off) / w;
            if !(t >= 0.0 && t < n) {
                out(tp);
                tp.clear();
                self.next += i as u64;
                // The error of the sample, as `push` names it.
                return self.push(a, &mut |p| out(&[p]));
            }
            let j = t as i64 as usize;
            let p = Point {
                value: off + (j as f64 + 0.5) * w,
                index: self.next + i as u64,
            };
            self.step(p, &mut |q| tp.push(q));
            (lo, hi) = class.inside(c, self.state, h, j, p.index);
            i += 1;
            if tp.len() >= BLOCK {
                out(tp);
                tp.clear();
            }
        }
        self.next += xs.len() as u64;
        out(tp);
        tp.clear();
        Ok(())
    }

    /// [`push_slice`](TurningPoints::push_slice) by the block kernel: until
    /// the gate's first move sample by sample, then blocks of samples
    /// classed and scanned without a data-dependent branch. The reference
    /// of the class path (its tests).
    pub(crate) fn push_blocks(
        &mut self,
        xs: &[f64],
        scratch: &mut Scratch,
        out: &mut impl FnMut(&[Point]),
    ) -> Result<(), Error> {
        let mut rest = xs;
        while let Some((&v, tail)) = rest.split_first() {
            if matches!(self.state, Gate::Moving(..)) {
                break;
            }
            self.push(v, &mut |p| out(&[p]))?;
            rest = tail;
        }
        let h = self.hysteresis;
        for block in rest.chunks(BLOCK) {
            let Gate::Moving(rising, cand) = self.state else {
                unreachable!("the gate moves from its first move on")
            };
            let mut g = Moving { rising, cand };
            let first = self.next;
            let Scratch { values, tp, .. } = scratch;
            let (good, v): (usize, &[f64]) = match &self.classes {
                None => {
                    let n = kernel::finite_prefix(block);
                    (n, &block[..n])
                }
                Some(c) => {
                    let n = kernel::classed_prefix(block, c, values);
                    (n, &values[..n])
                }
            };
            let k = if h == 0.0 {
                kernel::scan_h0(v, first, &mut g, tp)
            } else {
                kernel::scan_h(v, first, h, &mut g, tp)
            };
            self.state = Gate::Moving(g.rising, g.cand);
            self.next += good as u64;
            out(&tp[..k]);
            if good < block.len() {
                // The error of the first bad sample, as `push` names it.
                return self.push(block[good], &mut |p| out(&[p]));
            }
        }
        Ok(())
    }

    /// Ends the signal: the last running extremum is the last turning point.
    pub fn finish(&mut self, out: &mut impl FnMut(Point)) {
        if let Gate::Moving(_, cand) = self.state {
            out(cand);
        }
        self.state = Gate::Empty;
    }

    /// Samples read so far (the next sample's index).
    pub fn samples(&self) -> u64 {
        self.next
    }
}

/// The turning points of `x` with `opts`' hysteresis and classes.
///
/// ```
/// let p = envsim_fatigue::turning_points(&[0.0, 1.0, 1.0, 3.0, 2.0], &Default::default()).unwrap();
/// assert_eq!(p.iter().map(|p| p.index).collect::<Vec<_>>(), [0, 3, 4]);
/// ```
pub fn turning_points(x: &[f64], opts: &Options) -> Result<Vec<Point>, Error> {
    let mut tp = TurningPoints::new(opts)?;
    let mut out = Vec::new();
    for &v in x {
        tp.push(v, &mut |p| out.push(p))?;
    }
    tp.finish(&mut |p| out.push(p));
    Ok(out)
}
