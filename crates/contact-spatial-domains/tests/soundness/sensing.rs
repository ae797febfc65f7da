//! Soundness against the sensing errors: the cube in the corner placed
//! exactly on each formation's witness (nominal geometry), pushed by
//! forces in its contacts' friction cones, sensed through the robot's and
//! the sensor's errors at their bounds' extremes: the analytical method
//! keeps the true formation every time, and is not trivial (it excludes
//! some formations).

use contact_core::{Estimator, StateIndex};
use contact_spatial::deviation::{Deviations, gripper_pose, sensed_pose};
use contact_spatial::{Formations, Search, SpatialSample, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, RngExt, SeedableRng};

fn task() -> SpatialTask {
    let path = format!(
        "{}/../../data/tasks/cube-corner.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

/// A unit vector in the cone of half-angle `half` about the unit `n`.
fn in_cone<R: Rng>(n: &Vector3<f64>, half: f64, rng: &mut R) -> Vector3<f64> {
    let a = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = n.cross(&a).normalize();
    let t2 = n.cross(&t1);
    let beta = half * rng.random::<f64>();
    let az = std::f64::consts::TAU * rng.random::<f64>();
    n * beta.cos() + (t1 * az.cos() + t2 * az.sin()) * beta.sin()
}

#[test]
fn the_true_formation_is_kept_under_the_sensing_errors() {
    let t = task();
    let f = Formations::derive(&t, Search::default());
    let est = SpatialAnalytic::new(&t, &f);
    let u = t.uncertainty();
    let g = t.grasp();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let n_faces = t.environment().face_ids().count();
    let mut sizes = Vec::new();
    for (k, x) in f.list.iter().enumerate() {
        for _ in 0..2 {
            // the errors at the extremes of their bounds, random signs
            let mut d = Deviations::zero(8, n_faces, u.friction.1);
            let mut pick = |b: f64| if rng.random::<bool>() { b } else { -b };
            for i in 0..3 {
                d.position[i] = pick(u.position[i]);
                d.orientation[i] = pick(u.orientation[i]);
                d.slip[i] = pick(u.slip[i]);
                d.slip_turn[i] = pick(u.slip_turn[i]);
                d.sensor[i] = pick(u.sensor_force[i]);
                d.sensor[3 + i] = pick(u.sensor_torque[i]);
            }
            let pose: Isometry3<f64> = *x.witness();
            let gripper = gripper_pose(&pose, &g, &d);
            // forces on the edges of the cones, random weights, 5 to 30 N
            let mut force = Vector3::zeros();
            let mut torque = Vector3::zeros();
            let o = Point3::from(gripper.translation.vector);
            let mut parts = Vec::new();
            for &c in &x.contacts {
                let contact_spatial::SpatialContact::VertexFace { vertex, face } =
                    t.contacts().contacts()[c]
                else {
                    unreachable!()
                };
                let p = pose * t.part().vertex(vertex);
                let n = t.environment().face(face).plane.normal.into_inner();
                parts.push((
                    p,
                    in_cone(&n, d.friction.atan(), &mut rng) * rng.random::<f64>(),
                ));
            }
            let total: Vector3<f64> = parts.iter().map(|p| p.1).sum();
            let scale = rng.random_range(u.force_magnitude.0..=u.force_magnitude.1) / total.norm();
            for (p, fc) in &parts {
                force += fc * scale;
                torque += (p - o).cross(&(fc * scale));
            }
            let fg = gripper.rotation.inverse() * force;
            let tg = gripper.rotation.inverse() * torque;
            let w = [
                fg.x + d.sensor[0],
                fg.y + d.sensor[1],
                fg.z + d.sensor[2],
                tg.x + d.sensor[3],
                tg.y + d.sensor[4],
                tg.z + d.sensor[5],
            ];
            let s = SpatialSample::new(&sensed_pose(&gripper, &g, &d), &g, w);
            let e = est.estimate(&s).unwrap();
            assert!(
                e.candidates.contains(StateIndex(k)),
                "formation {} excluded ({:?})",
                k + 1,
                x.contacts
                    .iter()
                    .map(|&c| t.contacts().name(c))
                    .collect::<Vec<_>>()
            );
            sizes.push(e.candidates.len());
        }
    }
    let mean = sizes.iter().sum::<usize>() as f64 / sizes.len() as f64;
    let single = sizes.iter().filter(|&&n| n == 1).count() as f64 / sizes.len() as f64;
    println!(
        "cube-corner: {} samples, mean answer {mean:.2} of {} formations, single answers {:.1}%",
        sizes.len(),
        f.list.len(),
        100.0 * single
    );
    // an estimator that answered every formation would fail here, and so
    // would one that ignored the torque (30.29 with the force rows alone)
    assert!(mean < 15.0, "{mean}");
}
