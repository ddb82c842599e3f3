//! Batch dilation by groups of taps with bounds: the same maximum as the brute
//! force, over fewer sums, eight outputs at a time.
//!
//! `h[p] = max_{|j| <= W} z[p + j] + g[|j|]` is evaluated for a vector of
//! [`V`] consecutive outputs at once, tap by tap (one vector add and one
//! vector max per tap, the form a compiler turns into SIMD). The taps are cut
//! into groups of [`T`]; a group can only raise the vector's running maximum
//! if the largest road height it reads plus the largest kernel value it uses
//! exceeds the smallest lane, so most groups are skipped after one compare,
//! and a side (left or right of the outputs) stops as soon as the largest
//! height left on that side plus the kernel at the next group is not above
//! it. The road's maxima come from a block maximum table (blocks of [`T`]
//! samples) and a sparse table over it, rebuilt per chunk of outputs.
//!
//! Every value compared is one of the sums `z[k] + g[|p - k|]` the brute force
//! compares (taps beyond `W` are `-inf` in the extended table and never win),
//! and a skipped group holds no sum above the running maximum, so the result is
//! the brute force's maximum bit for bit. The first and last outputs, whose
//! window leaves the profile, are computed by the incremental envelope
//! ([`Dilator`]) on a window of the profile (exact by the halo argument of
//! [`Envelope::apply_span`](crate::Envelope::apply_span)).

use std::sync::Arc;

use crate::Kernel;
use crate::dilate::Dilator;
use crate::vector::{Lanes, V, max};
/// Taps per group; also the block length of the height maxima.
const T: usize = 8;
/// Blocks of [`T`] samples per vector of [`V`] outputs.
const VB: usize = V / T;
/// Vectors per chunk (the tables of road maxima are rebuilt per chunk).
const CHUNK: usize = 256;

/// The instruction sets the group loop is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Level {
    /// Whatever the build targets (SSE2 on a default x86-64 build).
    Base,
    /// AVX2 (four lanes).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX-512F (eight lanes).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Level {
    /// The widest level this CPU runs.
    pub(crate) fn detect() -> Level {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Level::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Level::Avx2;
            }
        }
        Level::Base
    }

    /// Every level this CPU runs (for the tests).
    #[cfg(test)]
    pub(crate) fn available() -> Vec<Level> {
        #[allow(unused_mut)]
        let mut v = vec![Level::Base];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                v.push(Level::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                v.push(Level::Avx512);
            }
        }
        v
    }
}

/// The kernel laid out for the group loop.
#[derive(Debug)]
pub(crate) struct Taps {
    /// Smallest and largest group index: groups `m` cover taps `T m .. T m + T`.
    mlo: isize,
    mhi: isize,
    /// `gx[j - T mlo] = g[|j|]`, `-inf` beyond `W`, for `j` in `T mlo .. T (mhi + 1)`.
    gx: Vec<f64>,
    /// `gmax[m - mlo]`: the largest `gx` in group `m`.
    gmax: Vec<f64>,
    /// Sparse-table levels needed for the longest side range.
    levels: usize,
}

impl Taps {
    pub(crate) fn new(kernel: &Kernel) -> Taps {
        let w = kernel.half_width() as isize;
        let g = kernel.table();
        let t = T as isize;
        let mlo = -((w + t - 1) / t);
        let mhi = w / t;
        let gx: Vec<f64> = (t * mlo..t * (mhi + 1))
            .map(|j| {
                if j.abs() <= w {
                    g[j.unsigned_abs()]
                } else {
                    f64::NEG_INFINITY
                }
            })
            .collect();
        let gmax = (mlo..=mhi)
            .map(|m| {
                let o = ((m - mlo) * t) as usize;
                gx[o..o + T].iter().copied().fold(f64::NEG_INFINITY, max)
            })
            .collect();
        // The longest range of blocks a side bound reads.
        let longest = (mhi - mlo + 1) as usize + VB;
        let levels = (usize::BITS - longest.leading_zeros()) as usize;
        Taps {
            mlo,
            mhi,
            gx,
            gmax,
            levels,
        }
    }
}

/// `h = z` dilated by `kernel` (`h.len() == z.len()`), bit-identical to
/// [`crate::brute::dilate_brute`].
pub(crate) fn dilate(z: &[f64], kernel: &Arc<Kernel>, h: &mut [f64]) {
    dilate_at(z, kernel, &Taps::new(kernel), h, Level::detect());
}

/// [`dilate`] with the group loop compiled for `level` (which must run here).
pub(crate) fn dilate_at(z: &[f64], kernel: &Arc<Kernel>, taps: &Taps, h: &mut [f64], level: Level) {
    let n = z.len();
    let w = kernel.half_width();
    // Vectors at block b0 (outputs T b0 .. T b0 + V) whose reads stay inside
    // z: T (b0 + mlo) >= 0 and T (b0 + mhi + VB + 1) <= n.
    let blo = (-taps.mlo) as usize;
    let nv = (n / T).saturating_sub(taps.mhi as usize + VB + blo) / VB;
    if nv < 2 {
        fh(z, kernel, 0, h);
        return;
    }
    let bhi_end = blo + nv * VB;
    let (a, e) = (blo * T, bhi_end * T);
    // Outputs [0, a): the envelope on z[0 .. a + w].
    fh(&z[..(a + w).min(n)], kernel, 0, &mut h[..a]);
    // Outputs [e, n): the envelope on z[e - w ..].
    let s = e.saturating_sub(w);
    fh(&z[s..], kernel, e - s, &mut h[e..]);
    let mut st = Vec::new();
    let mut plan = Plan::default();
    // A chunk's tables cover its own blocks and the window's around them:
    // with a wide window, a chunk of a few windows keeps that share small.
    let groups = (taps.mhi - taps.mlo + 1) as usize;
    let chunk_len = CHUNK.max(CHUNK_WINDOWS * groups / VB);
    let mut b = blo;
    while b < bhi_end {
        let nb = chunk_len.min((bhi_end - b) / VB);
        let out = &mut h[b * T..(b + nb * VB) * T];
        match level {
            Level::Base => chunk::<[f64; V]>(z, taps, b, nb, &mut st, &mut plan, out),
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => {
                assert!(std::arch::is_x86_feature_detected!("avx2"));
                // SAFETY: the CPU runs AVX2 (checked on the line above).
                #[allow(unsafe_code)]
                unsafe {
                    chunk_avx2(z, taps, b, nb, &mut st, &mut plan, out)
                }
            }
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => {
                assert!(std::arch::is_x86_feature_detected!("avx512f"));
                // SAFETY: the CPU runs AVX-512F (checked on the line above).
                #[allow(unsafe_code)]
                unsafe {
                    chunk_avx512(z, taps, b, nb, &mut st, &mut plan, out)
                }
            }
        }
        b += nb * VB;
    }
}

/// The incremental envelope on `z` (a profile of its own); its outputs
/// `skip .. skip + out.len()` go to `out`.
fn fh(z: &[f64], kernel: &Arc<Kernel>, skip: usize, out: &mut [f64]) {
    let mut d = Dilator::new(kernel.clone());
    let mut i = 0;
    let end = skip + out.len();
    let mut put = |v: f64| {
        if (skip..end).contains(&i) {
            out[i - skip] = v;
        }
        i += 1;
    };
    for &zi in z {
        if let Some(v) = d.push(zi) {
            put(v);
        }
    }
    while let Some(v) = d.flush_one() {
        put(v);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn chunk_avx2(
    z: &[f64],
    taps: &Taps,
    b: usize,
    nb: usize,
    st: &mut Vec<f64>,
    plan: &mut Plan,
    out: &mut [f64],
) {
    chunk::<crate::vector::Avx2>(z, taps, b, nb, st, plan, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn chunk_avx512(
    z: &[f64],
    taps: &Taps,
    b: usize,
    nb: usize,
    st: &mut Vec<f64>,
    plan: &mut Plan,
    out: &mut [f64],
) {
    chunk::<crate::vector::Avx512>(z, taps, b, nb, st, plan, out)
}

/// `nb` vectors from block `b` (outputs `T b .. T (b + nb VB)`, written to `out`).
#[inline(always)]
fn chunk<L: Lanes>(
    z: &[f64],
    taps: &Taps,
    b: usize,
    nb: usize,
    st: &mut Vec<f64>,
    plan: &mut Plan,
    out: &mut [f64],
) {
    let (mlo, mhi) = (taps.mlo, taps.mhi);
    // Blocks of T samples read by the chunk: b + mlo ..= b + (nb - 1) VB + mhi + VB.
    let base = (b as isize + mlo) as usize;
    let len = ((nb * VB) as isize + mhi - mlo + 1) as usize;
    let levels = taps.levels;
    st.clear();
    st.resize((levels + 1) * len, 0.0);
    for (m, blk) in st[..len]
        .iter_mut()
        .zip(z[base * T..(base + len) * T].chunks_exact(T))
    {
        *m = blk.iter().copied().fold(f64::NEG_INFINITY, max);
    }
    for k in 1..levels {
        let half = 1 << (k - 1);
        let (prev, cur) = st.split_at_mut(k * len);
        let prev = &prev[(k - 1) * len..];
        let cur = &mut cur[..len];
        let cut = len.saturating_sub(half);
        for (c, (&x, &y)) in cur.iter_mut().zip(prev.iter().zip(&prev[half..])) {
            *c = max(x, y);
        }
        cur[cut..].copy_from_slice(&prev[cut..]);
    }
    // gb[i]: the largest height in blocks i ..= i + VB (what group 0 of the
    // vector at block i reads), after the levels.
    let (st, gb) = st.split_at_mut(levels * len);
    {
        let k = (usize::BITS - 1 - (VB + 1).leading_zeros()) as usize;
        let lvl = &st[k * len..(k + 1) * len];
        let d = VB + 1 - (1 << k);
        for (g, (&x, &y)) in gb.iter_mut().zip(lvl.iter().zip(&lvl[d..])) {
            *g = max(x, y);
        }
    }
    let (st, gb): (&[f64], &[f64]) = (st, gb);
    // The two sparse-table entries whose max is the largest height in the
    // blocks lo ..= hi (relative to the first block vector 0's groups read).
    let query = |lo: isize, hi: isize| -> [usize; 2] {
        let n = (hi - lo + 1) as usize;
        let k = (usize::BITS - 1 - n.leading_zeros()) as usize;
        [
            k * len + lo as usize,
            k * len + (hi + 1) as usize - (1 << k),
        ]
    };
    // Per group m (index m - mlo): the bound of its super-group
    // (m and the next SUPER - 1 groups away from 0) and of all groups from m
    // outwards. Groups s ..= e read blocks s - mlo ..= e - mlo + VB.
    // (the same for every chunk of the same length: made again only for
    // the last, shorter one)
    if plan.len != len {
        plan.len = len;
        plan.bounds.clear();
        plan.bounds.extend((mlo..=mhi).map(|m| {
            let (sup, rest) = if m >= 0 {
                let e = (m + SUPER as isize - 1).min(mhi);
                ((m, e), (m, mhi))
            } else {
                let e = (m - SUPER as isize + 1).max(mlo);
                ((e, m), (mlo, m))
            };
            let vb = VB as isize;
            [
                query(sup.0 - mlo, sup.1 - mlo + vb),
                query(rest.0 - mlo, rest.1 - mlo + vb),
            ]
        }));
    }
    let ctx = Ctx {
        st,
        gb,
        gx: &taps.gx,
        gmax: &taps.gmax,
        plan: &plan.bounds,
        z,
        mlo,
        mhi,
    };
    // Windows of more than [`HINT_GROUPS`] groups: see [`Ctx::vectors`].
    if mhi - mlo + 1 > HINT_GROUPS {
        ctx.vectors::<L, true>(b, nb, out);
    } else {
        ctx.vectors::<L, false>(b, nb, out);
    }
}

/// Groups per super-group (one bound skips them all).
const SUPER: usize = 4;

/// Windows of more groups than this start each vector's maximum at the
/// group that decided the vector before (see [`Ctx::vectors`]).
const HINT_GROUPS: isize = 200;

/// Chunks are at least this many windows long (in vectors per group).
const CHUNK_WINDOWS: usize = 2;

/// The table entries of each group's bounds (see [`chunk`]), for chunks
/// whose tables are `len` blocks long.
#[derive(Default)]
struct Plan {
    len: usize,
    bounds: Vec<[[usize; 2]; 2]>,
}

/// What the group loop of one chunk reads.
struct Ctx<'a> {
    /// Sparse table of block maxima (level k at `k * len`).
    st: &'a [f64],
    /// `gb[i]`: the largest height of blocks `i ..= i + VB`.
    gb: &'a [f64],
    gx: &'a [f64],
    gmax: &'a [f64],
    plan: &'a [[[usize; 2]; 2]],
    z: &'a [f64],
    mlo: isize,
    mhi: isize,
}

impl Ctx<'_> {
    /// The `nb` vectors from block `b` into `out`. With `HINT`, each vector
    /// sums first (after group 0) the group that last raised the floor of
    /// the vector before, one vector on (the same road samples): its maximum
    /// is usually close to the answer, so that the bounds skip most other
    /// groups of a wide window (the order in which groups are summed does
    /// not change a maximum). With few groups most are summed anyway, and
    /// the extra one costs more than the bounds save.
    #[inline(always)]
    fn vectors<L: Lanes, const HINT: bool>(&self, b: usize, nb: usize, out: &mut [f64]) {
        let (mlo, mhi) = (self.mlo, self.mhi);
        let mut hint = 0isize;
        for v in 0..nb {
            let p0 = (b + v * VB) * T;
            let mut best = group(self.gx, self.z, mlo, p0, 0, L::neg_inf());
            if HINT && hint != 0 {
                best = group(self.gx, self.z, mlo, p0, hint, best);
            }
            let mut floor = best.lowest();
            let mut last = hint;
            let (mut left, mut right) = (-1isize, 1isize);
            while left >= mlo || right <= mhi {
                if right <= mhi {
                    right = self.side::<L, HINT>(
                        (v, p0),
                        right,
                        1,
                        &mut best,
                        &mut floor,
                        (hint, &mut last),
                    );
                }
                if left >= mlo {
                    left = self.side::<L, HINT>(
                        (v, p0),
                        left,
                        -1,
                        &mut best,
                        &mut floor,
                        (hint, &mut last),
                    );
                }
            }
            best.store(&mut out[v * V..]);
            if HINT {
                hint = (last - VB as isize).clamp(mlo, mhi);
            }
        }
    }

    /// Largest height of the two table entries `q`, for vector `v`.
    #[inline(always)]
    fn height(&self, v: usize, q: [usize; 2]) -> f64 {
        let r = v * VB;
        max(self.st[r + q[0]], self.st[r + q[1]])
    }

    /// The super-group of vector `v` (first output `p0`) starting at group
    /// `m` on the side `dir` (+1 right, -1 left): skipped whole if its bound
    /// is not above the floor, else group by group. Returns the next group of
    /// that side, or one past the end when nothing further can win. Group
    /// `hint` is skipped (summed already); `last` becomes the group that
    /// last raised the floor.
    #[inline(always)]
    fn side<L: Lanes, const HINT: bool>(
        &self,
        (v, p0): (usize, usize),
        m: isize,
        dir: isize,
        best: &mut L,
        floor: &mut f64,
        (hint, last): (isize, &mut isize),
    ) -> isize {
        let gi = (m - self.mlo) as usize;
        let gm = self.gmax[gi];
        let stop = if dir > 0 { self.mhi + 1 } else { self.mlo - 1 };
        let [sup, rest] = self.plan[gi];
        if self.height(v, sup) + gm <= *floor {
            if self.height(v, rest) + gm <= *floor {
                return stop;
            }
        } else {
            for k in 0..SUPER as isize {
                let mm = m + dir * k;
                if mm == stop {
                    return stop;
                }
                let gj = (mm - self.mlo) as usize;
                if (!HINT || mm != hint) && self.gb[v * VB + gj] + self.gmax[gj] > *floor {
                    *best = group(self.gx, self.z, self.mlo, p0, mm, *best);
                    let raised = best.lowest();
                    if HINT && raised > *floor {
                        *last = mm;
                    }
                    *floor = raised;
                }
            }
        }
        let next = m + dir * SUPER as isize;
        if dir > 0 {
            next.min(stop)
        } else {
            next.max(stop)
        }
    }
}

/// `max(best, z[p0 + j ..][..V] + g[|j|])` over the taps `j` of group `m`
/// (two chains).
#[inline(always)]
fn group<L: Lanes>(gx: &[f64], z: &[f64], mlo: isize, p0: usize, m: isize, best: L) -> L {
    let o = ((m - mlo) as usize) * T;
    let s = (p0 as isize + m * T as isize) as usize;
    let gs: &[f64; T] = gx[o..o + T].try_into().expect("T taps");
    let zs: &[f64; T + V - 1] = z[s..s + T + V - 1].try_into().expect("the group's window");
    let (mut a, mut c) = (best, L::neg_inf());
    for t in (0..T).step_by(2) {
        a = a.add_max(L::load(zs[t..t + V].try_into().expect("V lanes")), gs[t]);
        c = c.add_max(
            L::load(zs[t + 1..t + 1 + V].try_into().expect("V lanes")),
            gs[t + 1],
        );
    }
    a.max(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brute::dilate_brute;

    fn road(n: usize, seed: u64, rough: f64) -> Vec<f64> {
        let mut s = seed | 1;
        (0..n)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                let x = i as f64 * 1e-3;
                let jitter = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                0.01 * (x * 2.1).sin() + rough * jitter
            })
            .collect()
    }

    fn check(z: &[f64], k: Kernel) {
        let k = Arc::new(k);
        let taps = Taps::new(&k);
        let want = dilate_brute(z, &k);
        for level in Level::available() {
            let mut h = vec![0.0; z.len()];
            dilate_at(z, &k, &taps, &mut h, level);
            assert_eq!(h, want, "{level:?} n {} W {}", z.len(), k.half_width());
        }
    }

    #[test]
    fn equals_brute_force_on_all_levels() {
        for &(n, rough) in &[
            (2, 0.0),
            (17, 1e-3),
            (700, 1e-3),
            (1500, 0.05),
            (5000, 1e-4),
        ] {
            let z = road(n, n as u64, rough);
            check(&z, Kernel::circle(0.3135, 0.001).unwrap());
            check(&z, Kernel::circle(0.02, 0.001).unwrap());
            check(&z, Kernel::circle(0.0005, 0.001).unwrap());
            check(
                &z,
                Kernel::super_ellipse(0.4588, 0.2994, 1.5257, 0.001).unwrap(),
            );
            check(&z, Kernel::super_ellipse(0.05, 0.03, 1.0, 0.001).unwrap());
        }
    }

    #[test]
    fn wide_windows_start_from_the_hint_and_equal_brute_force() {
        // More than HINT_GROUPS groups (3000 taps a side), on a smooth, a
        // rough and a stepped road, and chunks of several windows.
        let steps: Vec<f64> = (0..14000).map(|i| ((i / 997) % 7) as f64 * 0.01).collect();
        for z in [road(14000, 3, 1e-4), road(14000, 5, 0.05), steps] {
            let circle = Kernel::circle(3.0005, 0.001).unwrap();
            assert!(Taps::new(&circle).mhi - Taps::new(&circle).mlo + 1 > HINT_GROUPS);
            check(&z, circle);
            check(
                &z,
                Kernel::super_ellipse(3.0005, 0.2994, 1.5257, 0.001).unwrap(),
            );
        }
    }

    #[test]
    fn steep_and_stepped_roads() {
        let ramp: Vec<f64> = (0..6000).map(|i| i as f64 * 2e-3).collect();
        let steps: Vec<f64> = (0..6000).map(|i| ((i / 97) % 5) as f64 * 0.02).collect();
        let spikes: Vec<f64> = (0..6000)
            .map(|i| if i % 301 == 0 { 0.05 } else { 0.0 })
            .collect();
        for z in [ramp, steps, spikes] {
            check(&z, Kernel::circle(0.3135, 0.001).unwrap());
            check(
                &z,
                Kernel::super_ellipse(0.4588, 0.2994, 1.5257, 0.001).unwrap(),
            );
        }
    }
}
