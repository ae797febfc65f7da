//! The validated uncertainty bounds and sampling region of a spatial task
//! (mm, rad, N, N mm; every bound finite and within its range).

use nalgebra::{Point3, UnitQuaternion, Vector3};

/// Bounds of every uncertainty source; each deviation is uniform within
/// its bound (`docs/model.md`, "Spatial tasks").
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    /// Each part vertex lies in a ball of this radius around its nominal place, mm.
    pub vertex_radius: f64,
    /// Each environment face moves along its normal by up to this, mm.
    pub face_offset: f64,
    /// Each environment face tilts about its centre by up to this, rad.
    pub face_tilt: f64,
    /// Robot positioning error per gripper axis, mm.
    pub position: Vector3<f64>,
    /// Robot orientation error about each gripper axis, rad.
    pub orientation: Vector3<f64>,
    /// Slip of the part in the gripper per gripper axis, mm.
    pub slip: Vector3<f64>,
    /// Rotational slip about each gripper axis, rad.
    pub slip_turn: Vector3<f64>,
    /// Coulomb friction coefficient range `(min, max)`, `0 <= min <= max < 2`.
    pub friction: (f64, f64),
    /// Range of the total reaction force's magnitude, N, `0 < min <= max`.
    pub force_magnitude: (f64, f64),
    /// Force sensor error per gripper axis, N.
    pub sensor_force: Vector3<f64>,
    /// Torque sensor error per gripper axis, N mm.
    pub sensor_torque: Vector3<f64>,
}

/// Where gross motion leaves the part: a box of the grasp point's world
/// position and a largest tilt from the nominal orientation (the part
/// frame's axes parallel to the world's).
#[derive(Clone, Debug, PartialEq)]
pub struct SamplingRegion {
    /// The box's lowest corner, mm, world frame.
    pub lo: Point3<f64>,
    /// The box's highest corner, mm, world frame.
    pub hi: Point3<f64>,
    /// The largest rotation angle from the nominal orientation, rad.
    pub tilt: f64,
}

impl SamplingRegion {
    /// Whether the grasp point at `position` (world, mm) with the part
    /// turned by `rotation` is inside the region.
    pub fn contains(&self, position: &Point3<f64>, rotation: &UnitQuaternion<f64>) -> bool {
        (0..3).all(|k| self.lo[k] <= position[k] && position[k] <= self.hi[k])
            && rotation.angle() <= self.tilt
    }

    /// The middle of the box, mm, world frame.
    pub fn centre(&self) -> Point3<f64> {
        nalgebra::center(&self.lo, &self.hi)
    }
}
