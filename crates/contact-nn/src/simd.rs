//! Vectors of `f64` lanes for the batch kernels: one trait, [`Vector`],
//! with an AVX-512 implementation (8 lanes), an AVX2 one (4 lanes) and a
//! portable one (4 lanes in an array, which the compiler vectorizes for
//! whatever the build targets), so that each kernel is written once.
//!
//! Every operation is the IEEE operation of one lane, correctly rounded,
//! never fused (no multiply-add): a kernel gives the same bits on each
//! implementation and the same bits as the scalar code it mirrors.
//!
//! **Soundness of the intrinsics.** The AVX-512 and AVX2 types are
//! `pub(crate)` but only ever used inside functions compiled with
//! `#[target_feature(enable = ...)]` for their instruction set, and those
//! functions are only called on a [`contact_simd::Isa`] of that kind (see
//! each kernel's dispatch), whose existence proves the processor runs it
//! (the safety contract of `contact_simd`). Their operations are
//! `#[inline(always)]` so that they are compiled inside those functions.

pub(crate) use contact_simd::{Isa, IsaKind};

/// A vector of `LANES` `f64` values (see the module docs).
pub(crate) trait Vector: Copy {
    /// Lanes.
    const LANES: usize;
    /// A lane-wise condition.
    type Mask: Copy;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// `LANES` values from `s[..LANES]`.
    ///
    /// # Panics
    /// If `s` is shorter than `LANES` (a programming error).
    fn load(s: &[f64]) -> Self;
    /// Into `s[..LANES]`.
    ///
    /// # Panics
    /// If `s` is shorter than `LANES` (a programming error).
    fn store(self, s: &mut [f64]);
    /// `self + o`.
    fn add(self, o: Self) -> Self;
    /// `self - o`.
    fn sub(self, o: Self) -> Self;
    /// `self * o`.
    fn mul(self, o: Self) -> Self;
    /// `self / o`.
    fn div(self, o: Self) -> Self;
    /// `|self|` (the sign bit cleared).
    fn abs(self) -> Self;
    /// `self | (sign bit of s)`: `copysign(self, s)` for a `self` whose
    /// sign bit is clear.
    fn or_sign(self, s: Self) -> Self;
    /// `self > o` (false when either is NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// `if m { a } else { b }`, lane by lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

/// The portable vector: four lanes in an array.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Portable([f64; 4]);

impl Vector for Portable {
    const LANES: usize = 4;
    type Mask = [bool; 4];
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Portable([v; 4])
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        Portable(s[..4].try_into().expect("four lanes"))
    }
    #[inline(always)]
    fn store(self, s: &mut [f64]) {
        s[..4].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Portable(std::array::from_fn(|l| self.0[l] + o.0[l]))
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Portable(std::array::from_fn(|l| self.0[l] - o.0[l]))
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Portable(std::array::from_fn(|l| self.0[l] * o.0[l]))
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Portable(std::array::from_fn(|l| self.0[l] / o.0[l]))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Portable(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn or_sign(self, s: Self) -> Self {
        const SIGN: u64 = 1 << 63;
        Portable(std::array::from_fn(|l| {
            f64::from_bits(self.0[l].to_bits() | (s.0[l].to_bits() & SIGN))
        }))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> [bool; 4] {
        std::array::from_fn(|l| self.0[l] > o.0[l])
    }
    #[inline(always)]
    fn select(m: [bool; 4], a: Self, b: Self) -> Self {
        Portable(std::array::from_fn(|l| if m[l] { a.0[l] } else { b.0[l] }))
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Vector;
    use std::arch::x86_64::*;

    /// Four lanes in an AVX2 register. Only used in functions compiled
    /// for AVX2 (or AVX-512F, which implies it) and run on an `Isa` that
    /// has AVX2.
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct Avx2(__m256d);

    // SAFETY (every `unsafe` block of this impl): the intrinsics need AVX
    // or AVX2, and these methods are inlined only into functions compiled
    // with AVX2 enabled that run only on an `Isa` that has AVX2 (see the
    // module docs); the loads and stores are bounds-checked on the slice
    // just before.
    impl Vector for Avx2 {
        const LANES: usize = 4;
        type Mask = __m256d;
        #[inline(always)]
        fn splat(v: f64) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_set1_pd(v) })
        }
        #[inline(always)]
        fn load(s: &[f64]) -> Self {
            let s = &s[..4];
            // SAFETY: AVX2 is present (argument above the impl); `s` has the 4 values read.
            Avx2(unsafe { _mm256_loadu_pd(s.as_ptr()) })
        }
        #[inline(always)]
        fn store(self, s: &mut [f64]) {
            let s = &mut s[..4];
            // SAFETY: AVX2 is present (argument above the impl); `s` has the 4 values written.
            unsafe { _mm256_storeu_pd(s.as_mut_ptr(), self.0) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_add_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_sub_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_mul_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn div(self, o: Self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_div_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn or_sign(self, s: Self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_or_pd(self.0, _mm256_and_pd(s.0, _mm256_set1_pd(-0.0))) })
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __m256d {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn select(m: __m256d, a: Self, b: Self) -> Self {
            // SAFETY: AVX2 is present (argument above the impl); no memory access.
            Avx2(unsafe { _mm256_blendv_pd(b.0, a.0, m) })
        }
    }

    /// Eight lanes in an AVX-512 register. Only used in functions compiled
    /// for AVX-512F and run on an `Isa` of that kind.
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct Avx512(__m512d);

    // SAFETY (every `unsafe` block of this impl): the intrinsics need
    // AVX-512F, and these methods are inlined only into functions compiled
    // with it that run only on an `Isa` of kind AVX-512 (see the module
    // docs); the loads and stores are bounds-checked on the slice just
    // before.
    impl Vector for Avx512 {
        const LANES: usize = 8;
        type Mask = __mmask8;
        #[inline(always)]
        fn splat(v: f64) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_set1_pd(v) })
        }
        #[inline(always)]
        fn load(s: &[f64]) -> Self {
            let s = &s[..8];
            // SAFETY: AVX-512F is present (argument above the impl); `s` has the 8 values read.
            Avx512(unsafe { _mm512_loadu_pd(s.as_ptr()) })
        }
        #[inline(always)]
        fn store(self, s: &mut [f64]) {
            let s = &mut s[..8];
            // SAFETY: AVX-512F is present (argument above the impl); `s` has the 8 values written.
            unsafe { _mm512_storeu_pd(s.as_mut_ptr(), self.0) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_add_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_sub_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_mul_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn div(self, o: Self) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_div_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_abs_pd(self.0) })
        }
        #[inline(always)]
        fn or_sign(self, s: Self) -> Self {
            // bit by bit: self | (s & sign), as one ternary-logic op: with
            // A = self, B = s, C = the sign mask, the truth table of
            // A | (B & C) over (A, B, C) = 7 ... 0 is 1111_1000 = 0xF8
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            unsafe {
                let sign = _mm512_set1_epi64(i64::MIN);
                let r = _mm512_ternarylogic_epi64::<0xF8>(
                    _mm512_castpd_si512(self.0),
                    _mm512_castpd_si512(s.0),
                    sign,
                );
                Avx512(_mm512_castsi512_pd(r))
            }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __mmask8 {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn select(m: __mmask8, a: Self, b: Self) -> Self {
            // SAFETY: AVX-512F is present (argument above the impl); no memory access.
            Avx512(unsafe { _mm512_mask_blend_pd(m, b.0, a.0) })
        }
    }
}
