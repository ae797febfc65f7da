//! The full-batch pass of [`super::gdx`]: the training set gathered into
//! blocks of [`BLOCK`] samples once per run, each with its own workspace
//! and gradient buffer, the blocks' sums added in block order afterwards
//! (see [`super::kernel`] for the order within a block), so that the
//! result is the same bits whichever thread computed which block.
//!
//! **Threads.** From [`PAR_MIN_BLOCKS`] blocks on (4096 samples), with
//! more than one rayon thread, the blocks of a pass run on rayon's pool;
//! smaller sets run on the trainer's thread alone. An epoch of the paper
//! preset (8 blocks, about 80 us of arithmetic) is too short for rayon's
//! hand-off (each pass injected into the pool, the trainer asleep until it
//! is done: tens of microseconds an epoch, measured no faster than one
//! thread). A helper thread of the run's own that shared the blocks of
//! each pass was tried and removed: 1.25 times faster on an otherwise
//! idle machine, 16-22% slower under the machine's normal load
//! (`docs/performance.md`).

use super::kernel::{BLOCK, Isa, Workspace, add, block_on, gather};
use super::{Dataset, Loss, Totals};
use crate::mlp::Mlp;
use rayon::prelude::*;

/// One block's gathered samples and buffers, its gradient, its totals.
struct Slot {
    ws: Workspace,
    g: Vec<f64>,
    t: Totals,
}

/// A data set gathered into blocks once (see the module docs).
pub(crate) struct Blocks {
    blocks: Vec<Slot>,
    /// Fewest blocks run on rayon's pool (see [`PAR_MIN_BLOCKS`]).
    pub(super) par_min: usize,
}

/// Fewest blocks for which the full-batch pass runs on rayon's pool
/// (4096 samples) rather than on the trainer's thread (see the module
/// docs). The result is the same bits either way.
pub(crate) const PAR_MIN_BLOCKS: usize = 32;

/// Compute one block into `slot`.
fn compute(slot: &mut Slot, net: &Mlp, loss: &Loss, scale: f64) {
    let Slot { ws, g, t } = slot;
    g.fill(0.0);
    *t = block_on(net, loss, scale, ws, Some(g));
}

impl Blocks {
    /// All rows of `data`, in order, for `net`'s shape and `loss` (the
    /// one [`Blocks::gradient`] must then be given), the kernels to run on
    /// `isa` (the run's).
    pub(crate) fn new(net: &Mlp, data: &Dataset, loss: &Loss, isa: Isa) -> Blocks {
        let mut rows = 0..data.len();
        let mut blocks = Vec::new();
        loop {
            let mut ws = Workspace::new(net, isa);
            if gather(data, &mut rows, &mut ws) == 0 {
                break;
            }
            if let Loss::SumSquares = loss {
                ws.terms = vec![0.0; net.shape().n_out * BLOCK];
            }
            blocks.push(Slot {
                ws,
                g: vec![0.0; net.shape().n_params()],
                t: Totals::default(),
            });
        }
        Blocks {
            blocks,
            par_min: PAR_MIN_BLOCKS,
        }
    }

    /// Write the gradient of the loss summed over all rows, times `scale`,
    /// into `grad` (overwritten), and return the totals: the same bits as
    /// zeroing `grad` and calling [`super::accumulate_gradient`] on all
    /// rows, whatever the number of threads.
    pub(crate) fn gradient(
        &mut self,
        net: &Mlp,
        loss: &Loss,
        scale: f64,
        grad: &mut [f64],
    ) -> Totals {
        if rayon::current_num_threads() > 1 && self.blocks.len() >= self.par_min.max(2) {
            self.blocks
                .par_iter_mut()
                .for_each(|b| compute(b, net, loss, scale));
        } else {
            for b in &mut self.blocks {
                compute(b, net, loss, scale);
            }
        }
        let losses = losses(&self.blocks);
        grad.fill(0.0);
        let mut t = Totals::default();
        for (s, l) in self.blocks.iter().zip(losses) {
            for (a, v) in grad.iter_mut().zip(&s.g) {
                *a += v;
            }
            let mut u = s.t;
            if let Some(l) = l {
                u.loss = l;
            }
            add(&mut t, u);
        }
        t
    }
}

/// Each block's loss from its squared errors, when it kept them: the sum
/// `((0 + t[0][0]) + t[0][1]) + ...` over outputs, then samples, as
/// [`Loss::block`] adds them, but all blocks' sums side by side so that
/// their additions overlap.
#[allow(clippy::needless_range_loop)] // one index into every block
fn losses(slots: &[Slot]) -> Vec<Option<f64>> {
    /// Blocks added up side by side.
    const SIDE: usize = 8;
    let mut out: Vec<Option<f64>> = vec![None; slots.len()];
    let kept: Vec<usize> = (0..slots.len())
        .filter(|&i| !slots[i].ws.terms.is_empty())
        .collect();
    let Some(&first) = kept.first() else {
        return out;
    };
    let len = slots[first].ws.terms.len();
    // a block's terms past its samples are 0 (never written), and adding
    // +0 to a sum of squares started at +0 changes no bit: all blocks run
    // over the whole `n_out x BLOCK`
    let zeros = vec![0.0; len];
    for group in kept.chunks(SIDE) {
        let t: [&[f64]; SIDE] = std::array::from_fn(|q| {
            group
                .get(q)
                .map_or(&zeros[..], |&i| &slots[i].ws.terms[..len])
        });
        let mut l = [0.0f64; SIDE];
        for m in 0..len {
            for q in 0..SIDE {
                l[q] += t[q][m];
            }
        }
        for (q, &i) in group.iter().enumerate() {
            out[i] = Some(l[q]);
        }
    }
    out
}
