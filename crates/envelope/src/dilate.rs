//! The incremental upper envelope (Felzenszwalb–Huttenlocher) of translated
//! concave kernels with bounded support: streaming grey-scale dilation.

use std::sync::Arc;

use crate::kernel::{Kernel, Shape};

#[derive(Clone, Copy, Debug)]
struct Site {
    /// Sample index of the candidate.
    k: usize,
    /// Its height.
    z: f64,
    /// First output index where it is the (weakly) highest candidate.
    start: usize,
}

/// Streaming dilation `h[p] = max_{|p-k| <= W, 0 <= k < n} z[k] + g[|p-k|]`.
///
/// Sites are kept on a deque, each winning an interval of output indices,
/// ordered by index. A new site `q` is compared with the last site `k` on the
/// overlap of their supports by the first output index where `q`'s sum is
/// strictly larger than `k`'s (the comparison is monotone along the overlap
/// because the table is exactly concave and rounding is monotone). Every
/// value emitted is one of the sums brute force maximises, and the largest.
#[derive(Clone, Debug)]
pub(crate) struct Dilator {
    kernel: Arc<Kernel>,
    /// Circle radius and 1/dx in sample units, for the closed-form guess.
    circle: Option<(f64, f64)>,
    sites: Vec<Site>,
    mask: usize,
    head: usize,
    len: usize,
    pushed: usize,
    next_out: usize,
}

impl Dilator {
    pub(crate) fn new(kernel: Arc<Kernel>) -> Dilator {
        let w = kernel.half_width();
        let cap = (2 * w + 4).next_power_of_two();
        let circle = match kernel.shape() {
            Shape::Circle { radius } => Some((radius / kernel.dx(), 1.0 / kernel.dx())),
            Shape::SuperEllipse { .. } => None,
        };
        Dilator {
            kernel,
            circle,
            sites: vec![
                Site {
                    k: 0,
                    z: 0.0,
                    start: 0
                };
                cap
            ],
            mask: cap - 1,
            head: 0,
            len: 0,
            pushed: 0,
            next_out: 0,
        }
    }

    /// Samples of look-ahead: output `p` is known once `p + W` is pushed.
    pub(crate) fn latency(&self) -> usize {
        self.kernel.half_width()
    }

    /// Pushes sample `pushed` (finite); returns output `pushed - W` if any.
    #[inline]
    pub(crate) fn push(&mut self, z: f64) -> Option<f64> {
        let q = self.pushed;
        self.pushed += 1;
        self.insert(q, z);
        if q >= self.kernel.half_width() {
            Some(self.emit())
        } else {
            None
        }
    }

    /// After the last push: the next remaining output, or `None` when done.
    #[inline]
    pub(crate) fn flush_one(&mut self) -> Option<f64> {
        if self.next_out < self.pushed {
            Some(self.emit())
        } else {
            None
        }
    }

    #[inline]
    fn site(&self, i: usize) -> Site {
        self.sites[(self.head + i) & self.mask]
    }

    #[inline]
    fn emit(&mut self) -> f64 {
        let p = self.next_out;
        self.next_out += 1;
        while self.len > 1 && self.site(1).start <= p {
            self.head = (self.head + 1) & self.mask;
            self.len -= 1;
        }
        let s = self.site(0);
        s.z + self.kernel.table()[p.abs_diff(s.k)]
    }

    #[inline]
    fn insert(&mut self, q: usize, zq: f64) {
        let w = self.kernel.half_width();
        let mut start = self.next_out;
        while self.len > 0 {
            let back = self.site(self.len - 1);
            let lo = back.start.max(self.next_out);
            let hi = back.k + w;
            let t = self.crossing(back, q, zq, lo, hi);
            if t <= lo {
                self.len -= 1;
                continue;
            }
            start = t;
            break;
        }
        let slot = (self.head + self.len) & self.mask;
        self.sites[slot] = Site { k: q, z: zq, start };
        self.len += 1;
    }

    /// First `p` in `[lo, hi]` where site `q` is strictly above site `b`,
    /// `hi + 1` if none (or `lo` if the range is empty).
    ///
    /// The predicate "q's sum > b's sum" is monotone on the overlap, so any
    /// search finds the exact breakpoint; the closed form (circle) or an
    /// interpolation on the table differences (super-ellipse) only makes the
    /// first probe land next to it.
    #[inline]
    fn crossing(&self, b: Site, q: usize, zq: f64, lo: usize, hi: usize) -> usize {
        if lo > hi {
            return lo;
        }
        let g = self.kernel.table();
        // d(p) > 0 exactly when q's sum is above b's (the sign of a rounded
        // difference of two doubles is exact).
        let d = |p: usize| (zq + g[p.abs_diff(q)]) - (b.z + g[p.abs_diff(b.k)]);
        let d_lo = d(lo);
        if d_lo > 0.0 {
            return lo;
        }
        if lo == hi {
            return hi + 1;
        }
        if let Some((r, inv_dx)) = self.circle {
            let dk = (q - b.k) as f64;
            let dh = (zq - b.z) * inv_dx;
            let d2 = dk * dk + dh * dh;
            let x = b.k as f64 + 0.5 * dk - dh * (r * r / d2 - 0.25).max(0.0).sqrt();
            // First integer at or right of x, inside (lo, hi + 1].
            let guess = if x.is_finite() && x > lo as f64 {
                if x >= hi as f64 {
                    hi
                } else {
                    let t = x as usize;
                    if (t as f64) < x { t + 1 } else { t }
                }
            } else {
                lo + 1
            };
            return Self::gallop(&d, lo, hi, guess);
        }
        // Super-ellipse: the breakpoint is where the mean table slope over the
        // span q - k reaches -(zq - zk)/(q - k); look it up, then gallop.
        let dk = (q - b.k) as f64;
        let tau = -(zq - b.z) / dk;
        let t = self.kernel.slope_index(tau) as f64;
        let w = self.kernel.half_width() as f64;
        let x = q as f64 + (t - w) - 0.5 * dk + 0.5;
        let guess = if x.is_finite() && x > lo as f64 {
            if x >= hi as f64 { hi } else { x as usize }
        } else {
            lo + 1
        };
        Self::gallop(&d, lo, hi, guess)
    }

    /// Exact search of the breakpoint in `(lo, hi + 1]` (with `d(lo) <= 0`),
    /// starting at `guess` and galloping to bracket it.
    #[inline]
    fn gallop(d: &impl Fn(usize) -> f64, lo: usize, hi: usize, guess: usize) -> usize {
        let end = hi + 1;
        // Bracket: answer in [a, c], d(a - 1) <= 0, d(c) > 0 or c == end.
        let (mut a, mut c);
        if d(guess) > 0.0 {
            c = guess;
            a = lo + 1;
            let mut step = 1;
            while c > a {
                let m = c.saturating_sub(step).max(lo);
                if d(m) > 0.0 {
                    c = m;
                    step *= 2;
                } else {
                    a = m + 1;
                    break;
                }
            }
        } else {
            a = guess + 1;
            c = end;
            let mut step = 1;
            while a < end {
                let m = (a + step - 1).min(hi);
                if d(m) > 0.0 {
                    c = m;
                    break;
                }
                a = m + 1;
                step *= 2;
            }
        }
        while a < c {
            let m = a + (c - a) / 2;
            if d(m) > 0.0 {
                c = m;
            } else {
                a = m + 1;
            }
        }
        a
    }
}
