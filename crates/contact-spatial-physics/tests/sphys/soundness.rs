//! The 6-D analytical method on engine steps: built from the engine task
//! (the unbalanced-wrench bound derived from the robot and the part added
//! to the sensor error), it keeps the true formation on every labelled
//! step inside the region, quasi-static and dynamic; every measured
//! unbalanced wrench is under the bound; and built from the task with the
//! labels' quasi-static threshold instead, it loses some (so the check can
//! fail).

use crate::common::{formations, labeller, motions, task};
use contact_spatial_domains::SpatialAnalytic;
use contact_spatial_physics::soundness::with_unbalanced;
use contact_spatial_physics::{Episode, Soundness, engine_task, simulate, soundness};

/// Every recorded step's unbalanced wrench (every mark) is under the
/// derived bound in magnitude (so componentwise).
fn assert_under_bound(episodes: &[Episode]) -> (f64, f64) {
    let (_, b) = engine_task(task(), motions()).expect("the engine task validates");
    let (mut fmax, mut tmax) = (0.0f64, 0.0f64);
    for (k, e) in episodes.iter().enumerate() {
        for s in &e.steps {
            let u = &s.unbalanced;
            let f = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            let t = (u[3] * u[3] + u[4] * u[4] + u[5] * u[5]).sqrt();
            assert!(
                f <= b.force && t <= b.torque,
                "motion {k} at {} s ({}): unbalanced {u:?} over the bound {} N, {} N mm",
                s.t,
                s.mark.name(),
                b.force,
                b.torque
            );
            fmax = fmax.max(f);
            tmax = tmax.max(t);
        }
    }
    (fmax, tmax)
}

fn check(episodes: &[Episode]) -> Soundness {
    let (engine, b) = engine_task(task(), motions()).expect("the engine task validates");
    let est = SpatialAnalytic::new(&engine, formations());
    let s = soundness(&est, episodes).expect("every sample is finite");
    println!(
        "derived bound {:.1} N, {:.0} N mm: {} steps ({} quasi-static, {} dynamic), {} excluded; single {:.1}%, mean {:.2}; deepest penetration {:.4} mm",
        b.force,
        b.torque,
        s.steps(),
        s.contact.steps,
        s.dynamic.steps,
        s.exclusions.len(),
        100.0 * s.contact.single_share(),
        s.contact.mean_size(),
        s.deepest
    );
    assert!(
        s.exclusions.is_empty(),
        "true formations excluded under the derived bound: {:?}",
        s.exclusions
    );
    s
}

fn threshold_exclusions(episodes: &[Episode]) -> usize {
    let l = &motions().labels;
    let t = with_unbalanced(task(), l.dynamic_force, l.dynamic_torque, "the threshold")
        .expect("validates");
    let est = SpatialAnalytic::new(&t, formations());
    let s = soundness(&est, episodes).expect("every sample is finite");
    println!(
        "label threshold: {} excluded ({} quasi-static, {} dynamic)",
        s.exclusions.len(),
        s.contact.excluded,
        s.dynamic.excluded
    );
    s.exclusions.len()
}

/// The engine task is the task with the bound on every sensor component,
/// nothing else changed.
#[test]
fn the_engine_task_adds_the_bound_to_every_sensor_component() {
    let (e, b) = engine_task(task(), motions()).expect("the engine task validates");
    let (u, v) = (task().uncertainty(), e.uncertainty());
    for k in 0..3 {
        assert!((v.sensor_force[k] - u.sensor_force[k] - b.force).abs() < 1e-9);
        assert!((v.sensor_torque[k] - u.sensor_torque[k] - b.torque).abs() < 1e-9);
    }
    assert_eq!(v.position, u.position);
    assert_eq!(v.friction, u.friction);
    assert_eq!(v.vertex_radius, u.vertex_radius);
    assert!(e.name().starts_with("cube-corner with"), "{}", e.name());
    // cube-corner: 25 mm from the centroid to the top face's middle, plus
    // |slip| = 0.2 sqrt(3) and the vertices' 0.1 mm
    assert!(
        (b.lever - (25.0 + 0.2 * 3f64.sqrt() + 0.1)).abs() < 1e-9,
        "{b:?}"
    );
    assert!((b.step - 2.5e-4).abs() < 1e-15, "{b:?}");
}

/// Two motions (one per strategy, seed 11): every labelled step keeps
/// its formation under the derived bound, and the bound holds.
#[test]
fn no_labelled_step_of_two_motions_loses_its_formation_under_the_derived_bound() {
    let episodes = simulate(task(), labeller(), motions(), 2, 11).expect("no blow-up");
    let (f, t) = assert_under_bound(&episodes);
    println!("largest unbalanced wrench {f:.2} N, {t:.1} N mm");
    let s = check(&episodes);
    assert!(s.contact.steps > 2_000 && s.dynamic.steps > 100, "{s:?}");
}

/// The check, heavy: 40 motions (20 per strategy, seed 23, about
/// 10^5 labelled steps inside the region): 0 excluded under the derived
/// bound, every unbalanced wrench under it; under the labels' threshold
/// some dynamic steps of the first ten motions lose their formation (the
/// check can fail).
#[test]
#[ignore = "heavy: 40 engine motions and two analytical passes (CPU cost in docs/physics.md)"]
fn no_labelled_step_of_forty_motions_loses_its_formation_under_the_derived_bound() {
    let episodes = simulate(task(), labeller(), motions(), 40, 23).expect("no blow-up");
    let (f, t) = assert_under_bound(&episodes);
    println!("largest unbalanced wrench {f:.2} N, {t:.1} N mm");
    let s = check(&episodes);
    assert!(s.steps() >= 100_000, "{} steps", s.steps());
    // the first ten motions suffice to show it (5 of the 40 motions' 21)
    assert!(threshold_exclusions(&episodes[..10]) > 0);
}
