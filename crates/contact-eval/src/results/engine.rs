//! The estimators on motions in the rapier engine: the analytical method
//! as the quasi-static model, with the derived unbalanced-wrench bound and
//! with the labels' threshold; the nets trained on each kind of data.

use crate::transfer::TransferRow;
use contact_model::Task;
use contact_physics::{Episode, Motions};
use serde::{Deserialize, Serialize};

/// The estimators on motions in the rapier engine (the task's motions
/// file: `--motions`, or the one of `data/motions/` that names the task).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EngineResults {
    /// The motions file, relative to the workspace root when inside it
    /// (as given otherwise).
    pub motions_file: String,
    /// Its strategies.
    pub strategies: Vec<String>,
    /// Motions of the engine training, validation and held-out test sets.
    pub episodes: [usize; 3],
    /// What the held-out test motions hold.
    pub test: contact_physics::MotionStats,
    /// Simulated (recorded) steps per second of one core, measured on the
    /// test motions.
    pub sim_rate_steps_per_s: f64,
    /// Wall-clock time of the whole engine part, s.
    pub elapsed_s: f64,
    /// The analytical method on the labelled test steps.
    pub analytic: EngineAnalytic,
    /// The estimators trained on snapshots, on the test steps.
    pub transfer: Vec<crate::transfer::TransferRow>,
    /// The modern net trained on other data, on the same test steps.
    pub training: Vec<TrainingVariant>,
    /// The first test motion, every 5 ms, for its figure.
    pub example: EpisodeTrace,
}

/// One motion, sampled for drawing (every few milliseconds).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeTrace {
    /// The strategy.
    pub strategy: String,
    /// Time, s.
    pub t: Vec<f64>,
    /// True state number (`None`: free or unmapped).
    pub state: Vec<Option<u32>>,
    /// The actual reference point, mm.
    pub x: Vec<f64>,
    /// The actual reference point, mm.
    pub y: Vec<f64>,
    /// Sensed force, N.
    pub fx: Vec<f64>,
    /// Sensed force, N.
    pub fy: Vec<f64>,
    /// Sensed torque, N mm.
    pub tau: Vec<f64>,
}

/// The analytical method on engine steps: built from the task as it is
/// (the quasi-static model), from the task with the unbalanced-wrench
/// bound derived from the robot and the part added to the sensor error
/// (`bounded_*`, `contact_physics::engine_task`), and with the
/// labels' quasi-static threshold as that bound (`threshold_*`, what it was
/// given before the bound was derived).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EngineAnalytic {
    /// Labelled steps (a derived state: marks contact, dynamic, outside).
    pub steps: u64,
    /// Of them quasi-static (mark contact).
    pub quasi_static_steps: u64,
    /// The unbalanced-force bound per component, N (derived from the robot
    /// and the part, `contact_physics::unbalanced_bound`).
    pub unbalanced_force: f64,
    /// The unbalanced-torque bound, N mm.
    pub unbalanced_torque: f64,
    /// The labels' threshold of a quasi-static step (`labels.dynamic_force`,
    /// N, and `dynamic_torque`, N mm).
    #[serde(default)]
    pub dynamic_threshold: [f64; 2],
    /// The contact-compliance bound (`uncertainty.penetration` of the
    /// bounded task), mm.
    #[serde(default)]
    pub penetration: f64,
    /// The task as it is: labelled steps whose true state it excluded.
    pub violations: u64,
    /// Of them quasi-static.
    pub quasi_static_violations: u64,
    /// The task as it is: share of quasi-static steps with exactly the true
    /// state as candidate.
    pub unambiguous: f64,
    /// With the bounds: quasi-static steps whose true state it excluded.
    pub bounded_violations: u64,
    /// With the bounds: labelled steps (dynamic ones included) whose true
    /// state it excluded.
    pub bounded_violations_all: u64,
    /// With the bounds: share of quasi-static steps with exactly the true
    /// state.
    pub bounded_unambiguous: f64,
    /// With the bounds: mean candidate-set size on quasi-static steps.
    pub bounded_mean_set_size: f64,
    /// Share of single answers on the snapshot test set: the task as it is,
    /// and with the bounds (the snapshots drawn from each model).
    pub snapshot_unambiguous: [f64; 2],
    /// With the threshold as the bound: quasi-static steps whose true state
    /// it excluded.
    #[serde(default)]
    pub threshold_violations: u64,
    /// With the threshold as the bound: labelled steps inside the region
    /// (dynamic ones included) whose true state it excluded.
    #[serde(default)]
    pub threshold_violations_all: u64,
    /// With the threshold as the bound: share of quasi-static steps with
    /// exactly the true state.
    #[serde(default)]
    pub threshold_unambiguous: f64,
    /// With the threshold as the bound: share of single answers on
    /// snapshots drawn from that model.
    #[serde(default)]
    pub threshold_snapshot_unambiguous: f64,
}

/// The modern net trained on one kind of data, measured on snapshots and on
/// the held-out engine steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingVariant {
    /// What it was trained on.
    pub data: String,
    /// Training samples.
    pub train_samples: usize,
    /// Misclassification on the snapshot test set.
    pub snapshot_misclassification: f64,
    /// Misclassification on the held-out engine steps.
    pub engine_misclassification: f64,
}

impl EpisodeTrace {
    /// The motion `episode` of `motions` on `task`, every `every`-th
    /// recorded step.
    pub fn of(task: &Task, motions: &Motions, episode: &Episode, every: usize) -> EpisodeTrace {
        let mut tr = EpisodeTrace {
            strategy: motions.strategies[episode.strategy].name.clone(),
            ..Default::default()
        };
        for st in episode.steps.iter().step_by(every) {
            tr.t.push(st.t);
            tr.state.push(st.state.map(|i| task.states().get(i).number));
            tr.x.push(st.pose.translation.vector.x);
            tr.y.push(st.pose.translation.vector.y);
            tr.fx.push(st.sensed.fx);
            tr.fy.push(st.sensed.fy);
            tr.tau.push(st.sensed.tau);
        }
        tr
    }
}

impl TrainingVariant {
    /// The net trained on `data` (`train_samples` samples), with its
    /// transfer `row`'s snapshot and engine misclassification.
    pub fn of(data: &str, train_samples: usize, row: &TransferRow) -> TrainingVariant {
        TrainingVariant {
            data: data.into(),
            train_samples,
            snapshot_misclassification: row.snapshot_misclassification,
            engine_misclassification: row.engine_misclassification,
        }
    }
}
