//! The sections of one or two filters run as a skewed pipeline, so that their
//! recurrences run side by side instead of one after the other.
//!
//! A cascade of sections is latency-bound: each section's state update waits
//! for its own previous update (a multiplication and three additions, some
//! nine cycles), and a section waits for the one before it. Skewed, section
//! `k` works on sample `t − k` at step `t`:
//! every section is then independent within a step, so the eight sections of
//! a filter (padded with exact identities) go into one 512-bit vector
//! (AVX-512F) or four to a 256-bit one (AVX), and each step is a handful of
//! vector operations; a second filter (Wf for MSDV) runs in the same loop,
//! and so do the metrics, on the outputs as they leave.
//!
//! Every section computes exactly what [`crate::Filter::step`] does, in the
//! same order (`y = b0·u + z0`, `z0 = b1·u − a1·y + z1`, `z1 = b2·u − a2·y`,
//! no fused multiply-add), so the result is the per-sample result bit for
//! bit, whichever path runs: a vector kernel (x86-64 with AVX-512F or AVX,
//! detected at run time, [`Kernel`]) or the portable one. The pipeline is
//! filled and drained inside every call, so the state between calls is the
//! plain per-section state.

use crate::design::Section;

/// Sections per 256-bit vector (the AVX kernel).
const WIDTH: usize = 4;
/// 256-bit vectors per filter (the AVX kernel).
const GROUPS: usize = 2;
/// Sections of a filter in the pipeline (more take the cascade path).
pub(crate) const DEPTH: usize = WIDTH * GROUPS;

/// A section that passes its input through (`y = 1·u + 0`, exactly `u`; its
/// state stays zero).
pub(crate) const IDENTITY: Section = Section {
    b: [1.0, 0.0, 0.0],
    a: [1.0, 0.0, 0.0],
};

/// One section step, transposed direct form II (as `sosfilt`).
#[inline(always)]
pub(crate) fn section(c: &Section, z: &mut [f64; 2], u: f64) -> f64 {
    let y = c.b[0] * u + z[0];
    z[0] = c.b[1] * u - c.a[1] * y + z[1];
    z[1] = c.b[2] * u - c.a[2] * y;
    y
}

/// A filter's sections padded with identities to [`DEPTH`], and their state.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lanes {
    c: [Section; DEPTH],
    z: [[f64; 2]; DEPTH],
}

impl Lanes {
    /// The pipeline of `sections` (at most [`DEPTH`]) with state `state`.
    pub(crate) fn new(sections: &[Section], state: &[[f64; 2]]) -> Self {
        let mut l = Lanes {
            c: [IDENTITY; DEPTH],
            z: [[0.0; 2]; DEPTH],
        };
        l.c[..sections.len()].copy_from_slice(sections);
        l.z[..state.len()].copy_from_slice(state);
        l
    }

    /// Writes the real sections' state back.
    pub(crate) fn store(&self, state: &mut [[f64; 2]]) {
        let n = state.len();
        state.copy_from_slice(&self.z[..n]);
    }

    /// One sample through every section, in order.
    #[inline(always)]
    fn step(&mut self, mut u: f64) -> f64 {
        for (c, z) in self.c.iter().zip(self.z.iter_mut()) {
            u = section(c, z, u);
        }
        u
    }
}

/// Runs `x` through the `P` filters of `lanes` (each from its own state,
/// which it leaves updated), folding the `P` outputs of each sample, in
/// sample order, into `acc` by `sink` (`acc = sink(acc, outputs)`); returns
/// the final `acc`. The accumulator is passed by value so that the kernels
/// keep it in registers (a closure's captured `&mut` state is reloaded and
/// stored at every sample, and the store-to-load latency then joins every
/// running sum's chain).
pub(crate) fn run<const P: usize, S>(
    lanes: &mut [Lanes; P],
    x: &[f64],
    mut acc: S,
    mut sink: impl FnMut(S, [f64; P]) -> S,
) -> S {
    let n = x.len();
    if n < DEPTH {
        for &v in x {
            acc = sink(acc, std::array::from_fn(|p| lanes[p].step(v)));
        }
        return acc;
    }
    // Fill: steps 0..DEPTH-1 on a copy of the first samples. After it,
    // head[i] has been through the sections before DEPTH-1-i.
    let mut y = [[0.0; DEPTH]; P];
    for (l, y) in lanes.iter_mut().zip(y.iter_mut()) {
        let mut head = [0.0; DEPTH];
        head[..DEPTH - 1].copy_from_slice(&x[..DEPTH - 1]);
        for t in 0..DEPTH - 1 {
            for k in 0..=t {
                head[t - k] = section(&l.c[k], &mut l.z[k], head[t - k]);
            }
        }
        // The value waiting at section m+1 is "section m's last output".
        for m in 0..DEPTH - 1 {
            y[m] = head[DEPTH - 2 - m];
        }
    }
    acc = steady(lanes, &mut y, &x[DEPTH - 1..], acc, &mut sink);
    // Drain: y[m] is section m's output for sample n-1-m; tail[i] is sample
    // n-DEPTH+1+i.
    let mut tail = [[0.0; DEPTH]; P];
    for ((l, y), tail) in lanes.iter_mut().zip(&y).zip(tail.iter_mut()) {
        for m in 0..DEPTH - 1 {
            tail[DEPTH - 2 - m] = y[m];
        }
        for s in 0..DEPTH - 1 {
            for k in s + 1..DEPTH {
                let i = s + DEPTH - 1 - k;
                tail[i] = section(&l.c[k], &mut l.z[k], tail[i]);
            }
        }
    }
    (0..DEPTH - 1).fold(acc, |acc, i| sink(acc, std::array::from_fn(|p| tail[p][i])))
}

/// A realisation of [`steady`]: every one computes the same numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// Plain scalar code.
    Portable,
    /// Four sections to a 256-bit vector (x86-64 with AVX).
    Avx,
    /// Eight sections to a 512-bit vector (x86-64 with AVX-512F).
    Avx512,
}

impl Kernel {
    /// Every kernel, the fastest last.
    #[cfg(test)]
    pub(crate) const ALL: [Kernel; 3] = [Kernel::Portable, Kernel::Avx, Kernel::Avx512];

    /// Whether this CPU runs the kernel.
    pub(crate) fn available(self) -> bool {
        match self {
            Kernel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx => std::arch::is_x86_feature_detected!("avx"),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The fastest kernel this CPU runs.
    fn best() -> Self {
        [Kernel::Avx512, Kernel::Avx]
            .into_iter()
            .find(|k| k.available())
            .unwrap_or(Kernel::Portable)
    }
}

/// The steady steps: one per sample of `x`, every section busy. `y` holds
/// each section's last output (in, and out).
fn steady<const P: usize, S>(
    lanes: &mut [Lanes; P],
    y: &mut [[f64; DEPTH]; P],
    x: &[f64],
    acc: S,
    sink: &mut impl FnMut(S, [f64; P]) -> S,
) -> S {
    steady_on(Kernel::best(), lanes, y, x, acc, sink)
}

/// [`steady`] by `kernel` (the portable one if this CPU lacks it).
#[allow(unsafe_code)]
pub(crate) fn steady_on<const P: usize, S>(
    kernel: Kernel,
    lanes: &mut [Lanes; P],
    y: &mut [[f64; DEPTH]; P],
    x: &[f64],
    acc: S,
    sink: &mut impl FnMut(S, [f64; P]) -> S,
) -> S {
    #[cfg(target_arch = "x86_64")]
    match kernel {
        Kernel::Avx512 if kernel.available() => {
            // SAFETY: the CPU has AVX-512F (`available` on the line above),
            // the one requirement of a `#[target_feature(enable = "avx512f")]`
            // function.
            return unsafe { avx512::steady(lanes, y, x, acc, sink) };
        }
        Kernel::Avx if kernel.available() => {
            // SAFETY: the CPU has AVX (`available` on the line above), the one
            // requirement of a `#[target_feature(enable = "avx")]` function.
            return unsafe { avx::steady(lanes, y, x, acc, sink) };
        }
        _ => {}
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = kernel; // (only the portable kernel elsewhere)
    portable(lanes, y, x, acc, sink)
}

/// [`steady`] in plain scalar code (also the reference of the vector kernel).
pub(crate) fn portable<const P: usize, S>(
    lanes: &mut [Lanes; P],
    y: &mut [[f64; DEPTH]; P],
    x: &[f64],
    mut acc: S,
    sink: &mut impl FnMut(S, [f64; P]) -> S,
) -> S {
    for &v in x {
        let out = std::array::from_fn(|p| {
            let (l, y) = (&mut lanes[p], &mut y[p]);
            // Every section takes the previous step's output of the one before.
            let mut u = v;
            for ((c, z), y) in l.c.iter().zip(l.z.iter_mut()).zip(y.iter_mut()) {
                let next = *y;
                *y = section(c, z, u);
                u = next;
            }
            y[DEPTH - 1]
        });
        acc = sink(acc, out);
    }
    acc
}

/// One step of a vector of sections, the operations of [`section`] in its
/// order (no fused multiply-add) with a kernel's own `add`, `sub`, `mul`
/// intrinsics: the new outputs; the states `s0`, `s1` updated. A macro, so
/// that each `#[target_feature]` kernel has the operations inline as it
/// wrote them.
#[cfg(target_arch = "x86_64")]
macro_rules! vector_step {
    ($add:ident, $sub:ident, $mul:ident; $b0:expr, $b1:expr, $b2:expr, $a1:expr, $a2:expr;
     $u:expr, $s0:expr, $s1:expr) => {{
        let u = $u;
        let yn = $add($mul($b0, u), $s0);
        $s0 = $add($sub($mul($b1, u), $mul($a1, yn)), $s1);
        $s1 = $sub($mul($b2, u), $mul($a2, yn));
        yn
    }};
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{DEPTH, GROUPS, Lanes, WIDTH};
    use std::arch::x86_64::*;

    /// Lanes 0..4 of a vector.
    #[target_feature(enable = "avx")]
    pub(super) fn split(v: __m256d) -> [f64; WIDTH] {
        let lo = _mm256_castpd256_pd128(v);
        let hi = _mm256_extractf128_pd::<1>(v);
        [
            _mm_cvtsd_f64(lo),
            _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
            _mm_cvtsd_f64(hi),
            _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
        ]
    }

    /// A vector of `f(lane)` for lanes 0..4.
    #[target_feature(enable = "avx")]
    fn vector(f: impl Fn(usize) -> f64) -> __m256d {
        _mm256_set_pd(f(3), f(2), f(1), f(0))
    }

    /// `[prev[3], cur[0], cur[1], cur[2]]`: each lane takes the output of the
    /// lane before it (the first, of the vector before).
    #[target_feature(enable = "avx")]
    fn shift_in(prev: __m256d, cur: __m256d) -> __m256d {
        let p = _mm256_permute2f128_pd::<0x21>(prev, cur);
        _mm256_shuffle_pd::<0b0101>(p, cur)
    }

    /// [`super::portable`] four sections to a vector.
    #[target_feature(enable = "avx")]
    pub(super) fn steady<const P: usize, S>(
        lanes: &mut [Lanes; P],
        y: &mut [[f64; DEPTH]; P],
        x: &[f64],
        mut acc: S,
        sink: &mut impl FnMut(S, [f64; P]) -> S,
    ) -> S {
        let zero = _mm256_setzero_pd();
        let (mut b0, mut b1, mut b2) = (
            [[zero; GROUPS]; P],
            [[zero; GROUPS]; P],
            [[zero; GROUPS]; P],
        );
        let (mut a1, mut a2) = ([[zero; GROUPS]; P], [[zero; GROUPS]; P]);
        let (mut s0, mut s1, mut yv) = (
            [[zero; GROUPS]; P],
            [[zero; GROUPS]; P],
            [[zero; GROUPS]; P],
        );
        for p in 0..P {
            for g in 0..GROUPS {
                let (c, z) = (&lanes[p].c[g * WIDTH..], &lanes[p].z[g * WIDTH..]);
                b0[p][g] = vector(|l| c[l].b[0]);
                b1[p][g] = vector(|l| c[l].b[1]);
                b2[p][g] = vector(|l| c[l].b[2]);
                a1[p][g] = vector(|l| c[l].a[1]);
                a2[p][g] = vector(|l| c[l].a[2]);
                s0[p][g] = vector(|l| z[l][0]);
                s1[p][g] = vector(|l| z[l][1]);
                yv[p][g] = vector(|l| y[p][g * WIDTH + l]);
            }
        }
        for &v in x {
            let xv = _mm256_set1_pd(v);
            let mut out = [0.0; P];
            for p in 0..P {
                let mut prev = xv;
                for g in 0..GROUPS {
                    let cur = yv[p][g];
                    let u = shift_in(prev, cur);
                    prev = cur;
                    yv[p][g] = vector_step!(
                        _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd;
                        b0[p][g], b1[p][g], b2[p][g], a1[p][g], a2[p][g];
                        u, s0[p][g], s1[p][g]
                    );
                }
                out[p] = split(yv[p][GROUPS - 1])[WIDTH - 1];
            }
            acc = sink(acc, out);
        }
        for p in 0..P {
            for g in 0..GROUPS {
                let (z0, z1, yl) = (split(s0[p][g]), split(s1[p][g]), split(yv[p][g]));
                for l in 0..WIDTH {
                    lanes[p].z[g * WIDTH + l] = [z0[l], z1[l]];
                    y[p][g * WIDTH + l] = yl[l];
                }
            }
        }
        acc
    }
}

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::{DEPTH, Lanes};
    use std::arch::x86_64::*;

    /// Lanes 0..8 of a vector.
    #[target_feature(enable = "avx512f")]
    fn split(v: __m512d) -> [f64; DEPTH] {
        let (lo, hi) = (
            _mm512_extractf64x4_pd::<0>(v),
            _mm512_extractf64x4_pd::<1>(v),
        );
        let (a, b) = (super::avx::split(lo), super::avx::split(hi));
        std::array::from_fn(|l| if l < 4 { a[l] } else { b[l - 4] })
    }

    /// A vector of `f(lane)` for lanes 0..8.
    #[target_feature(enable = "avx512f")]
    fn vector(f: impl Fn(usize) -> f64) -> __m512d {
        _mm512_set_pd(f(7), f(6), f(5), f(4), f(3), f(2), f(1), f(0))
    }

    /// [`super::portable`] with all eight sections of a filter in one
    /// 512-bit vector: per step and filter one lane rotation (`valignq`:
    /// each section takes the previous output of the one before, the first
    /// takes the sample), five multiplications and four additions, the same
    /// operations in the same order as [`super::section`].
    #[target_feature(enable = "avx512f")]
    pub(super) fn steady<const P: usize, S>(
        lanes: &mut [Lanes; P],
        y: &mut [[f64; DEPTH]; P],
        x: &[f64],
        mut acc: S,
        sink: &mut impl FnMut(S, [f64; P]) -> S,
    ) -> S {
        let c = |p: usize, f: fn(&crate::design::Section) -> f64| vector(|l| f(&lanes[p].c[l]));
        let b0: [__m512d; P] = std::array::from_fn(|p| c(p, |s| s.b[0]));
        let b1: [__m512d; P] = std::array::from_fn(|p| c(p, |s| s.b[1]));
        let b2: [__m512d; P] = std::array::from_fn(|p| c(p, |s| s.b[2]));
        let a1: [__m512d; P] = std::array::from_fn(|p| c(p, |s| s.a[1]));
        let a2: [__m512d; P] = std::array::from_fn(|p| c(p, |s| s.a[2]));
        let mut s0: [__m512d; P] = std::array::from_fn(|p| vector(|l| lanes[p].z[l][0]));
        let mut s1: [__m512d; P] = std::array::from_fn(|p| vector(|l| lanes[p].z[l][1]));
        let mut yv: [__m512d; P] = std::array::from_fn(|p| vector(|l| y[p][l]));
        let last = _mm512_set1_epi64(DEPTH as i64 - 1);
        for &v in x {
            let xv = _mm512_castpd_si512(_mm512_set1_pd(v));
            let mut out = [0.0; P];
            for p in 0..P {
                // [v, y0, .., y6]: lane 0 from the sample, lane l from lane l-1.
                let u =
                    _mm512_castsi512_pd(_mm512_alignr_epi64::<7>(_mm512_castpd_si512(yv[p]), xv));
                let yn = vector_step!(
                    _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd;
                    b0[p], b1[p], b2[p], a1[p], a2[p];
                    u, s0[p], s1[p]
                );
                yv[p] = yn;
                out[p] = _mm512_cvtsd_f64(_mm512_permutexvar_pd(last, yn));
            }
            acc = sink(acc, out);
        }
        for p in 0..P {
            let (z0, z1) = (split(s0[p]), split(s1[p]));
            for l in 0..DEPTH {
                lanes[p].z[l] = [z0[l], z1[l]];
            }
            y[p] = split(yv[p]);
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Filter, Weighting};

    fn signal(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) * 0.02 + (i as f64 * 0.11).sin())
            .collect()
    }

    #[test]
    fn any_chunking_gives_the_per_sample_numbers_bit_for_bit() {
        let x = signal(97);
        for w in Weighting::ALL {
            let mut f = Filter::new(w, 512.0).unwrap();
            let want: Vec<f64> = x.iter().map(|&v| f.step(v)).collect();
            let f0 = Filter::new(w, 512.0).unwrap();
            for chunk in 1..=2 * DEPTH + 1 {
                let mut lanes = [f0.lanes().unwrap(); 2];
                let mut got = Vec::new();
                for part in x.chunks(chunk) {
                    got = run(&mut lanes, part, got, |mut got, [a, b]| {
                        assert_eq!(a.to_bits(), b.to_bits());
                        got.push(a);
                        got
                    });
                }
                let bits = |v: &[f64]| v.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "{w}, chunks of {chunk}");
                let mut state = vec![[0.0; 2]; f0.sections().len()];
                lanes[0].store(&mut state);
                let mut end = f0.clone();
                x.iter().for_each(|&v| {
                    end.step(v);
                });
                let mut end_state = vec![[0.0; 2]; f0.sections().len()];
                end.lanes().unwrap().store(&mut end_state);
                assert_eq!(state, end_state, "{w}, chunks of {chunk}");
            }
        }
    }

    #[test]
    fn every_kernel_equals_the_portable_one() {
        let x = signal(500);
        let w = Filter::new(Weighting::Wk, 1000.0).unwrap().lanes().unwrap();
        let f = Filter::new(Weighting::Wf, 1000.0).unwrap().lanes().unwrap();
        let y0: [[f64; DEPTH]; 2] =
            std::array::from_fn(|p| std::array::from_fn(|m| (p * DEPTH + m) as f64 * 0.1));
        let push = &mut |mut v: Vec<[f64; 2]>, o| {
            v.push(o);
            v
        };
        let mut b = [w, f];
        let mut yb = y0;
        let out_b = portable(&mut b, &mut yb, &x, Vec::new(), push);
        for k in Kernel::ALL {
            // (a kernel this CPU lacks runs as the portable one)
            eprintln!(
                "{k:?}: {}",
                if k.available() {
                    "run"
                } else {
                    "not on this CPU"
                }
            );
            let mut a = [w, f];
            let mut ya = y0;
            let out_a = steady_on(k, &mut a, &mut ya, &x, Vec::new(), push);
            assert_eq!(out_a, out_b, "{k:?}");
            assert_eq!(ya, yb, "{k:?}");
            for p in 0..2 {
                assert_eq!(a[p].z, b[p].z, "{k:?}");
            }
        }
    }
}
