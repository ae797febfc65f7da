//! The competitive layer of a wide net screened in 16-bit integers: the
//! same decision as the `f64` pass, from a quarter of its bytes.
//!
//! A net of hundreds of outputs spends its one-sample time in the output
//! layer: the 12-30-252 net's `f64` output weights are 60 KB, more than
//! the first-level cache, and the `f64` pass streams them from the second
//! level (profiled: 73% of its 1.12 us, the competitive layer's scalar
//! loop 18%, the hidden layer 9%). Here each output weight is a 16-bit
//! integer `q_kj = round(w_kj / s)` on one scale `s = 2^e` for the whole
//! layer (15 KB for that net, which stays in the first-level cache), each
//! hidden output `h_j` (the `f64` pass's own bits) an integer
//! `r_j = round(h_j R)`, `R = 2^13`, and each bias `B_k = round(b_k / u)`
//! in units `u = s / R`, so that `Z_k = B_k + sum_j q_kj r_j` is an exact
//! 32-bit integer sum (AVX2's `vpmaddwd`: eight outputs and two hidden
//! neurons an instruction) on one scale for every output. With
//! `D_k = sum_j |w_kj - s q_kj|`, `Q_k = sum_j |q_kj|`,
//! `A_k = |b_k| + sum_j |w_kj|`, `n` the hidden neurons and every
//! `|h_j| <= 1` (checked at each sample: a NaN or larger value sends the
//! sample to the `f64` pass), the sum `y_k` that the `f64` pass computes
//! (bias first, then the terms in index order, each product rounded once)
//! satisfies
//!
//! ```text
//! |y_k - u Z_k| <= u/2 + D_k + u Q_k / 2 + gamma_(n+1) A_k <= u E_k
//! ```
//!
//! (bias rounding; weight rounding times `|h_j| <= 1`; `|q_kj| u R` times
//! the hidden rounding `1 / (2R)`; the `f64` sum's own error), with the
//! integer `E_k` rounded up from that at packing, with a margin. So the
//! largest `y_m` has `Z_m + E_m >= Z_k - E_k` for every `k`: the outputs
//! whose upper end reaches the largest lower end are the candidates, and
//! every output tied at the largest `y` is one. One candidate is the
//! answer; several are summed again in `f64` exactly as the pass sums
//! them and the first largest wins, the pass's own index (ties included).
//!
//! The scale is the smallest power of two with `A_k / u <= 2^28` for
//! every `k` and every `|q_kj| <= 32767`; packing checks that
//! `|B_k| + R Q_k + E_k < 2^30` for every output, so no sum, lower or
//! upper end leaves 32 bits (a net it cannot place so, with non-finite or
//! far too large or small weights, gets no screen and decides in `f64`).

use super::{LANES_H, MAX_OUT, group_of};
use crate::mlp::Shape;

/// Outputs per 32-bit integer vector.
pub(super) const LANES: usize = 8;
/// `log2 R`: the hidden outputs' scale.
const R_SHIFT: i32 = 13;
/// The hidden outputs' scale `R`.
const R: f64 = (1u32 << R_SHIFT) as f64;
/// Bound on every `|B_k| + R Q_k + E_k` (so also on `|Z_k| + E_k`).
const LIMIT: i64 = 1 << 30;
/// The bias of padding lanes: below every real lower end, never a
/// candidate.
const PAD: i32 = -(1 << 30);

/// The output layer in 16-bit integers with its bounds (see the module
/// docs).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Screen {
    n_hidden: usize,
    /// Pairs of hidden neurons (`vpmaddwd` takes two a lane).
    pairs: usize,
    n_out: usize,
    /// Vectors of [`LANES`] outputs.
    nv: usize,
    /// Per tile of vectors (the tiles of [`group_of`], in order),
    /// `[pair][vector of the tile]`: lanes `2o, 2o + 1` hold output `o`'s
    /// weights of hidden neurons `2p, 2p + 1`.
    w: Vec<[i16; 2 * LANES]>,
    /// `B_k` per vector ([`PAD`] in padding lanes).
    bias: Vec<[i32; LANES]>,
    /// `E_k` per vector (0 in padding lanes).
    err: Vec<[i32; LANES]>,
    /// The unit `u` of the integers (for the tests of the bound).
    #[cfg_attr(not(test), allow(dead_code))]
    unit: f64,
}

/// `gamma_m = m 2^-53 / (1 - m 2^-53)`.
fn gamma(m: usize) -> f64 {
    let mu = m as f64 * (f64::EPSILON / 2.0);
    mu / (1.0 - mu)
}

/// `2^e` for `e` in the normal range.
fn pow2(e: i32) -> f64 {
    f64::from_bits(((e + 1023) as u64) << 52)
}

impl Screen {
    /// The screen of the output layer of the plain parameters `p` of shape
    /// `s`; `None` where its weights cannot be placed on one scale within
    /// 32 bits (see the module docs).
    pub(super) fn new(s: Shape, p: &[f64]) -> Option<Screen> {
        let (n, n_out) = (s.n_hidden, s.n_out);
        if n_out > MAX_OUT || n == 0 || n_out == 0 {
            return None;
        }
        let row = |k: usize| &p[s.w2_at() + k * n..s.w2_at() + (k + 1) * n];
        let b = &p[s.b2_at()..s.b2_at() + n_out];
        // the output weights and biases (the end of the parameters)
        if !p[s.w2_at()..].iter().all(|v| v.is_finite()) {
            return None;
        }
        let a = |k: usize| b[k].abs() + row(k).iter().map(|v| v.abs()).sum::<f64>();
        let a_max = (0..n_out).map(a).fold(0.0f64, f64::max);
        if !(a_max > 0.0 && a_max.is_finite()) {
            return None;
        }
        let w_max = (0..n_out)
            .flat_map(|k| row(k).iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        // the smallest e with A_max / u <= 2^28 and w_max / s <= 32767,
        // then larger while a bound check fails
        let mut e = (a_max.log2().ceil() as i32 + R_SHIFT - 28).max(-1000 + R_SHIFT);
        while e <= 1000 && (w_max > 32767.0 * pow2(e) || a_max > pow2(e - R_SHIFT + 28)) {
            e += 1;
        }
        loop {
            if e > 1000 {
                return None;
            }
            if let Some(screen) = Self::at_scale(s, p, e) {
                return Some(screen);
            }
            e += 1;
        }
    }

    /// The screen on the scale `s = 2^e`, if every sum stays within
    /// [`LIMIT`].
    fn at_scale(s: Shape, p: &[f64], e: i32) -> Option<Screen> {
        let (n, n_out) = (s.n_hidden, s.n_out);
        let (scale, unit) = (pow2(e), pow2(e - R_SHIFT));
        let pairs = n.div_ceil(2);
        let nv = n_out.div_ceil(LANES);
        let mut w = vec![[0i16; 2 * LANES]; nv * pairs];
        let mut bias = vec![[PAD; LANES]; nv];
        let mut err = vec![[0i32; LANES]; nv];
        let g = gamma(n + 1);
        for k in 0..n_out {
            let (v, o) = (k / LANES, k % LANES);
            let (t0, size) = group_of(nv, v);
            let row = &p[s.w2_at() + k * n..s.w2_at() + (k + 1) * n];
            let (mut d, mut qs, mut a) = (0.0f64, 0i64, 0.0f64);
            for (j, &wkj) in row.iter().enumerate() {
                let q = (wkj / scale).round_ties_even();
                if q.abs() > 32767.0 {
                    return None;
                }
                w[t0 * pairs + j / 2 * size + (v - t0)][2 * o + j % 2] = q as i16;
                d += (wkj - scale * q).abs();
                qs += q.abs() as i64;
                a += wkj.abs();
            }
            let bk = p[s.b2_at() + k];
            let bq = (bk / unit).round_ties_even();
            a += bk.abs();
            // in units u, rounded up with room to spare: the sums of `d`
            // and `a` above are themselves rounded (relative 1e-14 at
            // most), and products below f64's normal range round
            // absolutely (far below one unit)
            let bound = 0.5 + d / unit + 0.5 * qs as f64 + g * a / unit;
            let ek = (bound * (1.0 + 1e-9)).ceil() + 2.0;
            let total = bq.abs() + qs as f64 * R + ek;
            if total >= LIMIT as f64 {
                return None;
            }
            bias[v][o] = bq as i32;
            err[v][o] = ek as i32;
        }
        Some(Screen {
            n_hidden: n,
            pairs,
            n_out,
            nv,
            w,
            bias,
            err,
            unit,
        })
    }

    /// The first largest output (as the `f64` pass decides) for the hidden
    /// outputs `h` (the `f64` pass's own values, in its blocks: a multiple
    /// of [`LANES_H`] values, padding included) of a net whose plain
    /// parameters are `p` (shape `s`); `None` where an `|h_j|` is over 1
    /// or NaN (the caller runs the `f64` pass, whose padding terms turn
    /// every output NaN where a padding lane is).
    ///
    /// `avx2`: the sums in AVX2, which only a caller holding an AVX2
    /// [`crate::simd::Isa`] may ask for (the same integers as the portable
    /// loops).
    #[inline(always)]
    pub(super) fn argmax(&self, s: Shape, p: &[f64], h: &[f64], avx2: bool) -> Option<usize> {
        let mut first = None;
        let mut best: Option<(usize, f64)> = None;
        // the candidates come in index order: the first is the answer
        // unless a second comes, and then each is summed in f64
        let mut visit = |k: usize| match (first, best) {
            (None, _) => first = Some(k),
            (Some(k0), b) => {
                let (bk, bv) = b.unwrap_or_else(|| (k0, plain_sum(s, p, h, k0)));
                let y = plain_sum(s, p, h, k);
                best = Some(if y > bv { (k, y) } else { (bk, bv) });
            }
        };
        #[cfg(target_arch = "x86_64")]
        let done = if avx2 {
            // SAFETY: the caller holds an AVX2 `Isa` (the processor runs
            // AVX2: `contact_simd`'s contract)
            unsafe { self.candidates_avx2(h, &mut visit) }
        } else {
            self.candidates(h, &mut visit)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let done = {
            let _ = avx2;
            self.candidates(h, &mut visit)
        };
        done?;
        best.map(|(k, _)| k).or(first)
    }

    /// The hidden outputs as pairs of 16-bit integers `r_j = round(h_j R)`
    /// (`None` where an `|h_j|` of the whole slice, padding included, is
    /// over 1 or NaN).
    #[inline(always)]
    fn hidden_pairs(&self, h: &[f64]) -> Option<[[i16; 2]; MAX_PAIRS]> {
        if !h.iter().all(|v| v.abs() <= 1.0) {
            return None;
        }
        let mut r = [[0i16; 2]; MAX_PAIRS];
        for (j, &hj) in h[..self.n_hidden].iter().enumerate() {
            // |h_j R| <= 2^13: exact, and the integer fits
            r[j / 2][j % 2] = (hj * R).round_ties_even() as i16;
        }
        Some(r)
    }

    /// The integer sums `Z_k`, their upper ends into `up` (one per
    /// vector) and the largest lower end, portable.
    #[inline(always)]
    fn sums(&self, r: &[[i16; 2]; MAX_PAIRS], up: &mut [[i32; LANES]]) -> i32 {
        let mut lo = i32::MIN;
        let mut v = 0;
        while v < self.nv {
            let (t0, size) = group_of(self.nv, v);
            let w = &self.w[t0 * self.pairs..(t0 + size) * self.pairs];
            let mut acc = [[0i32; LANES]; super::GROUP];
            acc[..size].copy_from_slice(&self.bias[t0..t0 + size]);
            for (wp, rp) in w.chunks_exact(size).zip(r) {
                for (a, wv) in acc.iter_mut().zip(wp) {
                    for (o, x) in a.iter_mut().enumerate() {
                        // no wrap: every partial sum is within LIMIT
                        let t = i32::from(wv[2 * o]) * i32::from(rp[0])
                            + i32::from(wv[2 * o + 1]) * i32::from(rp[1]);
                        *x += t;
                    }
                }
            }
            for (t, a) in acc[..size].iter().enumerate() {
                for (o, &z) in a.iter().enumerate() {
                    let ek = self.err[t0 + t][o];
                    lo = lo.max(z - ek);
                    up[t0 + t][o] = z + ek;
                }
            }
            v += size;
        }
        lo
    }

    /// Each candidate output, in index order, to `visit`; `None` where an
    /// `|h_j|` is over 1 or NaN. Portable.
    fn candidates(&self, h: &[f64], visit: &mut impl FnMut(usize)) -> Option<()> {
        let r = self.hidden_pairs(h)?;
        let mut up = [[0i32; LANES]; MAX_OUT / LANES];
        let lo = self.sums(&r, &mut up);
        for (k, &u) in up.as_flattened()[..self.n_out].iter().enumerate() {
            if u >= lo {
                visit(k);
            }
        }
        Some(())
    }
}

/// Most pairs of hidden neurons.
const MAX_PAIRS: usize = super::MAX_PACKED_HIDDEN / 2;

/// Output `k`'s sum as the `f64` pass computes it: bias first, then the
/// hidden terms in index order (the padding terms it adds after them are
/// `+0`, which changes no comparison).
#[inline(always)]
fn plain_sum(s: Shape, p: &[f64], h: &[f64], k: usize) -> f64 {
    let row = &p[s.w2_at() + k * s.n_hidden..s.w2_at() + (k + 1) * s.n_hidden];
    let mut y = p[s.b2_at() + k];
    for (w, hj) in row.iter().zip(h) {
        y += w * hj;
    }
    y
}

#[cfg(target_arch = "x86_64")]
mod avx2;

// the AVX2 pass reads the hidden outputs eight at a time
const _: () = assert!(LANES_H.is_multiple_of(8));

#[cfg(test)]
mod tests;
