//! Insertion motions of a task in an independent rigid-body engine
//! ([rapier](https://rapier.rs), 2D, f64), recorded as trajectories of
//! labelled samples: the referee our own simulator cannot be, since it
//! shares the estimators' model.
//!
//! * [`motions`]: the motions file (engine settings, robot, labelling
//!   rules, strategies).
//! * [`engine`]: the rapier world of one motion.
//! * [`episode`]: one motion under the robot's force control, recorded per
//!   millisecond.
//! * [`stability`]: the wrist coupling's stability limit on the engine
//!   step, and the steps per millisecond chosen under it.
//! * [`perturb`]: changes to the engine, the robot and the sensor at run
//!   time (robustness experiments); the default changes nothing.
//! * [`label`]: engine contact points to the task's contacts and states.
//! * [`stats`]: what a set of motions holds, and how physical its labels are.
//! * [`trajectory`]: trajectory files (CSV, readable as sample files).
//!
//! Units: mm, s, N, N mm, rad; the engine's masses are in tonnes so that
//! its forces are newtons.

pub mod bound;
pub mod engine;
pub mod episode;
pub mod label;
pub mod motions;
pub mod perturb;
pub mod stability;
pub mod stats;
pub mod trajectory;

pub use bound::{UnbalancedBound, unbalanced_bound};
pub use contact_model::Command;
pub use episode::{BlowUp, Episode, EpisodeError, Step};
pub use label::Mark;
pub use motions::{Motions, MotionsError};
pub use perturb::{Perturbation, simulate_perturbed};
pub use stability::{EngineSteps, EngineWarning, StabilityError, engine_steps};
pub use stats::MotionStats;

use contact_model::Task;

/// Whether the motions file `motions` is written for `task` (by name), and
/// its goal and its plan's commands name states of the task.
pub fn check_task(task: &Task, motions: &Motions, file: &str) -> Result<(), MotionsError> {
    if !motions.tasks.iter().any(|t| t == task.name()) {
        return Err(MotionsError::Invalid {
            file: file.to_string(),
            key: "task".into(),
            message: format!(
                "is {:?}, but the task file is {:?}; a motions file names the tasks it is written for",
                motions.tasks,
                task.name()
            ),
        });
    }
    for g in &motions.goal {
        if task.states().index_of_number(*g).is_none() {
            return Err(MotionsError::Invalid {
                file: file.to_string(),
                key: "goal".into(),
                message: format!(
                    "names state {g}, which task {:?} does not have",
                    task.name()
                ),
            });
        }
    }
    // a plan's command for a state the task lacks would never run: a typo
    // or a plan written for another numbering
    if let Some(plan) = &motions.plan {
        for (k, (number, _)) in plan.states.iter().enumerate() {
            if task.states().index_of_number(*number).is_none() {
                return Err(MotionsError::Invalid {
                    file: file.to_string(),
                    key: format!("plan.state[{k}].number"),
                    message: format!(
                        "is {number}, a state task {:?} does not have (its states are 1 to {})",
                        task.name(),
                        task.states().len()
                    ),
                });
            }
        }
    }
    Ok(())
}

/// `task` as the analytical method needs it on the engine's motions of
/// `motions`: with the unbalanced-wrench bound derived from the robot and
/// the part ([`unbalanced_bound`]: `uncertainty.unbalanced_force = [F, F]`,
/// `unbalanced_torque = T`) and the labels' contact compliance
/// (`uncertainty.penetration`, the larger of the task's and the labels'
/// `penetration`). Every labelled step inside the sampling region, dynamic
/// ones included, is a sample of this model: the analytical method built
/// from it allows for what the contacts leave unbalanced (inertia, the
/// wrist's damping, an impact, a release) and for contacts that overlap.
/// `Err` when the bound has no engine step ([`EngineTaskError::Stability`]) or
/// the task does not validate.
pub fn engine_task(task: &Task, motions: &Motions) -> Result<Task, EngineTaskError> {
    let b = unbalanced_bound(task, motions)?;
    Ok(with_unbalanced(
        task,
        motions,
        b.force,
        b.torque,
        "the engine's unbalanced-wrench bound",
    )?)
}

/// `task` with the label threshold of a quasi-static step
/// (`labels.dynamic_force`, `dynamic_torque`) as its unbalanced-wrench
/// bound, and the labels' contact compliance: what [`engine_task`]
/// gave before the bound was derived. Sound on the steps marked
/// quasi-static by construction, not on the dynamic ones; kept to measure
/// what the derived bound costs and to show that the engine-soundness
/// check can fail.
pub fn quasi_static_task(task: &Task, motions: &Motions) -> Result<Task, contact_model::TaskError> {
    let l = &motions.labels;
    with_unbalanced(
        task,
        motions,
        l.dynamic_force,
        l.dynamic_torque,
        "the labels' quasi-static threshold",
    )
}

fn with_unbalanced(
    task: &Task,
    motions: &Motions,
    force: f64,
    torque: f64,
    what: &str,
) -> Result<Task, contact_model::TaskError> {
    let mut spec = task.spec().clone();
    spec.uncertainty.unbalanced_force = [force, force];
    spec.uncertainty.unbalanced_torque = torque;
    spec.uncertainty.penetration = spec.uncertainty.penetration.max(motions.labels.penetration);
    Task::from_spec(spec, &format!("{} with {what}", task.name()))
}

/// The engine's task could not be built ([`engine_task`]).
#[derive(Debug, thiserror::Error)]
pub enum EngineTaskError {
    /// No engine step, so no bound.
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// The task with the bounds does not validate.
    #[error(transparent)]
    Task(#[from] contact_model::TaskError),
}

/// Run `count` motions: motion `k` uses strategy `k mod strategies` and
/// ChaCha8 stream `k` of `seed`, so the same seed gives the same motions on
/// any thread count. When any motion fails (a blow-up: [`EpisodeError::BlowUp`])
/// the answer is the failure of the first by index
/// ([`EpisodeError::Motion`], with how many failed).
pub fn simulate(
    task: &Task,
    motions: &Motions,
    count: usize,
    seed: u64,
) -> Result<Vec<Episode>, EpisodeError> {
    // steps or no engine: one answer for every motion
    engine_steps(task, motions).map_err(EpisodeError::from)?;
    let n = motions.strategies.len();
    contact_engine::runs::run_seeded(count, seed, |k, rng| {
        episode::run(task, motions, k % n, rng)
    })
    .map_err(|f| EpisodeError::Motion {
        motion: f.index,
        strategy: motions.strategies[f.index % n].name.clone(),
        failed: f.failed,
        count,
        source: Box::new(f.error),
    })
}
