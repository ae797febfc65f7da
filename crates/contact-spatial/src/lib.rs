//! The spatial (6-DOF) contact task's geometry: task files
//! (`kind = "spatial"`), the part as a convex polyhedron, the environment
//! as the obstacles' boundary surfaces, their contact features and the
//! candidate basic contacts, and the contact formations found by placing
//! the part ([`formations`]), nominally and in a fixed list of deviated
//! scenes ([`marginal`]: the formations only the bounds' deviations
//! allow). The simulator and the estimators of spatial tasks are in their
//! own crates.
//!
//! It does no I/O beyond parsing the text it is handed.
//!
//! # Frames, units and signs (written once, here)
//!
//! * **Units.** Lengths in mm, angles in rad, forces in N, torques in
//!   N mm. Task files give angles in degrees only in keys ending in `_deg`.
//! * **World frame W.** The frame the obstacles are written in
//!   (`[[obstacle]] vertices`). Each obstacle is one boundary surface of
//!   convex polygons listed counter-clockwise seen from free space, so
//!   every face's unit normal `n` points into free space and the signed
//!   distance `n . p - offset` of a point `p` is positive in free space.
//! * **Part frame B.** The frame the part's vertices are written in
//!   (`[part] vertices`); faces are listed counter-clockwise seen from
//!   outside, so normals point out of the part and `n . p - offset` is
//!   negative inside it.
//! * **Pose.** The part's pose is the world pose of frame B,
//!   `x_W = R x_B + t` (an `Isometry3`). Its nominal orientation is the
//!   identity: frame B's axes parallel to W's.
//! * **Gripper frame G.** The gripper and the force/torque sensor, at the
//!   grasp point `g` (`[part] grasp`, part frame), axes parallel to B.
//! * **Configuration.** What a sample carries as the part's place: the
//!   grasp point's world position `R g + t` (mm) and the orientation `R`
//!   as a rotation vector relative to the world (rad): columns
//!   `x, y, z, rx, ry, rz` ([`pose::Configuration`]).
//! * **Wrench.** The total contact reaction acting on the part: force
//!   (N) and torque about the grasp point (N mm), both in the gripper
//!   frame: columns `fx, fy, fz, tx, ty, tz` ([`pose::SAMPLE_COLUMNS`]).
//!
//! `docs/model.md` ("Spatial tasks") gives the schema and what each
//! uncertainty bound is physically.
//!
//! # Example
//!
//! ```
//! use contact_spatial::SpatialTask;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/cube-corner.toml");
//! let task = SpatialTask::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! assert_eq!(task.part().edges().len(), 12);
//! let contacts = task.contacts();
//! assert_eq!(contacts.counts(), (24, 0, 0)); // 8 vertices on 3 faces; no convex edge or vertex
//! assert_eq!(contacts.name(0), "A-floor");
//! ```

pub mod clip;
pub mod command;
pub mod contacts;
pub mod deviation;
pub mod environment;
pub mod error;
pub mod formations;
pub mod gap;
pub mod ids;
pub mod marginal;
mod mesh;
pub mod plane;
pub mod polyhedron;
pub mod pose;
pub mod project;
pub mod realize;
pub mod sample;
pub mod scene;
pub mod schema;
pub mod surface;
pub mod task;
pub mod uncertainty;

pub use command::SpatialCommand;
pub use contacts::{SpatialContact, SpatialContactTable};
pub use environment::Environment;
pub use error::{ShapeError, ShapeFault};
pub use formations::{Formation, Formations, Occurrence, Search};
pub use ids::{EdgeId, EnvEdgeId, EnvFaceId, EnvVertexId, FaceId, VertexId};
pub use polyhedron::{PartEdge, PartFace, Polyhedron, PolyhedronInput};
pub use pose::{Configuration, SAMPLE_COLUMNS};
pub use sample::{LabelledSpatialSample, SpatialSample};
pub use schema::SpatialStates;
pub use surface::{EdgeKind, Surface, SurfaceEdge, SurfaceFace, SurfaceInput, SurfaceVertex};
pub use task::{SpatialTask, SpatialTaskError, SpatialTaskSpec};
pub use uncertainty::{SamplingRegion, Uncertainty};
