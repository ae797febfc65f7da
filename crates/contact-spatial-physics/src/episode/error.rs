//! What can stop a motion.

use crate::engine::EngineError;
use crate::pieces::PieceError;

/// Why a motion blew up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BlowUp {
    /// A state of the engine or the wrist is not finite.
    #[error("a state is not finite")]
    NotFinite,
    /// The part overlaps a piece deeper than `engine.max_penetration`.
    #[error("penetration {depth} mm passes the bound {bound} mm")]
    Penetration {
        /// The penetration, mm.
        depth: f64,
        /// The bound, mm.
        bound: f64,
    },
    /// The wrist's force passes the robot's protective limit.
    #[error("the wrist force {force} N passes robot.max_force {bound} N")]
    Force {
        /// Its magnitude, N.
        force: f64,
        /// The limit, N.
        bound: f64,
    },
    /// The wrist's torque passes the robot's protective limit.
    #[error("the wrist torque {torque} N mm passes robot.max_torque {bound} N mm")]
    Torque {
        /// Its magnitude, N mm.
        torque: f64,
        /// The limit, N mm.
        bound: f64,
    },
}

/// A motion that could not be run.
#[derive(Debug, thiserror::Error)]
pub enum EpisodeError {
    /// The environment's pieces cannot be made.
    #[error(transparent)]
    Pieces(#[from] PieceError),
    /// The engine's world cannot be built.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// No start pose of the strategy's start region keeps the clearance.
    #[error(
        "no start pose of {tries} drawn from the strategy's start region keeps robot.start_clearance = {clearance} mm from the environment"
    )]
    NoStart {
        /// The clearance asked for, mm.
        clearance: f64,
        /// How many poses were drawn.
        tries: usize,
    },
    /// The motion blew up at `t`.
    #[error("the motion blew up at t = {t} s: {why}")]
    BlowUp {
        /// Time since the start, s.
        t: f64,
        /// Why.
        why: BlowUp,
    },
    /// One of a run's motions failed (the first by index).
    #[error("motion {motion} (strategy {strategy:?}) failed, {failed} of {count}: {source}")]
    Motion {
        /// Its index.
        motion: usize,
        /// Its strategy's name.
        strategy: String,
        /// How many of the run failed.
        failed: usize,
        /// How many the run had.
        count: usize,
        /// Why it failed.
        source: Box<EpisodeError>,
    },
}
