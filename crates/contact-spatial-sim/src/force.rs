//! The contact forces of a placed sample and the wrench they make.

use crate::sample::ContactTruth;
use nalgebra::{Isometry3, Unit, Vector3};
use rand::{Rng, RngExt};

/// A unit direction uniform over the solid angle of the circular cone of
/// half-angle `half` (rad) about `axis`: the cosine of its angle from the
/// axis uniform in `[cos half, 1]` (the area of a spherical cap grows
/// linearly in `1 - cos`), its azimuth uniform in `[0, 2 pi)`.
pub fn in_cone<R: Rng + ?Sized>(
    axis: &Unit<Vector3<f64>>,
    half: f64,
    rng: &mut R,
) -> Unit<Vector3<f64>> {
    let cos = 1.0 - rng.random::<f64>() * (1.0 - half.cos());
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let azimuth = std::f64::consts::TAU * rng.random::<f64>();
    // an orthonormal pair across the axis
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = axis.cross(&helper).normalize();
    let e2 = axis.cross(&e1);
    Unit::new_normalize(axis.into_inner() * cos + (e1 * azimuth.cos() + e2 * azimuth.sin()) * sin)
}

/// Weigh the unit contact forces of `contacts` with independent weights
/// uniform in `[0, 1)` (one contact: weight 1) and scale the total to a
/// magnitude uniform in `magnitude` (N), as the planar simulator does. A
/// vanishing total (measure zero) is redrawn; `false` when 100 draws all
/// vanish (forces that cancel).
pub fn weigh<R: Rng + ?Sized>(
    contacts: &mut [ContactTruth],
    magnitude: (f64, f64),
    rng: &mut R,
) -> bool {
    let mut w = vec![1.0; contacts.len()];
    for _ in 0..100 {
        if contacts.len() > 1 {
            for x in w.iter_mut() {
                *x = rng.random::<f64>();
            }
        }
        let total: Vector3<f64> = contacts.iter().zip(&w).map(|(c, w)| c.force * *w).sum();
        if total.norm() > 1e-9 {
            let m = magnitude.0 + (magnitude.1 - magnitude.0) * rng.random::<f64>();
            let scale = m / total.norm();
            for (c, w) in contacts.iter_mut().zip(&w) {
                c.force *= w * scale;
            }
            return true;
        }
    }
    false
}

/// The wrench of `contacts` (world-frame points and forces) on the part:
/// the total force (N) and the torque about the origin of `gripper` (N
/// mm), both in the gripper's frame, `fx, fy, fz, tx, ty, tz`.
pub fn wrench_in_gripper(gripper: &Isometry3<f64>, contacts: &[ContactTruth]) -> [f64; 6] {
    let o = gripper.translation.vector;
    let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
    for c in contacts {
        f += c.force;
        t += (c.point.coords - o).cross(&c.force);
    }
    let (f, t) = (
        gripper.rotation.inverse() * f,
        gripper.rotation.inverse() * t,
    );
    [f.x, f.y, f.z, t.x, t.y, t.z]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn cone_draws_stay_in_the_cone_and_fill_its_solid_angle_evenly() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.2, 0.9));
        let half = 0.25_f64.atan();
        let n = 20_000;
        // the inner cone of half the solid angle: 1 - cos(a) = (1 - cos(half)) / 2
        let inner = (1.0 - (1.0 - half.cos()) / 2.0).acos();
        let mut within = 0;
        for _ in 0..n {
            let d = in_cone(&axis, half, &mut rng);
            let angle = d.dot(&axis).clamp(-1.0, 1.0).acos();
            assert!(angle <= half + 1e-12, "{angle} > {half}");
            within += usize::from(angle <= inner);
        }
        // half of them within the inner cone, to 5 standard errors (0.0035)
        let p = within as f64 / n as f64;
        assert!((p - 0.5).abs() < 0.018, "{p}");
    }

    #[test]
    fn a_force_through_the_gripper_origin_has_no_torque() {
        let g = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.0, 0.0, 0.5));
        let c = ContactTruth {
            contact: 0,
            point: nalgebra::Point3::new(1.0, 2.0, -7.0),
            normal: Vector3::z_axis(),
            force: Vector3::new(0.0, 0.0, 10.0),
        };
        let w = wrench_in_gripper(&g, std::slice::from_ref(&c));
        assert!(w[3..].iter().all(|t| t.abs() < 1e-12), "{w:?}");
        assert!((w[2] - 10.0).abs() < 1e-12);
        // moved 2 mm along the gripper's x, its torque is 2 mm x 10 N about -y
        let mut off = c.clone();
        off.point = g * nalgebra::Point3::new(2.0, 0.0, -10.0);
        let w = wrench_in_gripper(&g, &[off]);
        assert!((w[4] + 20.0).abs() < 1e-12, "{w:?}");
    }
}
