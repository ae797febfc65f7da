//! The neural contact-state estimator of the paper's section 3, and a
//! better one, on a small general multilayer perceptron.
//!
//! # Code map
//!
//! * [`tanh`]: a fast, accurate `tanh` (and `exp` for `x <= 0`), no libm.
//! * [`mlp`]: the net: one hidden tanh layer of any width, linear or softmax
//!   outputs, one flat parameter vector; allocation-free forward pass.
//! * [`packed`]: a trained net re-laid out for one-sample speed (the
//!   estimation hot path), same bits as [`mlp`].
//! * [`scaling`]: inputs to [-1, 1] from the training set's ranges.
//! * [`init`]: Nguyen-Widrow initialization as MATLAB's `initnw`.
//! * [`train`]: data sets, losses (sum of squares; cross-entropy with an
//!   expected-cost term), MATLAB's `traingdx` ([`train::gdx`]), mini-batch
//!   Adam with early stopping ([`train::adam`]), per-epoch history.
//! * [`model_file`]: the self-describing model file (the only place that
//!   encodes bytes).
//! * [`estimator`]: the thin contact layer: samples to inputs, outputs to
//!   states, the two presets, the contiguity cost matrix, [`NetEstimator`].
//! * [`sweep`]: the paper's model selection (hidden neurons, training-set
//!   size) as library functions.
//!
//! **Architecture invariants.** `tanh`, `mlp`, `scaling`, `init` and
//! `train` know nothing about contacts (no `contact_model` import). No
//! module does I/O: model files are bytes in and bytes out. Every random
//! process takes a seed, and results do not depend on the thread count.
//!
//! # Units
//! The net's inputs are the sensed sample `(x, y)` mm, `phi` rad,
//! `(fx, fy)` N, `tau` N mm, scaled per input to [-1, 1] over the training
//! set; its outputs are unitless scores, one per state.

pub mod estimator;
pub mod init;
pub mod mlp;
pub mod model_file;
pub mod packed;
pub mod scaling;
pub mod sweep;
pub mod tanh;
pub mod train;

pub use estimator::{
    Confusion, NetError, NetEstimator, NetModel, Preset, StateLabel, TrainedNet, cost_matrix,
    train_net,
};
pub use mlp::{Mlp, OutputKind, Shape};
pub use model_file::ModelFileError;
pub use scaling::Scaling;
pub use train::{EpochRecord, History, StopReason, TrainConfig};
