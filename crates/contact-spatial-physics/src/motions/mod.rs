//! The motions file of a spatial task (`data/motions/*.toml` with a
//! spatial `task`): the engine's settings, the robot (the part's mass and
//! inertia, the 6-DOF wrist, the force-control gains), how engine contacts
//! become labels, and the strategies, each a start region and a list of
//! segments whose commands are drawn per motion from ranges.
//!
//! Units as in task files: mm, N, N mm, s; angles in degrees only in keys
//! ending in `_deg`; masses in kg (inertia kg mm^2) in the file, tonnes
//! (t mm^2) in the code, so that the engine's forces are newtons. Every
//! range is `[lo, hi]`, drawn uniformly once per motion. Triples are the
//! world axes `x, y, z`.
//!
//! * [`spec`](mod@spec): the file as written (TOML tables, unchecked).
//! * [`validate`]: the checks that turn it into [`Motions`], each failure
//!   naming the file, the key and the allowed range.

mod spec;
mod validate;

/// A motions file that cannot be used. Messages name the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum MotionsError {
    /// Not valid TOML for a motions file (a missing or unknown key).
    #[error("{file}: {message}")]
    Syntax {
        /// File name.
        file: String,
        /// Parser message (line and key).
        message: String,
    },
    /// A value out of its allowed range.
    #[error("{file}: `{key}` {message}")]
    Invalid {
        /// File name.
        file: String,
        /// Dotted key.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

/// Most engine steps per recorded millisecond a file may ask for.
pub const MAX_STEPS_PER_MS: usize = 64;

/// The engine's settings (validated).
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSettings {
    /// Engine steps per recorded millisecond.
    pub steps_per_ms: usize,
    /// A contact overlap deeper than this stops the motion as a blow-up,
    /// mm (default [`DEFAULT_MAX_PENETRATION`]).
    pub max_penetration: f64,
    /// Millimetres per engine length unit (rapier scales its internal
    /// thresholds by it).
    pub length_unit: f64,
    /// Penetration the solver does not push out, mm.
    pub allowed_error: f64,
    /// Distance at which speculative contacts are generated, mm.
    pub prediction_distance: f64,
    /// Fastest speed at which the solver pushes penetration out, mm/s.
    pub max_corrective_velocity: f64,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Natural frequency of the contact constraints' softness, Hz.
    pub contact_hz: f64,
    /// Damping ratio of the contact constraints' softness.
    pub contact_damping: f64,
    /// How far each environment polygon is extruded behind itself into a
    /// fixed convex piece, mm ([`crate::pieces`]).
    pub piece_thickness: f64,
}

/// `engine.max_penetration` when the file leaves it out, mm.
pub const DEFAULT_MAX_PENETRATION: f64 = 0.5;

/// The robot (validated, code units).
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The part's mass, t.
    pub mass: f64,
    /// The part's principal moments of inertia about its centre of mass,
    /// about axes parallel to the part frame's, t mm^2.
    pub inertia: [f64; 3],
    /// Translational wrist stiffness, N/mm.
    pub stiffness: f64,
    /// Rotational wrist stiffness, N mm/rad.
    pub torsion: f64,
    /// Damping ratio of the wrist (against the part's mass and its largest
    /// moment of inertia).
    pub damping_ratio: f64,
    /// Force-control admittance, mm/s per N of force error.
    pub admittance: f64,
    /// Rotational admittance, rad/s per N mm of torque error.
    pub admittance_turn: f64,
    /// Speed limit of the flange, mm/s.
    pub max_speed: f64,
    /// Turn-rate limit of the flange, rad/s.
    pub max_turn: f64,
    /// Least distance of the start pose from every piece, mm.
    pub start_clearance: f64,
    /// The wrist force's protective limit, N (magnitude): a motion past it
    /// stops with an error.
    pub max_force: f64,
    /// The wrist torque's protective limit, N mm.
    pub max_torque: f64,
}

/// How engine contacts become labels (validated, mm, N, N mm).
#[derive(Clone, Debug, PartialEq)]
pub struct LabelRules {
    /// A contact point counts when its gap is at most this, mm (or when it
    /// carried a normal impulse over the last engine step).
    pub touch_distance: f64,
    /// A contact point maps to a basic contact when the contact's touch
    /// point is within this of it, mm ([`crate::label`]).
    pub feature_radius: f64,
    /// A step is dynamic when the wrist's reaction differs from the
    /// contacts' wrench by more than this in a force component, N.
    pub dynamic_force: f64,
    /// The same on the torque components, N mm.
    pub dynamic_torque: f64,
}

/// A range `[lo, hi]`, drawn uniformly once per motion.
pub type Range = [f64; 2];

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
    /// The robot.
    pub robot: Robot,
    /// Labelling rules.
    pub labels: LabelRules,
    /// The strategies (at least one).
    pub strategies: Vec<Strategy>,
}
