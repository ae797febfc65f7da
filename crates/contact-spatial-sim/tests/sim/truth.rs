//! Every sample's truth re-checked from the task and its own deviations,
//! the errors, and the sample file's round trip, on the cube in the
//! corner.

use crate::common;

use contact_core::StateIndex;
use contact_spatial::deviation::gripper_pose;
use contact_spatial::formations::{TOUCH, touching};
use contact_spatial::scene::Scene;
use contact_spatial::{SpatialContact, SpatialSample};
use contact_spatial_sim::{Sample, Sampler, SimError, acceptance, format, simulate};
use nalgebra::{UnitQuaternion, Vector3};

/// Two samples of every formation, seed 11 (412 on the cube).
fn samples() -> &'static Vec<Sample> {
    static S: std::sync::OnceLock<Vec<Sample>> = std::sync::OnceLock::new();
    S.get_or_init(|| {
        let (task, f) = common::cube();
        simulate(task, f, 2, 11).expect("every formation of the cube is realized")
    })
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn the_set_is_balanced_and_labelled_by_formation_index() {
    let (_, f) = common::cube();
    let s = samples();
    assert_eq!(s.len(), 2 * f.list.len());
    for (i, x) in s.iter().enumerate() {
        assert_eq!(x.formation, StateIndex(i % f.list.len()));
    }
    let (task, _) = common::cube();
    let sampler = Sampler::new(task, f);
    let over = (0..f.list.len())
        .filter(|&k| sampler.realizations(StateIndex(k)) != [f.list[k].contacts.clone()])
        .count();
    let sets: usize = (0..f.list.len())
        .map(|k| sampler.realizations(StateIndex(k)).len())
        .sum();
    println!(
        "cube-corner: {over} of {} formations over-constrain the part; {sets} realizations in all",
        f.list.len()
    );
    let a = acceptance(s, f.list.len());
    let draws: u64 = a.iter().map(|a| a.draws).sum();
    println!(
        "cube-corner: {} samples, {} draws, acceptance {:.3}; lowest {:?}",
        s.len(),
        draws,
        s.len() as f64 / draws as f64,
        a.iter()
            .enumerate()
            .min_by(|x, y| x.1.rate().total_cmp(&y.1.rate()))
            .map(|(k, a)| (k + 1, a.rate()))
    );
}

#[test]
fn exactly_the_realization_touches_at_the_true_pose_in_its_deviated_scene() {
    let (task, f) = common::cube();
    let sampler = Sampler::new(task, f);
    for s in samples() {
        let t = &s.truth;
        let scene = Scene::deviated(task, &t.deviations);
        let formation = &f.list[s.formation.0].contacts;
        assert_eq!(touching(&scene, &t.pose), t.realization, "touching set");
        assert!(t.realization.iter().all(|c| formation.contains(c)));
        assert!(sampler.realizations(s.formation).contains(&t.realization));
        // a formation is realized by itself unless it over-constrains the part
        if t.realization != *formation {
            assert!(formation.len() > 3, "{formation:?}");
        }
        assert!(scene.in_region(&t.pose), "outside the region");
        assert!(!scene.penetrates(&t.pose, TOUCH), "penetrates");
        let ids: Vec<usize> = t.contacts.iter().map(|c| c.contact).collect();
        assert_eq!(ids, t.realization);
        assert!(t.draws >= 1);
    }
}

#[test]
fn every_deviation_is_within_its_bound() {
    let (task, _) = common::cube();
    let u = task.uncertainty();
    let env = task.environment();
    let normals = env.face_normals();
    let within3 = |v: &Vector3<f64>, b: &Vector3<f64>| (0..3).all(|k| v[k].abs() <= b[k]);
    for s in samples() {
        let d = &s.truth.deviations;
        assert_eq!(d.vertex.len(), task.part().vertices().len());
        assert!(d.vertex.iter().all(|v| v.norm() <= u.vertex_radius));
        assert_eq!(d.face_offset.len(), normals.len());
        assert!(d.face_offset.iter().all(|o| o.abs() <= u.face_offset));
        for (t, n) in d.face_tilt.iter().zip(&normals) {
            assert!(t.norm() <= u.face_tilt * (1.0 + 1e-12) && t.dot(n).abs() < 1e-12);
        }
        assert!(within3(&d.position, &u.position) && within3(&d.orientation, &u.orientation));
        assert!(within3(&d.slip, &u.slip) && within3(&d.slip_turn, &u.slip_turn));
        assert!(d.friction >= u.friction.0 && d.friction <= u.friction.1);
        assert!(within3(
            &Vector3::new(d.sensor[0], d.sensor[1], d.sensor[2]),
            &u.sensor_force
        ));
        assert!(within3(
            &Vector3::new(d.sensor[3], d.sensor[4], d.sensor[5]),
            &u.sensor_torque
        ));
    }
}

/// Recomputed from the task alone: the touching vertex, the tilted face's
/// normal, the angle of each force from it.
#[test]
fn each_contact_force_is_inside_its_coulomb_cone_and_the_total_in_range() {
    let (task, _) = common::cube();
    let env = task.environment();
    let faces: Vec<_> = env.face_ids().collect();
    let (lo, hi) = task.uncertainty().force_magnitude;
    for s in samples() {
        let t = &s.truth;
        let d = &t.deviations;
        let half = d.friction.atan();
        let mut total = Vector3::zeros();
        for c in &t.contacts {
            let SpatialContact::VertexFace { vertex, face } = task.contacts().contacts()[c.contact]
            else {
                panic!("the corner has vertex-face contacts only");
            };
            let k = faces.iter().position(|&f| f == face).expect("a face");
            let n = UnitQuaternion::from_scaled_axis(d.face_tilt[k])
                * env.face(face).plane.normal.into_inner();
            let point = t.pose * (task.part().vertex(vertex) + d.vertex[vertex.0]);
            assert!((point - c.point).norm() < 1e-9, "contact point");
            let angle = c.force.normalize().dot(&n).clamp(-1.0, 1.0).acos();
            assert!(angle <= half + 1e-9, "{angle} outside the cone {half}");
            total += c.force;
        }
        let m = total.norm();
        assert!(m >= lo * (1.0 - 1e-12) && m <= hi * (1.0 + 1e-12), "{m} N");
    }
}

#[test]
fn the_sensed_wrench_is_the_contacts_wrench_in_the_gripper_frame_plus_the_sensor_error() {
    let (task, _) = common::cube();
    let g = task.grasp();
    for s in samples() {
        let t = &s.truth;
        let gripper = gripper_pose(&t.pose, &g, &t.deviations);
        assert!((gripper.translation.vector - t.gripper.translation.vector).norm() < 1e-12);
        let o = gripper.translation.vector;
        let (mut f, mut tau) = (Vector3::zeros(), Vector3::zeros());
        for c in &t.contacts {
            f += c.force;
            tau += (c.point.coords - o).cross(&c.force);
        }
        let inv = gripper.rotation.inverse();
        let (f, tau) = (inv * f, inv * tau);
        let want = [f.x, f.y, f.z, tau.x, tau.y, tau.z];
        for (k, w) in want.iter().enumerate() {
            assert!(close(t.wrench[k], *w, 1e-9), "{k}: {t:?}");
            let sensed = s.sensed.values[6 + k];
            assert!(close(sensed, w + t.deviations.sensor[k], 1e-9), "{k}");
        }
    }
}

#[test]
fn the_sensed_grasp_point_is_within_the_positioning_and_slip_bounds_of_the_gripper() {
    let (task, _) = common::cube();
    let u = task.uncertainty();
    let g = task.grasp();
    // the sensed gripper is the actual one moved by the positioning error;
    // the actual grasp point is off the actual gripper by the slip
    let (position, slip) = (u.position.norm(), u.slip.norm());
    let turn = u.orientation.norm() + u.slip_turn.norm();
    let mut largest: f64 = 0.0;
    for s in samples() {
        let t = &s.truth;
        let sensed = s.sensed.pose(&g);
        let sensed_grasp = sensed * g;
        let off = (sensed_grasp.coords - t.gripper.translation.vector).norm();
        assert!(off <= position + 1e-9, "{off} mm from the gripper");
        assert!(off <= position + slip + 1e-9);
        let from_grasp = (sensed_grasp - t.pose * g).norm();
        assert!(from_grasp <= position + slip + 1e-9, "{from_grasp} mm");
        let angle = (sensed.rotation.inverse() * t.pose.rotation).angle();
        assert!(angle <= turn + 1e-12, "{angle} rad");
        largest = largest.max(off);
    }
    println!("sensed grasp from the gripper: at most {largest:.3} mm (bound {position:.3})");
}

#[test]
fn a_formation_that_is_never_realized_is_an_error_naming_it() {
    let (task, f) = common::cube();
    let mut s = Sampler::new(task, f);
    s.max_draws = 0;
    let mut rng = contact_spatial_sim::stream(1, 0);
    let e = s.sample(StateIndex(0), &mut rng).unwrap_err();
    assert!(matches!(e, SimError::Unrealized { number: 1, .. }), "{e}");
    assert!(e.to_string().contains("formation 1 (A-floor)"), "{e}");
    let e = s.balanced(3, 1).unwrap_err();
    assert!(
        e.to_string().contains("formation 1 "),
        "the lowest sample's: {e}"
    );
    let e = s.sample(StateIndex(f.list.len()), &mut rng).unwrap_err();
    assert!(matches!(e, SimError::NoSuchFormation { .. }), "{e}");
}

/// A formation found only at the extremes of the bounds is left out of
/// balanced sets; the others keep their order.
#[test]
fn balanced_sets_leave_out_formations_found_only_at_the_extremes() {
    let (task, f) = common::cube();
    let mut few = contact_spatial::Formations {
        list: f.list[..3].to_vec(),
        contiguous: Default::default(),
    };
    few.list[1].occurrence = contact_spatial::Occurrence::AtExtremes;
    let s = Sampler::new(task, &few);
    assert_eq!(s.drawn(), [StateIndex(0), StateIndex(2)]);
    let set = s.balanced(2, 5).expect("simulates");
    let labels: Vec<usize> = set.iter().map(|x| x.formation.0).collect();
    assert_eq!(labels, [0, 2, 0, 2]);
}

#[test]
fn written_samples_read_back_bit_exact() {
    let (_, f) = common::cube();
    let s = samples();
    let bytes = format::write_samples(Vec::new(), f, s).expect("writes");
    let text = String::from_utf8(bytes.clone()).expect("utf-8");
    assert_eq!(
        text.lines().next(),
        Some("state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz")
    );
    let back = format::read_samples(&bytes[..], f).expect("reads");
    assert_eq!(back.len(), s.len());
    for (r, x) in back.iter().zip(s) {
        assert_eq!(r.state, Some(x.formation));
        let same = (0..12).all(|k| r.sensed.values[k].to_bits() == x.sensed.values[k].to_bits());
        assert!(same, "{:?} != {:?}", r.sensed, x.sensed);
    }
    // the state column is the formation's number, 1-based
    let second = text.lines().nth(2).expect("a second row");
    assert!(second.starts_with("2,"), "{second}");
    let _: SpatialSample = back[0].sensed;
}
