//! The domains are as tight as the model allows: extreme deviations reach
//! their boundaries, and wrenches of other contacts are excluded.

use contact_domains::{AnalyticEstimator, figure};
use contact_model::cspace::{Geometry, place, realizes};
use contact_model::kinematics::{gripper_pose, sensed_pose};
use contact_model::{ContactSet, Deviations, Estimator, SensedSample, Task};
use nalgebra::Vector2;
use rand::{RngExt, SeedableRng};

fn task() -> Task {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), "block-corner.toml").unwrap()
}

/// Deviations with every component at one end of its bound.
fn extreme(task: &Task, rng: &mut impl rand::Rng) -> Deviations {
    let u = task.uncertainty();
    let env = task.environment();
    let mut pm = |b: f64| if rng.random::<bool>() { b } else { -b };
    let mut d = Deviations::zero(task.n_vertices(), env.edges().len(), u.friction.1);
    for v in d.vertex.iter_mut() {
        // on the disc's rim, across the floor
        *v = Vector2::new(0.0, pm(u.vertex_radius));
    }
    // no turn; every real edge offset by its full bound (virtual edges 0)
    for e in env.real_edges() {
        d.edge_offset[e] = pm(u.edge_offset);
    }
    d.position = Vector2::new(pm(u.position.x), pm(u.position.y));
    d.position_turn = pm(u.position_turn);
    d.slip = Vector2::new(pm(u.slip.x), pm(u.slip.y));
    d.slip_turn = pm(u.slip_turn);
    d
}

#[test]
fn extreme_deviations_reach_the_configuration_domain_boundary() {
    let task = task();
    let est = AnalyticEstimator::new(&task);
    let a_floor = task.contacts().parse("A-floor").unwrap();
    let floor = task.environment().edge_named("floor").unwrap();
    let i = est
        .basic_contacts()
        .iter()
        .position(|c| *c == a_floor)
        .unwrap();
    let dc = est.config_domain(i);
    let scene = task.scene();
    let region = task.sampling();
    let grasp = task.part().grasp();
    let set = ContactSet::from_ids([a_floor]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut min_lo, mut min_hi) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..4000 {
        let dev = extreme(&task, &mut rng);
        let geom = Geometry::actual(task.part(), task.environment(), &dev);
        // a tilt of 3 degrees, anywhere along the floor
        let u_phi = (3.0f64.to_radians() - region.phi.0) / (region.phi.1 - region.phi.0);
        let Some(pose) = place(&scene, &geom, &set, u_phi, rng.random()) else {
            continue;
        };
        if !realizes(&scene, &geom, &set, &pose) {
            continue;
        }
        let sensed = sensed_pose(&gripper_pose(&pose, &grasp, &dev), &grasp, &dev);
        let (x, y, phi) = (
            sensed.translation.vector.x,
            sensed.translation.vector.y,
            sensed.rotation.angle(),
        );
        assert!(dc.contains_at(x, y, phi));
        // where the sensed nominal vertex A is relative to the floor band
        // (the floor's line passes through the world origin, its pivot O)
        let value = task.environment().edges()[floor]
            .normal
            .dot(&(sensed * task.part().vertices()[0]).coords);
        let (lo, hi) = dc
            .band_at(phi)
            .expect("a vertex-on-edge contact has a band");
        min_lo = min_lo.min(value - lo);
        min_hi = min_hi.min(hi - value);
    }
    // the band is ~1.5 mm wide; extremes come within a few hundredths of it
    assert!(
        min_lo >= -1e-9 && min_hi >= -1e-9,
        "outside the band: {min_lo} {min_hi}"
    );
    assert!(
        min_lo < 0.05 && min_hi < 0.05,
        "band not reached: {min_lo} {min_hi}"
    );
}

#[test]
fn force_domains_separate_contacts_far_apart() {
    let task = task();
    let est = AnalyticEstimator::new(&task);
    let n = |k: u32| task.states().index_of_number(k).unwrap();
    // block tilted by 2 degrees on vertex A (state 1) at the sensed pose, pushed
    // straight up by the floor at A: torque about the grasp (40, 50) is
    // (-40, -50) x (0, 10) = -400 N mm
    let s = SensedSample {
        x: 5.0,
        y: 0.0,
        phi: 2f64.to_radians(),
        fx: 0.0,
        fy: 10.0,
        tau: -400.0,
    };
    assert!(figure::in_state_domain(
        &est,
        n(1),
        s.phi,
        &Vector2::new(0.0, 10.0),
        -400.0
    ));
    assert!(
        !est.force_compatible(n(3), &s),
        "a push at A is not a push at B"
    );
    assert!(
        !est.force_compatible(n(5), &s),
        "an upward push is not the wall's"
    );
    assert!(
        est.force_compatible(n(2), &s),
        "A and B on the floor include A alone"
    );
    // and a torque far from A's lever is excluded from state 1
    let off = SensedSample { tau: 0.0, ..s };
    assert!(!est.force_compatible(n(1), &off));
    let e = est.estimate(&s).unwrap();
    assert!(e.candidates.contains(n(1)));
}

#[test]
fn zero_torque_wrenches_are_handled_exactly() {
    // a pure force through the gripper origin (tau = 0: a point at infinity
    // of the dual plane) is compatible with state 2, whose contacts lie on
    // both sides of the gripper, and not with state 1
    let task = task();
    let est = AnalyticEstimator::new(&task);
    let n = |k: u32| task.states().index_of_number(k).unwrap();
    let s = SensedSample {
        x: 5.0,
        y: 0.0,
        phi: 0.0,
        fx: 0.0,
        fy: 20.0,
        tau: 0.0,
    };
    assert!(est.force_compatible(n(2), &s));
    assert!(!est.force_compatible(n(1), &s));
    assert!(figure::wrench_to_dual(&Vector2::new(0.0, 20.0), 0.0).is_none());
}

#[test]
fn a_tilted_block_is_not_flat_on_the_floor_even_when_both_vertices_could_touch() {
    // A 0.4 mm below and B 0.44 mm above the floor line at a 0.6 degree tilt:
    // each vertex alone is within its domain, but both on the floor at once
    // would need the tilt within 0.54 degrees of flat (the pair's window)
    let task = task();
    let est = AnalyticEstimator::new(&task);
    let n = |k: u32| task.states().index_of_number(k).unwrap();
    let s = SensedSample {
        x: 5.0,
        y: -0.4,
        phi: 0.6f64.to_radians(),
        fx: 0.0,
        fy: 10.0,
        tau: -400.0,
    };
    let d = est.estimate_detailed(&s).unwrap();
    let contacts = est.basic_contacts();
    let entry = |name: &str| {
        let id = task.contacts().parse(name).unwrap();
        contacts.iter().position(|c| *c == id).unwrap()
    };
    assert!(
        d.contacts_in_config.contains(entry("A-floor")),
        "A-floor's domain holds the sample"
    );
    assert!(
        d.contacts_in_config.contains(entry("B-floor")),
        "B-floor's domain holds the sample"
    );
    assert!(d.config_candidates.contains(n(1)));
    assert!(
        !d.config_candidates.contains(n(2)),
        "state 2 needs the block flat within the pair's window"
    );
    // at 0.5 degrees the pair is possible
    let flat = SensedSample {
        phi: 0.5f64.to_radians(),
        ..s
    };
    assert!(
        est.estimate_detailed(&flat)
            .unwrap()
            .config_candidates
            .contains(n(2))
    );
}
