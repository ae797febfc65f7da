//! The planar contact task: a polygonal part held by a gripper among
//! polygonal obstacles, its uncertainty model and task files, and the
//! contact states derived from them with their contiguity (the paper's
//! block in a corner is one such task, `data/tasks/block-corner.toml`).
//!
//! This crate is the bottom of the workspace. It does no I/O beyond parsing
//! the text it is handed, and it knows nothing about estimators beyond the
//! [`Estimator`] protocol they all implement.
//!
//! # Frames, units and signs (written once, here)
//!
//! * **Units.** Lengths in millimetres, angles in radians, forces in newtons,
//!   torques in newton-millimetres. Task files may give angles in degrees
//!   only in keys ending in `_deg`.
//! * **World frame W.** The frame the task file writes the obstacles in
//!   (`[[obstacle]] vertices`; on block-corner the origin is the corner
//!   point, the floor along `+x`, the wall along `+y`). Every real obstacle
//!   edge carries a unit normal `n` pointing into free space (outside a
//!   closed obstacle; for an open chain the side its `free_side` names), so
//!   a point `p` is free of edge `j` when `n_j . (p - o_j) >= 0` (its
//!   signed distance, positive in free space).
//! * **Part frame B.** The frame the part's vertices are written in by the
//!   task file (`[part] vertices`). A configuration `(x, y, phi)` is the
//!   pose of frame B in W: the position of B's origin (the *reference
//!   point*) and the angle of B's `x` axis, counter-clockwise positive.
//! * **Gripper frame G.** Attached to the gripper and the force/torque
//!   sensor; nominally at the grasp point `g` of the part frame
//!   (`[part] grasp`) with axes parallel to B.
//! * **Wrench.** `(fx, fy, tau)` is the total contact reaction force acting on
//!   the part, with `(fx, fy)` in the (actual) gripper frame and `tau` the
//!   torque about the gripper origin, counter-clockwise positive:
//!   `tau = sum_k (c_k - o_G) x f_k` with the planar cross product
//!   `a x b = a_x b_y - a_y b_x`.
//! * **Sensed configuration.** The part pose the robot believes: its own
//!   sensed gripper pose composed with the *nominal* grasp. See
//!   [`kinematics`] for the exact composition of slip and positioning error.
//!
//! `docs/model.md` explains every uncertainty parameter physically.
//!
//! # Example
//!
//! A task file in, the derived states and their contiguity out:
//!
//! ```
//! use contact_model::Task;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/block-corner.toml");
//! let task = Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let states = task.states();
//! assert_eq!(states.len(), 9);
//! let one = states.index_of_number(1).unwrap(); // A on the floor
//! let two = states.index_of_number(2).unwrap(); // bottom side flat on the floor
//! let five = states.index_of_number(5).unwrap(); // A against the wall
//! assert!(states.contiguous(one, two));
//! assert!(!states.contiguous(one, five));
//! assert_eq!(states.get(two).name, "A-floor+B-floor");
//! ```

pub use contact_core::bitset;
pub mod contacts;
pub mod cspace;
pub mod derive;
pub mod environment;
pub use contact_core::estimate;
pub mod geometry;
pub mod kinematics;
pub mod part;
pub mod region;
pub mod sample;
pub mod states;
pub mod task;
pub mod tolerance;
pub mod uncertainty;

pub use contact_core::{
    Commanded, Ensemble, Estimate, EstimateError, Estimator, Labelled, Record, Scorer, Sensed,
    StateGraph, TaskSchema,
};
pub use contacts::{BasicContact, ContactId, ContactSet, ContactTable};
pub use environment::Environment;
pub use part::Part;
pub use region::SamplingRegion;
pub use sample::{Command, LabelledSample, SensedSample};
pub use states::{ContactState, Occurrence, StateIndex, StateSet, States};
pub use task::{Task, TaskError, TaskSpec};
pub use uncertainty::{Deviations, Uncertainty};
