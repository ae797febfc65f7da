//! One draw of every uncertainty source of a spatial task, and how the
//! robot's view of the part relates to the truth (the planar model's
//! kinematics, in 3-D).
//!
//! With `T_GB` the nominal grasp (part coordinates to gripper coordinates,
//! `x_G = x_B - g`), `S` the slip and `E` the positioning error (both
//! isometries in the gripper frame, a rotation vector and a translation):
//!
//! * the actual part pose `T_WB = T_WG S T_GB`, so the actual gripper pose
//!   is `T_WG = T_WB T_GB^-1 S^-1` ([`gripper_pose`]);
//! * the robot's sensed gripper pose is `T_WG E`;
//! * the sensed part pose is the sensed gripper pose with the nominal
//!   grasp: `T_WB_sensed = T_WG E T_GB` ([`sensed_pose`]).
//!
//! The wrench is sensed in the actual gripper frame, about its origin.

use crate::uncertainty::Uncertainty;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, RngExt};

/// Every deviation of one sample (or one engine motion), each within its
/// bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Deviations {
    /// Each part vertex's displacement, mm, part frame (in its ball).
    pub vertex: Vec<Vector3<f64>>,
    /// Each environment face's shift along its normal, mm (faces in the
    /// order of [`crate::Environment::face_ids`]).
    pub face_offset: Vec<f64>,
    /// Each environment face's tilt about its centre: a rotation vector
    /// in the face's plane, rad.
    pub face_tilt: Vec<Vector3<f64>>,
    /// The robot's positioning error: translation, mm, gripper frame.
    pub position: Vector3<f64>,
    /// And its orientation error: a rotation vector, rad, gripper frame.
    pub orientation: Vector3<f64>,
    /// Slip of the part in the gripper: translation, mm, gripper frame.
    pub slip: Vector3<f64>,
    /// And rotation vector, rad.
    pub slip_turn: Vector3<f64>,
    /// The Coulomb coefficient.
    pub friction: f64,
    /// The sensor's error on `fx, fy, fz` (N) and `tx, ty, tz` (N mm).
    pub sensor: [f64; 6],
}

fn sym<R: Rng + ?Sized>(rng: &mut R, b: f64) -> f64 {
    if b > 0.0 {
        rng.random_range(-b..=b)
    } else {
        0.0
    }
}

fn sym3<R: Rng + ?Sized>(rng: &mut R, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(sym(rng, b.x), sym(rng, b.y), sym(rng, b.z))
}

/// A unit vector uniform on the sphere.
fn direction<R: Rng + ?Sized>(rng: &mut R) -> Vector3<f64> {
    let z: f64 = rng.random_range(-1.0..=1.0);
    let a = std::f64::consts::TAU * rng.random::<f64>();
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(r * a.cos(), r * a.sin(), z)
}

impl Deviations {
    /// No deviation at all, with the friction coefficient `friction`, for
    /// a part of `n_vertices` among `n_faces` environment faces.
    pub fn zero(n_vertices: usize, n_faces: usize, friction: f64) -> Deviations {
        Deviations {
            vertex: vec![Vector3::zeros(); n_vertices],
            face_offset: vec![0.0; n_faces],
            face_tilt: vec![Vector3::zeros(); n_faces],
            position: Vector3::zeros(),
            orientation: Vector3::zeros(),
            slip: Vector3::zeros(),
            slip_turn: Vector3::zeros(),
            friction,
            sensor: [0.0; 6],
        }
    }

    /// Draw every deviation uniformly within `u`'s bounds, for a part of
    /// `n_vertices` among the faces whose unit normals are `normals`. The
    /// order of the draws: each vertex's ball, each face's offset and
    /// tilt, the robot's error, the slip, friction, the sensor.
    pub fn draw<R: Rng + ?Sized>(
        u: &Uncertainty,
        n_vertices: usize,
        normals: &[Vector3<f64>],
        rng: &mut R,
    ) -> Deviations {
        let vertex = (0..n_vertices)
            .map(|_| direction(rng) * u.vertex_radius * rng.random::<f64>().cbrt())
            .collect();
        let mut face_offset = Vec::with_capacity(normals.len());
        let mut face_tilt = Vec::with_capacity(normals.len());
        for n in normals {
            face_offset.push(sym(rng, u.face_offset));
            // an axis uniform in the face's plane, an angle uniform in the bound
            let a = n.cross(&direction(rng));
            let axis = if a.norm() > 1e-9 {
                a.normalize()
            } else {
                n.cross(&Vector3::x()).normalize()
            };
            face_tilt.push(axis * sym(rng, u.face_tilt));
        }
        let position = sym3(rng, &u.position);
        let orientation = sym3(rng, &u.orientation);
        let slip = sym3(rng, &u.slip);
        let slip_turn = sym3(rng, &u.slip_turn);
        let friction = if u.friction.1 > u.friction.0 {
            rng.random_range(u.friction.0..=u.friction.1)
        } else {
            u.friction.0
        };
        let f = sym3(rng, &u.sensor_force);
        let t = sym3(rng, &u.sensor_torque);
        Deviations {
            vertex,
            face_offset,
            face_tilt,
            position,
            orientation,
            slip,
            slip_turn,
            friction,
            sensor: [f.x, f.y, f.z, t.x, t.y, t.z],
        }
    }
}

impl Deviations {
    /// A draw of the geometric deviations at the extremes of their bounds,
    /// for the search for formations that only some deviations allow (the
    /// planar model's extreme draws, in 3-D): each vertex on its ball's
    /// surface (a direction uniform on the sphere, the full radius), each
    /// face shifted by its full offset bound with a random sign and tilted
    /// by its full tilt bound about an axis uniform in its plane. The
    /// robot's and sensor's errors and the slip, which are not part of the
    /// scene, are zero; friction is its least. The order of the draws:
    /// each vertex's direction, then each face's sign and axis.
    pub fn draw_extreme<R: Rng + ?Sized>(
        u: &Uncertainty,
        n_vertices: usize,
        normals: &[Vector3<f64>],
        rng: &mut R,
    ) -> Deviations {
        let mut d = Deviations::zero(n_vertices, normals.len(), u.friction.0);
        for v in &mut d.vertex {
            *v = direction(rng) * u.vertex_radius;
        }
        for (k, n) in normals.iter().enumerate() {
            d.face_offset[k] = if rng.random::<bool>() {
                u.face_offset
            } else {
                -u.face_offset
            };
            let a = n.cross(&direction(rng));
            let axis = if a.norm() > 1e-9 {
                a.normalize()
            } else {
                n.cross(&Vector3::x()).normalize()
            };
            d.face_tilt[k] = axis * u.face_tilt;
        }
        d
    }
}

fn isometry(t: &Vector3<f64>, r: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(*t), UnitQuaternion::from_scaled_axis(*r))
}

/// The nominal grasp `T_GB`: part coordinates to gripper coordinates.
pub fn grasp_transform(grasp: &Point3<f64>) -> Isometry3<f64> {
    Isometry3::translation(-grasp.x, -grasp.y, -grasp.z)
}

/// The actual gripper pose of the part at `part_pose`: `T_WB T_GB^-1 S^-1`.
pub fn gripper_pose(
    part_pose: &Isometry3<f64>,
    grasp: &Point3<f64>,
    dev: &Deviations,
) -> Isometry3<f64> {
    part_pose * grasp_transform(grasp).inverse() * isometry(&dev.slip, &dev.slip_turn).inverse()
}

/// The part pose the robot senses from the actual gripper pose:
/// `T_WG E T_GB`.
pub fn sensed_pose(
    gripper: &Isometry3<f64>,
    grasp: &Point3<f64>,
    dev: &Deviations,
) -> Isometry3<f64> {
    gripper * isometry(&dev.position, &dev.orientation) * grasp_transform(grasp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn without_deviations_the_sensed_pose_is_the_actual_one() {
        let d = Deviations::zero(8, 3, 0.2);
        let g = Point3::new(25.0, 25.0, 50.0);
        let p = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.02, -0.03, 0.01));
        let s = sensed_pose(&gripper_pose(&p, &g, &d), &g, &d);
        assert_relative_eq!(s, p, epsilon = 1e-12);
    }

    #[test]
    fn the_sensed_grasp_point_is_off_by_at_most_the_errors_and_their_turns() {
        // the grasp point's sensed place moves by the slip and the
        // positioning error, each turned by the other's rotation
        let mut d = Deviations::zero(8, 3, 0.2);
        d.slip = Vector3::new(0.2, -0.1, 0.15);
        d.position = Vector3::new(-0.1, 0.1, 0.05);
        d.slip_turn = Vector3::new(0.003, 0.0, -0.002);
        d.orientation = Vector3::new(0.0, 0.0017, 0.0);
        let g = Point3::new(25.0, 25.0, 50.0);
        let p = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.02, -0.03, 0.01));
        let s = sensed_pose(&gripper_pose(&p, &g, &d), &g, &d);
        let off = (s * g - p * g).norm();
        assert!(off <= d.slip.norm() + d.position.norm() + 1e-12, "{off}");
        assert!(off > 0.0);
        let turn = (s.rotation.inverse() * p.rotation).angle();
        assert!(turn <= d.slip_turn.norm() + d.orientation.norm() + 1e-12);
    }

    #[test]
    fn draws_stay_within_their_bounds() {
        use rand::SeedableRng;
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/tasks/cube-corner.toml"
        );
        let task = crate::SpatialTask::from_toml_str(&std::fs::read_to_string(path).unwrap(), path)
            .unwrap();
        let u = task.uncertainty();
        let normals = task.environment().face_normals();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for _ in 0..200 {
            let d = Deviations::draw(u, 8, &normals, &mut rng);
            assert!(d.vertex.iter().all(|v| v.norm() <= u.vertex_radius));
            for (t, n) in d.face_tilt.iter().zip(&normals) {
                assert!(t.norm() <= u.face_tilt + 1e-15 && t.dot(n).abs() < 1e-12);
            }
            assert!(d.face_offset.iter().all(|o| o.abs() <= u.face_offset));
            assert!((0..3).all(|k| d.slip[k].abs() <= u.slip[k] && d.sensor[k].abs() <= u.sensor_force[k]));
            assert!(d.friction >= u.friction.0 && d.friction <= u.friction.1);
        }
    }
}
