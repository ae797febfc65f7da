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

pub use contact_engine::check::{MotionsError, Range};
pub use contact_engine::tables::{
    DEFAULT_MAX_FORCE, DEFAULT_MAX_TORQUE, EngineSettings, LabelRules, PENETRATION_BOUND_FLOOR,
    PENETRATION_BOUND_OF_ALLOWED, PENETRATION_BOUND_OF_LABELS, Robot,
};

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
