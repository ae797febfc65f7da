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
//!   samples, inputs as columns), same bits as [`mlp`]; for nets of more
//!   than [`packed::SCREEN_OVER`] outputs the competitive layer is
//!   screened in 16-bit integers under a proven rounding bound and only
//!   the outputs close to the largest are summed again in `f64`
//!   (`packed::screen`): the same decisions, from a quarter of the bytes.
//! * `simd`: the vector of `f64` lanes the batch pass is written on
//!   (AVX-512, AVX2, portable), one IEEE operation per lane; which one
//!   runs is a `contact_simd::Isa` token, detected once by
//!   [`packed::PackedMlp::new`] (so [`NetEstimator`]) and by each training
//!   run's setup.
//! * [`scaling`]: inputs to [-1, 1] from the training set's ranges.
//! * [`init`]: Nguyen-Widrow initialization as MATLAB's `initnw`.
//! * [`train`]: data sets, losses (sum of squares; cross-entropy with an
//!   expected-cost term), MATLAB's `traingdx` ([`train::gdx`]), mini-batch
//!   Adam with early stopping ([`train::adam`]), per-epoch history.
//! * [`model_file`]: the self-describing model file, a format of the
//!   workspace's binary container (`contact_formats::container`, the one place that
//!   encodes bytes).
//! * [`estimator`]: the thin contact layer: samples of any task (a
//!   [`contact_core::TaskSchema`] and its [`contact_core::Sensed`] sample,
//!   up to [`estimator::MAX_INPUTS`] values) to inputs, outputs to states,
//!   the two presets, the contiguity cost matrix, [`NetEstimator`] (its
//!   batch calls in `estimator::batch`).
//! * [`confusion`]: the workspace's confusion matrix (paper orientation,
//!   undecided row, rates per state), contact-facing like [`estimator`];
//!   `contact-eval`'s metrics use it.
//! * [`sweep`]: the paper's model selection (hidden neurons, training-set
//!   size) as library functions.
//!
//! **Architecture invariants.** The crate knows no dimension: it depends
//! on `contact-core` (states, the sensed record, the task schema), not on
//! a geometry crate, and its tests train and read back a net of the
//! two-column toy task (`tests/nn/toy.rs`) as of the planar ones. `tanh`,
//! `mlp`, `packed`, `simd`, `scaling`, `init` and `train` know nothing
//! about contacts at all (no `contact_core` import). No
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
//! # Speed
//!
//! The training kernel (`train::kernel`, `train::backward_dots`, `train::full_batch_pass`)
//! tiles its loops by 16 samples, computes its dot products with
//! hand-written AVX2 or AVX-512 and gathers the training set into blocks
//! of 128 once per run (on rayon's pool from 4096 samples on); the batch
//! pass of [`packed`] runs one SIMD lane per sample, and its one-sample
//! decision of a wide net reads its output layer as 16-bit integers
//! (`vpmaddwd`) and sums in `f64` only the outputs that rounding could
//! make the largest (12-30-252: 15 KB of weights instead of 60 KB, which
//! stay in the first-level cache). Every sum keeps the
//! order of the plain kernel (kept for the tests, which compare bit for
//! bit on every instruction set the processor has and on one and two
//! threads). What each optimisation measured, side by side, with the
//! commands, is in `docs/performance.md`.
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

pub use confusion::{ClassificationSummary, ConfusionError, ConfusionMatrix, Rates};
pub use estimator::{
    NetError, NetEstimator, NetModel, Preset, StateLabel, Stopping, TrainOptions, TrainedNet,
    cost_matrix, train_net, train_net_with,
};
pub use mlp::{MAX_HIDDEN, Mlp, OutputKind, Shape};
pub use model_file::ModelFileError;
pub use scaling::Scaling;
pub use train::{EpochRecord, History, StopReason, TrainConfig};
