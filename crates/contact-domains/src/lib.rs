//! The analytical contact-state estimator of the paper's section 2.
//!
//! **Off-line**, for every basic contact of the task, the configuration
//! observation domain `DC` ([`config`]) and the force realization domain
//! `DGr` ([`force`]) are built in closed form from the task file's bounds:
//! no sampling, so a different task file gives different domains with no
//! code change, in microseconds. **On-line**, a sensed sample
//! `(x, y, phi, fx, fy, tau)` is tested against the `DC` of every basic
//! contact; a state is compatible with the configuration when every
//! contact of one of its realizations is; when more than one state
//! remains, the force sensor's box `U_g` is tested against each remaining
//! state's `DGr`. The answer is the set of compatible states; an empty set
//! means the data contradicts the model.
//!
//! **On-line cost.** The test runs on tables compiled off-line
//! ([`bit_tables`]: the contacts, windows and realizations as bits, in a
//! machine word for tasks of at most 64 of each, every shipped one, else
//! in sets of any size, [`bits`]; the same answers either way,
//! [`AnalyticEstimator::general`] is the second). The realizations come
//! from [`realizations`].
//!
//! **Soundness.** Every approximation is an outer one (documented in each
//! module), so on data drawn from the same uncertainty model the true state
//! is never excluded. `tests/domains/soundness.rs` checks it on simulated samples.
//!
//! ```
//! use contact_model::{Estimator, SensedSample, Task};
//! let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/block-corner.toml")).unwrap();
//! let task = Task::from_toml_str(&text, "block-corner.toml").unwrap();
//! let est = contact_domains::AnalyticEstimator::new(&task);
//! // block flat on the floor, pushed down: bottom side on the floor (state 2)
//! let s = SensedSample { x: 5.0, y: 0.0, phi: 0.0, fx: 0.0, fy: 10.0, tau: 0.0 };
//! let e = est.estimate(&s).unwrap();
//! let numbers: Vec<u32> = e.candidates.iter().map(|i| task.states().get(i).number).collect();
//! assert_eq!(numbers, vec![2]);
//! ```

// every `unsafe` block states why it is sound, in a `// SAFETY:` comment
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod bit_tables;
pub mod bits;
pub mod config;
pub mod estimator;
pub mod figure;
pub mod force;
pub mod realizations;
pub mod regions;
pub mod windows;

pub use estimator::{AnalyticEstimate, AnalyticEstimator};
