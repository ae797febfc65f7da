//! What can stop a motion: a start not found, a shape the engine rejects,
//! a blow-up, the wrist's protective limit.

use crate::stability::StabilityError;

/// A motion could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum EpisodeError {
    /// No collision-free start pose was found in the sampling region.
    #[error(
        "no start pose in the sampling region at least {clearance} mm from every obstacle after {tries} tries; lower `robot.start_clearance` or widen the task's `[sampling]`"
    )]
    NoStart {
        /// The clearance asked for, mm.
        clearance: f64,
        /// Tries made.
        tries: usize,
    },
    /// The engine could not build the part's polygon.
    #[error("the engine rejected the part polygon")]
    Shape,
    /// A closed loop was asked of a motions file without a `[plan]`.
    #[error("the motions file has no [plan]: the closed loop needs one")]
    NoPlan,
    /// No engine step could be chosen for the wrist coupling
    /// (`engine.steps_per_ms` left out).
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// The engine blew up: a state not finite, a penetration past its
    /// bound, or a wrench the wrist cannot give ([`BlowUp`]).
    #[error(transparent)]
    BlowUp(Box<BlowUp>),
    /// The wrist's wrench passed its protective limit (`robot.max_force`,
    /// `robot.max_torque`), on which the unbalanced-wrench bound rests
    /// ([`crate::bound`]).
    #[error(
        "at t = {t:.3} s the wrist {what} is {value:.4} {unit}, past `{key}` = {bound} {unit}, the wrist's protective limit on which the analytical method's unbalanced-wrench bound rests (docs/physics.md); if the robot takes it, raise `{key}` (the bound grows with it), else command a gentler motion; a calm motion that jumps there within milliseconds is the engine blowing up (raise `engine.steps_per_ms` or leave it out)"
    )]
    WristLimit {
        /// Time since the motion's start, s.
        t: f64,
        /// `force` or `torque`.
        what: &'static str,
        /// Its magnitude.
        value: f64,
        /// The limit.
        bound: f64,
        /// The unit of both.
        unit: &'static str,
        /// The key of the limit.
        key: &'static str,
    },
    /// One motion of a set failed ([`crate::simulate`]): the first by
    /// index.
    #[error(
        "motion {motion} (strategy `{strategy}`; {failed} of {count} motions failed): {source}"
    )]
    Motion {
        /// Index of the motion.
        motion: usize,
        /// Its strategy's name.
        strategy: String,
        /// How many of the set failed.
        failed: usize,
        /// How many the set has.
        count: usize,
        /// What went wrong.
        source: Box<EpisodeError>,
    },
}

/// What passed which bound when a motion blew up, and what to change.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "at t = {t:.3} s {what} is {value:.4} {unit}, past its bound {bound:.4} {unit} ({bound_is}): the engine blew up at {steps_per_ms} engine steps per ms ({how}); {advice}"
)]
pub struct BlowUp {
    /// Time since the motion's start, s.
    pub t: f64,
    /// What passed its bound.
    pub what: &'static str,
    /// Its value (NaN or infinite for a state not finite).
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// The unit of both.
    pub unit: &'static str,
    /// Where the bound comes from.
    pub bound_is: String,
    /// The engine steps per ms in use.
    pub steps_per_ms: usize,
    /// How they were set, with the stability limit.
    pub how: String,
    /// What to change.
    pub advice: String,
}
