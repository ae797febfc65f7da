//! One motion: draw the deviations, the start and the strategy's
//! commands, run the engine under the robot's force control, record every
//! millisecond.
//!
//! # The robot
//! The robot's flange `R` follows the commanded motion exactly (a stiff
//! position-controlled arm, a kinematic pose integrated here); the gripper
//! frame `G` (with the force/torque sensor, on the part's side, where the
//! slip puts it: `contact_spatial::deviation::gripper_pose`) is coupled
//! to it by a compliant wrist, an explicit 6-DOF spring-damper applied at
//! `G`'s origin on every engine step (world frame):
//! `f = k (p_R - p_G) + d (v_R - v_G)`,
//! `t = k_r rotvec(R_R R_G^T) + d_r (w_R - w_G)`,
//! with `d = 2 z sqrt(k m)` and `d_r = 2 z sqrt(k_r I)` (`I` the part's
//! largest principal moment of inertia).
//!
//! The flange moves by admittance control: on the axes a segment complies
//! along, its twist is the commanded one plus the admittance times the
//! error of the sensed reaction wrench from the commanded one (world
//! frame), `v = v_cmd + A (F_sensed - F_cmd)` and
//! `w = w_cmd + A_r (T_sensed - T_cmd)`; along the others the commanded
//! twist. Speeds are clipped to the robot's limits.
//!
//! # What is recorded
//! Per millisecond: the sensed wrench is the coupling's reaction in the
//! actual gripper frame `G` (torque about its origin) plus the sensor
//! error; the sensed pose is the flange's, corrected by the wrist
//! deflection the robot computes from the sensed wrench and its known
//! stiffness, composed with the positioning error and the nominal grasp
//! (`sensed_pose`). Sensor and positioning errors are drawn per step,
//! uniform within the task's bounds; the part's shape, the environment's
//! faces, the slip and friction once per motion (`Deviations::draw`).
//! The truth: the actual pose, the contacts' wrench (from the engine's
//! change of momentum, [`crate::engine::World::contact_wrench`]), the
//! label ([`crate::label`]), the penetration.
//!
//! # Blow-ups
//! The coupling is explicit: stable only below a limit on the engine step
//! (`engine.steps_per_ms` is the file's choice). After every recorded
//! millisecond the motion stops with [`EpisodeError::BlowUp`] when a state
//! is not finite, the penetration passes `engine.max_penetration`, or the
//! wrist's wrench passes the robot's protective limits.
//!
//! * [`error`]: what can stop a motion.
//! * [`control`]: what the robot does for a while, drawn from a segment.
//! * [`start`]: the deviations, scene, world and start pose of a motion.
//! * [`drive`](mod@drive): the millisecond loop.

pub mod control;
pub mod drive;
pub mod error;
pub mod start;

pub use control::{Control, SpatialCommand, draw_segment};
pub use drive::drive;
pub use error::{BlowUp, EpisodeError};
pub use start::{Setup, setup};

use crate::label::{Labeller, Mark};
use crate::motions::Motions;
use contact_spatial::deviation::Deviations;
use contact_spatial::{SpatialSample, SpatialTask};
use nalgebra::Isometry3;
use rand::Rng;

/// One recorded step of a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Time since the motion's start, s.
    pub t: f64,
    /// What the robot sensed: the 12 columns.
    pub sensed: SpatialSample,
    /// What it commanded.
    pub command: SpatialCommand,
    /// The derived formation (an index into the formations' list), when
    /// the step has one.
    pub formation: Option<usize>,
    /// What the step is.
    pub mark: Mark,
    /// Actual part pose.
    pub pose: Isometry3<f64>,
    /// The contacts' wrench in the actual gripper frame, torque about its
    /// origin: `fx, fy, fz` (N), `tx, ty, tz` (N mm).
    pub wrench: [f64; 6],
    /// The wrench the contacts do not balance: the wrist's reaction (no
    /// sensor error) minus [`Step::wrench`], same frame and units.
    pub unbalanced: [f64; 6],
    /// The touching basic contacts that mapped, ascending.
    pub contacts: Vec<usize>,
    /// Deepest penetration, mm.
    pub penetration: f64,
}

/// One motion's record.
#[derive(Clone, Debug, PartialEq)]
pub struct Episode {
    /// Index of the strategy in the motions file.
    pub strategy: usize,
    /// The deviations drawn for the motion (positioning and sensor errors
    /// are redrawn per step and left zero here).
    pub deviations: Deviations,
    /// The part's start pose.
    pub start: Isometry3<f64>,
    /// The steps, one per millisecond.
    pub steps: Vec<Step>,
}

/// Run one motion of strategy `which` with its own random stream `rng`:
/// deviations, start and commands are drawn from it in that order, then
/// per step the sensor and positioning errors.
pub fn run(
    task: &SpatialTask,
    motions: &Motions,
    labeller: &Labeller,
    which: usize,
    rng: &mut (impl Rng + ?Sized),
) -> Result<Episode, EpisodeError> {
    let strategy = &motions.strategies[which];
    let mut s = setup(task, motions, strategy, rng)?;
    let drawn: Vec<Control> = strategy
        .segments
        .iter()
        .map(|g| draw_segment(rng, g))
        .collect();
    let total: usize = drawn.iter().map(|d| d.steps).sum();
    let mut seg = 0;
    let mut left = drawn.first().map_or(0, |d| d.steps);
    let steps = drive(task, motions, labeller, &mut s, total, rng, |_| {
        while left == 0 {
            seg += 1;
            left = drawn.get(seg)?.steps;
        }
        left -= 1;
        drawn.get(seg).copied()
    })?;
    Ok(Episode {
        strategy: which,
        deviations: s.deviations,
        start: s.start,
        steps,
    })
}
