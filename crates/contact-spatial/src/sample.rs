//! What the sensors report of a spatial task: the sensed configuration
//! and wrench as a 12-column record ([`SpatialSample`]), in the columns of
//! [`crate::pose::SAMPLE_COLUMNS`].

use crate::pose::SAMPLE_COLUMNS;
use contact_core::{Labelled, Record, Sensed};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

/// One sensed sample of a spatial task: the grasp point's position (mm,
/// world frame) and the part's orientation as a rotation vector (rad);
/// the force (N) and the torque about the grasp point (N mm), gripper
/// frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpatialSample {
    /// `x, y, z, rx, ry, rz, fx, fy, fz, tx, ty, tz`.
    pub values: [f64; 12],
}

impl SpatialSample {
    /// The sample of the part sensed at `pose` (part frame to world) with
    /// grasp `grasp` (part frame) and the sensed wrench `wrench`
    /// (`fx, fy, fz, tx, ty, tz`).
    pub fn new(pose: &Isometry3<f64>, grasp: &Point3<f64>, wrench: [f64; 6]) -> SpatialSample {
        let p = pose * grasp;
        let r = pose.rotation.scaled_axis();
        let mut values = [0.0; 12];
        values[..3].copy_from_slice(&[p.x, p.y, p.z]);
        values[3..6].copy_from_slice(&[r.x, r.y, r.z]);
        values[6..].copy_from_slice(&wrench);
        SpatialSample { values }
    }

    /// The sensed pose of the part frame, for the grasp `grasp` (part
    /// frame).
    pub fn pose(&self, grasp: &Point3<f64>) -> Isometry3<f64> {
        let v = &self.values;
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(v[3], v[4], v[5]));
        let t = Vector3::new(v[0], v[1], v[2]) - r * grasp.coords;
        Isometry3::from_parts(t.into(), r)
    }

    /// The sensed force, N, gripper frame.
    pub fn force(&self) -> Vector3<f64> {
        Vector3::new(self.values[6], self.values[7], self.values[8])
    }

    /// The sensed torque about the grasp point, N mm, gripper frame.
    pub fn torque(&self) -> Vector3<f64> {
        Vector3::new(self.values[9], self.values[10], self.values[11])
    }
}

impl Record for SpatialSample {
    const COLUMNS: &'static [&'static str] = &SAMPLE_COLUMNS;
    const UNITS: &'static [&'static str] = &[
        "mm", "mm", "mm", "rad", "rad", "rad", "N", "N", "N", "N mm", "N mm", "N mm",
    ];

    #[inline]
    fn value(&self, i: usize) -> f64 {
        self.values[i]
    }

    fn from_values(values: &[f64]) -> Self {
        let values: [f64; 12] = values.try_into().expect("twelve sensed values");
        SpatialSample { values }
    }
}

impl Sensed for SpatialSample {
    /// `x, y, z, rx, ry, rz`; then the wrench.
    const CONFIGURATION: usize = 6;
    /// The flange's twist and the force control's wrench.
    type Command = crate::SpatialCommand;

    /// The rotation vector brought to an angle of at most pi (a sample
    /// within is returned bit for bit).
    fn canonical(mut self) -> Self {
        let r = Vector3::new(self.values[3], self.values[4], self.values[5]);
        if r.norm() > std::f64::consts::PI {
            let c = UnitQuaternion::from_scaled_axis(r).scaled_axis();
            self.values[3..6].copy_from_slice(&[c.x, c.y, c.z]);
        }
        self
    }
}

/// A spatial sample with its true formation.
pub type LabelledSpatialSample = Labelled<SpatialSample>;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_pose_round_trips_through_the_sample() {
        let g = Point3::new(25.0, 25.0, 50.0);
        let p = Isometry3::new(
            Vector3::new(1.0, -2.0, 3.0),
            Vector3::new(0.05, -0.02, 0.03),
        );
        let s = SpatialSample::new(&p, &g, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_relative_eq!(s.pose(&g), p, epsilon = 1e-12);
        assert_eq!(s.torque(), Vector3::new(4.0, 5.0, 6.0));
        assert_eq!(SpatialSample::from_values(&s.values()), s);
    }

    #[test]
    fn a_turn_beyond_a_half_turn_is_brought_back_and_others_are_left_alone() {
        let mut s = SpatialSample::default();
        s.values[3] = 1.5 * std::f64::consts::PI;
        let c = s.canonical();
        assert_relative_eq!(c.values[3], -0.5 * std::f64::consts::PI, epsilon = 1e-12);
        s.values[3] = 0.5;
        assert_eq!(s.canonical(), s);
    }
}
