//! One motion: draw the deviations and the strategy's commands, run the
//! engine under the robot's force control, record every millisecond.
//!
//! # The robot
//! The robot's flange `R` follows the commanded motion exactly (a stiff
//! position-controlled arm); the gripper frame `G` (with the force/torque
//! sensor, on the part's side) is coupled to it by a compliant wrist, a
//! spring-damper of stiffness `k` (N/mm), `k_r` (N mm/rad). The coupling's
//! wrench on the part at `G`'s origin is
//! `f = k (p_R - p_G) + d (v_R - v_G)`, `t = k_r (th_R - th_G) + d_r (w_R - w_G)`,
//! with `d = 2 z sqrt(k m)`, `d_r = 2 z sqrt(k_r I)`.
//!
//! The flange moves by a generalized damper (force control by admittance):
//! along the complying axes its velocity is the commanded one plus the
//! admittance times the error of the sensed reaction wrench from the
//! commanded one (world frame), `v = v_cmd + a (F_sensed - F_cmd)`; along
//! the others it is the commanded velocity. Speeds are clipped to the
//! robot's limits.
//!
//! # Blow-ups
//! The coupling is explicit: stable only below a limit on the engine step
//! ([`crate::stability`], which also chooses the steps when the motions
//! file leaves them out). After every recorded millisecond [`drive`]
//! stops the motion with [`EpisodeError::BlowUp`] when a state is not
//! finite, the penetration passes
//! [`crate::motions::EngineSettings::penetration_bound`], or the wrench the
//! contacts do not balance passes [`wrench_bounds`].
//!
//! # What is recorded
//! Per millisecond: the sensed wrench is the coupling's reaction (the
//! wrench the contacts balance when the part is at rest) in `G`, plus the
//! sensor error; the sensed configuration is the robot's flange pose with
//! its positioning error, corrected by the wrist deflection the robot
//! computes from the sensed wrench and its known stiffness, composed with
//! the nominal grasp. Both errors are drawn per step from the task's
//! bounds; the part's shape, the fixture, the slip and friction once per
//! motion.
//!
//! # Where the code is
//! * [`error`]: what can stop a motion ([`EpisodeError`], [`BlowUp`]).
//! * [`control`]: what the robot does for a while ([`Control`]), drawn from
//!   a strategy's segment.
//! * [`start`]: the deviations, actual geometry and start pose of a motion.
//! * [`drive`](mod@drive): the millisecond loop: force control, engine steps,
//!   sensing, labelling.
//! * [`blow_up`]: the bounds past which a motion has blown up, and the
//!   checks of a recorded millisecond against them.

pub mod blow_up;
pub mod control;
pub mod drive;
pub mod error;
pub mod start;

pub use blow_up::{WRENCH_BOUND_FACTOR, wrench_bounds};
pub use control::{Control, draw_segment};
pub use drive::{drive, drive_with};
pub use error::{BlowUp, EpisodeError};
pub use start::setup;

use crate::label::Mark;
use crate::motions::{Motions, Strategy};
use crate::perturb::MotionChanges;
use contact_model::cspace::Pose;
use contact_model::{Command, ContactSet, Deviations, SensedSample, StateIndex, Task};
use rand::Rng;

/// One recorded step of a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Time since the motion's start, s.
    pub t: f64,
    /// What the robot sensed.
    pub sensed: SensedSample,
    /// What it commanded.
    pub command: Command,
    /// The derived state, when the step has one.
    pub state: Option<StateIndex>,
    /// What the step is.
    pub mark: Mark,
    /// Actual part pose.
    pub pose: Pose,
    /// The contact wrench (sum of the engine's contact forces) in the
    /// actual gripper frame, torque about its origin: the wrench of the
    /// quasi-static model, `(fx, fy, tau)` in N, N mm.
    pub wrench: [f64; 3],
    /// The wrench the contacts do not balance, `(fx, fy, tau)` in N, N mm,
    /// gripper frame, torque about its origin: the sensed reaction with the
    /// sensor error left out, minus [`Step::wrench`] (what accelerates the
    /// part: `-M dv / h` over the last engine step, [`crate::bound`]).
    pub unbalanced: [f64; 3],
    /// The touching contacts.
    pub contacts: ContactSet,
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
    /// The steps, one per millisecond.
    pub steps: Vec<Step>,
}

/// Run one motion of `strategy` (index `which`) with its own random stream
/// `rng`: deviations, start and commands are drawn from it in that order,
/// then per step the positioning and sensor errors.
pub fn run(
    task: &Task,
    motions: &Motions,
    which: usize,
    rng: &mut (impl Rng + ?Sized),
) -> Result<Episode, EpisodeError> {
    run_with(task, motions, which, rng, &MotionChanges::default())
}

/// [`run`] with `changes` (a friction coefficient in place of the drawn
/// one, a sensor error of the motion: [`crate::perturb`]); the default
/// changes nothing.
pub fn run_with(
    task: &Task,
    motions: &Motions,
    which: usize,
    rng: &mut (impl Rng + ?Sized),
    changes: &MotionChanges,
) -> Result<Episode, EpisodeError> {
    let strategy: &Strategy = &motions.strategies[which];
    let (mut dev, geom, start) = setup(task, motions, None, rng)?;
    if let Some(f) = changes.friction {
        dev.friction = f;
    }
    let drawn: Vec<Control> = strategy
        .segments
        .iter()
        .map(|s| draw_segment(rng, s))
        .collect();
    let total: usize = drawn.iter().map(|d| d.steps).sum();
    // the segments one after the other, a step at a time
    let mut seg = 0;
    let mut left = drawn.first().map_or(0, |d| d.steps);
    let steps = drive_with(
        task,
        motions,
        &dev,
        &geom,
        &start,
        total,
        rng,
        &changes.sensor,
        |_, _| {
            while left == 0 {
                seg += 1;
                left = drawn.get(seg)?.steps;
            }
            left -= 1;
            drawn.get(seg).copied()
        },
    )?;
    Ok(Episode {
        strategy: which,
        deviations: dev,
        steps,
    })
}
