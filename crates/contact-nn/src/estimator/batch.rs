//! The net estimator's batch calls: many samples at once through the
//! batch pass of [`crate::packed`] (SIMD across samples), on the calling
//! thread or on rayon's, with the answers of one sample at a time
//! ([`NetEstimator::decide`], [`Estimator::estimate`], [`Scorer::scores`]),
//! bit for bit.
//!
//! A block of [`BLOCK_ROWS`] samples is laid out as six columns, one per
//! sensed value, and checked all at once; only a block with a non-finite
//! value or an orientation beyond `±pi` goes through the per-sample checks
//! of `decide` (the non-finite sample gets its error, an orientation is
//! wrapped). The scaling `u = gain (x - min) - 1` is applied by the pass
//! as it loads the columns.

use super::{N_INPUTS, NetEstimator};
use crate::packed::{BLOCK_ROWS, Decisions, InputMap, Logits};
use crate::simd::Isa;
use contact_model::{Estimate, EstimateError, Estimator, Scorer, SensedSample, StateIndex};
use rayon::prelude::*;

/// Samples per piece of the parallel batch calls
/// ([`NetEstimator::decide_batch_par`]): four blocks of the batch pass.
pub const PAR_PIECE: usize = 4 * BLOCK_ROWS;

/// A block of samples laid out for the batch pass
/// (`NetEstimator::blocks`).
struct Block<'a> {
    /// `N_INPUTS` columns of [`BLOCK_ROWS`] raw values.
    cols: &'a [f64],
    /// Index of its first sample.
    r0: usize,
    /// Samples in it.
    n: usize,
    /// Each sample's error, where the block needed the per-sample checks
    /// (else empty: no sample has one).
    bad: &'a [Option<EstimateError>],
    /// The instruction set to run on.
    isa: Isa,
    /// The input scaling.
    map: InputMap<'a>,
}

impl Block<'_> {
    /// The error of sample `r` of the block, if it has one.
    #[inline]
    fn bad(&self, r: usize) -> Option<EstimateError> {
        self.bad.get(r).cloned().flatten()
    }
}

/// Whether a block of columns (`N_INPUTS` of [`BLOCK_ROWS`], `n` rows)
/// holds a value that is not finite or an orientation beyond `±pi`: the
/// cases that `NetEstimator::inputs` treats one by one.
#[inline]
fn needs_care(cols: &[f64], n: usize) -> bool {
    const B: usize = BLOCK_ROWS;
    let mut any = false;
    for (i, col) in cols.chunks_exact(B).take(N_INPUTS).enumerate() {
        let limit = if i == 2 {
            std::f64::consts::PI
        } else {
            f64::MAX
        };
        any |= col[..n]
            .iter()
            .fold(false, |a, v| a | v.is_nan() | (v.abs() > limit));
    }
    any
}

impl NetEstimator {
    /// The decided state of each of many samples, into `out` (one per
    /// sample): the same answers as [`NetEstimator::decide`] one at a time
    /// (a non-finite sample gets its error), computed with SIMD across
    /// samples: blocks of [`BLOCK_ROWS`] samples are laid out as columns
    /// (one per sensed value), checked all at once (a block with a
    /// non-finite value or an orientation beyond `±pi` goes through the
    /// per-sample checks of `decide`), then scaled and decided by the
    /// batch pass of [`crate::packed`], the scaling applied as the columns
    /// are loaded. Allocation-free; on the calling thread
    /// ([`NetEstimator::decide_batch_par`] for all of rayon's).
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    pub fn decide_batch(
        &self,
        samples: &[SensedSample],
        out: &mut [Result<StateIndex, EstimateError>],
    ) {
        self.batch_into(samples, out, StateIndex);
    }

    /// [`NetEstimator::decide_batch`] with the samples split into pieces
    /// of [`PAR_PIECE`] run on rayon's threads: the same answers (each
    /// sample's depends on that sample only), whatever the number of
    /// threads. Allocation-free.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    pub fn decide_batch_par(
        &self,
        samples: &[SensedSample],
        out: &mut [Result<StateIndex, EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        samples
            .par_chunks(PAR_PIECE)
            .zip(out.par_chunks_mut(PAR_PIECE))
            .for_each(|(s, o)| self.decide_batch(s, o));
    }

    /// [`Estimator::estimate_batch`] with the samples split into pieces
    /// of [`PAR_PIECE`] run on rayon's threads: the same answers as one at
    /// a time, whatever the number of threads.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    pub fn estimate_batch_par(
        &self,
        samples: &[SensedSample],
        out: &mut [Result<Estimate, EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        samples
            .par_chunks(PAR_PIECE)
            .zip(out.par_chunks_mut(PAR_PIECE))
            .for_each(|(s, o)| self.estimate_batch(s, o));
    }

    /// The batch decisions as [`NetEstimator::decide_batch`] computes
    /// them, each written to `out` as `ok(state index)` or its error.
    pub(super) fn batch_into<T>(
        &self,
        samples: &[SensedSample],
        out: &mut [Result<T, EstimateError>],
        ok: impl Fn(usize) -> T,
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        let Some(p) = &self.packed else {
            for (s, o) in samples.iter().zip(out.iter_mut()) {
                *o = self.decide(s).map(|k| ok(k.0));
            }
            return;
        };
        let mut idx = [0usize; BLOCK_ROWS];
        self.blocks(samples, |b| {
            let os = &mut out[b.r0..b.r0 + b.n];
            let idx = &mut idx[..b.n];
            crate::packed::run(
                b.isa,
                p,
                b.cols,
                BLOCK_ROWS,
                b.n,
                b.map,
                &mut Decisions(idx),
            );
            for (r, (o, &k)) in os.iter_mut().zip(idx.iter()).enumerate() {
                *o = match b.bad(r) {
                    Some(e) => Err(e),
                    None => Ok(ok(k)),
                };
            }
        });
    }

    /// The net's outputs for each of many samples ([`Scorer::scores`]:
    /// linear outputs for the paper preset, softmax probabilities for the
    /// modern one), `n_states` per sample one sample after the other into
    /// `out`, and into `status` `Ok` or the sample's error (its scores are
    /// then NaN): the same bits as [`Scorer::scores`] one at a time,
    /// computed by the batch pass as [`NetEstimator::decide_batch`] is.
    /// Allocation-free for nets of up to [`super::MAX_STATES`] states.
    ///
    /// # Panics
    /// If `status` is not one per sample or `out` not `n_states` per
    /// sample (a programming error).
    pub fn scores_batch(
        &self,
        samples: &[SensedSample],
        out: &mut [f64],
        status: &mut [Result<(), EstimateError>],
    ) {
        let n_out = self.model.net.shape().n_out;
        assert_eq!(samples.len(), status.len(), "one status per sample");
        assert_eq!(
            out.len(),
            samples.len() * n_out,
            "n_states scores per sample"
        );
        let Some(p) = &self.packed else {
            for ((s, o), st) in samples.iter().zip(out.chunks_exact_mut(n_out)).zip(status) {
                *st = self.scores(s, o);
                if st.is_err() {
                    o.fill(f64::NAN);
                }
            }
            return;
        };
        let softmax = self.model.net.output() == crate::mlp::OutputKind::Softmax;
        self.blocks(samples, |b| {
            let os = &mut out[b.r0 * n_out..(b.r0 + b.n) * n_out];
            crate::packed::run(b.isa, p, b.cols, BLOCK_ROWS, b.n, b.map, &mut Logits(os));
            let st = &mut status[b.r0..b.r0 + b.n];
            for (r, (o, st)) in os.chunks_exact_mut(n_out).zip(st).enumerate() {
                *st = match b.bad(r) {
                    Some(e) => {
                        o.fill(f64::NAN);
                        Err(e)
                    }
                    None => {
                        if softmax {
                            crate::mlp::softmax_in_place(o);
                        }
                        Ok(())
                    }
                };
            }
        });
    }

    /// The samples as blocks of [`BLOCK_ROWS`] columns, one per sensed
    /// value (the last block padded with finite values), for the batch
    /// pass: each block is checked all at once, and one with a non-finite
    /// value or an orientation beyond `±pi` goes through the per-sample
    /// checks of [`NetEstimator::decide`] (a non-finite sample's columns
    /// are zeroed and it is marked with its error; an orientation is
    /// wrapped), then handed to `f`.
    fn blocks(&self, samples: &[SensedSample], mut f: impl FnMut(&Block<'_>)) {
        const B: usize = BLOCK_ROWS;
        let mut cols = [0.0f64; N_INPUTS * B];
        let mut bad: [Option<EstimateError>; B] = std::array::from_fn(|_| None);
        let map = InputMap {
            lo: &self.lo,
            gain: &self.gain,
            one: &self.one,
        };
        let isa = Isa::detect();
        for (q, ss) in samples.chunks(B).enumerate() {
            let n = ss.len();
            for (r, s) in ss.iter().enumerate() {
                for (i, v) in s.to_array().into_iter().enumerate() {
                    cols[i * B + r] = v;
                }
            }
            let care = needs_care(&cols, n);
            if care {
                for (r, s) in ss.iter().enumerate() {
                    bad[r] = s.check_finite().err();
                    if bad[r].is_some() {
                        for i in 0..N_INPUTS {
                            cols[i * B + r] = 0.0;
                        }
                    } else {
                        let phi = &mut cols[2 * B + r];
                        if phi.abs() > std::f64::consts::PI {
                            *phi = contact_model::geometry::wrap_angle(*phi);
                        }
                    }
                }
            }
            f(&Block {
                cols: &cols,
                r0: q * B,
                n,
                bad: if care { &bad[..n] } else { &[] },
                isa,
                map,
            });
        }
    }
}
