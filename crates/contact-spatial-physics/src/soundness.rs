//! The analytical method's task for engine data, and the check that no
//! labelled engine step loses its formation (docs/physics.md, "Spatial
//! motions", "Spatial: the bound for a rigid body in space").
//!
//! * [`engine_task`]: the spatial task with the [`crate::bound`] added to
//!   the sensor error of every force and torque component: the wrench a
//!   recorded step's contacts give lies within it of the sensed one.
//! * [`soundness`]: any estimator of spatial samples on every labelled
//!   step of some motions, by mark: steps, exclusions (the true formation
//!   not in the answer), single answers, mean answer size.

use crate::bound::{UnbalancedBound, unbalanced_bound};
use crate::engine::EngineError;
use crate::episode::Episode;
use crate::label::Mark;
use crate::motions::Motions;
use contact_core::{EstimateError, Estimator};
use contact_spatial::{SpatialSample, SpatialTask, SpatialTaskError};
use rayon::prelude::*;

/// The engine's task could not be built ([`engine_task`]).
#[derive(Debug, thiserror::Error)]
pub enum EngineTaskError {
    /// No bound: the part has no volume.
    #[error(transparent)]
    Bound(#[from] EngineError),
    /// The task with the bound does not validate.
    #[error(transparent)]
    Task(#[from] SpatialTaskError),
}

/// `task` with the unbalanced-wrench bound of `motions`
/// ([`crate::bound::unbalanced_bound`]) added to its sensor error on every
/// force (N) and torque (N mm) component: what the analytical method is
/// to be built from for engine steps. The bound is on the magnitudes, so
/// on each component; the simulator's samples of this task would draw the
/// bound as sensor noise (use the task as it is for them).
pub fn engine_task(
    task: &SpatialTask,
    motions: &Motions,
) -> Result<(SpatialTask, UnbalancedBound), EngineTaskError> {
    let b = unbalanced_bound(task, motions)?;
    let t = with_unbalanced(
        task,
        b.force,
        b.torque,
        "the engine's unbalanced-wrench bound",
    )?;
    Ok((t, b))
}

/// `task` with `force` (N) and `torque` (N mm) added to every component of
/// its sensor error, named `"<name> with <what>"`.
pub fn with_unbalanced(
    task: &SpatialTask,
    force: f64,
    torque: f64,
    what: &str,
) -> Result<SpatialTask, SpatialTaskError> {
    let mut spec = task.spec().clone();
    for k in 0..3 {
        spec.uncertainty.sensor_force[k] += force;
        spec.uncertainty.sensor_torque[k] += torque;
    }
    spec.name = format!("{} with {what}", task.name());
    SpatialTask::from_spec(spec, task.source())
}

/// The steps of one mark an estimator was checked on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MarkTally {
    /// Labelled steps checked.
    pub steps: usize,
    /// Steps whose true formation the answer leaves out.
    pub excluded: usize,
    /// Of those, empty answers.
    pub empty: usize,
    /// Single-formation answers.
    pub single: usize,
    /// Sum of the answers' sizes (formations).
    pub answered: usize,
}

impl MarkTally {
    /// The share of single answers.
    pub fn single_share(&self) -> f64 {
        self.single as f64 / self.steps.max(1) as f64
    }

    /// The mean answer size, formations.
    pub fn mean_size(&self) -> f64 {
        self.answered as f64 / self.steps.max(1) as f64
    }
}

/// One step whose true formation an estimator excluded.
#[derive(Clone, Debug, PartialEq)]
pub struct Exclusion {
    /// The motion (index into the episodes).
    pub motion: usize,
    /// Its time, s.
    pub t: f64,
    /// Its mark.
    pub mark: Mark,
    /// The true formation.
    pub formation: usize,
    /// The answer.
    pub answer: Vec<usize>,
    /// The step's unbalanced wrench (gripper frame, N and N mm).
    pub unbalanced: [f64; 6],
}

/// An estimator on every labelled step inside the region of some motions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Soundness {
    /// Quasi-static steps (mark contact).
    pub contact: MarkTally,
    /// Dynamic steps.
    pub dynamic: MarkTally,
    /// The excluded steps, by motion and time.
    pub exclusions: Vec<Exclusion>,
    /// The largest unbalanced force component of any checked step, N.
    pub max_unbalanced_force: f64,
    /// The largest unbalanced torque component, N mm.
    pub max_unbalanced_torque: f64,
    /// The deepest penetration of any checked step, mm.
    pub deepest: f64,
}

impl Soundness {
    /// Both marks' steps.
    pub fn steps(&self) -> usize {
        self.contact.steps + self.dynamic.steps
    }
}

/// Run `estimator` on every step of `episodes` marked contact or dynamic
/// (a derived formation, inside the region), in parallel (the answer does
/// not depend on the thread count). `Err` on the first sample it refuses.
pub fn soundness<E>(estimator: &E, episodes: &[Episode]) -> Result<Soundness, EstimateError>
where
    E: Estimator<Sample = SpatialSample> + Sync,
{
    let steps: Vec<(usize, &crate::Step)> = episodes
        .iter()
        .enumerate()
        .flat_map(|(k, e)| e.steps.iter().map(move |s| (k, s)))
        .filter(|(_, s)| matches!(s.mark, Mark::Contact | Mark::Dynamic) && s.formation.is_some())
        .collect();
    let answers: Vec<Result<Vec<usize>, EstimateError>> = steps
        .par_iter()
        .map(|(_, s)| {
            estimator
                .estimate(&s.sensed)
                .map(|e| e.candidates.iter().map(|k| k.0).collect())
        })
        .collect();
    let mut out = Soundness::default();
    for ((motion, s), answer) in steps.into_iter().zip(answers) {
        let answer = answer?;
        let Some(truth) = s.formation else { continue };
        let tally = if s.mark == Mark::Contact {
            &mut out.contact
        } else {
            &mut out.dynamic
        };
        tally.steps += 1;
        tally.answered += answer.len();
        tally.single += usize::from(answer.len() == 1);
        let u = &s.unbalanced;
        out.max_unbalanced_force = u[..3]
            .iter()
            .fold(out.max_unbalanced_force, |a, x| a.max(x.abs()));
        out.max_unbalanced_torque = u[3..]
            .iter()
            .fold(out.max_unbalanced_torque, |a, x| a.max(x.abs()));
        out.deepest = out.deepest.max(s.penetration);
        if !answer.contains(&truth) {
            tally.excluded += 1;
            tally.empty += usize::from(answer.is_empty());
            out.exclusions.push(Exclusion {
                motion,
                t: s.t,
                mark: s.mark,
                formation: truth,
                answer,
                unbalanced: s.unbalanced,
            });
        }
    }
    Ok(out)
}
