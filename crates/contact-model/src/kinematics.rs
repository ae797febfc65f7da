//! How the robot's view of the block relates to the truth.
//!
//! With `T_GB` the nominal grasp (block coordinates to gripper coordinates,
//! `x_G = x_B - g`), `S` the slip and `E` the positioning error (both
//! isometries in the gripper frame, from [`Deviations`]):
//!
//! * actual block pose `T_WB = T_WG * S * T_GB`, so the actual gripper pose
//!   is `T_WG = T_WB * T_GB^-1 * S^-1`;
//! * the robot's sensed gripper pose is `T_WG * E`;
//! * the sensed configuration is the sensed gripper pose with the nominal
//!   grasp: `T_WB_sensed = T_WG * E * T_GB`.
//!
//! Hence a block vertex `v` (block frame, deviated) is seen from the sensed
//! block frame at `g + R(-e) (R(s) (v - g) + s_t - e_t)`, which does not
//! depend on the configuration: the analytical domains use that.

use crate::cspace::Pose;
use crate::geometry::cross;
use crate::uncertainty::Deviations;
use nalgebra::{Isometry2, Point2, Vector2};

/// The nominal grasp `T_GB`: block coordinates to gripper coordinates.
pub fn grasp_transform(grasp: &Point2<f64>) -> Isometry2<f64> {
    Isometry2::translation(-grasp.x, -grasp.y)
}

/// The slip isometry `S` (gripper frame).
pub fn slip(dev: &Deviations) -> Isometry2<f64> {
    Isometry2::new(dev.slip, dev.slip_turn)
}

/// The positioning error isometry `E` (gripper frame).
pub fn positioning_error(dev: &Deviations) -> Isometry2<f64> {
    Isometry2::new(dev.position, dev.position_turn)
}

/// Actual gripper pose from the actual block pose: `T_WB * T_GB^-1 * S^-1`.
pub fn gripper_pose(block_pose: &Pose, grasp: &Point2<f64>, dev: &Deviations) -> Pose {
    block_pose * grasp_transform(grasp).inverse() * slip(dev).inverse()
}

/// The configuration the robot senses: `T_WG * E * T_GB`.
pub fn sensed_pose(gripper: &Pose, grasp: &Point2<f64>, dev: &Deviations) -> Pose {
    gripper * positioning_error(dev) * grasp_transform(grasp)
}

/// Wrench `(fx, fy, tau)` of world-frame contact forces `(point, force)`
/// acting on the block: the force in the gripper frame, the torque about
/// the gripper origin (N, N mm).
pub fn wrench_in_gripper<'a>(
    gripper: &Pose,
    contacts: impl IntoIterator<Item = (&'a Point2<f64>, &'a Vector2<f64>)>,
) -> [f64; 3] {
    let o = Point2::from(gripper.translation.vector);
    let mut f = Vector2::zeros();
    let mut tau = 0.0;
    for (p, fk) in contacts {
        f += fk;
        tau += cross(&(p - o), fk);
    }
    let fg = gripper.rotation.inverse() * f;
    [fg.x, fg.y, tau]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn without_deviations_the_sensed_pose_is_the_actual_one() {
        let d = Deviations::zero(4, 2, 0.2);
        let g = Point2::new(40.0, 50.0);
        let b = Isometry2::new(Vector2::new(3.0, 1.0), 0.05);
        let s = sensed_pose(&gripper_pose(&b, &g, &d), &g, &d);
        assert_relative_eq!(s.translation.vector, b.translation.vector, epsilon = 1e-12);
        assert_relative_eq!(s.rotation.angle(), b.rotation.angle(), epsilon = 1e-12);
    }

    #[test]
    fn vertex_seen_from_sensed_frame_matches_closed_form() {
        let mut d = Deviations::zero(4, 2, 0.2);
        d.slip = Vector2::new(0.1, -0.15);
        d.slip_turn = 0.003;
        d.position = Vector2::new(-0.05, 0.08);
        d.position_turn = -0.001;
        let g = Point2::new(40.0, 50.0);
        let b = Isometry2::new(Vector2::new(3.0, 1.0), 0.05);
        let s = sensed_pose(&gripper_pose(&b, &g, &d), &g, &d);
        let v = Vector2::new(80.0, 0.0);
        let world = b * Point2::from(v);
        let seen = s.inverse() * world;
        let e = crate::geometry::rotate(
            &(crate::geometry::rotate(&(v - g.coords), d.slip_turn) + d.slip - d.position),
            -d.position_turn,
        ) + g.coords;
        assert_relative_eq!(seen.coords, e, epsilon = 1e-9);
    }

    #[test]
    fn wrench_torque_is_about_gripper_origin() {
        let gr = Isometry2::new(Vector2::new(0.0, 10.0), std::f64::consts::FRAC_PI_2);
        let p = Point2::new(5.0, 0.0);
        let f = Vector2::new(0.0, 2.0);
        let w = wrench_in_gripper(&gr, [(&p, &f)]);
        // force (0, 2) in world is (2, 0) in a frame turned by +90 degrees
        assert_relative_eq!(w[0], 2.0, epsilon = 1e-12);
        assert_relative_eq!(w[1], 0.0, epsilon = 1e-12);
        assert_relative_eq!(w[2], 5.0 * 2.0, epsilon = 1e-12);
    }
}
