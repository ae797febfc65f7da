//! The dot products of the backward pass: several at once that share
//! their first operand, each with exactly the bits of
//! [`crate::mlp::dot`]: [`ACC`] lane accumulators over the whole chunks of
//! `ACC` values (lane `l` adds terms `l, l + ACC, ...` in order), added up
//! pairwise in [`crate::mlp::reduce`]'s order, then the left-over terms
//! one by one; no fused multiply-add. Plain code, and hand-written AVX2
//! and AVX-512 (the compiler's own vectorization of these packs across
//! the rows instead of along them, and spills).

use super::kernel::chunk;
use crate::mlp::ACC;

/// How the backward pass computes several dot products that share their
/// first operand: `dots(y, rows)` is `[dot(y, rows[0]), ...]`, each with
/// exactly the bits of [`crate::mlp::dot`] (with `y` first), every row at
/// least `y.len()` long; `TILE` rows at a time.
pub(super) trait Dots {
    /// Rows per call (at most 6).
    const TILE: usize;
    /// The dot products.
    fn dots<const KN: usize>(y: &[f64], rows: [&[f64]; KN]) -> [f64; KN];
}

/// One [`crate::mlp::dot`] per row (what the compiler makes of it).
pub(super) struct PlainDots;

impl Dots for PlainDots {
    const TILE: usize = 4;
    #[inline(always)]
    fn dots<const KN: usize>(y: &[f64], rows: [&[f64]; KN]) -> [f64; KN] {
        rows.map(|r| crate::mlp::dot(y, &r[..y.len()]))
    }
}

/// The AVX2 dot products of [`avx2`]. Only used inside the AVX2 kernels,
/// which run only where the processor has AVX2.
#[cfg(target_arch = "x86_64")]
pub(super) struct Avx2Dots;

#[cfg(target_arch = "x86_64")]
impl Dots for Avx2Dots {
    const TILE: usize = 3;
    #[inline(always)]
    fn dots<const KN: usize>(y: &[f64], rows: [&[f64]; KN]) -> [f64; KN] {
        // SAFETY: only reached from the AVX2 kernels, which run only on an
        // `Isa` of kind AVX2, proof that the processor runs it
        // (`contact_simd`'s contract).
        unsafe { avx2::dots(y, rows) }
    }
}

/// The AVX-512 dot products of [`avx512`]. Only used inside the AVX-512
/// kernels, which run only where the processor has AVX-512F.
#[cfg(target_arch = "x86_64")]
pub(super) struct Avx512Dots;

#[cfg(target_arch = "x86_64")]
impl Dots for Avx512Dots {
    const TILE: usize = 6;
    #[inline(always)]
    fn dots<const KN: usize>(y: &[f64], rows: [&[f64]; KN]) -> [f64; KN] {
        // SAFETY: only reached from the AVX-512 kernels, which run only on
        // an `Isa` of kind AVX-512 (`contact_simd`'s contract).
        unsafe { avx512::dots(y, rows) }
    }
}

/// Hand-written AVX2 for the dot products, where the compiler's
/// vectorizer goes wrong (it packs across the rows instead of along them
/// and spills). Plain multiplies and adds in the order of
/// [`crate::mlp::dot`]: the same bits.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{ACC, chunk};
    use crate::mlp::reduce;
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd,
    };

    /// `[dot(y, rows[q])]`, the [`ACC`] lane accumulators as four vectors
    /// of four.
    #[target_feature(enable = "avx2")]
    #[inline]
    #[allow(clippy::needless_range_loop)] // lanes and rows, indexed alike
    pub(super) fn dots<const KN: usize>(y: &[f64], rows: [&[f64]; KN]) -> [f64; KN] {
        let n = y.len();
        let nf = n / ACC * ACC;
        let rows = rows.map(|r| &r[..n]);
        let mut acc = [[_mm256_setzero_pd(); 4]; KN];
        let mut c = 0;
        while c < nf {
            let yc = chunk(y, c);
            for v in 0..4 {
                // SAFETY: `yc` has ACC = 16 values, so 4 from 4 v on are in it.
                let yv = unsafe { _mm256_loadu_pd(yc.as_ptr().add(4 * v)) };
                for q in 0..KN {
                    let rc = chunk(rows[q], c);
                    // SAFETY: as above, in `rc`.
                    let rv = unsafe { _mm256_loadu_pd(rc.as_ptr().add(4 * v)) };
                    acc[q][v] = _mm256_add_pd(acc[q][v], _mm256_mul_pd(yv, rv));
                }
            }
            c += ACC;
        }
        let mut out = [0.0; KN];
        for q in 0..KN {
            let mut lanes = [0.0f64; ACC];
            for (v, a) in acc[q].iter().enumerate() {
                let at: &mut [f64; 4] = (&mut lanes[4 * v..4 * v + 4]).try_into().expect("4 lanes");
                store(at, *a);
            }
            let mut s = reduce(lanes);
            for t in nf..n {
                s += y[t] * rows[q][t];
            }
            out[q] = s;
        }
        out
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn store(at: &mut [f64; 4], v: __m256d) {
        // SAFETY: `at` holds 4 values.
        unsafe { _mm256_storeu_pd(at.as_mut_ptr(), v) }
    }
}

/// Hand-written AVX-512 for the dot products: the [`ACC`] = 16 lane
/// accumulators as two vectors of eight, and the pairwise reduction of
/// [`crate::mlp::reduce`] in registers, in its order: lanes `l + 8` onto
/// lanes `l`, then `l + 4` onto `l`, then `(0 + 2) + (1 + 3)`.
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::{ACC, chunk};
    use std::arch::x86_64::*;

    const _: () = assert!(ACC == 16);

    /// `[dot(y, rows[q])]`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    #[allow(clippy::needless_range_loop)] // halves and rows, indexed alike
    pub(super) fn dots<const KN: usize>(y: &[f64], rows: [&[f64]; KN]) -> [f64; KN] {
        let n = y.len();
        let nf = n / ACC * ACC;
        let rows = rows.map(|r| &r[..n]);
        let mut acc = [[_mm512_setzero_pd(); 2]; KN];
        let mut c = 0;
        while c < nf {
            let yc = chunk(y, c);
            // SAFETY: `yc` has ACC = 16 values, so 8 from 0 and from 8.
            let yv = unsafe {
                [
                    _mm512_loadu_pd(yc.as_ptr()),
                    _mm512_loadu_pd(yc.as_ptr().add(8)),
                ]
            };
            for q in 0..KN {
                let rc = chunk(rows[q], c);
                for v in 0..2 {
                    // SAFETY: as above, in `rc`.
                    let rv = unsafe { _mm512_loadu_pd(rc.as_ptr().add(8 * v)) };
                    acc[q][v] = _mm512_add_pd(acc[q][v], _mm512_mul_pd(yv[v], rv));
                }
            }
            c += ACC;
        }
        let mut out = [0.0; KN];
        for q in 0..KN {
            // h[l] = acc[l] + acc[l + 8]
            let h = _mm512_add_pd(acc[q][0], acc[q][1]);
            // q[l] = h[l] + h[l + 4]
            let qv = _mm256_add_pd(_mm512_castpd512_pd256(h), _mm512_extractf64x4_pd::<1>(h));
            // (q0 + q2), (q1 + q3)
            let p = _mm_add_pd(_mm256_castpd256_pd128(qv), _mm256_extractf128_pd::<1>(qv));
            // (q0 + q2) + (q1 + q3)
            let mut s = _mm_cvtsd_f64(_mm_add_sd(p, _mm_unpackhi_pd(p, p)));
            for t in nf..n {
                s += y[t] * rows[q][t];
            }
            out[q] = s;
        }
        out
    }
}

/// Add `dot(y, rows(q))` into `out(q)` for `q` in `0..n`, `D::TILE` at a
/// time.
#[inline(always)]
pub(super) fn add_dots<'a, D: Dots>(
    y: &[f64],
    n: usize,
    rows: impl Fn(usize) -> &'a [f64],
    mut out: impl FnMut(usize, f64),
) {
    let mut q0 = 0;
    while q0 < n {
        let kn = D::TILE.min(n - q0);
        let r = |q: usize| rows(q0 + q);
        let mut put = |v: &[f64]| {
            for (q, &x) in v.iter().enumerate() {
                out(q0 + q, x);
            }
        };
        match kn {
            6 => put(&D::dots(y, [r(0), r(1), r(2), r(3), r(4), r(5)])),
            5 => put(&D::dots(y, [r(0), r(1), r(2), r(3), r(4)])),
            4 => put(&D::dots(y, [r(0), r(1), r(2), r(3)])),
            3 => put(&D::dots(y, [r(0), r(1), r(2)])),
            2 => put(&D::dots(y, [r(0), r(1)])),
            _ => put(&D::dots(y, [r(0)])),
        }
        q0 += kn;
    }
}
