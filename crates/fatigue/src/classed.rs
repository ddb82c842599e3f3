//! The class fast path: on classes, only the samples that change the gate
//! are looked at; the runs between them are skipped in vectors.
//!
//! A sample whose class midpoint `v` leaves the gate as it is (rising
//! towards `c`: `!(v > c) && !(c - v > H)`; falling: the mirror; undecided
//! at `f`: `!(v - f > H) && !(f - v > H)`) neither moves the gate nor gives a
//! turning point: [`TurningPoints::step`](crate::TurningPoints) on it is a
//! no-op. These comparisons are monotone in `v` and the midpoints in the
//! class, so the classes of no-op samples are one interval `ja ..= jb`, and
//! the samples of those classes one interval `[edge(ja), edge(jb + 1))`,
//! where `edge(j)` is the least finite `x` whose `(x - offset) / width`
//! reaches `j` (found once, exactly, by bisection on the ordered floats: the
//! class of `x` is computed by the same two roundings, monotone in `x`).
//! So after each sample that is read the path computes that interval, skips
//! the run of samples inside it (the vector scan of [`crate::skip`]), and
//! steps the gate on the next sample: the turning points, their indices and
//! the state after are those of stepping every sample, bit for bit. A NaN,
//! an infinity or a value outside the classes is never inside an interval:
//! it is read, and named, as sample by sample.
//!
//! With `H = 0` and 100 classes on a random walk the run between two reads
//! is hundreds of samples: the pass costs about a read of the array.

use crate::Classes;
use crate::skip::Kernel;
use crate::turning::Gate;

/// The ordered key of a float: `key(a) < key(b)` iff `a < b` (±0 share 0).
fn key(a: f64) -> i64 {
    let b = a.abs().to_bits() as i64;
    if a.is_sign_negative() { -b } else { b }
}

fn from_key(k: i64) -> f64 {
    let b = f64::from_bits(k.unsigned_abs());
    if k < 0 { -b } else { b }
}

/// The key of `f64::MAX`: keys of finite floats are `-KMAX ..= KMAX`.
const KMAX: i64 = 0x7FEF_FFFF_FFFF_FFFF;

/// Classes above this count are classed by the block kernel (`j as f64`
/// must be exact for the edges).
pub(crate) const MAX_CLASSES: usize = 1 << 52;

/// Edges cached for at most this many classes (8 bytes each).
const CACHED: usize = 1 << 16;

/// The class edges of a [`Classes`], found on demand and cached.
#[derive(Debug, Clone, Default)]
pub(crate) struct Edges {
    /// `edge(j)` for `j = 0 ..= count` (NaN: not yet found); empty above
    /// [`CACHED`] classes.
    cache: Vec<f64>,
}

impl Edges {
    /// `edge(j)`: the least finite `x` with `(x - offset) / width >= j`
    /// (`+inf` if none; `-f64::MAX` if every finite `x`).
    fn edge(&mut self, c: &Classes, j: usize) -> f64 {
        if self.cache.is_empty() && c.count() < CACHED {
            self.cache = vec![f64::NAN; c.count() + 1];
        }
        if let Some(&e) = self.cache.get(j)
            && !e.is_nan()
        {
            return e;
        }
        let e = find_edge(c, j);
        if let Some(slot) = self.cache.get_mut(j) {
            *slot = e;
        }
        e
    }
}

/// [`Edges::edge`], found by galloping from `offset + j·width` and bisecting
/// on the keys.
fn find_edge(c: &Classes, j: usize) -> f64 {
    let (off, w, jf) = (c.offset(), c.width(), j as f64);
    // The class test of `kernel::classed_prefix` and `Classes::class_of`.
    let reaches = |k: i64| (from_key(k) - off) / w >= jf;
    if !reaches(KMAX) {
        return f64::INFINITY;
    }
    if reaches(-KMAX) {
        return -f64::MAX;
    }
    let g = key((off + jf * w).clamp(-f64::MAX, f64::MAX));
    // `lo` does not reach, `hi` does.
    let (mut lo, mut hi) = (g, g);
    let mut step: i64 = 1;
    if reaches(g) {
        loop {
            let k = g.saturating_sub(step).max(-KMAX);
            if !reaches(k) {
                lo = k;
                break;
            }
            hi = k;
            step = step.saturating_mul(2);
        }
    } else {
        loop {
            let k = g.saturating_add(step).min(KMAX);
            if reaches(k) {
                hi = k;
                break;
            }
            lo = k;
            step = step.saturating_mul(2);
        }
    }
    while i128::from(hi) - i128::from(lo) > 1 {
        let m = ((i128::from(lo) + i128::from(hi)) / 2) as i64;
        if reaches(m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    from_key(hi)
}

/// Whether a sample of value `v` leaves the gate `g` (hysteresis `h`) as it
/// is: the comparisons of `TurningPoints::step`, negated (`!(a > b)` is
/// `a <= b`: class midpoints are never NaN).
#[inline]
pub(crate) fn no_op(g: Gate, h: f64, v: f64) -> bool {
    match g {
        Gate::Empty => false,
        Gate::Undecided(f) => v - f.value <= h && f.value - v <= h,
        Gate::Moving(true, c) => v <= c.value && c.value - v <= h,
        Gate::Moving(false, c) => v >= c.value && v - c.value <= h,
    }
}

/// The end of the interval of `j` in `0..n` where `ok` holds, from `j0`
/// where it does, towards `down` or up: gallop, then bisect.
fn reach(j0: usize, n: usize, down: bool, ok: impl Fn(usize) -> bool) -> usize {
    let (mut good, mut step) = (j0, 1usize);
    let bad = loop {
        let k = if down {
            j0.saturating_sub(step)
        } else {
            j0.saturating_add(step).min(n - 1)
        };
        if k == good {
            return good; // the end of the classes
        }
        if !ok(k) {
            break k;
        }
        good = k;
        step = step.saturating_mul(2);
    };
    let (mut a, mut b) = (good, bad);
    while a.abs_diff(b) > 1 {
        let m = a.min(b) + a.abs_diff(b) / 2;
        if ok(m) {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// Intervals cached for at most this many classes (three of 16 bytes each).
const RUNS: usize = 1 << 14;

/// The run state of the class path, kept by a counter between slices.
#[derive(Debug, Clone, Default)]
pub(crate) struct ClassPath {
    edges: Edges,
    kernel: Option<Kernel>,
    /// The interval of [`ClassPath::inside`] when the gate's own point (its
    /// first, or its candidate) is in class `j`: `runs[j][variant]`
    /// (undecided, rising, falling); NaN: not yet found.
    runs: Vec<[(f64, f64); 3]>,
}

impl ClassPath {
    /// The samples `[lo, hi)` that leave the gate `g` as it is, `j0` the
    /// class of the sample just read (whose midpoint does). Where that
    /// sample is the gate's own point the interval depends on the class and
    /// the gate's variant only (the point's value is the class midpoint),
    /// and is cached.
    pub(crate) fn inside(
        &mut self,
        c: &Classes,
        g: Gate,
        h: f64,
        j0: usize,
        index: u64,
    ) -> (f64, f64) {
        let variant = match g {
            Gate::Undecided(p) if p.index == index => Some(0),
            Gate::Moving(true, p) if p.index == index => Some(1),
            Gate::Moving(false, p) if p.index == index => Some(2),
            _ => None,
        };
        let Some(v) = variant else {
            return self.find(c, g, h, j0);
        };
        if self.runs.is_empty() && c.count() <= RUNS {
            self.runs = vec![[(f64::NAN, f64::NAN); 3]; c.count()];
        }
        if let Some(r) = self.runs.get(j0)
            && !r[v].0.is_nan()
        {
            return r[v];
        }
        let r = self.find(c, g, h, j0);
        if let Some(slot) = self.runs.get_mut(j0) {
            slot[v] = r;
        }
        r
    }

    /// [`ClassPath::inside`], found: the no-op classes around `j0`, then
    /// their edges.
    fn find(&mut self, c: &Classes, g: Gate, h: f64, j0: usize) -> (f64, f64) {
        let ok = |j: usize| no_op(g, h, c.midpoint(j));
        debug_assert!(ok(j0));
        let n = c.count();
        let (ja, jb) = (reach(j0, n, true, ok), reach(j0, n, false, ok));
        (self.edges.edge(c, ja), self.edges.edge(c, jb + 1))
    }

    /// The run-scan kernel (chosen once).
    pub(crate) fn kernel(&mut self) -> Kernel {
        *self.kernel.get_or_insert_with(Kernel::best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Scratch;
    use crate::{Error, Options, Point, TurningPoints};
    use proptest::prelude::*;

    /// The points, the outcome (as printed: a NaN in an error is not equal
    /// to itself), the gate and the samples read.
    type Run = (Vec<Point>, String, Gate, u64);

    /// The turning points, the outcome and the state after, reading `x` in
    /// the slices `cuts`, by the class path (`fast`) or the block kernel.
    fn by_slices(x: &[f64], cuts: &[usize], o: &Options, fast: bool) -> Run {
        let mut tp = TurningPoints::new(o).unwrap().starting_at(7);
        let mut s = Scratch::default();
        let mut pts = Vec::new();
        let mut r: Result<(), Error> = Ok(());
        let mut from = 0;
        for &c in cuts.iter().chain([&x.len()]) {
            let to = c.clamp(from, x.len());
            let mut out = |p: &[Point]| pts.extend_from_slice(p);
            r = if fast {
                tp.push_slice(&x[from..to], &mut s, &mut out)
            } else {
                tp.push_blocks(&x[from..to], &mut s, &mut out)
            };
            from = to;
            if r.is_err() {
                break;
            }
        }
        (pts, format!("{r:?}"), tp.gate(), tp.samples())
    }

    /// The same, sample by sample (`push`).
    fn by_samples(x: &[f64], o: &Options) -> Run {
        let mut tp = TurningPoints::new(o).unwrap().starting_at(7);
        let mut pts = Vec::new();
        let mut r: Result<(), Error> = Ok(());
        for &v in x {
            r = tp.push(v, &mut |p| pts.push(p));
            if r.is_err() {
                break;
            }
        }
        (pts, format!("{r:?}"), tp.gate(), tp.samples())
    }

    /// A walk of small steps (long runs in a class, ties between class
    /// midpoints), with now and then a NaN, an infinity or a value outside
    /// the classes.
    fn walk() -> impl Strategy<Value = Vec<f64>> {
        let step = prop_oneof![
            30 => -0.4f64..0.4,
            3 => -3.0f64..3.0,
            3 => Just(0.0),
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(40.0),
        ];
        prop::collection::vec(step, 0..400).prop_map(|s| {
            let mut x = 0.0;
            s.into_iter()
                .map(|d| {
                    if !d.is_finite() || d == 40.0 {
                        return d;
                    }
                    x = (x + d).clamp(-14.0, 14.0);
                    x
                })
                .collect()
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        /// The class path against the block kernel (the path it replaced)
        /// and against stepping every sample: the same turning points and
        /// indices, the same error at the same sample, the same state after,
        /// however the signal is sliced, with and without hysteresis.
        #[test]
        fn class_path_is_the_block_kernel_and_the_samples(
            x in walk(),
            h in prop_oneof![Just(0.0), 0.0f64..3.0, Just(1.25)],
            (n, w, off) in prop_oneof![
                Just((24usize, 1.25, -15.0)),
                (1usize..40, 0.05f64..4.0, -16.0f64..-14.0),
            ],
            cuts in prop::collection::vec(0usize..400, 0..6),
        ) {
            let mut cuts = cuts;
            cuts.sort_unstable();
            let o = Options {
                hysteresis: h,
                classes: Some(Classes::new(n, w, off).unwrap()),
                ..Default::default()
            };
            let fast = by_slices(&x, &cuts, &o, true);
            prop_assert_eq!(&fast, &by_slices(&x, &cuts, &o, false));
            prop_assert_eq!(&fast, &by_samples(&x, &o));
        }
    }

    #[test]
    fn keys_order_the_floats() {
        let v = [
            -f64::MAX,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            -5e-324,
            0.0,
            5e-324,
            1.0,
            f64::MAX,
        ];
        for w in v.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{w:?}");
        }
        for a in v {
            assert_eq!(from_key(key(a)), a);
        }
        assert_eq!(key(-0.0), 0);
        assert_eq!(key(f64::MAX), KMAX);
    }

    /// Each edge is the least float of its class: the class test holds on
    /// it and fails on the float just below, for awkward classes too.
    #[test]
    fn edges_are_the_least_floats_of_their_class() {
        let cases = [
            (100, 0.37, -12.3),
            (24, 1.25, -15.0),
            (7, 1e-300, 0.0),
            (5, 3e307, -7e307),
            (10, 0.1, 1e16),
            (3, 1.0, -0.5),
        ];
        for (n, w, off) in cases {
            let c = Classes::new(n, w, off).unwrap();
            let mut e = Edges::default();
            for j in 0..=n {
                let x = e.edge(&c, j);
                let t = |x: f64| (x - off) / w;
                if x.is_finite() && x > -f64::MAX {
                    assert!(t(x) >= j as f64, "{n} {w} {off} j={j}");
                    assert!(t(x.next_down()) < j as f64, "{n} {w} {off} j={j}");
                } else if x == f64::INFINITY {
                    assert!(t(f64::MAX) < j as f64);
                } else {
                    assert!(t(-f64::MAX) >= j as f64);
                }
                assert_eq!(find_edge(&c, j), x);
            }
        }
    }
}
