//! A copy of a trained net laid out for one-sample speed: the estimation
//! hot path.
//!
//! Hidden neurons are padded to blocks of [`LANES_H`] (zero weights, zero
//! bias: `tanh(0) = 0` adds exactly nothing) and outputs to chunks of
//! [`LANES_O`], with the weights stored in the order the loops read them,
//! so every inner loop has a fixed trip count and compiles to a few vector
//! registers: per block, `n_in` broadcast multiply-adds into the hidden
//! accumulators, one vectorized `tanh` over them, and per output chunk one
//! multiply-add per hidden neuron. AVX2 code runs where the processor has
//! it (detected once, by [`PackedMlp::new`], and kept with the net). The
//! sums run in the same order as [`Mlp::logits`] and the training
//! kernel (bias first, then terms in index order; no fused multiply-add),
//! so all three give the same bits.

mod batch;

pub use batch::{BLOCK_ROWS, InputMap, MAX_IN};
pub(crate) use batch::{Decisions, run};

use crate::mlp::{Mlp, OutputKind, Shape, softmax_in_place};
use crate::simd::Isa;
use crate::tanh::tanh;

/// Hidden neurons per block.
pub const LANES_H: usize = 16;
/// Outputs per chunk.
pub const LANES_O: usize = 4;
/// Most outputs a packed net may have.
pub const MAX_OUT: usize = 64;

/// A net packed for fast one-sample evaluation (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct PackedMlp {
    shape: Shape,
    output: OutputKind,
    /// Hidden blocks.
    hb: usize,
    /// Output chunks.
    ob: usize,
    /// `[block][input][LANES_H]`.
    w1: Vec<[f64; LANES_H]>,
    /// `[block]`.
    b1: Vec<[f64; LANES_H]>,
    /// `[chunk][block * LANES_H + lane]`.
    w2: Vec<[f64; LANES_O]>,
    /// `[chunk]`.
    b2: Vec<[f64; LANES_O]>,
    /// The plain parameter vector (layout of [`Mlp`]), for the batch pass.
    plain: Vec<f64>,
    /// The instruction set both passes run on, detected by [`Self::new`].
    isa: Isa,
}

/// A net too wide in its outputs to pack.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("a packed net has at most {MAX_OUT} outputs, this one has {0}")]
pub struct TooManyOutputs(pub usize);

impl PackedMlp {
    /// Pack `net`, for the widest instruction set the processor has
    /// (detected here, once).
    pub fn new(net: &Mlp) -> Result<PackedMlp, TooManyOutputs> {
        let s = net.shape();
        if s.n_out > MAX_OUT {
            return Err(TooManyOutputs(s.n_out));
        }
        let p = net.params();
        let hb = s.n_hidden.div_ceil(LANES_H);
        let ob = s.n_out.div_ceil(LANES_O);
        let mut w1 = vec![[0.0; LANES_H]; hb * s.n_in];
        let mut b1 = vec![[0.0; LANES_H]; hb];
        let mut w2 = vec![[0.0; LANES_O]; ob * hb * LANES_H];
        let mut b2 = vec![[0.0; LANES_O]; ob];
        for j in 0..s.n_hidden {
            let (blk, lane) = (j / LANES_H, j % LANES_H);
            for i in 0..s.n_in {
                w1[blk * s.n_in + i][lane] = p[j * s.n_in + i];
            }
            b1[blk][lane] = p[s.b1_at() + j];
        }
        for k in 0..s.n_out {
            let (c, q) = (k / LANES_O, k % LANES_O);
            for j in 0..s.n_hidden {
                w2[c * hb * LANES_H + j][q] = p[s.w2_at() + k * s.n_hidden + j];
            }
            b2[c][q] = p[s.b2_at() + k];
        }
        Ok(PackedMlp {
            shape: s,
            output: net.output(),
            hb,
            ob,
            w1,
            b1,
            w2,
            b2,
            plain: p.to_vec(),
            isa: Isa::detect(),
        })
    }

    /// The instruction set the net runs on.
    #[inline]
    pub(crate) fn isa(&self) -> Isa {
        self.isa
    }

    /// Layer sizes.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// The logits for one input vector (length `n_in`) into `out` (length
    /// at least `n_out`; only the first `n_out` are written).
    /// Allocation-free.
    ///
    /// # Panics
    /// If `x` or `out` is too short (a programming error).
    #[inline]
    pub fn logits(&self, x: &[f64], out: &mut [f64]) {
        assert!(out.len() >= self.shape.n_out, "output length mismatch");
        let mut z = [[0.0f64; LANES_O]; MAX_OUT / LANES_O];
        self.chunks(x, &mut z);
        for (k, o) in out[..self.shape.n_out].iter_mut().enumerate() {
            *o = z[k / LANES_O][k % LANES_O];
        }
    }

    /// The logits in output chunks (those past `n_out` are zero).
    ///
    /// # Panics
    /// If `x` is too short (a programming error).
    #[inline(always)]
    fn chunks(&self, x: &[f64], z: &mut [[f64; LANES_O]; MAX_OUT / LANES_O]) {
        assert!(x.len() >= self.shape.n_in, "input length mismatch");
        logits_on(self.isa, self, x, z);
    }

    /// The outputs (softmaxed for [`OutputKind::Softmax`]) into `out`.
    #[inline]
    pub fn forward(&self, x: &[f64], out: &mut [f64]) {
        self.logits(x, out);
        if self.output == OutputKind::Softmax {
            softmax_in_place(&mut out[..self.shape.n_out]);
        }
    }

    /// Index of the largest output (the competitive layer; as
    /// [`crate::mlp::argmax`], the first largest, and NaN never wins).
    #[inline]
    pub fn argmax(&self, x: &[f64]) -> usize {
        let mut z = [[0.0f64; LANES_O]; MAX_OUT / LANES_O];
        self.chunks(x, &mut z);
        let mut best = 0;
        let mut best_v = f64::NEG_INFINITY;
        for k in 0..self.shape.n_out {
            let v = z[k / LANES_O][k % LANES_O];
            if v > best_v {
                best = k;
                best_v = v;
            }
        }
        best
    }
}

/// The one-sample pass, in AVX2 where `isa` has it (the same bits).
#[inline(always)]
fn logits_on(isa: Isa, net: &PackedMlp, x: &[f64], z: &mut [[f64; LANES_O]; MAX_OUT / LANES_O]) {
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        unsafe { logits_avx2(net, x, z) };
        return;
    }
    logits_impl(net, x, z);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn logits_avx2(net: &PackedMlp, x: &[f64], z: &mut [[f64; LANES_O]; MAX_OUT / LANES_O]) {
    logits_impl(net, x, z);
}

#[inline(always)]
fn logits_impl(net: &PackedMlp, x: &[f64], z: &mut [[f64; LANES_O]; MAX_OUT / LANES_O]) {
    let n_in = net.shape.n_in;
    let x = &x[..n_in];
    z[..net.ob].copy_from_slice(&net.b2);
    let zs = &mut z[..net.ob];
    for blk in 0..net.hb {
        let mut h = net.b1[blk];
        for (w, &xi) in net.w1[blk * n_in..(blk + 1) * n_in].iter().zip(x) {
            for l in 0..LANES_H {
                h[l] += w[l] * xi;
            }
        }
        for v in h.iter_mut() {
            *v = tanh(*v);
        }
        for (c, zc) in zs.iter_mut().enumerate() {
            let base = (c * net.hb + blk) * LANES_H;
            let w = &net.w2[base..base + LANES_H];
            let mut a = *zc;
            for l in 0..LANES_H {
                for q in 0..LANES_O {
                    a[q] += w[l][q] * h[l];
                }
            }
            *zc = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::init::{InitConfig, init_net};
    use crate::mlp::argmax;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A net of the given shape with Nguyen-Widrow weights from `rng`.
    pub(super) fn random_net(
        n_in: usize,
        n_hidden: usize,
        n_out: usize,
        rng: &mut ChaCha8Rng,
    ) -> Mlp {
        let shape = Shape {
            n_in,
            n_hidden,
            n_out,
        };
        init_net(
            shape,
            OutputKind::Linear,
            &vec![true; n_in],
            &InitConfig { output_range: 1.0 },
            rng,
        )
        .unwrap()
    }

    #[test]
    fn packed_logits_are_the_same_bits_as_the_plain_ones() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for (n_in, n_hidden, n_out) in [
            (6, 15, 9),
            (6, 16, 4),
            (6, 17, 9),
            (3, 40, 13),
            (1, 1, 1),
            (6, 3, 32),
        ] {
            let net = random_net(n_in, n_hidden, n_out, &mut rng);
            let packed = PackedMlp::new(&net).unwrap();
            let mut a = vec![0.0; n_out];
            let mut b = vec![0.0; n_out];
            for _ in 0..200 {
                let x: Vec<f64> = (0..n_in).map(|_| 3.0 * rng.random::<f64>() - 1.5).collect();
                net.logits(&x, &mut a);
                packed.logits(&x, &mut b);
                assert_eq!(a, b, "shape {n_in}-{n_hidden}-{n_out}");
                assert_eq!(packed.argmax(&x), argmax(&a));
            }
        }
    }

    /// The one-sample pass gives the same bits on every instruction set
    /// the processor has.
    #[test]
    fn every_instruction_set_gives_the_baseline_bits() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let shape = Shape {
            n_in: 6,
            n_hidden: 15,
            n_out: 9,
        };
        let net = init_net(
            shape,
            OutputKind::Linear,
            &[true; 6],
            &InitConfig { output_range: 1.0 },
            &mut rng,
        )
        .unwrap();
        let packed = PackedMlp::new(&net).unwrap();
        for _ in 0..500 {
            let x: Vec<f64> = (0..6).map(|_| 4.0 * rng.random::<f64>() - 2.0).collect();
            let mut a = [[0.0; LANES_O]; MAX_OUT / LANES_O];
            logits_impl(&packed, &x, &mut a);
            for isa in Isa::available() {
                let mut b = [[0.0; LANES_O]; MAX_OUT / LANES_O];
                logits_on(isa, &packed, &x, &mut b);
                assert_eq!(a, b, "{isa:?}");
            }
        }
    }

    #[test]
    fn batch_decisions_ignore_nan_like_the_one_sample_ones() {
        let shape = Shape {
            n_in: 2,
            n_hidden: 3,
            n_out: 3,
        };
        let net = Mlp::from_params(shape, OutputKind::Linear, vec![0.5; shape.n_params()]).unwrap();
        let packed = PackedMlp::new(&net).unwrap();
        let x = [f64::NAN, 0.0, 0.3, -0.2];
        let mut idx = [9; 2];
        packed.argmax_batch(&x, &mut idx);
        assert_eq!(idx, [packed.argmax(&x[..2]), packed.argmax(&x[2..])]);
        assert_eq!(
            idx[0], 0,
            "all-NaN outputs: the first state, as one at a time"
        );
    }

    #[test]
    fn too_many_outputs_are_refused() {
        let shape = Shape {
            n_in: 1,
            n_hidden: 1,
            n_out: MAX_OUT + 1,
        };
        let net = Mlp::zeros(shape, OutputKind::Linear).unwrap();
        assert_eq!(PackedMlp::new(&net), Err(TooManyOutputs(MAX_OUT + 1)));
    }
}
