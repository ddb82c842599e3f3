//! Sixteen `f64` lanes, for the group loop of [`crate::blocks`]: plain arrays,
//! AVX2 (four registers) or AVX-512F (two), chosen at run time.
//!
//! The operations are exact IEEE additions and maxima of the same operands in
//! every form, so all three give the same bits. The SIMD forms are only used
//! inside functions compiled for their instruction set (see
//! `blocks::dilate_at`), where the intrinsics are inlined.

/// Lanes per vector.
pub(crate) const V: usize = 16;

/// [`V`] lanes of `f64`.
pub(crate) trait Lanes: Copy {
    /// All lanes `-inf`.
    fn neg_inf() -> Self;
    /// Lanes `z[0..V]`.
    fn load(z: &[f64; V]) -> Self;
    /// `max(self, z + g)` lane by lane (`z + g` rounded once, then the larger;
    /// no NaN ever reaches it).
    fn add_max(self, z: Self, g: f64) -> Self;
    /// The larger of the two, lane by lane.
    fn max(self, o: Self) -> Self;
    /// The smallest lane.
    fn lowest(self) -> f64;
    /// Writes the lanes.
    fn store(self, out: &mut [f64]);
}

#[inline(always)]
pub(crate) fn max(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

#[inline(always)]
pub(crate) fn min(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

impl Lanes for [f64; V] {
    #[inline(always)]
    fn neg_inf() -> Self {
        [f64::NEG_INFINITY; V]
    }
    #[inline(always)]
    fn load(z: &[f64; V]) -> Self {
        *z
    }
    #[inline(always)]
    fn add_max(self, z: Self, g: f64) -> Self {
        std::array::from_fn(|l| max(self[l], z[l] + g))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        std::array::from_fn(|l| max(self[l], o[l]))
    }
    #[inline(always)]
    fn lowest(self) -> f64 {
        let q: [f64; 8] = std::array::from_fn(|l| min(self[l], self[l + 8]));
        let q: [f64; 4] = std::array::from_fn(|l| min(q[l], q[l + 4]));
        min(min(q[0], q[2]), min(q[1], q[3]))
    }
    #[inline(always)]
    fn store(self, out: &mut [f64]) {
        out[..V].copy_from_slice(&self);
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod x86 {
    //! SAFETY (whole module): the values of these types are only made and
    //! used inside functions compiled with `target_feature` AVX2 resp.
    //! AVX-512F, which `blocks::dilate_at` calls only after
    //! `is_x86_feature_detected!` confirmed the feature; every load and store
    //! reads or writes exactly the `V` `f64` of a reference it was given.
    use std::arch::x86_64::*;

    use super::{Lanes, V};

    /// Four AVX registers.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx2([__m256d; 4]);

    impl Lanes for Avx2 {
        #[inline(always)]
        fn neg_inf() -> Self {
            // SAFETY: see the module.
            unsafe { Avx2([_mm256_set1_pd(f64::NEG_INFINITY); 4]) }
        }
        #[inline(always)]
        fn load(z: &[f64; V]) -> Self {
            let p = z.as_ptr();
            // SAFETY: see the module; p .. p + 16 is `z`.
            unsafe { Avx2(std::array::from_fn(|r| _mm256_loadu_pd(p.add(4 * r)))) }
        }
        #[inline(always)]
        fn add_max(self, z: Self, g: f64) -> Self {
            // SAFETY: see the module.
            unsafe {
                let g = _mm256_set1_pd(g);
                Avx2(std::array::from_fn(|r| {
                    _mm256_max_pd(self.0[r], _mm256_add_pd(z.0[r], g))
                }))
            }
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // SAFETY: see the module.
            unsafe { Avx2(std::array::from_fn(|r| _mm256_max_pd(self.0[r], o.0[r]))) }
        }
        #[inline(always)]
        fn lowest(self) -> f64 {
            // SAFETY: see the module.
            unsafe {
                let a = _mm256_min_pd(self.0[0], self.0[1]);
                let b = _mm256_min_pd(self.0[2], self.0[3]);
                let m = _mm256_min_pd(a, b);
                let m = _mm_min_pd(_mm256_castpd256_pd128(m), _mm256_extractf128_pd(m, 1));
                _mm_cvtsd_f64(_mm_min_sd(m, _mm_unpackhi_pd(m, m)))
            }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            let out: &mut [f64; V] = (&mut out[..V]).try_into().expect("V lanes");
            let p = out.as_mut_ptr();
            // SAFETY: see the module; p .. p + 16 is `out`.
            unsafe {
                for r in 0..4 {
                    _mm256_storeu_pd(p.add(4 * r), self.0[r]);
                }
            }
        }
    }

    /// Two AVX-512 registers.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx512([__m512d; 2]);

    impl Lanes for Avx512 {
        #[inline(always)]
        fn neg_inf() -> Self {
            // SAFETY: see the module.
            unsafe { Avx512([_mm512_set1_pd(f64::NEG_INFINITY); 2]) }
        }
        #[inline(always)]
        fn load(z: &[f64; V]) -> Self {
            let p = z.as_ptr();
            // SAFETY: see the module; p .. p + 16 is `z`.
            unsafe { Avx512([_mm512_loadu_pd(p), _mm512_loadu_pd(p.add(8))]) }
        }
        #[inline(always)]
        fn add_max(self, z: Self, g: f64) -> Self {
            // SAFETY: see the module.
            unsafe {
                let g = _mm512_set1_pd(g);
                Avx512([
                    _mm512_max_pd(self.0[0], _mm512_add_pd(z.0[0], g)),
                    _mm512_max_pd(self.0[1], _mm512_add_pd(z.0[1], g)),
                ])
            }
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // SAFETY: see the module.
            unsafe {
                Avx512([
                    _mm512_max_pd(self.0[0], o.0[0]),
                    _mm512_max_pd(self.0[1], o.0[1]),
                ])
            }
        }
        #[inline(always)]
        fn lowest(self) -> f64 {
            // SAFETY: see the module.
            unsafe { _mm512_reduce_min_pd(_mm512_min_pd(self.0[0], self.0[1])) }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            let out: &mut [f64; V] = (&mut out[..V]).try_into().expect("V lanes");
            let p = out.as_mut_ptr();
            // SAFETY: see the module; p .. p + 16 is `out`.
            unsafe {
                _mm512_storeu_pd(p, self.0[0]);
                _mm512_storeu_pd(p.add(8), self.0[1]);
            }
        }
    }
}
