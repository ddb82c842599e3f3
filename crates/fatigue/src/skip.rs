//! The run scan of the class path: how many leading samples lie in
//! `[lo, hi)`, read in vectors (AVX-512F or AVX2 where the CPU has them,
//! chosen once by `is_x86_feature_detected`; a portable loop elsewhere).
//! A NaN is never inside (its comparisons are false), nor ±inf unless a
//! bound is infinite; the three kernels give the same count.

/// A run-scan kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// Plain scalar code, eight samples a step.
    Portable,
    /// Four samples to a 256-bit vector, sixteen a step (x86-64 with AVX2).
    Avx2,
    /// Eight samples to a 512-bit vector, thirty-two a step (AVX-512F).
    Avx512,
}

impl Kernel {
    /// Every kernel.
    #[cfg(test)]
    pub(crate) const ALL: [Kernel; 3] = [Kernel::Portable, Kernel::Avx2, Kernel::Avx512];

    /// Whether this CPU runs the kernel.
    pub(crate) fn available(self) -> bool {
        match self {
            Kernel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The fastest kernel this CPU runs.
    pub(crate) fn best() -> Kernel {
        [Kernel::Avx512, Kernel::Avx2]
            .into_iter()
            .find(|k| k.available())
            .unwrap_or(Kernel::Portable)
    }
}

/// The number of leading samples `a` of `x` with `lo <= a < hi`, by `kernel`
/// (the portable one if this CPU lacks it).
#[allow(unsafe_code)]
#[inline]
pub(crate) fn run_inside(kernel: Kernel, x: &[f64], lo: f64, hi: f64) -> usize {
    #[cfg(target_arch = "x86_64")]
    match kernel {
        Kernel::Avx512 if kernel.available() => {
            // SAFETY: the CPU has AVX-512F (`available` on the line above),
            // the one requirement of this `#[target_feature]` function.
            return unsafe { avx512::run_inside(x, lo, hi) };
        }
        Kernel::Avx2 if kernel.available() => {
            // SAFETY: the CPU has AVX2 (`available` on the line above), the
            // one requirement of this `#[target_feature]` function.
            return unsafe { avx2::run_inside(x, lo, hi) };
        }
        _ => {}
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = kernel;
    portable(x, lo, hi)
}

/// The scalar tail (and the reference): the first sample outside.
#[inline]
fn tail(x: &[f64], done: usize, lo: f64, hi: f64) -> usize {
    done + x[done..]
        .iter()
        .position(|&a| !(lo <= a && a < hi))
        .unwrap_or(x.len() - done)
}

/// [`run_inside`] in plain code: eight samples tested without a branch, one
/// branch per eight.
fn portable(x: &[f64], lo: f64, hi: f64) -> usize {
    let mut done = 0;
    for c in x.chunks_exact(8) {
        let out = c.iter().fold(false, |o, &a| o | !(lo <= a && a < hi));
        if out {
            break;
        }
        done += 8;
    }
    tail(x, done, lo, hi)
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx2 {
    use std::arch::x86_64::*;

    /// [`super::portable`] sixteen samples a step in four vectors.
    #[target_feature(enable = "avx2")]
    pub(super) fn run_inside(x: &[f64], lo: f64, hi: f64) -> usize {
        let (l, h) = (_mm256_set1_pd(lo), _mm256_set1_pd(hi));
        let mut done = 0;
        for c in x.chunks_exact(16) {
            let inside = |k: usize| {
                // SAFETY: `c` has 16 values, `k + 4 <= 16`: the load reads
                // within it (unaligned loads allowed).
                let a = unsafe { _mm256_loadu_pd(c.as_ptr().add(k)) };
                _mm256_and_pd(
                    _mm256_cmp_pd::<_CMP_GE_OQ>(a, l),
                    _mm256_cmp_pd::<_CMP_LT_OQ>(a, h),
                )
            };
            let all = _mm256_and_pd(
                _mm256_and_pd(inside(0), inside(4)),
                _mm256_and_pd(inside(8), inside(12)),
            );
            if _mm256_movemask_pd(all) != 0b1111 {
                break;
            }
            done += 16;
        }
        super::tail(x, done, lo, hi)
    }
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx512 {
    use std::arch::x86_64::*;

    /// [`super::portable`] thirty-two samples a step in four vectors.
    #[target_feature(enable = "avx512f")]
    pub(super) fn run_inside(x: &[f64], lo: f64, hi: f64) -> usize {
        let (l, h) = (_mm512_set1_pd(lo), _mm512_set1_pd(hi));
        let mut done = 0;
        for c in x.chunks_exact(32) {
            let inside = |k: usize| {
                // SAFETY: `c` has 32 values, `k + 8 <= 32`: the load reads
                // within it (unaligned loads allowed).
                let a = unsafe { _mm512_loadu_pd(c.as_ptr().add(k)) };
                _mm512_cmp_pd_mask::<_CMP_GE_OQ>(a, l) & _mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, h)
            };
            if inside(0) & inside(8) & inside(16) & inside(24) != 0xFF {
                break;
            }
            done += 32;
        }
        super::tail(x, done, lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![
            8 => -3.0f64..3.0,
            1 => Just(f64::NAN),
            1 => prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(-0.0), Just(0.0), Just(1.0)],
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Every kernel this CPU runs counts what the definition counts.
        #[test]
        fn kernels_count_the_definition(
            x in prop::collection::vec(value(), 0..120),
            lo in prop_oneof![Just(f64::NEG_INFINITY), -4.0f64..1.0, Just(0.0)],
            hi in prop_oneof![Just(f64::INFINITY), 0.0f64..4.0, Just(1.0)],
        ) {
            let want = x.iter().position(|&a| !(lo <= a && a < hi)).unwrap_or(x.len());
            for k in Kernel::ALL {
                for from in 0..x.len().min(5) {
                    let w = x[from..].iter().position(|&a| !(lo <= a && a < hi)).unwrap_or(x.len() - from);
                    prop_assert_eq!(run_inside(k, &x[from..], lo, hi), w, "{:?} from {}", k, from);
                }
                prop_assert_eq!(run_inside(k, &x, lo, hi), want, "{:?}", k);
            }
        }
    }

    /// Long runs (the vector loops, not only the tails), with the first
    /// sample outside at every position.
    #[test]
    fn long_runs_stop_at_the_first_outside() {
        for k in Kernel::ALL {
            for bad in 0..100 {
                let mut x = vec![0.5; 100];
                x[bad] = if bad % 3 == 0 { f64::NAN } else { 1.0 };
                assert_eq!(run_inside(k, &x, 0.0, 1.0), bad, "{k:?}");
            }
            assert_eq!(run_inside(k, &[0.5; 100], 0.0, 1.0), 100);
        }
    }
}
