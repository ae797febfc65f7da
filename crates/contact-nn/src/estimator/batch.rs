//! The net estimator's batch calls: many samples at once through the
//! batch pass of [`crate::packed`] (SIMD across samples), with the answers
//! of one sample at a time ([`NetEstimator::decide`],
//! [`Estimator::estimate`]), bit for bit. Parallel work is the caller's
//! (each sample's answer is its own: `contact_eval::metrics::evaluate_par`,
//! the CLI and the Python package split batches over threads).
//!
//! A block of [`BLOCK_ROWS`] samples is laid out as columns, one per
//! sensed value of each sample in its canonical coordinates
//! ([`Sensed::canonical`]), and checked all at once; only a block with a
//! non-finite value goes through the per-sample checks of `decide` (the
//! non-finite sample gets its error). The scaling `u = gain (x - min) - 1`
//! is applied by the pass as it loads the columns.

use super::{MAX_INPUTS, NetEstimator};
use crate::packed::{BATCH_MAX_OUT, BLOCK_ROWS, Decisions, InputMap};
use contact_core::{EstimateError, Sensed};

/// A block of samples laid out for the batch pass
/// (`NetEstimator::blocks`).
struct Block<'a> {
    /// `S::width()` columns of [`BLOCK_ROWS`] raw values.
    cols: &'a [f64],
    /// Index of its first sample.
    r0: usize,
    /// Samples in it.
    n: usize,
    /// Each sample's error, where the block needed the per-sample checks
    /// (else empty: no sample has one).
    bad: &'a [Option<EstimateError>],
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

/// Whether a block of columns (`width` of [`BLOCK_ROWS`], `n` rows) holds
/// a value that is not finite: the case that `NetEstimator::inputs`
/// treats one by one.
#[inline]
fn needs_care(cols: &[f64], width: usize, n: usize) -> bool {
    const B: usize = BLOCK_ROWS;
    let mut any = false;
    for col in cols.chunks_exact(B).take(width) {
        any |= col[..n]
            .iter()
            .fold(false, |a, v| a | v.is_nan() | (v.abs() > f64::MAX));
    }
    any
}

impl<S: Sensed> NetEstimator<S> {
    /// The decided state of each of many samples, each written to `out`
    /// (one per sample) as `ok(state index)` or the sample's error: the
    /// same answers as [`NetEstimator::decide`] one at a time (a
    /// non-finite sample gets its error), computed with SIMD across
    /// samples: blocks of [`BLOCK_ROWS`] samples are laid out as columns
    /// (one per sensed value), checked all at once (a block with a
    /// non-finite value goes through the per-sample checks of `decide`),
    /// then scaled and decided by the batch pass of [`crate::packed`], the
    /// scaling applied as the columns are loaded. Allocation-free; the
    /// protocol's batch calls ([`Estimator::estimate_batch`],
    /// [`Estimator::decision_batch`]) are this.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    pub(super) fn batch_into<T>(
        &self,
        samples: &[S],
        out: &mut [Result<T, EstimateError>],
        ok: impl Fn(usize) -> T,
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        let packed = self
            .packed
            .as_ref()
            .filter(|p| p.shape().n_out <= BATCH_MAX_OUT);
        let Some(p) = packed else {
            // the one-sample pass, which holds any number of outputs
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
                p.isa(),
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

    /// The samples as blocks of [`BLOCK_ROWS`] columns, one per sensed
    /// value in canonical coordinates ([`Sensed::canonical`]; the last
    /// block padded with finite values), for the batch pass: each block is
    /// checked all at once, and one with a non-finite value goes through
    /// the per-sample checks of [`NetEstimator::decide`] (a non-finite
    /// sample's columns are zeroed and it is marked with its error), then
    /// handed to `f`.
    fn blocks(&self, samples: &[S], mut f: impl FnMut(&Block<'_>)) {
        const B: usize = BLOCK_ROWS;
        let width = S::width();
        let mut cols = [0.0f64; MAX_INPUTS * B];
        let mut bad: [Option<EstimateError>; B] = std::array::from_fn(|_| None);
        let map = InputMap {
            lo: &self.lo[..width],
            gain: &self.gain[..width],
            one: &self.one[..width],
        };
        for (q, ss) in samples.chunks(B).enumerate() {
            let n = ss.len();
            for (r, s) in ss.iter().enumerate() {
                let c = s.canonical();
                for i in 0..width {
                    cols[i * B + r] = c.value(i);
                }
            }
            let care = needs_care(&cols, width, n);
            if care {
                for (r, s) in ss.iter().enumerate() {
                    bad[r] = s.check_finite().err();
                    if bad[r].is_some() {
                        for i in 0..width {
                            cols[i * B + r] = 0.0;
                        }
                    }
                }
            }
            f(&Block {
                cols: &cols,
                r0: q * B,
                n,
                bad: if care { &bad[..n] } else { &[] },
                map,
            });
        }
    }
}
