//! The training hot loops: forward and backward passes over blocks of
//! samples, laid out neuron-major (`h[j][s]`: neuron `j`, sample `s`), so
//! that every inner loop runs over a contiguous run of samples and
//! vectorizes. Reductions over samples use four fixed accumulators, so the
//! summation order, and with it every bit of the result, is the same on
//! every machine and thread count.

use super::{Dataset, Loss, Totals};
use crate::mlp::{Mlp, Shape, dot, sum};
use crate::tanh::tanh_in_place;

/// Samples per block.
pub(crate) const BLOCK: usize = 128;

/// Buffers for one block, made once per training run.
pub(crate) struct Workspace {
    /// Inputs, `n_in x BLOCK`.
    x: Vec<f64>,
    /// Labels of the block.
    labels: [usize; BLOCK],
    /// Hidden outputs, `n_hidden x BLOCK`.
    h: Vec<f64>,
    /// Hidden deltas, `n_hidden x BLOCK`.
    dh: Vec<f64>,
    /// Logits, then output deltas, `n_out x BLOCK`.
    z: Vec<f64>,
}

impl Workspace {
    pub(crate) fn new(net: &Mlp) -> Workspace {
        let s = net.shape();
        Workspace {
            x: vec![0.0; s.n_in * BLOCK],
            labels: [0; BLOCK],
            h: vec![0.0; s.n_hidden * BLOCK],
            dh: vec![0.0; s.n_hidden * BLOCK],
            z: vec![0.0; s.n_out * BLOCK],
        }
    }
}

/// Fill the block's inputs and labels from `rows`; returns the block size
/// (0 when `rows` is exhausted).
fn gather(data: &Dataset, rows: &mut dyn Iterator<Item = usize>, ws: &mut Workspace) -> usize {
    let n_in = data.n_in();
    let mut b = 0;
    while b < BLOCK {
        let Some(r) = rows.next() else { break };
        for (i, &v) in data.row(r).iter().enumerate() {
            ws.x[i * BLOCK + b] = v;
        }
        ws.labels[b] = data.label(r);
        b += 1;
    }
    debug_assert!(ws.x.len() == n_in * BLOCK);
    b
}

/// Forward pass of the first `b` samples of the block: `ws.h` and `ws.z`.
#[inline(always)]
fn forward(net: &Mlp, b: usize, ws: &mut Workspace) {
    let s = net.shape();
    let p = net.params();
    let (n_in, nh, n_out) = (s.n_in, s.n_hidden, s.n_out);
    let (w1, rest) = p.split_at(s.b1_at());
    let (b1, rest) = rest.split_at(nh);
    let (w2, b2) = rest.split_at(nh * n_out);
    for j in 0..nh {
        let hj = &mut ws.h[j * BLOCK..j * BLOCK + b];
        hj.fill(b1[j]);
        for i in 0..n_in {
            let w = w1[j * n_in + i];
            let xi = &ws.x[i * BLOCK..i * BLOCK + b];
            for (h, x) in hj.iter_mut().zip(xi) {
                *h += w * x;
            }
        }
        tanh_in_place(hj);
    }
    for k in 0..n_out {
        let zk = &mut ws.z[k * BLOCK..k * BLOCK + b];
        zk.fill(b2[k]);
        for j in 0..nh {
            let w = w2[k * nh + j];
            let hj = &ws.h[j * BLOCK..j * BLOCK + b];
            for (z, h) in zk.iter_mut().zip(hj) {
                *z += w * h;
            }
        }
    }
}

/// Loss and misclassification of `net` on every row of `data`, forward
/// only (the loss summed over rows). AVX2 where the processor has it, the
/// same bits either way.
pub(crate) fn evaluate(net: &Mlp, data: &Dataset, loss: &Loss, ws: &mut Workspace) -> Totals {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { evaluate_avx2(net, data, loss, ws) };
    }
    evaluate_impl(net, data, loss, ws)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn evaluate_avx2(net: &Mlp, data: &Dataset, loss: &Loss, ws: &mut Workspace) -> Totals {
    evaluate_impl(net, data, loss, ws)
}

#[inline(always)]
fn evaluate_impl(net: &Mlp, data: &Dataset, loss: &Loss, ws: &mut Workspace) -> Totals {
    let mut t = Totals::default();
    let mut rows = 0..data.len();
    loop {
        let b = gather(data, &mut rows, ws);
        if b == 0 {
            break;
        }
        forward(net, b, ws);
        let (l, wrong) = loss.block(&mut ws.z, BLOCK, &ws.labels, b, 1.0, false);
        t.loss += l;
        t.wrong += wrong;
        t.rows += b;
    }
    t
}

/// Add the gradient of the loss summed over `rows` of `data`, times
/// `scale`, into `grad` (same layout as the parameters), and return the
/// totals (loss summed over the rows, unscaled). AVX2 where the processor
/// has it, the same bits either way.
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
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { accumulate_avx2(net, data, &mut rows, loss, scale, grad, ws) };
    }
    accumulate_impl(net, data, &mut rows, loss, scale, grad, ws)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn accumulate_avx2(
    net: &Mlp,
    data: &Dataset,
    rows: &mut dyn Iterator<Item = usize>,
    loss: &Loss,
    scale: f64,
    grad: &mut [f64],
    ws: &mut Workspace,
) -> Totals {
    accumulate_impl(net, data, rows, loss, scale, grad, ws)
}

#[inline(always)]
fn accumulate_impl(
    net: &Mlp,
    data: &Dataset,
    rows: &mut dyn Iterator<Item = usize>,
    loss: &Loss,
    scale: f64,
    grad: &mut [f64],
    ws: &mut Workspace,
) -> Totals {
    let s: Shape = net.shape();
    let (n_in, nh, n_out) = (s.n_in, s.n_hidden, s.n_out);
    let w2 = &net.params()[s.w2_at()..s.b2_at()];
    let (gw1, grest) = grad.split_at_mut(s.b1_at());
    let (gb1, grest) = grest.split_at_mut(nh);
    let (gw2, gb2) = grest.split_at_mut(nh * n_out);
    let mut t = Totals::default();
    loop {
        let b = gather(data, rows, ws);
        if b == 0 {
            break;
        }
        forward(net, b, ws);
        // output deltas in place of the logits
        let (l, wrong) = loss.block(&mut ws.z, BLOCK, &ws.labels, b, scale, true);
        t.loss += l;
        t.wrong += wrong;
        t.rows += b;
        let d = &ws.z;
        for k in 0..n_out {
            gb2[k] += sum(&d[k * BLOCK..k * BLOCK + b]);
        }
        for j in 0..nh {
            let hj = &ws.h[j * BLOCK..j * BLOCK + b];
            let dhj = &mut ws.dh[j * BLOCK..j * BLOCK + b];
            dhj.fill(0.0);
            for k in 0..n_out {
                let dk = &d[k * BLOCK..k * BLOCK + b];
                gw2[k * nh + j] += dot(hj, dk);
                let w = w2[k * nh + j];
                for (e, dv) in dhj.iter_mut().zip(dk) {
                    *e += w * dv;
                }
            }
            for (e, h) in dhj.iter_mut().zip(hj) {
                *e *= 1.0 - h * h;
            }
            gb1[j] += sum(dhj);
            for i in 0..n_in {
                gw1[j * n_in + i] += dot(dhj, &ws.x[i * BLOCK..i * BLOCK + b]);
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::CostMatrix;
    use crate::train::tests::toy;

    /// The AVX2 and the baseline code give the same bits (no fused
    /// multiply-add, the same order), so a model does not depend on the
    /// processor it was trained on.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_and_baseline_kernels_agree_bit_for_bit() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        use crate::init::{InitConfig, init_net};
        use rand::SeedableRng;
        use rand_chacha::ChaCha8Rng;
        let data = toy(300, 1);
        let shape = Shape {
            n_in: 3,
            n_hidden: 13,
            n_out: 3,
        };
        let cost = CostMatrix::new(3, vec![0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0]).unwrap();
        for loss in [
            Loss::SumSquares,
            Loss::CrossEntropy {
                cost: Some(cost),
                cost_weight: 0.5,
            },
        ] {
            let net = init_net(
                shape,
                loss.output_kind(),
                &[true; 3],
                &InitConfig::default(),
                &mut ChaCha8Rng::seed_from_u64(2),
            )
            .unwrap();
            let mut ws = Workspace::new(&net);
            let mut g1 = vec![0.0; shape.n_params()];
            let mut g2 = vec![0.0; shape.n_params()];
            let t1 = accumulate_impl(&net, &data, &mut (0..300), &loss, 0.01, &mut g1, &mut ws);
            // SAFETY: AVX2 is present, checked above.
            let t2 = unsafe {
                accumulate_avx2(&net, &data, &mut (0..300), &loss, 0.01, &mut g2, &mut ws)
            };
            assert_eq!(t1, t2);
            assert_eq!(g1, g2);
            let e1 = evaluate_impl(&net, &data, &loss, &mut ws);
            // SAFETY: as above.
            let e2 = unsafe { evaluate_avx2(&net, &data, &loss, &mut ws) };
            assert_eq!(e1, e2);
        }
    }
}
