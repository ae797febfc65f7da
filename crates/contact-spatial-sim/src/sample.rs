//! A simulated spatial sample and the truth kept beside it.

use contact_core::{Labelled, StateIndex};
use contact_spatial::SpatialSample;
use contact_spatial::deviation::Deviations;
use nalgebra::{Isometry3, Point3, Unit, Vector3};

/// One contact of a sample as it really was (world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactTruth {
    /// Which basic contact (an index of the task's contact table).
    pub contact: usize,
    /// Where it touches, mm.
    pub point: Point3<f64>,
    /// The unit normal along which the environment pushes the part there.
    pub normal: Unit<Vector3<f64>>,
    /// The force on the part at that point, N: inside the Coulomb cone
    /// about `normal`.
    pub force: Vector3<f64>,
}

/// Everything about a sample that the sensors do not see.
#[derive(Clone, Debug, PartialEq)]
pub struct Truth {
    /// The actual part pose (part frame to world).
    pub pose: Isometry3<f64>,
    /// The actual gripper pose (gripper frame to world).
    pub gripper: Isometry3<f64>,
    /// The contacts that touch, ascending: the formation's own, or for a
    /// formation that over-constrains the part, one of its realizations
    /// (a subset that fixes as much; [`contact_spatial::realize`]).
    pub realization: Vec<usize>,
    /// Each touching contact's point and force.
    pub contacts: Vec<ContactTruth>,
    /// The wrench without sensor error: force (N) and torque about the
    /// actual gripper origin (N mm), actual gripper frame.
    pub wrench: [f64; 6],
    /// Every deviation of the sample.
    pub deviations: Deviations,
    /// Draws (of the deviations and the start) this sample took, the
    /// accepted one included: at least 1.
    pub draws: u32,
}

/// A labelled spatial sample with its truth.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// The true formation (its index in [`contact_spatial::Formations`]'s
    /// list).
    pub formation: StateIndex,
    /// What the sensors report.
    pub sensed: SpatialSample,
    /// The truth behind it.
    pub truth: Truth,
}

impl Sample {
    /// The sample without its truth.
    pub fn labelled(&self) -> Labelled<SpatialSample> {
        Labelled {
            state: self.formation,
            sensed: self.sensed,
        }
    }
}
