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
    #[inline]
    fn crossing(&self, b: Site, q: usize, zq: f64, lo: usize, hi: usize) -> usize {
        if lo > hi {
            return lo;
        }
        let g = self.kernel.table();
        let beats = |p: usize| zq + g[p.abs_diff(q)] > b.z + g[p.abs_diff(b.k)];
        let end = hi + 1;
        let (mut a, mut c) = (lo, end);
        if let Some((r, inv_dx)) = self.circle {
            let guess = {
                let dk = (q - b.k) as f64;
                let dh = (zq - b.z) * inv_dx;
                let d2 = dk * dk + dh * dh;
                let x = if d2 >= 4.0 * r * r {
                    if dh > 0.0 { lo as f64 } else { end as f64 }
                } else {
                    let t = (r * r - 0.25 * d2).sqrt();
                    b.k as f64 + 0.5 * dk - t * dh / d2.sqrt()
                };
                if x.is_finite() {
                    x.ceil().clamp(lo as f64, end as f64) as usize
                } else {
                    lo + (end - lo) / 2
                }
            };
            // Bracket the answer in [a, c] by galloping from the guess.
            if guess < end && beats(guess) {
                c = guess;
                a = lo;
                let mut step = 1;
                while c > lo {
                    let m = c.saturating_sub(step).max(lo);
                    if beats(m) {
                        c = m;
                        step *= 2;
                    } else {
                        a = m + 1;
                        break;
                    }
                }
            } else {
                a = if guess < end { guess + 1 } else { end };
                c = end;
                let mut step = 1;
                while a < end {
                    let m = (a + step - 1).min(hi);
                    if beats(m) {
                        c = m;
                        break;
                    }
                    a = m + 1;
                    step *= 2;
                }
            }
        }
        while a < c {
            let m = a + (c - a) / 2;
            if beats(m) {
                c = m;
            } else {
                a = m + 1;
            }
        }
        a
    }
}
