//! What the two engine crates (`contact-physics` on rapier2d,
//! `contact-spatial-physics` on rapier3d) share, independent of the
//! dimension: the tables of a motions file that mean the same in the plane
//! and in space, their checks, and the marks of a recorded step. Each
//! engine crate owns its strategies (segments of 3 or 6 axes), its scene
//! and its labels; this crate names no axis.
//!
//! - [`check`]: [`MotionsError`] and [`Check`], the range checks every
//!   key of a motions file goes through, each failure naming the file,
//!   the key and what is allowed.
//! - [`tables`]: the `[engine]`, `[robot]` and `[labels]` tables as
//!   written ([`EngineSpec`], [`RobotSpec`], [`LabelSpec`]) and validated
//!   ([`EngineSettings`], [`Robot`], [`LabelRules`]).
//! - [`bound`]: the unbalanced wrench's bound from the robot and the part
//!   (one derivation for the plane and space), [`bound::bound_of`].
//! - [`mark`]: [`Mark`], what a recorded step is for the estimators'
//!   bookkeeping (contact, dynamic, free, unmapped, outside), written in
//!   trajectory files' `mark` column.
//!
//! - [`runs`]: [`runs::run_seeded`], a set of seeded motions in parallel
//!   (motion `k` on ChaCha8 stream `k` of the seed, the same on any
//!   thread count), its failure the first failing motion's.
//!
//! Units as in task files: mm, N, N mm, s; angles in degrees only in keys
//! ending in `_deg` (radians in code); masses in kg in the file, tonnes in
//! the code, so that the engines' forces are newtons (1 t mm/s^2 = 1 N).
//!
//! **Architecture invariant:** no engine, no geometry, no file system: a
//! motions file's text comes in, validated values go out; runs are seeded.
//!
//! # Example
//!
//! ```
//! use contact_engine::{Check, LabelSpec};
//!
//! let spec: LabelSpec = toml::from_str(
//!     "touch_distance = 0.001\nfeature_radius = 0.5\n\
//!      dynamic_force = 0.5\ndynamic_torque = 20.0",
//! )
//! .unwrap();
//! let rules = spec.validate(&Check::new("m.toml")).unwrap();
//! assert_eq!(rules.penetration, 0.0); // the contact compliance, 0 unless given
//!
//! let bad: LabelSpec = toml::from_str(
//!     "touch_distance = 2\nfeature_radius = 0.5\ndynamic_force = 0.5\ndynamic_torque = 20",
//! )
//! .unwrap();
//! let e = bad.validate(&Check::new("m.toml")).unwrap_err().to_string();
//! assert_eq!(e, "m.toml: `labels.touch_distance` is 2; a number in [0, 1] mm is required");
//! ```

pub mod bound;
pub mod check;
pub mod mark;
pub mod runs;
pub mod tables;

pub use check::{Check, MotionsError, Range};
pub use mark::Mark;
pub use tables::{EngineSettings, EngineSpec, LabelRules, LabelSpec, Robot, RobotSpec};
