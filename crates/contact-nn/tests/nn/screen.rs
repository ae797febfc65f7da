//! The screened competitive layer of wide nets (`PackedMlp::argmax`, more
//! than `SCREEN_OVER` outputs) decides as the `f64` pass
//! (`PackedMlp::argmax_f64`) and as the plain net on every input: random
//! nets of several shapes, inputs in the scaled range, far outside it
//! (the hidden layer saturated), with huge, NaN and infinite values, one
//! at a time and in batches; trained-like nets whose largest outputs are
//! close (rows copied and nudged by one unit in the last place).

use contact_nn::init::{InitConfig, init_net};
use contact_nn::packed::{PackedMlp, SCREEN_OVER};
use contact_nn::{Mlp, OutputKind, Shape};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn net(n_in: usize, n_hidden: usize, n_out: usize, rng: &mut ChaCha8Rng) -> Mlp {
    let shape = Shape {
        n_in,
        n_hidden,
        n_out,
    };
    init_net(
        shape,
        OutputKind::Softmax,
        &vec![true; n_in],
        &InitConfig { output_range: 1.0 },
        rng,
    )
    .unwrap()
}

/// An input: mostly in [-1, 1], some far out, some with a huge, NaN or
/// infinite value.
fn input(n_in: usize, i: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let scale = match i % 20 {
        0 => 50.0,
        1 => 1e300,
        _ => 1.0,
    };
    let mut x: Vec<f64> = (0..n_in)
        .map(|_| scale * (2.0 * rng.random::<f64>() - 1.0))
        .collect();
    if i % 20 == 2 {
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        x[rng.random_range(0..n_in)] = bad[rng.random_range(0..3)];
    }
    x
}

#[test]
fn screened_decisions_are_the_f64_ones_on_every_input() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for (n_in, n_hidden, n_out) in [
        (12, 30, 252),
        (12, 30, 206),
        (12, 30, 1404),
        (6, 15, SCREEN_OVER + 1),
        (3, 128, 300),
        (1, 1, 97),
        (12, 31, 4096),
    ] {
        let plain = net(n_in, n_hidden, n_out, &mut rng);
        let packed = PackedMlp::new(&plain).unwrap();
        let mut z = vec![0.0; n_out];
        let rows = if n_out > 1000 { 300 } else { 2000 };
        let mut xs = Vec::new();
        for i in 0..rows {
            let x = input(n_in, i, &mut rng);
            let want = packed.argmax_f64(&x);
            assert_eq!(
                packed.argmax(&x),
                want,
                "{n_in}-{n_hidden}-{n_out}, input {i}"
            );
            if x.iter().all(|v| v.is_finite()) && i % 20 != 1 {
                assert_eq!(plain.argmax(&x, &mut z), want, "{n_in}-{n_hidden}-{n_out}");
            }
            xs.extend(x);
        }
        let mut idx = vec![usize::MAX; rows];
        packed.argmax_batch(&xs, &mut idx);
        for (r, &k) in idx.iter().enumerate() {
            assert_eq!(k, packed.argmax_f64(&xs[r * n_in..(r + 1) * n_in]));
        }
    }
}

/// A net whose largest outputs are close or tied: the first largest wins,
/// as in the `f64` pass, and the nudged rows each win somewhere.
#[test]
fn close_and_tied_outputs_are_decided_as_in_f64() {
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    let mut plain = net(12, 30, 252, &mut rng);
    let s = plain.shape();
    let p = plain.params_mut();
    let row = |k: usize| s.w2_at() + k * s.n_hidden..s.w2_at() + (k + 1) * s.n_hidden;
    for (from, to) in [(10, 5), (10, 240), (77, 78)] {
        p.copy_within(row(from), row(to).start);
        p[s.b2_at() + to] = p[s.b2_at() + from];
    }
    for k in [5, 10, 240, 77, 78] {
        p[s.b2_at() + k] += 8.0;
    }
    // 78 one ulp above 77 in a weight: either may win
    let j = row(78).start + 29;
    p[j] = f64::from_bits(p[j].to_bits() + 1);
    let packed = PackedMlp::new(&plain).unwrap();
    let mut z = vec![0.0; 252];
    let mut won = std::collections::BTreeSet::new();
    for _ in 0..5000 {
        let x: Vec<f64> = (0..12).map(|_| 2.0 * rng.random::<f64>() - 1.0).collect();
        let want = plain.argmax(&x, &mut z);
        assert_eq!(packed.argmax(&x), want);
        assert_eq!(packed.argmax_f64(&x), want);
        won.insert(want);
    }
    assert!(
        won.contains(&5) && !won.contains(&10) && !won.contains(&240),
        "{won:?}"
    );
    assert!(won.contains(&77) && won.contains(&78), "{won:?}");
}

/// The heavy check (`--ignored`): 10^6 inputs of the bench's 12-30-252
/// net shape (Nguyen-Widrow weights, inputs uniform in [-1, 1], the 2%
/// or so with several candidates among them), a tenth of them far out:
/// every screened decision is the `f64` pass's.
#[test]
#[ignore = "heavy: 10^6 decisions of a 12-30-252 net, both passes"]
fn a_million_screened_decisions_are_the_f64_ones() {
    let mut rng = ChaCha8Rng::seed_from_u64(33);
    let packed = PackedMlp::new(&net(12, 30, 252, &mut rng)).unwrap();
    let mut x = [0.0; 12];
    for i in 0..1_000_000 {
        let scale = if i % 10 == 0 { 20.0 } else { 1.0 };
        for v in &mut x {
            *v = scale * (2.0 * rng.random::<f64>() - 1.0);
        }
        assert_eq!(packed.argmax(&x), packed.argmax_f64(&x), "input {i}: {x:?}");
    }
}
