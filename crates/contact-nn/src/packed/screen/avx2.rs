//! [`Screen::candidates`] in AVX2: the same integers (`vpmaddwd` is the
//! portable loop's two products and their sum, exact; the additions
//! exact), so the same candidates in the same order.
//!
//! **Soundness.** Every function here is compiled for AVX2 and called
//! only from [`Screen::argmax`] when its caller holds an AVX2
//! [`crate::simd::Isa`] (`contact_simd`'s contract: the processor runs
//! AVX2). Vectors are loaded by value from arrays of their size
//! (`[i16; 16]`, `[i32; 8]`, `[f64; 4]`: `transmute`, every bit pattern
//! a valid vector), not through pointers, so that the `ci` profile's
//! debug checks of pointer copies (`_mm256_loadu_si256` is one) stay out
//! of the loops: with them an estimate of the 12-30-252 net took 0.93 us
//! at load 1.2-1.9, without them 0.46 us at load 3.5-4.4
//! (`nice cargo bench --profile ci -p contact-nn --bench wide`).

use super::{LANES, MAX_OUT, MAX_PAIRS, R, Screen};
use std::arch::x86_64::*;
use std::mem::MaybeUninit;

impl Screen {
    /// Each candidate output, in index order, to `visit`; `None` where an
    /// `|h_j|` is over 1 or NaN.
    #[target_feature(enable = "avx2")]
    pub(super) fn candidates_avx2(&self, h: &[f64], visit: &mut impl FnMut(usize)) -> Option<()> {
        let r = hidden_pairs(self.n_hidden, h)?;
        // the upper ends, written for every vector below `nv` by the tiles
        // (which cover each vector once) before they are read
        let mut up = [const { MaybeUninit::<__m256i>::uninit() }; MAX_OUT / LANES];
        let mut lo = _mm256_set1_epi32(i32::MIN);
        let v = self.tiles::<{ super::super::GROUP }>(&r, 0, &mut up, &mut lo);
        let v = self.tiles::<4>(&r, v, &mut up, &mut lo);
        let v = self.tiles::<2>(&r, v, &mut up, &mut lo);
        let v = self.tiles::<1>(&r, v, &mut up, &mut lo);
        debug_assert_eq!(v, self.nv);
        // the largest lower end, in every lane, less one: `up > thr` is
        // `up >= lo` (every real lower end is above -2^30)
        let m = _mm_max_epi32(
            _mm256_castsi256_si128(lo),
            _mm256_extracti128_si256::<1>(lo),
        );
        let m = _mm_max_epi32(m, _mm_shuffle_epi32::<0b01_00_11_10>(m));
        let m = _mm_max_epi32(m, _mm_shuffle_epi32::<0b10_11_00_01>(m));
        let thr = _mm256_set1_epi32(_mm_cvtsi128_si32(m).saturating_sub(1));
        // eight vectors' hits a word, one branch a word (most words have
        // none)
        for (c, us) in up[..self.nv].chunks(8).enumerate() {
            let mut bits = 0u64;
            for (i, u) in us.iter().enumerate() {
                // SAFETY: written by the tiles (above)
                let u = unsafe { u.assume_init() };
                let hit = _mm256_cmpgt_epi32(u, thr);
                let m = _mm256_movemask_ps(_mm256_castsi256_ps(hit)) as u32;
                bits |= u64::from(m) << (8 * i);
            }
            // padding lanes are never candidates (their upper end is
            // -2^30); the mask keeps that from resting on it
            let left = self.n_out - c * 64;
            if left < 64 {
                bits &= (1 << left) - 1;
            }
            while bits != 0 {
                visit(c * 64 + bits.trailing_zeros() as usize);
                bits &= bits - 1;
            }
        }
        Some(())
    }

    /// The tiles of `T` vectors from vector `v` while `T` are left: sums,
    /// upper ends into `up`, lower ends maxed into `lo`; returns the first
    /// vector not done.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn tiles<const T: usize>(
        &self,
        r: &[i32; MAX_PAIRS],
        mut v: usize,
        up: &mut [MaybeUninit<__m256i>; MAX_OUT / LANES],
        lo: &mut __m256i,
    ) -> usize {
        let pairs = self.pairs;
        while v + T <= self.nv {
            let w = &self.w[v * pairs..(v + T) * pairs];
            let mut acc: [__m256i; T] = std::array::from_fn(|t| i32x8(self.bias[v + t]));
            for (wp, &rp) in w.chunks_exact(T).zip(&r[..pairs]) {
                let x = _mm256_set1_epi32(rp);
                for (a, wv) in acc.iter_mut().zip(wp) {
                    *a = _mm256_add_epi32(*a, _mm256_madd_epi16(i16x16(*wv), x));
                }
            }
            for (t, &a) in acc.iter().enumerate() {
                let e = i32x8(self.err[v + t]);
                *lo = _mm256_max_epi32(*lo, _mm256_sub_epi32(a, e));
                up[v + t].write(_mm256_add_epi32(a, e));
            }
            v += T;
        }
        v
    }
}

/// The hidden outputs as pairs of 16-bit integers `round(h_j R)`, a pair
/// a 32-bit lane (`None` where an `|h_j|` of the slice, padding included,
/// is over 1 or NaN): as [`Screen::hidden_pairs`], eight at a time.
#[target_feature(enable = "avx2")]
#[inline]
fn hidden_pairs(n_hidden: usize, h: &[f64]) -> Option<[i32; MAX_PAIRS]> {
    let one = _mm256_set1_pd(1.0);
    let sign = _mm256_set1_pd(-0.0);
    let scale = _mm256_set1_pd(R);
    let mut ok = _mm256_castsi256_pd(_mm256_set1_epi32(-1));
    let mut r = [0i32; MAX_PAIRS];
    for (i, c) in h.as_chunks::<4>().0.chunks_exact(2).enumerate() {
        let (a, b) = (f64x4(c[0]), f64x4(c[1]));
        // |h| <= 1, false for NaN
        ok = _mm256_and_pd(
            ok,
            _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_andnot_pd(sign, a), one),
        );
        ok = _mm256_and_pd(
            ok,
            _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_andnot_pd(sign, b), one),
        );
        if i * 8 < n_hidden {
            // exact products, rounded to the nearest (ties to even)
            // whatever the rounding mode, then exact conversions
            const NEAREST: i32 = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
            let ra = _mm256_cvttpd_epi32(_mm256_round_pd::<NEAREST>(_mm256_mul_pd(a, scale)));
            let rb = _mm256_cvttpd_epi32(_mm256_round_pd::<NEAREST>(_mm256_mul_pd(b, scale)));
            // SAFETY: `__m128i` is four `i32`, every bit pattern valid
            let pairs: [i32; 4] = unsafe { std::mem::transmute(_mm_packs_epi32(ra, rb)) };
            r[i * 4..i * 4 + 4].copy_from_slice(&pairs);
        }
    }
    (_mm256_movemask_pd(ok) == 0xF).then_some(r)
}

/// The vector of an array (a load, by value).
#[inline(always)]
fn i16x16(a: [i16; 16]) -> __m256i {
    // SAFETY: the same 32 bytes, every bit pattern a valid vector
    unsafe { std::mem::transmute(a) }
}

/// The vector of an array (a load, by value).
#[inline(always)]
fn i32x8(a: [i32; 8]) -> __m256i {
    // SAFETY: the same 32 bytes, every bit pattern a valid vector
    unsafe { std::mem::transmute(a) }
}

/// The vector of an array (a load, by value).
#[inline(always)]
fn f64x4(a: [f64; 4]) -> __m256d {
    // SAFETY: the same 32 bytes, every bit pattern a valid vector
    unsafe { std::mem::transmute(a) }
}
