//! A simulated sample and its truth.

use contact_model::cspace::Pose;
use contact_model::{ContactId, ContactSet, Deviations, LabelledSample, SensedSample, StateIndex};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// One contact of a sample as it really was.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactTruth {
    /// Which contact (an id of the task's contact table).
    pub contact: ContactId,
    /// Contact point in the world frame, mm.
    pub point: Point2<f64>,
    /// Force on the block at that point, world frame, N.
    pub force: Vector2<f64>,
}

/// Everything about a sample that the sensors do not see.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// Actual block pose in the world.
    pub pose: Pose,
    /// Actual gripper pose in the world.
    pub gripper: Pose,
    /// The contact set that holds (one of the state's realizations).
    pub realization: ContactSet,
    /// Contact points and forces.
    pub contacts: Vec<ContactTruth>,
    /// Noise-free wrench in the actual gripper frame `(fx, fy, tau)`.
    pub wrench: [f64; 3],
    /// Every deviation of the sample.
    pub deviations: Deviations,
}

/// A labelled sample with its truth.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// True state.
    pub state: StateIndex,
    /// Sensed values.
    pub sensed: SensedSample,
    /// The truth behind them.
    pub truth: Truth,
}

impl Sample {
    /// The sample without its truth.
    pub fn labelled(&self) -> LabelledSample {
        LabelledSample {
            state: self.state,
            sensed: self.sensed,
        }
    }
}
