//! What the sensors report ([`SensedSample`]) and a labelled sample.

use crate::estimate::EstimateError;
use crate::states::StateIndex;
use serde::{Deserialize, Serialize};

/// One sensed sample: configuration `(x, y)` mm, `phi` rad, and wrench
/// `(fx, fy)` N, `tau` N mm (see the crate docs for frames and signs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensedSample {
    /// Reference point x, mm.
    pub x: f64,
    /// Reference point y, mm.
    pub y: f64,
    /// Orientation, rad.
    pub phi: f64,
    /// Force x in the gripper frame, N.
    pub fx: f64,
    /// Force y in the gripper frame, N.
    pub fy: f64,
    /// Torque about the gripper origin, N mm.
    pub tau: f64,
}

/// Names of the six sensed fields, in order.
pub const FIELDS: [&str; 6] = ["x", "y", "phi", "fx", "fy", "tau"];

impl SensedSample {
    /// The six values in the order of [`FIELDS`].
    pub fn to_array(&self) -> [f64; 6] {
        [self.x, self.y, self.phi, self.fx, self.fy, self.tau]
    }

    /// From six values in the order of [`FIELDS`].
    pub fn from_array(a: [f64; 6]) -> Self {
        SensedSample {
            x: a[0],
            y: a[1],
            phi: a[2],
            fx: a[3],
            fy: a[4],
            tau: a[5],
        }
    }

    /// Reject a sample with a non-finite value, naming the field.
    pub fn check_finite(&self) -> Result<(), EstimateError> {
        for (name, v) in FIELDS.iter().zip(self.to_array()) {
            if !v.is_finite() {
                return Err(EstimateError::NotFinite {
                    field: name,
                    value: v,
                });
            }
        }
        Ok(())
    }
}

/// A sensed sample with its true state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LabelledSample {
    /// True state.
    pub state: StateIndex,
    /// What the sensors reported.
    pub sensed: SensedSample,
}

/// What the robot asked for at a step of a motion: the commanded twist
/// and the commanded reaction wrench (the force the environment is to push
/// the part with), world frame, torque about the gripper origin (mm/s,
/// rad/s, N, N mm). Trackers may condition their transitions on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Commanded velocity, mm/s.
    pub vx: f64,
    /// Commanded velocity, mm/s.
    pub vy: f64,
    /// Commanded turn rate, rad/s.
    pub w: f64,
    /// Commanded reaction force, N.
    pub fx: f64,
    /// Commanded reaction force, N.
    pub fy: f64,
    /// Commanded reaction torque about the gripper origin, N mm.
    pub tau: f64,
}
