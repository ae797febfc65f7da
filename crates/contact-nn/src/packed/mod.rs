//! A copy of a trained net laid out for one-sample speed: the estimation
//! hot path.
//!
//! Hidden neurons are padded to blocks of [`LANES_H`] (zero weights, zero
//! bias: `tanh(0) = 0` adds exactly nothing) and outputs to chunks of
//! [`LANES_O`], with the weights stored in the order the loops read them,
//! so every inner loop has a fixed trip count and compiles to a few vector
//! registers: per block, `n_in` broadcast multiply-adds into the hidden
//! accumulators and one vectorized `tanh` over them; then per group of
//! up to [`GROUP`] output chunks (independent sums, so that the additions
//! do not wait on each other) one multiply-add per hidden neuron and
//! chunk. No buffer of outputs is needed: the competitive layer takes
//! each group's outputs as they are done. AVX2 code runs where the
//! processor has it (detected once, by [`PackedMlp::new`], and kept with
//! the net). The sums run in the same order as [`Mlp::logits`] and the
//! training kernel (bias first, then terms in index order; no fused
//! multiply-add), so all three give the same bits.
//!
//! The decision ([`PackedMlp::argmax`]) of a net of more than
//! [`SCREEN_OVER`] outputs goes through `screen` first: the output layer
//! in 16-bit integers on one scale, exact integer sums, a rounding bound
//! per output, and only the outputs whose interval reaches the largest
//! lower end summed again in `f64` as above (a single output, the
//! answer, for about 98% of the samples of a 12-30-252 net): the same
//! index as the `f64` pass ([`PackedMlp::argmax_f64`]) on every input,
//! ties included. The logits and probabilities are always the `f64`
//! pass.

mod batch;
mod screen;

pub use batch::{BATCH_MAX_OUT, BLOCK_ROWS, InputMap, MAX_IN};
pub(crate) use batch::{Decisions, run};
use screen::Screen;

use crate::mlp::{Mlp, OutputKind, Shape, softmax_in_place};
use crate::simd::Isa;
use crate::tanh::tanh;
use std::mem::MaybeUninit;

/// Hidden neurons per block.
pub const LANES_H: usize = 16;
/// Outputs per chunk.
pub const LANES_O: usize = 4;
/// Output chunks whose sums one pass over the hidden outputs advances
/// (the last groups of a net may be smaller: 4, 2, 1).
pub const GROUP: usize = 8;
/// Most outputs a packed net may have (the most states of a task:
/// [`crate::confusion::MAX_STATES`]).
pub const MAX_OUT: usize = 4096;
/// Most hidden neurons a packed net may have (they are kept on the stack).
pub const MAX_PACKED_HIDDEN: usize = 128;
/// Most hidden blocks.
const MAX_HB: usize = MAX_PACKED_HIDDEN / LANES_H;
/// Nets of more outputs than this decide through the integer screen of
/// their competitive layer (`screen`: the same decisions as the `f64`
/// pass); smaller ones in `f64` alone. Measured faster from 65 outputs
/// on (12-30-65: 274-427 ns against 552-571 ns at load 6.3-6.7;
/// `docs/performance.md`).
pub const SCREEN_OVER: usize = 64;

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
    /// Per group of output chunks (the groups of [`group_of`], in
    /// order), `[block * LANES_H + lane][chunk of the group]`.
    w2: Vec<[f64; LANES_O]>,
    /// `[chunk]`.
    b2: Vec<[f64; LANES_O]>,
    /// The plain parameter vector (layout of [`Mlp`]), for the batch pass.
    plain: Vec<f64>,
    /// The instruction set both passes run on, detected by [`Self::new`].
    isa: Isa,
    /// The integer screen of the competitive layer, for nets of more than
    /// [`SCREEN_OVER`] outputs whose weights it can place (see `screen`).
    screen: Option<Screen>,
}

/// A net too large to pack.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TooLarge {
    /// More outputs than [`MAX_OUT`].
    #[error("a packed net has at most {MAX_OUT} outputs, this one has {0}")]
    Outputs(usize),
    /// More hidden neurons than [`MAX_PACKED_HIDDEN`].
    #[error("a packed net has at most {MAX_PACKED_HIDDEN} hidden neurons, this one has {0}")]
    Hidden(usize),
}

/// Where the one-sample pass puts a group of output chunks.
trait ChunkSink {
    /// The outputs of chunks `c0..c0 + a.len()` (outputs
    /// `LANES_O * c0 ..`; those at or past `n_out` are padding).
    fn put(&mut self, c0: usize, a: &[[f64; LANES_O]]);
}

/// The outputs into a slice (the first `n_out`).
struct Outputs<'a>(&'a mut [f64]);

impl ChunkSink for Outputs<'_> {
    #[inline(always)]
    fn put(&mut self, c0: usize, a: &[[f64; LANES_O]]) {
        let k0 = c0 * LANES_O;
        let n = self.0.len();
        for (k, &v) in (k0..n).zip(a.as_flattened()) {
            self.0[k] = v;
        }
    }
}

/// The competitive layer: the first largest of the first `n` outputs, NaN
/// never winning (as [`crate::mlp::argmax`]).
struct Best {
    n: usize,
    best: usize,
    best_v: f64,
}

impl ChunkSink for Best {
    #[inline(always)]
    fn put(&mut self, c0: usize, a: &[[f64; LANES_O]]) {
        let k0 = c0 * LANES_O;
        for (k, &v) in (k0..self.n).zip(a.as_flattened()) {
            if v > self.best_v {
                self.best = k;
                self.best_v = v;
            }
        }
    }
}

impl PackedMlp {
    /// Pack `net`, for the widest instruction set the processor has
    /// (detected here, once).
    pub fn new(net: &Mlp) -> Result<PackedMlp, TooLarge> {
        let s = net.shape();
        if s.n_out > MAX_OUT {
            return Err(TooLarge::Outputs(s.n_out));
        }
        if s.n_hidden > MAX_PACKED_HIDDEN {
            return Err(TooLarge::Hidden(s.n_hidden));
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
        let nj = hb * LANES_H;
        for k in 0..s.n_out {
            let (c, q) = (k / LANES_O, k % LANES_O);
            // chunk `c` is chunk `g` of the group from `c0` of `size`
            // chunks, whose weights run `[hidden][chunk of the group]`
            let (c0, size) = group_of(ob, c);
            let g = c - c0;
            for j in 0..s.n_hidden {
                w2[c0 * nj + j * size + g][q] = p[s.w2_at() + k * s.n_hidden + j];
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
            screen: (s.n_out > SCREEN_OVER).then(|| Screen::new(s, p)).flatten(),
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
        assert!(x.len() >= self.shape.n_in, "input length mismatch");
        logits_on(
            self.isa,
            self,
            x,
            &mut Outputs(&mut out[..self.shape.n_out]),
        );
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
    /// Allocation-free, and no output is stored. Nets of more than
    /// [`SCREEN_OVER`] outputs screen the outputs in integers first and
    /// sum only the close ones in `f64` (see `screen`): the same index as
    /// [`PackedMlp::argmax_f64`] on every input.
    ///
    /// # Panics
    /// If `x` is too short (a programming error).
    #[inline]
    pub fn argmax(&self, x: &[f64]) -> usize {
        assert!(x.len() >= self.shape.n_in, "input length mismatch");
        if let Some(screen) = &self.screen
            && let Some(k) = screened_on(self.isa, self, screen, x)
        {
            return k;
        }
        self.argmax_f64(x)
    }

    /// [`PackedMlp::argmax`] with every output summed in `f64` (no
    /// screen): the pass the screened decision is the same as, kept for
    /// nets the screen does not take, samples it sends back (a hidden
    /// output NaN) and the side-by-side bench.
    ///
    /// # Panics
    /// If `x` is too short (a programming error).
    #[inline]
    pub fn argmax_f64(&self, x: &[f64]) -> usize {
        assert!(x.len() >= self.shape.n_in, "input length mismatch");
        let mut best = Best {
            n: self.shape.n_out,
            best: 0,
            best_v: f64::NEG_INFINITY,
        };
        logits_on(self.isa, self, x, &mut best);
        best.best
    }
}

/// The one-sample pass, in AVX2 where `isa` has it (the same bits).
#[inline(always)]
fn logits_on<K: ChunkSink>(isa: Isa, net: &PackedMlp, x: &[f64], sink: &mut K) {
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        unsafe { logits_avx2(net, x, sink) };
        return;
    }
    logits_impl(net, x, sink);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn logits_avx2<K: ChunkSink>(net: &PackedMlp, x: &[f64], sink: &mut K) {
    logits_impl(net, x, sink);
}

/// The screened competitive layer, in AVX2 where `isa` has it; `None`
/// sends the sample to the `f64` pass.
#[inline(always)]
fn screened_on(isa: Isa, net: &PackedMlp, screen: &Screen, x: &[f64]) -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        return unsafe { screened_avx2(net, screen, x) };
    }
    screened_impl(net, screen, x, false)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn screened_avx2(net: &PackedMlp, screen: &Screen, x: &[f64]) -> Option<usize> {
    screened_impl(net, screen, x, true)
}

/// `avx2`: only for a caller compiled for AVX2 on an `Isa` that has it.
#[inline(always)]
fn screened_impl(net: &PackedMlp, screen: &Screen, x: &[f64], avx2: bool) -> Option<usize> {
    let mut hs = [const { MaybeUninit::uninit() }; MAX_HB];
    let h = hidden_into(net, x, &mut hs);
    screen.argmax(net.shape, &net.plain, h, avx2)
}

/// Hidden block `blk`'s outputs.
#[inline(always)]
fn hidden_block(net: &PackedMlp, x: &[f64], blk: usize) -> [f64; LANES_H] {
    let n_in = net.shape.n_in;
    let mut h = net.b1[blk];
    for (w, &xi) in net.w1[blk * n_in..(blk + 1) * n_in].iter().zip(&x[..n_in]) {
        for l in 0..LANES_H {
            h[l] += w[l] * xi;
        }
    }
    for v in h.iter_mut() {
        *v = tanh(*v);
    }
    h
}

/// The hidden outputs, in blocks (the first `net.hb` hold them, padded
/// with `tanh(0 + 0 x_0 + ...)`, zero for finite inputs).
#[inline(always)]
fn hidden(net: &PackedMlp, x: &[f64]) -> [[f64; LANES_H]; MAX_HB] {
    let mut hs = [[0.0f64; LANES_H]; MAX_HB];
    for (blk, hb) in hs[..net.hb].iter_mut().enumerate() {
        *hb = hidden_block(net, x, blk);
    }
    hs
}

/// The hidden outputs of [`hidden`] into the first `net.hb` blocks of
/// `hs`, returned (the rest is neither written nor read: no zeroing of
/// the 1 KB array, no copy of it).
#[inline(always)]
fn hidden_into<'a>(
    net: &PackedMlp,
    x: &[f64],
    hs: &'a mut [MaybeUninit<[f64; LANES_H]>; MAX_HB],
) -> &'a [f64] {
    for (blk, hb) in hs[..net.hb].iter_mut().enumerate() {
        hb.write(hidden_block(net, x, blk));
    }
    // SAFETY: the first `net.hb` blocks (at most MAX_HB, checked by the
    // slice above) were written just above, and `MaybeUninit<T>` has the
    // layout of `T`
    let done = unsafe { std::slice::from_raw_parts(hs.as_ptr().cast::<[f64; LANES_H]>(), net.hb) };
    done.as_flattened()
}

#[inline(always)]
fn logits_impl<K: ChunkSink>(net: &PackedMlp, x: &[f64], sink: &mut K) {
    let hs = hidden(net, x);
    let h = hs[..net.hb].as_flattened();
    let c = groups::<GROUP, K>(net, h, 0, sink);
    let c = groups::<4, K>(net, h, c, sink);
    let c = groups::<2, K>(net, h, c, sink);
    groups::<1, K>(net, h, c, sink);
}

/// The group of output chunks that chunk `c` of `ob` belongs to: its
/// first chunk and size. The chunks go in groups of [`GROUP`] while that
/// many are left, then at most one group each of 4, 2 and 1 (the order
/// [`logits_impl`] runs them in).
fn group_of(ob: usize, c: usize) -> (usize, usize) {
    let full = ob / GROUP * GROUP;
    if c < full {
        return (c / GROUP * GROUP, GROUP);
    }
    let mut c0 = full;
    for size in [4, 2, 1] {
        if c0 + size <= ob {
            if c < c0 + size {
                return (c0, size);
            }
            c0 += size;
        }
    }
    (c, 1)
}

/// The output chunks from `c`, `G` at a time, into `sink`, while `G` of
/// them are left; returns the first chunk not done.
#[inline(always)]
fn groups<const G: usize, K: ChunkSink>(
    net: &PackedMlp,
    h: &[f64],
    mut c: usize,
    sink: &mut K,
) -> usize {
    let nj = h.len();
    while c + G <= net.ob {
        let mut a: [[f64; LANES_O]; G] = std::array::from_fn(|g| net.b2[c + g]);
        let (w, _) = net.w2[c * nj..(c + G) * nj].as_chunks::<G>();
        for (wj, &hj) in w.iter().zip(h) {
            for g in 0..G {
                for q in 0..LANES_O {
                    a[g][q] += wj[g][q] * hj;
                }
            }
        }
        sink.put(c, &a);
        c += G;
    }
    c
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
            (12, 30, 206),
            (12, 30, 1404),
            (12, 128, 37),
            (3, 5, 65),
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
            let mut a = [0.0; 9];
            logits_impl(&packed, &x, &mut Outputs(&mut a));
            for isa in Isa::available() {
                let mut b = [0.0; 9];
                logits_on(isa, &packed, &x, &mut Outputs(&mut b));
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

    /// The groups cover every chunk once, in order, as the pass runs them.
    #[test]
    fn groups_tile_the_chunks_in_the_pass_order() {
        for ob in 0..40 {
            let mut c = 0;
            let mut sizes = Vec::new();
            while c < ob {
                let (c0, size) = group_of(ob, c);
                assert_eq!(c0, c, "{ob} chunks");
                for k in c..c + size {
                    assert_eq!(group_of(ob, k), (c0, size));
                }
                sizes.push(size);
                c += size;
            }
            let want: Vec<usize> = std::iter::repeat_n(GROUP, ob / GROUP)
                .chain([4, 2, 1].into_iter().filter(|&s| (ob % GROUP) & s != 0))
                .collect();
            assert_eq!(sizes, want, "{ob} chunks");
        }
    }

    #[test]
    fn too_large_nets_are_refused() {
        let shape = Shape {
            n_in: 1,
            n_hidden: 1,
            n_out: MAX_OUT + 1,
        };
        let net = Mlp::zeros(shape, OutputKind::Linear).unwrap();
        assert_eq!(PackedMlp::new(&net), Err(TooLarge::Outputs(MAX_OUT + 1)));
        let shape = Shape {
            n_in: 1,
            n_hidden: MAX_PACKED_HIDDEN + 1,
            n_out: 2,
        };
        let net = Mlp::zeros(shape, OutputKind::Linear).unwrap();
        assert_eq!(
            PackedMlp::new(&net),
            Err(TooLarge::Hidden(MAX_PACKED_HIDDEN + 1))
        );
    }
}
