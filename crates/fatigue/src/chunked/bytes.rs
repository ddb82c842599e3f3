//! The byte forms of the chunk stages' values: little-endian fields behind
//! a four-byte tag, read back with every length checked (a damaged or
//! foreign record is an [`Error::Record`], never a panic).

use super::{Carry, ChunkPoints, ChunkStack};
use crate::par_stack::{FreshStack, NONE};
use crate::turning::Gate;
use crate::{Cycle, Error, Point};

#[derive(Default)]
struct W(Vec<u8>);

impl W {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn point(&mut self, p: Point) {
        self.f64(p.value);
        self.u64(p.index);
    }
    fn points(&mut self, ps: &[Point]) {
        self.u64(ps.len() as u64);
        self.0.reserve(16 * ps.len());
        for &p in ps {
            self.point(p);
        }
    }
    fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        self.0.reserve(4 * v.len());
        for &x in v {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }
    fn gate(&mut self, g: Gate) {
        match g {
            Gate::Empty => self.u8(0),
            Gate::Undecided(p) => {
                self.u8(1);
                self.point(p);
            }
            Gate::Moving(up, p) => {
                self.u8(if up { 2 } else { 3 });
                self.point(p);
            }
        }
    }
    fn error(&mut self, e: &Option<Error>) {
        match e {
            Some(Error::NotFinite { index, value }) => {
                self.u8(1);
                self.u64(*index);
                self.f64(*value);
            }
            Some(Error::OutsideClasses {
                index,
                value,
                lower,
                upper,
            }) => {
                self.u8(2);
                self.u64(*index);
                self.f64(*value);
                self.f64(*lower);
                self.f64(*upper);
            }
            // Only sample errors are carried (the options were checked).
            _ => self.u8(0),
        }
    }
}

struct R<'a>(&'a [u8]);

fn bad(what: &'static str) -> Error {
    Error::Record { what }
}

impl R<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], Error> {
        if self.0.len() < n {
            return Err(bad("it ends too soon"));
        }
        let (a, b) = self.0.split_at(n);
        self.0 = b;
        Ok(a)
    }
    fn tag(&mut self, t: &[u8; 4]) -> Result<(), Error> {
        if self.take(4)? == t {
            Ok(())
        } else {
            Err(bad("not the record expected here"))
        }
    }
    fn u64(&mut self) -> Result<u64, Error> {
        let b = self.take(8)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }
    fn f64(&mut self) -> Result<f64, Error> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn u8(&mut self) -> Result<u8, Error> {
        Ok(self.take(1)?[0])
    }
    /// A length of items of `size` bytes that the rest can hold.
    fn len(&mut self, size: usize) -> Result<usize, Error> {
        let n = self.u64()?;
        if n > (self.0.len() / size) as u64 {
            return Err(bad("a length beyond its end"));
        }
        Ok(n as usize)
    }
    fn point(&mut self) -> Result<Point, Error> {
        Ok(Point {
            value: self.f64()?,
            index: self.u64()?,
        })
    }
    fn points(&mut self) -> Result<Vec<Point>, Error> {
        let n = self.len(16)?;
        (0..n).map(|_| self.point()).collect()
    }
    fn u32s(&mut self) -> Result<Vec<u32>, Error> {
        let n = self.len(4)?;
        let b = self.take(4 * n)?;
        Ok(b.chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect())
    }
    fn gate(&mut self) -> Result<Gate, Error> {
        Ok(match self.u8()? {
            0 => Gate::Empty,
            1 => Gate::Undecided(self.point()?),
            2 => Gate::Moving(true, self.point()?),
            3 => Gate::Moving(false, self.point()?),
            _ => return Err(bad("an unknown gate")),
        })
    }
    fn error(&mut self) -> Result<Option<Error>, Error> {
        Ok(match self.u8()? {
            0 => None,
            1 => Some(Error::NotFinite {
                index: self.u64()?,
                value: self.f64()?,
            }),
            2 => Some(Error::OutsideClasses {
                index: self.u64()?,
                value: self.f64()?,
                lower: self.f64()?,
                upper: self.f64()?,
            }),
            _ => return Err(bad("an unknown error")),
        })
    }
    fn end(&self) -> Result<(), Error> {
        if self.0.is_empty() {
            Ok(())
        } else {
            Err(bad("bytes after its end"))
        }
    }
}

impl ChunkPoints {
    /// The byte form.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = W::default();
        w.0.extend_from_slice(b"RFP1");
        w.u64(self.first);
        w.u64(self.len);
        w.points(&self.points);
        w.gate(self.end);
        w.error(&self.error);
        w.0
    }

    /// Back from [`to_bytes`](ChunkPoints::to_bytes).
    pub fn from_bytes(b: &[u8]) -> Result<ChunkPoints, Error> {
        let mut r = R(b);
        r.tag(b"RFP1")?;
        let v = ChunkPoints {
            first: r.u64()?,
            len: r.u64()?,
            points: r.points()?,
            end: r.gate()?,
            error: r.error()?,
        };
        r.end()?;
        Ok(v)
    }
}

impl Carry {
    /// The byte form.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = W::default();
        w.0.extend_from_slice(b"RFC1");
        w.gate(self.gate);
        w.error(&self.error);
        w.points(&self.head);
        match self.from {
            None => w.u8(0),
            Some(f) => {
                w.u8(1);
                w.u64(f);
            }
        }
        w.0
    }

    /// Back from [`to_bytes`](Carry::to_bytes).
    pub fn from_bytes(b: &[u8]) -> Result<Carry, Error> {
        let mut r = R(b);
        r.tag(b"RFC1")?;
        let v = Carry {
            gate: r.gate()?,
            error: r.error()?,
            head: r.points()?,
            from: match r.u8()? {
                0 => None,
                1 => Some(r.u64()?),
                _ => return Err(bad("an unknown option")),
            },
        };
        r.end()?;
        Ok(v)
    }
}

impl ChunkStack {
    /// The byte form.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = W::default();
        w.0.extend_from_slice(b"RFS1");
        w.points(&self.head);
        w.points(&self.points);
        w.u64(self.skip as u64);
        match &self.stack {
            None => w.u8(0),
            Some(f) => {
                w.u8(1);
                w.u64(f.cycles.len() as u64);
                for c in &f.cycles {
                    w.f64(c.from);
                    w.f64(c.to);
                    w.f64(c.count);
                    w.u64(c.start);
                    w.u64(c.end);
                }
                w.u32s(&f.closed);
                w.u32s(&f.len);
                w.u32s(&f.below);
                w.points(&f.end);
            }
        }
        w.0
    }

    /// Back from [`to_bytes`](ChunkStack::to_bytes), the stack's records
    /// checked against each other.
    pub fn from_bytes(b: &[u8]) -> Result<ChunkStack, Error> {
        let mut r = R(b);
        r.tag(b"RFS1")?;
        let head = r.points()?;
        let points = r.points()?;
        let skip = r.u64()?;
        if skip > points.len() as u64 {
            return Err(bad("it skips more points than it has"));
        }
        let skip = skip as usize;
        let stack = match r.u8()? {
            0 => None,
            1 => {
                let n = r.len(40)?;
                let cycles = (0..n)
                    .map(|_| {
                        Ok(Cycle {
                            from: r.f64()?,
                            to: r.f64()?,
                            count: r.f64()?,
                            start: r.u64()?,
                            end: r.u64()?,
                        })
                    })
                    .collect::<Result<Vec<_>, Error>>()?;
                let f = FreshStack {
                    cycles,
                    closed: r.u32s()?,
                    len: r.u32s()?,
                    below: r.u32s()?,
                    end: r.points()?,
                };
                check(&f, points.len() - skip)?;
                Some(f)
            }
            _ => return Err(bad("an unknown option")),
        };
        r.end()?;
        Ok(ChunkStack {
            head,
            points,
            skip,
            stack,
        })
    }
}

/// The records of a fresh stack over `n` points agree with each other.
fn check(f: &FreshStack, n: usize) -> Result<(), Error> {
    let ok = f.closed.len() == n + 1
        && f.len.len() == n
        && f.below.len() == n
        && f.closed.first() == Some(&0)
        && f.closed.last().map(|&c| c as usize) == Some(f.cycles.len())
        && f.closed.windows(2).all(|w| w[0] <= w[1])
        && (0..n).all(|t| {
            let before = if t == 0 { 0 } else { f.len[t - 1] };
            let l = f.len[t];
            l >= 1 && l <= before + 1 && (f.below[t] == NONE || (f.below[t] as usize) < t)
        })
        && f.end.len() == f.len.last().map_or(0, |&l| l as usize);
    if ok {
        Ok(())
    } else {
        Err(bad("its stack records disagree"))
    }
}
