//! The training hot loops: forward and backward passes over blocks of
//! samples, laid out neuron-major (`h[j][s]`: neuron `j`, sample `s`).
//!
//! **Summation order (what fixes every bit).** Within a block of at most
//! [`BLOCK`] samples, every sum over the samples of a block (a gradient
//! entry, a bias gradient) runs as [`crate::mlp::dot`] / [`crate::mlp::sum`]
//! do: [`ACC`] lane accumulators over the whole chunks of `ACC` samples
//! (lane `l` adds samples `l, l + ACC, ...` in order), added up pairwise in
//! a fixed order, then the left-over samples one by one. A block's sum is
//! then added to the running total, blocks in order (so the full-batch
//! gradient is `((0 + block 0) + block 1) + ...`). Every per-sample sum (a
//! neuron's net input, a hidden delta) runs bias first (or 0), then the
//! terms in index order. There is no fused multiply-add. The result is the
//! same on every machine, instruction set and thread count, and it is the
//! same as the plain kernel this one replaced (kept for the tests in
//! `kernel_reference.rs`).
//!
//! **Speed.** The loops are tiled by chunks of `ACC` samples so that the
//! accumulators live in vector registers: a chunk of a hidden neuron's net
//! input collects all `n_in` terms before it is stored, a chunk of an
//! output all `n_hidden`, and one pass over a hidden neuron's samples
//! computes the dot products of several outputs (or inputs) at once. The
//! full-batch trainer ([`super::gdx`]) gathers its training set into
//! blocks once ([`super::full_batch_pass::Blocks`]) and runs them on two threads
//! or on rayon's pool; each block's sums are kept apart and added in
//! block order afterwards, so the thread count changes nothing.

#[cfg(target_arch = "x86_64")]
use super::backward_dots::{Avx2Dots, Avx512Dots};
use super::backward_dots::{Dots, PlainDots, add_dots};
use super::{Dataset, Loss, Totals};
use crate::mlp::{ACC, Mlp, sum};
pub(crate) use crate::simd::Isa;
use crate::simd::IsaKind;
use crate::tanh::tanh;

/// Samples per block (a multiple of [`ACC`]).
pub(crate) const BLOCK: usize = 128;
const _: () = assert!(BLOCK.is_multiple_of(ACC));

/// Buffers for one block, made once per training run, and the
/// instruction set the run's kernels run on (detected once, at the
/// trainer's setup).
pub(crate) struct Workspace {
    /// The instruction set of the run.
    isa: Isa,
    /// Inputs, `n_in x BLOCK`.
    x: Vec<f64>,
    /// Labels of the block.
    labels: [usize; BLOCK],
    /// Samples in the block.
    b: usize,
    /// Hidden outputs, `n_hidden x BLOCK`.
    h: Vec<f64>,
    /// Hidden deltas, `n_hidden x BLOCK`.
    dh: Vec<f64>,
    /// Logits, then output deltas, `n_out x BLOCK`.
    z: Vec<f64>,
    /// Squared errors, `n_out x BLOCK` (see [`Loss::block`]'s `terms`;
    /// empty unless the blocks use them).
    pub(super) terms: Vec<f64>,
}

impl Workspace {
    /// Buffers for `net`'s shape, the kernels to run on `isa`.
    pub(crate) fn new(net: &Mlp, isa: Isa) -> Workspace {
        let s = net.shape();
        Workspace {
            isa,
            x: vec![0.0; s.n_in * BLOCK],
            labels: [0; BLOCK],
            b: 0,
            h: vec![0.0; s.n_hidden * BLOCK],
            dh: vec![0.0; s.n_hidden * BLOCK],
            z: vec![0.0; s.n_out * BLOCK],
            terms: Vec::new(),
        }
    }
}

/// `v[at..at + ACC]` as an array.
#[inline(always)]
pub(super) fn chunk(v: &[f64], at: usize) -> &[f64; ACC] {
    v[at..at + ACC].try_into().expect("chunk within the buffer")
}

/// `v[at..at + ACC]` as a mutable array.
#[inline(always)]
fn chunk_mut(v: &mut [f64], at: usize) -> &mut [f64; ACC] {
    (&mut v[at..at + ACC])
        .try_into()
        .expect("chunk within the buffer")
}

/// Fill the block's inputs and labels from `rows`; returns the block size
/// (0 when `rows` is exhausted).
pub(super) fn gather(
    data: &Dataset,
    rows: &mut dyn Iterator<Item = usize>,
    ws: &mut Workspace,
) -> usize {
    let mut b = 0;
    while b < BLOCK {
        let Some(r) = rows.next() else { break };
        for (i, &v) in data.row(r).iter().enumerate() {
            ws.x[i * BLOCK + b] = v;
        }
        ws.labels[b] = data.label(r);
        b += 1;
    }
    ws.b = b;
    b
}

/// Forward pass of the block's samples: `ws.h` and `ws.z`. Whole chunks
/// are computed, so lanes past `ws.b` hold values of stale inputs (never
/// read).
#[inline(always)]
fn forward(net: &Mlp, ws: &mut Workspace) {
    let s = net.shape();
    let p = net.params();
    let (n_in, nh, n_out) = (s.n_in, s.n_hidden, s.n_out);
    let (w1, rest) = p.split_at(s.b1_at());
    let (b1, rest) = rest.split_at(nh);
    let (w2, b2) = rest.split_at(nh * n_out);
    for c in 0..ws.b.div_ceil(ACC) {
        let o = c * ACC;
        for j in 0..nh {
            let mut a = [b1[j]; ACC];
            for i in 0..n_in {
                let w = w1[j * n_in + i];
                let xi = chunk(&ws.x, i * BLOCK + o);
                for l in 0..ACC {
                    a[l] += w * xi[l];
                }
            }
            for v in a.iter_mut() {
                *v = tanh(*v);
            }
            *chunk_mut(&mut ws.h, j * BLOCK + o) = a;
        }
        for k in 0..n_out {
            let mut a = [b2[k]; ACC];
            for j in 0..nh {
                let w = w2[k * nh + j];
                let hj = chunk(&ws.h, j * BLOCK + o);
                for l in 0..ACC {
                    a[l] += w * hj[l];
                }
            }
            *chunk_mut(&mut ws.z, k * BLOCK + o) = a;
        }
    }
}

/// Backward pass of the block (after [`Loss::block`] put the output
/// deltas in `ws.z`): adds the block's gradient into `grad`.
#[inline(always)]
fn backward<D: Dots>(net: &Mlp, ws: &mut Workspace, grad: &mut [f64]) {
    let s = net.shape();
    let (n_in, nh, n_out) = (s.n_in, s.n_hidden, s.n_out);
    let b = ws.b;
    let nf = b / ACC * ACC;
    let w2 = &net.params()[s.w2_at()..s.b2_at()];
    let (gw1, grest) = grad.split_at_mut(s.b1_at());
    let (gb1, grest) = grest.split_at_mut(nh);
    let (gw2, gb2) = grest.split_at_mut(nh * n_out);
    let d = &ws.z;
    let x = &ws.x;
    for k in 0..n_out {
        gb2[k] += sum(&d[k * BLOCK..k * BLOCK + b]);
    }
    for j in 0..nh {
        let hj = &ws.h[j * BLOCK..j * BLOCK + b];
        add_dots::<D>(
            hj,
            n_out,
            |k| &d[k * BLOCK..k * BLOCK + b],
            |k, v| gw2[k * nh + j] += v,
        );
        // hidden deltas: (sum_k w2[k][j] d_k) (1 - h^2), the sum from 0
        let dhj = &mut ws.dh[j * BLOCK..j * BLOCK + b];
        let mut c = 0;
        while c < nf {
            let mut e = [0.0f64; ACC];
            for k in 0..n_out {
                let w = w2[k * nh + j];
                let dk = chunk(d, k * BLOCK + c);
                for l in 0..ACC {
                    e[l] += w * dk[l];
                }
            }
            let hc = chunk(hj, c);
            for l in 0..ACC {
                e[l] *= 1.0 - hc[l] * hc[l];
            }
            *chunk_mut(dhj, c) = e;
            c += ACC;
        }
        for t in nf..b {
            let mut e = 0.0;
            for k in 0..n_out {
                e += w2[k * nh + j] * d[k * BLOCK + t];
            }
            e *= 1.0 - hj[t] * hj[t];
            dhj[t] = e;
        }
        let dhj = &ws.dh[j * BLOCK..j * BLOCK + b];
        gb1[j] += sum(dhj);
        add_dots::<D>(
            dhj,
            n_in,
            |i| &x[i * BLOCK..i * BLOCK + b],
            |i, v| gw1[j * n_in + i] += v,
        );
    }
}

/// One block: forward, loss (and deltas when `grad` is given), backward.
#[inline(always)]
fn block<D: Dots>(
    net: &Mlp,
    loss: &Loss,
    scale: f64,
    ws: &mut Workspace,
    grad: Option<&mut [f64]>,
) -> Totals {
    forward(net, ws);
    let b = ws.b;
    let terms = (!ws.terms.is_empty()).then_some(&mut ws.terms[..]);
    let (l, wrong) = loss.block(
        &mut ws.z,
        BLOCK,
        &ws.labels,
        b,
        scale,
        grad.is_some(),
        terms,
    );
    if let Some(g) = grad {
        backward::<D>(net, ws, g);
    }
    Totals {
        loss: l,
        wrong,
        rows: b,
    }
}

/// [`block`] compiled for the workspace's instruction set.
#[inline]
pub(super) fn block_on(
    net: &Mlp,
    loss: &Loss,
    scale: f64,
    ws: &mut Workspace,
    grad: Option<&mut [f64]>,
) -> Totals {
    match ws.isa.kind() {
        IsaKind::Baseline => block::<PlainDots>(net, loss, scale, ws, grad),
        // SAFETY: an `Isa` of kind AVX2 exists only where the processor
        // runs AVX2 (`contact_simd`'s contract).
        #[cfg(target_arch = "x86_64")]
        IsaKind::Avx2 => unsafe { block_avx2(net, loss, scale, ws, grad) },
        // SAFETY: as above, for AVX-512F.
        #[cfg(target_arch = "x86_64")]
        IsaKind::Avx512 => unsafe { block_avx512(net, loss, scale, ws, grad) },
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn block_avx2(
    net: &Mlp,
    loss: &Loss,
    scale: f64,
    ws: &mut Workspace,
    grad: Option<&mut [f64]>,
) -> Totals {
    block::<Avx2Dots>(net, loss, scale, ws, grad)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn block_avx512(
    net: &Mlp,
    loss: &Loss,
    scale: f64,
    ws: &mut Workspace,
    grad: Option<&mut [f64]>,
) -> Totals {
    block::<Avx512Dots>(net, loss, scale, ws, grad)
}

/// Add block totals into running ones.
#[inline]
pub(super) fn add(t: &mut Totals, u: Totals) {
    t.loss += u.loss;
    t.wrong += u.wrong;
    t.rows += u.rows;
}

/// Loss and misclassification of `net` on every row of `data`, forward
/// only (the loss summed over rows).
pub(crate) fn evaluate(net: &Mlp, data: &Dataset, loss: &Loss, ws: &mut Workspace) -> Totals {
    let mut t = Totals::default();
    let mut rows = 0..data.len();
    while gather(data, &mut rows, ws) > 0 {
        add(&mut t, block_on(net, loss, 1.0, ws, None));
    }
    t
}

/// Add the gradient of the loss summed over `rows` of `data`, times
/// `scale`, into `grad` (same layout as the parameters), and return the
/// totals (loss summed over the rows, unscaled).
pub(crate) fn accumulate_gradient(
    net: &Mlp,
    data: &Dataset,
    rows: impl Iterator<Item = usize>,
    loss: &Loss,
    scale: f64,
    grad: &mut [f64],
    ws: &mut Workspace,
) -> Totals {
    let mut rows = rows;
    let mut t = Totals::default();
    while gather(data, &mut rows, ws) > 0 {
        add(&mut t, block_on(net, loss, scale, ws, Some(grad)));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::init::{InitConfig, init_net};
    use crate::mlp::Shape;
    use crate::train::CostMatrix;
    use crate::train::full_batch_pass::Blocks;
    use crate::train::kernel_reference::{self as reference, RefWorkspace};
    use crate::train::tests::toy;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn losses(n: usize) -> Vec<Loss> {
        let c: Vec<f64> = (0..n * n)
            .map(|k| {
                if k / n == k % n {
                    0.0
                } else {
                    1.0 + (k % 3) as f64
                }
            })
            .collect();
        vec![
            Loss::SumSquares,
            Loss::cross_entropy(),
            Loss::CrossEntropy {
                cost: Some(CostMatrix::new(n, c).unwrap()),
                cost_weight: 0.5,
            },
        ]
    }

    /// A data set of `rows` random rows of `n_in` inputs in [-1.2, 1.2]
    /// and `n_classes` labels.
    fn random(rows: usize, n_in: usize, n_classes: usize, seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = (0..rows * n_in)
            .map(|_| 2.4 * rng.random::<f64>() - 1.2)
            .collect();
        let y = (0..rows).map(|_| rng.random_range(0..n_classes)).collect();
        Dataset::new(x, y, n_in, n_classes).unwrap()
    }

    /// The tiled kernel, on every instruction set the processor has, gives
    /// the same bits as the plain kernel it replaced: gradients, losses,
    /// counts, for sizes with and without left-over chunks and samples.
    #[test]
    fn tiled_kernel_matches_the_plain_one_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (n_in, nh, n_out, rows) in [
            (6, 15, 9, 1008),
            (3, 13, 3, 300),
            (6, 15, 9, 37),
            (2, 1, 1, 5),
            (5, 17, 6, 129),
        ] {
            let data = random(rows, n_in, n_out, rows as u64);
            let shape = Shape {
                n_in,
                n_hidden: nh,
                n_out,
            };
            for loss in losses(n_out) {
                let net = init_net(
                    shape,
                    loss.output_kind(),
                    &vec![true; n_in],
                    &InitConfig { output_range: 1.0 },
                    &mut rng,
                )
                .unwrap();
                let mut rws = RefWorkspace::new(&net);
                let mut want = vec![0.0; shape.n_params()];
                let tw = reference::accumulate_impl(
                    &net,
                    &data,
                    &mut (0..rows),
                    &loss,
                    0.01,
                    &mut want,
                    &mut rws,
                );
                let ew = reference::evaluate_impl(&net, &data, &loss, &mut rws);
                for isa in Isa::available() {
                    let mut ws = Workspace::new(&net, isa);
                    let mut got = vec![0.0; shape.n_params()];
                    let t =
                        accumulate_gradient(&net, &data, 0..rows, &loss, 0.01, &mut got, &mut ws);
                    assert_eq!(t, tw, "{isa:?} {shape:?} {loss:?}");
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&got), bits(&want), "{isa:?} {shape:?}");
                    assert_eq!(evaluate(&net, &data, &loss, &mut ws), ew);
                    let mut blocks = Blocks::new(&net, &data, &loss, isa);
                    blocks.par_min = 2;
                    let mut full = vec![1.0; shape.n_params()];
                    assert_eq!(blocks.gradient(&net, &loss, 0.01, &mut full), tw);
                    assert_eq!(bits(&full), bits(&want), "blocks {isa:?} {shape:?}");
                }
            }
        }
    }

    /// The blocked full-batch gradient is the same on one thread and on
    /// four.
    #[test]
    fn blocked_gradient_does_not_depend_on_the_thread_count() {
        let data = toy(1000, 3);
        let net = crate::train::tests::toy_net(crate::mlp::OutputKind::Linear, 4);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut blocks = Blocks::new(&net, &data, &Loss::SumSquares, Isa::detect());
                blocks.par_min = 2;
                let mut g = vec![0.0; net.shape().n_params()];
                let t = blocks.gradient(&net, &Loss::SumSquares, 1.0, &mut g);
                (t, g.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
            })
        };
        assert_eq!(run(1), run(4));
    }
}
