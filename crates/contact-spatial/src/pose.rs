//! The pose convention, once: the part's pose is the world pose of the
//! part frame, `x_W = R x_B + t`; the configuration a sample carries is
//! the grasp point's position in the world (mm) and the part's
//! orientation as a rotation vector relative to the world (rad).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The columns of a spatial sample, in order: the configuration (grasp
/// point `x, y, z` in mm, world frame; rotation vector `rx, ry, rz` in
/// rad), then the wrench in the gripper frame (force `fx, fy, fz` in N,
/// torque about the grasp point `tx, ty, tz` in N mm).
pub const SAMPLE_COLUMNS: [&str; 12] = [
    "x", "y", "z", "rx", "ry", "rz", "fx", "fy", "fz", "tx", "ty", "tz",
];

/// A configuration of the part: where its grasp point is and how it is
/// turned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Configuration {
    /// The grasp point's position, mm, world frame.
    pub position: Point3<f64>,
    /// The part frame's orientation relative to the world: a rotation
    /// vector (axis times angle), rad.
    pub rotation: Vector3<f64>,
}

impl Configuration {
    /// The configuration of the part at `pose` (the world pose of the part
    /// frame), whose grasp point is `grasp` (part frame).
    pub fn of_pose(pose: &Isometry3<f64>, grasp: &Point3<f64>) -> Configuration {
        Configuration {
            position: pose * grasp,
            rotation: pose.rotation.scaled_axis(),
        }
    }

    /// The world pose of the part frame, for the grasp point `grasp` (part frame).
    pub fn pose(&self, grasp: &Point3<f64>) -> Isometry3<f64> {
        let r = UnitQuaternion::from_scaled_axis(self.rotation);
        Isometry3::from_parts(Translation3::from(self.position - r * grasp), r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_configuration_and_its_pose_round_trip() {
        let grasp = Point3::new(25.0, 25.0, 50.0);
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.02, -0.05, 0.07));
        let pose = Isometry3::from_parts(Translation3::new(1.0, 2.0, 3.0), r);
        let c = Configuration::of_pose(&pose, &grasp);
        assert_relative_eq!(c.position, pose * grasp, epsilon = 1e-12);
        assert_relative_eq!(c.rotation, Vector3::new(0.02, -0.05, 0.07), epsilon = 1e-12);
        let back = c.pose(&grasp);
        assert_relative_eq!(
            back.translation.vector,
            pose.translation.vector,
            epsilon = 1e-9
        );
        assert_relative_eq!(back.rotation.angle_to(&pose.rotation), 0.0, epsilon = 1e-12);
    }
}
