//! The `[engine]`, `[robot]` and `[labels]` tables of a motions file, as
//! written (`*Spec`, deserialized, unchecked) and validated (the values
//! the engines run on, in code units). Both engines read the same keys.

use crate::check::{Check, MotionsError};
use serde::Deserialize;

/// Most engine steps per millisecond a file may ask for.
pub const MAX_STEPS_PER_MS: usize = 100;
/// `robot.max_force` when the file leaves it out, N.
pub const DEFAULT_MAX_FORCE: f64 = 100.0;
/// `robot.max_torque` when the file leaves it out, N mm.
pub const DEFAULT_MAX_TORQUE: f64 = 5000.0;
/// The default blow-up bound on penetration is this many times the
/// labels' `penetration` (when positive), mm.
pub const PENETRATION_BOUND_OF_LABELS: f64 = 10.0;
/// Else this many times `engine.allowed_error`, mm.
pub const PENETRATION_BOUND_OF_ALLOWED: f64 = 100.0;
/// Else (both zero) this, mm.
pub const PENETRATION_BOUND_FLOOR: f64 = 0.1;

/// The `[engine]` table as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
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

/// The engine's settings (validated).
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSettings {
    /// Engine steps per recorded millisecond, when the file fixes them;
    /// `None`: the engine crate chooses them (the planar one under the
    /// wrist coupling's stability limit, `contact_physics::stability`).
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

impl EngineSpec {
    /// The checked settings.
    pub fn validate(&self, c: &Check) -> Result<EngineSettings, MotionsError> {
        let e = self;
        Ok(EngineSettings {
            steps_per_ms: match e.steps_per_ms {
                Some(n) => Some(c.count("engine.steps_per_ms", n, MAX_STEPS_PER_MS)?),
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
        })
    }
}

impl EngineSettings {
    /// The penetration past which a motion stops as a blow-up, mm:
    /// `engine.max_penetration` when given, else
    /// [`PENETRATION_BOUND_OF_LABELS`] times `labels.penetration` when that
    /// is positive (the contact compliance the analytical method allows),
    /// else [`PENETRATION_BOUND_OF_ALLOWED`] times `engine.allowed_error`
    /// (the overlap the solver leaves) when positive, else
    /// [`PENETRATION_BOUND_FLOOR`]. Sound motions of the shipped planar
    /// files stay below a tenth of it (deepest 0.0075 mm against 0.1 mm on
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

/// The `[robot]` table as written (mass in kg, angles in degrees).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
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

fn default_max_force() -> f64 {
    DEFAULT_MAX_FORCE
}

fn default_max_torque() -> f64 {
    DEFAULT_MAX_TORQUE
}

/// The robot (validated, code units). The part's inertia is its shape's
/// (the nominal part, uniform density, of this mass), worked out by the
/// engine crate.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The part's mass, tonnes (the engines' mass unit).
    pub mass: f64,
    /// Translational wrist stiffness, N/mm.
    pub stiffness: f64,
    /// Rotational wrist stiffness, N mm/rad.
    pub torsion: f64,
    /// Damping ratio of the wrist (against the part's mass and inertia).
    pub damping_ratio: f64,
    /// Force-control admittance: mm/s of commanded speed per N of force
    /// error.
    pub admittance: f64,
    /// Rotational admittance, rad/s per N mm of torque error.
    pub admittance_turn: f64,
    /// Speed limit of the commanded flange motion, mm/s.
    pub max_speed: f64,
    /// Turn-rate limit of the flange, rad/s.
    pub max_turn: f64,
    /// Least distance of the start pose from every obstacle, mm.
    pub start_clearance: f64,
    /// The wrist force's protective limit, N (magnitude): a motion whose
    /// wrist force passes it stops there (the robot's protective stop);
    /// the unbalanced-wrench bound reads it.
    pub max_force: f64,
    /// The wrist torque's protective limit, N mm.
    pub max_torque: f64,
}

impl RobotSpec {
    /// The checked robot, in code units.
    pub fn validate(&self, c: &Check) -> Result<Robot, MotionsError> {
        let r = self;
        Ok(Robot {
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
        })
    }
}

/// The `[labels]` table as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelSpec {
    touch_distance: f64,
    feature_radius: f64,
    dynamic_force: f64,
    dynamic_torque: f64,
    #[serde(default)]
    penetration: f64,
}

/// How engine contacts become labels (validated, mm, N, N mm).
#[derive(Clone, Debug, PartialEq)]
pub struct LabelRules {
    /// A contact point counts when its gap is at most this, mm (or when it
    /// carried a normal impulse over the last engine step).
    pub touch_distance: f64,
    /// A touching point is a basic contact when that contact's touch point
    /// lies within this of it, mm (each engine's `label` module says how
    /// the features are matched).
    pub feature_radius: f64,
    /// A step is dynamic when the wrist's reaction (noise aside) differs
    /// from the contacts' wrench by more than this in a force component,
    /// N: the quasi-static balance does not hold there (inertia, wrist
    /// damping).
    pub dynamic_force: f64,
    /// The same bound on the torque components, N mm.
    pub dynamic_torque: f64,
    /// How deep the engine's contacts may overlap, mm (contact
    /// compliance; optional, 0 by default): the analytical method's engine
    /// task allows it.
    pub penetration: f64,
}

impl LabelSpec {
    /// The checked rules.
    pub fn validate(&self, c: &Check) -> Result<LabelRules, MotionsError> {
        let l = self;
        Ok(LabelRules {
            touch_distance: c.non_negative("labels.touch_distance", l.touch_distance, 1.0, "mm")?,
            feature_radius: c.positive("labels.feature_radius", l.feature_radius, 10.0, "mm")?,
            dynamic_force: c.positive("labels.dynamic_force", l.dynamic_force, 1e4, "N")?,
            dynamic_torque: c.positive("labels.dynamic_torque", l.dynamic_torque, 1e7, "N mm")?,
            penetration: c.non_negative("labels.penetration", l.penetration, 10.0, "mm")?,
        })
    }
}
