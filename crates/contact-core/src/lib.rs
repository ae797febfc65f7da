//! What contact-state estimation shares whatever the task's dimension:
//! states by index and sets of them ([`StateIndex`], [`StateSet`]), the
//! sensed record ([`Record`]: a fixed-width row of named numbers, such as
//! a planar sample `x, y, phi, fx, fy, tau` or a spatial pose and wrench),
//! a labelled sample ([`Labelled`]), a task as the code that knows no
//! geometry sees it ([`TaskSchema`]: its sample kind, states and identity),
//! and the protocol every estimator implements ([`Estimator`], [`Scorer`],
//! [`Estimate`]).
//!
//! This crate is the bottom of the workspace. It knows no geometry, no
//! contact kinds and no column names of its own: the geometry crates
//! (`contact-model` for planar tasks) give states their contacts and
//! samples their columns.
//!
//! # Example
//!
//! A two-column record and an estimator over it:
//!
//! ```
//! use contact_core::{Estimate, EstimateError, Estimator, Record, Sensed, StateIndex};
//!
//! #[derive(Clone, Copy, Debug, Default, PartialEq)]
//! struct Gap { gap: f64, force: f64 }
//!
//! impl Record for Gap {
//!     const COLUMNS: &'static [&'static str] = &["gap", "force"];
//!     const UNITS: &'static [&'static str] = &["mm", "N"];
//!     fn value(&self, i: usize) -> f64 { [self.gap, self.force][i] }
//!     fn from_values(v: &[f64]) -> Self { Gap { gap: v[0], force: v[1] } }
//! }
//! impl Sensed for Gap {
//!     const CONFIGURATION: usize = 1; // `gap`; `force` is the wrench
//!     type Command = (); // no command
//! }
//!
//! /// State 0 free, state 1 touching.
//! struct Touch;
//! impl Estimator for Touch {
//!     type Sample = Gap;
//!     fn name(&self) -> &str { "touch" }
//!     fn estimate(&self, s: &Gap) -> Result<Estimate, EstimateError> {
//!         s.check_finite()?;
//!         Ok(Estimate::single(StateIndex(usize::from(s.gap <= 0.0))))
//!     }
//! }
//!
//! let e = Touch.estimate(&Gap { gap: -0.01, force: 3.0 }).unwrap();
//! assert_eq!(e.decision, Some(StateIndex(1)));
//! assert!(Touch.estimate(&Gap { gap: f64::NAN, force: 0.0 }).is_err());
//! ```

pub mod bitset;
pub mod estimate;
pub mod record;
pub mod state;
pub mod task;
pub mod toml_key;
pub mod toy;

pub use estimate::{Ensemble, Estimate, EstimateError, Estimator, Scorer};
pub use record::{Commanded, Labelled, Record, Sensed, command_class};
pub use state::{StateGraph, StateIndex, StateSet};
pub use task::TaskSchema;
