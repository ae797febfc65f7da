//! The motions file of a spatial task (`data/motions/*.toml` with a
//! spatial `task`): the engine's settings, how the scene's pieces are
//! made, the robot (the part's mass, the 6-DOF wrist, the force-control
//! gains), how engine contacts become labels, and the strategies, each a
//! start region and a list of segments whose commands are drawn per
//! motion from ranges. The `[engine]`, `[robot]` and `[labels]` tables
//! are the planar engine's (`contact_engine::tables`).
//!
//! Units as in task files: mm, N, N mm, s; angles in degrees only in keys
//! ending in `_deg`; masses in kg in the file, tonnes in the code, so that
//! the engine's forces are newtons. Every
//! range is `[lo, hi]`, drawn uniformly once per motion. Triples are the
//! world axes `x, y, z`.
//!
//! * [`spec`](mod@spec): the file as written (TOML tables, unchecked).
//! * [`validate`]: the checks that turn it into [`Motions`], each failure
//!   naming the file, the key and the allowed range.

mod spec;
mod validate;

pub use contact_engine::check::{MotionsError, Range};
pub use contact_engine::tables::{EngineSettings, LabelRules, Robot};

/// Where a strategy's motions start: the grasp point's world position and
/// the part's rotation vector from the nominal orientation, each component
/// drawn from its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// Grasp point `x, y, z` ranges, world frame, mm.
    pub position: [Range; 3],
    /// Rotation vector components ranges, world frame, rad.
    pub rotation: [Range; 3],
}

/// One segment of a strategy: for a drawn duration, the flange moves with
/// the commanded twist, and along the complying axes also by the
/// admittance times the error of the sensed reaction wrench from the
/// commanded one (world axes, torque about the gripper origin).
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Duration range, s.
    pub duration: Range,
    /// Commanded velocity ranges, world frame, mm/s.
    pub velocity: [Range; 3],
    /// Commanded angular velocity ranges, world frame, rad/s.
    pub turn: [Range; 3],
    /// Commanded reaction force ranges (what the obstacles are to push the
    /// part with), world frame, N.
    pub force: [Range; 3],
    /// Commanded reaction torque ranges about the gripper origin, world
    /// frame, N mm.
    pub torque: [Range; 3],
    /// Which of `x, y, z, rx, ry, rz` comply (force-controlled); the others
    /// follow the commanded twist exactly.
    pub comply: [bool; 6],
}

/// A named strategy.
#[derive(Clone, Debug, PartialEq)]
pub struct Strategy {
    /// Its name.
    pub name: String,
    /// Where its motions start.
    pub start: Start,
    /// Its segments, in order.
    pub segments: Vec<Segment>,
}

/// A validated motions file.
#[derive(Clone, Debug, PartialEq)]
pub struct Motions {
    /// The name of the task it is written for.
    pub task: String,
    /// Engine settings.
    pub engine: EngineSettings,
    /// Engine steps per recorded millisecond: the file's
    /// `engine.steps_per_ms`, which spatial files must give (the planar
    /// engine's stability rule, `contact_physics::stability`, is not yet
    /// derived for a body in space).
    pub steps_per_ms: usize,
    /// How far each environment polygon is extruded behind itself into a
    /// fixed convex piece, mm (`scene.piece_thickness`, [`crate::pieces`]).
    pub piece_thickness: f64,
    /// The robot (the part's inertia is its deviated shape's, uniform
    /// density, [`crate::engine::World`]).
    pub robot: Robot,
    /// Labelling rules.
    pub labels: LabelRules,
    /// The strategies (at least one).
    pub strategies: Vec<Strategy>,
}
