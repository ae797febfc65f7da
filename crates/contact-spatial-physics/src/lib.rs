//! Motions of a spatial (6-DOF) task in an independent rigid-body engine
//! ([rapier](https://rapier.rs), 3D, f64), recorded as trajectories of
//! labelled 12-column samples: the planar `contact-physics` engine's
//! design in space, the referee our own simulator cannot be.
//!
//! * [`motions`]: the motions file (engine settings, robot, labelling
//!   rules, strategies).
//! * [`pieces`]: the environment as fixed convex pieces, made from the
//!   deviated scene of `contact-spatial`.
//! * [`engine`]: the rapier world of one motion.
//! * [`episode`]: one motion under the robot's admittance control through
//!   a 6-DOF compliant wrist, recorded per millisecond.
//! * [`label`]: engine contact points to basic contacts and formations,
//!   and the steps' marks.
//! * [`bound`]: the largest wrench a recorded step's contacts can leave
//!   unbalanced, from the robot and the part.
//! * [`soundness`](mod@soundness): the analytical method's task for engine steps (the
//!   bound added to the sensor error) and the check of an estimator on
//!   every labelled step.
//! * [`stats`]: what a set of motions holds.
//! * [`trajectory`]: trajectory files (CSV, readable as sample files).
//!
//! Frames, units and signs are `contact-spatial`'s (its crate docs): mm,
//! s, N, N mm, rad; the engine's masses are in tonnes so that its forces
//! are newtons.
//!
//! # Example
//!
//! ```no_run
//! use contact_spatial::{Formations, Search, SpatialTask};
//! use contact_spatial_physics::{Labeller, Motions, simulate};
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
//! let path = format!("{dir}/tasks/cube-corner.toml");
//! let task = SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
//! let path = format!("{dir}/motions/cube-corner.toml");
//! let motions = Motions::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
//! let formations = Formations::derive(&task, Search::default());
//! let labeller = Labeller::new(&task, &formations);
//! let episodes = simulate(&task, &labeller, &motions, 4, 7).unwrap();
//! assert_eq!(episodes.len(), 4);
//! ```

pub mod bound;
pub mod engine;
pub mod episode;
pub mod label;
pub mod motions;
pub mod pieces;
pub mod soundness;
pub mod stats;
pub mod trajectory;

pub use bound::{UnbalancedBound, bound_of, unbalanced_bound};
pub use episode::{BlowUp, Episode, EpisodeError, SpatialCommand, Step};
pub use label::{Labeller, Mark};
pub use motions::{Motions, MotionsError};
pub use soundness::{EngineTaskError, Soundness, engine_task, soundness};
pub use stats::MotionStats;

use contact_spatial::SpatialTask;

/// Whether the motions file `motions` (named `file` in messages) is
/// written for `task` (by name).
pub fn check_task(task: &SpatialTask, motions: &Motions, file: &str) -> Result<(), MotionsError> {
    if motions.task != task.name() {
        return Err(MotionsError::Invalid {
            file: file.to_string(),
            key: "task".into(),
            message: format!(
                "is {:?}, but the task file is {:?}; a motions file names the task it is written for",
                motions.task,
                task.name()
            ),
        });
    }
    Ok(())
}

/// Run `count` motions of `task`, labelled by `labeller`: motion `k` uses
/// strategy `k mod strategies` and ChaCha8 stream `k` of `seed`, so the
/// same seed gives the same motions on any thread count. When any motion
/// fails the answer is the failure of the first by index
/// ([`EpisodeError::Motion`], with how many failed).
pub fn simulate(
    task: &SpatialTask,
    labeller: &Labeller,
    motions: &Motions,
    count: usize,
    seed: u64,
) -> Result<Vec<Episode>, EpisodeError> {
    let n = motions.strategies.len();
    contact_engine::runs::run_seeded(count, seed, |k, rng| {
        episode::run(task, motions, labeller, k % n, rng)
    })
    .map_err(|f| EpisodeError::Motion {
        motion: f.index,
        strategy: motions.strategies[f.index % n].name.clone(),
        failed: f.failed,
        count,
        source: Box::new(f.error),
    })
}
