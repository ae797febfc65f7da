//! A spatial task's figures: the formation atlas and the contiguity
//! matrix, the spatial counterparts of [`super::atlas`]'s state atlas and
//! contiguity graph, drawn to the scale of a spatial task (the cube in the
//! corner has 252 formations, 46 of them found only under deviations, and
//! 939 contiguous pairs).
//!
//! * [`view`]: the fixed axonometric projection and the window every
//!   panel shares.
//! * [`features`]: which features touch, and the colour of each
//!   environment feature (the key of every panel).
//! * [`atlas`]: small multiples, [`PER_PAGE`] panels a page
//!   ([`formation_atlas`]).
//! * [`contiguity`]: the adjacency matrix ([`formation_contiguity`]).
//! * [`svg`]: the SVG they are written in, by hand.
//!
//! # Example
//!
//! ```no_run
//! use contact_report::figures::{formation_atlas, formation_contiguity};
//! use contact_spatial::{Formations, Search, SpatialTask};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/cube-corner.toml");
//! let task = SpatialTask::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let formations = Formations::derive(&task, Search::default());
//! let pages = formation_atlas(&task, &formations).unwrap(); // 252 panels on 6 pages
//! assert_eq!(pages.len(), 6);
//! let matrix = formation_contiguity(&task, &formations).unwrap();
//! assert!(matrix.contains("939 contiguous pairs"));
//! ```

pub mod atlas;
pub mod contiguity;
pub mod features;
pub mod svg;
pub mod view;

#[cfg(test)]
mod tests;

pub use atlas::{PER_PAGE, formation_atlas};
pub use contiguity::formation_contiguity;
