//! The training kernel as it was before the tiled rewrite (commit
//! 20a1bd7), kept for the tests only: the fast kernel must give the same
//! bits as this plain one.

use super::kernel::BLOCK;
use super::{Dataset, Loss, Totals};
use crate::mlp::{Mlp, Shape, dot, sum};
use crate::tanh::tanh_in_place;

/// Buffers for one block, made once per training run.
pub(crate) struct RefWorkspace {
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

impl RefWorkspace {
    pub(crate) fn new(net: &Mlp) -> RefWorkspace {
        let s = net.shape();
        RefWorkspace {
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
fn gather(data: &Dataset, rows: &mut dyn Iterator<Item = usize>, ws: &mut RefWorkspace) -> usize {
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
fn forward(net: &Mlp, b: usize, ws: &mut RefWorkspace) {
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

#[inline(always)]
pub(crate) fn evaluate_impl(
    net: &Mlp,
    data: &Dataset,
    loss: &Loss,
    ws: &mut RefWorkspace,
) -> Totals {
    let mut t = Totals::default();
    let mut rows = 0..data.len();
    loop {
        let b = gather(data, &mut rows, ws);
        if b == 0 {
            break;
        }
        forward(net, b, ws);
        let (l, wrong) = loss.block(&mut ws.z, BLOCK, &ws.labels, b, 1.0, false, None);
        t.loss += l;
        t.wrong += wrong;
        t.rows += b;
    }
    t
}

#[inline(always)]
pub(crate) fn accumulate_impl(
    net: &Mlp,
    data: &Dataset,
    rows: &mut dyn Iterator<Item = usize>,
    loss: &Loss,
    scale: f64,
    grad: &mut [f64],
    ws: &mut RefWorkspace,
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
        let (l, wrong) = loss.block(&mut ws.z, BLOCK, &ws.labels, b, scale, true, None);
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
