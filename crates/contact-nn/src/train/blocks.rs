//! The full-batch pass of [`super::gdx`]: the training set gathered into
//! blocks of [`BLOCK`] samples once per run, each with its own workspace
//! and gradient buffer, the blocks' sums added in block order afterwards
//! (see [`super::kernel`] for the order within a block), so that the
//! result is the same bits whichever thread computed which block.
//!
//! **Threads.** An epoch of the paper preset (8 blocks, about 80 us of
//! arithmetic) is too short for rayon's hand-off: the trainer's thread is
//! not one of rayon's workers, so each parallel pass is injected into the
//! pool and the trainer sleeps until it is done, tens of microseconds of
//! wake-ups per epoch (measured: no faster than one thread). So a
//! training run with fewer than [`PAR_MIN_BLOCKS`] blocks and more than
//! one rayon thread (`rayon::current_num_threads`) brings one helper
//! thread of its own ([`Blocks::with_helper`]), which waits for each pass
//! spinning for a few microseconds, then asleep until the trainer wakes
//! it, and both threads take the next unclaimed
//! block from an atomic counter until none is left: a helper that is
//! descheduled leaves its share to the trainer, and the trainer only ever
//! waits for a block the helper is computing, for at most one and a half
//! times its own slowest block of the pass, after which it computes that
//! block itself (each thread computes into its own copy of the block's
//! buffers, so a late helper disturbs nothing; the trainer takes the
//! helper's result only when it was finished in time). A helper late in
//! more than [`STRIKES`] passes and one in [`LATE_SHARE`] (it shares a
//! processor with the trainer or with other work) ends for the rest of
//! the run. Larger sets run
//! their blocks on rayon's pool instead.

use super::kernel::{BLOCK, Isa, Workspace, add, block_on, gather};
use super::{Dataset, Loss, Totals};
use crate::mlp::Mlp;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// One block's gathered samples and buffers, its gradient, its totals.
struct Slot {
    ws: Workspace,
    g: Vec<f64>,
    t: Totals,
}

/// A block as the two threads see it: two copies of its samples and
/// buffers, so that neither ever waits for the other's, and the passes
/// in which the helper claimed and finished it.
struct Block {
    /// The trainer's copy.
    mine: Mutex<Slot>,
    /// The helper's copy.
    theirs: Mutex<Slot>,
    /// Pass (plus one) in which the helper last claimed the block.
    claimed: AtomicU64,
    /// Pass (plus one) in which the helper last finished it.
    finished: AtomicU64,
}

/// A data set gathered into blocks once (see the module docs).
pub(crate) struct Blocks {
    pub(super) isa: Isa,
    blocks: Vec<Block>,
    /// Fewest blocks run on rayon's pool (see [`PAR_MIN_BLOCKS`]).
    pub(super) par_min: usize,
    /// The helper thread's side of a pass.
    shared: Shared,
}

/// What the trainer and its helper share.
struct Shared {
    /// Whether a helper is running (set by [`Blocks::with_helper`]).
    helping: AtomicBool,
    /// Asks the helper to end.
    stop: AtomicBool,
    /// Whether the helper is (about to be) asleep, waiting for a pass.
    sleeping: AtomicBool,
    /// The helper thread, to wake it.
    thread: Mutex<Option<std::thread::Thread>>,
    /// Passes in which the helper was late with a block.
    strikes: AtomicU32,
    /// The claim counter: the pass (plus one) in the high 32 bits, the
    /// next block in the low ones.
    ticket: AtomicU64,
    /// The current pass (plus one), its weights and gradient scale; held
    /// only to copy them.
    job: Mutex<Option<(u64, Mlp, f64)>>,
}

/// Fewest blocks for which the full-batch pass runs on rayon's pool
/// (4096 samples) rather than on the run's own helper thread (see the
/// module docs). The result is the same bits either way.
pub(crate) const PAR_MIN_BLOCKS: usize = 32;

/// Passes with the helper late (a block it claimed not done after one
/// and a half times the trainer's slowest block) that a run tolerates,
/// at least; beyond that and one pass in [`LATE_SHARE`], the helper ends
/// for the rest of the run.
const STRIKES: u32 = 4;
/// See [`STRIKES`].
const LATE_SHARE: u32 = 50;

/// Spins of the helper waiting for a pass before it sleeps (a few
/// microseconds: the trainer's work between two passes of the paper
/// preset is about one; a helper that spun longer would only take the
/// processor from other work, and, on a busy machine, from the trainer).
const SPINS: u32 = 200;

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // a poisoned lock means a panic elsewhere, which propagates there;
    // the data itself is plain numbers, always in a usable state
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Compute one block into `slot`.
fn compute(isa: Isa, slot: &mut Slot, net: &Mlp, loss: &Loss, scale: f64) {
    let Slot { ws, g, t } = slot;
    g.fill(0.0);
    *t = block_on(isa, net, loss, scale, ws, Some(g));
}

impl Blocks {
    /// All rows of `data`, in order, for `net`'s shape and `loss` (the
    /// one [`Blocks::gradient`] must then be given).
    pub(crate) fn new(net: &Mlp, data: &Dataset, loss: &Loss) -> Blocks {
        let slot = |rows: &mut std::ops::Range<usize>| {
            let mut ws = Workspace::new(net);
            if gather(data, rows, &mut ws) == 0 {
                return None;
            }
            if let Loss::SumSquares = loss {
                ws.terms = vec![0.0; net.shape().n_out * BLOCK];
            }
            Some(Slot {
                ws,
                g: vec![0.0; net.shape().n_params()],
                t: Totals::default(),
            })
        };
        let mut rows = 0..data.len();
        let mut blocks = Vec::new();
        while let Some(mine) = slot(&mut rows) {
            let start = rows.start - mine.ws_rows();
            let theirs = slot(&mut (start..rows.start)).expect("the same rows again");
            blocks.push(Block {
                mine: Mutex::new(mine),
                theirs: Mutex::new(theirs),
                claimed: AtomicU64::new(0),
                finished: AtomicU64::new(0),
            });
        }
        Blocks {
            isa: Isa::detect(),
            blocks,
            par_min: PAR_MIN_BLOCKS,
            shared: Shared {
                helping: AtomicBool::new(false),
                stop: AtomicBool::new(false),
                strikes: AtomicU32::new(0),
                sleeping: AtomicBool::new(false),
                thread: Mutex::new(None),
                ticket: AtomicU64::new(0),
                job: Mutex::new(None),
            },
        }
    }

    /// Run `f` (which calls [`Blocks::gradient`]) with a helper thread
    /// sharing the passes when that pays (more than one rayon thread,
    /// 2 to [`PAR_MIN_BLOCKS`] blocks; see the module docs); the helper
    /// ends when `f` returns or unwinds.
    pub(crate) fn with_helper<R>(&self, loss: &Loss, f: impl FnOnce() -> R) -> R {
        let n = self.blocks.len();
        if rayon::current_num_threads() < 2 || n < 2 || n >= self.par_min {
            return f();
        }
        /// Ends the helper however `f` ends.
        struct Stop<'a>(&'a Shared);
        impl Drop for Stop<'_> {
            fn drop(&mut self) {
                self.0.helping.store(false, Ordering::Release);
                self.0.stop.store(true, Ordering::SeqCst);
                if let Some(h) = lock(&self.0.thread).take() {
                    h.unpark();
                }
            }
        }
        let sh = &self.shared;
        sh.stop.store(false, Ordering::Release);
        sh.strikes.store(0, Ordering::Relaxed);
        std::thread::scope(|s| {
            let h = s.spawn(|| self.helper(loss));
            *lock(&sh.thread) = Some(h.thread().clone());
            let _stop = Stop(sh);
            sh.helping.store(true, Ordering::Release);
            f()
        })
    }

    /// The helper thread: waits for a pass, takes blocks of it until none
    /// is left, until told to stop. It computes only into its own copies
    /// and only with the weights of the pass its tickets are of.
    fn helper(&self, loss: &Loss) {
        let sh = &self.shared;
        let n = self.blocks.len() as u64;
        let mut net: Option<Mlp> = None;
        let mut have = 0u64; // the pass whose weights `net` holds
        let mut scale = 1.0;
        let mut spins = 0u32;
        while !sh.stop.load(Ordering::Acquire) {
            let t = sh.ticket.load(Ordering::Acquire);
            if t >> 32 == 0 || t & 0xffff_ffff >= n {
                if spins < SPINS {
                    spins += 1;
                    std::hint::spin_loop();
                } else {
                    // no pass for a while: sleep until the trainer
                    // publishes one (or a millisecond passes)
                    sh.sleeping.store(true, Ordering::SeqCst);
                    let t2 = sh.ticket.load(Ordering::SeqCst);
                    if t2 == t && !sh.stop.load(Ordering::SeqCst) {
                        std::thread::park_timeout(std::time::Duration::from_millis(1));
                    }
                    sh.sleeping.store(false, Ordering::SeqCst);
                    spins = 0;
                }
                continue;
            }
            spins = 0;
            if t >> 32 != have {
                let job = lock(&sh.job);
                let Some((p, m, s)) = job.as_ref() else {
                    continue;
                };
                match &mut net {
                    Some(x) => x.params_mut().copy_from_slice(m.params()),
                    None => net = Some(m.clone()),
                }
                (have, scale) = (*p, *s);
                continue;
            }
            let t = sh.ticket.fetch_add(1, Ordering::AcqRel);
            let (p, i) = (t >> 32, (t & 0xffff_ffff) as usize);
            if p != have || i >= self.blocks.len() {
                // a ticket of another pass, or none left: the trainer
                // computes that block itself
                continue;
            }
            let b = &self.blocks[i];
            b.claimed.store(p, Ordering::Release);
            {
                let net = net.as_ref().expect("weights copied above");
                compute(self.isa, &mut lock(&b.theirs), net, loss, scale);
            }
            b.finished.store(p, Ordering::Release);
        }
    }

    /// Write the gradient of the loss summed over all rows, times `scale`,
    /// into `grad` (overwritten), and return the totals: the same bits as
    /// zeroing `grad` and calling [`super::accumulate_gradient`] on all
    /// rows, whatever the number of threads.
    pub(crate) fn gradient(&self, net: &Mlp, loss: &Loss, scale: f64, grad: &mut [f64]) -> Totals {
        let n = self.blocks.len();
        let sh = &self.shared;
        let isa = self.isa;
        // which blocks the helper computed in this pass
        let mut theirs = vec![false; n];
        if sh.helping.load(Ordering::Acquire) {
            let pass = {
                let mut job = lock(&sh.job);
                let pass = job.as_ref().map_or(0, |j| j.0) + 1;
                match &mut *job {
                    Some((p, m, s)) => {
                        m.params_mut().copy_from_slice(net.params());
                        (*p, *s) = (pass, scale);
                    }
                    None => *job = Some((pass, net.clone(), scale)),
                }
                pass
            };
            sh.ticket.store(pass << 32, Ordering::SeqCst);
            if sh.sleeping.load(Ordering::SeqCst)
                && let Some(h) = lock(&sh.thread).as_ref()
            {
                h.unpark();
            }
            let mut mine = vec![false; n];
            let mut late = false;
            let mut slowest = std::time::Duration::ZERO;
            loop {
                let t = sh.ticket.fetch_add(1, Ordering::AcqRel);
                let i = (t & 0xffff_ffff) as usize;
                if i >= n {
                    break;
                }
                let t0 = std::time::Instant::now();
                compute(isa, &mut lock(&self.blocks[i].mine), net, loss, scale);
                slowest = slowest.max(t0.elapsed());
                mine[i] = true;
            }
            // wait for the blocks the helper is computing about as long as
            // one takes; compute the others (and any it is late with) here
            let wait = if slowest.is_zero() {
                std::time::Duration::from_micros(50)
            } else {
                slowest + slowest / 2
            };
            let deadline = std::time::Instant::now() + wait;
            for i in (0..n).filter(|&i| !mine[i]) {
                let b = &self.blocks[i];
                let done = || b.finished.load(Ordering::Acquire) == pass;
                while !done()
                    && b.claimed.load(Ordering::Acquire) == pass
                    && std::time::Instant::now() < deadline
                {
                    std::hint::spin_loop();
                }
                if done() {
                    theirs[i] = true;
                } else {
                    late |= b.claimed.load(Ordering::Acquire) == pass;
                    compute(isa, &mut lock(&b.mine), net, loss, scale);
                }
            }
            // a helper late in more than one pass in LATE_SHARE shares a
            // processor (the machine is busy): it costs more than it
            // brings, so it ends and the passes run on this thread alone
            let strikes = sh.strikes.load(Ordering::Relaxed) + u32::from(late);
            sh.strikes.store(strikes, Ordering::Relaxed);
            if strikes > STRIKES.max(pass as u32 / LATE_SHARE) {
                sh.helping.store(false, Ordering::Release);
                sh.stop.store(true, Ordering::Release);
            }
        } else if rayon::current_num_threads() > 1 && n >= self.par_min.max(2) {
            self.blocks
                .par_iter()
                .for_each(|b| compute(isa, &mut lock(&b.mine), net, loss, scale));
        } else {
            for b in &self.blocks {
                compute(isa, &mut lock(&b.mine), net, loss, scale);
            }
        }
        let slots: Vec<MutexGuard<'_, Slot>> = self
            .blocks
            .iter()
            .zip(&theirs)
            .map(|(b, &t)| lock(if t { &b.theirs } else { &b.mine }))
            .collect();
        let losses = losses(&slots);
        grad.fill(0.0);
        let mut t = Totals::default();
        for (s, l) in slots.iter().zip(losses) {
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

impl Slot {
    /// Samples gathered in it.
    fn ws_rows(&self) -> usize {
        self.ws.rows()
    }
}

/// Each block's loss from its squared errors, when it kept them: the sum
/// `((0 + t[0][0]) + t[0][1]) + ...` over outputs, then samples, as
/// [`Loss::block`] adds them, but all blocks' sums side by side so that
/// their additions overlap.
#[allow(clippy::needless_range_loop)] // one index into every block
fn losses(slots: &[MutexGuard<'_, Slot>]) -> Vec<Option<f64>> {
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
