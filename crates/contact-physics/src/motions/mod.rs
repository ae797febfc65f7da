//! The motions file (`data/motions/*.toml`): the engine's settings, the
//! robot (part mass, wrist compliance, force-control gains), how engine
//! contacts become labels, and the insertion strategies, each a list of
//! segments whose commands are drawn per motion from ranges.
//!
//! Units as in task files: mm, N, N mm, s; angles in degrees only in keys
//! ending in `_deg`. Every range is `[lo, hi]`, drawn uniformly once per
//! motion.
//!
//! * [`spec`](mod@spec): the file as written (TOML tables, unchecked).
//! * [`validate`]: the checks that turn it into [`Motions`], each failure
//!   naming the file and the key.

mod spec;
mod validate;

/// A motions file that cannot be used. Messages name the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum MotionsError {
    /// Not valid TOML for a motions file.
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

/// `robot.max_force` when the file leaves it out, N.
pub const DEFAULT_MAX_FORCE: f64 = 100.0;
/// `robot.max_torque` when the file leaves it out, N mm.
pub const DEFAULT_MAX_TORQUE: f64 = 5000.0;

/// A fine-motion plan: for each state the robot believes the part is in,
/// the command that makes progress to the goal (a segment without its
/// duration), used by the closed loop.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Time limit of an insertion, s.
    pub time_limit: f64,
    /// How long the goal must hold for success, s.
    pub hold: f64,
    /// A sensed force above this aborts the insertion, N.
    pub force_limit: f64,
    /// The command before the first decision (and while there is none).
    pub start: Segment,
    /// Where insertions start (`None`: anywhere in the task's sampling
    /// region, at the motions' start clearance).
    pub region: Option<StartRegion>,
    /// The command of each state number.
    pub states: Vec<(u32, Segment)>,
    /// What to do when the part makes no progress (`None`: go on).
    pub stall: Option<Stall>,
}

/// The plan's guarded move with a recovery, as a robot programmer writes
/// it: when the sensed reference point (averaged over blocks of
/// [`STALL_BLOCK_MS`]) has stayed within `distance` of where it was for
/// `after` while the decided state is not a goal state, the robot runs
/// `recovery` for its duration, then the plan goes on from the decided
/// state. It needs no estimate: a part perched on a corner, or held by a
/// command the wrong state gave, gets moving again.
#[derive(Clone, Debug, PartialEq)]
pub struct Stall {
    /// How long without progress makes a stall, s.
    pub after: f64,
    /// Progress: the averaged sensed reference point moving this far, mm.
    pub distance: f64,
    /// The command while recovering, with its duration.
    pub recovery: Segment,
}

/// The blocks (ms) over which [`Stall`] averages the sensed reference
/// point: enough to take the positioning noise below a hundredth of a
/// millimetre on the shipped tasks (0.1 mm uniform per step gives 0.018 mm
/// over 10 steps), short beside any stall worth a recovery.
pub const STALL_BLOCK_MS: usize = 10;

/// The start poses of the closed loop's insertions: the part's reference
/// point within `x` and `y` (world frame, mm) and its orientation within
/// `phi` (rad), drawn uniformly, then kept only at the motions' start
/// clearance from every obstacle. The start errors a robot programmer
/// faces: where the part is before the fine motion, not where the states
/// are derived.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartRegion {
    /// Reference point `x` range, mm.
    pub x: Range,
    /// Reference point `y` range, mm.
    pub y: Range,
    /// Orientation range, rad.
    pub phi: Range,
}

/// The engine's settings (validated).
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSettings {
    /// Engine steps per recorded millisecond, when the file fixes them;
    /// `None`: chosen from the wrist and the part under the coupling's
    /// stability limit ([`crate::stability::engine_steps`]).
    pub steps_per_ms: Option<usize>,
    /// A contact overlap deeper than this stops the motion as a blow-up,
    /// mm, when the file gives it (`engine.max_penetration`); see
    /// [`EngineSettings::penetration_bound`] for the default.
    pub max_penetration: Option<f64>,
    /// Millimetres per engine length unit (rapier scales its internal
    /// thresholds by it).
    pub length_unit: f64,
    /// Penetration the solver does not push out, mm.
    pub allowed_error: f64,
    /// Distance at which speculative contacts are generated, mm.
    pub prediction_distance: f64,
    /// Fastest speed at which the solver pushes penetration out, mm/s. It
    /// caps the contact's spring: set it high, or a pressed contact sinks
    /// at a steady speed once its force passes the cap's.
    pub max_corrective_velocity: f64,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Natural frequency of the contact constraints' softness, Hz.
    pub contact_hz: f64,
    /// Damping ratio of the contact constraints' softness.
    pub contact_damping: f64,
}

/// The default blow-up bound on penetration is this many times the
/// labels' `penetration` (when positive), mm.
pub const PENETRATION_BOUND_OF_LABELS: f64 = 10.0;
/// Else this many times `engine.allowed_error`, mm.
pub const PENETRATION_BOUND_OF_ALLOWED: f64 = 100.0;
/// Else (both zero) this, mm.
pub const PENETRATION_BOUND_FLOOR: f64 = 0.1;

impl EngineSettings {
    /// The penetration past which a motion stops as a blow-up, mm:
    /// `engine.max_penetration` when given, else
    /// [`PENETRATION_BOUND_OF_LABELS`] times `labels.penetration` when that
    /// is positive (the contact compliance the analytical method allows),
    /// else [`PENETRATION_BOUND_OF_ALLOWED`] times `engine.allowed_error`
    /// (the overlap the solver leaves) when positive, else
    /// [`PENETRATION_BOUND_FLOOR`]. Sound motions of the shipped files stay
    /// below a tenth of it (deepest 0.0075 mm against 0.1 mm on
    /// block-corner, 0.085 mm against 1 mm on the peg).
    pub fn penetration_bound(&self, labels: &LabelRules) -> f64 {
        if let Some(p) = self.max_penetration {
            p
        } else if labels.penetration > 0.0 {
            PENETRATION_BOUND_OF_LABELS * labels.penetration
        } else if self.allowed_error > 0.0 {
            PENETRATION_BOUND_OF_ALLOWED * self.allowed_error
        } else {
            PENETRATION_BOUND_FLOOR
        }
    }
}

/// The robot (validated, code units).
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The part's mass, tonnes (the engine's mass unit).
    pub mass: f64,
    /// Translational wrist stiffness, N/mm.
    pub stiffness: f64,
    /// Rotational wrist stiffness, N mm/rad.
    pub torsion: f64,
    /// Damping ratio of the wrist (against the part's mass and inertia).
    pub damping_ratio: f64,
    /// Force-control admittance: mm/s of commanded speed per N of wrench
    /// error.
    pub admittance: f64,
    /// Rotational admittance, rad/s per N mm.
    pub admittance_turn: f64,
    /// Speed limit of the commanded flange motion, mm/s.
    pub max_speed: f64,
    /// Turn rate limit, rad/s.
    pub max_turn: f64,
    /// Least distance of the start pose from every obstacle, mm.
    pub start_clearance: f64,
    /// The wrist force's protective limit, N (magnitude): a motion whose
    /// wrist force passes it stops there (the robot's protective stop);
    /// the unbalanced-wrench bound reads it ([`crate::bound`]).
    pub max_force: f64,
    /// The wrist torque's protective limit, N mm.
    pub max_torque: f64,
}

/// How engine contacts become labels (validated, mm and N).
#[derive(Clone, Debug, PartialEq)]
pub struct LabelRules {
    /// A contact point counts when its gap is at most this, mm (or when it
    /// carries force).
    pub touch_distance: f64,
    /// A contact point within this of a part vertex is that vertex on the
    /// edge; within this of an environment vertex, the part edge on that
    /// vertex, mm.
    pub feature_radius: f64,
    /// A step is marked dynamic when the sensed force (noise aside) differs
    /// from the contacts' force by more than this in a component, N: the
    /// quasi-static balance does not hold there (inertia, wrist damping).
    pub dynamic_force: f64,
    /// The same bound on the torque, N mm.
    pub dynamic_torque: f64,
    /// How deep the engine's contacts may overlap, mm (contact
    /// compliance; optional, 0 by default): the analytical method's task
    /// allows it ([`crate::engine_task`], `uncertainty.penetration`).
    pub penetration: f64,
}

/// A range `[lo, hi]`, drawn uniformly once per motion.
pub type Range = [f64; 2];

/// One segment of a strategy: for a drawn duration, the flange moves with
/// the commanded twist, and along the complying axes also by the
/// admittance times the error of the sensed wrench from the commanded one
/// (world frame, torque about the gripper origin).
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Duration range, s.
    pub duration: Range,
    /// Commanded velocity `[x, y]` ranges, world frame, mm/s.
    pub velocity: [Range; 2],
    /// Commanded turn rate range, rad/s.
    pub turn: Range,
    /// Commanded reaction force `[x, y]` ranges (the force the obstacles
    /// are to push the part with), world frame, N.
    pub force: [Range; 2],
    /// Commanded reaction torque range about the gripper origin, N mm.
    pub torque: Range,
    /// Which of `x, y, phi` comply (force-controlled); the others follow
    /// the commanded velocity exactly.
    pub comply: [bool; 3],
    /// An optional target of the sensed reference point, `[x, y]` ranges
    /// (world frame, mm): the commanded velocity gains `target_gain` times
    /// the distance to it (a robot moving to where it believes the goal is).
    pub target: Option<[Range; 2]>,
    /// Gain of the target per axis `[x, y]`, 1/s (the file may give one
    /// number for both; 0 on an axis leaves that axis to the force).
    pub target_gain: [f64; 2],
    /// An optional target orientation of the part (sensed), range in rad:
    /// the commanded turn rate gains `target_phi_gain` times the angle to
    /// it (keeping the part upright while the axes comply).
    pub target_phi: Option<Range>,
    /// Gain of the orientation target, 1/s.
    pub target_phi_gain: f64,
}

/// A named insertion strategy.
#[derive(Clone, Debug, PartialEq)]
pub struct Strategy {
    /// Its name.
    pub name: String,
    /// Its segments, in order.
    pub segments: Vec<Segment>,
}

/// A validated motions file.
#[derive(Clone, Debug, PartialEq)]
pub struct Motions {
    /// The names of the tasks it is written for (tasks that share the
    /// environment and the state numbering, e.g. two block sizes).
    pub tasks: Vec<String>,
    /// The goal: the state numbers an insertion ends in.
    pub goal: Vec<u32>,
    /// Engine settings.
    pub engine: EngineSettings,
    /// The robot.
    pub robot: Robot,
    /// Labelling rules.
    pub labels: LabelRules,
    /// The strategies (at least one).
    pub strategies: Vec<Strategy>,
    /// The fine-motion plan of the closed loop, if the file has one.
    pub plan: Option<Plan>,
}
