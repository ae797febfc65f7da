//! A fast, accurate hyperbolic tangent, and `exp` for `x <= 0`, without
//! libm.
//!
//! glibc's `tanh` costs about 16 ns a call on these machines, which would be
//! most of a 6-15-9 forward pass. Both functions here are branch-free (the
//! clamps compile to selects), inline, and vectorize in a loop:
//!
//! * [`tanh`], the net's: `x P(x^2) / Q(x^2)` with `P`, `Q` of degree 6
//!   (Estrin-evaluated), fitted on `|x| <= 13` by `tools/fit_tanh.py`
//!   (Lawson-weighted least squares, near minimax), and exactly `±1` beyond,
//!   where `1 - tanh(13) = 1e-11`. Measured against `f64::tanh` over the
//!   whole real line (see the tests): absolute error below `2.5e-11`,
//!   relative error below `1.1e-10`, `tanh(-x) = -tanh(x)` exactly. One
//!   division and about 30 operations, half the latency of the exp-based
//!   form.
//! * [`tanh_precise`]: `sign(x) * (-m / (2 + m))` with `m = expm1(-2|x|)`,
//!   `expm1` by Cody-Waite range reduction `y = k ln 2 + r`,
//!   `|r| <= ln 2 / 2`, an Estrin-evaluated Taylor polynomial of degree 13
//!   and `expm1(y) = 2^k expm1(r) + (2^k - 1)`: absolute error below
//!   `4e-16`, relative below `1e-15` (the net needs no better than `1e-7`,
//!   so it uses the faster one).
//! * [`exp_nonpositive`]: the same reduction, for the softmax.
//!
//! NaN passes through all of them unchanged (it fails every comparison).

use crate::simd::{Isa, Vector};

// Rational tanh on |x| <= RC (tools/fit_tanh.py 13).
const RC: f64 = 13.0;
const P0: f64 = 0.99999999989918;
const P1: f64 = 0.14429149272336633;
const P2: f64 = 0.0048832165616702885;
const P3: f64 = 5.582875419553624e-05;
const P4: f64 = 2.2429548005023917e-07;
const P5: f64 = 2.5944847727431965e-10;
const P6: f64 = 3.772754615611644e-14;
const Q1: f64 = 0.47762482559852487;
const Q2: f64 = 0.030758159032245398;
const Q3: f64 = 0.0005934919094010906;
const Q4: f64 = 4.056614188768795e-06;
const Q5: f64 = 9.144611200737963e-09;
const Q6: f64 = 4.5747868939331875e-12;

/// `|x|` beyond which `tanh(x)` is `±1` in `f64` (`1 - tanh(20) ≈ 8.5e-18`).
const CLAMP: f64 = 20.0;
/// `1.5 * 2^52`: adding and subtracting it rounds to the nearest integer.
const SHIFTER: f64 = 6_755_399_441_055_744.0;
/// `ln 2` split so that `k * LN2_HI` is exact for `|k| < 2^20` (fdlibm).
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

// Taylor coefficients 1/n! of expm1(r) = r (C1 + C2 r + ... + C13 r^12).
const C1: f64 = 1.0;
const C2: f64 = 1.0 / 2.0;
const C3: f64 = 1.0 / 6.0;
const C4: f64 = 1.0 / 24.0;
const C5: f64 = 1.0 / 120.0;
const C6: f64 = 1.0 / 720.0;
const C7: f64 = 1.0 / 5_040.0;
const C8: f64 = 1.0 / 40_320.0;
const C9: f64 = 1.0 / 362_880.0;
const C10: f64 = 1.0 / 3_628_800.0;
const C11: f64 = 1.0 / 39_916_800.0;
const C12: f64 = 1.0 / 479_001_600.0;
const C13: f64 = 1.0 / 6_227_020_800.0;

/// `(2^k, expm1(r))` with `y = k ln 2 + r`, `|r| <= ln 2 / 2`, for
/// `y` in `[-1000, 0]` (NaN gives `(1, NaN)`).
#[inline(always)]
fn reduce(y: f64) -> (f64, f64) {
    let t = y * std::f64::consts::LOG2_E + SHIFTER;
    let kf = t - SHIFTER;
    let r = (y - kf * LN2_HI) - kf * LN2_LO;
    // Estrin's scheme for q(r) = C1 + C2 r + ... + C13 r^12.
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a0 = C1 + C2 * r;
    let a1 = C3 + C4 * r;
    let a2 = C5 + C6 * r;
    let a3 = C7 + C8 * r;
    let a4 = C9 + C10 * r;
    let a5 = C11 + C12 * r;
    let b0 = a0 + a1 * r2;
    let b1 = a2 + a3 * r2;
    let b2 = a4 + a5 * r2;
    let d0 = b0 + b1 * r4;
    let d1 = b2 + C13 * r4;
    let q = d0 + d1 * r8;
    // 2^k for k in [-1010, 0], from the bits of t = 1.5 2^52 + k, whose low
    // bits hold k: integer add and shift only, so a loop of these
    // vectorizes (a NaN t gives some finite scale, harmless: r is NaN).
    let scale = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    (scale, r * q)
}

/// The hyperbolic tangent of `x`, to within `2.5e-11` absolute (`1.1e-10`
/// relative) of `f64::tanh`; NaN in, NaN out; `±1` exactly for `|x| > 13`.
#[inline(always)]
pub fn tanh(x: f64) -> f64 {
    let a0 = x.abs();
    // NaN > RC is false: NaN passes through.
    let a = if a0 > RC { RC } else { a0 };
    let u = a * a;
    let u2 = u * u;
    let u4 = u2 * u2;
    let p = (P0 + P1 * u) + (P2 + P3 * u) * u2 + ((P4 + P5 * u) + P6 * u2) * u4;
    let q = (1.0 + Q1 * u) + (Q2 + Q3 * u) * u2 + ((Q4 + Q5 * u) + Q6 * u2) * u4;
    let t = a * p / q;
    let t = if a0 > RC { 1.0 } else { t };
    t.copysign(x)
}

/// [`tanh`] of every lane of `x`: the same bits lane by lane. The clamp
/// of `|x|` to 13 is left out: it only changes lanes with `|x| > 13`,
/// which the select sets to 1 afterwards, and NaN lanes stay NaN either
/// way; the `t` before the sign is `+0` or positive (or a NaN with a clear
/// sign bit, from `|x|`), so [`Vector::or_sign`] is `copysign`.
#[inline(always)]
pub(crate) fn tanh_v<V: Vector>(x: V) -> V {
    let s = V::splat;
    let a = x.abs();
    let u = a.mul(a);
    let u2 = u.mul(u);
    let u4 = u2.mul(u2);
    let p = s(P0)
        .add(s(P1).mul(u))
        .add(s(P2).add(s(P3).mul(u)).mul(u2))
        .add(s(P4).add(s(P5).mul(u)).add(s(P6).mul(u2)).mul(u4));
    let q = s(1.0)
        .add(s(Q1).mul(u))
        .add(s(Q2).add(s(Q3).mul(u)).mul(u2))
        .add(s(Q4).add(s(Q5).mul(u)).add(s(Q6).mul(u2)).mul(u4));
    let t = a.mul(p).div(q);
    V::select(a.gt(s(RC)), s(1.0), t).or_sign(x)
}

/// The hyperbolic tangent of `x`, to within `4e-16` absolute (`1e-15`
/// relative) of `f64::tanh`, exp-based (see the module docs); NaN in, NaN
/// out; `±inf` give `±1`.
#[inline(always)]
pub fn tanh_precise(x: f64) -> f64 {
    let a = x.abs();
    // NaN > CLAMP is false: NaN passes through.
    let a = if a > CLAMP { CLAMP } else { a };
    let (scale, p) = reduce(-2.0 * a);
    let m = scale * p + (scale - 1.0); // expm1(-2a), in (-1, 0]
    let t = -m / (2.0 + m);
    t.copysign(x)
}

/// `exp(y)` for `y <= 0` (softmax after the max shift), within `1e-14`
/// relative of `f64::exp` down to `y = -700`; below that (where the true
/// value is under `1e-304`) it returns `exp(-700)`. NaN in, NaN out; a
/// positive `y` is treated as 0.
#[inline(always)]
pub fn exp_nonpositive(y: f64) -> f64 {
    // clamp keeps NaN
    let y = y.clamp(-700.0, 0.0);
    let (scale, p) = reduce(y);
    scale * p + scale
}

/// `tanh` of every element, in place, on the widest instruction set the
/// processor has: [`tanh_in_place_on`] with [`Isa::detect`], a
/// convenience of the public API that detects at each call (the crate's
/// own code holds a token and calls `tanh_in_place_on`).
#[inline]
pub fn tanh_in_place(v: &mut [f64]) {
    tanh_in_place_on(Isa::detect(), v);
}

/// `tanh` of every element, in place; four at a time with AVX2 where
/// `isa` has it (the same bits either way).
#[inline]
pub fn tanh_in_place_on(isa: Isa, v: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        unsafe { tanh_in_place_avx2(v) };
        return;
    }
    tanh_in_place_impl(v);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn tanh_in_place_avx2(v: &mut [f64]) {
    tanh_in_place_impl(v);
}

#[inline(always)]
fn tanh_in_place_impl(v: &mut [f64]) {
    for x in v {
        *x = tanh(*x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn check(x: f64, worst_abs: &mut f64, worst_rel: &mut f64) {
        let want = x.tanh();
        let got = tanh_precise(x);
        let abs = (got - want).abs();
        assert!(
            abs < 4e-16,
            "tanh({x:e}) = {got:e}, want {want:e}, abs error {abs:e}"
        );
        if want != 0.0 {
            let rel = abs / want.abs();
            assert!(
                rel < 1e-15,
                "tanh({x:e}) = {got:e}, want {want:e}, rel error {rel:e}"
            );
            *worst_rel = worst_rel.max(rel);
        }
        *worst_abs = worst_abs.max(abs);
    }

    /// The net's rational tanh against std's.
    fn check_fast(x: f64, worst_abs: &mut f64, worst_rel: &mut f64) {
        let want = x.tanh();
        let got = tanh(x);
        let abs = (got - want).abs();
        assert!(
            abs < 2.5e-11,
            "tanh({x:e}) = {got:e}, want {want:e}, abs error {abs:e}"
        );
        if want != 0.0 {
            let rel = abs / want.abs();
            assert!(
                rel < 1.1e-10,
                "tanh({x:e}) = {got:e}, want {want:e}, rel error {rel:e}"
            );
            *worst_rel = worst_rel.max(rel);
        }
        assert_eq!(
            tanh(-x).to_bits(),
            (-got).to_bits(),
            "odd symmetry at {x:e}"
        );
        assert!(got.abs() <= 1.0);
        *worst_abs = worst_abs.max(abs);
    }

    #[test]
    fn rational_tanh_is_within_its_bound_everywhere() {
        let (mut wa, mut wr) = (0.0f64, 0.0f64);
        for i in -300_000..=300_000 {
            check_fast(i as f64 * 1e-4, &mut wa, &mut wr);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..200_000 {
            let u: f64 = rng.random();
            let x = 10f64.powf(-300.0 + 303.0 * u);
            check_fast(if rng.random::<bool>() { x } else { -x }, &mut wa, &mut wr);
        }
        for x in [
            5e-324,
            f64::MIN_POSITIVE,
            1e-8,
            12.999,
            13.0,
            13.0001,
            19.0,
            1e300,
            f64::MAX,
            f64::INFINITY,
        ] {
            check_fast(x, &mut wa, &mut wr);
        }
        assert!(wa < 2.5e-11 && wr < 1.1e-10, "worst abs {wa:e}, rel {wr:e}");
        assert_eq!(tanh(14.0), 1.0);
        assert_eq!(tanh(f64::NEG_INFINITY), -1.0);
        assert_eq!(tanh(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn matches_std_tanh_on_a_dense_grid() {
        let (mut wa, mut wr) = (0.0f64, 0.0f64);
        // step 1e-4 over [-25, 25]: through every range-reduction interval
        for i in -250_000..=250_000 {
            check(i as f64 * 1e-4, &mut wa, &mut wr);
        }
        assert!(wa < 4e-16 && wr < 1e-15, "worst abs {wa:e}, rel {wr:e}");
        eprintln!("worst abs {wa:e}, rel {wr:e}");
    }

    #[test]
    fn matches_std_tanh_on_random_and_tiny_inputs() {
        let (mut wa, mut wr) = (0.0f64, 0.0f64);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..200_000 {
            let u: f64 = rng.random();
            // log-uniform magnitudes from 1e-300 to 1e3, random sign
            let x = 10f64.powf(-300.0 + 303.0 * u);
            let x = if rng.random::<bool>() { x } else { -x };
            check(x, &mut wa, &mut wr);
        }
        for x in [
            f64::MIN_POSITIVE,
            5e-324,
            1e-20,
            1e-8,
            0.17,
            0.1733,
            0.35,
            0.3466,
        ] {
            check(x, &mut wa, &mut wr);
            check(-x, &mut wa, &mut wr);
        }
    }

    #[test]
    fn saturates_for_large_inputs_and_keeps_signs() {
        for x in [19.0, 20.0, 20.5, 40.0, 1e3, 1e300, f64::MAX, f64::INFINITY] {
            assert_eq!(tanh_precise(x), 1.0, "tanh({x:e})");
            assert_eq!(tanh_precise(-x), -1.0, "tanh(-{x:e})");
        }
        assert_eq!(tanh_precise(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(tanh_precise(-0.0).to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn exp_matches_std_exp_for_nonpositive_inputs() {
        for i in 0..=700_000 {
            let y = -(i as f64) * 1e-3;
            let (got, want) = (exp_nonpositive(y), y.exp());
            assert!(
                (got - want).abs() <= 1e-14 * want,
                "exp({y}) = {got:e}, want {want:e}"
            );
        }
        assert_eq!(exp_nonpositive(0.0), 1.0);
        assert_eq!(exp_nonpositive(3.0), 1.0);
        assert!(exp_nonpositive(-1e9) > 0.0 && exp_nonpositive(-1e9) < 1e-300);
        assert!(exp_nonpositive(f64::NAN).is_nan());
    }

    #[test]
    fn ln2_split_is_fdlibms() {
        assert_eq!(LN2_HI.to_bits(), 0x3fe6_2e42_fee0_0000);
        assert_eq!(LN2_LO.to_bits(), 0x3dea_39ef_3579_3c76);
    }

    #[test]
    fn every_instruction_set_gives_the_baseline_bits() {
        let xs: Vec<f64> = (-4000..4000)
            .map(|i| i as f64 * 0.0061)
            .chain([f64::NAN, f64::INFINITY, -0.0])
            .collect();
        let mut a = xs.clone();
        tanh_in_place_impl(&mut a);
        for isa in Isa::available() {
            let mut b = xs.clone();
            tanh_in_place_on(isa, &mut b);
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.to_bits(), y.to_bits(), "{isa:?}");
            }
        }
    }

    /// `tanh_v` over `v` in vectors of `V`.
    #[inline(always)]
    fn tanh_v_all<V: Vector>(v: &mut [f64]) {
        for c in v.chunks_exact_mut(V::LANES) {
            tanh_v(V::load(c)).store(c);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn tanh_v_avx2(v: &mut [f64]) {
        tanh_v_all::<crate::simd::Avx2>(v);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn tanh_v_avx512(v: &mut [f64]) {
        tanh_v_all::<crate::simd::Avx512>(v);
    }

    /// The vector `tanh` of the batch pass gives the scalar one's bits on
    /// every instruction set the processor has, over a dense grid, random
    /// magnitudes from 1e-300 to 1e300 and the special values (NaN stays
    /// NaN).
    #[test]
    fn vector_tanh_is_the_scalar_one_bit_for_bit() {
        use crate::simd::IsaKind;
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut xs: Vec<f64> = (-200_000..200_000).map(|i| i as f64 * 1e-4).collect();
        for _ in 0..100_000 {
            let m = 10f64.powf(-300.0 + 600.0 * rng.random::<f64>());
            xs.push(if rng.random::<bool>() { m } else { -m });
        }
        xs.extend([
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            f64::MIN_POSITIVE,
            12.999_999_999,
            13.0,
            -13.0,
            13.000_000_001,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
        ]);
        xs.resize(xs.len().next_multiple_of(8), 0.5);
        let want: Vec<f64> = xs.iter().map(|&x| tanh(x)).collect();
        for isa in Isa::available() {
            let mut v = xs.clone();
            match isa.kind() {
                IsaKind::Baseline => tanh_v_all::<crate::simd::Portable>(&mut v),
                // SAFETY: an `Isa` of kind AVX2 exists only where the
                // processor runs it (`contact_simd`'s contract).
                #[cfg(target_arch = "x86_64")]
                IsaKind::Avx2 => unsafe { tanh_v_avx2(&mut v) },
                // SAFETY: as above, for AVX-512F.
                #[cfg(target_arch = "x86_64")]
                IsaKind::Avx512 => unsafe { tanh_v_avx512(&mut v) },
            }
            for ((x, g), w) in xs.iter().zip(&v).zip(&want) {
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "{isa:?}: tanh({x:e}) = {g:e}, scalar {w:e}"
                );
            }
        }
    }

    #[test]
    fn nan_passes_through() {
        assert!(tanh(f64::NAN).is_nan());
        assert!(tanh(-f64::NAN).is_nan());
        assert!(tanh_precise(f64::NAN).is_nan());
        let mut v = [f64::NAN, 0.5];
        tanh_in_place(&mut v);
        assert!(v[0].is_nan());
        assert!((v[1] - 0.5f64.tanh()).abs() < 2.5e-11);
    }
}
