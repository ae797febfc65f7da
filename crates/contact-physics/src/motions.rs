//! The motions file (`data/motions/*.toml`): the engine's settings, the
//! robot (part mass, wrist compliance, force-control gains), how engine
//! contacts become labels, and the insertion strategies, each a list of
//! segments whose commands are drawn per motion from ranges.
//!
//! Units as in task files: mm, N, N mm, s; angles in degrees only in keys
//! ending in `_deg`. Every range is `[lo, hi]`, drawn uniformly once per
//! motion.

use serde::Deserialize;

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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Spec {
    task: TaskNames,
    goal: Vec<u32>,
    engine: EngineSpec,
    robot: RobotSpec,
    labels: LabelSpec,
    #[serde(rename = "strategy")]
    strategies: Vec<StrategySpec>,
    #[serde(default)]
    plan: Option<PlanSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanSpec {
    time_limit: f64,
    hold: f64,
    force_limit: f64,
    start: SegmentSpec,
    #[serde(default)]
    region: Option<PlanRegionSpec>,
    #[serde(rename = "state")]
    states: Vec<PlanStateSpec>,
    #[serde(default)]
    stall: Option<StallSpec>,
}

/// The plan's guarded move: when the part makes no progress, a recovery.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StallSpec {
    after: f64,
    distance: f64,
    recovery: SegmentSpec,
}

/// Where the closed loop's insertions start: the part's reference point
/// and orientation, world frame.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanRegionSpec {
    x: [f64; 2],
    y: [f64; 2],
    phi_deg: [f64; 2],
}

/// A gain for both axes, or one per axis.
#[derive(Deserialize, Clone, Copy)]
#[serde(untagged)]
enum Gain {
    Both(f64),
    PerAxis([f64; 2]),
}

impl Default for Gain {
    fn default() -> Gain {
        Gain::Both(0.0)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanStateSpec {
    number: u32,
    #[serde(flatten)]
    command: SegmentSpec,
}

/// One task name, or a list of the tasks a motions file serves.
#[derive(Deserialize)]
#[serde(untagged)]
enum TaskNames {
    One(String),
    Many(Vec<String>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EngineSpec {
    #[serde(default)]
    steps_per_ms: Option<usize>,
    #[serde(default)]
    max_penetration: Option<f64>,
    length_unit: f64,
    allowed_error: f64,
    prediction_distance: f64,
    max_corrective_velocity: f64,
    solver_iterations: usize,
    contact_hz: f64,
    contact_damping: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSpec {
    mass_kg: f64,
    wrist_stiffness: f64,
    wrist_torsion: f64,
    wrist_damping_ratio: f64,
    admittance: f64,
    admittance_turn_deg: f64,
    max_speed: f64,
    max_turn_deg: f64,
    start_clearance: f64,
    #[serde(default = "default_max_force")]
    max_force: f64,
    #[serde(default = "default_max_torque")]
    max_torque: f64,
}

/// `robot.max_force` when the file leaves it out, N.
pub const DEFAULT_MAX_FORCE: f64 = 100.0;
/// `robot.max_torque` when the file leaves it out, N mm.
pub const DEFAULT_MAX_TORQUE: f64 = 5000.0;

fn default_max_force() -> f64 {
    DEFAULT_MAX_FORCE
}

fn default_max_torque() -> f64 {
    DEFAULT_MAX_TORQUE
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LabelSpec {
    touch_distance: f64,
    feature_radius: f64,
    dynamic_force: f64,
    dynamic_torque: f64,
    #[serde(default)]
    penetration: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StrategySpec {
    name: String,
    #[serde(rename = "segment")]
    segments: Vec<SegmentSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentSpec {
    #[serde(default = "one_second")]
    duration: [f64; 2],
    #[serde(default)]
    velocity: [[f64; 2]; 2],
    #[serde(default)]
    turn_deg: [f64; 2],
    #[serde(default)]
    force: [[f64; 2]; 2],
    #[serde(default)]
    torque: [f64; 2],
    comply: [bool; 3],
    #[serde(default)]
    target: Option<[[f64; 2]; 2]>,
    #[serde(default)]
    target_gain: Gain,
    #[serde(default)]
    target_phi_deg: Option<[f64; 2]>,
    #[serde(default)]
    target_phi_gain: f64,
}

fn one_second() -> [f64; 2] {
    [1.0, 1.0]
}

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

struct Check<'a> {
    file: &'a str,
}

impl Check<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> MotionsError {
        MotionsError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn positive(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, MotionsError> {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a number in (0, {max}] {unit} is required"),
            ))
        }
    }

    fn non_negative(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, MotionsError> {
        if v.is_finite() && (0.0..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a number in [0, {max}] {unit} is required"),
            ))
        }
    }

    fn count(&self, key: &str, v: usize, max: usize) -> Result<usize, MotionsError> {
        if (1..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a whole number in [1, {max}] is required"),
            ))
        }
    }

    fn range(&self, key: &str, r: Range, limit: f64, unit: &str) -> Result<Range, MotionsError> {
        if r.iter().all(|x| x.is_finite() && x.abs() <= limit) && r[0] <= r[1] {
            Ok(r)
        } else {
            Err(self.err(
                key,
                format!(
                    "is [{}, {}]; a range [lo, hi] with lo <= hi within +-{limit} {unit} is required",
                    r[0], r[1]
                ),
            ))
        }
    }
}

impl Motions {
    /// Parse and validate a motions file's text; `file` names it in
    /// messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Motions, MotionsError> {
        let spec: Spec = toml::from_str(text).map_err(|e| MotionsError::Syntax {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        let c = Check { file };
        let e = &spec.engine;
        let engine = EngineSettings {
            steps_per_ms: match e.steps_per_ms {
                Some(n) => {
                    Some(c.count("engine.steps_per_ms", n, crate::stability::MAX_STEPS_PER_MS)?)
                }
                None => None,
            },
            max_penetration: match e.max_penetration {
                Some(p) => Some(c.positive("engine.max_penetration", p, 100.0, "mm")?),
                None => None,
            },
            length_unit: c.positive("engine.length_unit", e.length_unit, 1e4, "mm")?,
            allowed_error: c.non_negative("engine.allowed_error", e.allowed_error, 1.0, "mm")?,
            prediction_distance: c.positive(
                "engine.prediction_distance",
                e.prediction_distance,
                10.0,
                "mm",
            )?,
            max_corrective_velocity: c.positive(
                "engine.max_corrective_velocity",
                e.max_corrective_velocity,
                1e9,
                "mm/s",
            )?,
            solver_iterations: c.count("engine.solver_iterations", e.solver_iterations, 200)?,
            contact_hz: c.positive("engine.contact_hz", e.contact_hz, 1e7, "Hz")?,
            contact_damping: c.positive("engine.contact_damping", e.contact_damping, 1e3, "")?,
        };
        let r = &spec.robot;
        let robot = Robot {
            mass: c.positive("robot.mass_kg", r.mass_kg, 1e3, "kg")? * 1e-3,
            stiffness: c.positive("robot.wrist_stiffness", r.wrist_stiffness, 1e7, "N/mm")?,
            torsion: c.positive("robot.wrist_torsion", r.wrist_torsion, 1e12, "N mm/rad")?,
            damping_ratio: c.non_negative(
                "robot.wrist_damping_ratio",
                r.wrist_damping_ratio,
                100.0,
                "",
            )?,
            admittance: c.non_negative("robot.admittance", r.admittance, 1e4, "mm/s per N")?,
            admittance_turn: c
                .non_negative(
                    "robot.admittance_turn_deg",
                    r.admittance_turn_deg,
                    1e3,
                    "deg/s per N mm",
                )?
                .to_radians(),
            max_speed: c.positive("robot.max_speed", r.max_speed, 1e4, "mm/s")?,
            max_turn: c
                .positive("robot.max_turn_deg", r.max_turn_deg, 1e4, "deg/s")?
                .to_radians(),
            start_clearance: c.non_negative(
                "robot.start_clearance",
                r.start_clearance,
                100.0,
                "mm",
            )?,
            max_force: c.positive("robot.max_force", r.max_force, 1e5, "N")?,
            max_torque: c.positive("robot.max_torque", r.max_torque, 1e8, "N mm")?,
        };
        let l = &spec.labels;
        let labels = LabelRules {
            touch_distance: c.non_negative("labels.touch_distance", l.touch_distance, 1.0, "mm")?,
            feature_radius: c.positive("labels.feature_radius", l.feature_radius, 10.0, "mm")?,
            dynamic_force: c.positive("labels.dynamic_force", l.dynamic_force, 1e4, "N")?,
            dynamic_torque: c.positive("labels.dynamic_torque", l.dynamic_torque, 1e7, "N mm")?,
            penetration: c.non_negative("labels.penetration", l.penetration, 10.0, "mm")?,
        };
        if spec.strategies.is_empty() {
            return Err(c.err(
                "strategy",
                "is empty; at least one [[strategy]] is required",
            ));
        }
        let mut strategies = Vec::new();
        for (k, s) in spec.strategies.iter().enumerate() {
            if s.name.trim().is_empty() || s.name.contains(',') {
                return Err(c.err(
                    &format!("strategy[{k}].name"),
                    "must be non-empty and without commas",
                ));
            }
            if strategies.iter().any(|t: &Strategy| t.name == s.name) {
                return Err(c.err(&format!("strategy[{k}].name"), "repeats another strategy's"));
            }
            if s.segments.is_empty() {
                return Err(c.err(
                    &format!("strategy[{k}].segment"),
                    "is empty; at least one [[strategy.segment]] is required",
                ));
            }
            let mut segments = Vec::new();
            for (j, g) in s.segments.iter().enumerate() {
                segments.push(segment(&c, &format!("strategy[{k}].segment[{j}]"), g)?);
            }
            strategies.push(Strategy {
                name: s.name.clone(),
                segments,
            });
        }
        let tasks = match spec.task {
            TaskNames::One(t) => vec![t],
            TaskNames::Many(t) => t,
        };
        if tasks.is_empty() {
            return Err(c.err(
                "task",
                "is empty; the name of at least one task is required",
            ));
        }
        if spec.goal.is_empty() {
            return Err(c.err("goal", "is empty; at least one state number is required"));
        }
        let plan = match &spec.plan {
            None => None,
            Some(p) => Some(Plan {
                time_limit: c.positive("plan.time_limit", p.time_limit, 600.0, "s")?,
                hold: c.positive("plan.hold", p.hold, 60.0, "s")?,
                force_limit: c.positive("plan.force_limit", p.force_limit, 1e5, "N")?,
                start: segment(&c, "plan.start", &p.start)?,
                region: match &p.region {
                    None => None,
                    Some(r) => {
                        let phi = c.range("plan.region.phi_deg", r.phi_deg, 180.0, "deg")?;
                        Some(StartRegion {
                            x: c.range("plan.region.x", r.x, 1e5, "mm")?,
                            y: c.range("plan.region.y", r.y, 1e5, "mm")?,
                            phi: [phi[0].to_radians(), phi[1].to_radians()],
                        })
                    }
                },
                states: p
                    .states
                    .iter()
                    .enumerate()
                    .map(|(k, st)| {
                        Ok((
                            st.number,
                            segment(&c, &format!("plan.state[{k}]"), &st.command)?,
                        ))
                    })
                    .collect::<Result<_, MotionsError>>()?,
                stall: match &p.stall {
                    None => None,
                    Some(st) => Some(Stall {
                        after: c.positive("plan.stall.after", st.after, 60.0, "s")?,
                        distance: c.positive("plan.stall.distance", st.distance, 1e3, "mm")?,
                        recovery: segment(&c, "plan.stall.recovery", &st.recovery)?,
                    }),
                },
            }),
        };
        Ok(Motions {
            plan,
            tasks,
            goal: spec.goal,
            engine,
            robot,
            labels,
            strategies,
        })
    }
}

/// Validate one segment (`key` names it in messages).
fn segment(c: &Check, key: &str, g: &SegmentSpec) -> Result<Segment, MotionsError> {
    let key = |f: &str| format!("{key}.{f}");
    let duration = c.range(&key("duration"), g.duration, 60.0, "s")?;
    if duration[0] <= 0.0 {
        return Err(c.err(&key("duration"), "must be positive, in s"));
    }
    let turn = c.range(&key("turn_deg"), g.turn_deg, 360.0, "deg/s")?;
    Ok(Segment {
        duration,
        velocity: [
            c.range(&key("velocity"), g.velocity[0], 1e4, "mm/s")?,
            c.range(&key("velocity"), g.velocity[1], 1e4, "mm/s")?,
        ],
        turn: [turn[0].to_radians(), turn[1].to_radians()],
        force: [
            c.range(&key("force"), g.force[0], 1e4, "N")?,
            c.range(&key("force"), g.force[1], 1e4, "N")?,
        ],
        torque: c.range(&key("torque"), g.torque, 1e7, "N mm")?,
        comply: g.comply,
        target: match g.target {
            Some(t) => Some([
                c.range(&key("target"), t[0], 1e5, "mm")?,
                c.range(&key("target"), t[1], 1e5, "mm")?,
            ]),
            None => None,
        },
        target_gain: match g.target_gain {
            Gain::Both(v) => {
                let v = c.non_negative(&key("target_gain"), v, 1e4, "1/s")?;
                [v, v]
            }
            Gain::PerAxis([gx, gy]) => [
                c.non_negative(&key("target_gain"), gx, 1e4, "1/s")?,
                c.non_negative(&key("target_gain"), gy, 1e4, "1/s")?,
            ],
        },
        target_phi: match g.target_phi_deg {
            Some(t) => {
                let t = c.range(&key("target_phi_deg"), t, 180.0, "deg")?;
                Some([t[0].to_radians(), t[1].to_radians()])
            }
            None => None,
        },
        target_phi_gain: c.non_negative(&key("target_phi_gain"), g.target_phi_gain, 1e4, "1/s")?,
    })
}
