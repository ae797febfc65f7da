//! The neural contact-state estimator of the paper's section 3, and a
//! better one, on a small general multilayer perceptron.
//!
//! # Code map
//!
//! * [`tanh`]: a fast, accurate `tanh` (and `exp` for `x <= 0`), no libm.
//! * [`mlp`]: the net: one hidden tanh layer of any width, linear or softmax
//!   outputs, one flat parameter vector; allocation-free forward pass.
//! * [`packed`]: a trained net re-laid out for one-sample speed (the
//!   estimation hot path) and a batch pass (SIMD across samples), same
//!   bits as [`mlp`].
//! * [`scaling`]: inputs to [-1, 1] from the training set's ranges.
//! * [`init`]: Nguyen-Widrow initialization as MATLAB's `initnw`.
//! * [`train`]: data sets, losses (sum of squares; cross-entropy with an
//!   expected-cost term), MATLAB's `traingdx` ([`train::gdx`]), mini-batch
//!   Adam with early stopping ([`train::adam`]), per-epoch history.
//! * [`model_file`]: the self-describing model file, a format of the
//!   workspace's binary container (`contact-codec`, the one place that
//!   encodes bytes).
//! * [`estimator`]: the thin contact layer: samples to inputs, outputs to
//!   states, the two presets, the contiguity cost matrix, [`NetEstimator`].
//! * [`confusion`]: the workspace's confusion matrix (paper orientation,
//!   undecided row, rates per state), contact-facing like [`estimator`];
//!   `contact-eval`'s metrics use it.
//! * [`sweep`]: the paper's model selection (hidden neurons, training-set
//!   size) as library functions.
//!
//! **Architecture invariants.** `tanh`, `mlp`, `scaling`, `init` and
//! `train` know nothing about contacts (no `contact_model` import). No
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
//! builds, so wall times scatter; each figure names its command)
//!
//! **Training, paper preset** (6-15-9, full-batch `traingdx`, 2000 epochs,
//! 1008 samples). The training kernel (`train::kernel`) tiles its loops by
//! chunks of 16 samples so that sums stay in vector registers, computes
//! several dot products per pass with hand-written AVX2 (the compiler's
//! own vectorization of them packed across rows and spilled), runs the
//! rest as AVX-512 where the processor has it, gathers the training set
//! into blocks once per run, and adds the blocks' squared errors side by
//! side. **Every sum keeps the order of the plain kernel it replaced**: a
//! test compares gradients, losses and counts bit for bit with that
//! kernel (kept for the tests) on every instruction set the processor
//! has, and the model bytes of the runs below are the same before and
//! after (model hash `0e4a53d71ee9efec`); `cargo xtask regression` gives
//! the recorded 0.1089 / 0.0617 / 0.0857 exactly.
//!
//! | measure | before (commit 20a1bd7) | after |
//! |---|---|---|
//! | `cargo bench -p contact-nn --bench train`, `train_1008/paper` | 239 ms (quiet), 288-323 ms (loaded) | 214-237 ms (same loaded runs) |
//! | same, `train_1008/modern` | 30-43 ms | 21-23 ms |
//! | `RAYON_NUM_THREADS=1 cargo run --release -p contact-nn --example train_cpu_time`, best CPU time | 226-259 ms | 168-187 ms |
//!
//! That is about 85 us an epoch, 85 ns (about 240 cycles at 2.9 GHz) a
//! sample. The brief's aim of 100 ms is not reached on one core: without
//! fused multiply-add (which would change the bits) the processor does 8
//! double-precision additions or multiplications a cycle, and an epoch is
//! about 610 multiply-adds a sample (225 forward, 384 backward) plus 15
//! `tanh` (about 28 operations and a division each): about 1650
//! operations, some 200 cycles a sample, 140 ms for the run. Two threads
//! would halve that on an idle machine, but the per-epoch hand-off to
//! rayon's threads and back ate the gain (with the 8 blocks run in
//! parallel, best wall time of the `train_cpu_time` example: 170 ms on two
//! threads, 174-182 ms with `RAYON_NUM_THREADS=1`), and when the other core
//! was busy the `train` bench took up to 394 ms on two threads where one
//! took 234 ms; so the blocks run in
//! parallel only from 32 blocks (4096 samples) on. The bits do not depend
//! on it (tests train on one and two threads).
//!
//! **faer does not pay at these sizes**, measured with `cargo bench -p
//! contact-nn --bench faer --features faer-bench`: the five matrix products
//! of one epoch through faer 0.24 (`Par::Seq`) take 1.06 ms, twelve times
//! this crate's whole epoch (products, `tanh`, loss and all); glibc's
//! `tanh` over the hidden layer's 15 x 1008 values takes 0.26 ms alone and
//! 4.06 ms right after one faer product (the AVX-state hazard of the
//! dependency notes; this crate's own vector `tanh` showed no slowdown).
//! Its products also sum in their own, processor-dependent order, which
//! would tie the model bytes to the machine. faer stays out of the library
//! (the bench's optional dependency only).
//!
//! **Estimation.** [`NetEstimator::decide_batch`] (and `estimate_batch`)
//! runs eight samples at a time through [`packed::PackedMlp::argmax_batch`],
//! one SIMD lane per sample, the same bits as one at a time (tested on
//! every instruction set present). `cargo bench -p contact-nn --bench
//! estimate`: 270 samples one at a time 28.2-29.5 us (105-109 ns each),
//! through the batch API 22.4-25.6 us (83-95 ns each); one sample 93-128
//! ns (the one-sample path is unchanged). The aims of 10 ns a sample and
//! 40 ns for one are out of reach in double precision without fused
//! multiply-add: a 6-15-9 forward pass is about 900 operations (450 for
//! the products, about 30 per `tanh`), at 8 a cycle some 110 cycles or
//! 38 ns a sample at best, and one sample's latency is bounded by its
//! chains (inputs, `tanh` with its division, then 16 dependent additions
//! per output, kept in order for the bits).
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
pub use mlp::{Mlp, OutputKind, Shape};
pub use model_file::ModelFileError;
pub use scaling::Scaling;
pub use train::{EpochRecord, History, StopReason, TrainConfig};
