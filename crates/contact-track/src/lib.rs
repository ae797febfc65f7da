//! Contact-state estimation along a motion.
//!
//! * [`tracker`]: the protocol ([`Tracker`]: reset, one step per sample
//!   with a posterior), and every snapshot estimator as a tracker
//!   ([`SnapshotTracker`]).
//! * [`transitions`]: the input-driven transition model: stay or move to a
//!   contiguous state, learned from labelled trajectories per class of the
//!   robot's command.
//! * [`filter`]: the hidden-Markov filter ([`HmmFilter`]) with a
//!   calibrated scorer's posterior times the analytical candidate set.
//! * [`smooth`]: offline passes: forward, fixed-lag smoother, Viterbi.
//! * [`calibrate`]: the scorer's temperature.
//! * [`metrics`]: per-step error, detection delay, spurious switches,
//!   non-contiguous confusions.
//!
//! Time steps are the stream's (1 ms in the engine's trajectories).

pub mod calibrate;
pub mod filter;
pub mod metrics;
pub mod smooth;
pub mod tracker;
pub mod transitions;

pub use filter::{HmmFilter, Observer};
pub use tracker::{SnapshotTracker, Tracker};
pub use transitions::{LabelledRun, Transitions, command_class};
