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
//! it. The sums run in the same order as [`Mlp::logits`] and the training
//! kernel (bias first, then terms in index order; no fused multiply-add),
//! so all three give the same bits.

use crate::mlp::{Mlp, OutputKind, Shape, softmax_in_place};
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
}

/// A net too wide in its outputs to pack.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("a packed net has at most {MAX_OUT} outputs, this one has {0}")]
pub struct TooManyOutputs(pub usize);

impl PackedMlp {
    /// Pack `net`.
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
        })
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
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            unsafe { logits_avx2(self, x, z) };
            return;
        }
        logits_impl(self, x, z);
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

/// Samples evaluated together by the batch pass: SIMD lanes across
/// samples (one AVX-512 register, two AVX2 ones).
pub const BATCH_LANES: usize = 8;

/// A group's logits, `[output][lane]`.
type Lanes = [[f64; BATCH_LANES]; MAX_OUT];

impl PackedMlp {
    /// The logits of many input vectors: `x` holds `rows` vectors of
    /// `n_in` one after the other, `out` receives `n_out` logits per row
    /// (the same layout). The same bits as [`PackedMlp::logits`] row by
    /// row; [`BATCH_LANES`] samples go through the net together, one SIMD
    /// lane each (AVX2 or AVX-512 where the processor has it).
    /// Allocation-free.
    ///
    /// # Panics
    /// If `x.len()` is not a multiple of `n_in` or `out.len()` is not
    /// `n_out` per row (a programming error).
    pub fn logits_batch(&self, x: &[f64], out: &mut [f64]) {
        let (n_in, n_out) = (self.shape.n_in, self.shape.n_out);
        assert!(
            x.len().is_multiple_of(n_in) && out.len() == x.len() / n_in * n_out,
            "batch input/output length mismatch"
        );
        self.batch(x, &mut |r0, nl, z| {
            for l in 0..nl {
                for (k, o) in out[(r0 + l) * n_out..(r0 + l + 1) * n_out]
                    .iter_mut()
                    .enumerate()
                {
                    *o = z[k][l];
                }
            }
        });
    }

    /// The competitive layer's decision (index of the first largest
    /// output; NaN never wins) for many input vectors, `x` as in
    /// [`PackedMlp::logits_batch`], one index per row into `out`: the same
    /// as [`PackedMlp::argmax`] row by row. Allocation-free.
    ///
    /// # Panics
    /// If `x.len()` is not `n_in` per entry of `out` (a programming error).
    pub fn argmax_batch(&self, x: &[f64], out: &mut [usize]) {
        let n_in = self.shape.n_in;
        assert!(
            x.len() == out.len() * n_in,
            "batch input/output length mismatch"
        );
        let n_out = self.shape.n_out;
        self.batch(x, &mut |r0, nl, z| {
            // lane by lane, as `argmax` does row by row
            let mut best = [0usize; BATCH_LANES];
            let mut best_v = [f64::NEG_INFINITY; BATCH_LANES];
            for (k, zk) in z[..n_out].iter().enumerate() {
                for l in 0..BATCH_LANES {
                    if zk[l] > best_v[l] {
                        best[l] = k;
                        best_v[l] = zk[l];
                    }
                }
            }
            out[r0..r0 + nl].copy_from_slice(&best[..nl]);
        });
    }

    /// Run the batch pass over the rows of `x`, handing each group's
    /// logits to `emit(first row, rows in the group, logits[k][lane])`.
    #[inline]
    fn batch<F: FnMut(usize, usize, &Lanes)>(&self, x: &[f64], emit: &mut F) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor has AVX-512F, checked just above.
                unsafe { batch_avx512(self, x, emit) };
                return;
            }
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor has AVX2, checked just above.
                unsafe { batch_avx2(self, x, emit) };
                return;
            }
        }
        batch_impl(self, x, emit);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn batch_avx512<F: FnMut(usize, usize, &Lanes)>(net: &PackedMlp, x: &[f64], emit: &mut F) {
    batch_impl(net, x, emit);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn batch_avx2<F: FnMut(usize, usize, &Lanes)>(net: &PackedMlp, x: &[f64], emit: &mut F) {
    batch_impl(net, x, emit);
}

/// Most hidden neurons the batch pass keeps on the stack at once; wider
/// nets go through it in slices of this many (the output sums continue
/// in order).
const BATCH_H: usize = 64;

/// The batch pass: for each group of [`BATCH_LANES`] rows, the inputs
/// transposed (`xs[i][lane]`), the hidden layer neuron by neuron over all
/// lanes, then the outputs, all sums in the order of [`logits_impl`] (bias
/// first, then the terms in index order, then one `+ 0` for the padded
/// hidden lanes that the one-sample pass adds, which only turns a `-0`
/// into `+0`).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // lanes indexed alike across arrays
fn batch_impl<F: FnMut(usize, usize, &Lanes)>(net: &PackedMlp, x: &[f64], emit: &mut F) {
    const L: usize = BATCH_LANES;
    let s = net.shape;
    let (n_in, nh, n_out) = (s.n_in, s.n_hidden, s.n_out);
    let p = &net.plain;
    let (w1, rest) = p.split_at(s.b1_at());
    let (b1, rest) = rest.split_at(nh);
    let (w2, b2) = rest.split_at(nh * n_out);
    let padded = net.hb * LANES_H > nh;
    let rows = x.len() / n_in;
    let mut xs = [[0.0f64; L]; MAX_IN];
    let mut h = [[0.0f64; L]; BATCH_H];
    let mut z = [[0.0f64; L]; MAX_OUT];
    let mut r0 = 0;
    while r0 < rows {
        let nl = L.min(rows - r0);
        if n_in <= MAX_IN {
            for l in 0..L {
                let r = r0 + l.min(nl - 1);
                for (i, v) in x[r * n_in..(r + 1) * n_in].iter().enumerate() {
                    xs[i][l] = *v;
                }
            }
        }
        for (k, zk) in z[..n_out].iter_mut().enumerate() {
            *zk = [b2[k]; L];
        }
        let mut j0 = 0;
        while j0 < nh {
            let jn = BATCH_H.min(nh - j0);
            for (jj, hj) in h[..jn].iter_mut().enumerate() {
                let j = j0 + jj;
                let mut a = [b1[j]; L];
                let wj = &w1[j * n_in..(j + 1) * n_in];
                if n_in <= MAX_IN {
                    for (w, xi) in wj.iter().zip(&xs[..n_in]) {
                        for l in 0..L {
                            a[l] += w * xi[l];
                        }
                    }
                } else {
                    for (i, w) in wj.iter().enumerate() {
                        for (l, al) in a.iter_mut().enumerate() {
                            *al += w * x[(r0 + l.min(nl - 1)) * n_in + i];
                        }
                    }
                }
                for v in a.iter_mut() {
                    *v = tanh(*v);
                }
                *hj = a;
            }
            for (k, zk) in z[..n_out].iter_mut().enumerate() {
                let wk = &w2[k * nh + j0..k * nh + j0 + jn];
                let mut a = *zk;
                for (w, hj) in wk.iter().zip(&h[..jn]) {
                    for l in 0..L {
                        a[l] += w * hj[l];
                    }
                }
                *zk = a;
            }
            j0 += jn;
        }
        if padded {
            for zk in z[..n_out].iter_mut() {
                for v in zk.iter_mut() {
                    *v += 0.0;
                }
            }
        }
        emit(r0, nl, &z);
        r0 += nl;
    }
}

/// Most inputs whose transpose the batch pass keeps on the stack (wider
/// inputs are read in place, slower).
const MAX_IN: usize = 16;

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
    fn random_net(n_in: usize, n_hidden: usize, n_out: usize, rng: &mut ChaCha8Rng) -> Mlp {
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

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_and_baseline_code_agree_bit_for_bit() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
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
            let mut b = a;
            logits_impl(&packed, &x, &mut a);
            // SAFETY: AVX2 is present, checked above.
            unsafe { logits_avx2(&packed, &x, &mut b) };
            assert_eq!(a, b);
        }
    }

    /// The batch pass gives the same bits as the one-sample pass, row by
    /// row, on every instruction set the processor has, for batches that
    /// do and do not fill the last group of lanes, hidden layers with and
    /// without padding and wider than the batch pass's stack slice.
    #[test]
    fn batch_logits_and_decisions_are_those_of_one_sample_at_a_time() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for (n_in, n_hidden, n_out) in [
            (6, 15, 9),
            (6, 16, 4),
            (3, 70, 13),
            (1, 1, 1),
            (6, 3, 32),
            (20, 5, 3),
        ] {
            let net = random_net(n_in, n_hidden, n_out, &mut rng);
            let packed = PackedMlp::new(&net).unwrap();
            for rows in [0, 1, 7, 8, 9, 37] {
                let x: Vec<f64> = (0..rows * n_in)
                    .map(|_| 3.0 * rng.random::<f64>() - 1.5)
                    .collect();
                let mut want = vec![0.0; rows * n_out];
                let mut want_idx = vec![0; rows];
                for r in 0..rows {
                    let xr = &x[r * n_in..(r + 1) * n_in];
                    packed.logits(xr, &mut want[r * n_out..(r + 1) * n_out]);
                    want_idx[r] = packed.argmax(xr);
                }
                let mut got = vec![0.0; rows * n_out];
                packed.logits_batch(&x, &mut got);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "{n_in}-{n_hidden}-{n_out}, {rows}");
                let mut idx = vec![usize::MAX; rows];
                packed.argmax_batch(&x, &mut idx);
                assert_eq!(idx, want_idx);
                // every compiled variant, not only the one dispatched to
                let mut v = vec![f64::NAN; rows * n_out];
                let mut put = |r0: usize, nl: usize, z: &Lanes| {
                    for l in 0..nl {
                        for k in 0..n_out {
                            v[(r0 + l) * n_out + k] = z[k][l];
                        }
                    }
                };
                batch_impl(&packed, &x, &mut put);
                assert_eq!(bits(&v), bits(&want));
                #[cfg(target_arch = "x86_64")]
                for isa in ["avx2", "avx512f"] {
                    let have = match isa {
                        "avx2" => std::is_x86_feature_detected!("avx2"),
                        _ => std::is_x86_feature_detected!("avx512f"),
                    };
                    if !have {
                        continue;
                    }
                    let mut v = vec![f64::NAN; rows * n_out];
                    let mut put = |r0: usize, nl: usize, z: &Lanes| {
                        for l in 0..nl {
                            for k in 0..n_out {
                                v[(r0 + l) * n_out + k] = z[k][l];
                            }
                        }
                    };
                    if isa == "avx2" {
                        // SAFETY: AVX2 is present, checked above.
                        unsafe { batch_avx2(&packed, &x, &mut put) };
                    } else {
                        // SAFETY: AVX-512F is present, checked above.
                        unsafe { batch_avx512(&packed, &x, &mut put) };
                    }
                    assert_eq!(bits(&v), bits(&want), "{isa}");
                }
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
