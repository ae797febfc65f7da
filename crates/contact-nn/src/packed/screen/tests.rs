use super::super::tests::random_net;
use super::super::{LANES_H, PackedMlp};
use super::{LANES, LIMIT, MAX_OUT, R, R_SHIFT, Screen, plain_sum};
use crate::mlp::{Mlp, Shape};
use crate::simd::Isa;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The hidden outputs padded to whole blocks, as the pass hands them.
fn padded(h: &[f64]) -> Vec<f64> {
    let mut v = h.to_vec();
    v.resize(h.len().div_ceil(LANES_H) * LANES_H, 0.0);
    v
}

/// `Z_k` and `E_k` of every output (portable sums).
fn sums(screen: &Screen, h: &[f64]) -> (Vec<i64>, Vec<i64>) {
    let r = screen.hidden_pairs(&padded(h)).expect("|h| <= 1");
    let mut up = vec![[0i32; LANES]; MAX_OUT / LANES];
    screen.sums(&r, &mut up);
    let up = &up.as_flattened()[..screen.n_out];
    let e: Vec<i64> = screen.err.as_flattened()[..screen.n_out]
        .iter()
        .map(|&e| i64::from(e))
        .collect();
    let z = up.iter().zip(&e).map(|(&u, &e)| i64::from(u) - e).collect();
    (z, e)
}

/// The candidates, in order, on `isa` (`None`: sent back).
fn candidates(screen: &Screen, h: &[f64], isa: Isa) -> Option<Vec<usize>> {
    let mut c = Vec::new();
    let h = padded(h);
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        unsafe { screen.candidates_avx2(&h, &mut |k| c.push(k)) }?;
        return Some(c);
    }
    let _ = isa;
    screen.candidates(&h, &mut |k| c.push(k))?;
    Some(c)
}

/// Every `f64` sum is within its bound of the integer one, on random
/// hidden outputs and on the worst ones for an output (`h_j` the sign of
/// its weight's rounding, so every rounding error adds up); and the bound
/// is not loose: those worst cases reach half of it.
#[test]
fn every_sum_is_within_its_bound_and_the_worst_reach_half_of_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let mut worst = 0.0f64;
    for (n_in, n_hidden, n_out) in [(12, 30, 252), (12, 128, 500), (5, 5, 70), (3, 7, 9)] {
        let net = random_net(n_in, n_hidden, n_out, &mut rng);
        let (s, p) = (net.shape(), net.params());
        let screen = Screen::new(s, p).expect("a screen");
        let u = screen.unit;
        let scale = u * R;
        for i in 0..300 {
            let h: Vec<f64> = if i % 3 == 0 {
                let k = rng.random_range(0..n_out);
                (0..n_hidden)
                    .map(|j| {
                        let w = p[s.w2_at() + k * n_hidden + j];
                        let d = w - scale * (w / scale).round_ties_even();
                        if d < 0.0 { -1.0 } else { 1.0 }
                    })
                    .collect()
            } else {
                (0..n_hidden)
                    .map(|_| 2.0 * rng.random::<f64>() - 1.0)
                    .collect()
            };
            let (z, e) = sums(&screen, &h);
            for k in 0..n_out {
                let gap = (plain_sum(s, p, &h, k) - u * z[k] as f64).abs() / u;
                assert!(
                    gap <= e[k] as f64,
                    "{n_hidden}-{n_out} output {k}: {gap} > {}",
                    e[k]
                );
                worst = worst.max(gap / e[k] as f64);
            }
        }
    }
    assert!(
        worst > 0.5,
        "the bound is loose: the worst gap is {worst} of it"
    );
}

/// The packing's promise: no sum, lower or upper end leaves 32 bits, for
/// ordinary nets and for nets with one weight or bias far above the rest,
/// tiny weights, or a single output.
#[test]
fn every_sum_stays_within_32_bits() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut nets = vec![
        random_net(12, 30, 252, &mut rng),
        random_net(2, 1, 65, &mut rng),
        random_net(4, 128, 80, &mut rng),
    ];
    let mut big = random_net(12, 30, 100, &mut rng);
    let s = big.shape();
    big.params_mut()[s.w2_at() + 7] = 1e6;
    big.params_mut()[s.b2_at() + 3] = -3e7;
    nets.push(big);
    let mut tiny = random_net(6, 11, 90, &mut rng);
    let s = tiny.shape();
    for v in &mut tiny.params_mut()[s.w2_at()..] {
        *v *= 1e-200;
    }
    nets.push(tiny);
    for net in &nets {
        let (s, p) = (net.shape(), net.params());
        let screen = Screen::new(s, p).expect("a screen");
        for v in 0..screen.nv {
            for o in 0..LANES {
                if v * LANES + o >= s.n_out {
                    continue;
                }
                let q: i64 = (0..screen.pairs)
                    .map(|pp| {
                        let (t0, size) = super::group_of(screen.nv, v);
                        let wv = screen.w[t0 * screen.pairs + pp * size + (v - t0)];
                        i64::from(wv[2 * o]).abs() + i64::from(wv[2 * o + 1]).abs()
                    })
                    .sum();
                let total = i64::from(screen.bias[v][o]).abs()
                    + q * (1 << R_SHIFT)
                    + i64::from(screen.err[v][o]);
                assert!(total < LIMIT, "{s:?} output {}: {total}", v * LANES + o);
            }
        }
        for _ in 0..200 {
            let h: Vec<f64> = (0..s.n_hidden)
                .map(|_| [-1.0, 1.0, 2.0 * rng.random::<f64>() - 1.0][rng.random_range(0..3)])
                .collect();
            let (z, e) = sums(&screen, &h);
            for k in 0..s.n_out {
                let gap = (plain_sum(s, p, &h, k) / screen.unit - z[k] as f64).abs();
                assert!(gap <= e[k] as f64, "{s:?} output {k}");
            }
        }
    }
}

/// The AVX2 sums give the portable candidates, in the same order, on
/// every instruction set the processor has.
#[test]
fn every_instruction_set_gives_the_same_candidates() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for (n_hidden, n_out) in [(30, 252), (30, 206), (7, 65), (128, 301), (1, 4096)] {
        let net = random_net(12, n_hidden, n_out, &mut rng);
        let screen = Screen::new(net.shape(), net.params()).expect("a screen");
        for i in 0..300 {
            let mut h: Vec<f64> = (0..n_hidden)
                .map(|_| 2.0 * rng.random::<f64>() - 1.0)
                .collect();
            if i % 50 == 0 {
                h[0] = f64::NAN;
            }
            if i % 50 == 1 {
                h[n_hidden - 1] = 1.0 + f64::EPSILON;
            }
            let want = candidates(&screen, &h, Isa::baseline());
            assert_eq!(want.is_none(), i % 50 < 2);
            for isa in Isa::available() {
                assert_eq!(candidates(&screen, &h, isa), want, "{isa:?}");
            }
        }
    }
}

/// Outputs tied exactly (rows copied) or apart by one unit in the last
/// place of a weight or of a bias: several candidates, summed in `f64`,
/// and the first largest wins as in the `f64` pass, on every instruction
/// set.
#[test]
fn ties_and_near_ties_go_the_f64_passs_way() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut net = random_net(12, 30, 252, &mut rng);
    let s = net.shape();
    let p = net.params_mut();
    let row = |k: usize| s.w2_at() + k * s.n_hidden..s.w2_at() + (k + 1) * s.n_hidden;
    // outputs 3 and 200 the same as 100; 150, 151 and 250 one ulp apart
    for (from, to) in [(100, 3), (100, 200), (150, 151), (150, 250)] {
        p.copy_within(row(from), row(to).start);
        p[s.b2_at() + to] = p[s.b2_at() + from];
    }
    let j = row(151).start + 4;
    p[j] = f64::from_bits(p[j].to_bits() + 1);
    // those outputs the largest: a large bias over the others'
    for k in [3, 100, 200, 150, 151, 250] {
        p[s.b2_at() + k] += 10.0;
    }
    let b = s.b2_at() + 250;
    p[b] = f64::from_bits(p[b].to_bits() + 1);
    let packed = PackedMlp::new(&net).expect("packs");
    let screen = packed.screen.as_ref().expect("a screen");
    let mut seen = std::collections::BTreeSet::new();
    let mut several = 0;
    for _ in 0..4000 {
        let x: Vec<f64> = (0..12).map(|_| 2.0 * rng.random::<f64>() - 1.0).collect();
        let want = packed.argmax_f64(&x);
        let hs = super::super::hidden(&packed, &x);
        let h = hs[..packed.hb].as_flattened();
        for isa in Isa::available() {
            let got = screen.argmax(s, &packed.plain, h, isa.has_avx2());
            assert_eq!(got, Some(want), "{isa:?}");
        }
        let c = candidates(screen, &h[..s.n_hidden], Isa::detect()).expect("finite");
        assert!(c.contains(&want));
        several += usize::from(c.len() > 1);
        seen.insert(want);
    }
    // the ties were met: 3 wins over 100 and 200; 150, 151 and 250 each won
    assert!(
        seen.contains(&3) && !seen.contains(&100) && !seen.contains(&200),
        "{seen:?}"
    );
    for k in [150, 151, 250] {
        assert!(seen.contains(&k), "{k} never won: {seen:?}");
    }
    assert!(several > 1000, "{several} samples with several candidates");
}

/// Nets the screen cannot place get none and decide in `f64`.
#[test]
fn unplaceable_nets_get_no_screen() {
    let shape = Shape {
        n_in: 2,
        n_hidden: 3,
        n_out: 70,
    };
    let zero = Mlp::zeros(shape, crate::OutputKind::Linear).expect("a net");
    assert_eq!(Screen::new(shape, zero.params()), None, "all zero");
    let mut huge = zero.clone();
    huge.params_mut()[shape.b2_at()] = f64::MAX / 2.0;
    assert_eq!(Screen::new(shape, huge.params()), None, "too large");
    let mut nan = zero;
    nan.params_mut()[shape.w2_at() + 5] = f64::NAN;
    assert_eq!(Screen::new(shape, nan.params()), None, "not finite");
    let packed = PackedMlp::new(&nan).expect("packs");
    assert!(packed.screen.is_none());
    assert_eq!(packed.argmax(&[0.1, 0.2]), packed.argmax_f64(&[0.1, 0.2]));
}

/// The bound is tight enough to pay: on Nguyen-Widrow 12-30-252 nets
/// and inputs uniform in [-1, 1] (the wide bench's), at most 5% of the
/// samples have more than one candidate (measured 1.9-2.4% of 30,000, printed with
/// `--nocapture`).
#[test]
fn most_samples_have_a_single_candidate() {
    for seed in [1u64, 2, 3] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let net = random_net(12, 30, 252, &mut rng);
        let packed = PackedMlp::new(&net).expect("packs");
        let screen = packed.screen.as_ref().expect("a screen");
        let rows = 30_000;
        let mut several = 0;
        for _ in 0..rows {
            let x: Vec<f64> = (0..12).map(|_| 2.0 * rng.random::<f64>() - 1.0).collect();
            let hs = super::super::hidden(&packed, &x);
            let h = &hs[..packed.hb].as_flattened()[..30];
            several += usize::from(candidates(screen, h, Isa::detect()).expect("finite").len() > 1);
        }
        let share = several as f64 / rows as f64;
        eprintln!(
            "seed {seed}: {:.2}% of samples with several candidates",
            100.0 * share
        );
        assert!(share < 0.05, "seed {seed}: {share}");
    }
}
