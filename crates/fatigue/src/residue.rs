//! The four-point stack: what it closes, and the residue it keeps.

use crate::{Cycle, Point};

/// The four-point rainflow stack. Between pushes it holds the residue: the
/// turning points not (yet) closed, whose ranges first grow and then shrink.
/// A value that merges: see [`Residue::merge`].
///
/// ```
/// use envsim_fatigue::{Point, Residue};
/// let mut r = Residue::new();
/// let mut closed = Vec::new();
/// for (i, v) in [0.0, 4.0, 1.0, 3.0, 2.0, 5.0].into_iter().enumerate() {
///     r.push(Point { value: v, index: i as u64 }, &mut |c| closed.push((c.from, c.to)));
/// }
/// assert_eq!(closed, [(3.0, 2.0), (4.0, 1.0)]);
/// assert_eq!(r.points().iter().map(|p| p.value).collect::<Vec<_>>(), [0.0, 5.0]);
/// ```
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Residue {
    points: Vec<Point>,
}

impl Residue {
    /// An empty stack.
    pub fn new() -> Residue {
        Residue::default()
    }

    pub(crate) fn from_points(points: Vec<Point>) -> Residue {
        Residue { points }
    }

    pub(crate) fn into_points(self) -> Vec<Point> {
        self.points
    }

    /// The residue's turning points, oldest first.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// Pushes one point; every cycle it closes goes to `closed`. A point equal
    /// to the last is dropped (the earlier index stays); a point that goes on
    /// in the last point's direction replaces it (the last point was no
    /// reversal: this happens only where two sequences are joined).
    #[inline]
    pub fn push(&mut self, p: Point, closed: &mut impl FnMut(Cycle)) {
        let n = self.points.len();
        if n >= 1 {
            let last = self.points[n - 1];
            if last.value == p.value {
                return;
            }
            if n >= 2 {
                let prev = self.points[n - 2].value;
                let goes_on = if last.value > prev {
                    p.value > last.value
                } else {
                    p.value < last.value
                };
                if goes_on {
                    self.points[n - 1] = p;
                } else {
                    self.points.push(p);
                }
            } else {
                self.points.push(p);
            }
        } else {
            self.points.push(p);
        }
        self.close(closed);
    }

    /// Pushes a confirmed reversal (a point beyond the last in the other
    /// direction, as the gate gives them): no test for a plateau or a
    /// point that goes on, then the four-point rule.
    #[inline]
    pub(crate) fn push_reversal(&mut self, p: Point, closed: &mut impl FnMut(Cycle)) {
        debug_assert!(self.points.last().is_none_or(|l| l.value != p.value));
        self.points.push(p);
        self.close(closed);
    }

    #[inline]
    fn close(&mut self, closed: &mut impl FnMut(Cycle)) {
        let s = &mut self.points;
        while let [.., a, b, c, d] = s[..] {
            let x = (c.value - b.value).abs();
            if x <= (b.value - a.value).abs() && x <= (d.value - c.value).abs() {
                closed(Cycle::between(b, c, 1.0));
                let n = s.len();
                s[n - 3] = d;
                s.truncate(n - 2);
            } else {
                break;
            }
        }
    }

    /// Joins two residues: `self` (of a signal A) followed by `next` (of the
    /// signal B that follows A). The cycles this closes, with those of A and
    /// of B counted apart, are the cycles of A ++ B, and the returned residue
    /// is the residue of A ++ B (docs/fatigue.md, "Merging").
    pub fn merge(mut self, next: &Residue, closed: &mut impl FnMut(Cycle)) -> Residue {
        for &p in &next.points {
            self.push(p, closed);
        }
        self
    }

    /// The residue as half cycles: each range between successive points
    /// counts ½ (ASTM E1049-85, step 6).
    pub fn half_cycles(&self, out: &mut impl FnMut(Cycle)) {
        for w in self.points.windows(2) {
            out(Cycle::between(w[0], w[1], 0.5));
        }
    }

    /// The residue counted once more (DIN 45667, rfcnt "repeated"): the cycles
    /// that the four-point rule closes on the residue followed by itself, each
    /// counting 1.
    pub fn repeated_cycles(&self, out: &mut impl FnMut(Cycle)) {
        let mut twice = Residue {
            points: Vec::with_capacity(2 * self.points.len()),
        };
        for &p in self.points.iter().chain(&self.points) {
            twice.push(p, out);
        }
    }
}
