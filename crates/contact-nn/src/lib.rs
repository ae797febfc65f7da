//! The neural contact-state estimator of the paper's section 3, and a
//! better one, on a small general multilayer perceptron.
//!
//! # Code map
//!
//! * [`tanh`]: a fast, accurate `tanh` (and `exp` for `x <= 0`), no libm.
//! * [`mlp`]: the net: one hidden tanh layer of any width, linear or softmax
//!   outputs, one flat parameter vector; allocation-free forward pass.
//! * [`packed`]: a trained net re-laid out for one-sample speed (the
//!   estimation hot path) and a batch pass (`packed::batch`: SIMD across
//!   samples, inputs as columns), same bits as [`mlp`].
//! * `simd`: the vector of `f64` lanes the batch pass is written on
//!   (AVX-512, AVX2, portable), one IEEE operation per lane.
//! * [`scaling`]: inputs to [-1, 1] from the training set's ranges.
//! * [`init`]: Nguyen-Widrow initialization as MATLAB's `initnw`.
//! * [`train`]: data sets, losses (sum of squares; cross-entropy with an
//!   expected-cost term), MATLAB's `traingdx` ([`train::gdx`]), mini-batch
//!   Adam with early stopping ([`train::adam`]), per-epoch history.
//! * [`model_file`]: the self-describing model file, a format of the
//!   workspace's binary container (`contact-codec`, the one place that
//!   encodes bytes).
//! * [`estimator`]: the thin contact layer: samples to inputs, outputs to
//!   states, the two presets, the contiguity cost matrix, [`NetEstimator`]
//!   (its batch calls in `estimator::batch`).
//! * [`confusion`]: the workspace's confusion matrix (paper orientation,
//!   undecided row, rates per state), contact-facing like [`estimator`];
//!   `contact-eval`'s metrics use it.
//! * [`sweep`]: the paper's model selection (hidden neurons, training-set
//!   size) as library functions.
//!
//! **Architecture invariants.** `tanh`, `mlp`, `packed`, `simd`,
//! `scaling`, `init` and `train` know nothing about contacts (no
//! `contact_model` import). No
//! module does I/O: model files are bytes in and bytes out. Every random
//! process takes a seed, and results do not depend on the thread count.
//!
//! # The two presets ([`Preset`])
//!
//! * **Paper**: 6-15-9, tanh hidden, linear outputs, one-hot targets, sum of
//!   squared errors over the whole training set, Nguyen-Widrow
//!   initialization, MATLAB's `traingdx` with its defaults (lr 0.01,
//!   momentum 0.9, lr x1.05 after a decrease, x0.7 and the step rejected
//!   after a rise of more than 4%), 2000 epochs. With a validation set it
//!   stops as MATLAB does after 6 epochs without a new best validation
//!   error and keeps the best weights; on the block-corner task that stops
//!   it early (1008 training samples, seed 1: after 107 epochs, at 25% test
//!   error), so run it without one to reproduce the paper (8.7% +- 1.4%
//!   test error after 2000 epochs, 5 seeds, example `sweep`). That is the
//!   preset's policy, [`Preset::stopping`]: [`Preset::sample_sets`] gives
//!   it no validation set, and `contact train` and the reproduction
//!   harness both train through it.
//! * **Modern**: softmax outputs, cross-entropy plus `lambda = 1` times the
//!   expected contiguity cost `sum_d C[t][d] p_d` (`C` is 0 on the
//!   diagonal, 1 between contiguous states, 3 between non-contiguous ones;
//!   [`cost_matrix`]), mini-batch Adam (batch 32, step 0.01, L2 1e-4) with
//!   early stopping (patience 40 epochs) on the validation set, keeping the
//!   best weights.
//!
//! Why an expected-cost term rather than a class-weighted cross-entropy: a
//! class weight can only say which *true* states matter, while the paper's
//! concern is which *confusions* matter; the expected cost penalizes
//! exactly the probability put on a costly decision, in proportion to its
//! cost, and its gradient `lambda p_j (C[t][j] - E[C])` is cheap. The
//! decision stays the argmax (the competitive layer). Measured (example
//! `cost_ablation`, 5 seeds, 900 test samples each): on this task
//! non-contiguous confusions are already rare without it (0.07% to 0.18%
//! of test samples at 1x, 2x and 4x the uncertainty bounds), and
//! `lambda = 0, 1, 3` give the same misclassification (5.7-6.0%, 7.1-7.8%,
//! 11.2-11.8%) and non-contiguous rates within the seed spread: the states
//! a net confuses are the neighbouring ones. The term is kept (it costs
//! nothing) for tasks where that is not so.
//!
//! # Speed (measured on the project's 2-core machines, shared with other
//! builds, so wall times scatter; each figure names its command and the
//! load average, from `uptime`, when it was taken)
//!
//! **Training, paper preset** (6-15-9, full-batch `traingdx`, 2000 epochs,
//! 1008 samples). The training kernel (`train::kernel`) tiles its loops by
//! chunks of 16 samples so that sums stay in vector registers, computes
//! several dot products per pass with hand-written AVX-512 or AVX2
//! (`train::dots`; the compiler's own vectorization of them packed across
//! rows and spilled), runs the rest as AVX-512 where the processor has
//! it, gathers the training set into blocks of 128 once per run
//! (`train::blocks`), and adds the blocks' squared errors side by side.
//! Below 32 blocks a run with more than one rayon thread brings one helper
//! thread of its own that takes blocks of each pass from an atomic
//! counter (rayon's own hand-off, which injects every pass into the pool
//! and puts the trainer to sleep, cost tens of microseconds an epoch and
//! measured no faster than one thread); each thread computes into its own
//! copy of a block, so a helper that is descheduled delays the trainer by
//! at most one and a half blocks, and a helper late too often ends (see
//! `train::blocks`). **Every sum keeps the order of the plain kernel it
//! replaced**: a test compares gradients, losses and counts bit for bit
//! with that kernel (kept for the tests) on every instruction set the
//! processor has, tests train on one and two threads, and 18 model files
//! written by `contact train` (both presets, 15 and 40 hidden neurons,
//! block-corner and peg-in-hole, `RAYON_NUM_THREADS` 1 and 2) are the same
//! bytes before and after these changes (`train_cpu_time` model hash
//! `b8c017a76c15af81` on one and two threads).
//!
//! | measure (load) | before (commit d4c3a33) | after |
//! |---|---|---|
//! | `cargo run --release -p contact-nn --example callgrind -- train 3`, CPU time of the trainer's thread, one thread (5-8) | 166 ms | 157-165 ms |
//! | same, best wall time, with the helper / `RAYON_NUM_THREADS=1` (3.7-5) | 163 ms (one thread only) | 129-133 ms / 163 ms |
//! | `cargo bench -p contact-nn --bench train -- --warm-up-time 1 --measurement-time 3`, `train_1008/paper` (5.2-6.2) | 256-264 ms | 271-294 ms |
//! | same, `train_1008/modern` (5.2-6.2) | 35.4-35.9 ms | 32.5-33.0 ms |
//!
//! So on a machine whose other core is free the helper makes the paper
//! preset about 1.25 times faster (best wall times); under a load of 5
//! to 6 on the two cores the criterion means were 5-12% slower with it
//! than the single thread before (the helper then mostly shares a
//! processor). The aim of 100 ms is not reached on one core: without
//! fused multiply-add (which would change the bits) an epoch is about 610
//! multiply-adds a sample (225 forward, 384 backward) plus 15 `tanh` of
//! about 40 operations and a division each, about 1850 operations; at
//! two AVX-512 operations of eight lanes a cycle that is at least 116
//! cycles a sample, some 70 ms for the run at 3.3 GHz, and the run takes
//! about 2.3 times that; the division alone (15 a sample, about 1.2
//! cycles each) is some 10% of the run.
//!
//! **faer does not pay at these sizes**, measured with `cargo bench -p
//! contact-nn --bench faer --features faer-bench -- --warm-up-time 1
//! --measurement-time 3` (load 5-8): the five matrix products of one
//! epoch through faer 0.24 (`Par::Seq`) take 0.89 ms, eleven times this
//! crate's whole epoch (82 us: products, `tanh`, loss and all); glibc's
//! `tanh` over the hidden layer's 15 x 1008 values takes 0.22 ms alone
//! and 3.88 ms right after one faer product (the AVX-state hazard of the
//! dependency notes); this crate's vector `tanh` takes 29 us alone and
//! about 24 us after one (100 us including the 76 us product): no
//! slowdown. Its products also sum in their own, processor-dependent
//! order, which would tie the model bytes to the machine. faer stays out
//! of the library (the bench's optional dependency only).
//!
//! **Estimation.** [`NetEstimator::decide_batch`], `estimate_batch` and
//! [`NetEstimator::scores_batch`] run blocks of 256 samples as columns
//! through the batch pass of [`packed`], one SIMD lane per sample (eight
//! with AVX-512), the scaling applied as the columns load, the decisions
//! kept in vectors; [`NetEstimator::decide_batch_par`] and
//! `estimate_batch_par` split the samples over rayon's threads. The same
//! bits as one at a time (tested on every instruction set present, with
//! non-finite samples and remainders). Per sample, 10,008 samples:
//!
//! | measure (load) | before (commit d4c3a33) | after |
//! |---|---|---|
//! | `cargo run --release -p contact-nn --example callgrind -- batch 100`, CPU time (5-6) | 42.9 ns | 30-34 ns |
//! | same, `estimate-batch 100` (5-6) | 53 ns | 32-35 ns |
//! | `cargo bench -p contact-nn --bench estimate -- --warm-up-time 1 --measurement-time 3`, `estimate_6_15_9_batch/270` (5.4-5.7) | 17.9 us (66 ns) | 13.7 us (51 ns) |
//! | same, `batch/10008`, `estimate_batch/10008` (5.4-5.7) | - | 485 us (48 ns), 544 us (54 ns) |
//! | same, `par/10008`, `estimate_batch_par/10008`, two threads (5.4-5.7) | - | 451 us (45 ns), 520 us (52 ns) |
//! | same, `estimate_6_15_9_one` (5.4-5.7) | 124 ns | 131 ns (the one-sample path is unchanged) |
//!
//! The aim of 10 ns a sample is out of reach on one core and was not
//! reached on two under that load: a 6-15-9 pass is 225 multiplications
//! and 225 additions (no fused multiply-add, for the bits) and 15 `tanh`
//! of about 40 operations with a division: about 1000 vector operations
//! per group of eight lanes, at two a cycle some 64 cycles or 19 ns a
//! sample at 3.3 GHz; measured, the pass runs at about 1.6 times that.
//! Two idle cores would halve it (about 10-12 ns); under a load of 5 the
//! parallel call gained 7%. The aim of 40 ns for one sample is not
//! reached either: its latency is bounded by its chains (scaling, six
//! dependent additions, `tanh` with its division, then 16 dependent
//! additions per output, kept in order for the bits), about 120 cycles,
//! and a variant of the one-sample pass with the common shape's loops
//! compiled with fixed trip counts measured no faster (CPU time 76-81 ns
//! against 76-78 ns at load 5), so it was not kept.
//!
//! # Units
//! The net's inputs are the sensed sample `(x, y)` mm, `phi` rad,
//! `(fx, fy)` N, `tau` N mm, scaled per input to [-1, 1] over the training
//! set; its outputs are unitless scores, one per state.
//!
//! # Example
//!
//! Train the modern preset on simulated samples (a short run here) and
//! estimate a sample:
//!
//! ```
//! use contact_model::{Estimator, Task};
//! use contact_nn::estimator::SampleSets;
//! use contact_nn::train::Algorithm;
//! use contact_nn::{Preset, train_net};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/block-corner.toml");
//! let task = Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let sim = contact_sim::Simulator::new(&task);
//! let train: Vec<_> = sim.balanced(30, 1).unwrap().iter().map(|s| s.labelled()).collect();
//! let mut cfg = Preset::Modern.config(&task, 15).unwrap();
//! if let Algorithm::Adam(a) = &mut cfg.algorithm {
//!     a.epochs = 30;
//! }
//! let sets = SampleSets { train: &train, validation: None, test: None };
//! let trained = train_net(&task, sets, &cfg, "modern", 1, &mut |_| {}).unwrap();
//! let e = trained.estimator.estimate(&train[0].sensed).unwrap();
//! assert!(e.decision.is_some()); // the net always answers one state
//! ```

// every `unsafe` block states why it is sound, in a `// SAFETY:` comment
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod confusion;
pub mod estimator;
pub mod init;
pub mod mlp;
pub mod model_file;
pub mod packed;
pub mod scaling;
pub(crate) mod simd;
pub mod sweep;
pub mod tanh;
pub mod train;

/// The former name of [`ConfusionMatrix`], kept while `contact-cli`'s
/// `train` still uses it.
pub use confusion::ConfusionMatrix as Confusion;
pub use confusion::{ClassificationSummary, ConfusionError, ConfusionMatrix, Rates};
pub use estimator::{
    NetError, NetEstimator, NetModel, Preset, StateLabel, Stopping, TrainOptions, TrainedNet,
    cost_matrix, train_net, train_net_with,
};
pub use mlp::{MAX_HIDDEN, Mlp, OutputKind, Shape};
pub use model_file::ModelFileError;
pub use scaling::Scaling;
pub use train::{EpochRecord, History, StopReason, TrainConfig};
